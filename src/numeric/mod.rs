//! Numerical kernels: plain data in (slices, faer matrices, band storage), `Result` out; no
//! [`Model`](crate::model::Model), no case-file keys. Everything above them (the modal
//! analysis, the plant modes, the closed loop, the response) calls them.
//!
//! | file | kernel |
//! |---|---|
//! | `dense.rs` | dense symmetric kernels on faer: Cholesky, SPD solve, `L⁻¹AL⁻ᵀ`, symmetric eigen (QR path), products |
//! | `band_lu.rs` | LU with partial pivoting of general band matrices (DGBTRF/DGBTRS style) |
//! | `band_eigen.rs` | eigenvalues of banded symmetric-definite pencils in O(n² b) (DSBGST, DSBTRD, tridiagonal QR) |
//! | `exponential_sum.rs` | exact signals `Re Σ a e^{λt}`: certified peak and last crossing by rigorous block bounds |
//! | `inverse_iteration.rs`, `sym_band.rs` | every `ω_k` and projections `φ_kᵀ r` of a banded pencil by inverse iteration (DSTEIN-style clusters), its band operator |
//! | `secular/` | eigenvalues of the rank-one loop by its secular equation, real poles (undamped) and general poles (damping, a filter: `general_poles/`) on one skeleton: Newton, Aberth, certificate, attachment |

pub(crate) mod band_eigen;
pub(crate) mod band_lu;
pub(crate) mod dense;
pub mod exponential_sum;
pub(crate) mod inverse_iteration;
pub(crate) mod secular;
pub(crate) mod sym_band;
