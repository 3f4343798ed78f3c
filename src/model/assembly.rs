//! Assembly of the model: the mesh honouring the segments, the DOF numbering that skips
//! what the supports hold, `M`, `K`, `D`, the tip body and the attachments, the output rows.

use faer::Mat;
use serde::Serialize;

use crate::element::{self, ElementVector, Theory};
use crate::error::{require_positive, Error, Quantity, Result};
use crate::laminate::Section;

use super::attachments::{Attachments, TipMass};
use super::channel::{channels, Channel};
use super::layout::{Beam, Layout, MeshElement};
use super::mesh::{add_outer, element_at, element_dofs, mesh, number_dofs, scatter_element_row};

impl Model {
    /// Assembles the cantilever model of `beam` with `section` and an optional tip mass.
    pub fn new(section: &Section, beam: &Beam, tip_mass: Option<TipMass>) -> Result<Model> {
        Model::with_attachments(section, beam, tip_mass, &Attachments::default())
    }

    /// [`Model::new`] with point masses and grounded springs along the beam.
    pub(crate) fn with_attachments(
        section: &Section,
        beam: &Beam,
        tip_mass: Option<TipMass>,
        attachments: &Attachments,
    ) -> Result<Model> {
        require_positive(Quantity::BeamLength, beam.length)?;
        if beam.elements == 0 {
            return Err(Error::invalid(Quantity::Elements, "must be at least 1"));
        }
        Model::assemble(&Layout::cantilever(section, beam), tip_mass, attachments)
    }

    /// Assembles the model of a segmented beam with its supports, an optional tip mass at
    /// `x = L` and attachments.
    pub(crate) fn assemble(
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
        let mesh = mesh(layout);
        let node_dofs = number_dofs(n, layout.left, layout.right);
        let dofs = node_dofs.iter().flatten().flatten().count();
        if dofs == 0 {
            return Err(Error::invalid(
                Quantity::Mesh,
                "a single element held at both ends has no free DOF; use more elements",
            ));
        }
        let mut mass = Mat::<f64>::zeros(dofs, dofs);
        let mut stiffness = Mat::<f64>::zeros(dofs, dofs);
        add_elements(layout, &mesh, &node_dofs, &mut mass, &mut stiffness);
        let tip = node_dofs[n];
        if let Some(body) = &tip_mass {
            add_block(&mut mass, &tip, &body.mass_block());
        }
        add_attachments(
            attachments,
            layout,
            &mesh,
            &node_dofs,
            &mut mass,
            &mut stiffness,
        );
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
        Ok(Model {
            theory,
            section,
            length,
            elements: n,
            layout: layout.clone(),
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

/// Adds every element's mass and stiffness matrices into `mass` and `stiffness`, computed
/// once per segment (they are equal within a segment), element by element along `x`.
fn add_elements(
    layout: &Layout,
    mesh: &[MeshElement],
    node_dofs: &[[Option<usize>; 2]],
    mass: &mut Mat<f64>,
    stiffness: &mut Mat<f64>,
) {
    for (index, segment) in layout.segments.iter().enumerate() {
        let h = segment.length / segment.elements as f64;
        let me = element::mass_matrix(layout.theory, &segment.section, h);
        let ke = element::stiffness_matrix(layout.theory, &segment.section, h);
        for e in (0..mesh.len()).filter(|&e| mesh[e].segment == index) {
            let map = element_dofs(node_dofs, e);
            add_block(mass, &map, &me);
            add_block(stiffness, &map, &ke);
        }
    }
}

/// Adds `block` into `matrix` at the DOFs `map` (a held DOF's rows and columns left out).
fn add_block<const N: usize>(
    matrix: &mut Mat<f64>,
    map: &[Option<usize>; N],
    block: &[[f64; N]; N],
) {
    for (a, ga) in map.iter().enumerate() {
        let Some(ga) = *ga else { continue };
        for (b, gb) in map.iter().enumerate() {
            let Some(gb) = *gb else { continue };
            matrix[(ga, gb)] += block[a][b];
        }
    }
}

/// Adds the point masses (into `mass`) and the grounded springs (into `stiffness`) through
/// the shape functions of the element that holds each (a node: the nodal DOFs themselves);
/// the contributions stay inside the element's block.
fn add_attachments(
    attachments: &Attachments,
    layout: &Layout,
    mesh: &[MeshElement],
    node_dofs: &[[Option<usize>; 2]],
    mass: &mut Mat<f64>,
    stiffness: &mut Mat<f64>,
) {
    let at = |x: f64| {
        let (e, xi) = element_at(mesh, layout, x);
        let xi = xi.clamp(0.0, 1.0);
        let (nu, h) = (mesh[e].rigidity_ratio, mesh[e].length);
        (
            element_dofs(node_dofs, e),
            element::deflection_shape(xi, nu, h),
            element::rotation_shape(xi, nu, h),
        )
    };
    for m in &attachments.masses {
        let (map, w, p) = at(m.x);
        let c = m.body.offset;
        let moved: ElementVector = std::array::from_fn(|a| w[a] - c * p[a]);
        add_outer(mass, &map, &moved, m.body.mass);
        add_outer(mass, &map, &p, m.body.rotary_inertia);
    }
    for k in &attachments.springs {
        let (map, w, p) = at(k.x);
        add_outer(stiffness, &map, &w, k.translational);
        add_outer(stiffness, &map, &p, k.rotational);
    }
}

/// Half-bandwidth of `M` and `K` in the DOF numbering above: a DOF couples with at most
/// the 3 following ones (its own node's other DOF and the next node's two).
pub const HALF_BANDWIDTH: usize = 3;

/// The assembled model of the beam.
#[derive(Debug, Clone)]
pub struct Model {
    /// Theory of the elements.
    pub theory: Theory,
    /// The reference section: that of the first channel's laminate, or of the first
    /// segment when no segment is actuated (the only one for a uniform beam).
    pub section: Section,
    /// Length `L` (m).
    pub length: f64,
    /// Number of elements `n`.
    pub elements: usize,
    /// The segments, supports and theory the model was built from.
    pub layout: Layout,
    /// The mesh, element by element along `x`.
    pub mesh: Vec<MeshElement>,
    /// The global indices of each node's `(W, φ)`; `None` where a support holds it.
    pub node_dofs: Vec<[Option<usize>; 2]>,
    /// The tip mass, if any.
    pub tip_mass: Option<TipMass>,
    /// Point masses and grounded springs along the beam.
    pub attachments: Attachments,
    /// Global mass matrix `M` (free DOFs), including the tip mass.
    pub mass: Mat<f64>,
    /// Global stiffness matrix `K` (free DOFs).
    pub stiffness: Mat<f64>,
    /// The actuator channels, along `x`.
    pub channels: Vec<Channel>,
    /// Output row of the tip deflection: `W(L) = c·Δ` (m).
    pub tip_deflection_row: Vec<f64>,
    /// Output row of the tip rotation: `φ(L) = c·Δ` (rad).
    pub tip_rotation_row: Vec<f64>,
    /// Output row of the tip slope from the element interpolation: `W′(L) = c·Δ`. For
    /// Euler–Bernoulli it equals `−φ(L)`; for Timoshenko it differs by the last element's
    /// shear strain.
    pub tip_slope_row: Vec<f64>,
    /// Where the closed-loop response starts and settles (m): the initial state is the
    /// static shape under a force there, scaled to `W(x_r, 0) = ratio · L`, and the
    /// settling time is that of `W(x_r, t)`. `L` (the tip, the paper's) unless
    /// `initial.position` moves it ([`Model::with_reference`]).
    pub reference_position: f64,
    /// The row of `W(x_r)` (m): [`Model::tip_deflection_row`] for the tip.
    pub reference_deflection_row: Vec<f64>,
}

/// Deflection, rotation and their derivatives at a point of the beam.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PointState {
    /// Position `x` (m).
    pub x: f64,
    /// Deflection `W(x)` (m).
    pub deflection: f64,
    /// Rotation `φ(x)` (rad).
    pub rotation: f64,
    /// Slope `W′(x)` (rad).
    pub slope: f64,
    /// Curvature `φ′(x)` (1/m).
    pub curvature: f64,
}

/// `row · x`.
pub fn dot(row: &[f64], x: &[f64]) -> f64 {
    row.iter().zip(x).map(|(a, b)| a * b).sum()
}
