//! Lyapunov rate-feedback control laws (paper eqs. 17–21) and their gain settings.
//!
//! Both laws feed back a tip rate through the actuator pair, `M^a = J1 V` (eq. 20):
//!
//! ```text
//! Timoshenko (21b):       V = −G J1 dφ(L)/dt
//! Euler–Bernoulli (21a):  V = +G J1 dW′(L)/dt        (W′ from the element interpolation)
//! ```
//!
//! Written uniformly as `V = −G J1 (r · Δ′)` with the *feedback row* `r`: `r = e_φ(L)` for
//! the Timoshenko law, `r = −(row of W′(L))` for the Euler–Bernoulli law. The closed loop is
//!
//! ```text
//! M Δ″ + C Δ′ + K Δ = 0,   C = G J1² D rᵀ
//! ```
//!
//! On its own model each law is collocated (`r = D = e_φ(L)`): `C` is symmetric positive
//! semi-definite and `dF/dt = −G J1² (dφ(L)/dt)² ≤ 0` (eq. 19 with eq. 21), where `F` is the
//! mechanical energy (eq. 17). The Euler–Bernoulli law on a Timoshenko plant feeds back
//! `W′(L) = −φ(L) + γ(L)` (γ the last element's shear strain): `C` is not symmetric and the
//! loop may be unstable (the paper's Figure 5).
//!
//! On a beam of several patches ([`crate::model::Channel`]) each channel feeds back its own
//! patch's difference, `V_j = −G_j J1_j d/dt[φ(x_e) − φ(x_s)]` (21b) or
//! `V_j = +G_j J1_j d/dt[W′(x_e) − W′(x_s)]` (21a) ([`ControlLaw::channel_feedback_row`]);
//! for the paper's beam, one patch over `[0, L]` on a cantilever, these are the tip laws.
//!
//! The calibration of the gain to a voltage limit, a search over exact responses, is in
//! [`crate::analysis::response::calibration`].

mod states;

use serde::{Deserialize, Serialize};

pub use states::{AddedStates, StatesKind};

use crate::dynamics::Amplifier;
use crate::element::Theory;
use crate::error::{require_positive, Error, Quantity, Result};
use crate::model::{Channel, Model};

/// Which feedback law drives the actuators.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ControlLaw {
    /// No control: `V = 0`.
    None,
    /// Eq. 21b: `V = −G J1 dφ(L)/dt`.
    Timoshenko,
    /// Eq. 21a: `V = +G J1 dW′(L)/dt`.
    EulerBernoulli,
}

/// What a rate-feedback law measures on each channel's patch: the law is
/// `V_j = −G_j J1_j (r_j · Δ′)` with the row `r_j` of the measured quantity. The model and
/// the solvers ask a law only this ([`ControlLaw::measured`]), so a law that feeds back one
/// of these signals needs nothing of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Measured {
    /// Nothing (`V = 0`).
    Nothing,
    /// The rotation difference over the patch, `φ(x_e) − φ(x_s)` (rad; eq. 21b; `φ(L)` for
    /// the paper's beam).
    RotationDifference,
    /// Minus the slope difference over the patch, `−(W′(x_e) − W′(x_s))` (eq. 21a, whose
    /// `V = +G J1 dW′/dt`; `−W′(L)` for the paper's beam).
    NegatedSlopeDifference,
}

impl Measured {
    /// The measured row from a channel's rotation- and slope-difference rows (or their
    /// modal projections); `None` for nothing measured.
    pub fn row(self, rotation: &[f64], slope: &[f64]) -> Option<Vec<f64>> {
        match self {
            Measured::Nothing => None,
            Measured::RotationDifference => Some(rotation.to_vec()),
            Measured::NegatedSlopeDifference => Some(slope.iter().map(|c| -c).collect()),
        }
    }
}

impl ControlLaw {
    /// What the law measures on each channel.
    pub fn measured(self) -> Measured {
        match self {
            ControlLaw::None => Measured::Nothing,
            ControlLaw::Timoshenko => Measured::RotationDifference,
            ControlLaw::EulerBernoulli => Measured::NegatedSlopeDifference,
        }
    }

    /// The law designed on a model of `theory` (the paper's pairing).
    pub fn designed_for(theory: Theory) -> Self {
        match theory {
            Theory::Timoshenko => ControlLaw::Timoshenko,
            Theory::EulerBernoulli => ControlLaw::EulerBernoulli,
        }
    }

    /// The case-file spelling.
    pub fn key(self) -> &'static str {
        match self {
            ControlLaw::None => "none",
            ControlLaw::Timoshenko => "timoshenko",
            ControlLaw::EulerBernoulli => "euler-bernoulli",
        }
    }

    /// The feedback row `r` of `V = −G J1 (r · Δ′)` of the model's first channel; `None`
    /// for no control (zeros on a model without a channel).
    pub fn feedback_row(self, model: &Model) -> Option<Vec<f64>> {
        match model.channels.first() {
            Some(channel) => self.channel_feedback_row(channel),
            None => (self != ControlLaw::None).then(|| vec![0.0; model.dofs()]),
        }
    }

    /// The feedback row `r_j` of `V_j = −G_j J1_j (r_j · Δ′)` of one channel: the rotation
    /// difference `φ(x_e) − φ(x_s)` over the patch for eq. 21b, minus the slope difference
    /// `W′(x_e) − W′(x_s)` for eq. 21a (for the paper's beam: `φ(L)` and `−W′(L)`).
    pub fn channel_feedback_row(self, channel: &Channel) -> Option<Vec<f64>> {
        self.measured()
            .row(&channel.rotation_row, &channel.slope_row)
    }
}

/// A law as the closed loop sees it: what each channel measures ([`Measured`]) and the
/// states its feedback path adds to each channel ([`AddedStates`]; today the amplifier's
/// low-pass, [`crate::dynamics::Amplifier`]). The routes ask a law nothing else, so a law
/// that measures another signal or adds states of its own plugs in here: the dense route
/// takes any [`AddedStates`], the structured route the kinds its secular equation solves
/// ([`StatesKind`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Feedback {
    /// The law.
    pub law: ControlLaw,
    /// The states each channel's feedback path adds (`None`: the moment is the command).
    pub added_states: Option<AddedStates>,
}

impl Feedback {
    /// `law` through `amplifier` (`None`: an instantaneous amplifier, the paper's).
    pub fn new(law: ControlLaw, amplifier: Option<&Amplifier>) -> Self {
        Feedback {
            law,
            added_states: amplifier.map(AddedStates::low_pass),
        }
    }

    /// The number of states the feedback path adds to each channel.
    pub fn states_per_channel(&self) -> usize {
        self.added_states.as_ref().map_or(0, |s| s.order)
    }
}

impl std::fmt::Display for ControlLaw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            ControlLaw::None => "none",
            ControlLaw::Timoshenko => "Timoshenko (21b)",
            ControlLaw::EulerBernoulli => "Euler–Bernoulli (21a)",
        })
    }
}

/// How the gain `G` (V·s/(N·m·rad) per unit J1, i.e. `V = −G J1 φ̇`) is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Gain {
    /// A given gain `G ≥ 0`.
    Fixed(f64),
    /// The smallest gain whose peak `|V(t)|` over the response equals `voltage_limit` (V),
    /// as the paper chooses its gains (500 V).
    Calibrated {
        /// The voltage limit (V).
        voltage_limit: f64,
    },
    /// On a beam of several channels, a gain `G_j` per channel such that each channel's
    /// own peak `|V_j(t)|` equals `voltage_limit` (V) (`control.calibrate = "per-channel"`,
    /// [`crate::analysis::response::calibrate_with_modes`]); on a beam of one channel the same as
    /// [`Gain::Calibrated`].
    CalibratedPerChannel {
        /// The voltage limit (V) of every channel.
        voltage_limit: f64,
    },
}

impl Gain {
    /// The voltage limit a calibrated gain reaches (`None` for a fixed gain).
    pub fn voltage_limit(self) -> Option<f64> {
        match self {
            Gain::Fixed(_) => None,
            Gain::Calibrated { voltage_limit } | Gain::CalibratedPerChannel { voltage_limit } => {
                Some(voltage_limit)
            }
        }
    }

    /// Whether the gain is found by a calibration to a voltage limit.
    pub(crate) fn is_calibrated(self) -> bool {
        self.voltage_limit().is_some()
    }
}

/// A complete controller: law, gain and optional hard voltage clip.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Controller {
    /// The feedback law.
    pub law: ControlLaw,
    /// The gain or how to find it.
    pub gain: Gain,
    /// Clip the commanded voltage at ±this (V): the loop becomes nonlinear.
    pub saturation: Option<f64>,
}

impl Controller {
    /// This controller with its calibration done per channel (`control.calibrate =
    /// "per-channel"`): refused unless the gain is calibrated to a voltage limit.
    pub(crate) fn calibrated_per_channel(self) -> Result<Self> {
        if self.law == ControlLaw::None {
            return Err(Error::invalid(
                Quantity::Calibration,
                "law = \"none\" has no gain to calibrate: remove calibrate, or choose a law",
            ));
        }
        match self.gain {
            Gain::Calibrated { voltage_limit } | Gain::CalibratedPerChannel { voltage_limit } => {
                Ok(Controller {
                    gain: Gain::CalibratedPerChannel { voltage_limit },
                    ..self
                })
            }
            Gain::Fixed(_) => Err(Error::invalid(
                Quantity::Calibration,
                "\"per-channel\" calibrates every channel's gain to control.voltage_limit: \
                 give voltage_limit instead of gain (with a clip, saturate = true, the gain \
                 is given and nothing is calibrated)",
            )),
        }
    }

    /// Validates the combination (errors name [`Quantity::Gain`], [`Quantity::VoltageLimit`],
    /// [`Quantity::ControlLaw`], [`Quantity::Saturation`], [`Quantity::Controller`]).
    pub fn new(
        law: ControlLaw,
        gain: Option<f64>,
        voltage_limit: Option<f64>,
        saturate: bool,
    ) -> Result<Self> {
        if let Some(g) = gain {
            if !(g.is_finite() && g >= 0.0) {
                return Err(Error::invalid(
                    Quantity::Gain,
                    format!("must be a finite number ≥ 0 (got {g}); a negative gain pumps energy into the beam"),
                ));
            }
        }
        if let Some(limit) = voltage_limit {
            require_positive(Quantity::VoltageLimit, limit)?;
        }
        if law == ControlLaw::None {
            if gain.is_some() || voltage_limit.is_some() || saturate {
                return Err(Error::invalid(
                    Quantity::ControlLaw,
                    "law = \"none\" takes no gain, voltage_limit or saturate",
                ));
            }
            return Ok(Controller {
                law,
                gain: Gain::Fixed(0.0),
                saturation: None,
            });
        }
        match (gain, voltage_limit, saturate) {
            (Some(g), None, false) => Ok(Controller {
                law,
                gain: Gain::Fixed(g),
                saturation: None,
            }),
            (Some(g), Some(limit), true) => Ok(Controller {
                law,
                gain: Gain::Fixed(g),
                saturation: Some(limit),
            }),
            (None, Some(limit), false) => Ok(Controller {
                law,
                gain: Gain::Calibrated {
                    voltage_limit: limit,
                },
                saturation: None,
            }),
            (Some(_), Some(_), false) => Err(Error::invalid(
                Quantity::Gain,
                "give either `gain` or `voltage_limit` (which calibrates the gain to reach it), \
                 not both; to clip a given gain at the limit add `saturate = true`",
            )),
            (None, Some(_), true) => Err(Error::invalid(
                Quantity::Saturation,
                "saturation needs an explicit `gain`: a gain calibrated to the voltage limit \
                 never exceeds it, so the clip would do nothing",
            )),
            (_, None, true) => Err(Error::invalid(
                Quantity::Saturation,
                "saturate = true needs `voltage_limit`, the clip level (V)",
            )),
            (None, None, false) => Err(Error::invalid(
                Quantity::Controller,
                "give `gain` (G ≥ 0) or `voltage_limit` (V, to calibrate the gain)",
            )),
        }
    }
}
