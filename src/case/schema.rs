//! The schema of a case file: the serde structs it is read into (unknown keys are
//! errors), and serde's messages about them in the words of the file.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::analysis::options::Route;
use crate::control::ControlLaw;
use crate::element::Theory;
use crate::laminate::Role;
use crate::support::Support;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CaseInput {
    pub(super) laminate: Option<LaminateInput>,
    #[serde(default)]
    pub(super) laminates: BTreeMap<String, LaminateInput>,
    pub(super) beam: BeamInput,
    pub(super) tip_mass: Option<TipMassInput>,
    #[serde(default)]
    pub(super) materials: BTreeMap<String, MaterialInput>,
    #[serde(default)]
    pub(super) control: ControlInput,
    #[serde(default)]
    pub(super) initial: InitialInput,
    #[serde(default)]
    pub(super) simulation: SimulationInput,
    #[serde(default)]
    pub(super) damping: DampingInput,
    #[serde(default)]
    pub(super) masses: Vec<MassInput>,
    #[serde(default)]
    pub(super) springs: Vec<SpringInput>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MassInput {
    pub(super) position: Option<f64>,
    pub(super) x: Option<f64>,
    pub(super) mass: f64,
    pub(super) offset: Option<f64>,
    pub(super) rotary_inertia: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SpringInput {
    pub(super) position: Option<f64>,
    pub(super) x: Option<f64>,
    pub(super) translational: Option<f64>,
    pub(super) rotational: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DampingInput {
    pub(super) modal_ratio: Option<f64>,
    pub(super) rayleigh: Option<[f64; 2]>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ControlInput {
    pub(super) law: Option<ControlLaw>,
    pub(super) gain: Option<GainInput>,
    pub(super) calibrate: Option<String>,
    pub(super) voltage_limit: Option<f64>,
    pub(super) saturate: Option<bool>,
    pub(super) bandwidth: Option<f64>,
    pub(super) filter_order: Option<u8>,
}

/// `control.gain`: one number for every channel, or one per channel.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum GainInput {
    One(f64),
    Each(Vec<f64>),
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct InitialInput {
    pub(super) tip_deflection_ratio: Option<f64>,
    pub(super) position: Option<f64>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SimulationInput {
    pub(super) end_time: Option<f64>,
    pub(super) output_step: Option<f64>,
    pub(super) time_step: Option<f64>,
    pub(super) closed_loop: Option<Route>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LaminateInput {
    pub(super) width: Option<f64>,
    pub(super) width_ratio: Option<f64>,
    pub(super) layers: Vec<LayerInput>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LayerInput {
    pub(super) material: String,
    pub(super) thickness: f64,
    pub(super) role: Role,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BeamInput {
    #[serde(default = "default_theory")]
    pub(super) theory: Theory,
    pub(super) aspect_ratio: Option<f64>,
    pub(super) length: Option<f64>,
    pub(super) elements: Option<usize>,
    pub(super) shear_correction: Option<f64>,
    pub(super) max_frequency: Option<f64>,
    pub(super) modes: Option<usize>,
    pub(super) left: Option<Support>,
    pub(super) right: Option<Support>,
    #[serde(default)]
    pub(super) segments: Vec<SegmentInput>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SegmentInput {
    pub(super) laminate: Option<String>,
    pub(super) fraction: Option<f64>,
    pub(super) length: Option<f64>,
    pub(super) elements: usize,
    pub(super) patch: Option<String>,
}

fn default_theory() -> Theory {
    Theory::Timoshenko
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct TipMassInput {
    pub(super) material: Option<String>,
    pub(super) radius_ratio: Option<f64>,
    pub(super) radius: Option<f64>,
    pub(super) mass: Option<f64>,
    pub(super) offset: Option<f64>,
    pub(super) rotary_inertia: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MaterialInput {
    pub(super) youngs_modulus: Option<f64>,
    pub(super) shear_modulus: Option<f64>,
    pub(super) density: Option<f64>,
    pub(super) d31: Option<f64>,
    pub(super) permittivity: Option<f64>,
}

/// serde's "expected struct BeamInput" in the words of the case file.
pub(super) fn expected_in_words(message: &str) -> String {
    const TABLES: &[(&str, &str)] = &[
        ("struct CaseInput", "tables [laminate], [laminates.NAME], [beam], [[beam.segments]], [tip_mass], [materials.NAME], [control], [damping], [initial], [simulation], [[masses]], [[springs]]"),
        ("struct MassInput", "keys `position` (fraction of L) or `x` (m), `mass`, `offset`, `rotary_inertia`"),
        ("struct SpringInput", "keys `position` (fraction of L) or `x` (m), `translational`, `rotational`"),
        ("struct DampingInput", "keys `modal_ratio` or `rayleigh`"),
        ("struct LaminateInput", "keys `width` or `width_ratio` and [[laminate.layers]]"),
        ("struct LayerInput", "keys `material`, `thickness`, `role`"),
        ("struct BeamInput", "keys `theory`, `aspect_ratio` or `length`, `elements`, `left`, `right`, `shear_correction`, `max_frequency` or `modes`, and [[beam.segments]]"),
        ("struct SegmentInput", "keys `laminate`, `fraction` (of L) or `length` (m), `elements`, `patch`"),
        ("struct TipMassInput", "keys `material` with `radius` or `radius_ratio`, or `mass`, `offset`, `rotary_inertia`"),
        ("struct MaterialInput", "keys `youngs_modulus`, `shear_modulus`, `density`, `d31`, `permittivity`"),
        ("struct ControlInput", "keys `law`, `gain` (a number, or one per channel), `voltage_limit`, `calibrate`, `saturate`, `bandwidth`, `filter_order`"),
        ("enum GainInput", "a number or an array of numbers"),
        ("struct InitialInput", "keys `tip_deflection_ratio`, `position`"),
        ("struct SimulationInput", "keys `end_time`, `output_step`, `time_step`, `closed_loop`"),
    ];
    let mut out = message.to_string();
    for (name, keys) in TABLES {
        out = out.replace(name, &format!("a table with {keys}"));
    }
    out.replace("a sequence", "an array")
}
