//! The actuator channels: each actuated segment or named patch with its actuator vector
//! `D_j` (eq. 25), the rotation- and slope-difference feedback rows (eqs. 21a, 21b) and its
//! sensors.

use serde::Serialize;

use crate::element::{self, Theory};
use crate::error::Result;

use super::layout::{Layout, MeshElement};
use super::mesh::{add_element_row, element_dofs};

/// An actuator channel: a patch (one or more contiguous segments of a laminate with an
/// actuator pair) driven by one voltage `V_j`, with its sensor layers.
///
/// Eq. 25 with the remark on partial patches: the patch over `[x_s, x_e]` applies the
/// moment `M^a_j = J1_j V_j` at its ends, generalised force `D_j M^a_j` with
/// `D_j · Δ = φ(x_e) − φ(x_s)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Channel {
    /// Its name: the patch name, the segment (`segments[i]`), or `beam` for a beam of one
    /// segment.
    pub name: String,
    /// Start `x_s` of the patch (m).
    pub start: f64,
    /// End `x_e` of the patch (m).
    pub end: f64,
    /// Indices of its segments.
    pub segments: Vec<usize>,
    /// `J1_j` of its laminate (N·m/V), eq. 20.
    pub actuation_coefficient: f64,
    /// Actuator influence vector `D_j` (free DOFs): `D_j · Δ = φ(x_e) − φ(x_s)`.
    pub actuator: Vec<f64>,
    /// Row of the rotation difference `φ(x_e) − φ(x_s)` (exactly ±1 on the nodal DOFs):
    /// the feedback of eq. 21b is `V_j = −G J1_j d/dt` of it, and for a full-length patch
    /// on a cantilever it is the tip rotation.
    pub rotation_row: Vec<f64>,
    /// Row of the slope difference `W′(x_e) − W′(x_s)` from the patch's own elements, with
    /// `W′ = 0` at an end that sits on a support holding the rotation (the Euler–Bernoulli
    /// design model's clamp): the feedback of eq. 21a is `V_j = +G J1_j d/dt` of it.
    pub slope_row: Vec<f64>,
    /// One row per sensor layer of its laminate: the charge `q = c·Δ` (C), eq. 14b
    /// (Timoshenko, `φ(x_e) − φ(x_s)`) or 14a (Euler–Bernoulli, via the slope row).
    pub sensor_charge_rows: Vec<Vec<f64>>,
    /// Capacitance of each sensor layer `ε33 b (x_e − x_s) / t_s` (F).
    pub sensor_capacitances: Vec<f64>,
    /// Its gain relative to the loop's, `G_j / G` (1 unless `control.gain` lists one gain
    /// per channel): the channel's amplifier setting.
    pub gain_ratio: f64,
}

/// The actuator channels of `layout`: every actuated segment, contiguous segments of the
/// same laminate and patch name merged.
pub(super) fn channels(
    layout: &Layout,
    mesh: &[MeshElement],
    node_dofs: &[[Option<usize>; 2]],
    dofs: usize,
) -> Result<Vec<Channel>> {
    let groups = layout.channel_groups()?;
    let nodes_before: Vec<usize> = layout
        .segments
        .iter()
        .scan(0, |count, s| {
            let first = *count;
            *count += s.elements;
            Some(first)
        })
        .collect();
    let held_rotation = |node: usize| {
        (node == 0 && layout.left.holds_rotation())
            || (node == mesh.len() && layout.right.holds_rotation())
    };
    Ok(groups
        .into_iter()
        .map(|(name, members)| {
            let first = members[0];
            let last = members[members.len() - 1];
            let first_element = nodes_before[first];
            let end_element = nodes_before[last] + layout.segments[last].elements;
            let section = &layout.segments[first].section;
            // D_j: the element actuator vectors (eq. 28) summed over the patch.
            let mut actuator = vec![0.0; dofs];
            for e in first_element..end_element {
                let de = element::actuator_vector(mesh[e].rigidity_ratio, mesh[e].length);
                for (a, g) in element_dofs(node_dofs, e).iter().enumerate() {
                    if let Some(g) = g {
                        actuator[*g] += de[a];
                    }
                }
            }
            // φ(x_e) − φ(x_s), exactly ±1 on the nodal DOFs.
            let mut rotation_row = vec![0.0; dofs];
            if let Some(g) = node_dofs[end_element][1] {
                rotation_row[g] += 1.0;
            }
            if let Some(g) = node_dofs[first_element][1] {
                rotation_row[g] -= 1.0;
            }
            // W′(x_e) − W′(x_s) from the patch's own end elements.
            let mut slope_row = vec![0.0; dofs];
            if !held_rotation(end_element) {
                let e = &mesh[end_element - 1];
                let local = element::deflection_shape_slope(1.0, e.rigidity_ratio, e.length);
                add_element_row(&mut slope_row, node_dofs, end_element - 1, &local, 1.0);
            }
            if !held_rotation(first_element) {
                let e = &mesh[first_element];
                let local = element::deflection_shape_slope(0.0, e.rigidity_ratio, e.length);
                add_element_row(&mut slope_row, node_dofs, first_element, &local, -1.0);
            }
            // Eq. 14b: q = b d31 Y z̄ [φ(x_e) − φ(x_s)]. Eq. 14a: the same with φ = −W′.
            let sensing_row: Vec<f64> = match layout.theory {
                Theory::Timoshenko => rotation_row.clone(),
                Theory::EulerBernoulli => slope_row.iter().map(|c| -c).collect(),
            };
            let start = mesh[first_element].start;
            let end = if end_element == mesh.len() {
                layout.length()
            } else {
                mesh[end_element].start
            };
            let patch_length: f64 = members.iter().map(|&i| layout.segments[i].length).sum();
            Channel {
                name,
                start,
                end,
                segments: members,
                actuation_coefficient: section.actuation_coefficient,
                sensor_charge_rows: section
                    .sensors
                    .iter()
                    .map(|s| {
                        sensing_row
                            .iter()
                            .map(|c| s.charge_coefficient * c)
                            .collect()
                    })
                    .collect(),
                sensor_capacitances: section
                    .sensors
                    .iter()
                    .map(|s| s.capacitance_per_length * patch_length)
                    .collect(),
                actuator,
                rotation_row,
                slope_row,
                gain_ratio: 1.0,
            }
        })
        .collect())
}
