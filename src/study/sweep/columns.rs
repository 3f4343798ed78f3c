//! The columns of a sweep, as data: what `sweep.csv` writes
//! ([`crate::report::sweep`](../../../report/sweep/index.html) with the `cli` feature) and what
//! the Python module's `sweep` returns as arrays. One definition, so the two never differ.

use super::axis::{AxisValue, TIP_MASS_AXIS};
use super::result::{Outcome, PointResult, SweepResult};
use super::spec::Compare;
use crate::analysis::closed_loop::Verdict;

/// One cell of a sweep table.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// A swept value, as given.
    Axis(AxisValue),
    /// A number; `None` where it does not exist (a loop that never settles).
    Number(Option<f64>),
    /// A yes/no fact (`stable`).
    Flag(bool),
    /// A word (`verdict`, `status`, `tip_mass`).
    Word(String),
    /// No value: a result column of a point that gave no result.
    Empty,
}

/// Column names, in order.
pub fn sweep_header(result: &SweepResult) -> Vec<String> {
    let mut header: Vec<String> = result
        .spec
        .axes
        .iter()
        .filter(|a| a.key != TIP_MASS_AXIS)
        .map(|a| a.key.clone())
        .collect();
    header.push("tip_mass".into());
    let rest: &[&str] = match result.spec.compare {
        Compare::Theory => &[
            "gain_euler_bernoulli",
            "gain_timoshenko",
            "settling_time_euler_bernoulli",
            "settling_time_timoshenko",
            "settling_ratio",
            "stable_euler_bernoulli",
            "stable_timoshenko",
            "verdict_euler_bernoulli",
            "verdict_timoshenko",
            "peak_time_euler_bernoulli",
            "peak_time_timoshenko",
            "peak_frequency_euler_bernoulli",
            "peak_frequency_timoshenko",
        ],
        Compare::Nothing => &[
            "gain",
            "peak_voltage",
            "settling_time",
            "stable",
            "verdict",
            "peak_time",
            "peak_frequency",
        ],
    };
    header.extend(rest.iter().map(|s| s.to_string()));
    if several_channels(result) {
        header.push("peak_channel".into());
    }
    header.push("status".into());
    header
}

/// Whether the base case's or some point's beam has several channels (then the rows name
/// the channel that carries the peak).
fn several_channels(result: &SweepResult) -> bool {
    result.several_channels
        || result
            .rows
            .iter()
            .any(|r| matches!(&r.outcome, Outcome::Single(s) if s.peak_channel.is_some()))
}

/// The verdict as a word: `stable`, `marginal`, `unstable`, `undecided`.
pub(crate) fn verdict_word(verdict: Verdict) -> &'static str {
    match verdict {
        Verdict::AsymptoticallyStable => "stable",
        Verdict::Marginal => "marginal",
        Verdict::Unstable => "unstable",
        Verdict::Undecided => "undecided",
    }
}

/// The cells of one row (the columns of [`sweep_header`]); O(rows) (whether a
/// `peak_channel` column exists), so tables use [`rows_cells`].
pub fn row_cells(result: &SweepResult, row: &PointResult) -> Vec<Cell> {
    row_cells_of(
        result,
        row,
        several_channels(result),
        sweep_header(result).len(),
    )
}

/// Every row's cells, in row order.
pub fn rows_cells(result: &SweepResult) -> Vec<Vec<Cell>> {
    let (several, width) = (several_channels(result), sweep_header(result).len());
    result
        .rows
        .iter()
        .map(|r| row_cells_of(result, r, several, width))
        .collect()
}

fn row_cells_of(
    result: &SweepResult,
    row: &PointResult,
    several: bool,
    header_width: usize,
) -> Vec<Cell> {
    let mut cells: Vec<Cell> = result
        .spec
        .axes
        .iter()
        .zip(&row.values)
        .filter(|(a, _)| a.key != TIP_MASS_AXIS)
        .map(|(_, v)| Cell::Axis(v.clone()))
        .collect();
    cells.push(Cell::Word(if row.tip_mass { "on" } else { "off" }.into()));
    let verdict = |v: Verdict| Cell::Word(verdict_word(v).into());
    match &row.outcome {
        Outcome::Compared {
            euler_bernoulli: e,
            timoshenko: t,
        } => cells.extend([
            Cell::Number(Some(e.gain)),
            Cell::Number(Some(t.gain)),
            Cell::Number(e.settling_time),
            Cell::Number(t.settling_time),
            Cell::Number(row.settling_ratio()),
            Cell::Flag(e.stable),
            Cell::Flag(t.stable),
            verdict(e.verdict),
            verdict(t.verdict),
            Cell::Number(Some(e.peak_time)),
            Cell::Number(Some(t.peak_time)),
            Cell::Number(e.peak_frequency),
            Cell::Number(t.peak_frequency),
            Cell::Word("ok".into()),
        ]),
        Outcome::Single(s) => {
            cells.extend([
                Cell::Number(Some(s.gain)),
                Cell::Number(Some(s.peak_voltage)),
                Cell::Number(s.settling_time),
                Cell::Flag(s.stable),
                verdict(s.verdict),
                Cell::Number(Some(s.peak_time)),
                Cell::Number(s.peak_frequency),
            ]);
            if several {
                cells.push(
                    s.peak_channel
                        .map_or(Cell::Empty, |j| Cell::Word(j.to_string())),
                );
            }
            cells.push(Cell::Word("ok".into()));
        }
        Outcome::Failed(_) | Outcome::Refused(_) => {
            // every result column empty: all but the axes, tip_mass and status
            let empty = header_width - cells.len() - 1;
            cells.extend(std::iter::repeat_n(Cell::Empty, empty));
            cells.push(Cell::Word(row.outcome.status()));
        }
    }
    cells
}

/// The table by columns: `(name, cells)` in header order, cells in row order.
pub fn columns(result: &SweepResult) -> Vec<(String, Vec<Cell>)> {
    let rows = rows_cells(result);
    sweep_header(result)
        .into_iter()
        .enumerate()
        .map(|(j, name)| (name, rows.iter().map(|r| r[j].clone()).collect()))
        .collect()
}
