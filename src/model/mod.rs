//! The finite-element model of the beam: segments and their mesh, assembly, supports, tip
//! mass, point masses and springs, the actuator channels (`D_j`, eq. 28 and the remark on
//! partial patches after eq. 25) and the output rows.
//!
//! DOF numbering: node by node along `x`, `W_i` before `φ_i`, skipping what the supports
//! hold ([`crate::support`]). For the paper's cantilever (clamped at node 0, free at node
//! `n`) node `i = 1..=n` carries `W_i` at index `2(i−1)` and `φ_i` at `2(i−1)+1`.
//! The equations of motion are (eq. 25 with the misprint fixed, physics notes):
//!
//! ```text
//! M Δ″ + K Δ = Σ_j D_j M^a_j(t),   M^a_j = J1_j V_j(t)
//! ```

mod assembly;
mod attachments;
mod channel;
mod layout;
mod sample;

pub use attachments::{Attachments, PointMass, Spring, TipMass};
pub use channel::Channel;
pub use layout::{Beam, Layout, MeshElement, Segment, MAX_ELEMENT_LENGTH_RATIO};

use channel::channels;

use faer::Mat;
use serde::Serialize;

use crate::element::Theory;
use crate::laminate::Section;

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
    /// Actuator influence vector `D` of the first channel (eq. 28): generalised force per
    /// unit moment `M^a` (zeros without a channel).
    pub actuator: Vec<f64>,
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
    /// The first channel's sensor charge rows (C), eq. 14 ([`Channel::sensor_charge_rows`]).
    pub sensor_charge_rows: Vec<Vec<f64>>,
    /// The first channel's sensor capacitances (F).
    pub sensor_capacitances: Vec<f64>,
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
