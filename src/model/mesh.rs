//! The mesh's bookkeeping: which DOFs an element's four entries map to, the element
//! that holds a point, the scatter of element rows and outer products into the global
//! vectors and matrices, and the DOF numbering that skips what the supports hold.

use faer::Mat;

use super::layout::{Layout, MeshElement};
use crate::element::{self, ElementVector};
use crate::support::Support;

/// The mesh of `layout`: equal elements within each segment, nodes on every segment
/// boundary, along `x`.
pub(super) fn mesh(layout: &Layout) -> Vec<MeshElement> {
    let mut mesh = Vec::with_capacity(layout.elements());
    let mut segment_start = 0.0;
    for (index, segment) in layout.segments.iter().enumerate() {
        let h = segment.length / segment.elements as f64;
        let nu = element::rigidity_ratio(layout.theory, &segment.section, h);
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
    mesh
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
