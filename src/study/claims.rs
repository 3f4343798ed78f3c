//! The paper's four trend claims about Figure 4, tested on a sweep over the range each
//! claim names: the fraction of the points there that satisfy it, not one value picked
//! from the range (issue 9). The report only words these results.
//!
//! The claims (paper, Numerical simulation), with the ranges used here for a grid from
//! `a_min` to `a_max`:
//!
//! | claim | points tested | holds at a point when |
//! |---|---|---|
//! | the ratio exceeds 1 for short beams | `L/h ≤ a_min + 2.5` | `t_EB/t_T > 1` |
//! | the ratio is below 1 at intermediate L/h | `10 ≤ L/h ≤ 30` | `t_EB/t_T < 1` |
//! | the ratio tends to 1 for long beams | `L/h ≥ a_max − 10` | `abs(t_EB/t_T − 1) ≤ 0.02` |
//! | the tip mass shifts the curve up | `L/h ≤ a_min + 10` | ratio with tip mass > without |
//!
//! (The paper's "and to the right" is part of the fourth claim's wording; a shift to the
//! right of a curve this jagged has no robust pointwise test, and is not scored.)

use serde::Serialize;

use crate::study::sweep::{Outcome, PointResult, SweepResult};

/// One of the paper's claims about Figure 4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Claim {
    /// The ratio exceeds 1 for short beams.
    AboveOneForShortBeams,
    /// The ratio is below 1 at intermediate aspect ratios.
    BelowOneAtIntermediate,
    /// The ratio tends to 1 for long beams.
    OneForLongBeams,
    /// The tip mass shifts the curve up.
    TipMassShiftsUp,
}

impl Claim {
    /// All claims, in the paper's order.
    pub const ALL: [Claim; 4] = [
        Claim::AboveOneForShortBeams,
        Claim::BelowOneAtIntermediate,
        Claim::OneForLongBeams,
        Claim::TipMassShiftsUp,
    ];

    /// The claim in words.
    pub fn text(self) -> &'static str {
        match self {
            Claim::AboveOneForShortBeams => "the ratio exceeds 1 for short beams",
            Claim::BelowOneAtIntermediate => "the ratio is below 1 at intermediate L/h",
            Claim::OneForLongBeams => "the ratio tends to 1 for long beams",
            Claim::TipMassShiftsUp => "the tip mass shifts the curve up",
        }
    }
}

/// Fraction of the tested points at which a claim must hold for it to count as holding.
pub const HOLDS_FRACTION: f64 = 0.9;
/// Long beams: `abs(ratio − 1)` at most this.
pub const LONG_BEAM_TOLERANCE: f64 = 0.02;

/// A claim tested on one sweep (one tip-mass setting; the tip-mass claim compares both).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClaimCheck {
    /// The claim.
    pub claim: Claim,
    /// The tip-mass setting tested (`None`: the claim compares the two).
    pub tip_mass: Option<bool>,
    /// The L/h range tested.
    pub range: (f64, f64),
    /// Points of the range with a settled ratio (both settings for the tip-mass claim).
    pub points: usize,
    /// Of those, the points where the claim holds.
    pub holding: usize,
}

impl ClaimCheck {
    /// `holding / points` (NaN without points).
    pub fn fraction(&self) -> f64 {
        self.holding as f64 / self.points as f64
    }

    /// Whether it holds at [`HOLDS_FRACTION`] of its points.
    pub fn holds(&self) -> bool {
        self.points > 0 && self.fraction() >= HOLDS_FRACTION
    }
}

/// A claim, the L/h range it names and when it holds at a point (from the ratio).
type ClaimTest<'a> = (Claim, (f64, f64), &'a dyn Fn(f64) -> bool);

/// `(L/h, ratio)` of one tip-mass setting, in aspect-ratio order.
pub fn ratios(sweep: &SweepResult, tip: bool) -> Vec<(f64, f64)> {
    sweep
        .rows
        .iter()
        .filter(|r: &&PointResult| r.tip_mass == tip)
        .filter_map(|r| Some((r.values[0].number()?, r.settling_ratio()?)))
        .collect()
}

/// The four claims on a Figure 4 sweep (first axis L/h, second the tip mass): claims 1–3
/// once per tip-mass setting, the tip-mass claim once.
pub(crate) fn check_claims(sweep: &SweepResult) -> Vec<ClaimCheck> {
    let aspects: Vec<f64> = sweep
        .spec
        .axes
        .first()
        .map(|a| a.values.iter().filter_map(|v| v.number()).collect())
        .unwrap_or_default();
    let a_min = aspects.iter().copied().fold(f64::INFINITY, f64::min);
    let a_max = aspects.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut checks = Vec::new();
    let count = |r: &[(f64, f64)], range: (f64, f64), holds: &dyn Fn(f64) -> bool| {
        let inside: Vec<f64> = r
            .iter()
            .filter(|(a, _)| *a >= range.0 - 1e-9 && *a <= range.1 + 1e-9)
            .map(|(_, v)| *v)
            .collect();
        (inside.len(), inside.iter().filter(|v| holds(**v)).count())
    };
    for tip in [false, true] {
        let r = ratios(sweep, tip);
        let tests: [ClaimTest; 3] = [
            (Claim::AboveOneForShortBeams, (a_min, a_min + 2.5), &|v| {
                v > 1.0
            }),
            (Claim::BelowOneAtIntermediate, (10.0, 30.0), &|v| v < 1.0),
            (Claim::OneForLongBeams, (a_max - 10.0, a_max), &|v| {
                (v - 1.0).abs() <= LONG_BEAM_TOLERANCE
            }),
        ];
        for (claim, range, holds) in tests {
            let (points, holding) = count(&r, range, holds);
            checks.push(ClaimCheck {
                claim,
                tip_mass: Some(tip),
                range,
                points,
                holding,
            });
        }
    }
    let (off, on) = (ratios(sweep, false), ratios(sweep, true));
    let range = (a_min, a_min + 10.0);
    let pairs: Vec<(f64, f64)> = off
        .iter()
        .filter(|(a, _)| *a <= range.1 + 1e-9)
        .filter_map(|(a, v)| {
            let (_, w) = on.iter().find(|(b, _)| (a - b).abs() < 1e-9)?;
            Some((*v, *w))
        })
        .collect();
    checks.push(ClaimCheck {
        claim: Claim::TipMassShiftsUp,
        tip_mass: None,
        range,
        points: pairs.len(),
        holding: pairs.iter().filter(|(v, w)| w > v).count(),
    });
    checks
}

/// What refinement does to a claim: whether it holds on the paper's (base) mesh and on
/// each of the two finest meshes of the convergence study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Refinement {
    /// Holds on the base mesh and on the two finest.
    Survives,
    /// Holds on the base mesh, not on both finest.
    DoesNotSurvive,
    /// Holds on both finest meshes, not on the base mesh.
    OnlyWhenRefined,
    /// Holds on neither.
    Neither,
}

/// [`Refinement`] of each claim of `base` (the checks of the base mesh), from the checks of
/// the meshes of the convergence study (in mesh order; the claims in the same order).
pub fn refinement(base: &[ClaimCheck], meshes: &[&[ClaimCheck]]) -> Vec<Refinement> {
    let finest = &meshes[meshes.len().saturating_sub(2)..];
    base.iter()
        .enumerate()
        .map(|(i, b)| {
            let fine =
                !finest.is_empty() && finest.iter().all(|m| m.get(i).is_some_and(|c| c.holds()));
            match (b.holds(), fine) {
                (true, true) => Refinement::Survives,
                (true, false) => Refinement::DoesNotSurvive,
                (false, true) => Refinement::OnlyWhenRefined,
                (false, false) => Refinement::Neither,
            }
        })
        .collect()
}

/// The largest change of the settling-time ratio between two Figure 4 sweeps (meshes) over
/// their common settled points of one tip-mass setting.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RatioChange {
    /// The tip-mass setting.
    pub tip_mass: bool,
    /// `max |ratio_fine − ratio_coarse|`.
    pub largest: f64,
    /// The L/h where it occurs.
    pub at: f64,
}

/// [`RatioChange`] from `coarse` to `fine` (`None` without common settled points).
pub(crate) fn ratio_change(
    coarse: &SweepResult,
    fine: &SweepResult,
    tip: bool,
) -> Option<RatioChange> {
    let fine_ratios = ratios(fine, tip);
    ratios(coarse, tip)
        .into_iter()
        .filter_map(|(a, r)| {
            let (_, f) = fine_ratios.iter().find(|(b, _)| (a - b).abs() < 1e-9)?;
            Some(((f - r).abs(), a))
        })
        .max_by(|x, y| x.0.total_cmp(&y.0))
        .map(|(largest, at)| RatioChange {
            tip_mass: tip,
            largest,
            at,
        })
}

/// The largest relative jump of the Timoshenko settling time between neighbouring aspect
/// ratios of a Figure 4 sweep, and the calibrated gains on both sides.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SettlingJump {
    /// The tip-mass setting.
    pub tip_mass: bool,
    /// L/h before and after.
    pub aspect_ratios: (f64, f64),
    /// `t_T` before and after (s).
    pub settling_times: (f64, f64),
    /// `G_T` before and after.
    pub gains: (f64, f64),
}

/// How many Timoshenko peaks of a Figure 4 sweep sit on the crest of a mode above the shear
/// cut-off (the second spectrum), and the largest L/h where one does.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ShearPeaks {
    /// Points whose Timoshenko peak frequency exceeds the cut-off.
    pub above: usize,
    /// Points with a Timoshenko peak frequency.
    pub points: usize,
    /// The largest L/h among the `above` points.
    pub largest_aspect_ratio: Option<f64>,
}

/// [`ShearPeaks`] of a Figure 4 sweep for the cut-off `cut_off_hz`.
pub(crate) fn shear_peaks(sweep: &SweepResult, cut_off_hz: f64) -> ShearPeaks {
    let mut peaks = ShearPeaks {
        above: 0,
        points: 0,
        largest_aspect_ratio: None,
    };
    for row in &sweep.rows {
        let Outcome::Compared { timoshenko, .. } = &row.outcome else {
            continue;
        };
        let (Some(f), Some(a)) = (timoshenko.peak_frequency, row.values[0].number()) else {
            continue;
        };
        peaks.points += 1;
        if f > cut_off_hz {
            peaks.above += 1;
            peaks.largest_aspect_ratio = Some(peaks.largest_aspect_ratio.map_or(a, |b| b.max(a)));
        }
    }
    peaks
}

/// [`SettlingJump`] of a Figure 4 sweep (`None` without two neighbouring settled points).
pub(crate) fn largest_settling_jump(sweep: &SweepResult) -> Option<SettlingJump> {
    let mut best: Option<(f64, SettlingJump)> = None;
    for tip in [false, true] {
        let points: Vec<(f64, f64, f64)> = sweep
            .rows
            .iter()
            .filter(|r| r.tip_mass == tip)
            .filter_map(|r| match &r.outcome {
                Outcome::Compared { timoshenko: t, .. } => {
                    Some((r.values[0].number()?, t.settling_time?, t.gain))
                }
                _ => None,
            })
            .collect();
        for p in points.windows(2) {
            let ((a0, t0, g0), (a1, t1, g1)) = (p[0], p[1]);
            let change = (t1 - t0).abs() / t0;
            if best.is_none_or(|b| change > b.0) {
                best = Some((
                    change,
                    SettlingJump {
                        tip_mass: tip,
                        aspect_ratios: (a0, a1),
                        settling_times: (t0, t1),
                        gains: (g0, g1),
                    },
                ));
            }
        }
    }
    best.map(|b| b.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::closed_loop::Verdict;
    use crate::study::sweep::{Axis, AxisValue, Compare, Outcome, Summary, SweepSpec};

    fn summary(settling_time: f64) -> Summary {
        Summary {
            gain: 1.0,
            peak_voltage: 500.0,
            peak_time: 1e-4,
            peak_frequency: None,
            peak_channel: None,
            settling_time: Some(settling_time),
            stable: true,
            verdict: Verdict::AsymptoticallyStable,
            max_real_part: -1.0,
        }
    }

    /// A Figure 4 sweep whose ratio is `ratio(L/h, tip)` on L/h = 5, 6, …, 50.
    fn sweep(ratio: impl Fn(f64, bool) -> f64) -> SweepResult {
        let aspects: Vec<f64> = (5..=50).map(f64::from).collect();
        let mut rows = Vec::new();
        for &a in &aspects {
            for tip in [false, true] {
                rows.push(PointResult {
                    index: rows.len(),
                    values: vec![
                        AxisValue::Number(a),
                        AxisValue::Word(if tip { "on" } else { "off" }.into()),
                    ],
                    tip_mass: tip,
                    outcome: Outcome::Compared {
                        euler_bernoulli: summary(ratio(a, tip)),
                        timoshenko: summary(1.0),
                    },
                });
            }
        }
        SweepResult {
            spec: SweepSpec {
                axes: vec![
                    Axis {
                        key: "beam.aspect_ratio".into(),
                        values: aspects.iter().map(|&a| AxisValue::Number(a)).collect(),
                    },
                    Axis::parse("tip_mass=off,on").unwrap(),
                ],
                compare: Compare::Theory,
            },
            total_points: rows.len(),
            shard: None,
            rows,
            base_case: String::new(),
            several_channels: false,
        }
    }

    fn find(checks: &[ClaimCheck], claim: Claim, tip: Option<bool>) -> &ClaimCheck {
        checks
            .iter()
            .find(|c| c.claim == claim && c.tip_mass == tip)
            .unwrap()
    }

    #[test]
    fn the_paper_shaped_curve_satisfies_every_claim() {
        // above 1 up to L/h = 8, a dip to 0.9 around 20, back to 1 beyond 40; the tip mass
        // adds 0.02 for short beams
        let checks = check_claims(&sweep(|a, tip| {
            let base = if a <= 8.0 {
                1.05
            } else if a < 40.0 {
                0.9 + 0.1 * ((a - 20.0) / 20.0).powi(2)
            } else {
                0.995
            };
            base + if tip && a <= 15.0 { 0.02 } else { 0.0 }
        }));
        assert_eq!(checks.len(), 7);
        assert!(checks.iter().all(|c| c.holds()), "{checks:?}");
        // L/h = 5, 6, 7 are the short beams
        assert_eq!(
            find(&checks, Claim::AboveOneForShortBeams, Some(false)).points,
            3
        );
        assert_eq!(find(&checks, Claim::TipMassShiftsUp, None).points, 11);
    }

    #[test]
    fn a_claim_that_holds_at_one_point_of_its_range_does_not_hold() {
        // above 1 only at L/h = 6 among the short beams (the pattern of issue 9: a maximum
        // picked from the range is not the claim)
        let checks = check_claims(&sweep(|a, _| if a == 6.0 { 1.03 } else { 0.95 }));
        let short = find(&checks, Claim::AboveOneForShortBeams, Some(false));
        assert_eq!((short.points, short.holding), (3, 1));
        assert!(!short.holds());
        // 0.95 everywhere: not within 2 % of 1 for long beams; no tip-mass shift
        assert_eq!(find(&checks, Claim::OneForLongBeams, Some(true)).holding, 0);
        assert_eq!(find(&checks, Claim::TipMassShiftsUp, None).holding, 0);
        assert!(find(&checks, Claim::BelowOneAtIntermediate, Some(true)).holds());
    }

    #[test]
    fn the_largest_ratio_change_and_settling_jump_are_found_where_they_are() {
        let coarse = sweep(|_, _| 0.95);
        let fine = sweep(|a, _| if a == 12.0 { 0.90 } else { 0.96 });
        let change = ratio_change(&coarse, &fine, true).unwrap();
        assert!(
            (change.largest - 0.05).abs() < 1e-12 && change.at == 12.0,
            "{change:?}"
        );
        let mut jumpy = sweep(|_, _| 1.0);
        for row in &mut jumpy.rows {
            if let (Some(20.0), false, Outcome::Compared { timoshenko, .. }) =
                (row.values[0].number(), row.tip_mass, &mut row.outcome)
            {
                timoshenko.settling_time = Some(2.0);
                timoshenko.gain = 1.5;
            }
        }
        let jump = largest_settling_jump(&jumpy).unwrap();
        assert_eq!(jump.aspect_ratios, (19.0, 20.0));
        assert_eq!((jump.settling_times, jump.gains), ((1.0, 2.0), (1.0, 1.5)));
        assert!(!jump.tip_mass);
    }

    #[test]
    fn shear_peaks_count_the_crests_above_the_cut_off() {
        let mut s = sweep(|_, _| 1.0);
        for row in &mut s.rows {
            let a = row.values[0].number().unwrap();
            if let Outcome::Compared { timoshenko, .. } = &mut row.outcome {
                // above the cut-off (300 kHz) for L/h <= 12, below beyond
                timoshenko.peak_frequency = Some(if a <= 12.0 { 5e5 } else { 1e4 });
            }
        }
        let peaks = shear_peaks(&s, 3e5);
        // L/h = 5 … 12, both tip-mass settings, of 46 × 2 points
        assert_eq!((peaks.above, peaks.points), (16, 92));
        assert_eq!(peaks.largest_aspect_ratio, Some(12.0));
    }

    #[test]
    fn refinement_compares_the_base_mesh_with_the_two_finest() {
        let check = |holding| ClaimCheck {
            claim: Claim::OneForLongBeams,
            tip_mass: Some(false),
            range: (40.0, 50.0),
            points: 10,
            holding,
        };
        let base = [check(10), check(10), check(2), check(2)];
        // meshes coarse → fine; only the last two count
        let coarse = [check(0), check(0), check(10), check(0)];
        let finer = [check(10), check(2), check(10), check(2)];
        let finest = [check(9), check(10), check(9), check(10)];
        let meshes: [&[ClaimCheck]; 3] = [&coarse, &finer, &finest];
        assert_eq!(
            refinement(&base, &meshes),
            [
                Refinement::Survives,
                Refinement::DoesNotSurvive,
                Refinement::OnlyWhenRefined,
                Refinement::Neither
            ]
        );
    }
}
