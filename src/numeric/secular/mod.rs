//! Eigenvalues of the rank-one damped modal loop by its secular equation, each one
//! enclosed in a certified disk.
//!
//! In mass-normalised modal coordinates the closed loop is `q″ + g b cᵀ q′ + Ω² q = 0`
//! (`g = G J1²`, `b = Φᵀ D`, `c = Φᵀ r`, [`crate::analysis::closed_loop`]). With the scaled
//! state `z = [Ω q; q′]` its state matrix is `A = S + u vᵀ`, `S = [[0, Ω], [−Ω, 0]]`,
//! `u = [0; −g b]`, `v = [0; c]`, so that
//!
//! ```text
//! det(λ − A) = p(λ) = Πₖ (λ² + ωₖ²) · f(λ),    f(λ) = 1 + λ Σₖ βₖ / (λ² + ωₖ²),   βₖ = g bₖ cₖ
//! ```
//!
//! (matrix determinant lemma). A mode with `βₖ = 0` keeps `λ = ±iωₖ` exactly (it is
//! *deflated*: `A` is block triangular in it); the other `2m` eigenvalues are the roots of
//! `f`, i.e. of the monic polynomial `p` restricted to the non-deflated modes.
//!
//! # Finding the roots
//!
//! Each root is stored as an offset from a pole, `λ = i·pole + δ`, so that the differences
//! `λ − iωⱼ = δ + i(pole − ωⱼ)` that decide the secular sums keep their accuracy however
//! close a root sits to its pole (a weakly coupled mode moves by `δ ≈ −βₖ/2`, which may be
//! ten orders of magnitude below `ωₖ`).
//!
//! 1. Newton from every pole: for the root that leaves `iωₖ`, Newton's method on the
//!    pole-free function `Fₖ(λ) = (λ² + ωₖ²) f(λ)` from the first-order estimate
//!    `δ = −βₖ / (2 rₖ(iωₖ))` (`rₖ` the secular function without mode `k`). O(m) per step,
//!    a few steps per root: O(m²) for all. This is the continuation from `g = 0` to first
//!    order, and it is what the paper's loops need (their damping ratios are ≤ 1 %).
//! 2. The modes for which step 1 fails (a root left its pole's neighbourhood or became
//!    real at a large gain), or whose roots the certificate cannot resolve (two poles sent
//!    their roots to the same place; without the certificate, coincident roots), are
//!    recomputed by the Aberth–Ehrlich iteration on `p` with the other roots held fixed
//!    (O(m) per free root and sweep: [`RootMethod::Mixed`]), when they are at most a
//!    quarter of the modes; the new roots are paired with the freed modes' poles by
//!    `attach_poles`.
//! 3. If that fails too, Aberth–Ehrlich on all `2m` roots at once (O(m²) per sweep).
//!
//! # Certificate
//!
//! Steps 1–3 can only *propose* roots; completeness and accuracy are proven afterwards.
//! For distinct approximations `z₁ … z_{2m}` of the roots of the monic `p` of degree `2m`,
//! with the Weierstrass corrections `Wᵢ = p(zᵢ) / Π_{j≠i} (zᵢ − zⱼ)`,
//!
//! ```text
//! p(λ) = Πⱼ (λ − zⱼ) · (1 + Σᵢ Wᵢ / (λ − zᵢ))     (Lagrange interpolation at the zⱼ)
//! ```
//!
//! so the roots of `p` are the eigenvalues of `diag(z) − W 1ᵀ`, and by Gerschgorin's
//! theorem they lie in the union of the disks `|λ − zᵢ| ≤ 2m |Wᵢ|`, every connected
//! component of `k` disks holding exactly `k` roots (Braess–Hadeler; Carstensen 1991). A
//! disk that meets no other therefore holds exactly one eigenvalue: no root is missed and
//! none is counted twice, and its radius is a rigorous error bound. `Wᵢ` is evaluated as
//! `(zᵢ − πᵢ) f(zᵢ) · Π_{j≠i} (zᵢ − πⱼ)/(zᵢ − zⱼ)`, every root paired with a pole `πⱼ`
//! (the poles are the other factor of `p`), so that no product over- or underflows; an
//! upper bound of the rounding of every factor and sum is added before the radius is
//! formed (and the radius then doubled). Overlapping disks are merged, and each of their
//! roots gets the radius of the merged cluster. Cost O(m²), shared by conjugate pairs.
//!
//! # Two solvers, one skeleton
//!
//! This is the real-pole (undamped) solver: `solve.rs`, `roots.rs`, `certificate.rs`. The
//! general-pole solver of the damped, filtered loop (`general_poles/`) runs the same search
//! (`skeleton.rs`: the steps 1–3 above, each candidate set certified and attached to poles)
//! through the trait `Secular`, and shares the kernels of `kernels.rs` (Cauchy sums, the
//! Aberth sweeps, the conjugate order, the scaled products, the union–find of the
//! clusters); their errors are in `error.rs`.
//!
//! What the certificate does not cover: the modal data `ω, b, c` themselves (the
//! eigenvalues are those of the loop *built from* the computed plant modes, as for the
//! dense route).

#[cfg(test)]
mod against_dense;
mod certificate;
mod error;
pub(crate) mod general_poles;
mod kernels;
mod roots;
mod skeleton;
mod solve;
#[cfg(test)]
mod tests;

pub use error::GeneralPolesError;
pub(crate) use kernels::{cauchy_sums, reciprocal};
#[cfg(test)]
pub(crate) use roots::RootMethod;
pub use roots::{Root, SecularRoots};
#[cfg(test)]
pub(crate) use solve::secular_roots;
pub(crate) use solve::secular_roots_with;
