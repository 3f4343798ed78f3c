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
//!
//! The file's schema is in `schema.rs`, its resolution into a validated [`Case`] in
//! `resolve.rs`, the overrides in `overrides.rs` and the locating of errors (key, line,
//! column, span) in `locate.rs`.

mod locate;
mod overrides;
mod resolve;
mod schema;

use std::path::{Path, PathBuf};

use toml::de::DeTable;

use crate::analysis::options::Route;
use crate::analysis::response::ResponseOptions;
use crate::budget::{Limits, Work};
use crate::control::Controller;
use crate::error::{CaseError, Error, Result};
use crate::laminate::{Laminate, Section};
use crate::model::{Attachments, Beam, Layout, Model, TipMass};

use locate::{case_error, line_column, locate_error, locate_key, override_error};
use overrides::apply_layers;
use resolve::resolve;
use schema::{expected_in_words, CaseInput};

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
    /// Point masses and grounded springs along the beam (`[[masses]]`, `[[springs]]`).
    pub attachments: Attachments,
    /// The segments, their laminates and mesh, and the end supports (one segment of
    /// `[laminate]`, clamped–free, without `[[beam.segments]]`).
    pub layout: Layout,
    /// `G_j / G` of each channel from a `control.gain` list (empty: every channel at `G`).
    pub channel_gain_ratios: Vec<f64>,
    /// `initial.position`: the response's reference point as a fraction of `L` (`None`:
    /// the tip), [`Model::with_reference`].
    pub initial_position: Option<f64>,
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
            .map_err(|e| self.locate(e))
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
        let cantilever = crate::model::Layout::cantilever(&self.section, &self.beam);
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
