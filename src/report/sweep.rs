//! Presentation of sweeps: `sweep.csv`, `sweep.json` and the sweep figure.

use std::path::Path;

use crate::analysis::closed_loop::Verdict;
use crate::error::Result;
use crate::report::plot::{write_figure, Chart, Series};
use crate::report::{csv_number, csv_string, write_atomic};
use crate::study::sweep::{Compare, Outcome, PointResult, SweepResult, TIP_MASS_AXIS};

/// Column names of `sweep.csv`.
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
    header.push("status".into());
    header
}

/// The verdict as a CSV word: `stable`, `marginal`, `unstable`, `undecided`.
fn verdict_key(verdict: Verdict) -> String {
    match verdict {
        Verdict::AsymptoticallyStable => "stable",
        Verdict::Marginal => "marginal",
        Verdict::Unstable => "unstable",
        Verdict::Undecided => "undecided",
    }
    .to_string()
}

fn row_cells(result: &SweepResult, row: &PointResult) -> Vec<String> {
    let mut cells: Vec<String> = result
        .spec
        .axes
        .iter()
        .zip(&row.values)
        .filter(|(a, _)| a.key != TIP_MASS_AXIS)
        .map(|(_, v)| v.text())
        .collect();
    cells.push(if row.tip_mass { "on" } else { "off" }.into());
    let flag = |b: bool| if b { "true" } else { "false" }.to_string();
    match (&row.outcome, result.spec.compare) {
        (
            Outcome::Compared {
                euler_bernoulli: e,
                timoshenko: t,
            },
            _,
        ) => {
            cells.extend([
                csv_number(Some(e.gain)),
                csv_number(Some(t.gain)),
                csv_number(e.settling_time),
                csv_number(t.settling_time),
                csv_number(row.settling_ratio()),
                flag(e.stable),
                flag(t.stable),
                verdict_key(e.verdict),
                verdict_key(t.verdict),
                csv_number(Some(e.peak_time)),
                csv_number(Some(t.peak_time)),
                csv_number(e.peak_frequency),
                csv_number(t.peak_frequency),
                "ok".into(),
            ]);
        }
        (Outcome::Single(s), _) => {
            cells.extend([
                csv_number(Some(s.gain)),
                csv_number(Some(s.peak_voltage)),
                csv_number(s.settling_time),
                flag(s.stable),
                verdict_key(s.verdict),
                csv_number(Some(s.peak_time)),
                csv_number(s.peak_frequency),
                "ok".into(),
            ]);
        }
        (Outcome::Failed(_) | Outcome::Refused(_), _) => {
            // every result column empty: all but the axes, tip_mass and status
            let empty = sweep_header(result).len() - cells.len() - 1;
            cells.extend(std::iter::repeat_n(String::new(), empty));
            cells.push(row.outcome.status());
        }
    }
    cells
}

/// The cells of `sweep.csv`, one row per point (the columns of [`sweep_header`]).
pub fn sweep_rows(result: &SweepResult) -> Vec<Vec<String>> {
    result.rows.iter().map(|r| row_cells(result, r)).collect()
}

/// `sweep.csv`: one row per point; empty cells where a value does not exist.
pub fn sweep_csv(result: &SweepResult) -> Result<String> {
    csv_string(&sweep_header(result), &sweep_rows(result))
}

/// The figure of a sweep: the settling-time ratio (with `--compare theory`) or the settling
/// time against the first numeric axis, one line per combination of the other axes.
pub fn sweep_charts(result: &SweepResult) -> Vec<Chart> {
    let axes = &result.spec.axes;
    let Some(x_axis) = axes
        .iter()
        .position(|a| a.values.iter().all(|v| v.number().is_some()))
    else {
        return Vec::new();
    };
    let mut series: Vec<Series> = Vec::new();
    for row in &result.rows {
        let label: Vec<String> = axes
            .iter()
            .zip(&row.values)
            .enumerate()
            .filter(|(i, _)| *i != x_axis)
            .map(|(_, (a, v))| format!("{} = {}", short(&a.key), v.text()))
            .collect();
        let label = if label.is_empty() {
            String::new()
        } else {
            label.join(", ")
        };
        let x = row.values[x_axis].number().expect("numeric axis");
        let y = match (&row.outcome, result.spec.compare) {
            (Outcome::Compared { .. }, _) => row.settling_ratio(),
            (Outcome::Single(s), _) => s.settling_time.map(|t| t * 1e3),
            _ => None,
        };
        let index = match series.iter().position(|s| s.label == label) {
            Some(i) => i,
            None => {
                series.push(Series {
                    label: label.clone(),
                    points: Vec::new(),
                    dashed: series.len() % 2 == 1,
                    markers: false,
                });
                series.len() - 1
            }
        };
        // A gap (NaN) where the value does not exist, so lines do not bridge it.
        series[index].points.push((x, y.unwrap_or(f64::NAN)));
    }
    let (title, y_label, references) = match result.spec.compare {
        Compare::Theory => (
            "Euler–Bernoulli / Timoshenko 2 % settling time".to_string(),
            "settling-time ratio t_EB / t_T (–)".to_string(),
            vec![(1.0, String::new())],
        ),
        Compare::Nothing => (
            "2 % settling time".to_string(),
            "settling time (ms)".to_string(),
            Vec::new(),
        ),
    };
    vec![Chart {
        title,
        x_label: axis_label(&axes[x_axis].key),
        y_label,
        series,
        references,
        y_range: None,
        ..Chart::default()
    }]
}

fn short(key: &str) -> &str {
    key.rsplit('.').next().unwrap_or(key)
}

/// An axis label with its unit where the key is known.
pub fn axis_label(key: &str) -> String {
    match key {
        "beam.aspect_ratio" => "aspect ratio L/h (–)".into(),
        "beam.length" => "length L (m)".into(),
        "beam.elements" => "elements n (–)".into(),
        "laminate.width_ratio" => "width ratio b/h (–)".into(),
        "tip_mass.radius_ratio" => "tip sphere radius c/h (–)".into(),
        "tip_mass.mass" => "tip mass M_t (kg)".into(),
        "control.voltage_limit" => "voltage limit (V)".into(),
        "control.gain" => "gain G".into(),
        "initial.tip_deflection_ratio" => "initial tip deflection W(L,0)/L (–)".into(),
        other => other.to_string(),
    }
}

/// Writes `sweep.csv`, `sweep.json` and (for a numeric axis) `sweep.svg` / `sweep.png`.
pub fn write_sweep(result: &SweepResult, dir: &Path) -> Result<()> {
    write_atomic(&dir.join("sweep.csv"), sweep_csv(result)?.as_bytes())?;
    let json = serde_json::to_string_pretty(result).expect("JSON of plain data");
    write_atomic(&dir.join("sweep.json"), json.as_bytes())?;
    let charts = sweep_charts(result);
    if !charts.is_empty() && result.shard.is_none() {
        write_figure(&charts, &dir.join("sweep"))?;
    }
    Ok(())
}

/// Reads a `sweep.json` written by [`write_sweep`].
pub fn read_sweep(dir: &Path) -> Result<SweepResult> {
    let path = dir.join("sweep.json");
    let io = |message: String| crate::error::Error::Io {
        path: path.clone(),
        message,
    };
    let text = std::fs::read_to_string(&path).map_err(|e| io(e.to_string()))?;
    serde_json::from_str(&text).map_err(|e| io(format!("not a smartbeam sweep.json: {e}")))
}
