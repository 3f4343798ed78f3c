//! The resource budget of a run: memory, time and output size are estimated from the mesh
//! and the time settings *before* anything is allocated, and a run that would exceed a limit
//! is refused as an input error naming the key (`beam.elements`, `simulation.end_time`, …),
//! the estimate and the flag that raises the limit. (The mesh's estimate is an
//! [`OverBudget`]; the case names its key.)
//!
//! The estimates are deliberately rough upper bounds of the kernels (the model's `M` and `K`
//! are dense `N × N` with `N = 2 · elements`):
//!
//! | work | memory | operations (at [`FLOPS`] per second) |
//! |---|---|---|
//! | model, statics, frequencies | `M`, `K`, one factor: `40 N²` bytes | `N³/3` (Cholesky) |
//! | mode shapes | `64 N²` bytes | `2 N³` (reduction + tridiagonal QR) |
//! | closed loop, structured route (the default) | the model's matrices, O(N) per projected row: `40 N²` bytes | `(300 + 200 s) N²`: banded projections of the plant modes, then O(N²) secular-equation and residue passes per gain tried, `s = 15` when the gain is calibrated, else 1 |
//! | closed loop, dense route (`simulation.closed_loop = "dense"`) | plant modes and the complex `2N × 2N` eigen-decomposition: `480 N²` bytes | `(12 + 20 s) N³`: one eigen-decomposition per gain tried |
//!
//! The constants were measured on this project's 2-core machine (e.g. `simulate` with 250
//! elements: 29 s and 114 MB, estimated 39 s and 120 MB) and round up.
//!
//! Defaults: memory half the physical memory (`MemTotal` of `/proc/meminfo`; 4 GiB when it
//! cannot be read), time one hour, output files 100 MB. The flags `--memory-limit`,
//! `--time-limit` and `--output-limit` change them.

use serde::Serialize;

use crate::error::{Error, Quantity, Result};

/// Floating-point operations per second assumed by the time estimates (one core).
pub const FLOPS: f64 = 1e9;

/// Default time limit of one run (s).
pub const DEFAULT_TIME_LIMIT: f64 = 3600.0;

/// Default limit of one output file (bytes).
pub const DEFAULT_OUTPUT_LIMIT: u64 = 100_000_000;

/// Memory assumed when the physical memory cannot be read (bytes).
pub const FALLBACK_MEMORY: u64 = 8 << 30;

/// Bytes per value of a written history row (`-1.234567890123456e-5,`).
pub const CSV_BYTES_PER_VALUE: u64 = 24;

/// Bytes per value of a history kept in memory.
pub const MEMORY_BYTES_PER_VALUE: u64 = 8;

/// The limits in force.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Limits {
    /// Largest estimated memory of one run (bytes).
    pub memory_bytes: u64,
    /// Largest estimated time of one run (s).
    pub time_seconds: f64,
    /// Largest output file (bytes), e.g. `response.csv`.
    pub output_bytes: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            memory_bytes: default_memory_limit(),
            time_seconds: DEFAULT_TIME_LIMIT,
            output_bytes: DEFAULT_OUTPUT_LIMIT,
        }
    }
}

/// Half the physical memory, read once.
pub(crate) fn default_memory_limit() -> u64 {
    static LIMIT: std::sync::OnceLock<u64> = std::sync::OnceLock::new();
    *LIMIT.get_or_init(|| physical_memory().unwrap_or(FALLBACK_MEMORY) / 2)
}

/// `MemTotal` of `/proc/meminfo` (bytes), if readable.
pub(crate) fn physical_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line
        .trim_start_matches("MemTotal:")
        .trim()
        .trim_end_matches("kB")
        .trim()
        .parse()
        .ok()?;
    kib.checked_mul(1024).filter(|&b| b > 0)
}

/// What a run does, for its estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Work {
    /// Assemble the model (and a static solve or the banded frequencies).
    Model,
    /// Dense mode shapes.
    ModeShapes,
    /// The closed loop: plant modes and the complex eigen-decomposition, with gain
    /// calibration when `calibrate`.
    ClosedLoop {
        /// Whether the gain is calibrated (about 15 decompositions instead of one).
        calibrate: bool,
        /// The dense route (all mode shapes, dense eigen-decomposition: O(N³)); else the
        /// structured one (banded projections and the secular equation: O(N²)).
        dense: bool,
    },
}

impl Work {
    fn describe(self) -> &'static str {
        match self {
            Work::Model => "the finite-element model",
            Work::ModeShapes => "the mode shapes",
            Work::ClosedLoop { .. } => "the closed loop",
        }
    }
}

/// Estimated cost of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Memory (bytes).
    pub bytes: f64,
    /// Time (s).
    pub seconds: f64,
}

/// The estimate of `work` on a mesh of `elements` elements (see the module table).
pub fn estimate(work: Work, elements: usize) -> Estimate {
    let n = 2.0 * elements as f64;
    let (bytes, flops) = match work {
        Work::Model => (40.0 * n * n, n * n * n / 3.0),
        Work::ModeShapes => (64.0 * n * n, 2.0 * n * n * n),
        Work::ClosedLoop { calibrate, dense } => {
            let steps = if calibrate { 15.0 } else { 1.0 };
            if dense {
                (480.0 * n * n, (12.0 + 20.0 * steps) * n * n * n)
            } else {
                // The model's dense matrices; banded projections (≈ 300 n² flops measured)
                // and ≈ 10 O(N²) complex passes of ≈ 20 flops per trial gain.
                (40.0 * n * n, (300.0 + 200.0 * steps) * n * n)
            }
        }
    };
    Estimate {
        bytes,
        seconds: flops / FLOPS,
    }
}

/// Work on a mesh whose estimate exceeds a limit; its message names the estimate and the
/// flag that raises the limit (the case puts it on its key, `beam.elements`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OverBudget {
    /// The memory estimate exceeds the memory limit.
    #[error(
        "{elements} elements need about {} of memory for {}, more than the limit of \
         {} (use fewer elements, or raise the limit with --memory-limit SIZE)",
        bytes_text(*.bytes),
        .work.describe(),
        bytes_text(*.limit as f64)
    )]
    Memory {
        /// What was to be done.
        work: Work,
        /// The mesh's elements.
        elements: usize,
        /// The estimate (bytes).
        bytes: f64,
        /// The limit (bytes).
        limit: u64,
    },
    /// The time estimate exceeds the time limit.
    #[error(
        "{elements} elements need about {} for {} (estimated at ~1e9 \
         flop/s), more than the limit of {} (use fewer elements, or raise the \
         limit with --time-limit SECONDS)",
        seconds_text(*.seconds),
        .work.describe(),
        seconds_text(*.limit)
    )]
    Time {
        /// What was to be done.
        work: Work,
        /// The mesh's elements.
        elements: usize,
        /// The estimate (s).
        seconds: f64,
        /// The limit (s).
        limit: f64,
    },
}

/// A size (`--memory-limit`, `--output-limit`) or a time limit (`--time-limit`) that
/// cannot be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LimitTextError {
    /// Not a number with an optional suffix.
    #[error("`{text}` is not a size; write e.g. 512M, 64G or 1T")]
    NotASize {
        /// The text given.
        text: String,
    },
    /// A size below one byte, or not finite.
    #[error("`{text}` is not a positive size; write e.g. 512M, 64G or 1T")]
    NotAPositiveSize {
        /// The text given.
        text: String,
    },
    /// Not a finite number of seconds > 0.
    #[error("`{text}` is not a positive number of seconds")]
    NotPositiveSeconds {
        /// The text given.
        text: String,
    },
}

impl Limits {
    /// Refuses `work` on `elements` elements when its estimate exceeds a limit.
    pub fn check(&self, work: Work, elements: usize) -> std::result::Result<(), OverBudget> {
        let e = estimate(work, elements);
        if e.bytes > self.memory_bytes as f64 {
            return Err(OverBudget::Memory {
                work,
                elements,
                bytes: e.bytes,
                limit: self.memory_bytes,
            });
        }
        if e.seconds > self.time_seconds {
            return Err(OverBudget::Time {
                work,
                elements,
                seconds: e.seconds,
                limit: self.time_seconds,
            });
        }
        Ok(())
    }

    /// Refuses a time history of `rows` rows of `values` values each, written to a file
    /// (`to_file`) or kept in memory, when it exceeds the output (or memory) limit. `keys`
    /// names the case keys that set its length.
    pub(crate) fn check_history(
        &self,
        rows: f64,
        values: usize,
        to_file: bool,
        keys: Quantity,
    ) -> Result<()> {
        let (per_value, limit, flag, what) = if to_file {
            (
                CSV_BYTES_PER_VALUE,
                self.output_bytes,
                "--output-limit SIZE",
                "response.csv",
            )
        } else {
            (
                MEMORY_BYTES_PER_VALUE,
                self.memory_bytes,
                "--memory-limit SIZE",
                "the time history in memory",
            )
        };
        let bytes = rows * (values as f64) * per_value as f64;
        if bytes > limit as f64 {
            return Err(Error::invalid(
                keys,
                format!(
                    "{} rows of {values} values make {what} about {}, more than the limit of {} \
                     (shorten simulation.end_time, lengthen simulation.output_step, or raise \
                     the limit with {flag})",
                    count_text(rows),
                    bytes_text(bytes),
                    bytes_text(limit as f64)
                ),
            ));
        }
        Ok(())
    }

    /// Refuses `steps` time steps of a system of `modes` modal coordinates when the time
    /// estimate exceeds the limit.
    pub(crate) fn check_steps(&self, steps: f64, modes: usize, keys: Quantity) -> Result<()> {
        // A Newmark step of the saturated loop: about 30 operations per modal coordinate.
        let seconds = steps * 30.0 * modes as f64 / FLOPS;
        if seconds > self.time_seconds {
            return Err(Error::invalid(
                keys,
                format!(
                    "{} time steps need about {}, more than the limit of {} (shorten \
                     simulation.end_time, lengthen simulation.time_step, or raise the limit \
                     with --time-limit SECONDS)",
                    count_text(steps),
                    seconds_text(seconds),
                    seconds_text(self.time_seconds)
                ),
            ));
        }
        Ok(())
    }
}

/// Parses a size: bytes, or a number with a suffix `K`, `M`, `G`, `T` (powers of 1024;
/// an optional trailing `B` or `iB`), e.g. `512M`, `64G`, `1.5T`.
pub fn parse_size(text: &str) -> std::result::Result<u64, LimitTextError> {
    let t = text.trim();
    let upper = t.to_ascii_uppercase();
    let stripped = upper
        .strip_suffix("IB")
        .or_else(|| upper.strip_suffix('B'))
        .unwrap_or(&upper);
    let (number, scale) = match stripped.chars().last() {
        Some('K') => (&stripped[..stripped.len() - 1], 1u64 << 10),
        Some('M') => (&stripped[..stripped.len() - 1], 1 << 20),
        Some('G') => (&stripped[..stripped.len() - 1], 1 << 30),
        Some('T') => (&stripped[..stripped.len() - 1], 1 << 40),
        _ => (stripped, 1),
    };
    let value: f64 = number
        .trim()
        .parse()
        .map_err(|_| LimitTextError::NotASize {
            text: text.to_string(),
        })?;
    let bytes = value * scale as f64;
    if !(bytes.is_finite() && bytes >= 1.0) {
        return Err(LimitTextError::NotAPositiveSize {
            text: text.to_string(),
        });
    }
    Ok(bytes.min(u64::MAX as f64) as u64)
}

/// Parses a time limit in seconds (> 0).
pub fn parse_seconds(text: &str) -> std::result::Result<f64, LimitTextError> {
    match text.trim().parse::<f64>() {
        Ok(s) if s.is_finite() && s > 0.0 => Ok(s),
        _ => Err(LimitTextError::NotPositiveSeconds {
            text: text.to_string(),
        }),
    }
}

/// `1.2 GB`-style text (decimal units).
pub(crate) fn bytes_text(bytes: f64) -> String {
    let units = [
        (1e15, "PB"),
        (1e12, "TB"),
        (1e9, "GB"),
        (1e6, "MB"),
        (1e3, "kB"),
    ];
    for (scale, unit) in units {
        if bytes >= scale {
            return format!("{} {unit}", significant(bytes / scale));
        }
    }
    format!("{} bytes", bytes.round())
}

fn seconds_text(seconds: f64) -> String {
    if seconds >= 86400.0 * 365.0 {
        format!("{} years", significant(seconds / (86400.0 * 365.0)))
    } else if seconds >= 86400.0 {
        format!("{} days", significant(seconds / 86400.0))
    } else if seconds >= 3600.0 {
        format!("{} hours", significant(seconds / 3600.0))
    } else {
        format!("{} s", significant(seconds))
    }
}

fn count_text(count: f64) -> String {
    if count < 1e6 {
        format!("{}", count.round())
    } else {
        format!("{count:.2e}")
    }
}

/// Three significant digits, plain for moderate magnitudes.
fn significant(value: f64) -> String {
    if !(1e-3..1e4).contains(&value) {
        format!("{value:.2e}")
    } else if value >= 100.0 {
        format!("{value:.0}")
    } else if value >= 10.0 {
        format!("{value:.1}")
    } else {
        format!("{value:.2}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_binary_suffixes() {
        assert_eq!(parse_size("512").unwrap(), 512);
        assert_eq!(parse_size("2K").unwrap(), 2048);
        assert_eq!(parse_size("1.5G").unwrap(), 3 << 29);
        assert_eq!(parse_size("64GiB").unwrap(), 64 << 30);
        assert_eq!(parse_size("1tb").unwrap(), 1 << 40);
        for bad in ["", "G", "-1G", "x", "nanG", "0"] {
            assert!(parse_size(bad).is_err(), "{bad}");
        }
        assert_eq!(
            parse_size("x").unwrap_err().to_string(),
            "`x` is not a size; write e.g. 512M, 64G or 1T"
        );
        assert_eq!(
            parse_size("0").unwrap_err().to_string(),
            "`0` is not a positive size; write e.g. 512M, 64G or 1T"
        );
        assert_eq!(
            parse_seconds("-1").unwrap_err().to_string(),
            "`-1` is not a positive number of seconds"
        );
    }

    #[test]
    fn a_billion_elements_are_refused_without_overflow() {
        let limits = Limits {
            memory_bytes: 1 << 40,
            time_seconds: 1e9,
            output_bytes: 1,
        };
        let e = limits.check(Work::Model, 1_000_000_000).unwrap_err();
        assert!(
            matches!(
                e,
                OverBudget::Memory {
                    elements: 1_000_000_000,
                    ..
                }
            ),
            "{e}"
        );
        let e = e.to_string();
        assert!(
            e.starts_with("1000000000 elements need about ") && e.contains("--memory-limit"),
            "{e}"
        );
        assert!(limits.check(Work::Model, usize::MAX / 2).is_err());
        assert!(limits
            .check(
                Work::ClosedLoop {
                    calibrate: true,
                    dense: false
                },
                10
            )
            .is_ok());
    }

    #[test]
    fn physical_memory_is_read_or_falls_back() {
        assert!(default_memory_limit() >= 1 << 20);
    }
}
