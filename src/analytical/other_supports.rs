//! Closed forms for uniform beams with supports other than clamped–free: the sinusoidal
//! families (pinned and sliding ends, Euler–Bernoulli and Timoshenko) and the
//! Euler–Bernoulli clamped–clamped and free–free beams (`cos βL cosh βL = 1`).
//!
//! # Sinusoidal modes
//!
//! With pinned (`W = 0`, `M = EI φ′ = 0`) or sliding (`φ = 0`, `Q = kGA (W′ + φ) = 0`) ends,
//! the field equations of [`super`] are solved by `W = A sin kx`, `φ = B cos kx` (pinned at
//! `x = 0`) or `W = A cos kx`, `φ = B sin kx` (sliding at `x = 0`). Substituting either (with
//! `e^{iωt}`) gives the same 2×2 system
//!
//! ```text
//! (kGA k² − ω² I₁) A ± kGA k B = 0,   ± kGA k A + (EI k² + kGA − ω² I₃) B = 0,
//! ```
//!
//! whose determinant is the quadratic in `ω²`
//!
//! ```text
//! I₁ I₃ ω⁴ − (I₁ (EI k² + kGA) + I₃ kGA k²) ω² + EI kGA k⁴ = 0.
//! ```
//!
//! Its lower root is the bending and its upper root the thickness-shear spectrum; both
//! increase strictly with `k²` (at `T = 2 EI kGA k² / (I₁ EI + I₃ kGA)` the quadratic is
//! negative, so `T` separates the roots, and implicit differentiation gives `dω²/dk² > 0` on
//! both sides of it). The ends fix `k`:
//!
//! | supports        | `k`                  | `k = 0` mode                                   |
//! |-----------------|----------------------|-----------------------------------------------|
//! | pinned–pinned   | `nπ/L`, `n ≥ 1`      | `W = 0`, `φ` const: `ω_c = √(kGA/I₃)` (shear)  |
//! | sliding–sliding | `nπ/L`, `n ≥ 1`      | `W` const, `φ = 0`: `ω = 0` (rigid translation)|
//! | pinned–sliding  | `(n − ½)π/L`, `n ≥ 1`| none                                           |
//!
//! (The pinned–pinned `k = 0` mode is the uniform thickness-shear motion: the sections rotate
//! uniformly with the axis at rest, the shear force `kGA φ` is carried by the two supports.)
//! Euler–Bernoulli keeps the bending family `ω = k² √(EI/I₁)` only. The quadratic divided by
//! `kGA` has the coefficients below, and its roots are evaluated without cancellation,
//! `kGA = ∞` included:
//! `ω₋² = 2c/(b + √D)`, `ω₊² = (b + √D)/(2a)`, `a = I₁I₃/kGA`, `b = X + I₁ + Z`,
//! `c = EI k⁴`, `D = (X − Z)² + I₁ (I₁ + 2X + 2Z)`, `X = I₁ EI k²/kGA`, `Z = I₃ k²`.
//!
//! # Clamped–clamped and free–free (Euler–Bernoulli)
//!
//! Both have the frequency equation `cos βL cosh βL = 1` (free–free with the two rigid-body
//! modes `ω = 0` in addition), `ω = (βL)² √(EI/(I₁L⁴))`; Blevins (1979), Table 8-1:
//! `βL = 4.730041, 7.853205, 10.995608, 14.137165, 17.278760, …`.

use std::f64::consts::PI;

use super::roots::brent;
use super::{frequency_scale, Params, SegmentTheory, UniformBeam};
use crate::support::Support;

/// The first `n` nonzero roots `βL` of `cos βL cosh βL = 1` (4.730041, 7.853205, 10.995608,
/// …), the Euler–Bernoulli clamped–clamped and free–free frequency parameters, to a few ulps.
///
/// The `k`-th root lies in `(kπ, (k + 1)π)`, where `cos x − 1/cosh x` (the equation divided by
/// `cosh x`, which cannot overflow) changes sign exactly once (its only zero in `[0, π]` is
/// `x = 0`); it is found by Brent's method.
pub fn euler_bernoulli_clamped_clamped_roots(n: usize) -> Vec<f64> {
    let g = |x: f64| x.cos() - 1.0 / x.cosh();
    (1..=n)
        .map(|k| {
            let a = k as f64 * PI;
            let b = a + PI;
            brent(g, a, b, g(a), g(b))
        })
        .collect()
}

/// The first `n` natural angular frequencies `ω` (rad/s), ascending, of the uniform
/// Euler–Bernoulli clamped–clamped beam: `ω = (βL)² √(EI/(I₁L⁴))` with `βL` from
/// [`euler_bernoulli_clamped_clamped_roots`] (uses `I₁` in kg/m, `EI` in N·m², `L` in m).
///
/// # Panics
///
/// If `I₁`, `EI` or `L` is not positive and finite.
pub fn euler_bernoulli_clamped_clamped_frequencies(beam: &UniformBeam, n: usize) -> Vec<f64> {
    let _ = Params::new(beam, None, SegmentTheory::EulerBernoulli);
    let scale = frequency_scale(beam);
    euler_bernoulli_clamped_clamped_roots(n)
        .into_iter()
        .map(|x| x * x * scale)
        .collect()
}

/// The first `n` natural angular frequencies `ω` (rad/s), ascending, of the uniform
/// Euler–Bernoulli free–free beam: `0, 0` (rigid translation and rotation), then the
/// clamped–clamped values of [`euler_bernoulli_clamped_clamped_frequencies`].
///
/// # Panics
///
/// If `I₁`, `EI` or `L` is not positive and finite.
pub fn euler_bernoulli_free_free_frequencies(beam: &UniformBeam, n: usize) -> Vec<f64> {
    let mut omega = vec![0.0; n.min(2)];
    omega.extend(euler_bernoulli_clamped_clamped_frequencies(
        beam,
        n.saturating_sub(2),
    ));
    omega
}

/// The first `n` natural angular frequencies `ω` (rad/s) of the uniform Euler–Bernoulli
/// pinned–pinned (simply supported) beam, `ωₙ = (nπ/L)² √(EI/I₁)` (`I₁` kg/m, `EI` N·m²,
/// `L` m).
///
/// # Panics
///
/// If `I₁`, `EI` or `L` is not positive and finite.
pub fn euler_bernoulli_pinned_pinned_frequencies(beam: &UniformBeam, n: usize) -> Vec<f64> {
    sinusoidal(SegmentTheory::EulerBernoulli, beam, Family::PinnedPinned, n)
}

/// The first `n` natural angular frequencies `ω` (rad/s), ascending, of the uniform
/// Timoshenko pinned–pinned beam: the sorted union of the bending and thickness-shear
/// roots of [`timoshenko_wave_frequencies`] at `k = nπ/L`, `n ≥ 1`, and of the uniform
/// thickness-shear mode `ω_c = √(kGA/I₃)` (`k = 0`: `W = 0`, `φ` uniform, the shear force
/// `kGA φ` carried by the supports). Modes at infinite frequency (`I₃ = 0` or `kGA = ∞`) are
/// left out.
///
/// # Panics
///
/// If `I₁`, `EI` or `L` is not positive and finite, `kGA` is not positive, or `I₃` is
/// negative or not finite.
pub fn timoshenko_pinned_pinned_frequencies(beam: &UniformBeam, n: usize) -> Vec<f64> {
    sinusoidal(SegmentTheory::Timoshenko, beam, Family::PinnedPinned, n)
}

/// The two natural angular frequencies `(ω₋, ω₊)` (rad/s, `ω₋ < ω₊`; bending and
/// thickness shear) of the uniform Timoshenko beam for the mode shapes `W ∝ sin kx`,
/// `φ ∝ cos kx` (or `cos`/`sin`) of wave number `k` (rad/m): the roots of
/// `I₁I₃ω⁴ − (I₁(EI k² + kGA) + I₃ kGA k²) ω² + EI kGA k⁴ = 0` (`I₁` kg/m, `I₃` kg·m,
/// `EI` N·m², `kGA` N). `ω₊ = ∞` if `I₃ = 0` or `kGA = ∞`; `k = 0` gives `(0, √(kGA/I₃))`.
///
/// # Panics
///
/// As [`timoshenko_pinned_pinned_frequencies`], and if `k` is not finite.
pub fn timoshenko_wave_frequencies(beam: &UniformBeam, k: f64) -> (f64, f64) {
    assert!(k.is_finite(), "wave number must be finite");
    let _ = Params::new(beam, None, SegmentTheory::Timoshenko);
    wave_frequencies(beam, k)
}

/// The first `n` natural angular frequencies `ω` (rad/s), ascending, of a uniform beam whose
/// ends are each pinned or sliding; `None` for any other pair of supports.
///
/// The modes are sinusoids, `W ∝ sin kx`, `φ ∝ cos kx` (pinned at `x = 0`) or `W ∝ cos kx`,
/// `φ ∝ sin kx` (sliding at `x = 0`), with `k = nπ/L` (pinned–pinned, sliding–sliding) or
/// `(n − ½)π/L` (pinned–sliding, sliding–pinned), `n ≥ 1`, and the frequencies of each `k`
/// are those of [`timoshenko_wave_frequencies`] (Euler–Bernoulli: `k² √(EI/I₁)`). In
/// addition `k = 0` gives the rigid translation `0.0` of sliding–sliding and the Timoshenko
/// pinned–pinned thickness-shear mode `√(kGA/I₃)`. `I₁` kg/m, `I₃` kg·m, `EI` N·m², `kGA` N,
/// `L` m.
///
/// # Panics
///
/// As [`timoshenko_pinned_pinned_frequencies`] (Euler–Bernoulli: as
/// [`euler_bernoulli_pinned_pinned_frequencies`]).
pub fn sinusoidal_mode_frequencies(
    theory: SegmentTheory,
    beam: &UniformBeam,
    left: Support,
    right: Support,
    n: usize,
) -> Option<Vec<f64>> {
    let family = match (left, right) {
        (Support::Pinned, Support::Pinned) => Family::PinnedPinned,
        (Support::Sliding, Support::Sliding) => Family::SlidingSliding,
        (Support::Pinned, Support::Sliding) | (Support::Sliding, Support::Pinned) => {
            Family::PinnedSliding
        }
        _ => return None,
    };
    Some(sinusoidal(theory, beam, family, n))
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Family {
    PinnedPinned,
    SlidingSliding,
    PinnedSliding,
}

fn sinusoidal(theory: SegmentTheory, beam: &UniformBeam, family: Family, n: usize) -> Vec<f64> {
    let _ = Params::new(beam, None, theory);
    let offset = if family == Family::PinnedSliding {
        0.5
    } else {
        0.0
    };
    let mut omega = Vec::with_capacity(2 * n + 1);
    // Both families increase with k, so n wave numbers of each suffice for the lowest n.
    for j in 1..=n {
        let k = (j as f64 - offset) * PI / beam.length;
        match theory {
            SegmentTheory::EulerBernoulli => {
                omega.push(k * k * (beam.bending_stiffness / beam.mass_per_length).sqrt());
            }
            SegmentTheory::Timoshenko => {
                let (lower, upper) = wave_frequencies(beam, k);
                omega.push(lower);
                if upper.is_finite() {
                    omega.push(upper);
                }
            }
        }
    }
    match family {
        Family::SlidingSliding => omega.push(0.0),
        Family::PinnedPinned if theory == SegmentTheory::Timoshenko => {
            let upper = wave_frequencies(beam, 0.0).1;
            if upper.is_finite() {
                omega.push(upper);
            }
        }
        _ => {}
    }
    omega.sort_by(f64::total_cmp);
    omega.truncate(n);
    omega
}

/// `(ω₋, ω₊)` of [`timoshenko_wave_frequencies`] (validated beam).
fn wave_frequencies(beam: &UniformBeam, k: f64) -> (f64, f64) {
    let (i1, i3, ei) = (
        beam.mass_per_length,
        beam.rotary_inertia_per_length,
        beam.bending_stiffness,
    );
    let compliance = 1.0 / beam.shear_stiffness; // 0 for kGA = ∞
    let k2 = k * k;
    let x = i1 * ei * k2 * compliance;
    let z = i3 * k2;
    let a = i1 * i3 * compliance;
    let b = x + i1 + z;
    let c = ei * k2 * k2;
    let root = ((x - z).powi(2) + i1 * (i1 + 2.0 * x + 2.0 * z)).sqrt();
    let lower = (2.0 * c / (b + root)).sqrt();
    let upper = if a > 0.0 {
        ((b + root) / (2.0 * a)).sqrt()
    } else {
        f64::INFINITY
    };
    (lower, upper)
}
