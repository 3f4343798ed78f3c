//! The commands over many cases: `sweep`, `merge` of a sweep's shards, and `paper`, the
//! paper's study.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde_json::json;

use super::args::{CompareWhat, RunArgs, DEFAULT_PAPER_ASPECT_RATIOS};
use super::io::{interrupted, print_json, progress, ready, Io};
use crate::case::{paper_case, Case};
use crate::study::parallel::with_threads;
use crate::study::sweep::{merge, MergeError};
use crate::{Error, Result};

pub(super) fn sweep_command(
    io: &mut Io,
    case: &Case,
    over: &[String],
    compare: Option<CompareWhat>,
    shard: Option<&str>,
    out: &Path,
    run: &RunArgs,
) -> Result<u8> {
    use crate::study::sweep::{run_sweep, Axis, Compare, Shard, SweepSpec};
    let spec = SweepSpec {
        axes: over.iter().map(|o| Axis::parse(o)).collect::<Result<_>>()?,
        compare: match compare {
            Some(CompareWhat::Theory) => Compare::Theory,
            None => Compare::Nothing,
        },
    };
    spec.validate()?;
    let shard = shard.map(Shard::parse).transpose()?;
    let count = shard.map_or(spec.total_points(), |s| s.range(spec.total_points()).len());
    let bar = progress(count, run.quiet, "sweep");
    let result = with_threads(run.threads, "--threads", || {
        run_sweep(case, &spec, shard, &|| bar.inc(1), &interrupted)
    })?;
    bar.finish_and_clear();
    if interrupted() {
        return Ok(0);
    }
    crate::report::sweep::write_sweep(&result, out)?;
    let failed = result.failed_points();
    if io.json {
        print_json(
            io,
            &json!({
                "points": result.rows.len(),
                "total_points": result.total_points,
                "failed": failed,
                "out": out,
            }),
        );
    } else {
        outln!(
            io,
            "{} of {} points ({} failed) written to {}",
            result.rows.len(),
            result.total_points,
            failed,
            out.join("sweep.csv").display()
        );
    }
    Ok(failed_points_code(io, failed, result.rows.len()))
}

/// Exit code 1 (with a count on stderr) when points of a sweep gave no result.
fn failed_points_code(io: &mut Io, failed: usize, total: usize) -> u8 {
    if failed == 0 {
        return 0;
    }
    errln!(
        io,
        "error: {failed} of {total} points gave no result (see their status cells)"
    );
    1
}

pub(super) fn merge_command(io: &mut Io, dirs: &[PathBuf], out: &Path) -> Result<u8> {
    use crate::report::sweep::{read_sweep, write_sweep};
    let parts = dirs
        .iter()
        .map(|d| read_sweep(d))
        .collect::<Result<Vec<_>>>()?;
    let merged = merge(parts).map_err(|e| match e {
        // Name the shard that differs by its directory.
        MergeError::DifferentBaseCase {
            shard,
            fingerprint,
            first,
        } => Error::invalid_key(
            "merge",
            format!(
                "{} was made from a different base case or program version than {} \
                 (fingerprint {} against {}): run every shard with the same case \
                 file, the same --set overrides and the same smartbeam",
                dirs[shard - 1].join("sweep.json").display(),
                dirs[0].join("sweep.json").display(),
                or_none(&fingerprint),
                or_none(&first)
            ),
        ),
        other => other.into(),
    })?;
    write_sweep(&merged, out)?;
    if io.json {
        print_json(io, &json!({ "points": merged.rows.len(), "out": out }));
    } else {
        outln!(
            io,
            "{} points merged into {}",
            merged.rows.len(),
            out.join("sweep.csv").display()
        );
    }
    Ok(0)
}

fn or_none(fingerprint: &str) -> &str {
    if fingerprint.is_empty() {
        "none"
    } else {
        fingerprint
    }
}

pub(super) fn paper_command(
    io: &mut Io,
    case: Option<&Path>,
    set: &[String],
    out: &Path,
    aspect_ratios: &str,
    (meshes, regularisations): (&[usize], bool),
    run: &RunArgs,
) -> Result<u8> {
    use crate::study::paper::{run_paper, work_units, PaperOptions};
    let base = match case {
        Some(path) => Case::load_with_set(path, set)?,
        None if set.is_empty() => paper_case(),
        None => paper_case().with_set("--set", set)?,
    };
    let base = ready(io, base);
    if meshes.is_empty() || meshes.contains(&0) {
        return Err(Error::invalid_key(
            "--meshes",
            "give element counts ≥ 1, e.g. 5,10,20,40",
        ));
    }
    let options = PaperOptions {
        aspect_ratios: crate::study::sweep::Axis::parse(&format!(
            "beam.aspect_ratio={aspect_ratios}"
        ))
        .map_err(|e| match e {
            Error::Invalid { rule, .. } => {
                Error::invalid_key(format!("--aspect-ratios {aspect_ratios}"), rule)
            }
            other => other,
        })?,
        meshes: meshes.to_vec(),
        regularisations,
        ..PaperOptions::default()
    };
    // Aspect ratios given: the regularisation study runs on them too (by default it runs on
    // its own coarser grid).
    let options = if aspect_ratios == DEFAULT_PAPER_ASPECT_RATIOS {
        options
    } else {
        PaperOptions {
            regularisation_aspect_ratios: options.aspect_ratios.clone(),
            ..options
        }
    };
    let bar = progress(work_units(&options, base.beam.elements), run.quiet, "paper");
    let study = with_threads(run.threads, "--threads", || {
        run_paper(&base, &options, &|| bar.inc(1), &interrupted)
    })?;
    bar.finish_and_clear();
    if interrupted() {
        return Ok(0);
    }
    crate::report::paper::write_paper(&study, out)?;
    if io.json {
        print_json(
            io,
            &json!({
                "out": out,
                "files": crate::report::paper::FILES,
                "figure4_points": study.figure4.rows.len(),
            }),
        );
    } else {
        outln!(
            io,
            "wrote {} (figures, data and report.md)",
            out.join("report.md").display()
        );
    }
    Ok(failed_points_code(
        io,
        study.failed_points(),
        study.points(),
    ))
}
