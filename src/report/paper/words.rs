//! The wording the paper study's outputs share: the names of the laws and verdicts, the
//! tip-mass settings, settling times in milliseconds, the claims' verdicts, the point of a
//! Figure 4 sweep at an aspect ratio, and the ratio curves of Figure 4 on several meshes. Every other file of the report imports from here
//! (and from below: plots, sweeps, the study), never from each other's siblings.

use crate::analysis::closed_loop::Verdict;
use crate::control::ControlLaw;
use crate::report::plot::Series;
use crate::study::claims::{ratios, ClaimCheck, Refinement};
use crate::study::sweep::{PointResult, SweepResult};

/// The aspect ratios of the report's per-mesh tables (those on the study's grid).
pub const TABLE_ASPECT_RATIOS: [f64; 7] = [5.0, 7.5, 10.0, 15.0, 20.0, 30.0, 50.0];

/// A settling time in ms to 2 decimals (`12.34 ms`), or `not settled`.
pub(super) fn ms(t: Option<f64>) -> String {
    t.map_or("not settled".into(), |t| format!("{:.2} ms", t * 1e3))
}

/// The law with its equation number: `Euler–Bernoulli law (21a)`.
pub(super) fn law_name(law: ControlLaw) -> &'static str {
    match law {
        ControlLaw::EulerBernoulli => "Euler–Bernoulli law (21a)",
        ControlLaw::Timoshenko => "Timoshenko law (21b)",
        ControlLaw::None => "no control",
    }
}

/// The law without its equation number: `Euler–Bernoulli law`.
pub(super) fn law_short(law: ControlLaw) -> &'static str {
    match law {
        ControlLaw::EulerBernoulli => "Euler–Bernoulli law",
        ControlLaw::Timoshenko => "Timoshenko law",
        ControlLaw::None => "no control",
    }
}

/// The verdict as the report words it (an unstable loop in capitals).
pub(super) fn verdict(v: Verdict) -> &'static str {
    match v {
        Verdict::AsymptoticallyStable => "stable",
        Verdict::Marginal => "marginal",
        Verdict::Unstable => "UNSTABLE",
        Verdict::Undecided => "undecided",
    }
}

/// The point of a Figure 4 sweep (first axis L/h) at `aspect` with or without the tip mass.
pub(super) fn figure4_point(sweep: &SweepResult, aspect: f64, tip: bool) -> Option<&PointResult> {
    sweep.rows.iter().find(|r| {
        r.tip_mass == tip
            && r.values[0]
                .number()
                .is_some_and(|a| (a - aspect).abs() < 1e-9)
    })
}

/// `without`, `with` or `with vs without`.
pub(super) fn tip_setting(tip: Option<bool>) -> &'static str {
    match tip {
        Some(false) => "without",
        Some(true) => "with",
        None => "with vs without",
    }
}

/// `holds`, `mostly` (at least half of the points) or `does not hold`.
pub(super) fn claim_verdict(c: &ClaimCheck) -> &'static str {
    if c.holds() {
        "holds"
    } else if c.points > 0 && c.fraction() >= 0.5 {
        "mostly, not throughout"
    } else {
        "does not hold"
    }
}

/// What refinement does to a claim, in words.
pub(super) fn refinement_words(r: Refinement) -> &'static str {
    match r {
        Refinement::Survives => "survives",
        Refinement::DoesNotSurvive => "does not survive",
        Refinement::OnlyWhenRefined => "holds only on the fine meshes",
        Refinement::Neither => "holds on neither",
    }
}

/// Figure 4's settling-time ratio against L/h on each of `meshes` (elements, sweep), with
/// or without the tip mass: one line a mesh, labelled `N elements`.
pub(super) fn ratio_series<'a>(
    meshes: impl Iterator<Item = (usize, &'a SweepResult)>,
    tip: bool,
    markers: bool,
) -> Vec<Series> {
    meshes
        .map(|(elements, sweep)| Series {
            label: format!("{elements} elements"),
            points: ratios(sweep, tip),
            dashed: false,
            markers,
        })
        .collect()
}
