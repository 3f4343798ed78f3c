//! Closed-form reference solutions for a uniform cantilever: static tip deflection and
//! natural frequencies, Timoshenko and Euler–Bernoulli, with an optional rigid tip body
//! ([`Cantilever`]). Also: the natural frequencies of a stepped beam (a chain of uniform
//! segments, any end supports, optional tip body; [`SteppedBeam`]) and closed forms for
//! uniform beams with other supports (pinned and sliding ends, Euler–Bernoulli
//! clamped–clamped and free–free; [`SupportedBeam`]).
//!
//! These are the analytical benchmarks against which the finite-element models are checked.
//! Everything is plain `f64` in SI units. The data ([`UniformBeam`], [`TipBody`],
//! [`SegmentTheory`]) are plain structs; a problem's constructor checks them and returns a
//! `Result` ([`AnalyticalError`] says which quantity broke which rule), and its methods give
//! the quantities:
//!
//! ```
//! use smartbeam::analytical::{Cantilever, SegmentTheory, TipBody, UniformBeam};
//! let beam = UniformBeam {
//!     mass_per_length: 2.0,              // I₁ (kg/m)
//!     rotary_inertia_per_length: 1e-6,   // I₃ (kg·m)
//!     bending_stiffness: 40.0,           // EI (N·m²)
//!     shear_stiffness: 4e6,              // kGA (N)
//!     length: 0.5,                       // L (m)
//! };
//! let tip = TipBody { mass: 0.1, offset: 0.01, rotary_inertia: 1e-5 }; // M_t, c, I_o
//! let cantilever = Cantilever::new(SegmentTheory::Timoshenko, &beam, Some(&tip))?;
//! let omega = cantilever.frequencies(4)?;           // ω₁ … ω₄ (rad/s)
//! let deflection = cantilever.tip_deflection(1.0)?; // under P = 1 N (m)
//! assert!(omega[0] > 0.0 && deflection > 0.0);
//! # Ok::<(), smartbeam::analytical::AnalyticalError>(())
//! ```
//!
//! # Conventions
//!
//! The beam lies along `x ∈ [0, L]`, clamped at `x = 0` and free at `x = L`. The unknowns
//! are the deflection `W(x, t)` and the section rotation `φ(x, t)` about `+y`, with axial
//! displacement `u = zφ`, so the shear strain is `γ = W′ + φ`; Euler–Bernoulli has `φ = −W′`.
//! `I₁` is the mass per length (kg/m), `I₃` the rotary inertia per length (kg·m), `EI` the
//! bending stiffness (N·m²), `kGA` the shear stiffness (N).
//!
//! ```text
//! Timoshenko:       I₁ W_tt − kGA (W″ + φ′) = 0
//!                   I₃ φ_tt − EI φ″ + kGA (W′ + φ) = 0
//! Euler–Bernoulli:  I₁ W_tt + EI W⁗ = 0
//! ```
//!
//! An optional rigid tip body ([`TipBody`]) has mass `M_t`, rotary inertia `I_o` about its own
//! centre, and its centre a distance `c` beyond the tip on the beam axis. A point of the body
//! at axial distance `c` from the tip section moves transversely by `W(L) − c φ(L)` (because
//! `u = zφ`, a positive `φ` tilts the section so that the axis beyond the tip goes down by
//! `cφ`; with `φ = −W′` this is `W(L) + c W′(L)`).
//!
//! # Natural boundary conditions at the free end (Hamilton's principle)
//!
//! Timoshenko. Kinetic and strain energy:
//!
//! ```text
//! T = ½∫₀ᴸ (I₁ W_t² + I₃ φ_t²) dx + ½ M_t (W_t(L) − c φ_t(L))² + ½ I_o φ_t(L)²
//! U = ½∫₀ᴸ (EI φ′² + kGA (W′ + φ)²) dx
//! ```
//!
//! With `γ = W′ + φ`, one integration by parts in `x` gives
//!
//! ```text
//! δU = [EI φ′ δφ + kGA γ δW]₀ᴸ − ∫₀ᴸ (kGA γ′ δW + (EI φ″ − kGA γ) δφ) dx
//! ```
//!
//! and one integration by parts in `t` (variations vanishing at `t₁`, `t₂`) gives
//!
//! ```text
//! ∫δT dt = −∫ { ∫₀ᴸ (I₁ W_tt δW + I₃ φ_tt δφ) dx
//!               + M_t (W_tt − c φ_tt)(L) · (δW(L) − c δφ(L)) + I_o φ_tt(L) δφ(L) } dt
//! ```
//!
//! `δ∫(T − U) dt = 0` for arbitrary `δW`, `δφ` in `(0, L)` returns the field equations above.
//! At `x = 0` the clamp prescribes `δW = δφ = 0`. At `x = L` the coefficients of the free
//! variations `δW(L)` and `δφ(L)` must vanish:
//!
//! ```text
//! δW(L):  kGA (W′ + φ)(L) = −M_t (W_tt − c φ_tt)(L)
//! δφ(L):  EI φ′(L)        =  M_t c (W_tt − c φ_tt)(L) − I_o φ_tt(L)
//! ```
//!
//! i.e. the shear force `Q = kGA γ` and bending moment `M = EI φ′` at the tip are the
//! inertia force and moment of the body. For harmonic motion `(W, φ) = (w(x), ψ(x)) e^{iωt}`:
//!
//! ```text
//! kGA (w′ + ψ)(L) = ω² M_t (w − c ψ)(L)
//! EI ψ′(L)        = −ω² M_t c (w − c ψ)(L) + ω² I_o ψ(L)
//! ```
//!
//! Euler–Bernoulli. `T = ½∫ I₁ W_t² dx + ½ M_t (W_t + c W′_t)²(L) + ½ I_o W′_t(L)²`,
//! `U = ½∫ EI W″² dx`, `δU = [EI W″ δW′ − EI W‴ δW]₀ᴸ + ∫ EI W⁗ δW dx`, hence
//!
//! ```text
//! δW(L):   EI W‴(L) =  M_t (W_tt + c W′_tt)(L)
//! δW′(L):  EI W″(L) = −M_t c (W_tt + c W′_tt)(L) − I_o W′_tt(L)
//! harmonic: EI w‴(L) = −ω² M_t (w + c w′)(L),
//!           EI w″(L) =  ω² [M_t c (w + c w′) + I_o w′](L)
//! ```
//!
//! (The same as the Timoshenko conditions with `φ = −W′`, `Q = −EI W‴`, `M = −EI W″`.) For
//! `c = I_o = 0` this is the classical tip mass condition `EI w‴(L) + ω² M_t w(L) = 0`,
//! `w″(L) = 0`.
//!
//! # Frequency equations
//!
//! Dimensionless groups (the notation of Huang 1961 and Han, Benaroya & Wei 1999):
//!
//! ```text
//! ξ = x/L,   λ⁴ = ω² I₁ L⁴ / EI   (so ω = λ² √(EI / (I₁ L⁴)))
//! s² = EI / (kGA L²)   (shear),   r² = I₃ / (I₁ L²)   (rotary inertia)
//! μ = M_t / (I₁ L),   ĉ = c / L,   ĵ = I_o / (I₁ L³)
//! ```
//!
//! For a rectangular section of thickness `h`, `r² = (h/L)²/12` and `s² = (E/kG) r²`.
//!
//! Euler–Bernoulli: `w = A cosh λξ + B sinh λξ + C cos λξ + D sin λξ`. The four boundary
//! conditions `w(0) = w′(0) = 0` and (with `′ = d/dξ`)
//!
//! ```text
//! w‴(1) + λ⁴ μ (w + ĉ w′)(1) = 0,   w″(1) − λ⁴ [μ ĉ (w + ĉ w′) + ĵ w′](1) = 0
//! ```
//!
//! give a 4×4 determinant; without a tip body it reduces to `1 + cos λ cosh λ = 0`, with a
//! point mass (`ĉ = ĵ = 0`) to
//! `1 + cos λ cosh λ + μ λ (cos λ sinh λ − sin λ cosh λ) = 0`.
//!
//! Timoshenko: `e^{kx}` solves the equations when `Q = (kL)²` satisfies
//!
//! ```text
//! Q² + λ⁴ (r² + s²) Q + λ⁴ (λ⁴ r² s² − 1) = 0,
//! discriminant λ⁸ (r² − s²)² + 4 λ⁴ > 0.
//! ```
//!
//! The roots are `Q_β = −b² < 0` (always; in fact `b ≥ λ`) and `Q_α`, which is `a² > 0` below
//! the cut-off `ω_c = √(kGA/I₃)` (`λ⁴ r² s² = 1`) and `−a′² < 0` above it, where the second
//! wave number becomes real and the solution is purely oscillatory. For each root, a function
//! `f(ξ)` with `f″ = Q f` generates the solution
//!
//! ```text
//! ψ = f,   w/L = R f′,   R = −1 / (λ⁴ s² + Q)
//! ```
//!
//! (`λ⁴s² + Q` never vanishes: `λ⁴s² + Q_α > 0 > λ⁴s² + Q_β`). With `w′ + ψ = (1 + RQ) f
//! = −R λ⁴ s² f`, the boundary conditions become, per basis function,
//!
//! ```text
//! clamp:  R f′(0) = 0,   f(0) = 0
//! shear:  −R f(1) − μ (R f′(1) − ĉ f(1)) = 0                 (divided by λ⁴ s² > 0)
//! moment: f′(1) + λ⁴ μ ĉ (R f′(1) − ĉ f(1)) − λ⁴ ĵ f(1) = 0
//! ```
//!
//! and the frequency equation is the 4×4 determinant of these rows over the four basis
//! functions. Without a tip body, eliminating the clamp rows analytically gives Huang's (1961)
//! equation (Han, Benaroya & Wei 1999, clamped–free Timoshenko), with `b_H = λ²`,
//! `b_H α = a`, `b_H β = b`:
//!
//! ```text
//! 2 + [b_H² (r² − s²)² + 2] cosh a cos b − b_H (r² + s²)/√(1 − b_H² r² s²) sinh a sin b = 0
//! ```
//!
//! and above the cut-off `cosh a → cos a′`, `sinh a/√(1 − b_H² r² s²) → sin a′/√(b_H² r² s² − 1)`.
//! That form has a pole at the cut-off and overflows with `cosh a`, so it is *not* what is
//! solved here; it is checked in the tests.
//!
//! # Numerics
//!
//! * Basis. The oscillatory pair is `cos bξ, sin bξ`. The `Q_α` pair is `e^{−aξ},
//!   e^{−a(1−ξ)}` when `a² > 1` (bounded on `[0, 1]`, so nothing overflows), and
//!   `cosh aξ, sinh(aξ)/a` — equivalently `cos a′ξ, sin(a′ξ)/a′` — when `a² ≤ 1`; the latter
//!   pair is an entire function of `Q_α` and passes smoothly through the cut-off `Q_α = 0`.
//!   The determinant is divided by `cosh a` (small-`a` pair) or by `a (1 + e^{−2a})`
//!   (exponential pair), which makes the two definitions identical (the exponential pair is
//!   the small-`a` pair times a matrix of determinant `2a e^{−a} > 0`). The resulting function
//!   `Δ(λ)` is continuous, has no poles (unlike Huang's form), is finite for every `λ > 0`,
//!   and vanishes exactly at the natural frequencies, so its sign changes are roots and
//!   nothing else. This plays the role of the usual "eliminate the clamp rows and divide by
//!   the cosh growth" 2×2 reduction, without the cancellation between `cosh` and `sinh`
//!   terms. The moment row is replaced by itself plus `λ⁴ĉ` times the shear row (moment
//!   balance about the body's centre; the determinant is unchanged), and rows are
//!   equilibrated before the pivoted elimination, which keeps heavy tip bodies accurate.
//! * Root counting. A sign scan alone can step over two close roots (above the cut-off the
//!   bending and thickness-shear families interleave and can nearly coincide). The number of
//!   natural frequencies below a trial `λ` is therefore computed with the Wittrick–Williams
//!   algorithm (Wittrick & Williams 1971): `J = J₀ + s{K}`, where `K` is the exact dynamic
//!   stiffness matrix of the beam cut into `N` equal segments (plus `−ω²` times the tip body
//!   mass matrix at the tip node), `s{K}` its number of negative eigenvalues (the negative
//!   eigenvalues of the 2×2 pivots of a block `LDLᵀ`, Sylvester's law of inertia), and `J₀`
//!   the number of clamped–clamped segment frequencies below `λ`. `N` is chosen so that a
//!   rigorous Rayleigh lower bound of the segment's clamped–clamped fundamental frequency
//!   exceeds `√2 ω`, hence `J₀ = 0` (see `segment_count`); `N` is rounded up to a prime and
//!   the elimination runs from the tip to the clamp, which keeps near-singular pivots away
//!   from the roots. The segment dynamic stiffness comes from the segment's transfer matrix,
//!   a 4×4 matrix exponential (balanced Taylor series with scaling and squaring), i.e. from a
//!   computation independent of the closed-form determinant. The count is exact except
//!   within its rounding noise of a root (observed ≲ 1e-10 relative).
//! * Root finding. Intervals `[a, b]` are bisected on the count until each holds exactly one
//!   natural frequency (`J(b) − J(a) = 1`) and `Δ` changes sign over it; then Brent's method
//!   converges to a few ulps. Close pairs are thus separated by bisection however close they
//!   are, and no root is missed or duplicated. Should the count and the sign of `Δ` disagree
//!   (an end point within the count's noise of a root), the interval shrinks to that point
//!   and the nearest sign change of `Δ` within `1e-7` relative is taken.
//!
//! # Code layout
//!
//! This file only declares and re-exports. `beam.rs` (the data: `UniformBeam`, `TipBody`,
//! `SegmentTheory`), `error.rs` (`AnalyticalError`), `params.rs` (the checks and the
//! dimensionless parameters shared by all), `cantilever.rs` (`Cantilever`: frequencies,
//! count, static tip deflection, cut-off), `euler_bernoulli.rs` and `timoshenko.rs` (each
//! theory's scaled determinant; Timoshenko also the wave numbers), `basis.rs` (the
//! determinants' basis functions and the 4×4 determinant), `root_counting.rs` (the
//! Wittrick–Williams count, for the cantilever and for a general chain of sub-segments),
//! `roots.rs` (root isolation and refinement, Brent), `stepped.rs` (`SteppedBeam`, with its
//! own documentation of the model and method), `other_supports.rs` (`SupportedBeam`: closed
//! forms for pinned, sliding, clamped–clamped and free–free uniform beams).
//!
//! # References
//!
//! * T. C. Huang, "The effect of rotatory inertia and of shear deformation on the frequency
//!   and normal mode equations of uniform beams with simple end conditions", J. Appl. Mech.
//!   28 (1961) 579–584.
//! * S. M. Han, H. Benaroya, T. Wei, "Dynamics of transversely vibrating beams using four
//!   engineering theories", J. Sound Vib. 225 (1999) 935–988.
//! * W. H. Wittrick, F. W. Williams, "A general algorithm for computing natural frequencies
//!   of elastic structures", Q. J. Mech. Appl. Math. 24 (1971) 263–284.
//! * P. A. A. Laura, J. L. Pombo, E. A. Susemihl, "A note on the vibrations of a clamped-free
//!   beam with a mass at the free end", J. Sound Vib. 37 (1974) 161–168.
//! * R. D. Blevins, *Formulas for Natural Frequency and Mode Shape* (1979), Table 8-1.

mod basis;
mod beam;
mod cantilever;
mod error;
mod euler_bernoulli;
mod other_supports;
mod params;
mod root_counting;
mod roots;
mod small_matrix;
mod stepped;
#[cfg(test)]
mod test_beams;
mod timoshenko;

pub use beam::{SegmentTheory, TipBody, UniformBeam};
pub use cantilever::Cantilever;
pub use error::AnalyticalError;
pub use other_supports::SupportedBeam;
pub use stepped::SteppedBeam;
