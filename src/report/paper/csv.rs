//! The paper study's data files: `figure5.csv` (the Figure 5 histories), `mesh_study.csv`
//! and `frequencies.csv` (`figure4.csv` is the sweep format, `report::sweep`).

use crate::error::Result;
use crate::report::csv_text::{csv_number, csv_string};
use crate::study::paper::{MeshFailure, MeshRow, PaperStudy};

pub(super) fn figure5_csv(study: &PaperStudy) -> Result<String> {
    let runs = &study.figure5;
    let mut header = vec!["time".to_string()];
    for r in runs {
        let tip = if r.tip_mass {
            "tip_mass"
        } else {
            "no_tip_mass"
        };
        header.push(format!(
            "tip_deflection_{}_{tip}",
            r.law.key().replace('-', "_")
        ));
        header.push(format!("voltage_{}_{tip}", r.law.key().replace('-', "_")));
    }
    let len = runs
        .iter()
        .map(|r| r.simulation.history.time.len())
        .min()
        .unwrap_or(0);
    let rows: Vec<Vec<String>> = (0..len)
        .map(|i| {
            let mut row = vec![csv_number(Some(runs[0].simulation.history.time[i]))];
            for r in runs {
                row.push(csv_number(Some(r.simulation.history.tip_deflection[i])));
                row.push(csv_number(Some(r.simulation.history.voltage[i])));
            }
            row
        })
        .collect();
    csv_string(&header, &rows)
}

pub(super) fn mesh_csv(rows: &[MeshRow], failures: &[MeshFailure]) -> Result<String> {
    let header: Vec<String> = [
        "elements",
        "tip_mass",
        "law",
        "gain",
        "settling_time",
        "stable",
        "max_real_part",
        "least_stable_frequency_hz",
        "unstable_modes",
        "lowest_unstable_frequency_hz",
        "first_frequency_hz",
        "highest_frequency_hz",
        "status",
    ]
    .map(String::from)
    .to_vec();
    let mut body: Vec<Vec<String>> = rows
        .iter()
        .map(|m| {
            vec![
                m.elements.to_string(),
                if m.tip_mass { "on" } else { "off" }.into(),
                m.law.key().into(),
                csv_number(Some(m.gain)),
                csv_number(m.settling_time),
                m.stable.to_string(),
                csv_number(Some(m.max_real_part)),
                csv_number(Some(m.least_stable_frequency_hz)),
                m.unstable_modes.to_string(),
                csv_number(m.lowest_unstable_frequency_hz),
                csv_number(Some(m.first_frequency_hz)),
                csv_number(Some(m.highest_frequency_hz)),
                "ok".into(),
            ]
        })
        .collect();
    for f in failures {
        let mut row = vec![
            f.elements.to_string(),
            if f.tip_mass { "on" } else { "off" }.into(),
            f.law.key().into(),
        ];
        row.extend(std::iter::repeat_n(String::new(), header.len() - 4));
        row.push(f.status.clone());
        body.push(row);
    }
    csv_string(&header, &body)
}

pub(super) fn frequencies_csv(study: &PaperStudy) -> Result<String> {
    let header: Vec<String> = [
        "aspect_ratio",
        "theory",
        "tip_mass",
        "mode",
        "finite_element_hz",
        "exact_hz",
        "relative_error",
    ]
    .map(String::from)
    .to_vec();
    let rows: Vec<Vec<String>> = study
        .frequencies
        .iter()
        .map(|f| {
            vec![
                format!("{}", f.aspect_ratio),
                f.theory.key().into(),
                if f.tip_mass { "on" } else { "off" }.into(),
                f.mode.to_string(),
                csv_number(Some(f.finite_element_hz)),
                csv_number(Some(f.exact_hz)),
                csv_number(Some(f.relative_error)),
            ]
        })
        .collect();
    csv_string(&header, &rows)
}
