//! The paper study's outputs: figures, their data, and `report.md`, which states the paper's
//! claims next to what the model gives. All wording that depends on a result is decided from
//! the result.
//!
//! `words` is the wording the files share; `figures`, `csv` and `markdown` (the
//! report, section by section) are the paper's own outputs; [`convergence`] (Figure 4
//! against the mesh) and [`regularised`] (the regularisation study) their own figures, data
//! and sections. Each imports from `words` and from below (plots, sweeps, the study), only
//! `markdown` from the two sections it includes: no file imports from one that imports it.

pub mod convergence;
mod csv;
mod figures;
mod markdown;
pub mod regularised;
mod words;

use std::path::Path;

use crate::error::Result;
use crate::report::files::write_atomic;
use crate::report::plot::write_figure;
use crate::report::sweep::sweep_csv;
use crate::study::paper::PaperStudy;

pub use markdown::report_markdown;

/// Files written by [`write_paper`].
pub const FILES: [&str; 14] = [
    "report.md",
    "figure4.svg",
    "figure4.png",
    "figure4.csv",
    "figure4_meshes.svg",
    "figure4_meshes.png",
    "figure4_meshes.csv",
    "figure5.svg",
    "figure5.png",
    "figure5.csv",
    "mesh_study.csv",
    "frequencies.csv",
    "figure5_mesh.svg",
    "figure5_mesh.png",
];

/// Writes every output of the study into `dir`.
pub fn write_paper(study: &PaperStudy, dir: &Path) -> Result<()> {
    write_atomic(
        &dir.join("figure4.csv"),
        sweep_csv(&study.figure4)?.as_bytes(),
    )?;
    write_figure(&figures::figure4_charts(study), &dir.join("figure4"))?;
    convergence::write_convergence(study, dir)?;
    regularised::write_regularised(study, dir)?;
    write_atomic(
        &dir.join("figure5.csv"),
        csv::figure5_csv(study)?.as_bytes(),
    )?;
    write_figure(&figures::figure5_charts(study), &dir.join("figure5"))?;
    write_atomic(
        &dir.join("mesh_study.csv"),
        csv::mesh_csv(&study.mesh_study, &study.mesh_failures)?.as_bytes(),
    )?;
    write_figure(&figures::mesh_chart(study), &dir.join("figure5_mesh"))?;
    write_atomic(
        &dir.join("frequencies.csv"),
        csv::frequencies_csv(study)?.as_bytes(),
    )?;
    write_atomic(&dir.join("report.md"), report_markdown(study).as_bytes())
}
