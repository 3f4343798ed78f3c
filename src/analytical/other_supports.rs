//! Closed forms for uniform beams with supports other than clamped–free ([`SupportedBeam`]):
//! the sinusoidal families (pinned and sliding ends, Euler–Bernoulli and Timoshenko) and the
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

use super::beam::{SegmentTheory, UniformBeam};
use super::error::{finite, AnalyticalError, Result};
use super::params::{frequency_scale, Params};
use super::roots::brent;
use crate::support::Support;

/// A uniform beam (no tip body) on supports whose natural frequencies have a closed form
/// (derivation in `src/analytical/other_supports.rs`): each end pinned or sliding
/// (Timoshenko or Euler–Bernoulli: sinusoidal modes), or Euler–Bernoulli clamped–clamped or
/// free–free (`cos βL cosh βL = 1`). Clamped–free is a [`Cantilever`](super::Cantilever);
/// any supports and steps, a [`SteppedBeam`](super::SteppedBeam).
///
/// ```
/// use smartbeam::analytical::{SegmentTheory, SupportedBeam, UniformBeam};
/// use smartbeam::support::Support;
/// let beam = UniformBeam {
///     mass_per_length: 2.0,              // I₁ (kg/m)
///     rotary_inertia_per_length: 1e-6,   // I₃ (kg·m)
///     bending_stiffness: 40.0,           // EI (N·m²)
///     shear_stiffness: 4e6,              // kGA (N)
///     length: 0.5,                       // L (m)
/// };
/// let eb = SupportedBeam::new(SegmentTheory::EulerBernoulli, &beam, Support::Pinned, Support::Pinned)?;
/// let omega = eb.frequencies(2); // (nπ/L)² √(EI/I₁), rad/s
/// assert!((omega[0] / ((std::f64::consts::PI / 0.5).powi(2) * 20f64.sqrt()) - 1.0).abs() < 1e-15);
/// # Ok::<(), smartbeam::analytical::AnalyticalError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportedBeam {
    theory: SegmentTheory,
    beam: UniformBeam,
    family: Family,
}

/// Which closed form.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Family {
    PinnedPinned,
    SlidingSliding,
    PinnedSliding,
    ClampedClamped,
    FreeFree,
}

impl SupportedBeam {
    /// The uniform `beam` under `theory`, supported by `left` at `x = 0` and `right` at
    /// `x = L`.
    ///
    /// Refused: the beam as in [`Cantilever::new`](super::Cantilever::new) (`I₁` in kg/m,
    /// `EI` in N·m², `L` in m positive and finite; Timoshenko `kGA` in N positive, `I₃` in
    /// kg·m non-negative and finite); supports without a closed form here
    /// (`NoClosedForm`).
    pub fn new(
        theory: SegmentTheory,
        beam: &UniformBeam,
        left: Support,
        right: Support,
    ) -> Result<Self> {
        Params::new(beam, None, theory)?;
        let family = match (theory, left, right) {
            (_, Support::Pinned, Support::Pinned) => Family::PinnedPinned,
            (_, Support::Sliding, Support::Sliding) => Family::SlidingSliding,
            (_, Support::Pinned, Support::Sliding) | (_, Support::Sliding, Support::Pinned) => {
                Family::PinnedSliding
            }
            (SegmentTheory::EulerBernoulli, Support::Clamped, Support::Clamped) => {
                Family::ClampedClamped
            }
            (SegmentTheory::EulerBernoulli, Support::Free, Support::Free) => Family::FreeFree,
            _ => {
                return Err(AnalyticalError::NoClosedForm {
                    theory,
                    left,
                    right,
                })
            }
        };
        Ok(SupportedBeam {
            theory,
            beam: *beam,
            family,
        })
    }

    /// The first `n` natural angular frequencies `ω` (rad/s), ascending.
    ///
    /// Pinned and sliding ends: the modes are sinusoids, `W ∝ sin kx`, `φ ∝ cos kx` (pinned
    /// at `x = 0`) or `W ∝ cos kx`, `φ ∝ sin kx` (sliding at `x = 0`), with `k = nπ/L`
    /// (pinned–pinned, sliding–sliding) or `(n − ½)π/L` (pinned–sliding, sliding–pinned),
    /// `n ≥ 1`, and the frequencies of each `k` are those of
    /// [`SupportedBeam::wave_frequencies`] (Euler–Bernoulli: `k² √(EI/I₁)`, so
    /// pinned–pinned `ωₙ = (nπ/L)² √(EI/I₁)`). In addition `k = 0` gives the rigid
    /// translation `0.0` of sliding–sliding and the Timoshenko pinned–pinned uniform
    /// thickness-shear mode `ω_c = √(kGA/I₃)` (`W = 0`, `φ` uniform, the shear force `kGA φ`
    /// carried by the supports). Modes at infinite frequency (`I₃ = 0` or `kGA = ∞`) are
    /// left out.
    ///
    /// Euler–Bernoulli clamped–clamped: `ω = (βL)² √(EI/(I₁L⁴))` with `βL` from
    /// [`SupportedBeam::clamped_clamped_roots`]; free–free: `0, 0` (rigid translation and
    /// rotation), then the clamped–clamped values.
    pub fn frequencies(&self, n: usize) -> Vec<f64> {
        match self.family {
            Family::ClampedClamped => self.clamped_clamped(n),
            Family::FreeFree => {
                let mut omega = vec![0.0; n.min(2)];
                omega.extend(self.clamped_clamped(n.saturating_sub(2)));
                omega
            }
            family => self.sinusoidal(family, n),
        }
    }

    /// The two natural angular frequencies `(ω₋, ω₊)` (rad/s, `ω₋ < ω₊`; bending and
    /// thickness shear) of the mode shapes `W ∝ sin kx`, `φ ∝ cos kx` (or `cos`/`sin`) of
    /// wave number `k` (rad/m), whatever the supports. Timoshenko: the roots of
    /// `I₁I₃ω⁴ − (I₁(EI k² + kGA) + I₃ kGA k²) ω² + EI kGA k⁴ = 0` (`I₁` kg/m, `I₃` kg·m,
    /// `EI` N·m², `kGA` N), `ω₊ = ∞` if `I₃ = 0` or `kGA = ∞`, `k = 0` gives
    /// `(0, √(kGA/I₃))`; Euler–Bernoulli: `(k² √(EI/I₁), ∞)`.
    ///
    /// Refused: `k` not finite.
    pub fn wave_frequencies(&self, k: f64) -> Result<(f64, f64)> {
        Ok(self.waves(finite("wave number", k)?))
    }

    /// The first `n` nonzero roots `βL` of `cos βL cosh βL = 1` (4.730041, 7.853205,
    /// 10.995608, …), the Euler–Bernoulli clamped–clamped and free–free frequency
    /// parameters, to a few ulps.
    ///
    /// The `k`-th root lies in `(kπ, (k + 1)π)`, where `cos x − 1/cosh x` (the equation
    /// divided by `cosh x`, which cannot overflow) changes sign exactly once (its only zero
    /// in `[0, π]` is `x = 0`); it is found by Brent's method.
    pub fn clamped_clamped_roots(n: usize) -> Vec<f64> {
        let g = |x: f64| x.cos() - 1.0 / x.cosh();
        (1..=n)
            .map(|k| {
                let a = k as f64 * PI;
                let b = a + PI;
                brent(g, a, b, g(a), g(b))
            })
            .collect()
    }

    fn clamped_clamped(&self, n: usize) -> Vec<f64> {
        let scale = frequency_scale(&self.beam);
        SupportedBeam::clamped_clamped_roots(n)
            .into_iter()
            .map(|x| x * x * scale)
            .collect()
    }

    fn sinusoidal(&self, family: Family, n: usize) -> Vec<f64> {
        let offset = if family == Family::PinnedSliding {
            0.5
        } else {
            0.0
        };
        let mut omega = Vec::with_capacity(2 * n + 1);
        // Both families increase with k, so n wave numbers of each suffice for the lowest n.
        for j in 1..=n {
            let k = (j as f64 - offset) * PI / self.beam.length;
            let (lower, upper) = self.waves(k);
            omega.push(lower);
            if upper.is_finite() {
                omega.push(upper);
            }
        }
        match family {
            Family::SlidingSliding => omega.push(0.0),
            Family::PinnedPinned => {
                // Timoshenko's uniform thickness-shear mode (Euler–Bernoulli: none, ∞).
                let upper = self.waves(0.0).1;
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

    /// `(ω₋, ω₊)` of [`SupportedBeam::wave_frequencies`] for a finite `k`.
    fn waves(&self, k: f64) -> (f64, f64) {
        let beam = &self.beam;
        match self.theory {
            SegmentTheory::EulerBernoulli => (
                k * k * (beam.bending_stiffness / beam.mass_per_length).sqrt(),
                f64::INFINITY,
            ),
            SegmentTheory::Timoshenko => wave_pair(beam, k),
        }
    }
}

/// `(ω₋, ω₊)` of the Timoshenko beam (this file's documentation: the quadratic divided by
/// `kGA`, roots without cancellation, `kGA = ∞` included).
fn wave_pair(beam: &UniformBeam, k: f64) -> (f64, f64) {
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
