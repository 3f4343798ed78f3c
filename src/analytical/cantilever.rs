//! The uniform cantilever (clamped at `x = 0`, free at `x = L`, optional rigid tip body),
//! Timoshenko or Euler–Bernoulli: its natural frequencies (roots of the scaled frequency
//! determinant, isolated with the Wittrick–Williams count), the count itself, the static
//! tip deflection and the Timoshenko cut-off frequency.

use super::beam::{SegmentTheory as Theory, TipBody, UniformBeam};
use super::error::{finite, Result};
use super::euler_bernoulli::{cantilever_roots, euler_bernoulli_determinant};
use super::params::{frequency_scale, Params};
use super::root_counting::modes_below;
use super::roots::solve;
use super::timoshenko::timoshenko_determinant;

/// A uniform cantilever with an optional rigid tip body, checked: `x ∈ [0, L]`, clamped at
/// `x = 0`, the tip body ([`TipBody`]: mass `M_t` in kg, offset `c` in m, rotary inertia
/// `I_o` in kg·m²) at the free end `x = L` (module documentation: field equations, natural
/// boundary conditions, frequency equations).
///
/// ```
/// use smartbeam::analytical::{Cantilever, SegmentTheory, UniformBeam};
/// let beam = UniformBeam {
///     mass_per_length: 2.0,              // I₁ (kg/m)
///     rotary_inertia_per_length: 1e-6,   // I₃ (kg·m)
///     bending_stiffness: 40.0,           // EI (N·m²)
///     shear_stiffness: 4e6,              // kGA (N)
///     length: 0.5,                       // L (m)
/// };
/// let cantilever = Cantilever::new(SegmentTheory::Timoshenko, &beam, None)?;
/// let omega = cantilever.frequencies(3)?; // rad/s, ascending
/// assert_eq!(cantilever.modes_below(omega[1] * 1.001)?, 2);
/// # Ok::<(), smartbeam::analytical::AnalyticalError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cantilever {
    beam: UniformBeam,
    params: Params,
    /// `√(EI/(I₁L⁴))` (rad/s).
    scale: f64,
}

impl Cantilever {
    /// The cantilever `beam` under `theory`, with an optional `tip` body.
    ///
    /// Refused: `I₁` (kg/m), `EI` (N·m²) or `L` (m) not positive and finite; for
    /// Timoshenko, `kGA` (N) not positive (`∞` is allowed: a Rayleigh beam) or `I₃` (kg·m)
    /// negative or not finite (`0` is allowed: a shear beam); a tip body with a negative or
    /// non-finite mass or rotary inertia, or a non-finite offset. Euler–Bernoulli uses
    /// `I₁`, `EI` and `L` only.
    pub fn new(theory: Theory, beam: &UniformBeam, tip: Option<&TipBody>) -> Result<Self> {
        Ok(Cantilever {
            beam: *beam,
            params: Params::new(beam, tip, theory)?,
            scale: frequency_scale(beam),
        })
    }

    /// The beam theory.
    pub fn theory(&self) -> Theory {
        self.params.theory
    }

    /// The first `n` natural angular frequencies `ω` (rad/s), ascending: Huang's (1961)
    /// frequency equation generalised to the tip body (Timoshenko, valid below and above
    /// the cut-off [`Cantilever::cutoff_frequency`], where the second wave number becomes
    /// real), or its Euler–Bernoulli counterpart. No root is missed or duplicated.
    ///
    /// Roots `λ` of the scaled 4×4 frequency determinant (module documentation), isolated
    /// with the exact Wittrick–Williams count; `ω = λ² √(EI/(I₁L⁴))`.
    ///
    /// Refused (`TooManySegments`) only if `n` is so large that the count would need 10⁷
    /// segments or more (far beyond any practical `n`).
    pub fn frequencies(&self, n: usize) -> Result<Vec<f64>> {
        let p = &self.params;
        let roots = solve(n, |lam| modes_below(p, lam), |lam| determinant(p, lam))?;
        Ok(roots.into_iter().map(|l| l * l * self.scale).collect())
    }

    /// Number of natural frequencies strictly below `omega` (rad/s; its absolute value), by
    /// the Wittrick–Williams algorithm: exact up to rounding when `omega` is within
    /// rounding distance of a natural frequency.
    ///
    /// Refused: `omega` not finite, or so high that the count would need 10⁷ segments.
    pub fn modes_below(&self, omega: f64) -> Result<usize> {
        let omega = finite("omega", omega)?;
        modes_below(&self.params, (omega.abs() / self.scale).sqrt())
    }

    /// Static tip deflection (m, in the direction of the load) under a transverse tip force
    /// `P` = `load` (N): `P L³/(3EI) + P L/kGA` (Timoshenko: bending plus shear),
    /// `P L³/(3EI)` (Euler–Bernoulli). The tip body does not enter.
    ///
    /// Refused: `load` not finite.
    pub fn tip_deflection(&self, load: f64) -> Result<f64> {
        let load = finite("load", load)?;
        let beam = &self.beam;
        let l = beam.length;
        Ok(match self.params.theory {
            Theory::Timoshenko => {
                load * l.powi(3) / (3.0 * beam.bending_stiffness) + load * l / beam.shear_stiffness
            }
            Theory::EulerBernoulli => load * l.powi(3) / (3.0 * beam.bending_stiffness),
        })
    }

    /// Cut-off angular frequency `ω_c = √(kGA/I₃)` (rad/s) of the Timoshenko beam, above
    /// which both wave numbers are real; `∞` if `I₃ = 0` or `kGA = ∞`, and for
    /// Euler–Bernoulli.
    pub fn cutoff_frequency(&self) -> f64 {
        let beam = &self.beam;
        if self.params.theory == Theory::Timoshenko && beam.rotary_inertia_per_length > 0.0 {
            (beam.shear_stiffness / beam.rotary_inertia_per_length).sqrt()
        } else {
            f64::INFINITY
        }
    }

    /// The first `n` roots `βₙL` of `1 + cos βL cosh βL = 0` (1.875104, 4.694091, 7.854757,
    /// 10.995541, …), the Euler–Bernoulli cantilever's frequency parameters
    /// (`ω = (βL)² √(EI/(I₁L⁴))` without a tip body), to ~1e-14 relative.
    ///
    /// The `k`-th root lies in `((k−1)π, kπ)`, where `cos λ + 1/cosh λ` (the equation
    /// divided by `cosh λ`, which cannot overflow) changes sign exactly once; it is found by
    /// Brent's method to a few ulps.
    pub fn euler_bernoulli_roots(n: usize) -> Vec<f64> {
        cantilever_roots(n)
    }
}

/// Scaled frequency determinant `Δ(λ)` of the cantilever `p` (continuous, pole-free, zero
/// exactly at the natural frequencies).
pub(super) fn determinant(p: &Params, lam: f64) -> f64 {
    match p.theory {
        Theory::Timoshenko => timoshenko_determinant(p, lam),
        Theory::EulerBernoulli => euler_bernoulli_determinant(p, lam),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytical::error::AnalyticalError;
    use crate::analytical::root_counting::{mat2_inv, segment_stiffness};
    use crate::analytical::test_beams::{rect, BODY};

    #[test]
    fn static_tip_deflections() {
        // P L³/(3EI) (+ P L/kGA for Timoshenko), checked against the transfer-matrix
        // machinery at ω = 0 (flexibility of the whole beam as a single segment: w/L per
        // unit V = P L²/EI is 1/3 + s²), which exercises the shear/moment sign conventions.
        let beam = rect(4.0);
        let p = 1234.5;
        let deflection = |theory, beam: &UniformBeam| {
            let cantilever = Cantilever::new(theory, beam, None).unwrap();
            cantilever.tip_deflection(p).unwrap()
        };
        let eb = deflection(Theory::EulerBernoulli, &beam);
        let t = deflection(Theory::Timoshenko, &beam);
        let l = beam.length;
        assert!((eb / (p * l.powi(3) / (3.0 * beam.bending_stiffness)) - 1.0).abs() < 1e-15);
        assert!((t - eb - p * l / beam.shear_stiffness).abs() < 1e-15 * t);
        let params = Params::new(&beam, None, Theory::Timoshenko).unwrap();
        let (_, _, _, k22) = segment_stiffness(0.0, params.s2, params.r2).unwrap();
        let flexibility = mat2_inv(&k22);
        let w = flexibility[0][0] * p * l * l / beam.bending_stiffness * l;
        assert!((w / t - 1.0).abs() < 1e-12, "{w} vs {t}");
        let rigid = UniformBeam {
            shear_stiffness: f64::INFINITY,
            ..beam
        };
        assert_eq!(deflection(Theory::Timoshenko, &rigid), eb);
    }

    #[test]
    fn invalid_input_is_refused_with_its_rule() {
        let beam = UniformBeam {
            length: 0.0,
            ..rect(10.0)
        };
        let error = Cantilever::new(Theory::Timoshenko, &beam, None).unwrap_err();
        assert_eq!(
            error,
            AnalyticalError::NotPositive {
                quantity: "length",
                value: 0.0
            }
        );
        assert!(error
            .to_string()
            .starts_with("length must be positive and finite"));
        let tip = TipBody { mass: -1.0, ..BODY };
        let error = Cantilever::new(Theory::EulerBernoulli, &rect(10.0), Some(&tip)).unwrap_err();
        assert_eq!(
            error.to_string(),
            "tip mass must be non-negative and finite (got -1)"
        );
        let shear_free = UniformBeam {
            shear_stiffness: f64::NAN,
            ..rect(10.0)
        };
        assert!(matches!(
            Cantilever::new(Theory::Timoshenko, &shear_free, None),
            Err(AnalyticalError::ShearStiffness { .. })
        ));
        // Euler–Bernoulli does not use kGA.
        assert!(Cantilever::new(Theory::EulerBernoulli, &shear_free, None).is_ok());
        let cantilever = Cantilever::new(Theory::Timoshenko, &rect(10.0), Some(&BODY)).unwrap();
        assert_eq!(
            cantilever.modes_below(f64::NAN).unwrap_err().to_string(),
            "omega must be finite (got NaN)"
        );
        assert!(cantilever.tip_deflection(f64::INFINITY).is_err());
        assert!(matches!(
            cantilever.modes_below(1e30),
            Err(AnalyticalError::TooManySegments { .. })
        ));
    }
}
