//! Presentation of a closed-loop [`Simulation`]: CSV of the time histories and the response
//! figure.
//!
//! [`ResponseWriter`] streams `response.csv` while the simulation runs (constant memory,
//! any length up to the output limit) and keeps a decimated copy for the figure: per time
//! bucket the samples where `W(L,t)` and `V(t)` take their minimum and maximum (at most 4
//! true samples per bucket, at most [`PLOT_BUCKETS`] buckets). A history of up to
//! `2 × PLOT_BUCKETS` samples is plotted whole; a longer one keeps every extreme of its
//! buckets, so the envelope drawn is the true one and no peak is lost.

use std::path::{Path, PathBuf};

use crate::analysis::response::{
    HistoryChannels, HistorySample, HistorySink, Simulation, TimeHistory,
};
use crate::error::{Error, Result};
use crate::report::csv_text::{csv_number, csv_string};
use crate::report::files::write_atomic;
use crate::report::plot::{write_figure, Chart, Series};

/// The CSV header of `response.csv`.
pub fn response_header(sensors: usize) -> Vec<String> {
    let mut header: Vec<String> = [
        "time",
        "tip_deflection",
        "tip_rotation",
        "voltage",
        "energy",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for k in 1..=sensors {
        header.push(format!("sensor{k}_voltage"));
        header.push(format!("sensor{k}_current"));
    }
    header.push("energy_rate".into());
    header
}

/// The CSV header of `response.csv` for a history of the layout `channels`: one channel,
/// [`response_header`]; several, `time, tip_deflection, tip_rotation`, one
/// `channelJ_voltage` per channel, `energy`, `channelJ_sensorK_voltage` and
/// `channelJ_sensorK_current` per sensor of each channel (K numbered within the channel's
/// laminate, bottom to top), `energy_rate`.
pub fn history_header(channels: &HistoryChannels) -> Vec<String> {
    if !channels.several() {
        return response_header(channels.sensor_count());
    }
    let mut header: Vec<String> = vec![
        "time".into(),
        "tip_deflection".into(),
        "tip_rotation".into(),
    ];
    for j in 1..=channels.sensors.len() {
        header.push(format!("channel{j}_voltage"));
    }
    header.push("energy".into());
    for (j, sensors) in channels.sensors.iter().enumerate() {
        for k in 1..=*sensors {
            header.push(format!("channel{}_sensor{k}_voltage", j + 1));
            header.push(format!("channel{}_sensor{k}_current", j + 1));
        }
    }
    header.push("energy_rate".into());
    header
}

/// `response.csv`: one row per output time, SI units (columns: [`history_header`]).
pub fn response_csv(simulation: &Simulation) -> Result<String> {
    let h = &simulation.history;
    let layout = HistoryChannels::of_history(h);
    let sensors = h.sensor_voltages.len();
    let rows: Vec<Vec<String>> = (0..h.time.len())
        .map(|i| {
            let mut row = vec![
                csv_number(Some(h.time[i])),
                csv_number(Some(h.tip_deflection[i])),
                csv_number(Some(h.tip_rotation[i])),
            ];
            if layout.several() {
                for series in &h.channel_voltages {
                    row.push(csv_number(Some(series[i])));
                }
            } else {
                row.push(csv_number(Some(h.voltage[i])));
            }
            row.push(csv_number(Some(h.energy[i])));
            for k in 0..sensors {
                row.push(csv_number(Some(h.sensor_voltages[k][i])));
                row.push(csv_number(Some(h.sensor_currents[k][i])));
            }
            row.push(csv_number(Some(h.energy_rate[i])));
            row
        })
        .collect();
    csv_string(&history_header(&layout), &rows)
}

/// The two panels of the response figure: tip deflection (mm) with the ±2 % band, and the
/// actuator voltage (V), against time (ms).
pub(crate) fn response_charts(simulation: &Simulation, title: &str) -> Vec<Chart> {
    let h = &simulation.history;
    let ms: Vec<f64> = h.time.iter().map(|t| t * 1e3).collect();
    let band = 0.02 * simulation.initial_tip_deflection.abs() * 1e3;
    let settled = match simulation.settling_time {
        Some(t) => format!("2 % settling time {:.4} ms", t * 1e3),
        None => "not settled".to_string(),
    };
    // The point the response is measured at: the tip, or initial.position.
    let (what, w) = match simulation.reference_position {
        Some(s) => (
            "deflection",
            format!("W({} L, t)", crate::text::four_significant(s)),
        ),
        None => ("tip deflection", "W(L, t)".to_string()),
    };
    vec![
        Chart {
            title: format!("{title}: {what} ({settled})"),
            x_label: "time t (ms)".into(),
            y_label: format!("{what} {w} (mm)"),
            series: vec![Series {
                label: w,
                points: ms
                    .iter()
                    .zip(&h.tip_deflection)
                    .map(|(t, w)| (*t, w * 1e3))
                    .collect(),
                dashed: false,
                markers: false,
            }],
            references: vec![(band, "±2 % band".into()), (-band, String::new())],
            y_range: None,
            ..Chart::default()
        },
        Chart {
            title: format!(
                "actuator voltage ({}, peak {:.1} V{})",
                // Channels of different gains show each (G_j from x = 0).
                if simulation
                    .channel_gains
                    .iter()
                    .any(|g| *g != simulation.gain)
                {
                    format!(
                        "gains G_j = {}",
                        simulation
                            .channel_gains
                            .iter()
                            .map(|g| format!("{g:.4e}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                } else {
                    format!("gain G = {:.4e}", simulation.gain)
                },
                simulation.peak_voltage,
                // A loop that does not settle is calibrated on its initial transient.
                match h.time.last() {
                    Some(&end) if simulation.peak_window < end => {
                        format!(" in the first {:.3} ms", simulation.peak_window * 1e3)
                    }
                    _ => String::new(),
                }
            ),
            x_label: "time t (ms)".into(),
            y_label: "voltage V(t) (V)".into(),
            series: if h.channel_voltages.len() > 1 {
                h.channel_voltages
                    .iter()
                    .enumerate()
                    .map(|(j, series)| Series {
                        label: format!("V{}(t), channel {}, sampled", j + 1, j + 1),
                        points: ms.iter().zip(series).map(|(t, v)| (*t, *v)).collect(),
                        dashed: j > 0,
                        markers: false,
                    })
                    .collect()
            } else {
                vec![Series {
                    label: "V(t), sampled".into(),
                    points: ms.iter().zip(&h.voltage).map(|(t, v)| (*t, *v)).collect(),
                    dashed: false,
                    markers: false,
                }]
            },
            // The sampled curve misses the crest of the fast mode the peak sits on (40
            // samples per first-mode period): the certified continuous peak as a level.
            references: vec![
                (
                    simulation.peak_voltage,
                    format!(
                        "peak |V| = {:.1} V at {:.4} ms (continuous)",
                        simulation.peak_voltage,
                        simulation.peak_voltage_time * 1e3
                    ),
                ),
                (-simulation.peak_voltage, String::new()),
            ],
            y_range: None,
            ..Chart::default()
        },
    ]
}

/// Buckets of the decimated history drawn in the response figure (about the pixel columns
/// of the PNG, twice over).
pub const PLOT_BUCKETS: usize = 4096;

/// One kept sample: time, W, φ, V, F, dF/dt, then (sensor voltage, current) per sensor,
/// then, with several channels, every channel's voltage.
type Row = Vec<f64>;

fn row_of(sample: &HistorySample) -> Row {
    let mut row = vec![
        sample.time,
        sample.tip_deflection,
        sample.tip_rotation,
        sample.voltage,
        sample.energy,
        sample.energy_rate,
    ];
    for (v, i) in sample.sensor_voltages.iter().zip(sample.sensor_currents) {
        row.push(*v);
        row.push(*i);
    }
    row.extend_from_slice(sample.channel_voltages);
    row
}

/// Streaming min/max decimation: each bucket keeps the samples of the extremes of `W`
/// (column 1) and `V` (column 3; with several channels, of every channel's voltage); when
/// there are `2 × PLOT_BUCKETS` buckets, neighbours are merged (the extremes of a union are
/// among the extremes of its parts), doubling the samples per bucket.
#[derive(Debug, Default)]
pub struct Decimator {
    buckets: Vec<Vec<Row>>,
    per_bucket: usize,
    in_last: usize,
    /// The columns whose extremes are kept.
    columns: Vec<usize>,
}

impl Decimator {
    /// An empty decimator.
    pub fn new() -> Self {
        Decimator {
            buckets: Vec::new(),
            per_bucket: 1,
            in_last: 0,
            columns: vec![1, 3],
        }
    }

    /// An empty decimator of a history of the layout `channels` (with several channels it
    /// keeps the extremes of every channel's voltage too).
    pub fn for_channels(channels: &HistoryChannels) -> Self {
        let first = 6 + 2 * channels.sensor_count();
        let mut decimator = Decimator::new();
        decimator
            .columns
            .extend((0..channels.voltage_count()).map(|j| first + j));
        decimator
    }

    /// Takes the next sample.
    pub fn push(&mut self, row: Row) {
        if self.buckets.is_empty() || self.in_last == self.per_bucket {
            if self.buckets.len() == 2 * PLOT_BUCKETS {
                let merged: Vec<Vec<Row>> = self
                    .buckets
                    .chunks(2)
                    .map(|pair| extremes(pair.concat(), &self.columns))
                    .collect();
                self.buckets = merged;
                self.per_bucket *= 2;
            }
            if self.buckets.is_empty() || self.in_last == self.per_bucket {
                self.buckets.push(Vec::new());
                self.in_last = 0;
            } else {
                // The last merged bucket is half full: keep filling it.
                self.in_last = self.per_bucket / 2;
            }
        }
        let last = self.buckets.last_mut().expect("a bucket");
        last.push(row);
        *last = extremes(std::mem::take(last), &self.columns);
        self.in_last += 1;
    }

    /// The kept samples in time order, as a history of one channel with `sensors` sensors.
    pub fn finish(self, sensors: usize) -> TimeHistory {
        self.finish_channels(&HistoryChannels::single(sensors))
    }

    /// The kept samples in time order, as a history of the layout `channels`.
    pub(crate) fn finish_channels(self, channels: &HistoryChannels) -> TimeHistory {
        let sensors = channels.sensor_count();
        let mut history = channels.empty_history();
        for row in self.buckets.into_iter().flatten() {
            for (j, series) in history.channel_voltages.iter_mut().enumerate() {
                series.push(row[6 + 2 * sensors + j]);
            }
            history.time.push(row[0]);
            history.tip_deflection.push(row[1]);
            history.tip_rotation.push(row[2]);
            history.voltage.push(row[3]);
            history.energy.push(row[4]);
            history.energy_rate.push(row[5]);
            for k in 0..sensors {
                history.sensor_voltages[k].push(row[6 + 2 * k]);
                history.sensor_currents[k].push(row[7 + 2 * k]);
            }
        }
        history
    }
}

/// The samples among `rows` where W and V (the values of `columns`) are smallest and
/// largest, in time order.
fn extremes(mut rows: Vec<Row>, columns: &[usize]) -> Vec<Row> {
    if rows.len() <= 1 {
        return rows;
    }
    let pick = |column: usize, largest: bool| {
        let mut best = 0;
        for (i, r) in rows.iter().enumerate() {
            let better = if largest {
                r[column] > rows[best][column]
            } else {
                r[column] < rows[best][column]
            };
            if better {
                best = i;
            }
        }
        best
    };
    let mut keep: Vec<usize> = columns
        .iter()
        .flat_map(|c| [pick(*c, false), pick(*c, true)])
        .collect();
    keep.sort_unstable();
    keep.dedup();
    let mut i = 0;
    rows.retain(|_| {
        let kept = keep.binary_search(&i).is_ok();
        i += 1;
        kept
    });
    rows
}

/// Streams `response.csv` into a directory while a simulation runs (a temporary file,
/// renamed into place by [`ResponseWriter::finish`]; removed if the run fails) and keeps the
/// decimated copy for the figure. Refuses to grow beyond `limit` bytes.
pub struct ResponseWriter {
    writer: Option<csv::Writer<std::io::BufWriter<std::fs::File>>>,
    temporary: PathBuf,
    path: PathBuf,
    channels: HistoryChannels,
    limit: u64,
    written: u64,
    decimator: Decimator,
}

impl ResponseWriter {
    /// Starts `dir/response.csv` for a model of one channel with `sensors` sensor layers.
    pub fn create(dir: &Path, sensors: usize, limit: u64) -> Result<Self> {
        Self::create_channels(dir, &HistoryChannels::single(sensors), limit)
    }

    /// Starts `dir/response.csv` for a history of the layout `channels`
    /// ([`HistoryChannels::of`] the model).
    pub(crate) fn create_channels(
        dir: &Path,
        channels: &HistoryChannels,
        limit: u64,
    ) -> Result<Self> {
        let path = dir.join("response.csv");
        crate::report::files::create_output_dir(dir)?;
        let temporary = dir.join(format!(".response.csv.{}.tmp", std::process::id()));
        let file = std::fs::File::create(&temporary).map_err(|e| Error::Io {
            path: temporary.clone(),
            message: e.to_string(),
        })?;
        let mut writer = csv::Writer::from_writer(std::io::BufWriter::new(file));
        writer
            .write_record(history_header(channels))
            .map_err(|e| csv_error(&path, e))?;
        Ok(ResponseWriter {
            writer: Some(writer),
            temporary,
            path,
            channels: channels.clone(),
            limit,
            written: 0,
            decimator: Decimator::for_channels(channels),
        })
    }

    /// Finishes the file (flush, sync, rename into place) and returns the decimated
    /// history for the figure.
    pub fn finish(mut self) -> Result<TimeHistory> {
        let writer = self.writer.take().expect("not finished yet");
        let io = |e: std::io::Error| Error::Io {
            path: self.path.clone(),
            message: e.to_string(),
        };
        let buffered = writer
            .into_inner()
            .map_err(|e| io(std::io::Error::other(e.to_string())))?;
        let file = buffered
            .into_inner()
            .map_err(|e| io(std::io::Error::other(e.to_string())))?;
        file.sync_all().map_err(io)?;
        std::fs::rename(&self.temporary, &self.path).map_err(io)?;
        let decimator = std::mem::take(&mut self.decimator);
        Ok(decimator.finish_channels(&self.channels))
    }
}

impl Drop for ResponseWriter {
    fn drop(&mut self) {
        if self.writer.is_some() {
            // Not finished: the run failed; leave nothing behind.
            self.writer = None;
            let _ = std::fs::remove_file(&self.temporary);
        }
    }
}

fn csv_error(path: &Path, e: csv::Error) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

impl HistorySink for ResponseWriter {
    fn record(&mut self, sample: &HistorySample) -> Result<()> {
        let row = row_of(sample);
        let cells: Vec<String> = row.iter().map(|v| csv_number(Some(*v))).collect();
        // Column order of the header: time, W, φ, V (one channel) or every channel's V,
        // F, sensors..., dF/dt.
        let sensors_end = 6 + 2 * sample.sensor_voltages.len();
        let mut ordered: Vec<&str> = if sample.channel_voltages.is_empty() {
            cells[..4].iter().map(String::as_str).collect()
        } else {
            cells[..3]
                .iter()
                .chain(&cells[sensors_end..])
                .map(String::as_str)
                .collect()
        };
        ordered.push(&cells[4]);
        ordered.extend(cells[6..sensors_end].iter().map(String::as_str));
        ordered.push(&cells[5]);
        self.written += ordered.iter().map(|c| c.len() as u64 + 1).sum::<u64>();
        if self.written > self.limit {
            return Err(Error::invalid_key(
                "--output-limit",
                format!(
                    "response.csv would exceed the output limit of {} (shorten \
                     simulation.end_time, lengthen simulation.output_step, or raise the limit \
                     with --output-limit SIZE)",
                    crate::budget::bytes_text(self.limit as f64)
                ),
            ));
        }
        let path = self.path.clone();
        self.writer
            .as_mut()
            .expect("not finished yet")
            .write_record(&ordered)
            .map_err(|e| csv_error(&path, e))?;
        self.decimator.push(row);
        Ok(())
    }

    fn to_file(&self) -> bool {
        true
    }
}

/// Writes `response.csv`, `response.svg` and `response.png` into `dir`.
pub fn write_response(simulation: &Simulation, title: &str, dir: &Path) -> Result<()> {
    write_atomic(
        &dir.join("response.csv"),
        response_csv(simulation)?.as_bytes(),
    )?;
    write_figure(&response_charts(simulation, title), &dir.join("response"))
}
