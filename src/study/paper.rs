//! The paper's numerical study, extended: Figure 4 (settling-time ratio against L/h, with
//! and without the tip mass), Figure 5 (the Euler–Bernoulli controller on the Timoshenko
//! beam at L/h = 10), a mesh study of the Figure 5 cases, and the FE frequencies of both
//! theories against the exact frequency equations.

use rayon::prelude::*;
use serde::Serialize;

use crate::analysis::closed_loop::Verdict;
use crate::analysis::modal::modal;
use crate::analysis::response::{simulate, Simulation};
use crate::analytical::{Cantilever, TipBody, UniformBeam};
use crate::case::{Case, STUDY_ORIGIN};
use crate::control::{ControlLaw, Controller, Gain};
use crate::element::Theory;
use crate::error::{Error, Result};
use crate::study::claims::{
    check_claims, largest_settling_jump, refinement, shear_peaks, ClaimCheck, RatioChange,
    Refinement, SettlingJump, ShearPeaks,
};
use crate::study::figure_runs::timoshenko_beam_under;
pub use crate::study::figure_runs::Figure4Mesh;
use crate::study::regularisations::{
    default_regularisations, ratio_changes, run_regularisation, RegularisedStudy,
};
use crate::study::sweep::{run_sweep, status_of_error, Axis, Compare, SweepResult, SweepSpec};

/// The default meshes of the convergence studies (elements).
pub const DEFAULT_MESHES: [usize; 5] = [10, 20, 40, 80, 160];

/// What to run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperOptions {
    /// Figure 4's aspect ratios (default `5:50:0.5`, 91 values).
    pub aspect_ratios: Axis,
    /// Meshes of the convergence study of Figure 4 (the whole sweep on each) and of the
    /// Figure 5 mesh study (default 10, 20, 40, 80, 160 elements).
    pub meshes: Vec<usize>,
    /// Aspect ratio of Figure 5 and the mesh study (the paper's 10).
    pub figure5_aspect_ratio: f64,
    /// Aspect ratios of the frequency check.
    pub frequency_aspect_ratios: Vec<f64>,
    /// Modes of the frequency check.
    pub frequency_modes: usize,
    /// Figure 4's aspect ratios under the regularisations (default `5:50:2.5`, 19 values,
    /// the paper's 5, 7.5, 10, 15, 20, 30, 50 among them).
    pub regularisation_aspect_ratios: Axis,
    /// Run the regularisation study (Figure 4 and the Figure 5 question under damping,
    /// amplifier bandwidth and modal truncation, on every mesh of `meshes`).
    pub regularisations: bool,
}

impl Default for PaperOptions {
    fn default() -> Self {
        PaperOptions {
            aspect_ratios: Axis::parse("beam.aspect_ratio=5:50:0.5").expect("valid built-in axis"),
            meshes: DEFAULT_MESHES.to_vec(),
            figure5_aspect_ratio: 10.0,
            frequency_aspect_ratios: vec![5.0, 10.0, 20.0, 50.0],
            frequency_modes: 3,
            regularisation_aspect_ratios: Axis::parse("beam.aspect_ratio=5:50:2.5")
                .expect("valid built-in axis"),
            regularisations: true,
        }
    }
}

/// One Figure 5 run: the Timoshenko beam under one law.
#[derive(Debug, Clone, Serialize)]
pub struct ControllerRun {
    /// With the tip mass.
    pub tip_mass: bool,
    /// The law.
    pub law: ControlLaw,
    /// The simulation (histories included).
    pub simulation: Simulation,
}

/// One row of the mesh study.
#[derive(Debug, Clone, Serialize)]
pub struct MeshRow {
    /// Elements.
    pub elements: usize,
    /// With the tip mass.
    pub tip_mass: bool,
    /// The law.
    pub law: ControlLaw,
    /// Gain: the Figure 5 gain of the same case (calibrated on the base mesh), held fixed.
    pub gain: f64,
    /// 2 % settling time (s), if settled.
    pub settling_time: Option<f64>,
    /// Asymptotically stable.
    pub stable: bool,
    /// The stability verdict (the same definition as everywhere).
    pub verdict: Verdict,
    /// Largest closed-loop real part (1/s).
    pub max_real_part: f64,
    /// Frequency of the mode with the largest real part (Hz).
    pub least_stable_frequency_hz: f64,
    /// Highest natural frequency of the mesh (Hz).
    pub highest_frequency_hz: f64,
    /// Number of closed-loop modes (conjugate pairs counted once) with `Re λ > 0`.
    pub unstable_modes: usize,
    /// Lowest frequency among them (Hz).
    pub lowest_unstable_frequency_hz: Option<f64>,
    /// `Re λ` of that lowest growing mode (1/s).
    pub lowest_unstable_real_part: Option<f64>,
    /// Lowest natural frequency of the mesh (Hz).
    pub first_frequency_hz: f64,
}

/// A mesh-study run that gave no result (refused by a resource limit, or failed).
#[derive(Debug, Clone, Serialize)]
pub struct MeshFailure {
    /// Elements.
    pub elements: usize,
    /// With the tip mass.
    pub tip_mass: bool,
    /// The law.
    pub law: ControlLaw,
    /// `refused: …` or `failed: …`.
    pub status: String,
}

/// One row of the frequency check.
#[derive(Debug, Clone, Serialize)]
pub struct FrequencyRow {
    /// `L/h`.
    pub aspect_ratio: f64,
    /// Theory.
    pub theory: Theory,
    /// With the tip mass.
    pub tip_mass: bool,
    /// Mode number (1-based).
    pub mode: usize,
    /// FE frequency with the case's mesh (Hz).
    pub finite_element_hz: f64,
    /// Exact frequency equation (Hz).
    pub exact_hz: f64,
    /// `(FE − exact)/exact`.
    pub relative_error: f64,
}

/// What the study was run on, for the report's text (every number there comes from here or
/// from the results).
#[derive(Debug, Clone, Serialize)]
pub struct StudyInputs {
    /// The layers, bottom to top: material name and thickness (m).
    pub layers: Vec<(String, f64)>,
    /// Beam width `b` (m).
    pub width: f64,
    /// Total thickness `h` (m).
    pub thickness: f64,
    /// The tip mass of the base case: mass (kg) and the offset of its centre beyond the
    /// tip (m; the radius of a sphere touching the tip).
    pub tip_mass: Option<(f64, f64)>,
    /// Initial tip deflection over the length, `W(L,0)/L`.
    pub tip_deflection_ratio: f64,
    /// The voltage limit every gain is calibrated to (V).
    pub voltage_limit: f64,
}

/// The whole study.
#[derive(Debug, Clone, Serialize)]
pub struct PaperStudy {
    /// Options used.
    pub options: PaperOptions,
    /// What it was run on.
    pub inputs: StudyInputs,
    /// Elements of the base case (the paper's 10).
    pub elements: usize,
    /// Shear cut-off frequency `√(kGA/I3)/2π` of the Timoshenko beam (Hz): above it lies
    /// the second (shear) spectrum.
    pub shear_cutoff_hz: f64,
    /// Tip mass over beam mass at the Figure 5 aspect ratio.
    pub tip_mass_ratio: f64,
    /// Figure 4: settling-time ratio sweep, both tip-mass settings.
    pub figure4: SweepResult,
    /// The paper's trend claims tested on `figure4`.
    pub claims: Vec<ClaimCheck>,
    /// What refinement does to each of `claims` (`figure4_meshes`' two finest meshes).
    pub claims_under_refinement: Vec<Refinement>,
    /// The largest jump of the Timoshenko settling time between neighbours in `figure4`.
    pub settling_jump: Option<SettlingJump>,
    /// Which Timoshenko peaks of `figure4` sit on a crest above the shear cut-off.
    pub shear_peaks: ShearPeaks,
    /// Per tip-mass setting: the largest change of the ratio between the two finest meshes
    /// of `figure4_meshes`, and between the first and the last.
    pub ratio_changes: Vec<(Option<RatioChange>, Option<RatioChange>)>,
    /// Figure 4 on every mesh of `options.meshes` (the base mesh's is `figure4` again).
    pub figure4_meshes: Vec<Figure4Mesh>,
    /// Figure 5: tip mass off/on × law (Euler–Bernoulli, Timoshenko) on the Timoshenko beam.
    pub figure5: Vec<ControllerRun>,
    /// Mesh study of the Figure 5 cases.
    pub mesh_study: Vec<MeshRow>,
    /// Mesh-study runs that gave no result; the others are complete.
    pub mesh_failures: Vec<MeshFailure>,
    /// FE against exact frequencies.
    pub frequencies: Vec<FrequencyRow>,
    /// Figure 4 and the Figure 5 question under each regularisation (empty when not run).
    pub regularised: Vec<RegularisedStudy>,
}

fn require_tip_mass(base: &Case) -> Result<()> {
    if base.tip_mass.is_none() {
        return Err(Error::invalid_key("tip_mass", "the paper's study compares the beam with and without its tip mass: the case needs a [tip_mass]"));
    }
    if !base.controller.gain.is_calibrated() {
        return Err(Error::invalid_key(
            "control",
            "the paper's study calibrates every gain: give voltage_limit, not gain",
        ));
    }
    Ok(())
}

/// Runs the study. `tick` is called once per finished unit of work (Figure 4 points, then
/// the Figure 5 and mesh runs), for a progress bar; [`work_units`] gives their number.
pub fn run_paper(
    base: &Case,
    options: &PaperOptions,
    tick: &(dyn Fn() + Sync),
    interrupted: &(dyn Fn() -> bool + Sync),
) -> Result<PaperStudy> {
    require_tip_mass(base)?;
    let spec = figure4_spec(options.aspect_ratios.clone());
    let figure4 = run_sweep(base, &spec, None, tick, interrupted)?;
    let elements = base.beam.elements;
    let figure4_meshes = figure4_on_meshes(base, options, &spec, &figure4, tick, interrupted)?;
    let a = options.figure5_aspect_ratio;
    let figure5 = figure5_runs(base, a, tick)?;
    let (mesh_study, mesh_failures) = mesh_study(base, options, &figure5, tick, interrupted)?;
    let frequencies = frequency_check(base, options)?;
    tick();
    let section = &base.section;
    let beam_mass = section.mass_per_length * a * section.thickness;
    let shear_cutoff_hz =
        (section.shear_stiffness / section.rotary_inertia).sqrt() / (2.0 * std::f64::consts::PI);
    let regularised = if options.regularisations {
        let coarse = figure4_spec(options.regularisation_aspect_ratios.clone());
        default_regularisations(shear_cutoff_hz)
            .iter()
            .map(|r| run_regularisation(base, r, &coarse, &options.meshes, a, tick, interrupted))
            .collect::<Result<Vec<_>>>()?
    } else {
        Vec::new()
    };
    let claims = check_claims(&figure4);
    Ok(PaperStudy {
        options: options.clone(),
        inputs: study_inputs(base),
        elements,
        shear_cutoff_hz,
        tip_mass_ratio: base.tip_mass.map_or(0.0, |t| t.mass / beam_mass),
        claims_under_refinement: refinement(
            &claims,
            &figure4_meshes
                .iter()
                .map(|m| m.claims.as_slice())
                .collect::<Vec<_>>(),
        ),
        claims,
        settling_jump: largest_settling_jump(&figure4),
        shear_peaks: shear_peaks(&figure4, shear_cutoff_hz),
        ratio_changes: ratio_changes(&figure4_meshes.iter().map(|m| &m.sweep).collect::<Vec<_>>()),
        figure4,
        figure4_meshes,
        figure5,
        mesh_study,
        mesh_failures,
        frequencies,
        regularised,
    })
}

/// Figure 4's sweep over `aspect_ratios`: both tip-mass settings, both theories.
fn figure4_spec(aspect_ratios: Axis) -> SweepSpec {
    SweepSpec {
        axes: vec![
            aspect_ratios,
            Axis::parse("tip_mass=off,on").expect("valid built-in axis"),
        ],
        compare: Compare::Theory,
    }
}

/// Figure 4 against the mesh: the same sweep on every mesh of the list (the base mesh's is
/// `figure4` again), and the claims on each.
fn figure4_on_meshes(
    base: &Case,
    options: &PaperOptions,
    spec: &SweepSpec,
    figure4: &SweepResult,
    tick: &(dyn Fn() + Sync),
    interrupted: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<Figure4Mesh>> {
    options
        .meshes
        .iter()
        .map(|&n| {
            if n == base.beam.elements {
                Ok(Figure4Mesh::of(n, figure4.clone()))
            } else {
                Figure4Mesh::run(base, n, spec, tick, interrupted)
            }
        })
        .collect()
}

/// Figure 5: the Timoshenko beam at `a` under both laws, with and without the tip mass, in
/// the order (tip mass off, Euler–Bernoulli), (off, Timoshenko), (on, …), (on, …). The
/// Timoshenko law runs first: its settling fixes the common window of the figure.
fn figure5_runs(base: &Case, a: f64, tick: &(dyn Fn() + Sync)) -> Result<Vec<ControllerRun>> {
    let elements = base.beam.elements;
    let run_one =
        |tip_mass: bool, law: ControlLaw, history_end: Option<f64>| -> Result<ControllerRun> {
            let case = timoshenko_beam_under(base, a, tip_mass, law, elements)?;
            let model = case.model()?;
            let mut response = case.response;
            response.history_end = history_end;
            let simulation = simulate(&model, &case.controller, &response)?;
            tick();
            Ok(ControllerRun {
                tip_mass,
                law,
                simulation,
            })
        };
    let own: Vec<ControllerRun> = [false, true]
        .par_iter()
        .map(|&tip| run_one(tip, ControlLaw::Timoshenko, None))
        .collect::<Result<_>>()?;
    let window = own
        .iter()
        .filter_map(|r| r.simulation.history.time.last().copied())
        .fold(0.0, f64::max);
    let other: Vec<ControllerRun> = [false, true]
        .par_iter()
        .map(|&tip| {
            run_one(
                tip,
                ControlLaw::EulerBernoulli,
                (window > 0.0).then_some(window),
            )
        })
        .collect::<Result<_>>()?;
    let mut figure5: Vec<ControllerRun> = Vec::new();
    for (t, e) in own.into_iter().zip(other) {
        figure5.push(e);
        figure5.push(t);
    }
    Ok(figure5)
}

/// The mesh study at the Figure 5 gains, held fixed so that only the mesh changes: a row
/// per mesh, tip-mass setting and law; a run that is refused or fails is reported apart,
/// and the others are kept.
fn mesh_study(
    base: &Case,
    options: &PaperOptions,
    figure5: &[ControllerRun],
    tick: &(dyn Fn() + Sync),
    interrupted: &(dyn Fn() -> bool + Sync),
) -> Result<(Vec<MeshRow>, Vec<MeshFailure>)> {
    let gain_of = |tip: bool, law: ControlLaw| {
        figure5
            .iter()
            .find(|r| r.tip_mass == tip && r.law == law)
            .map_or(0.0, |r| r.simulation.gain)
    };
    let runs: Vec<(bool, ControlLaw)> = [false, true]
        .into_iter()
        .flat_map(|tip| [ControlLaw::EulerBernoulli, ControlLaw::Timoshenko].map(|law| (tip, law)))
        .collect();
    let mesh_cases: Vec<(usize, bool, ControlLaw)> = options
        .meshes
        .iter()
        .flat_map(|&n| runs.iter().map(move |&(tip, law)| (n, tip, law)))
        .collect();
    let mesh_study_rows: Vec<Result<MeshRow>> = mesh_cases
        .par_iter()
        .map(|&(elements, tip_mass, law)| {
            if interrupted() {
                return Err(Error::Interrupted);
            }
            let case =
                timoshenko_beam_under(base, options.figure5_aspect_ratio, tip_mass, law, elements)?;
            let row = mesh_row(&case, (elements, tip_mass, law), gain_of(tip_mass, law))?;
            tick();
            Ok(row)
        })
        .collect::<Vec<Result<MeshRow>>>();
    let mut mesh_study = Vec::new();
    let mut mesh_failures = Vec::new();
    for (&(elements, tip_mass, law), row) in mesh_cases.iter().zip(mesh_study_rows) {
        match row {
            Ok(row) => mesh_study.push(row),
            Err(e) if interrupted() => return Err(e),
            Err(e) => mesh_failures.push(MeshFailure {
                elements,
                tip_mass,
                law,
                status: status_of_error(&e),
            }),
        }
    }
    Ok((mesh_study, mesh_failures))
}

/// One mesh-study run: `case` (the Timoshenko beam on one mesh, with or without the tip
/// mass) under `law` at the fixed `gain`.
fn mesh_row(
    case: &Case,
    (elements, tip_mass, law): (usize, bool, ControlLaw),
    gain: f64,
) -> Result<MeshRow> {
    case.check(crate::budget::Work::ClosedLoop {
        calibrate: false,
        dense: case.response.route == crate::analysis::options::Route::Dense,
    })?;
    let model = case.model()?;
    let mut response = case.response;
    response.record_history = false;
    let controller = Controller {
        law,
        gain: Gain::Fixed(gain),
        saturation: None,
    };
    // A loop that grows by more than e^709 within the peak window (the
    // Euler–Bernoulli law on a fine Timoshenko mesh) has no finite peak to report,
    // but its verdict and growth rates are still results.
    let (settling_time, stability) = match simulate(&model, &controller, &response) {
        Ok(sim) => (sim.settling_time, sim.stability),
        Err(e) => {
            let stability =
                crate::analysis::response::closed_loop(&model, law, gain, &response)?.stability();
            if stability.verdict != Verdict::Unstable {
                return Err(e);
            }
            (None, stability)
        }
    };
    let plant = modal(&model, 0)?;
    // Growing modes: certified Re λ > 0 (the same definition as the verdict).
    let unstable = &stability.growing_modes;
    let lowest = unstable
        .iter()
        .min_by(|a, b| a[1].total_cmp(&b[1]))
        .copied();
    Ok(MeshRow {
        elements,
        tip_mass,
        law,
        gain,
        settling_time,
        stable: stability.stable,
        verdict: stability.verdict,
        max_real_part: stability.max_real_part,
        least_stable_frequency_hz: stability.least_stable.frequency_hz,
        highest_frequency_hz: *plant.frequencies_hz.last().expect("at least one mode"),
        unstable_modes: unstable.len(),
        lowest_unstable_frequency_hz: lowest.map(|[_, im]| im / (2.0 * std::f64::consts::PI)),
        lowest_unstable_real_part: lowest.map(|[re, _]| re),
        first_frequency_hz: plant.frequencies_hz[0],
    })
}

/// What the study runs on, from the base case: its layers, width, thickness, tip mass,
/// initial deflection and voltage limit.
fn study_inputs(base: &Case) -> StudyInputs {
    let section = &base.section;
    StudyInputs {
        layers: base
            .laminate
            .layers
            .iter()
            .map(|l| (l.material.name.clone(), l.thickness))
            .collect(),
        width: section.width,
        thickness: section.thickness,
        tip_mass: base.tip_mass.map(|t| (t.mass, t.offset)),
        tip_deflection_ratio: base.response.tip_deflection_ratio,
        voltage_limit: base.controller.gain.voltage_limit().unwrap_or(f64::NAN),
    }
}

impl PaperStudy {
    /// Mesh-study runs that gave no result.
    pub(crate) fn failed_mesh_rows(&self) -> usize {
        self.mesh_failures.len()
    }

    /// The sweeps of the study, each once: Figure 4 on the base mesh and on the other
    /// meshes of the convergence study, and those of the regularisation study.
    fn sweeps(&self) -> impl Iterator<Item = &SweepResult> {
        std::iter::once(&self.figure4)
            .chain(
                self.figure4_meshes
                    .iter()
                    .filter(|m| m.elements != self.elements)
                    .map(|m| &m.sweep),
            )
            .chain(
                self.regularised
                    .iter()
                    .flat_map(|r| r.meshes.iter().map(|m| &m.sweep)),
            )
    }

    /// Points (sweep points and mesh-study runs) that gave no result.
    pub fn failed_points(&self) -> usize {
        self.sweeps().map(|s| s.failed_points()).sum::<usize>() + self.failed_mesh_rows()
    }

    /// All points (sweep points and mesh-study runs).
    pub fn points(&self) -> usize {
        self.sweeps().map(|s| s.rows.len()).sum::<usize>()
            + self.mesh_study.len()
            + self.mesh_failures.len()
    }
}

/// Units of work [`run_paper`] reports through `tick` for a base case of `elements`.
pub fn work_units(options: &PaperOptions, elements: usize) -> usize {
    let sweeps = 1 + options.meshes.iter().filter(|&&n| n != elements).count();
    let regularised = if options.regularisations {
        let settings = default_regularisations(0.0).len();
        settings
            * options.meshes.len()
            * (2 * options.regularisation_aspect_ratios.values.len() + 2)
    } else {
        0
    };
    2 * options.aspect_ratios.values.len() * sweeps + 4 + 4 * options.meshes.len() + 1 + regularised
}

fn frequency_check(base: &Case, options: &PaperOptions) -> Result<Vec<FrequencyRow>> {
    let mut rows = Vec::new();
    for &aspect in &options.frequency_aspect_ratios {
        for theory in Theory::ALL {
            for tip_mass in [false, true] {
                let mut sets = vec![
                    format!("beam.theory=\"{}\"", theory.key()),
                    format!("beam.aspect_ratio={aspect}"),
                ];
                if !tip_mass {
                    sets.push("tip_mass=none".into());
                }
                let case = base.with_set(STUDY_ORIGIN, &sets)?;
                let s = &case.section;
                let beam = UniformBeam {
                    mass_per_length: s.mass_per_length,
                    rotary_inertia_per_length: s.rotary_inertia,
                    bending_stiffness: s.bending_stiffness,
                    shear_stiffness: s.shear_stiffness,
                    length: case.beam.length,
                };
                let body = case.tip_mass.map(|t| TipBody {
                    mass: t.mass,
                    offset: t.offset,
                    rotary_inertia: t.rotary_inertia,
                });
                let n = options.frequency_modes;
                let exact = Cantilever::new(theory.into(), &beam, body.as_ref())?.frequencies(n)?;
                let fe = modal(&case.model()?, 0)?.angular_frequencies;
                for (k, w) in exact.iter().enumerate().take(fe.len()) {
                    let two_pi = 2.0 * std::f64::consts::PI;
                    rows.push(FrequencyRow {
                        aspect_ratio: aspect,
                        theory,
                        tip_mass,
                        mode: k + 1,
                        finite_element_hz: fe[k] / two_pi,
                        exact_hz: w / two_pi,
                        relative_error: fe[k] / w - 1.0,
                    });
                }
            }
        }
    }
    Ok(rows)
}
