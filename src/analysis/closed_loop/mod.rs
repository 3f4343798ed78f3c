//! The linear closed loop in mass-normalised modal coordinates: its eigenvalues, their
//! certified signs, and its exact outputs.
//!
//! With all `N = 2n` plant modes `Δ = Φ q` (`ΦᵀMΦ = I`, `ΦᵀKΦ = Ω²`,
//! [`crate::analysis::plant_modes`]) and the feedback `V = −G J1 (r · Δ′)`
//! ([`crate::control`]), the loop `M Δ″ + G J1² D rᵀ Δ′ + K Δ = 0` becomes, with the scaled
//! state `z = [Ω q; q′]`,
//!
//! ```text
//! z′ = A z,   A = [  0    Ω ]  = S + u vᵀ,   u = [0; −g b],  v = [0; s],  g = G J1²,
//!                 [ −Ω   −Ĉ ]                 Ĉ = g b sᵀ,  b = Φᵀ D,  s = Φᵀ r
//! F = ½ Δ′ᵀ M Δ′ + ½ Δᵀ K Δ = ½ ‖z‖²,    dF/dt = −z₂ᵀ Ĉ z₂
//! ```
//!
//! an exact change of variables (no modal truncation), whose scaling keeps every entry a
//! frequency or a modal damping term (no balancing is needed). Two routes solve it:
//!
//! - **structured** (the default, [`Route::Structured`]): the eigenvalues are the roots of
//!   the secular equation `1 + λ g Σ bₖ sₖ/(λ² + ωₖ²) = 0` (the crate-private kernel `numeric::secular`),
//!   O(N²) per gain, each enclosed in a certified disk. No eigenvector is formed: by the
//!   Sherman–Morrison formula the Laplace transform of an output `y = h·z` is
//!   ```text
//!   Y(λ) = hᵀ(λ − A)⁻¹ z₀ = P_h(λ) + Q_h(λ) R(λ) / f(λ)
//!   Q_h(λ) = hᵀ(λ − S)⁻¹u = −g Σₖ bₖ (h₁ₖ ωₖ + h₂ₖ λ)/(λ² + ωₖ²)
//!   R(λ)   = vᵀ(λ − S)⁻¹z₀ = Σₖ sₖ (−ωₖ z₁ₖ + λ z₂ₖ)/(λ² + ωₖ²)
//!   ```
//!   (`P_h = hᵀ(λ − S)⁻¹z₀` has only the plant poles, which cancel), so the amplitude of
//!   `e^{λⱼt}` in `y` is the residue `Q_h(λⱼ) R(λⱼ)/f′(λⱼ)`: O(N) per mode and output. A
//!   deflated mode (`bₖ sₖ = 0`, `λ = ±iωₖ` exactly) has the residue of `P_h` and of the
//!   factor that keeps its pole.
//! - **dense** ([`Route::Dense`]): faer's real nonsymmetric eigen-decomposition of `A`,
//!   O(N³) per gain, eigenvalue errors bounded to first order by `4 κ η` — the check of the
//!   structured route.
//!
//! A beam of several actuator channels ([`crate::model::Channel`]) has decentralised
//! feedback `V_j = −G_j J1_j (r_j · Δ′)`: the damping block is `Σ_j g_j b_j s_jᵀ` of rank m
//! ([`ClosedLoop::channels`]), and the loop always takes the dense route
//! ([`Route::for_channels`]): the secular equation above is that of a rank-one feedback.
//! With every channel collocated the loop is dissipative, `dF/dt = −Σ_j g_j (b_j·z₂)²`.
//!
//! [`Route::Structured`]: crate::analysis::options::Route::Structured
//! [`Route::Dense`]: crate::analysis::options::Route::Dense
//! [`Route::for_channels`]: crate::analysis::options::Route::for_channels

mod dense;
mod general_poles;
mod outputs;
mod problem;
mod stability;
mod state_matrix;
mod structured;
mod verdict;

/// A root of the secular equation, what [`Solution::Structured`] holds (the kernel that
/// finds it is crate-private).
pub use crate::numeric::secular::Root;
pub use problem::{
    collocated, ClosedLoop, DenseLoop, LoopChannel, LoopProblem, ModalCoordinates, Solution,
};
pub use stability::{LeastDamped, Sign, Stability, Verdict, VerdictBasis};
pub(crate) use state_matrix::plant_state_block;
pub use state_matrix::regularised_state_matrix;
