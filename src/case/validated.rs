//! The validated case: plain data, every value resolved and checked (what a case file
//! says, with the defaults filled in). Its methods are in the one `impl Case` of the
//! front door (`case/mod.rs`).

use std::path::PathBuf;

use super::overrides::OverrideLayer;
use crate::analysis::options::ResponseOptions;
use crate::budget::Limits;
use crate::control::Controller;
use crate::laminate::{Laminate, Section};
use crate::model::{Attachments, Beam, Layout, TipMass};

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
    /// the tip), [`Model::with_reference`](crate::model::Model::with_reference).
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
