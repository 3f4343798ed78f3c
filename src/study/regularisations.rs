//! Figure 4 and the Figure 5 question under physical regularisations of the loop
//! ([`crate::dynamics`]): which of structural damping, a finite amplifier bandwidth and a
//! modal truncation make the 500 V calibration, and so Figure 4, converge under mesh
//! refinement, and whether the Euler–Bernoulli controller still destabilises the
//! Timoshenko beam with them.

use rayon::prelude::*;
use serde::Serialize;

use crate::analysis::closed_loop::Verdict;
use crate::analysis::response::simulate;
use crate::case::{Case, STUDY_ORIGIN};
use crate::control::ControlLaw;
use crate::error::Result;
use crate::study::claims::{ratio_change, refinement, RatioChange, Refinement};
use crate::study::figure_runs::{timoshenko_beam_under, Figure4Mesh};
use crate::study::sweep::{status_of_error, SweepResult, SweepSpec};

/// The largest change of the ratio between the two finest meshes (both tip-mass settings)
/// below which a regularised Figure 4 counts as converged.
pub const CONVERGED_CHANGE: f64 = 0.005;

/// One regularisation of the study: case overrides and their description.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Regularisation {
    /// Short name, used in file names (`damping`, `bandwidth`, `truncation`).
    pub name: String,
    /// What it stands for, in words (its values: [`RegularisedStudy::setting`]).
    pub label: String,
    /// The `--set` overrides that apply it.
    pub overrides: Vec<String>,
}

/// The study's regularisations at physically stated settings: 1 % modal damping (a
/// laminated beam with bonded piezo layers: 0.5–2 %); stiffness-proportional (Rayleigh
/// `β`) damping of 1 % at the shear cut-off `shear_cutoff_hz`, which damps the mesh's
/// high modes and leaves the fundamental's (ζ ≈ 6e-5 at 1.7 kHz) to the controller; a
/// first-order amplifier of 20 kHz bandwidth (piezo drive amplifiers: 10–50 kHz into a few
/// nF); and the reduced-order model of the modes below the shear cut-off.
pub(crate) fn default_regularisations(shear_cutoff_hz: f64) -> Vec<Regularisation> {
    vec![
        Regularisation {
            name: "damping".into(),
            label: "the same damping ratio in every mode".into(),
            overrides: vec!["damping.modal_ratio=0.01".into()],
        },
        Regularisation {
            name: "rayleigh".into(),
            label: format!(
                "stiffness-proportional damping, ζ = 1 % at the shear cut-off ({:.0} kHz)",
                shear_cutoff_hz / 1e3
            ),
            overrides: vec![format!(
                "damping.rayleigh=[0, {:e}]",
                2.0 * 0.01 / (2.0 * std::f64::consts::PI * shear_cutoff_hz)
            )],
        },
        Regularisation {
            name: "bandwidth".into(),
            label: "a piezo drive amplifier's bandwidth".into(),
            overrides: vec!["control.bandwidth=20000".into()],
        },
        Regularisation {
            name: "truncation".into(),
            label: "the bending spectrum only (a designer's reduced-order model)".into(),
            overrides: vec![format!("beam.max_frequency={shear_cutoff_hz}")],
        },
    ]
}

/// The Figure 5 question on one mesh under one regularisation: the Euler–Bernoulli law on
/// the Timoshenko beam, gain calibrated to the case's limit.
#[derive(Debug, Clone, Serialize)]
pub struct Figure5Check {
    /// Elements.
    pub elements: usize,
    /// With the tip mass.
    pub tip_mass: bool,
    /// Calibrated gain, if the run gave a result.
    pub gain: Option<f64>,
    /// Verdict.
    pub verdict: Option<Verdict>,
    /// Largest closed-loop real part (1/s) and its error bound.
    pub max_real_part: Option<(f64, f64)>,
    /// Frequency of the mode with the largest real part (Hz).
    pub least_stable_frequency_hz: Option<f64>,
    /// 2 % settling time (s), if it settles.
    pub settling_time: Option<f64>,
    /// `ok`, or why there is no result.
    pub status: String,
}

/// One regularisation's study.
#[derive(Debug, Clone, Serialize)]
pub struct RegularisedStudy {
    /// The regularisation.
    pub regularisation: Regularisation,
    /// Its values as the resolved case has them (`modal damping ζ = 1 %`, …).
    pub setting: String,
    /// Figure 4 (coarse grid) per mesh.
    pub meshes: Vec<Figure4Mesh>,
    /// What refinement does to each claim (the first mesh against the two finest).
    pub claims_under_refinement: Vec<Refinement>,
    /// Per tip-mass setting (off, on): the largest ratio change between the two finest
    /// meshes, and between the first and the finest.
    pub ratio_changes: Vec<(Option<RatioChange>, Option<RatioChange>)>,
    /// The Figure 5 question per mesh and tip-mass setting.
    pub figure5: Vec<Figure5Check>,
}

impl RegularisedStudy {
    /// `label: setting`, for running text.
    pub fn description(&self) -> String {
        format!("{}: {}", self.regularisation.label, self.setting)
    }

    /// The largest ratio change between the two finest meshes over both tip-mass settings
    /// (`None` without one).
    pub(crate) fn finest_change(&self) -> Option<f64> {
        let changes: Vec<f64> = self
            .ratio_changes
            .iter()
            .filter_map(|(finest, _)| finest.as_ref().map(|c| c.largest))
            .collect();
        (changes.len() == self.ratio_changes.len() && !changes.is_empty())
            .then(|| changes.iter().copied().fold(0.0, f64::max))
    }

    /// Whether Figure 4 converged under this regularisation ([`CONVERGED_CHANGE`]).
    pub fn converged(&self) -> bool {
        self.finest_change().is_some_and(|c| c <= CONVERGED_CHANGE)
    }
}

/// Per tip-mass setting (off, on): the largest ratio change between the two last sweeps,
/// and between the first and the last.
pub(crate) fn ratio_changes(
    sweeps: &[&SweepResult],
) -> Vec<(Option<RatioChange>, Option<RatioChange>)> {
    [false, true]
        .into_iter()
        .map(|tip| match sweeps {
            [first, .., fine] => (
                ratio_change(sweeps[sweeps.len() - 2], fine, tip),
                ratio_change(first, fine, tip),
            ),
            _ => (None, None),
        })
        .collect()
}

/// Runs one regularisation: Figure 4 (`spec`) on every mesh, and the Figure 5 question at
/// `figure5_aspect_ratio` on every mesh; refinement is judged from the first mesh to the
/// two finest.
pub(crate) fn run_regularisation(
    base: &Case,
    regularisation: &Regularisation,
    spec: &SweepSpec,
    meshes: &[usize],
    figure5_aspect_ratio: f64,
    tick: &(dyn Fn() + Sync),
    interrupted: &(dyn Fn() -> bool + Sync),
) -> Result<RegularisedStudy> {
    let regularised = base.with_set(STUDY_ORIGIN, &regularisation.overrides)?;
    let runs = meshes
        .iter()
        .map(|&n| Figure4Mesh::run(&regularised, n, spec, tick, interrupted))
        .collect::<Result<Vec<_>>>()?;
    let cases: Vec<(usize, bool)> = meshes
        .iter()
        .flat_map(|&n| [false, true].map(|tip| (n, tip)))
        .collect();
    let figure5 = cases
        .par_iter()
        .map(|&(elements, tip_mass)| -> Result<Figure5Check> {
            let case = timoshenko_beam_under(
                &regularised,
                figure5_aspect_ratio,
                tip_mass,
                ControlLaw::EulerBernoulli,
                elements,
            )?;
            let mut response = case.response;
            response.record_history = false;
            // Refused by the budget, or failed: a row with its status.
            let outcome = case
                .check(case.closed_loop_work())
                .and_then(|()| case.model())
                .and_then(|model| simulate(&model, &case.controller, &response));
            tick();
            Ok(match outcome {
                Ok(sim) => Figure5Check {
                    elements,
                    tip_mass,
                    gain: Some(sim.gain),
                    verdict: Some(sim.stability.verdict),
                    max_real_part: Some((
                        sim.stability.max_real_part,
                        sim.stability.max_real_part_error,
                    )),
                    least_stable_frequency_hz: Some(sim.stability.least_stable.frequency_hz),
                    settling_time: sim.settling_time,
                    status: "ok".into(),
                },
                Err(e) => Figure5Check {
                    elements,
                    tip_mass,
                    gain: None,
                    verdict: None,
                    max_real_part: None,
                    least_stable_frequency_hz: None,
                    settling_time: None,
                    status: status_of_error(&e),
                },
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let sweeps: Vec<&SweepResult> = runs.iter().map(|m| &m.sweep).collect();
    let base_claims = runs.first().map(|m| m.claims.clone()).unwrap_or_default();
    Ok(RegularisedStudy {
        regularisation: regularisation.clone(),
        setting: regularised.response.dynamics.describe(),
        claims_under_refinement: refinement(
            &base_claims,
            &runs.iter().map(|m| m.claims.as_slice()).collect::<Vec<_>>(),
        ),
        ratio_changes: ratio_changes(&sweeps),
        meshes: runs,
        figure5,
    })
}
