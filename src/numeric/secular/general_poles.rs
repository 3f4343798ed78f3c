//! The secular equation with general poles: the rank-one loop with structural damping and
//! an amplifier filter (the translation from the plant is `crate::analysis::regularised`).
//!
//! Plain data in ([`LoopData`]: the modes' `ωₖ, ζₖ`, the weights' factors `bₖ, sₖ` and
//! `g`, the filter's poles and numerator); its eigenvalues are the roots of
//!
//! ```text
//! f(λ) = 1 + H(λ) λ Σₖ βₖ / dₖ(λ),   dₖ(λ) = λ² + 2ζₖωₖλ + ωₖ² = (λ − pₖ)(λ − p̄ₖ),  βₖ = g bₖ sₖ
//! ```
//!
//! whose poles are the damped plant poles `pₖ = −ζₖωₖ ± iωₖ√(1 − ζₖ²)` (two real ones for
//! an overdamped mode) and the filter's poles `H = c_H / d_H`. `d_H Πₖ dₖ f` is monic of
//! degree `M = 2N + m`. A mode with `bₖ = sₖ = 0` (or every mode at `g = 0`) keeps its
//! poles exactly.
//!
//! The method is that of the real-pole solver ([`crate::numeric::secular`]) with complex
//! poles, on the same skeleton: each root is stored as an offset from a pole (`λ = πᵢ + δ`,
//! every difference `λ − πⱼ` formed as `(πᵢ − πⱼ) + δ`), found by Newton's method on the
//! pole-free `Fᵢ = (λ − πᵢ) f(λ)` from `δ = 0`, with the Aberth–Ehrlich iteration on the
//! failures (then on all roots) when Newton fails, and then certified by the
//! Weierstrass–Gerschgorin disks of the determinant (exactly one eigenvalue in each isolated
//! disk, `k` in a component of `k`; rounding bounded, radius doubled). Coupled modes sharing
//! a pole exactly are deflated first (`deflation.rs`, after LAPACK's `dlaed2`), clusters of
//! nearly equal coupled poles are deflated into Newton's starts (`near.rs`: the
//! roots are still polished and certified on the undeflated determinant), and a root much
//! nearer 0 than its pole is stored from 0 ([`PoleRoot::origin`]).
//!
//! | file | |
//! |---|---|
//! | `data.rs` | the data, its poles, `Fᵢ` and `p/p′` |
//! | `deflation.rs` | twins (coupled modes sharing a pole), their deflated eigenvectors |
//! | `near.rs` | clusters of nearly equal poles: their local model and Newton's starts |
//! | `exact.rs` | the roots known exactly (decoupled poles, deflated twins) |
//! | `roots.rs` | Newton from a pole, Aberth, conjugate pairing, attachment to poles |
//! | `certificate.rs` | the Weierstrass–Gerschgorin disks and their clusters |
//! | `search.rs` | the entry point [`general_roots`] |

mod certificate;
mod data;
mod deflation;
mod exact;
mod near;
mod roots;
mod search;

pub use data::{Filter, LoopData, PoleRoot};
pub(crate) use deflation::deflated_vectors;
pub use search::{general_roots, GeneralRoots};
