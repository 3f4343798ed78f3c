//! The loop's physical regularisations: what a real beam and a real amplifier add to the
//! paper's ideal loop (undamped structure, instantaneous voltage, every mode of the mesh).
//!
//! - [`Damping`]: structural damping, modal (`ζ` for every mode) or Rayleigh
//!   (`C = αM + βK`, i.e. `ζₖ = α/(2ωₖ) + βωₖ/2`, diagonal in the undamped modes). Case
//!   keys `[damping] modal_ratio` or `[damping] rayleigh = [α, β]`.
//! - [`Amplifier`]: the bandwidth of the actuator's amplifier, a low-pass between the
//!   commanded voltage `V_cmd = −G J1 (r·Δ′)` and the applied one: first order
//!   `τ V′ + V = V_cmd`, `τ = 1/(2π f_c)`, or a second-order Butterworth
//!   `V″ + √2 ω_c V′ + ω_c² V = ω_c² V_cmd`, `ω_c = 2π f_c`. Case keys
//!   `[control] bandwidth` (Hz) and `[control] filter_order` (1 or 2).
//! - [`Truncation`]: the control designer's reduced-order model, the loop on the plant
//!   modes up to a frequency (`[beam] max_frequency`, Hz) or on the first `N`
//!   (`[beam] modes`).
//!
//! They are part of the exact closed loop ([`crate::analysis::closed_loop`]): its
//! eigenvalues, stability verdict and response. None of them is in the paper.

use serde::Serialize;

use crate::error::{Error, Quantity, Result};
use crate::text::text_number;

/// Structural damping, diagonal in the undamped plant modes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Damping {
    /// No structural damping (the paper).
    #[default]
    None,
    /// The same damping ratio `ζ` for every mode.
    Modal {
        /// `ζ` (dimensionless).
        ratio: f64,
    },
    /// Rayleigh damping `C = αM + βK`.
    Rayleigh {
        /// `α` (1/s).
        alpha: f64,
        /// `β` (s).
        beta: f64,
    },
}

impl Damping {
    /// The damping ratio `ζₖ` of a mode of natural frequency `omega` (rad/s): `ζ`, or
    /// Rayleigh's `α/(2ω) + βω/2`.
    pub fn ratio(&self, omega: f64) -> f64 {
        match *self {
            Damping::None => 0.0,
            Damping::Modal { ratio } => ratio,
            Damping::Rayleigh { alpha, beta } => alpha / (2.0 * omega) + beta * omega / 2.0,
        }
    }

    /// Whether it damps anything.
    pub fn is_none(&self) -> bool {
        match *self {
            Damping::None => true,
            Damping::Modal { ratio } => ratio == 0.0,
            Damping::Rayleigh { alpha, beta } => alpha == 0.0 && beta == 0.0,
        }
    }

    /// Checks the values ([`Quantity::ModalDampingRatio`], [`Quantity::RayleighMass`],
    /// [`Quantity::RayleighStiffness`]).
    pub fn validate(&self) -> Result<()> {
        let check = |key: Quantity, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(Error::invalid(key, "must be finite and ≥ 0"))
            }
        };
        match *self {
            Damping::None => Ok(()),
            Damping::Modal { ratio } => check(Quantity::ModalDampingRatio, ratio),
            Damping::Rayleigh { alpha, beta } => {
                check(Quantity::RayleighMass, alpha)?;
                check(Quantity::RayleighStiffness, beta)
            }
        }
    }

    /// A short description (`ζ = 0.01`, `Rayleigh α = 10 1/s, β = 1e-8 s`).
    pub fn describe(&self) -> String {
        match *self {
            Damping::None => "undamped".into(),
            Damping::Modal { ratio } => {
                format!("modal damping ζ = {} %", text_number(100.0 * ratio))
            }
            Damping::Rayleigh { alpha, beta } => {
                format!(
                    "Rayleigh damping α = {} 1/s, β = {beta:.4e} s",
                    text_number(alpha)
                )
            }
        }
    }
}

/// The amplifier's low-pass between the commanded and the applied voltage.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Amplifier {
    /// Cut-off (−3 dB) frequency `f_c` (Hz).
    pub bandwidth: f64,
    /// 1: first order `τV′ + V = V_cmd`; 2: Butterworth.
    pub order: u8,
}

impl Amplifier {
    /// `ω_c = 2π f_c` (rad/s).
    pub(crate) fn angular_cutoff(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.bandwidth
    }

    /// Checks the values ([`Quantity::AmplifierBandwidth`], [`Quantity::FilterOrder`]).
    pub fn validate(&self) -> Result<()> {
        if !(self.bandwidth.is_finite() && self.bandwidth > 0.0) {
            return Err(Error::invalid(
                Quantity::AmplifierBandwidth,
                "must be a finite frequency > 0 (Hz)",
            ));
        }
        if !(1..=2).contains(&self.order) {
            return Err(Error::invalid(
                Quantity::FilterOrder,
                "must be 1 (first-order low-pass) or 2 (Butterworth)",
            ));
        }
        Ok(())
    }

    /// The monic denominator's poles of `H(λ) = c / Π(λ − hⱼ)` (1/s) and `c`:
    /// `−ω_c` and `ω_c`, or `ω_c(−1 ± i)/√2` and `ω_c²`.
    pub fn poles(&self) -> (Vec<faer::c64>, f64) {
        let w = self.angular_cutoff();
        match self.order {
            1 => (vec![faer::c64::new(-w, 0.0)], w),
            _ => {
                let r = w * std::f64::consts::FRAC_1_SQRT_2;
                (vec![faer::c64::new(-r, r), faer::c64::new(-r, -r)], w * w)
            }
        }
    }

    /// A short description.
    pub fn describe(&self) -> String {
        let kind = if self.order == 1 {
            "first-order"
        } else {
            "Butterworth"
        };
        format!(
            "{kind} amplifier, f_c = {} kHz",
            text_number(self.bandwidth / 1e3)
        )
    }
}

/// Which plant modes the loop keeps.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind", content = "value")]
pub enum Truncation {
    /// Every mode of the mesh (the exact model).
    #[default]
    All,
    /// The modes with `ωₖ/2π ≤` this frequency (Hz).
    MaxFrequency(f64),
    /// The first `N` modes.
    Modes(usize),
}

impl Truncation {
    /// How many of the ascending frequencies `omegas` (rad/s) are kept.
    pub fn kept(&self, omegas: &[f64]) -> usize {
        match *self {
            Truncation::All => omegas.len(),
            Truncation::MaxFrequency(hz) => {
                let limit = 2.0 * std::f64::consts::PI * hz;
                omegas.iter().take_while(|w| **w <= limit).count()
            }
            Truncation::Modes(n) => n.min(omegas.len()),
        }
    }

    /// Checks the values ([`Quantity::MaxFrequency`], [`Quantity::ModeCount`]).
    pub fn validate(&self) -> Result<()> {
        match *self {
            Truncation::All => Ok(()),
            Truncation::MaxFrequency(hz) if hz.is_finite() && hz > 0.0 => Ok(()),
            Truncation::MaxFrequency(_) => Err(Error::invalid(
                Quantity::MaxFrequency,
                "must be a finite frequency > 0 (Hz)",
            )),
            Truncation::Modes(0) => Err(Error::invalid(Quantity::ModeCount, "must be at least 1")),
            Truncation::Modes(_) => Ok(()),
        }
    }

    /// A short description.
    pub fn describe(&self) -> String {
        match *self {
            Truncation::All => "every mode".into(),
            Truncation::MaxFrequency(hz) => format!("modes up to {} kHz", text_number(hz / 1e3)),
            Truncation::Modes(n) => format!("the first {n} modes"),
        }
    }
}

/// Everything the loop has beyond the paper's ideal one.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct LoopDynamics {
    /// Structural damping.
    pub damping: Damping,
    /// The amplifier's bandwidth (`None`: instantaneous, the paper).
    pub amplifier: Option<Amplifier>,
    /// The modes kept.
    pub truncation: Truncation,
}

impl LoopDynamics {
    /// Whether the loop is the paper's (no damping, no filter, every mode).
    pub(crate) fn is_ideal(&self) -> bool {
        self.damping.is_none() && self.amplifier.is_none() && self.truncation == Truncation::All
    }

    /// Checks every value.
    pub fn validate(&self) -> Result<()> {
        self.damping.validate()?;
        if let Some(a) = &self.amplifier {
            a.validate()?;
        }
        self.truncation.validate()
    }

    /// A short description ("ideal" for the paper's loop).
    pub fn describe(&self) -> String {
        if self.is_ideal() {
            return "ideal (undamped, instantaneous amplifier, every mode)".into();
        }
        let mut parts = Vec::new();
        if !self.damping.is_none() {
            parts.push(self.damping.describe());
        }
        if let Some(a) = &self.amplifier {
            parts.push(a.describe());
        }
        if self.truncation != Truncation::All {
            parts.push(self.truncation.describe());
        }
        parts.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rayleigh_ratio_is_the_closed_form() {
        let d = Damping::Rayleigh {
            alpha: 30.0,
            beta: 2e-7,
        };
        for omega in [10.0, 1e3, 1e5, 1e7] {
            let expected = 30.0 / (2.0 * omega) + 2e-7 * omega / 2.0;
            assert_eq!(d.ratio(omega), expected);
        }
        assert_eq!(Damping::Modal { ratio: 0.01 }.ratio(123.0), 0.01);
    }

    #[test]
    fn truncation_counts_the_modes_kept() {
        let two_pi = 2.0 * std::f64::consts::PI;
        let omegas: Vec<f64> = [100.0, 200.0, 300.0].iter().map(|f| f * two_pi).collect();
        assert_eq!(Truncation::MaxFrequency(250.0).kept(&omegas), 2);
        assert_eq!(Truncation::MaxFrequency(300.0).kept(&omegas), 3);
        assert_eq!(Truncation::Modes(5).kept(&omegas), 3);
        assert_eq!(Truncation::All.kept(&omegas), 3);
        assert!(Truncation::Modes(0).validate().is_err());
        assert!(Amplifier {
            bandwidth: 1e4,
            order: 3
        }
        .validate()
        .is_err());
    }
}
