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
mod mesh;
mod sample;

pub use assembly::{dot, Model, PointState, HALF_BANDWIDTH};
pub use attachments::{Attachments, PointMass, Spring, TipMass};
pub use channel::Channel;
pub use layout::{Beam, Layout, MeshElement, Segment, MAX_ELEMENT_LENGTH_RATIO};
