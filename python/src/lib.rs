//! `smartbeam._native`: the Python module's thin shell over the smartbeam library.
//!
//! Every analysis returns `(json, arrays)`: the JSON of the library's self-describing result
//! (the same `serde_json` the command line's `--json` prints) and, for the large series, a
//! dict of little-endian float64 bytes that the Python layer views as NumPy arrays without
//! a copy or a parse. Errors are raised as `ValueError` (input) or `RuntimeError` (numerical
//! failure) whose second argument is a JSON object with the key, file, line, column and
//! rule; `smartbeam/__init__.py` turns them into its typed exceptions. Long calls release
//! the GIL.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};

use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;

use smartbeam::analysis::response::TimeHistory;
use smartbeam::study::sweep::{run_sweep, Axis, Compare, SweepSpec};
use smartbeam::study::sweep_columns::{columns, Cell};
use smartbeam::{Coordinates, Error, LoopKind, StaticLoad};

/// Where overrides given from Python are said to come from in messages.
const ORIGIN: &str = "set";

/// The error as a Python exception: `(message, details_json)`. An error no case located
/// names its case key (`smartbeam::case::keyed`), as every Python message does.
fn to_py(error: Error) -> PyErr {
    let error = smartbeam::case::keyed(error);
    let mut details = serde_json::json!({
        "kind": if error.is_input_error() { "input" } else { "numerical" },
        "message": error.to_string(),
    });
    match &error {
        Error::Invalid { quantity, rule } => {
            details["key"] = smartbeam::case::key_of(quantity).into();
            details["rule"] = rule.clone().into();
        }
        Error::Case(c) => {
            details["key"] = c.key.clone().into();
            details["rule"] = c.rule.clone().into();
            details["file"] = c.file.display().to_string().into();
            if let Some((line, column)) = c.location {
                details["line"] = line.into();
                details["column"] = column.into();
            }
            details["override"] = c.from_override.clone().into();
        }
        Error::Io { path, message } => {
            details["file"] = path.display().to_string().into();
            details["rule"] = message.clone().into();
        }
        _ => {}
    }
    let args = (error.to_string(), details.to_string());
    if error.is_input_error() {
        PyValueError::new_err(args)
    } else {
        PyRuntimeError::new_err(args)
    }
}

fn json<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string(value).expect("results are plain data")
}

/// Float64 little-endian bytes of a series, written straight into the Python object.
fn bytes<'py>(py: Python<'py>, values: &[f64]) -> Bound<'py, PyBytes> {
    PyBytes::new_with(py, 8 * values.len(), |buffer| {
        for (chunk, v) in buffer.chunks_exact_mut(8).zip(values) {
            chunk.copy_from_slice(&v.to_le_bytes());
        }
        Ok(())
    })
    .expect("allocating a bytes object")
}

type Arrays<'py> = BTreeMap<String, (Bound<'py, PyBytes>, Vec<usize>)>;

/// The columns of a sweep: name and values (float64 bytes, or a list).
type Columns<'py> = Vec<(String, Bound<'py, PyAny>)>;

/// A validated case.
#[pyclass(module = "smartbeam._native", name = "NativeCase", frozen)]
struct NativeCase {
    inner: smartbeam::Case,
}

/// `base` with `key=value` overrides (none: `base` itself).
fn overridden(
    base: smartbeam::Result<smartbeam::Case>,
    overrides: Vec<String>,
) -> PyResult<NativeCase> {
    let base = base.map_err(to_py)?;
    if overrides.is_empty() {
        return Ok(NativeCase { inner: base });
    }
    base.with_set(ORIGIN, &overrides)
        .map(|inner| NativeCase { inner })
        .map_err(to_py)
}

/// A case from TOML text with `key=value` overrides.
fn layered(text: &str, name: &str, overrides: Vec<String>) -> PyResult<NativeCase> {
    overridden(smartbeam::Case::from_toml(text, name), overrides)
}

/// Reads a case file with `key=value` overrides.
#[pyfunction]
fn load(path: &str, overrides: Vec<String>) -> PyResult<NativeCase> {
    overridden(smartbeam::Case::load(path), overrides)
}

/// The paper's case with overrides.
#[pyfunction]
fn paper_case(overrides: Vec<String>) -> PyResult<NativeCase> {
    layered(
        smartbeam::case::PAPER_CASE_TEXT,
        smartbeam::case::PAPER_CASE_NAME,
        overrides,
    )
}

/// A case from TOML text.
#[pyfunction]
fn from_toml(text: &str, name: &str, overrides: Vec<String>) -> PyResult<NativeCase> {
    layered(text, name, overrides)
}

/// A case from the JSON of a dict with the case file's keys (converted to TOML).
#[pyfunction]
fn from_json(text: &str, name: &str, overrides: Vec<String>) -> PyResult<NativeCase> {
    let value: toml::Value = serde_json::from_str(text).map_err(|e| {
        to_py(Error::invalid_key(
            "case",
            format!("not a case: {e} (give a dict of the case file's tables)"),
        ))
    })?;
    let toml = toml::to_string(&value).map_err(|e| {
        to_py(Error::invalid_key(
            "case",
            format!("cannot be written as a case file: {e}"),
        ))
    })?;
    layered(&toml, name, overrides)
}

fn history_arrays<'py>(py: Python<'py>, history: &TimeHistory) -> Arrays<'py> {
    let mut arrays = Arrays::new();
    let n = history.time.len();
    let mut add = |name: String, values: &[f64]| {
        arrays.insert(name, (bytes(py, values), vec![values.len()]));
    };
    add("t".into(), &history.time);
    add("tip_deflection".into(), &history.tip_deflection);
    add("tip_rotation".into(), &history.tip_rotation);
    add("voltage".into(), &history.voltage);
    add("energy".into(), &history.energy);
    add("energy_rate".into(), &history.energy_rate);
    let flat = |series: &[Vec<f64>]| -> Vec<f64> { series.iter().flatten().copied().collect() };
    arrays.insert(
        "sensor_voltages".into(),
        (
            bytes(py, &flat(&history.sensor_voltages)),
            vec![history.sensor_voltages.len(), n],
        ),
    );
    arrays.insert(
        "sensor_currents".into(),
        (
            bytes(py, &flat(&history.sensor_currents)),
            vec![history.sensor_currents.len(), n],
        ),
    );
    // Several channels: every channel's voltage (one row per channel) and the channel of
    // each sensor row (as float64, like every array here).
    if !history.channel_voltages.is_empty() {
        arrays.insert(
            "channel_voltages".into(),
            (
                bytes(py, &flat(&history.channel_voltages)),
                vec![history.channel_voltages.len(), n],
            ),
        );
        let channels: Vec<f64> = history.sensor_channels.iter().map(|c| *c as f64).collect();
        arrays.insert(
            "sensor_channels".into(),
            (bytes(py, &channels), vec![channels.len()]),
        );
    }
    arrays
}

fn matrix_arrays<'py>(
    py: Python<'py>,
    name: &str,
    m: &[Vec<f64>],
    cols: usize,
    arrays: &mut Arrays<'py>,
) {
    let flat: Vec<f64> = m.iter().flatten().copied().collect();
    arrays.insert(name.into(), (bytes(py, &flat), vec![m.len(), cols]));
}

#[pymethods]
impl NativeCase {
    /// The case summary (JSON).
    fn summary(&self) -> String {
        json(&self.inner.summary())
    }

    /// The same case with more overrides.
    fn with_set(&self, overrides: Vec<String>) -> PyResult<NativeCase> {
        self.inner
            .with_set(ORIGIN, &overrides)
            .map(|inner| NativeCase { inner })
            .map_err(to_py)
    }

    /// The same case with other resource limits (sizes as the CLI reads them: `512M`).
    #[pyo3(signature = (memory=None, time=None, output=None))]
    fn with_limits(
        &self,
        memory: Option<&str>,
        time: Option<f64>,
        output: Option<&str>,
    ) -> PyResult<NativeCase> {
        let mut limits = self.inner.limits;
        let size = |key: &str, text: &str| {
            smartbeam::budget::parse_size(text)
                .map_err(|rule| to_py(Error::invalid_key(key, rule.to_string())))
        };
        if let Some(m) = memory {
            limits.memory_bytes = size("memory", m)?;
        }
        if let Some(o) = output {
            limits.output_bytes = size("output", o)?;
        }
        if let Some(t) = time {
            if !(t.is_finite() && t > 0.0) {
                return Err(to_py(Error::invalid_key(
                    "time",
                    "must be a number of seconds > 0",
                )));
            }
            limits.time_seconds = t;
        }
        let mut inner = self.inner.clone();
        inner.set_limits(limits);
        Ok(NativeCase { inner })
    }

    fn section(&self) -> String {
        json(&self.inner.section_properties())
    }

    /// Modes: `(json, {})`; the shapes are in the JSON (small).
    fn modal(&self, py: Python<'_>, modes: usize, shapes: bool) -> PyResult<String> {
        let case = &self.inner;
        let run = py
            .detach(|| {
                if shapes {
                    case.modal(modes)
                } else {
                    case.frequencies(modes)
                }
            })
            .map_err(to_py)?;
        Ok(json(&run))
    }

    /// Statics under `tip_load` (N), `voltage` (V, every channel), `voltages` (V, one per
    /// channel) or a `force` (N) at `x` (m).
    #[pyo3(signature = (tip_load, voltage, voltages, named, force, x))]
    fn statics(
        &self,
        tip_load: Option<f64>,
        voltage: Option<f64>,
        voltages: Option<Vec<f64>>,
        named: Option<Vec<(String, f64)>>,
        force: Option<f64>,
        x: Option<f64>,
    ) -> PyResult<String> {
        // Voltages by channel number or name: the CLI's `--voltage 1=100,root=-50`.
        let voltages = match (voltages, named) {
            (None, Some(pairs)) => Some(
                self.inner
                    .channel_voltages(&pairs, "voltage")
                    .map_err(to_py)?,
            ),
            (voltages, None) => voltages,
            (Some(_), Some(_)) => unreachable!("the Python layer passes one of them"),
        };
        let load = match (tip_load, voltage, voltages, force, x) {
            (Some(p), None, None, None, None) => StaticLoad::TipLoad(p),
            (None, Some(v), None, None, None) => StaticLoad::Voltage(v),
            (None, None, Some(v), None, None) => StaticLoad::ChannelVoltages(v),
            (None, None, None, Some(force), Some(x)) => StaticLoad::PointLoad { x, force },
            _ => {
                return Err(to_py(Error::invalid_key(
                    "statics",
                    "give exactly one of tip_load (N), voltage (V: a number for every channel \
                     or one per channel), and force (N) with x (m) or position (of L)",
                )))
            }
        };
        self.inner.statics(load).map(|r| json(&r)).map_err(to_py)
    }

    /// The closed-loop response: JSON without the history, and the history's arrays.
    fn simulate<'py>(&self, py: Python<'py>, history: bool) -> PyResult<(String, Arrays<'py>)> {
        let case = &self.inner;
        let mut run = py
            .detach(|| {
                if history {
                    case.simulate()
                } else {
                    case.simulate_into(None)
                }
            })
            .map_err(to_py)?;
        let series = std::mem::take(&mut run.result.history);
        let arrays = if history {
            history_arrays(py, &series)
        } else {
            Arrays::new()
        };
        Ok((json(&run), arrays))
    }

    /// Benchmark support: the seconds of each of `repeats` Rust calls of the simulation
    /// (with its history, or without), timed in Rust with no Python in between; the
    /// comparison for `python/benches/overhead.py`.
    fn _bench_simulate(&self, py: Python<'_>, repeats: usize, history: bool) -> PyResult<Vec<f64>> {
        let case = &self.inner;
        py.detach(|| {
            (0..repeats)
                .map(|_| {
                    let start = std::time::Instant::now();
                    let run = if history {
                        case.simulate()
                    } else {
                        case.simulate_into(None)
                    };
                    run.map(|r| {
                        std::hint::black_box(&r);
                        start.elapsed().as_secs_f64()
                    })
                })
                .collect::<smartbeam::Result<Vec<f64>>>()
        })
        .map_err(to_py)
    }

    fn stability(&self, py: Python<'_>) -> PyResult<String> {
        let case = &self.inner;
        py.detach(|| case.stability())
            .map(|r| json(&r))
            .map_err(to_py)
    }

    /// The state-space model: JSON without the matrices, and the matrices' arrays.
    fn state_space<'py>(
        &self,
        py: Python<'py>,
        kind: &str,
        coordinates: &str,
    ) -> PyResult<(String, Arrays<'py>)> {
        let kind: LoopKind = kind.parse().map_err(to_py)?;
        let coordinates: Coordinates = coordinates.parse().map_err(to_py)?;
        let case = &self.inner;
        let mut run = py
            .detach(|| case.state_space(kind, coordinates))
            .map_err(to_py)?;
        let ss = &mut run.result;
        let (n, inputs) = (ss.states.len(), ss.inputs.len());
        let mut arrays = Arrays::new();
        matrix_arrays(py, "A", &std::mem::take(&mut ss.a), n, &mut arrays);
        matrix_arrays(py, "B", &std::mem::take(&mut ss.b), inputs, &mut arrays);
        matrix_arrays(py, "C", &std::mem::take(&mut ss.c), n, &mut arrays);
        matrix_arrays(py, "D", &std::mem::take(&mut ss.d), inputs, &mut arrays);
        let x0 = std::mem::take(&mut ss.x0);
        arrays.insert("x0".into(), (bytes(py, &x0), vec![n]));
        Ok((json(&run), arrays))
    }

    /// A sweep over `axes` (`key=values` as the command line's `--over`): the columns of
    /// `sweep.csv`, numbers as float arrays (NaN where none), the rest as lists.
    #[pyo3(signature = (axes, compare, threads=None))]
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        axes: Vec<String>,
        compare: Option<&str>,
        threads: Option<usize>,
    ) -> PyResult<(String, Columns<'py>)> {
        let compare = match compare {
            None => Compare::Nothing,
            Some("theory") => Compare::Theory,
            Some(other) => {
                return Err(to_py(Error::invalid_key(
                    "compare",
                    format!("must be None or \"theory\" (got {other:?})"),
                )))
            }
        };
        let spec = SweepSpec {
            axes: axes
                .iter()
                .map(|a| Axis::parse(a))
                .collect::<smartbeam::Result<_>>()
                .map_err(to_py)?,
            compare,
        };
        spec.validate().map_err(to_py)?;
        let stop = AtomicBool::new(false);
        let case = &self.inner;
        let mut signal: Option<PyErr> = None;
        let result = py.detach(|| {
            std::thread::scope(|scope| {
                let stop = &stop;
                // The library's one thread pool (the CLI's too), on a scoped thread so that
                // this one stays free to poll for Ctrl-C.
                let work = scope.spawn(move || {
                    smartbeam::study::parallel::with_threads(threads, "threads", || {
                        run_sweep(case, &spec, None, &|| {}, &|| stop.load(Ordering::SeqCst))
                    })
                });
                // Ctrl-C reaches Python's signal handler on the main thread: look every
                // 50 ms, and stop the sweep between points when it came.
                while !work.is_finished() {
                    std::thread::sleep(std::time::Duration::from_millis(50));
                    if signal.is_none() {
                        if let Err(e) = Python::attach(|py| py.check_signals()) {
                            signal = Some(e);
                            stop.store(true, Ordering::SeqCst);
                        }
                    }
                }
                work.join()
            })
        });
        if let Some(e) = signal {
            return Err(e);
        }
        let result = match result {
            Ok(r) => r.map_err(to_py)?,
            Err(_) => return Err(PyRuntimeError::new_err("the sweep's worker panicked")),
        };
        if stop.load(Ordering::SeqCst) {
            return Err(PyKeyboardInterrupt::new_err("sweep interrupted"));
        }
        let mut out = Vec::new();
        for (name, cells) in columns(&result) {
            let numeric = cells.iter().all(|c| {
                matches!(c, Cell::Number(_) | Cell::Empty)
                    || matches!(c, Cell::Axis(v) if v.number().is_some())
            });
            let flags = cells
                .iter()
                .all(|c| matches!(c, Cell::Flag(_) | Cell::Empty))
                && cells.iter().any(|c| matches!(c, Cell::Flag(_)));
            let value: Bound<'py, PyAny> = if flags {
                let values: Vec<Option<bool>> = cells
                    .iter()
                    .map(|c| match c {
                        Cell::Flag(b) => Some(*b),
                        _ => None,
                    })
                    .collect();
                values.into_pyobject(py)?.into_any()
            } else if numeric {
                let values: Vec<f64> = cells
                    .iter()
                    .map(|c| match c {
                        Cell::Number(Some(v)) => *v,
                        Cell::Axis(v) => v.number().unwrap_or(f64::NAN),
                        _ => f64::NAN,
                    })
                    .collect();
                bytes(py, &values).into_any()
            } else {
                let values: Vec<Option<String>> = cells
                    .iter()
                    .map(|c| match c {
                        Cell::Axis(v) => Some(v.text()),
                        Cell::Flag(b) => Some(b.to_string()),
                        Cell::Word(w) => Some(w.clone()),
                        Cell::Number(v) => v.map(|v| v.to_string()),
                        Cell::Empty => None,
                    })
                    .collect();
                values.into_pyobject(py)?.into_any()
            };
            out.push((name, value));
        }
        let summary = serde_json::json!({
            "case": self.inner.summary(),
            "points": result.rows.len(),
            "failed": result.failed_points(),
        });
        Ok((summary.to_string(), out))
    }
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<NativeCase>()?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(paper_case, m)?)?;
    m.add_function(wrap_pyfunction!(from_toml, m)?)?;
    m.add_function(wrap_pyfunction!(from_json, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
