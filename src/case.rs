//! Case files (TOML) → validated, typed input.
//!
//! A case describes one beam: `[laminate]` (width and layers, bottom to top), `[beam]`
//! (theory, length, mesh), optional `[tip_mass]` and `[materials.NAME]`. Every error names
//! the file, the key (with line and column where the text has them) and the rule broken;
//! unknown keys are errors.
//!
//! Overrides `--set key.path=value` are applied to the text before it is read. The value is
//! read as a TOML value (`5`, `2.5e-3`, `"PZT"`, `true`); anything that is not valid TOML is
//! taken as a string (`--set beam.theory=euler-bernoulli`). The value `none` removes the
//! key (`--set tip_mass=none` drops the tip mass), except for `control.law`, where `none` is
//! a law. Setting one of a pair of alternatives
//! removes the other (`beam.length` ↔ `beam.aspect_ratio`, `laminate.width` ↔
//! `laminate.width_ratio`, `tip_mass.radius` ↔ `tip_mass.radius_ratio`; `tip_mass.mass`
//! ↔ `tip_mass.material`), so an override never clashes with the file.

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

use crate::analysis::closed_loop::Route;
use crate::analysis::response::{ResponseOptions, DEFAULT_TIP_DEFLECTION_RATIO};
use crate::budget::{Limits, Work};
use crate::control::{ControlLaw, Controller};
use crate::dynamics::{Amplifier, Damping, LoopDynamics, Truncation};
use crate::element::Theory;
use crate::error::{require_positive, CaseError, Error, Result};
use crate::laminate::{Laminate, Layer, Role, Section, DEFAULT_SHEAR_CORRECTION};
use crate::material::{builtin_material, builtin_materials, Material};
use crate::model::{Beam, Model, TipMass};

/// Number of elements when the case does not say (the paper's 10).
pub const DEFAULT_ELEMENTS: usize = 10;

/// Voltage limit when the case gives neither a gain nor a limit (the paper's 500 V).
pub const DEFAULT_VOLTAGE_LIMIT: f64 = 500.0;

/// Below this `L/h` a case is warned about: not a beam.
pub const MIN_BEAM_ASPECT_RATIO: f64 = 2.0;

/// Above this `L/h` a case is warned about: the calibration to a voltage limit may fail
/// (it does from about 1000 on for the paper's stack).
pub const MAX_CALIBRATED_ASPECT_RATIO: f64 = 500.0;

/// Above this `W(L,0)/L` a case is warned about: far outside small-deflection theory.
pub const MAX_LINEAR_TIP_DEFLECTION_RATIO: f64 = 0.2;

/// A validated case.
#[derive(Debug, Clone)]
pub struct Case {
    /// The file it came from.
    pub file: PathBuf,
    /// The file's text, before overrides (kept so that studies can re-resolve variants).
    pub text: String,
    /// The `--set` overrides applied, as given (`key.path=value`).
    pub overrides: Vec<String>,
    /// Every layer of overrides applied (the `--set` ones first, then those of studies).
    pub layers: Vec<OverrideLayer>,
    /// The laminate.
    pub laminate: Laminate,
    /// Its section properties.
    pub section: Section,
    /// Theory, length and mesh.
    pub beam: Beam,
    /// Aspect ratio `L/h`.
    pub aspect_ratio: f64,
    /// The tip mass, if any.
    pub tip_mass: Option<TipMass>,
    /// The controller (`[control]`; default: the law of the beam's theory, calibrated to
    /// 500 V).
    pub controller: Controller,
    /// Initial condition and time settings (`[initial]`, `[simulation]`).
    pub response: ResponseOptions,
    /// The resource limits runs of this case are checked against (see [`crate::budget`]).
    pub limits: Limits,
    /// Values that are valid but questionable (far outside beam theory, …), in words; the
    /// command line prints them on stderr.
    pub warnings: Vec<String>,
}

/// One layer of overrides: applied together, so that their order does not matter (see
/// `apply_layers`); `origin` names where they came from in messages (`--set`, `--over`).
#[derive(Debug, Clone, PartialEq)]
pub struct OverrideLayer {
    /// The flag the overrides came from, e.g. `--set` or `--over`.
    pub origin: String,
    /// The overrides, `key.path=value`.
    pub sets: Vec<String>,
}

impl Case {
    /// Assembles the finite-element model of the case, after checking the memory and time
    /// of the assembly against [`Case::limits`].
    pub fn model(&self) -> Result<Model> {
        self.check(Work::Model)?;
        Model::new(&self.section, &self.beam, self.tip_mass).map_err(|e| self.locate(e))
    }

    /// Refuses `work` on this case's mesh when its estimate exceeds [`Case::limits`].
    pub fn check(&self, work: Work) -> Result<()> {
        self.limits
            .check(work, self.beam.elements)
            .map_err(|e| self.locate(e))
    }

    /// The closed-loop work of the case's controller (calibrated or not).
    pub fn closed_loop_work(&self) -> Work {
        Work::ClosedLoop {
            calibrate: matches!(
                self.controller.gain,
                crate::control::Gain::Calibrated { .. }
            ),
            dense: self.response.route == Route::Dense,
        }
    }

    /// Sets the limits (of the case and of its responses).
    pub fn set_limits(&mut self, limits: Limits) {
        self.limits = limits;
        self.response.limits = limits;
    }

    /// The same case with more overrides applied (for studies), applied on top of the
    /// case's own as one more layer.
    pub fn with_overrides(&self, overrides: &[String]) -> Result<Case> {
        self.with_overrides_from("a study override", overrides)
    }

    /// [`Case::with_overrides`], naming the flag the overrides came from (`--over`).
    pub fn with_overrides_from(&self, origin: &str, overrides: &[String]) -> Result<Case> {
        let mut layers = self.layers.clone();
        layers.push(OverrideLayer {
            origin: origin.to_string(),
            sets: overrides.to_vec(),
        });
        let mut case = parse_layers(&self.text, &self.file, &layers)?;
        case.set_limits(self.limits);
        Ok(case)
    }

    /// Turns a library error about a case key into a located case error.
    pub fn locate(&self, error: Error) -> Error {
        locate_error(error, &self.file, &self.text, &self.layers)
    }

    /// A fingerprint of the resolved case (every value that enters a computation, not the
    /// file name or how the values were written) and of the program version: equal
    /// fingerprints mean the same beam, controller and settings.
    pub fn fingerprint(&self) -> String {
        let resolved = serde_json::json!({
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
            },
        });
        // FNV-1a, 64 bits, of the canonical JSON (serde_json keeps key order stable).
        let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
        for byte in resolved.to_string().bytes() {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        }
        format!("{}-{hash:016x}", env!("CARGO_PKG_VERSION"))
    }
}

/// Reads and validates a case file, applying `overrides` (`key.path=value`).
pub fn load(path: &Path, overrides: &[String]) -> Result<Case> {
    let bytes = std::fs::read(path).map_err(|e| {
        Error::Case(Box::new(CaseError {
            file: path.to_path_buf(),
            key: None,
            location: None,
            span: None,
            source: String::new(),
            rule: format!("cannot read the case file: {e}"),
            from_override: None,
        }))
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        // Point at the first byte that is not UTF-8 (the text before it is).
        let valid = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let before = String::from_utf8_lossy(&bytes[..valid]).into_owned();
        let (line, column) = line_column(&before, before.len());
        Error::Case(Box::new(CaseError {
            file: path.to_path_buf(),
            key: None,
            location: Some((line, column)),
            span: None,
            source: String::new(),
            rule: format!(
                "the case file is not UTF-8 text: byte 0x{:02x} at line {line}, column {column}",
                bytes[valid]
            ),
            from_override: None,
        }))
    })?;
    parse(&text, path, overrides)
}

/// Validates a case given as text; `file` is used in messages. `overrides` are the
/// `--set` ones.
pub fn parse(text: &str, file: &Path, overrides: &[String]) -> Result<Case> {
    let layers = if overrides.is_empty() {
        Vec::new()
    } else {
        vec![OverrideLayer {
            origin: "--set".into(),
            sets: overrides.to_vec(),
        }]
    };
    parse_layers(text, file, &layers)
}

/// Validates a case given as text with layers of overrides.
pub fn parse_layers(text: &str, file: &Path, layers: &[OverrideLayer]) -> Result<Case> {
    // Syntax errors are reported against the file as written.
    if let Err(e) = DeTable::parse(text) {
        return Err(case_error(
            file,
            text,
            None,
            e.span(),
            e.message().to_string(),
        ));
    }
    let edited = apply_layers(text, layers).map_err(|e| {
        let key = e
            .set
            .split_once('=')
            .map(|(k, _)| k.trim())
            .filter(|k| !k.is_empty())
            .map(str::to_string);
        override_error(file, key, e.rule, &e.origin, &e.set, false)
    })?;
    let deserializer = toml::Deserializer::parse(&edited).map_err(|e| {
        // Overrides write valid TOML; an error here is the file's.
        case_error(file, text, None, None, e.message().to_string())
    })?;
    let input: CaseInput = serde_path_to_error::deserialize(deserializer).map_err(|e| {
        let key = e.path().to_string();
        let inner = e.into_inner();
        let key = (key != "." && !key.is_empty()).then_some(key);
        let rule = expected_in_words(inner.message());
        // A span in the edited text is the file's only when no override rewrote it.
        let span = inner.span().filter(|_| layers.is_empty());
        locate_key(file, text, layers, key, span, rule)
    })?;
    let overrides = layers
        .iter()
        .find(|l| l.origin == "--set")
        .map(|l| l.sets.clone())
        .unwrap_or_default();
    resolve(input, file, text, &overrides, layers).map_err(|e| locate_error(e, file, text, layers))
}

// ---------------------------------------------------------------------------------------
// The file's schema

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CaseInput {
    laminate: LaminateInput,
    beam: BeamInput,
    tip_mass: Option<TipMassInput>,
    #[serde(default)]
    materials: BTreeMap<String, MaterialInput>,
    #[serde(default)]
    control: ControlInput,
    #[serde(default)]
    initial: InitialInput,
    #[serde(default)]
    simulation: SimulationInput,
    #[serde(default)]
    damping: DampingInput,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DampingInput {
    modal_ratio: Option<f64>,
    rayleigh: Option<[f64; 2]>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct ControlInput {
    law: Option<ControlLaw>,
    gain: Option<f64>,
    voltage_limit: Option<f64>,
    saturate: Option<bool>,
    bandwidth: Option<f64>,
    filter_order: Option<u8>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct InitialInput {
    tip_deflection_ratio: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct SimulationInput {
    end_time: Option<f64>,
    output_step: Option<f64>,
    time_step: Option<f64>,
    closed_loop: Option<Route>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LaminateInput {
    width: Option<f64>,
    width_ratio: Option<f64>,
    layers: Vec<LayerInput>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LayerInput {
    material: String,
    thickness: f64,
    role: Role,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BeamInput {
    #[serde(default = "default_theory")]
    theory: Theory,
    aspect_ratio: Option<f64>,
    length: Option<f64>,
    #[serde(default = "default_elements")]
    elements: usize,
    shear_correction: Option<f64>,
    max_frequency: Option<f64>,
    modes: Option<usize>,
}

fn default_theory() -> Theory {
    Theory::Timoshenko
}

fn default_elements() -> usize {
    DEFAULT_ELEMENTS
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TipMassInput {
    material: Option<String>,
    radius_ratio: Option<f64>,
    radius: Option<f64>,
    mass: Option<f64>,
    offset: Option<f64>,
    rotary_inertia: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialInput {
    youngs_modulus: Option<f64>,
    shear_modulus: Option<f64>,
    density: Option<f64>,
    d31: Option<f64>,
    permittivity: Option<f64>,
}

// ---------------------------------------------------------------------------------------
// Resolution

fn resolve(
    input: CaseInput,
    file: &Path,
    text: &str,
    overrides: &[String],
    override_layers: &[OverrideLayer],
) -> Result<Case> {
    let materials = resolve_materials(&input.materials)?;
    let find = |key: String, name: &str| {
        materials
            .iter()
            .find(|m| m.name == name)
            .cloned()
            .ok_or_else(|| {
                let known: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
                Error::invalid(
                    key,
                    format!(
                        "unknown material `{name}`; known materials: {} (define others in \
                         [materials.NAME])",
                        known.join(", ")
                    ),
                )
            })
    };
    let lam = &input.laminate;
    let mut layers = Vec::with_capacity(lam.layers.len());
    for (i, layer) in lam.layers.iter().enumerate() {
        layers.push(Layer {
            material: find(format!("laminate.layers[{i}].material"), &layer.material)?,
            thickness: layer.thickness,
            role: layer.role,
        });
    }
    if layers.is_empty() {
        return Err(Error::invalid(
            "laminate.layers",
            "the laminate needs at least one layer: add [[laminate.layers]] tables with \
             `material`, `thickness` and `role`, bottom to top",
        ));
    }
    for (i, layer) in layers.iter().enumerate() {
        require_positive(&format!("laminate.layers[{i}].thickness"), layer.thickness)?;
    }
    let layer_count = layers.len();
    let thickness: f64 = layers.iter().map(|l| l.thickness).sum();
    let width = absolute_or_ratio(
        ("laminate", "width", "m", lam.width),
        ("width_ratio", "b/h", lam.width_ratio),
        thickness,
    )?;
    let laminate = Laminate::new(layers, width)
        .map_err(|e| blame_changed_mirror(e, layer_count, override_layers))?;
    let shear_correction = input
        .beam
        .shear_correction
        .unwrap_or(DEFAULT_SHEAR_CORRECTION);
    let section = laminate.section(shear_correction)?;
    let length = absolute_or_ratio(
        ("beam", "length", "m", input.beam.length),
        ("aspect_ratio", "L/h", input.beam.aspect_ratio),
        thickness,
    )?;
    if input.beam.elements == 0 {
        return Err(Error::invalid("beam.elements", "must be at least 1"));
    }
    let tip_mass = input
        .tip_mass
        .as_ref()
        .map(|t| resolve_tip_mass(t, thickness, &find))
        .transpose()?;
    let control = &input.control;
    let law = control
        .law
        .unwrap_or(ControlLaw::designed_for(input.beam.theory));
    let voltage_limit = match (control.gain, control.voltage_limit, law) {
        (None, None, ControlLaw::Timoshenko | ControlLaw::EulerBernoulli) => {
            Some(DEFAULT_VOLTAGE_LIMIT)
        }
        (_, limit, _) => limit,
    };
    let controller = Controller::new(
        law,
        control.gain,
        voltage_limit,
        control.saturate.unwrap_or(false),
    )?;
    let response = ResponseOptions {
        tip_deflection_ratio: input
            .initial
            .tip_deflection_ratio
            .unwrap_or(DEFAULT_TIP_DEFLECTION_RATIO),
        end_time: input.simulation.end_time,
        output_step: input.simulation.output_step,
        time_step: input.simulation.time_step,
        record_history: true,
        history_end: None,
        limits: Limits::default(),
        route: input.simulation.closed_loop.unwrap_or_default(),
        dynamics: resolve_dynamics(&input)?,
    };
    response.validate()?;
    if controller.saturation.is_some() && !response.dynamics.is_ideal() {
        return Err(Error::invalid(
            "control.saturate",
            "the saturated (Newmark) simulation has neither damping, nor an amplifier filter, \
             nor a modal truncation: remove [damping], control.bandwidth and \
             beam.max_frequency/beam.modes, or the saturation",
        ));
    }
    let aspect_ratio = length / thickness;
    let mut warnings = Vec::new();
    let length_key = if input.beam.length.is_some() {
        "beam.length"
    } else {
        "beam.aspect_ratio"
    };
    if aspect_ratio < MIN_BEAM_ASPECT_RATIO {
        warnings.push(format!(
            "{length_key}: L/h = {} is not a beam: beam theories (Timoshenko and \
             Euler–Bernoulli alike) need a length of at least a few thicknesses \
             (L/h ≥ {MIN_BEAM_ASPECT_RATIO}); the results are not physical",
            short_number(aspect_ratio)
        ));
    }
    if aspect_ratio > MAX_CALIBRATED_ASPECT_RATIO {
        warnings.push(format!(
            "{length_key}: L/h = {} is very slender: above L/h ≈ \
             {MAX_CALIBRATED_ASPECT_RATIO} the gain calibration to a voltage limit may find no \
             gain (the peak voltage no longer reaches the limit); give control.gain instead, \
             or a smaller L/h",
            short_number(aspect_ratio)
        ));
    }
    if response.tip_deflection_ratio > MAX_LINEAR_TIP_DEFLECTION_RATIO {
        warnings.push(format!(
            "initial.tip_deflection_ratio: W(L,0)/L = {} is far outside linear \
             (small-deflection) theory, which the model is (valid for W/L ≲ \
             {MAX_LINEAR_TIP_DEFLECTION_RATIO}); the response only scales with it",
            short_number(response.tip_deflection_ratio)
        ));
    }
    Ok(Case {
        file: file.to_path_buf(),
        text: text.to_string(),
        overrides: overrides.to_vec(),
        layers: override_layers.to_vec(),
        limits: Limits::default(),
        warnings,
        laminate,
        section,
        beam: Beam {
            theory: input.beam.theory,
            length,
            elements: input.beam.elements,
        },
        aspect_ratio,
        tip_mass,
        controller,
        response,
    })
}

/// The loop's regularisations: `[damping]`, `control.bandwidth`/`filter_order`,
/// `beam.max_frequency`/`beam.modes` ([`crate::dynamics`]).
fn resolve_dynamics(input: &CaseInput) -> Result<LoopDynamics> {
    let damping = match (input.damping.modal_ratio, input.damping.rayleigh) {
        (None, None) => Damping::None,
        (Some(ratio), None) => Damping::Modal { ratio },
        (None, Some([alpha, beta])) => Damping::Rayleigh { alpha, beta },
        (Some(_), Some(_)) => {
            return Err(Error::invalid(
                "damping.modal_ratio",
                "give one of `modal_ratio` (ζ of every mode) and `rayleigh = [α, β]`, not both",
            ))
        }
    };
    let amplifier = match (input.control.bandwidth, input.control.filter_order) {
        (None, None) => None,
        (None, Some(_)) => {
            return Err(Error::invalid(
                "control.filter_order",
                "needs control.bandwidth (the amplifier's cut-off frequency, Hz)",
            ))
        }
        (Some(bandwidth), order) => Some(Amplifier {
            bandwidth,
            order: order.unwrap_or(1),
        }),
    };
    let truncation = match (input.beam.max_frequency, input.beam.modes) {
        (None, None) => Truncation::All,
        (Some(hz), None) => Truncation::MaxFrequency(hz),
        (None, Some(n)) => Truncation::Modes(n),
        (Some(_), Some(_)) => {
            return Err(Error::invalid(
                "beam.max_frequency",
                "give one of `max_frequency` (Hz) and `modes` (a count), not both",
            ))
        }
    };
    // (Its values are checked with the other response options, `ResponseOptions::validate`.)
    Ok(LoopDynamics {
        damping,
        amplifier,
        truncation,
    })
}

/// `value` in plain notation for moderate magnitudes, else in exponent form (`1e300`).
fn short_number(value: f64) -> String {
    if value == 0.0 || (1e-3..1e6).contains(&value.abs()) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

/// A length given either absolutely (`table.key`, m) or as a ratio to the laminate
/// thickness (`table.ratio_key`): exactly one of the two, positive.
fn absolute_or_ratio(
    (table, key, unit, absolute): (&str, &str, &str, Option<f64>),
    (ratio_key, ratio_meaning, ratio): (&str, &str, Option<f64>),
    thickness: f64,
) -> Result<f64> {
    match (absolute, ratio) {
        (Some(value), None) => {
            require_positive(&format!("{table}.{key}"), value)?;
            Ok(value)
        }
        (None, Some(r)) => {
            require_positive(&format!("{table}.{ratio_key}"), r)?;
            Ok(r * thickness)
        }
        (Some(_), Some(_)) => Err(Error::invalid(
            format!("{table}.{key}"),
            format!("give exactly one of `{key}` ({unit}) and `{ratio_key}` ({ratio_meaning}), not both"),
        )),
        (None, None) => Err(Error::invalid(
            table,
            format!("give exactly one of `{key}` ({unit}) and `{ratio_key}` ({ratio_meaning})"),
        )),
    }
}

fn resolve_materials(inputs: &BTreeMap<String, MaterialInput>) -> Result<Vec<Material>> {
    let mut materials = builtin_materials();
    for (name, input) in inputs {
        let key = format!("materials.{name}");
        let base = builtin_material(name);
        let need = |field: &str, value: Option<f64>, base: Option<f64>| {
            value.or(base).ok_or_else(|| {
                Error::invalid(
                    key.clone(),
                    format!("`{field}` is required for `{name}`, which is not a built-in material"),
                )
            })
        };
        let material = Material {
            name: name.clone(),
            youngs_modulus: need(
                "youngs_modulus",
                input.youngs_modulus,
                base.as_ref().map(|b| b.youngs_modulus),
            )?,
            shear_modulus: need(
                "shear_modulus",
                input.shear_modulus,
                base.as_ref().map(|b| b.shear_modulus),
            )?,
            density: need("density", input.density, base.as_ref().map(|b| b.density))?,
            d31: input.d31.or(base.as_ref().map(|b| b.d31)).unwrap_or(0.0),
            permittivity: input
                .permittivity
                .or(base.as_ref().and_then(|b| b.permittivity)),
        };
        material.validate(&key)?;
        materials.retain(|m| m.name != *name);
        materials.push(material);
    }
    Ok(materials)
}

fn resolve_tip_mass(
    input: &TipMassInput,
    thickness: f64,
    find: &dyn Fn(String, &str) -> Result<Material>,
) -> Result<TipMass> {
    let sphere = input.material.is_some() || input.radius.is_some() || input.radius_ratio.is_some();
    let explicit = input.mass.is_some() || input.offset.is_some() || input.rotary_inertia.is_some();
    match (sphere, explicit) {
        (true, true) => Err(Error::invalid(
            "tip_mass",
            "give either a sphere (`material` with `radius` or `radius_ratio`) or an explicit \
             body (`mass`, `offset`, `rotary_inertia`), not both",
        )),
        (false, false) => Err(Error::invalid(
            "tip_mass",
            "give a sphere (`material` with `radius` or `radius_ratio`) or an explicit body \
             (`mass`, optional `offset` and `rotary_inertia`); leave the table out for no tip \
             mass",
        )),
        (true, false) => {
            let name = input.material.as_deref().ok_or_else(|| {
                Error::invalid("tip_mass", "a spherical tip mass needs a `material`")
            })?;
            let material = find("tip_mass.material".into(), name)?;
            let radius = absolute_or_ratio(
                ("tip_mass", "radius", "m", input.radius),
                ("radius_ratio", "c/h", input.radius_ratio),
                thickness,
            )?;
            Ok(TipMass::sphere(material.density, radius))
        }
        (false, true) => {
            let mass = input.mass.ok_or_else(|| {
                Error::invalid("tip_mass", "an explicit tip body needs its `mass` (kg)")
            })?;
            let tip = TipMass {
                mass,
                offset: input.offset.unwrap_or(0.0),
                rotary_inertia: input.rotary_inertia.unwrap_or(0.0),
            };
            tip.validate()?;
            Ok(tip)
        }
    }
}

// ---------------------------------------------------------------------------------------
// Overrides

/// Alternatives: setting the key on the left removes the keys on the right.
const ALTERNATIVES: &[(&str, &[&str])] = &[
    ("beam.length", &["beam.aspect_ratio"]),
    ("beam.aspect_ratio", &["beam.length"]),
    ("laminate.width", &["laminate.width_ratio"]),
    ("laminate.width_ratio", &["laminate.width"]),
    ("damping.modal_ratio", &["damping.rayleigh"]),
    ("damping.rayleigh", &["damping.modal_ratio"]),
    ("beam.max_frequency", &["beam.modes"]),
    ("beam.modes", &["beam.max_frequency"]),
    (
        "tip_mass.radius",
        &[
            "tip_mass.radius_ratio",
            "tip_mass.mass",
            "tip_mass.offset",
            "tip_mass.rotary_inertia",
        ],
    ),
    (
        "tip_mass.radius_ratio",
        &[
            "tip_mass.radius",
            "tip_mass.mass",
            "tip_mass.offset",
            "tip_mass.rotary_inertia",
        ],
    ),
    (
        "tip_mass.material",
        &[
            "tip_mass.mass",
            "tip_mass.offset",
            "tip_mass.rotary_inertia",
        ],
    ),
    (
        "tip_mass.mass",
        &[
            "tip_mass.material",
            "tip_mass.radius",
            "tip_mass.radius_ratio",
        ],
    ),
    (
        "tip_mass.offset",
        &[
            "tip_mass.material",
            "tip_mass.radius",
            "tip_mass.radius_ratio",
        ],
    ),
    (
        "tip_mass.rotary_inertia",
        &[
            "tip_mass.material",
            "tip_mass.radius",
            "tip_mass.radius_ratio",
        ],
    ),
];

/// Whether `doc` asks for saturation (then `gain` and `voltage_limit` coexist).
fn saturates(doc: &toml_edit::DocumentMut) -> bool {
    doc.get("control")
        .and_then(|c| c.get("saturate"))
        .and_then(|v| v.as_bool())
        .unwrap_or(false)
}

/// One step of a key path: a key and an optional array index (`layers[2]`).
#[derive(Debug, Clone, PartialEq)]
struct Segment {
    key: String,
    index: Option<usize>,
}

fn parse_path(path: &str) -> std::result::Result<Vec<Segment>, String> {
    if path.is_empty() {
        return Err("the key is empty; write KEY=VALUE, e.g. beam.aspect_ratio=5".into());
    }
    path.split('.')
        .map(|part| {
            let (key, index) = match part.split_once('[') {
                Some((key, rest)) => {
                    let digits = rest
                        .strip_suffix(']')
                        .ok_or_else(|| format!("malformed index in `{part}`"))?;
                    let index = digits
                        .parse::<usize>()
                        .map_err(|_| format!("malformed index in `{part}`"))?;
                    (key, Some(index))
                }
                None => (part, None),
            };
            if key.is_empty() {
                return Err(format!("empty key segment in `{path}`"));
            }
            Ok(Segment {
                key: key.to_string(),
                index,
            })
        })
        .collect()
}

/// An override that could not be applied.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct OverrideFailure {
    /// Its flag (`--set`).
    pub origin: String,
    /// The override as given.
    pub set: String,
    /// What is wrong.
    pub rule: String,
}

/// One parsed override.
struct Parsed<'a> {
    set: &'a str,
    path: String,
    segments: Vec<Segment>,
    /// `None`: remove the key.
    value: Option<toml_edit::Value>,
}

/// Applies layers of overrides to the text, in layer order. Within a layer the order of
/// the overrides does not matter:
///
/// 1. a key may be given only once per layer;
/// 2. setting one of a pair of alternatives (see `ALTERNATIVES`; `control.gain` ↔
///    `control.voltage_limit` unless saturation is on after the layer) removes the other
///    from the text *below* the layer (the file and earlier layers), never one set in
///    the same layer: giving both in one layer keeps both, and the case rules then say
///    whether that is valid (`gain` with `voltage_limit` needs `saturate = true`);
///    `control.law=none` likewise removes the gain settings below the layer;
/// 3. then values are set, tables before the keys inside them;
/// 4. last, `none` removes keys: `tip_mass=none` wins over `tip_mass.mass=…`.
///
/// A later layer (a sweep's `--over`) overrides an earlier one (`--set`) key by key.
pub(crate) fn apply_layers(
    text: &str,
    layers: &[OverrideLayer],
) -> std::result::Result<String, OverrideFailure> {
    if layers.iter().all(|l| l.sets.is_empty()) {
        return Ok(text.to_string());
    }
    let mut doc: toml_edit::DocumentMut =
        text.parse()
            .map_err(|e: toml_edit::TomlError| OverrideFailure {
                origin: String::new(),
                set: String::new(),
                rule: e.to_string(),
            })?;
    for layer in layers {
        apply_layer(&mut doc, layer)?;
    }
    Ok(doc.to_string())
}

fn apply_layer(
    doc: &mut toml_edit::DocumentMut,
    layer: &OverrideLayer,
) -> std::result::Result<(), OverrideFailure> {
    let fail = |set: &str, rule: String| OverrideFailure {
        origin: layer.origin.clone(),
        set: set.to_string(),
        rule,
    };
    let mut parsed: Vec<Parsed> = Vec::with_capacity(layer.sets.len());
    for set in &layer.sets {
        let (path, raw) = set.split_once('=').ok_or_else(|| {
            fail(
                set,
                "an override is written KEY=VALUE, e.g. beam.aspect_ratio=5".into(),
            )
        })?;
        let path = path.trim();
        let raw = raw.trim();
        let segments = parse_path(path).map_err(|rule| fail(set, rule))?;
        if let Some(first) = parsed.iter().find(|p| p.path == path) {
            return Err(fail(
                set,
                format!(
                    "`{path}` is given twice ({} {} and {} {set}): give each key once",
                    layer.origin, first.set, layer.origin
                ),
            ));
        }
        // `none` removes a key, except where it is a value of the key (`control.law`).
        let value = if raw == "none" && path != "control.law" {
            None
        } else {
            Some(
                raw.parse::<toml_edit::Value>()
                    .unwrap_or_else(|_| toml_edit::Value::from(raw)),
            )
        };
        parsed.push(Parsed {
            set,
            path: path.to_string(),
            segments,
            value,
        });
    }
    let in_layer = |key: &str| parsed.iter().any(|p| p.path == key);
    // Saturation after this layer decides whether gain and voltage_limit are alternatives.
    let saturated = match parsed.iter().find(|p| p.path == "control.saturate") {
        Some(p) => p.value.as_ref().and_then(|v| v.as_bool()).unwrap_or(false),
        None => saturates(doc),
    };
    let mut removals: Vec<&str> = Vec::new();
    for p in parsed.iter().filter(|p| p.value.is_some()) {
        let is_none_law =
            p.path == "control.law" && p.value.as_ref().and_then(|v| v.as_str()) == Some("none");
        if is_none_law {
            // `control.law=none` takes no gain: drop the gain settings below it.
            removals.extend(["control.gain", "control.voltage_limit", "control.saturate"]);
        }
        match p.path.as_str() {
            "control.gain" if !saturated => removals.push("control.voltage_limit"),
            "control.voltage_limit" if !saturated => removals.push("control.gain"),
            _ => {}
        }
        if let Some((_, others)) = ALTERNATIVES.iter().find(|(k, _)| *k == p.path) {
            removals.extend(others.iter().copied());
        }
    }
    for key in removals {
        if !in_layer(key) {
            let segs = parse_path(key).expect("valid built-in path");
            // The alternative may be absent: nothing to remove then.
            let _ = set_path(doc.as_table_mut(), &segs, None);
        }
    }
    // Values first, shallow keys before deep ones; removals last.
    let mut order: Vec<&Parsed> = parsed.iter().collect();
    order.sort_by_key(|p| (p.value.is_none(), p.segments.len()));
    for p in order {
        set_path(doc.as_table_mut(), &p.segments, p.value.clone())
            .map_err(|rule| fail(p.set, rule))?;
    }
    Ok(())
}

fn set_path(
    table: &mut dyn toml_edit::TableLike,
    segments: &[Segment],
    value: Option<toml_edit::Value>,
) -> std::result::Result<(), String> {
    let (first, rest) = segments.split_first().ok_or("empty key")?;
    match (first.index, rest.is_empty()) {
        (None, true) => {
            match value {
                Some(v) => {
                    table.insert(&first.key, toml_edit::Item::Value(v));
                }
                None => {
                    table.remove(&first.key);
                }
            }
            Ok(())
        }
        (None, false) => {
            if !table.contains_key(&first.key) {
                if value.is_none() {
                    return Ok(());
                }
                let mut child = toml_edit::Table::new();
                child.set_implicit(true);
                table.insert(&first.key, toml_edit::Item::Table(child));
            }
            let child = table
                .get_mut(&first.key)
                .and_then(|item| item.as_table_like_mut())
                .ok_or_else(|| format!("`{}` is not a table", first.key))?;
            set_path(child, rest, value)
        }
        (Some(i), _) => {
            let item = table
                .get_mut(&first.key)
                .ok_or_else(|| format!("there is no array `{}` to index", first.key))?;
            match item {
                toml_edit::Item::ArrayOfTables(array) => {
                    let len = array.len();
                    let child = array.get_mut(i).ok_or_else(|| {
                        format!(
                            "index {i} is out of range: `{}` has {len} entries",
                            first.key
                        )
                    })?;
                    if rest.is_empty() {
                        return Err(format!("cannot set a whole table `{}[{i}]`", first.key));
                    }
                    set_path(child, rest, value)
                }
                toml_edit::Item::Value(toml_edit::Value::Array(array)) => {
                    let len = array.len();
                    if i >= len {
                        return Err(format!(
                            "index {i} is out of range: `{}` has {len} entries",
                            first.key
                        ));
                    }
                    if rest.is_empty() {
                        match value {
                            Some(v) => {
                                array.replace(i, v);
                            }
                            None => {
                                array.remove(i);
                            }
                        }
                        return Ok(());
                    }
                    let child = array
                        .get_mut(i)
                        .and_then(|v| v.as_inline_table_mut())
                        .ok_or_else(|| format!("`{}[{i}]` is not a table", first.key))?;
                    set_path(child, rest, value)
                }
                _ => Err(format!("`{}` is not an array", first.key)),
            }
        }
    }
}

/// The override that set `key` (or a table containing it, or a key inside it) as
/// `(origin, set)`, the latest layer first.
fn override_for(layers: &[OverrideLayer], key: &str) -> Option<(String, String)> {
    layers.iter().rev().find_map(|layer| {
        layer
            .sets
            .iter()
            .rev()
            .find(|set| {
                let path = set.split('=').next().unwrap_or("").trim();
                !path.is_empty()
                    && (key == path
                        || key.starts_with(&format!("{path}."))
                        || key.starts_with(&format!("{path}["))
                        || path.starts_with(&format!("{key}."))
                        || path.starts_with(&format!("{key}[")))
            })
            .map(|set| (layer.origin.clone(), set.clone()))
    })
}

// ---------------------------------------------------------------------------------------
// Locating errors

fn locate_error(error: Error, file: &Path, text: &str, layers: &[OverrideLayer]) -> Error {
    match error {
        Error::Invalid { key, rule } => locate_key(file, text, layers, Some(key), None, rule),
        other => other,
    }
}

/// An error about `key`: shown on the override that set it, if one did; else at the key in
/// the file as written (`span` when the caller has it), or unlocated.
fn locate_key(
    file: &Path,
    text: &str,
    layers: &[OverrideLayer],
    key: Option<String>,
    span: Option<Range<usize>>,
    rule: String,
) -> Error {
    if let Some((origin, set)) = key.as_deref().and_then(|k| override_for(layers, k)) {
        return override_error(file, key, rule, &origin, &set, true);
    }
    let span = span.or_else(|| key.as_deref().and_then(|k| find_span(text, k)));
    case_error(file, text, key, span, rule)
}

/// An error shown on the override itself (`--set beam.elements=0`), not on a rewritten file.
fn override_error(
    file: &Path,
    key: Option<String>,
    rule: String,
    origin: &str,
    set: &str,
    on_value: bool,
) -> Error {
    let source = format!("{origin} {set}");
    let start = origin.len() + 1;
    let span = match set.find('=') {
        Some(eq) if on_value && eq + 1 < set.len() => start + eq + 1..source.len(),
        _ => start..source.len().max(start + 1),
    };
    Error::Case(Box::new(CaseError {
        file: file.to_path_buf(),
        key,
        location: None,
        span: Some(span),
        source: source.clone(),
        rule,
        from_override: Some(source),
    }))
}

/// An asymmetric stack is reported on the upper layer of a mirrored pair; if an override
/// changed only the lower one, blame that one instead (the rule names both).
fn blame_changed_mirror(error: Error, count: usize, layers: &[OverrideLayer]) -> Error {
    let Error::Invalid { key, rule } = &error else {
        return error;
    };
    let index = key
        .strip_prefix("laminate.layers[")
        .and_then(|rest| rest.strip_suffix(']'))
        .and_then(|i| i.parse::<usize>().ok());
    match index {
        Some(j) if rule.contains("symmetric") && j < count => {
            let mirror = format!("laminate.layers[{}]", count - 1 - j);
            if override_for(layers, key).is_none() && override_for(layers, &mirror).is_some() {
                Error::invalid(mirror, rule.clone())
            } else {
                error
            }
        }
        _ => error,
    }
}

/// serde's "expected struct BeamInput" in the words of the case file.
fn expected_in_words(message: &str) -> String {
    const TABLES: &[(&str, &str)] = &[
        ("struct CaseInput", "tables [laminate], [beam], [tip_mass], [materials.NAME], [control], [damping], [initial], [simulation]"),
        ("struct DampingInput", "keys `modal_ratio` or `rayleigh`"),
        ("struct LaminateInput", "keys `width` or `width_ratio` and [[laminate.layers]]"),
        ("struct LayerInput", "keys `material`, `thickness`, `role`"),
        ("struct BeamInput", "keys `theory`, `aspect_ratio` or `length`, `elements`, `shear_correction`, `max_frequency` or `modes`"),
        ("struct TipMassInput", "keys `material` with `radius` or `radius_ratio`, or `mass`, `offset`, `rotary_inertia`"),
        ("struct MaterialInput", "keys `youngs_modulus`, `shear_modulus`, `density`, `d31`, `permittivity`"),
        ("struct ControlInput", "keys `law`, `gain`, `voltage_limit`, `saturate`, `bandwidth`, `filter_order`"),
        ("struct InitialInput", "key `tip_deflection_ratio`"),
        ("struct SimulationInput", "keys `end_time`, `output_step`, `time_step`, `closed_loop`"),
    ];
    let mut out = message.to_string();
    for (name, keys) in TABLES {
        out = out.replace(name, &format!("a table with {keys}"));
    }
    out.replace("a sequence", "an array")
}

fn case_error(
    file: &Path,
    text: &str,
    key: Option<String>,
    span: Option<Range<usize>>,
    rule: String,
) -> Error {
    let location = span.as_ref().map(|s| line_column(text, s.start));
    Error::Case(Box::new(CaseError {
        file: file.to_path_buf(),
        key,
        location,
        span,
        source: text.to_string(),
        rule,
        from_override: None,
    }))
}

/// 1-based line and column (in characters) of byte offset `offset`.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

/// The span of the value at `key` (or of its longest existing prefix).
fn find_span(text: &str, key: &str) -> Option<Range<usize>> {
    let root = DeTable::parse(text).ok()?;
    let segments = parse_path(key).ok()?;
    let mut best: Option<Range<usize>> = None;
    let mut table: &DeTable = root.get_ref();
    for (n, segment) in segments.iter().enumerate() {
        let Some((name, value)) = lookup(table, &segment.key) else {
            break;
        };
        let mut value: &Spanned<DeValue> = value;
        best = Some(if n + 1 == segments.len() && segment.index.is_none() {
            value.span()
        } else {
            name.span()
        });
        if let Some(i) = segment.index {
            let Some(item) = value.get_ref().as_array().and_then(|a| a.get(i)) else {
                break;
            };
            value = item;
            best = Some(value.span());
        }
        match value.get_ref().as_table() {
            Some(t) => table = t,
            None => break,
        }
    }
    best.filter(|s| s.end > s.start || s.start > 0)
}

fn lookup<'a, 'i>(
    table: &'a DeTable<'i>,
    key: &str,
) -> Option<(
    &'a Spanned<toml::de::DeString<'i>>,
    &'a Spanned<DeValue<'i>>,
)> {
    table.iter().find(|(k, _)| k.get_ref().as_ref() == key)
}
