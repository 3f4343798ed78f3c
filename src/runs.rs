//! One-call analyses of a case, and results that describe themselves.
//!
//! ```no_run
//! # fn main() -> smartbeam::Result<()> {
//! let case = smartbeam::Case::load("cases/paper.toml")?;
//! let run = case.simulate()?;
//! println!("G = {}, settles in {:?} s", run.gain, run.settling_time);
//! # Ok(()) }
//! ```
//!
//! Every analysis returns a [`Described`] result: the numbers ([`Described::result`],
//! reachable directly through `Deref`), the inputs that produced them
//! ([`Described::case`], a [`CaseSummary`]) and a one-word [`Described::status`]. The
//! command line's `--json` and the Python module are `serde_json` of these structs.

use std::path::Path;

use serde::Serialize;

use crate::analysis::closed_loop::{ClosedLoop, Stability, Verdict};
use crate::analysis::modal::modal;
use crate::analysis::plant_modes::PlantModes;
use crate::analysis::response::{
    calibrate_each_channel_with_modes, calibrate_gain_with_modes, plant_modes, simulate,
    simulate_into, with_calibration_hint, Calibration, HistorySink, Settling, Simulation,
};
use crate::analysis::state_space::{self, Coordinates, LoopKind, StateSpace};
use crate::analysis::statics::{solve_static, StaticLoad, StaticResult};
use crate::case::{self, Case};
use crate::control::{ControlLaw, Gain};
use crate::dynamics::LoopDynamics;
use crate::element::Theory;
use crate::error::{Error, Result};
use crate::laminate::{Role, Section};
use crate::model::{Attachments, Model, Segment, TipMass};
use crate::support::Support;

/// The paper's case file (`cases/paper.toml`), built into the library.
pub const PAPER_CASE_TEXT: &str = include_str!("../cases/paper.toml");

/// The name the built-in paper case carries in messages.
pub const PAPER_CASE_NAME: &str = "cases/paper.toml (built in)";

/// The paper's beam: five layers PVF2/PZT/Al/PZT/PVF2, `L/h = 10`, Timoshenko elements,
/// the aluminium tip sphere, the Timoshenko law calibrated to 500 V.
///
/// ```
/// let case = smartbeam::paper_case();
/// assert_eq!(case.beam.elements, 10);
/// ```
pub fn paper_case() -> Case {
    case::parse(PAPER_CASE_TEXT, Path::new(PAPER_CASE_NAME), &[])
        .expect("the built-in paper case is valid (tested)")
}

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
    /// The fingerprint of the resolved case ([`Case::fingerprint`]).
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

impl Case {
    /// Reads and validates a case file (no overrides; see [`crate::case::load`]).
    pub fn load(path: impl AsRef<Path>) -> Result<Case> {
        case::load(path.as_ref(), &[])
    }

    /// Validates a case given as TOML text; `name` stands for the file in messages.
    pub fn from_toml(text: &str, name: &str) -> Result<Case> {
        case::parse(text, Path::new(name), &[])
    }

    /// The same case with `key=value` overrides applied (`beam.aspect_ratio=12`), named
    /// `origin` in messages (the command line's is `--set`).
    pub fn with_set(&self, origin: &str, overrides: &[String]) -> Result<Case> {
        self.with_overrides_from(origin, overrides)
    }

    /// What a result of this case carries of it.
    pub fn summary(&self) -> CaseSummary {
        CaseSummary {
            file: self.file.display().to_string(),
            overrides: self
                .layers
                .iter()
                .flat_map(|l| l.sets.iter().map(move |s| format!("{} {s}", l.origin)))
                .collect(),
            theory: self.beam.theory,
            law: self.controller.law,
            gain: self.controller.gain,
            saturation: self.controller.saturation,
            channel_gain_ratios: self.channel_gain_ratios.clone(),
            stack: self
                .laminate
                .layers
                .iter()
                .map(|l| LayerSummary {
                    material: l.material.name.clone(),
                    thickness: l.thickness,
                    role: l.role,
                })
                .collect(),
            width: self.section.width,
            thickness: self.section.thickness,
            length: self.beam.length,
            aspect_ratio: self.aspect_ratio,
            elements: self.beam.elements,
            left: self.layout.left,
            right: self.layout.right,
            segments: self.layout.segments.clone(),
            tip_mass: self.tip_mass,
            attachments: self.attachments.clone(),
            initial_tip_deflection_ratio: self.response.tip_deflection_ratio,
            initial_position: self.initial_position,
            dynamics: self.response.dynamics,
            fingerprint: self.fingerprint(),
        }
    }

    fn described<T>(&self, status: &'static str, result: T) -> Described<T> {
        Described {
            case: self.summary(),
            status,
            result,
        }
    }

    /// Section properties (eqs. 8–9, 14, 20) and the sensors' capacitances.
    pub fn section_properties(&self) -> Described<SectionProperties> {
        let length = self.beam.length;
        let mut laminates: Vec<NamedSection> = Vec::new();
        if self.layout.segments.len() > 1 {
            for segment in &self.layout.segments {
                if !laminates.iter().any(|l| l.name == segment.laminate) {
                    laminates.push(NamedSection {
                        name: segment.laminate.clone(),
                        section: segment.section.clone(),
                    });
                }
            }
        }
        let result = SectionProperties {
            section: self.section.clone(),
            laminates,
            length,
            sensor_capacitances: self
                .section
                .sensors
                .iter()
                .map(|k| k.capacitance_per_length * length)
                .collect(),
        };
        self.described("ok", result)
    }

    /// The lowest `modes` natural frequencies with their mass-normalised shapes (the dense
    /// route, O(n³): frequencies and shapes from one dense eigen-decomposition);
    /// [`Case::frequencies`] without shapes is the banded route, O(n² b). The two agree to
    /// rounding, not bit for bit.
    pub fn modal(&self, modes: usize) -> Result<Described<Modes>> {
        self.modes_with(modes, true)
    }

    /// The lowest `modes` natural frequencies, without shapes.
    pub fn frequencies(&self, modes: usize) -> Result<Described<Modes>> {
        self.modes_with(modes, false)
    }

    fn modes_with(&self, modes: usize, shapes: bool) -> Result<Described<Modes>> {
        if modes == 0 {
            return Err(Error::invalid(
                "modes",
                "must be at least 1 (the number of modes to report)",
            ));
        }
        if shapes {
            self.check(crate::budget::Work::ModeShapes)?;
        }
        let model = self.model()?;
        let modes = modes.min(model.dofs());
        let found = modal(&model, if shapes { modes } else { 0 })?;
        let x = model.node_positions();
        let mode_shapes = found
            .mode_shapes
            .iter()
            .enumerate()
            .map(|(k, shape)| {
                let (deflection, rotation) = model.nodal_values(shape).into_iter().unzip();
                ModeShape {
                    frequency_hz: found.frequencies_hz[k],
                    x: x.clone(),
                    deflection,
                    rotation,
                }
            })
            .collect();
        let result = Modes {
            frequencies_hz: found.frequencies_hz[..modes].to_vec(),
            angular_frequencies: found.angular_frequencies[..modes].to_vec(),
            mode_shapes,
            max_residual: found.max_residual,
        };
        Ok(self.described("ok", result))
    }

    /// Every channel's voltage from `(channel, volts)` pairs, the channel by its number
    /// (from 1 at `x = 0`) or its name (the patch, or `segments[i]`); channels not named get
    /// 0 V. Errors (an unknown or repeated channel) name `key` (the CLI's `--voltage`).
    pub fn channel_voltages(&self, pairs: &[(String, f64)], key: &str) -> Result<Vec<f64>> {
        let model = self.model()?;
        let mut voltages = vec![0.0; model.channels.len()];
        let mut given = std::collections::BTreeSet::new();
        for (channel, value) in pairs {
            let channel = channel.trim();
            let index = match channel.parse::<usize>() {
                Ok(j) if (1..=voltages.len()).contains(&j) => j - 1,
                _ => model
                    .channels
                    .iter()
                    .position(|c| c.name == channel)
                    .ok_or_else(|| {
                        Error::invalid(
                            key,
                            format!(
                                "no channel `{channel}`; the beam's channels are {}",
                                model.channel_names()
                            ),
                        )
                    })?,
            };
            if !given.insert(index) {
                return Err(Error::invalid(
                    key,
                    format!(
                        "channel {} ({}) is given twice",
                        index + 1,
                        model.channels[index].name
                    ),
                ));
            }
            voltages[index] = *value;
        }
        Ok(voltages)
    }

    /// The static response to a tip load or an actuator voltage.
    pub fn statics(&self, load: StaticLoad) -> Result<Described<StaticResult>> {
        let model = self.model()?;
        let voltage = matches!(
            load,
            StaticLoad::Voltage(_) | StaticLoad::ChannelVoltages(_)
        );
        if voltage
            && model
                .channels
                .iter()
                .all(|c| c.actuation_coefficient == 0.0)
        {
            return Err(Error::invalid(
                "voltage",
                "the laminate has no actuator layers (J1 = 0): a voltage does nothing; give a \
                 symmetric pair of layers with role = \"actuator\" and a piezoelectric \
                 material, or apply a tip load",
            ));
        }
        // Errors about the load itself name the load (the CLI's flags), not the case file.
        let result = solve_static(&model, load).map_err(|e| match &e {
            Error::Invalid { key, .. }
                if key.starts_with("voltage") || key.starts_with("load.") || key == "tip_load" =>
            {
                e
            }
            _ => self.locate(e),
        })?;
        Ok(self.described("ok", result))
    }

    /// The closed-loop response from the paper's initial condition, its histories kept
    /// (see [`Case::simulate_into`] to stream them or to skip them).
    pub fn simulate(&self) -> Result<Described<Simulation>> {
        self.check(self.closed_loop_work())?;
        let model = self.model()?;
        let mut options = self.response;
        options.record_history = true;
        let sim = simulate(&model, &self.controller, &options).map_err(|e| self.locate(e))?;
        Ok(self.described(settling_status(sim.settling), sim))
    }

    /// [`Case::simulate`], handing the history samples to `sink` as they are computed
    /// (`None`: no history at all, the fastest).
    pub fn simulate_into(
        &self,
        sink: Option<&mut dyn HistorySink>,
    ) -> Result<Described<Simulation>> {
        self.check(self.closed_loop_work())?;
        let model = self.model()?;
        let mut options = self.response;
        options.record_history = false;
        let sim =
            simulate_into(&model, &self.controller, &options, sink).map_err(|e| self.locate(e))?;
        Ok(self.described(settling_status(sim.settling), sim))
    }

    /// The gain of the case's controller on `plant` (of `model`): the given one, or the
    /// calibration to the voltage limit (common, or per channel: then the channel ratios
    /// found are [`GainChoice::on`]'s to apply).
    pub fn gain_on(&self, model: &Model, plant: &PlantModes) -> Result<GainChoice> {
        let calibrate = match self.controller.gain {
            Gain::Fixed(gain) => {
                return Ok(GainChoice {
                    gain,
                    calibration: None,
                })
            }
            Gain::Calibrated { .. } => calibrate_gain_with_modes,
            Gain::CalibratedPerChannel { .. } => calibrate_each_channel_with_modes,
        };
        let voltage_limit = self.controller.gain.voltage_limit().unwrap_or(f64::NAN);
        let calibration = calibrate(
            model,
            plant,
            self.controller.law,
            voltage_limit,
            &self.response,
        )
        .map_err(|e| self.locate(with_calibration_hint(e, model, voltage_limit)))?;
        Ok(GainChoice {
            gain: calibration.gain,
            calibration: Some(calibration),
        })
    }

    /// The closed-loop eigenvalues at the case's gain (calibrated as the case says) and the
    /// certified verdict.
    pub fn stability(&self) -> Result<Described<StabilityRun>> {
        self.check(self.closed_loop_work())?;
        let model = self.model()?;
        let plant = plant_modes(&model, &self.response).map_err(|e| self.locate(e))?;
        let gain = self.gain_on(&model, &plant)?;
        let plant = gain.on(plant).map_err(|e| self.locate(e))?;
        let stability = ClosedLoop::with_route(
            &model,
            &plant,
            self.controller.law,
            gain.gain,
            self.response.route,
        )
        .map_err(|e| self.locate(e))?
        .stability();
        Ok(self.described(
            verdict_status(stability.verdict),
            StabilityRun { gain, stability },
        ))
    }

    /// The linear state-space model `x′ = A x + B u`, `y = C x + D u` of the open or closed
    /// loop ([`crate::analysis::state_space`]), at the case's gain for the closed loop.
    pub fn state_space(
        &self,
        kind: LoopKind,
        coordinates: Coordinates,
    ) -> Result<Described<StateSpace>> {
        if kind == LoopKind::Closed && self.controller.saturation.is_some() {
            return Err(self.locate(Error::invalid(
                "control.saturate",
                "a clipped voltage makes the closed loop nonlinear: it has no state-space \
                 model; export the open loop, or remove saturate for the linear loop",
            )));
        }
        let calibrate = kind == LoopKind::Closed && self.controller.gain.is_calibrated();
        let physical = coordinates == Coordinates::Physical;
        self.check(crate::budget::Work::ClosedLoop {
            calibrate,
            dense: physical || self.response.route == crate::analysis::options::Route::Dense,
        })?;
        if physical {
            // the dense modes and the products T A T⁻¹
            self.check(crate::budget::Work::ModeShapes)?;
        }
        let model = self.model()?;
        // The gain on the case's own route (as simulate and stability find it); the
        // physical coordinates need the dense modes besides.
        let plant = plant_modes(&model, &self.response).map_err(|e| self.locate(e))?;
        let gain = match kind {
            LoopKind::Open => None,
            LoopKind::Closed => Some(self.gain_on(&model, &plant)?),
        };
        let plant = if physical && plant.shapes.is_none() {
            let mut options = self.response;
            options.route = crate::analysis::options::Route::Dense;
            plant_modes(&model, &options).map_err(|e| self.locate(e))?
        } else {
            plant
        };
        // A per-channel calibration's ratios go with its gain.
        let plant = match &gain {
            Some(choice) => choice.on(plant).map_err(|e| self.locate(e))?,
            None => plant,
        };
        let gain = gain.map(|choice| choice.gain);
        let system = state_space::build(
            &model,
            &plant,
            self.controller.law,
            gain,
            self.response.tip_deflection_ratio,
            coordinates,
        )?;
        Ok(self.described("ok", system))
    }
}
