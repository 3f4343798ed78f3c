//! Presentation of sweeps: `sweep.csv`, `sweep.json` and the sweep figure.

use std::path::Path;

use crate::error::Result;
use crate::report::csv_text::{csv_number, csv_string};
use crate::report::files::write_atomic;
use crate::report::plot::{write_figure, Chart, Series};
use crate::study::sweep::columns::{rows_cells, Cell};
use crate::study::sweep::{Compare, Outcome, SweepResult};

pub use crate::study::sweep::columns::sweep_header;

/// A cell as written into `sweep.csv`: numbers in shortest round-trip form, nothing where a
/// value does not exist.
fn csv_cell(cell: &Cell) -> String {
    match cell {
        Cell::Axis(v) => v.text(),
        Cell::Number(v) => csv_number(*v),
        Cell::Flag(b) => b.to_string(),
        Cell::Word(w) => w.clone(),
        Cell::Empty => String::new(),
    }
}

/// The cells of `sweep.csv`, one row per point (the columns of [`sweep_header`]).
pub(crate) fn sweep_rows(result: &SweepResult) -> Vec<Vec<String>> {
    rows_cells(result)
        .iter()
        .map(|row| row.iter().map(csv_cell).collect())
        .collect()
}

/// `sweep.csv`: one row per point; empty cells where a value does not exist.
pub(crate) fn sweep_csv(result: &SweepResult) -> Result<String> {
    csv_string(&sweep_header(result), &sweep_rows(result))
}

/// The figure of a sweep: the settling-time ratio (with `--compare theory`) or the settling
/// time against the first numeric axis, one line per combination of the other axes.
pub(crate) fn sweep_charts(result: &SweepResult) -> Vec<Chart> {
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
pub(crate) fn axis_label(key: &str) -> String {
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
pub(crate) fn write_sweep(result: &SweepResult, dir: &Path) -> Result<()> {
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
pub(crate) fn read_sweep(dir: &Path) -> Result<SweepResult> {
    let path = dir.join("sweep.json");
    let io = |message: String| crate::error::Error::Io {
        path: path.clone(),
        message,
    };
    let text = std::fs::read_to_string(&path).map_err(|e| io(e.to_string()))?;
    serde_json::from_str(&text).map_err(|e| io(format!("not a smartbeam sweep.json: {e}")))
}
