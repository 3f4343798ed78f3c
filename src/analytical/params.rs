//! The checks of a beam and a tip body, and the dimensionless parameters of the module
//! documentation (`s²`, `r²`, `μ`, `ĉ`, `ĵ`) that every closed form is computed from.

use super::beam::{SegmentTheory as Theory, TipBody, UniformBeam};
use super::error::{finite, non_negative, positive, AnalyticalError, Result};

/// Dimensionless parameters (module documentation): `s²`, `r²`, `μ`, `ĉ`, `ĵ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Params {
    pub(super) theory: Theory,
    pub(super) s2: f64,
    pub(super) r2: f64,
    pub(super) mu: f64,
    pub(super) c: f64,
    pub(super) j: f64,
}

impl Params {
    /// Checks `beam` (`I₁`, `EI`, `L` positive and finite; Timoshenko also `kGA` positive,
    /// `∞` allowed, and `I₃` non-negative and finite) and `tip` ([`check_tip`]), then scales.
    pub(super) fn new(beam: &UniformBeam, tip: Option<&TipBody>, theory: Theory) -> Result<Self> {
        positive("mass per length", beam.mass_per_length)?;
        positive("bending stiffness", beam.bending_stiffness)?;
        let l = positive("length", beam.length)?;
        let (s2, r2) = match theory {
            Theory::EulerBernoulli => (0.0, 0.0),
            Theory::Timoshenko => {
                if beam.shear_stiffness.is_nan() || beam.shear_stiffness <= 0.0 {
                    return Err(AnalyticalError::ShearStiffness {
                        value: beam.shear_stiffness,
                    });
                }
                non_negative("rotary inertia per length", beam.rotary_inertia_per_length)?;
                (
                    beam.bending_stiffness / (beam.shear_stiffness * l * l),
                    beam.rotary_inertia_per_length / (beam.mass_per_length * l * l),
                )
            }
        };
        let (mu, c, j) = match tip {
            None => (0.0, 0.0, 0.0),
            Some(t) => {
                check_tip(t)?;
                let m1l = beam.mass_per_length * l;
                (t.mass / m1l, t.offset / l, t.rotary_inertia / (m1l * l * l))
            }
        };
        Ok(Params {
            theory,
            s2,
            r2,
            mu,
            c,
            j,
        })
    }
}

/// Checks a tip body: mass `M_t` and rotary inertia `I_o` non-negative and finite, offset
/// `c` finite.
pub(super) fn check_tip(tip: &TipBody) -> Result<()> {
    non_negative("tip mass", tip.mass)?;
    non_negative("tip rotary inertia", tip.rotary_inertia)?;
    finite("tip offset", tip.offset)?;
    Ok(())
}

/// `√(EI/(I₁L⁴))` (rad/s), so that `ω = λ²` times this.
pub(super) fn frequency_scale(beam: &UniformBeam) -> f64 {
    (beam.bending_stiffness / beam.mass_per_length).sqrt() / (beam.length * beam.length)
}
