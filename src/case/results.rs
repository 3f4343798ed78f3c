//! What the analyses of a case return: results that describe themselves ([`Described`]:
//! the numbers, the [`CaseSummary`] of the inputs, a one-word status) and the result types
//! of the analyses that are not the analysis layer's own.

use serde::Serialize;

use crate::analysis::closed_loop::{Stability, Verdict};
use crate::analysis::plant_modes::PlantModes;
use crate::analysis::response::{Calibration, Settling};
use crate::control::{ControlLaw, Gain};
use crate::dynamics::LoopDynamics;
use crate::element::Theory;
use crate::error::Result;
use crate::laminate::{Role, Section};
use crate::model::{Attachments, Segment, TipMass};
use crate::support::Support;

/// A result with the inputs that produced it and its status.
#[derive(Debug, Clone, Serialize)]
pub struct Described<T> {
    /// The case the result is of.
    pub case: CaseSummary,
    /// One word on the outcome: `ok` for section, statics and modes; the settling of a
    /// simulation (`settled`, `never`, `not_within_horizon`, `undecided`); the verdict of a
    /// stability analysis (`asymptotically_stable`, `marginal`, `unstable`, `undecided`).
    pub status: &'static str,
    /// The numbers.
    #[serde(flatten)]
    pub result: T,
}

impl<T> std::ops::Deref for Described<T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.result
    }
}

impl<T: Serialize> Described<T> {
    /// The result as pretty-printed JSON (what `--json` prints).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("results are plain data")
    }
}

/// One layer of the stack, as summarised.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LayerSummary {
    /// Material name.
    pub material: String,
    /// Thickness (m).
    pub thickness: f64,
    /// Role in the stack.
    pub role: Role,
}

/// The inputs of a result: what a reader needs to know which beam and controller it is of.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseSummary {
    /// The case file (or the name of a built-in or in-memory case).
    pub file: String,
    /// The overrides applied, each as `origin key=value` (`--set beam.elements=20`).
    pub overrides: Vec<String>,
    /// The element theory.
    pub theory: Theory,
    /// The control law.
    pub law: ControlLaw,
    /// The gain or how it is chosen (`fixed` or `calibrated` to a voltage limit).
    pub gain: Gain,
    /// The voltage clip (V) of a saturated controller.
    pub saturation: Option<f64>,
    /// `G_j / G` of each channel from a `control.gain` list (omitted: every channel at
    /// `G`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub channel_gain_ratios: Vec<f64>,
    /// The layers, bottom to top.
    pub stack: Vec<LayerSummary>,
    /// Width `b` (m).
    pub width: f64,
    /// Thickness `h` (m).
    pub thickness: f64,
    /// Length `L` (m).
    pub length: f64,
    /// `L/h`.
    pub aspect_ratio: f64,
    /// Number of elements.
    pub elements: usize,
    /// Support at `x = 0`.
    pub left: Support,
    /// Support at `x = L`.
    pub right: Support,
    /// The segments along the beam: laminate name, length (m), elements, patch (one
    /// segment of `[laminate]` for a uniform beam).
    pub segments: Vec<Segment>,
    /// The tip mass, if any.
    pub tip_mass: Option<TipMass>,
    /// Point masses and grounded springs along the beam.
    pub attachments: Attachments,
    /// The initial tip deflection `W(L,0)/L` (at `initial_position` when given).
    pub initial_tip_deflection_ratio: f64,
    /// `initial.position`: where the response starts and settles, as a fraction of `L`
    /// (omitted: the tip).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial_position: Option<f64>,
    /// The loop's regularisations (none: the paper's ideal loop).
    pub dynamics: LoopDynamics,
    /// The fingerprint of the resolved case ([`Case::fingerprint`](crate::Case::fingerprint)).
    pub fingerprint: String,
}

/// Section properties with the beam length that the sensor capacitances need.
#[derive(Debug, Clone, Serialize)]
pub struct SectionProperties {
    /// The section (eqs. 8–9, 14, 20): of `[laminate]`, or of the first segment's laminate.
    pub section: Section,
    /// A segmented beam's laminates, each once in the order the segments first use them
    /// (omitted for a uniform beam).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub laminates: Vec<NamedSection>,
    /// Length `L` (m).
    pub length: f64,
    /// Capacitance `C_s = ε33 b L / t_s` of each sensor layer (F).
    pub sensor_capacitances: Vec<f64>,
}

/// One named laminate's section.
#[derive(Debug, Clone, Serialize)]
pub struct NamedSection {
    /// Its name (`laminate` for `[laminate]`, else the `[laminates.NAME]`).
    pub name: String,
    /// Its section.
    pub section: Section,
}

/// A mode shape at the nodes, clamp included.
#[derive(Debug, Clone, Serialize)]
pub struct ModeShape {
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// Node positions `x` (m).
    pub x: Vec<f64>,
    /// Deflection `W(x)` (m per unit modal coordinate; `ΦᵀMΦ = I`).
    pub deflection: Vec<f64>,
    /// Rotation `φ(x)` (rad per unit modal coordinate).
    pub rotation: Vec<f64>,
}

/// The lowest natural frequencies, and their shapes when asked for.
#[derive(Debug, Clone, Serialize)]
pub struct Modes {
    /// Natural frequencies `f = ω/2π` (Hz), ascending.
    pub frequencies_hz: Vec<f64>,
    /// Angular frequencies `ω` (rad/s).
    pub angular_frequencies: Vec<f64>,
    /// Mass-normalised shapes of the same modes (empty when not asked for).
    pub mode_shapes: Vec<ModeShape>,
    /// Largest backward error of the shapes in the reduced eigenproblem (0 without shapes).
    pub max_residual: f64,
}

/// The gain a case's controller uses.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GainChoice {
    /// `G` (V s/(N m rad) per unit `J1`: `V = −G J1 φ̇`).
    pub gain: f64,
    /// The calibration that found it (`None` for a fixed gain).
    pub calibration: Option<Calibration>,
}

impl GainChoice {
    /// `plant` with the channel gain ratios of a per-channel calibration (as it is
    /// otherwise): the plant the gain `G` applies to.
    pub fn on(&self, plant: PlantModes) -> Result<PlantModes> {
        match &self.calibration {
            Some(c) if !c.channel_gain_ratios.is_empty() => {
                plant.with_gain_ratios(&c.channel_gain_ratios)
            }
            _ => Ok(plant),
        }
    }
}

/// A stability analysis at the case's gain.
#[derive(Debug, Clone, Serialize)]
pub struct StabilityRun {
    /// The gain and how it was found.
    #[serde(flatten)]
    pub gain: GainChoice,
    /// The eigenvalues and the verdict.
    #[serde(flatten)]
    pub stability: Stability,
}

impl std::ops::Deref for StabilityRun {
    type Target = Stability;
    fn deref(&self) -> &Stability {
        &self.stability
    }
}

/// The one word of a settling outcome.
pub fn settling_status(settling: Settling) -> &'static str {
    match settling {
        Settling::Settled => "settled",
        Settling::Never => "never",
        Settling::NotWithinHorizon => "not_within_horizon",
        Settling::Undecided => "undecided",
    }
}

/// The one word of a verdict.
pub fn verdict_status(verdict: Verdict) -> &'static str {
    match verdict {
        Verdict::AsymptoticallyStable => "asymptotically_stable",
        Verdict::Marginal => "marginal",
        Verdict::Unstable => "unstable",
        Verdict::Undecided => "undecided",
    }
}
