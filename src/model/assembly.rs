//! Assembly of the model: the mesh honouring the segments, the DOF numbering that skips
//! what the supports hold, `M`, `K`, `D`, the tip body and the attachments, the output rows.

use faer::Mat;

use crate::element::{self, ElementVector};
use crate::error::{require_positive, Error, Result};
use crate::laminate::Section;
use crate::support::Support;

use super::*;

impl Model {
    /// Assembles the cantilever model of `beam` with `section` and an optional tip mass.
    pub fn new(section: &Section, beam: &Beam, tip_mass: Option<TipMass>) -> Result<Model> {
        Model::with_attachments(section, beam, tip_mass, &Attachments::default())
    }

    /// [`Model::new`] with point masses and grounded springs along the beam.
    pub fn with_attachments(
        section: &Section,
        beam: &Beam,
        tip_mass: Option<TipMass>,
        attachments: &Attachments,
    ) -> Result<Model> {
        require_positive("beam.length", beam.length)?;
        if beam.elements == 0 {
            return Err(Error::invalid("beam.elements", "must be at least 1"));
        }
        Model::assemble(&Layout::cantilever(section, beam), tip_mass, attachments)
    }

    /// Assembles the model of a segmented beam with its supports, an optional tip mass at
    /// `x = L` and attachments.
    pub fn assemble(
        layout: &Layout,
        tip_mass: Option<TipMass>,
        attachments: &Attachments,
    ) -> Result<Model> {
        layout.validate()?;
        if let Some(tip) = &tip_mass {
            tip.validate()?;
        }
        let length = layout.length();
        attachments.validate(length)?;
        let n = layout.elements();
        let theory = layout.theory;
        // The mesh: equal elements within each segment, nodes on every segment boundary.
        let mut mesh = Vec::with_capacity(n);
        let mut segment_start = 0.0;
        for (index, segment) in layout.segments.iter().enumerate() {
            let h = segment.length / segment.elements as f64;
            let nu = element::rigidity_ratio(theory, &segment.section, h);
            for k in 0..segment.elements {
                mesh.push(MeshElement {
                    start: segment_start + k as f64 * h,
                    end: segment_start + (k + 1) as f64 * h,
                    length: h,
                    rigidity_ratio: nu,
                    segment: index,
                });
            }
            segment_start += segment.length;
        }
        let node_dofs = number_dofs(n, layout.left, layout.right);
        let dofs = node_dofs.iter().flatten().flatten().count();
        if dofs == 0 {
            return Err(Error::invalid(
                "beam",
                "a single element held at both ends has no free DOF; use more elements",
            ));
        }
        let mut mass = Mat::<f64>::zeros(dofs, dofs);
        let mut stiffness = Mat::<f64>::zeros(dofs, dofs);
        // Element matrices once per segment (they are equal within a segment).
        for (index, segment) in layout.segments.iter().enumerate() {
            let h = segment.length / segment.elements as f64;
            let me = element::mass_matrix(theory, &segment.section, h);
            let ke = element::stiffness_matrix(theory, &segment.section, h);
            for e in (0..n).filter(|&e| mesh[e].segment == index) {
                let map = element_dofs(&node_dofs, e);
                for (a, ga) in map.iter().enumerate() {
                    let Some(ga) = *ga else { continue };
                    for (b, gb) in map.iter().enumerate() {
                        let Some(gb) = *gb else { continue };
                        mass[(ga, gb)] += me[a][b];
                        stiffness[(ga, gb)] += ke[a][b];
                    }
                }
            }
        }
        let tip = node_dofs[n];
        if let Some(body) = &tip_mass {
            let block = body.mass_block();
            for (a, ga) in tip.iter().enumerate() {
                let Some(ga) = *ga else { continue };
                for (b, gb) in tip.iter().enumerate() {
                    let Some(gb) = *gb else { continue };
                    mass[(ga, gb)] += block[a][b];
                }
            }
        }
        // Attachments through the shape functions of the element that holds them (a node:
        // the nodal DOFs themselves); the contributions stay inside the element's block.
        let at = |x: f64| {
            let (e, xi) = element_at(&mesh, layout, x);
            let xi = xi.clamp(0.0, 1.0);
            let (nu, h) = (mesh[e].rigidity_ratio, mesh[e].length);
            (
                element_dofs(&node_dofs, e),
                element::deflection_shape(xi, nu, h),
                element::rotation_shape(xi, nu, h),
            )
        };
        for m in &attachments.masses {
            let (map, w, p) = at(m.x);
            let c = m.body.offset;
            let moved: ElementVector = std::array::from_fn(|a| w[a] - c * p[a]);
            add_outer(&mut mass, &map, &moved, m.body.mass);
            add_outer(&mut mass, &map, &p, m.body.rotary_inertia);
        }
        for k in &attachments.springs {
            let (map, w, p) = at(k.x);
            add_outer(&mut stiffness, &map, &w, k.translational);
            add_outer(&mut stiffness, &map, &p, k.rotational);
        }
        let unit = |index: Option<usize>| {
            let mut row = vec![0.0; dofs];
            if let Some(index) = index {
                row[index] = 1.0;
            }
            row
        };
        let last = &mesh[n - 1];
        let tip_deflection_row = unit(tip[0]);
        let tip_rotation_row = unit(tip[1]);
        let tip_slope_row = scatter_element_row(
            &node_dofs,
            n - 1,
            &element::deflection_shape_slope(1.0, last.rigidity_ratio, last.length),
            dofs,
        );
        let channels = channels(layout, &mesh, &node_dofs, dofs)?;
        let section = channels
            .first()
            .map_or(&layout.segments[0], |c| &layout.segments[c.segments[0]])
            .section
            .clone();
        let first = channels.first();
        Ok(Model {
            theory,
            section,
            length,
            elements: n,
            layout: layout.clone(),
            actuator: first.map_or_else(|| vec![0.0; dofs], |c| c.actuator.clone()),
            sensor_charge_rows: first.map_or_else(Vec::new, |c| c.sensor_charge_rows.clone()),
            sensor_capacitances: first.map_or_else(Vec::new, |c| c.sensor_capacitances.clone()),
            channels,
            mesh,
            node_dofs,
            tip_mass,
            attachments: attachments.clone(),
            mass,
            stiffness,
            reference_position: length,
            reference_deflection_row: tip_deflection_row.clone(),
            tip_deflection_row,
            tip_rotation_row,
            tip_slope_row,
        })
    }
}

/// Adds `factor · u uᵀ` (an element-local vector) into `matrix` at the DOFs `map`.
pub(super) fn add_outer(
    matrix: &mut Mat<f64>,
    map: &[Option<usize>; 4],
    u: &ElementVector,
    factor: f64,
) {
    for (a, ga) in map.iter().enumerate() {
        let Some(ga) = *ga else { continue };
        for (b, gb) in map.iter().enumerate() {
            let Some(gb) = *gb else { continue };
            matrix[(ga, gb)] += factor * u[a] * u[b];
        }
    }
}

/// The element of `mesh` (from `layout`) holding `x`, and the local coordinate
/// `ξ = (x − x_e)/h_e` there: within the segment holding `x`, element
/// `⌊(x − x_s)/h_e⌋` (the last one holds the segment's end; `ξ` may exceed 1 by rounding).
pub(super) fn element_at(mesh: &[MeshElement], layout: &Layout, x: f64) -> (usize, f64) {
    let candidate = mesh.partition_point(|m| m.start <= x).saturating_sub(1);
    let segment = mesh[candidate].segment;
    let first: usize = layout.segments[..segment].iter().map(|s| s.elements).sum();
    let count = layout.segments[segment].elements;
    let (start, h) = (mesh[first].start, mesh[first].length);
    let e = first + (((x - start) / h) as usize).min(count - 1);
    (e, (x - mesh[e].start) / h)
}

/// Global indices of element `e`'s local DOFs `(W₁, φ₁, W₂, φ₂)`; `None` where a support
/// holds them.
pub(super) fn element_dofs(node_dofs: &[[Option<usize>; 2]], e: usize) -> [Option<usize>; 4] {
    let ([w1, p1], [w2, p2]) = (node_dofs[e], node_dofs[e + 1]);
    [w1, p1, w2, p2]
}

/// A global row from the local row `local` of element `e`.
pub(super) fn scatter_element_row(
    node_dofs: &[[Option<usize>; 2]],
    e: usize,
    local: &ElementVector,
    dofs: usize,
) -> Vec<f64> {
    let mut row = vec![0.0; dofs];
    add_element_row(&mut row, node_dofs, e, local, 1.0);
    row
}

/// Adds `factor · local` (element `e`'s local row) into the global `row`.
pub(super) fn add_element_row(
    row: &mut [f64],
    node_dofs: &[[Option<usize>; 2]],
    e: usize,
    local: &ElementVector,
    factor: f64,
) {
    for (a, g) in element_dofs(node_dofs, e).iter().enumerate() {
        if let Some(g) = g {
            row[*g] += factor * local[a];
        }
    }
}

/// The global indices of each node's `(W, φ)` for a mesh of `elements` elements: numbered
/// node by node, `W` before `φ`, skipping what the supports hold. For the paper's
/// cantilever node `i ≥ 1` has `W` at `2(i−1)` and `φ` at `2(i−1)+1`.
pub(super) fn number_dofs(
    elements: usize,
    left: Support,
    right: Support,
) -> Vec<[Option<usize>; 2]> {
    let mut next = 0;
    (0..=elements)
        .map(|i| {
            let support = if i == 0 {
                Some(left)
            } else if i == elements {
                Some(right)
            } else {
                None
            };
            let held = [
                support.is_some_and(Support::holds_deflection),
                support.is_some_and(Support::holds_rotation),
            ];
            held.map(|held| {
                (!held).then(|| {
                    next += 1;
                    next - 1
                })
            })
        })
        .collect()
}
