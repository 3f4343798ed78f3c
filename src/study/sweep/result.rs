//! What a sweep gives: a summary per simulation, the outcome of each point, its rows.

use serde::{Deserialize, Serialize};

use super::axis::AxisValue;
use super::spec::{Shard, SweepSpec};
use crate::analysis::closed_loop::Verdict;

/// The summary of one simulation at a point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Gain used.
    pub gain: f64,
    /// Peak |V| (V).
    pub peak_voltage: f64,
    /// Time of the peak voltage (s).
    #[serde(default)]
    pub peak_time: f64,
    /// Frequency (Hz) of the closed-loop mode that carries the peak voltage
    /// ([`Simulation::peak_voltage_frequency`](crate::analysis::response::Simulation)).
    #[serde(default)]
    pub peak_frequency: Option<f64>,
    /// On a beam of several channels, the channel (from 1 at `x = 0`) whose voltage carries
    /// the peak.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub peak_channel: Option<usize>,
    /// 2 % settling time (s), if settled.
    pub settling_time: Option<f64>,
    /// Asymptotically stable.
    pub stable: bool,
    /// The stability verdict (asymptotically stable, marginal, unstable or undecided).
    pub verdict: Verdict,
    /// Largest closed-loop real part (1/s).
    pub max_real_part: f64,
}

/// What a point gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Outcome {
    /// The case as it is.
    Single(Summary),
    /// Both theories.
    Compared {
        /// Euler–Bernoulli beam, Euler–Bernoulli law.
        euler_bernoulli: Summary,
        /// Timoshenko beam, Timoshenko law.
        timoshenko: Summary,
    },
    /// A numerical failure at this point (reported, not fatal).
    Failed(String),
    /// The point was refused before running: its case is invalid or exceeds a resource
    /// limit (reported, not fatal).
    Refused(String),
}

impl Outcome {
    /// Whether the point gave a result.
    pub fn is_ok(&self) -> bool {
        !matches!(self, Outcome::Failed(_) | Outcome::Refused(_))
    }

    /// The `status` cell: `ok`, `failed: …` or `refused: …`.
    pub fn status(&self) -> String {
        match self {
            Outcome::Failed(reason) => format!("failed: {reason}"),
            Outcome::Refused(reason) => format!("refused: {reason}"),
            _ => "ok".into(),
        }
    }
}

/// One row of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointResult {
    /// Index of the point in the whole (unsharded) grid.
    pub index: usize,
    /// Axis values, in axis order.
    pub values: Vec<AxisValue>,
    /// Whether the point's case has a tip mass.
    pub tip_mass: bool,
    /// The result.
    pub outcome: Outcome,
}

impl PointResult {
    /// `settling_time_euler_bernoulli / settling_time_timoshenko`, when both settled.
    pub fn settling_ratio(&self) -> Option<f64> {
        match &self.outcome {
            Outcome::Compared {
                euler_bernoulli,
                timoshenko,
            } => Some(euler_bernoulli.settling_time? / timoshenko.settling_time?),
            _ => None,
        }
    }
}

/// The result of a sweep (or of one shard of it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepResult {
    /// What was swept.
    pub spec: SweepSpec,
    /// Points in the whole grid.
    pub total_points: usize,
    /// The shard computed, if not all.
    pub shard: Option<Shard>,
    /// Rows in grid order.
    pub rows: Vec<PointResult>,
    /// [`Case::fingerprint`](crate::case::Case::fingerprint) of the base case (with the program version): shards of one
    /// sweep must agree on it to be merged. Empty in files written before it existed.
    #[serde(default)]
    pub base_case: String,
    /// Whether the base case's beam has several channels (then `sweep.csv` has a
    /// `peak_channel` column in every shard, whatever its points gave).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub several_channels: bool,
}

impl SweepResult {
    /// Points that gave no result (failed or refused).
    pub fn failed_points(&self) -> usize {
        self.rows.iter().filter(|r| !r.outcome.is_ok()).count()
    }
}
