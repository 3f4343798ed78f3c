//! The front door: a case file (TOML) → a validated [`Case`], and every analysis of it.
//!
//! ```no_run
//! # fn main() -> smartbeam::Result<()> {
//! let case = smartbeam::Case::load("cases/paper.toml")?;
//! let run = case.simulate()?;
//! println!("G = {}, settles in {:?} s", run.gain, run.settling_time);
//! # Ok(()) }
//! ```
//!
//! A case describes one beam: `[laminate]` (width and layers, bottom to top), `[beam]`
//! (theory, length, mesh), optional `[tip_mass]` and `[materials.NAME]`. Every error names
//! the file, the key (with line and column where the text has them) and the rule broken;
//! unknown keys are errors.
//!
//! Overrides `key.path=value` ([`Case::with_set`]; the command line's `--set`) are applied
//! to the text before it is read. The value is read as a TOML value (`5`, `2.5e-3`,
//! `"PZT"`, `true`); anything that is not valid TOML is taken as a string
//! (`--set beam.theory=euler-bernoulli`). The value `none` removes the key
//! (`--set tip_mass=none` drops the tip mass), except for `control.law`, where `none` is
//! a law. Setting one of a pair of alternatives
//! removes the other (`beam.length` ↔ `beam.aspect_ratio`, `laminate.width` ↔
//! `laminate.width_ratio`, `tip_mass.radius` ↔ `tip_mass.radius_ratio`; `tip_mass.mass`
//! ↔ `tip_mass.material`), so an override never clashes with the file.
//!
//! Every analysis returns a [`Described`] result: the numbers ([`Described::result`],
//! reachable directly through `Deref`), the inputs that produced them
//! ([`Described::case`], a [`CaseSummary`]) and a one-word [`Described::status`]. The
//! command line's `--json` and the Python module are `serde_json` of these structs.
//!
//! This file holds the one `impl Case`: loading and overrides, the model, the analyses.
//! The children do not import it: the `Case` struct is plain data in `validated.rs`; the
//! text is read (UTF-8, syntax, override layers, schema) in `read.rs` with the schema in
//! `schema.rs` and the overrides in `overrides.rs`; it is resolved into the structure in
//! `resolve_beam.rs` and into the controller and response options in `resolve_loop.rs`;
//! the library's quantities are mapped to case keys in `keys.rs` and errors located (key,
//! line, column, span) in `locate.rs`; the result types are in
//! `results.rs`.

mod keys;
mod locate;
mod overrides;
mod read;
mod resolve_beam;
mod resolve_loop;
mod results;
mod schema;
mod validated;

use std::path::Path;

use crate::analysis::closed_loop::ClosedLoop;
use crate::analysis::modal::modal;
use crate::analysis::options::Route;
use crate::analysis::plant_modes::PlantModes;
use crate::analysis::response::{
    calibrate_with_modes, plant_modes, simulate, simulate_into, with_calibration_hint, HistorySink,
    Simulation,
};
use crate::analysis::state_space::{self, Coordinates, LoopKind, StateSpace};
use crate::analysis::statics::{solve_static, StaticLoad, StaticResult};
use crate::budget::{Limits, Work};
use crate::control::Gain;
use crate::error::{Error, Quantity, Result};
use crate::model::{Layout, Model};

use locate::locate_error;
use read::{read_input, read_text};
use resolve_beam::resolve_structure;
use resolve_loop::{resolve_controller, resolve_response, warnings};

pub use keys::{key_of, keyed};
pub use overrides::OverrideLayer;
pub use resolve_beam::DEFAULT_ELEMENTS;
pub use resolve_loop::{
    DEFAULT_VOLTAGE_LIMIT, MAX_CALIBRATED_ASPECT_RATIO, MAX_LINEAR_TIP_DEFLECTION_RATIO,
    MIN_BEAM_ASPECT_RATIO,
};
pub use results::{
    settling_status, verdict_status, CaseSummary, Described, GainChoice, LayerSummary, ModeShape,
    Modes, NamedSection, SectionProperties, StabilityRun,
};
pub use validated::Case;

/// The paper's case file (`cases/paper.toml`), built into the library.
pub const PAPER_CASE_TEXT: &str = include_str!("../../cases/paper.toml");

/// The name the built-in paper case carries in messages.
pub const PAPER_CASE_NAME: &str = "cases/paper.toml (built in)";

/// Where the overrides of the paper's study and of its regularisations come from, in
/// messages.
pub(crate) const STUDY_ORIGIN: &str = "a study override";

/// The paper's beam: five layers PVF2/PZT/Al/PZT/PVF2, `L/h = 10`, Timoshenko elements,
/// the aluminium tip sphere, the Timoshenko law calibrated to 500 V.
///
/// ```
/// let case = smartbeam::paper_case();
/// assert_eq!(case.beam.elements, 10);
/// ```
pub fn paper_case() -> Case {
    Case::from_toml(PAPER_CASE_TEXT, PAPER_CASE_NAME)
        .expect("the built-in paper case is valid (tested)")
}

impl Case {
    /// Reads and validates a case file.
    pub fn load(path: impl AsRef<Path>) -> Result<Case> {
        let path = path.as_ref();
        Case::parse(&read_text(path)?, path, &[])
    }

    /// Validates a case given as TOML text; `name` stands for the file in messages.
    pub fn from_toml(text: &str, name: &str) -> Result<Case> {
        Case::parse(text, Path::new(name), &[])
    }

    /// The same case with `key=value` overrides applied (`beam.aspect_ratio=12`), named
    /// `origin` in messages (the command line's is `--set`, a sweep's `--over`): the
    /// case's text re-read with one more layer of overrides on top of the case's own (a
    /// later layer overrides an earlier one key by key), under the case's limits.
    pub fn with_set(&self, origin: &str, overrides: &[String]) -> Result<Case> {
        let mut layers = self.layers.clone();
        layers.push(OverrideLayer {
            origin: origin.to_string(),
            sets: overrides.to_vec(),
        });
        let mut case = Case::parse(&self.text, &self.file, &layers)?;
        case.set_limits(self.limits);
        Ok(case)
    }

    /// The command line's case: the file at `path` and its `--set` overrides read in one
    /// pass, so that an override may complete a file that is not a case without it.
    #[cfg(feature = "cli")]
    pub(crate) fn load_with_set(path: &Path, set: &[String]) -> Result<Case> {
        let layers = if set.is_empty() {
            Vec::new()
        } else {
            vec![OverrideLayer {
                origin: "--set".into(),
                sets: set.to_vec(),
            }]
        };
        Case::parse(&read_text(path)?, path, &layers)
    }

    /// The one constructor: `text` (named `file` in messages) with `layers` of overrides,
    /// read into the schema and resolved part by part (the structure, the controller, the
    /// response options), every error located.
    fn parse(text: &str, file: &Path, layers: &[OverrideLayer]) -> Result<Case> {
        let input = read_input(text, file, layers)?;
        let located = |e| locate_error(e, file, text, layers);
        let structure = resolve_structure(&input, layers).map_err(located)?;
        let (controller, channel_gain_ratios) =
            resolve_controller(&input, &structure.layout).map_err(located)?;
        let (response, initial_position) =
            resolve_response(&input, &controller).map_err(located)?;
        let warnings = warnings(&input, &structure, &response);
        let overrides = layers
            .iter()
            .find(|l| l.origin == "--set")
            .map(|l| l.sets.clone())
            .unwrap_or_default();
        Ok(Case {
            file: file.to_path_buf(),
            text: text.to_string(),
            overrides,
            layers: layers.to_vec(),
            limits: Limits::default(),
            warnings,
            laminate: structure.laminate,
            section: structure.section,
            beam: structure.beam,
            layout: structure.layout,
            channel_gain_ratios,
            initial_position,
            aspect_ratio: structure.aspect_ratio,
            tip_mass: structure.tip_mass,
            attachments: structure.attachments,
            controller,
            response,
        })
    }

    /// Assembles the finite-element model of the case, after checking the memory and time
    /// of the assembly against [`Case::limits`].
    pub fn model(&self) -> Result<Model> {
        self.check(Work::Model)?;
        let mut model = Model::assemble(&self.layout, self.tip_mass, &self.attachments)
            .map_err(|e| self.locate(e))?;
        for (channel, ratio) in model.channels.iter_mut().zip(&self.channel_gain_ratios) {
            channel.gain_ratio = *ratio;
        }
        match self.initial_position {
            Some(s) => model
                .with_reference(s * self.beam.length)
                .map_err(|e| self.locate(e)),
            None => Ok(model),
        }
    }

    /// Refuses `work` on this case's mesh when its estimate exceeds [`Case::limits`].
    pub fn check(&self, work: Work) -> Result<()> {
        self.limits
            .check(work, self.beam.elements)
            .map_err(|e| self.locate(Error::invalid_key("beam.elements", e.to_string())))
    }

    /// The closed-loop work of the case's controller (calibrated or not).
    pub fn closed_loop_work(&self) -> Work {
        Work::ClosedLoop {
            calibrate: self.controller.gain.is_calibrated(),
            dense: self.response.route == Route::Dense,
        }
    }

    /// Sets the limits (of the case and of its responses).
    pub fn set_limits(&mut self, limits: Limits) {
        self.limits = limits;
        self.response.limits = limits;
    }

    /// The same case with more overrides applied (for studies), applied on top of the
    /// Turns a library error about a case key into a located case error.
    pub fn locate(&self, error: Error) -> Error {
        locate_error(error, &self.file, &self.text, &self.layers)
    }

    /// A fingerprint of the resolved case (every value that enters a computation, not the
    /// file name or how the values were written) and of the program version: equal
    /// fingerprints mean the same beam, controller and settings.
    pub fn fingerprint(&self) -> String {
        let mut resolved = serde_json::json!({
            "version": env!("CARGO_PKG_VERSION"),
            "laminate": self.laminate,
            "section": self.section,
            "beam": self.beam,
            "tip_mass": self.tip_mass,
            "controller": self.controller,
            "response": {
                "tip_deflection_ratio": self.response.tip_deflection_ratio,
                "end_time": self.response.end_time,
                "output_step": self.response.output_step,
                "time_step": self.response.time_step,
                "closed_loop": self.response.route,
                "dynamics": self.response.dynamics,
            },
        });
        if !self.attachments.is_empty() {
            resolved["attachments"] = serde_json::json!(self.attachments);
        }
        if let Some(position) = self.initial_position {
            resolved["initial_position"] = serde_json::json!(position);
        }
        if !self.channel_gain_ratios.is_empty() {
            resolved["channel_gain_ratios"] = serde_json::json!(self.channel_gain_ratios);
        }
        // The layout, unless it is the paper's (one segment of [laminate], clamped–free),
        // whose fingerprint stays what it was before segments existed.
        let cantilever = Layout::cantilever(&self.section, &self.beam);
        if self.layout != cantilever {
            let sections: Vec<_> = self.layout.segments.iter().map(|s| &s.section).collect();
            resolved["layout"] = serde_json::json!({"layout": self.layout, "sections": sections});
        }
        // FNV-1a, 64 bits, of the canonical JSON (serde_json keeps key order stable).
        let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
        for byte in resolved.to_string().bytes() {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        }
        format!("{}-{hash:016x}", env!("CARGO_PKG_VERSION"))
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
            return Err(Error::invalid_key(
                "modes",
                "must be at least 1 (the number of modes to report)",
            ));
        }
        if shapes {
            self.check(Work::ModeShapes)?;
        }
        let model = self.model()?;
        let modes = modes.min(model.dofs());
        let found = modal(&model, if shapes { modes } else { 0 }).map_err(keyed)?;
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
                        Error::invalid_key(
                            key,
                            format!(
                                "no channel `{channel}`; the beam's channels are {}",
                                model.channel_names()
                            ),
                        )
                    })?,
            };
            if !given.insert(index) {
                return Err(Error::invalid_key(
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
            return Err(Error::invalid_key(
                "voltage",
                "the laminate has no actuator layers (J1 = 0): a voltage does nothing; give a \
                 symmetric pair of layers with role = \"actuator\" and a piezoelectric \
                 material, or apply a tip load",
            ));
        }
        // Errors about the load itself name the load (the CLI's flags), not the case file.
        let result = solve_static(&model, load).map_err(|e| match &e {
            Error::Invalid {
                quantity:
                    Quantity::TipLoad
                    | Quantity::Voltage
                    | Quantity::ChannelVoltage { .. }
                    | Quantity::PointForce
                    | Quantity::LoadPosition,
                ..
            } => keyed(e),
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
        let gain = self.controller.gain;
        let voltage_limit = match gain {
            Gain::Fixed(gain) => {
                return Ok(GainChoice {
                    gain,
                    calibration: None,
                })
            }
            Gain::Calibrated { voltage_limit } | Gain::CalibratedPerChannel { voltage_limit } => {
                voltage_limit
            }
        };
        let calibration =
            calibrate_with_modes(model, plant, self.controller.law, gain, &self.response)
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
        let stability =
            ClosedLoop::with_route(&plant, self.controller.law, gain.gain, self.response.route)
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
            return Err(self.locate(Error::invalid_key(
                "control.saturate",
                "a clipped voltage makes the closed loop nonlinear: it has no state-space \
                 model; export the open loop, or remove saturate for the linear loop",
            )));
        }
        let calibrate = kind == LoopKind::Closed && self.controller.gain.is_calibrated();
        let physical = coordinates == Coordinates::Physical;
        self.check(Work::ClosedLoop {
            calibrate,
            dense: physical || self.response.route == Route::Dense,
        })?;
        if physical {
            // the dense modes and the products T A T⁻¹
            self.check(Work::ModeShapes)?;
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
            options.route = Route::Dense;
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
        )
        .map_err(keyed)?;
        Ok(self.described("ok", system))
    }
}
