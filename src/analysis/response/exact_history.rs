//! The sampled histories of the exact response: every output on the output grid from its
//! exponential sum, `F = ½‖z‖²` from the state's residue vectors, `dF/dt` from the channels'
//! powers, handed to a [`HistorySink`] in chunks of [`HISTORY_CHUNK`] samples.

use faer::{c64, Mat};

use super::exact::ExactResponse;
use super::history::{HistorySample, HistorySink};
use super::plant::Plant;
use crate::analysis::plant_modes::ChannelModes;
use crate::error::{Error, Result};
use crate::numeric::exponential_sum::ExponentialSum;

/// Number of output intervals of `[0, end]` at `step`: the history's times are `i·step`
/// for `i = 0 ..= intervals`, the grid points up to `end` (one time grid, equally spaced;
/// `end` itself is a sample only when it is a grid point, to a relative 1e-9 of a step).
pub(super) fn output_intervals(end: f64, step: f64) -> f64 {
    (end / step + 1e-9).floor()
}

/// Samples per product `R E` of [`exact_history`].
const HISTORY_CHUNK: usize = 256;

/// The largest matrix of closed-loop state modes [`exact_history`] holds for `F(t)` (B).
const MAX_STATE_BYTES: f64 = 2.0 * 1024.0 * 1024.0 * 1024.0;

/// The outputs a history samples, in the order of a row of values (W, φ, V, D₁·Δ′, r₁·Δ′,
/// then (charge, current) per sensor of the first channel; with several channels every
/// other channel's D_j·Δ′ and r_j·Δ′, the other channels' (charge, current) per sensor,
/// every channel's voltage), and what turns a row into a sample.
struct HistoryLayout {
    outputs: Vec<ExponentialSum>,
    /// Every channel's columns in a row, in channel order.
    channels: Vec<ChannelColumns>,
    /// Every sensor (of every channel, in channel order): the index of its charge in a row
    /// (its current follows) and its capacitance `C_s` (F).
    sensors: Vec<(usize, f64)>,
    /// With several channels, the index of the first channel voltage in a row (every
    /// channel's voltage then goes to the sample); `None` for one channel.
    channel_voltages_at: Option<usize>,
    /// Behind an amplifier filter the applied voltage is not −G_j J1_j (r_j·Δ′): the power
    /// is Σ_j J1_j V_j (D_j·Δ′) with the filters' outputs V_j.
    filtered: bool,
}

/// Where channel `j`'s values are in a row of a history, and its constants.
struct ChannelColumns {
    /// `g_j = G_j J1_j²`.
    damping: f64,
    /// `J1_j` (N·m/V).
    actuation_coefficient: f64,
    /// Index of `D_j·Δ′` in a row (`r_j·Δ′` follows).
    actuator_rate: usize,
    /// Index of its applied voltage `V_j`.
    voltage: usize,
}

fn history_layout(plant: &Plant, response: &ExactResponse) -> HistoryLayout {
    let closed = &response.closed;
    let c = &response.coordinates;
    let modes = &plant.modes;
    let several = closed.channels.len() > 1;
    // Outputs in a fixed order: W, φ, V, D·Δ′, r·Δ′, then (charge, current) per sensor.
    let first = &modes.channels[0];
    let mut rows = vec![
        closed.displacement_output(&modes.tip_rotation),
        closed.rate_output(&first.actuator),
        closed.rate_output(&first.feedback(closed.law)),
    ];
    // (A row's value of `rows[i]`, i ≥ 1, is at index 2 + i: W and V are not among `rows`.)
    let mut sensors: Vec<(usize, f64)> = Vec::new();
    let mut add_sensors = |rows: &mut Vec<Vec<f64>>, channel: &ChannelModes| {
        for (charge, capacitance) in channel
            .sensor_charges
            .iter()
            .zip(&channel.sensor_capacitances)
        {
            sensors.push((2 + rows.len(), *capacitance));
            rows.push(closed.displacement_output(charge));
            rows.push(closed.rate_output(charge));
        }
    };
    add_sensors(&mut rows, first);
    let mut actuator_rates = vec![3];
    // Several channels: every other channel's D_j·Δ′ and r_j·Δ′ for dF/dt, after the rest,
    // then the other channels' (charge, current) per sensor.
    for c in closed.channels.iter().skip(1) {
        actuator_rates.push(2 + rows.len());
        rows.push(closed.rate_output(&c.modal_actuator));
        rows.push(closed.rate_output(&c.modal_feedback));
    }
    for channel in modes.channels.iter().skip(1) {
        add_sensors(&mut rows, channel);
    }
    let row_refs: Vec<&[f64]> = rows.iter().map(|r| r.as_slice()).collect();
    let mut computed = closed.outputs(&row_refs, c).into_iter();
    let mut outputs = vec![response.tip_deflection.clone()];
    outputs.push(computed.next().expect("tip rotation"));
    outputs.push(response.voltage_of(0).clone());
    outputs.extend(computed);
    // Several channels: every channel's voltage, last.
    let channel_voltages_at = several.then_some(outputs.len());
    if several {
        outputs.extend(response.voltages().iter().cloned());
    }
    let channels = closed
        .channels
        .iter()
        .zip(actuator_rates)
        .enumerate()
        .map(|(j, (c, actuator_rate))| ChannelColumns {
            damping: c.damping(),
            actuation_coefficient: c.actuation_coefficient,
            actuator_rate,
            voltage: channel_voltages_at.map_or(2, |at| at + j),
        })
        .collect();
    HistoryLayout {
        outputs,
        channels,
        sensors,
        channel_voltages_at,
        filtered: closed.added_states.is_some(),
    }
}

/// The state's residue vectors `rₖ` (×2 for a conjugate pair) as the columns of `R`, split
/// into real and imaginary parts: `z(t) = Re R e(t)`, `e(t) = (e^{λₖt})ₖ`, so that a chunk
/// of samples is one product `R E`.
struct StateResidues {
    /// `Re R` (2N × modes).
    re: Mat<f64>,
    /// `−Im R` (2N × modes).
    im: Mat<f64>,
}

fn state_residues(response: &ExactResponse, reps: usize) -> Result<StateResidues> {
    let closed = &response.closed;
    let c = &response.coordinates;
    let size = 2 * closed.modes_count();
    let state_bytes = (size * reps * std::mem::size_of::<c64>()) as f64;
    if state_bytes > MAX_STATE_BYTES {
        return Err(Error::invalid(
            crate::Quantity::Simulation,
            format!(
                "the energy history F(t) of {} modes needs the {size} × {reps} closed-loop \
                 state modes ({}): above {}; refine less, or run without the history \
                 (--json summary)",
                closed.modes_count(),
                crate::budget::bytes_text(state_bytes),
                crate::budget::bytes_text(MAX_STATE_BYTES)
            ),
        ));
    }
    let state_modes = closed.state_modes(c);
    // Re z = Re R Re e − Im R Im e: two real products instead of one complex one.
    let residues_re = Mat::<f64>::from_fn(size, reps, |i, k| state_modes[k][i].re);
    let residues_im = Mat::<f64>::from_fn(size, reps, |i, k| -state_modes[k][i].im);
    drop(state_modes);
    Ok(StateResidues {
        re: residues_re,
        im: residues_im,
    })
}

impl StateResidues {
    /// `F = ½ ‖Re R e‖²` of every column of a chunk, the columns split over rayon's threads.
    fn energies(&self, chunk: &Mat<c64>, columns: usize) -> Vec<f64> {
        let (size, reps) = (self.re.nrows(), self.re.ncols());
        use rayon::prelude::*;
        let block = columns.div_ceil(2 * rayon::current_num_threads()).max(1);
        (0..columns)
            .step_by(block)
            .collect::<Vec<usize>>()
            .into_par_iter()
            .flat_map_iter(|first| {
                let width = block.min(columns - first);
                let part = chunk.subcols(first, width);
                let (re, im) = (
                    Mat::<f64>::from_fn(reps, width, |k, s| part[(k, s)].re),
                    Mat::<f64>::from_fn(reps, width, |k, s| part[(k, s)].im),
                );
                let mut z = Mat::<f64>::zeros(size, width);
                let product = |z: &mut Mat<f64>, a: &Mat<f64>, b: &Mat<f64>, accum| {
                    faer::linalg::matmul::matmul(
                        z.as_mut(),
                        accum,
                        a.as_ref(),
                        b.as_ref(),
                        1.0,
                        faer::Par::Seq,
                    )
                };
                product(&mut z, &self.re, &re, faer::Accum::Replace);
                product(&mut z, &self.im, &im, faer::Accum::Add);
                (0..width)
                    .map(|s| 0.5 * (0..size).map(|i| z[(i, s)].powi(2)).sum::<f64>())
                    .collect::<Vec<f64>>()
            })
            .collect()
    }
}

/// A sample's per-sensor and per-channel values, reused from row to row.
struct RowBuffers {
    sensor_voltages: Vec<f64>,
    sensor_currents: Vec<f64>,
    channel_voltages: Vec<f64>,
}

/// Hands the samples of a chunk (`times`, their rows of output values, their exponentials
/// in the columns of `chunk`) to `sink`.
fn record_chunk(
    layout: &HistoryLayout,
    residues: &StateResidues,
    buffers: &mut RowBuffers,
    (times, values, chunk): (&[f64], &[Vec<f64>], &Mat<c64>),
    sink: &mut dyn HistorySink,
) -> Result<()> {
    let columns = times.len();
    let energy_of = residues.energies(chunk, columns);
    for (s, (t, values)) in times.iter().zip(values.iter()).enumerate() {
        let energy = energy_of[s];
        for (k, (at, capacitance)) in layout.sensors.iter().enumerate() {
            buffers.sensor_voltages[k] = values[*at] / capacitance;
            buffers.sensor_currents[k] = values[at + 1];
        }
        if let Some(at) = layout.channel_voltages_at {
            buffers.channel_voltages.copy_from_slice(&values[at..]);
        }
        // dF/dt = Σ_j J1_j V_j (D_j·Δ′), without a filter −Σ_j g_j (D_j·Δ′)(r_j·Δ′): the
        // first channel's term, then the sum of the others' (the order of before, to the
        // bit and to the sign of a zero).
        let (first, others) = layout.channels.split_first().expect("a loop has a channel");
        let energy_rate = if layout.filtered {
            let power = |c: &ChannelColumns| {
                c.actuation_coefficient * values[c.voltage] * values[c.actuator_rate]
            };
            power(first) + others.iter().map(power).sum::<f64>()
        } else {
            let (d, r) = (first.actuator_rate, first.actuator_rate + 1);
            -first.damping * values[d] * values[r]
                - others
                    .iter()
                    .map(|c| c.damping * values[c.actuator_rate] * values[c.actuator_rate + 1])
                    .sum::<f64>()
        };
        sink.record(&HistorySample {
            time: *t,
            tip_deflection: values[0],
            tip_rotation: values[1],
            voltage: values[2],
            energy,
            energy_rate,
            sensor_voltages: &buffers.sensor_voltages,
            sensor_currents: &buffers.sensor_currents,
            channel_voltages: &buffers.channel_voltages,
        })?;
    }
    Ok(())
}

/// Samples every history of the exact response on the output times: linear outputs from
/// their exponential sums (all share the exponents, advanced by the recurrence
/// `e^{λ(t+Δt)} = e^{λt} e^{λΔt}` and re-seeded every 256 steps), `F = ½‖z‖²` from the
/// state, `dF/dt = −G J1² (D·Δ′)(r·Δ′)` (summed over the channels when there are
/// several; the voltage is then the first channel's).
pub(super) fn exact_history(
    plant: &Plant,
    response: &ExactResponse,
    end: f64,
    step: f64,
    sink: &mut dyn HistorySink,
) -> Result<()> {
    let layout = history_layout(plant, response);
    let rates = layout.outputs[0].rates.clone();
    let reps = rates.len();
    let residues = state_residues(response, reps)?;
    let mut buffers = RowBuffers {
        sensor_voltages: vec![0.0; layout.sensors.len()],
        sensor_currents: vec![0.0; layout.sensors.len()],
        channel_voltages: vec![
            0.0;
            layout
                .channel_voltages_at
                .map_or(0, |at| layout.outputs.len() - at)
        ],
    };
    let mut exps: Vec<c64> = Vec::new();
    // Times i·step on the output grid up to `end`; the gap is the uniform step of the
    // recurrence.
    let intervals = output_intervals(end, step) as usize;
    let uniform_step = if intervals >= 1 { step } else { 0.0 };
    let factors: Vec<c64> = rates.iter().map(|l| (l * uniform_step).exp()).collect();
    let mut previous: Option<f64> = None;
    let mut times: Vec<f64> = Vec::with_capacity(HISTORY_CHUNK);
    let mut values: Vec<Vec<f64>> = Vec::with_capacity(HISTORY_CHUNK);
    let mut chunk = Mat::<c64>::zeros(reps, HISTORY_CHUNK);
    let mut flush = |times: &mut Vec<f64>, values: &mut Vec<Vec<f64>>, chunk: &Mat<c64>| {
        record_chunk(
            &layout,
            &residues,
            &mut buffers,
            (times, values, chunk),
            sink,
        )?;
        times.clear();
        values.clear();
        Ok::<(), Error>(())
    };
    for i in 0..=intervals {
        let t = i as f64 * step;
        let uniform =
            previous.is_some_and(|p| i % 256 != 0 && (t - p - uniform_step).abs() < 1e-9 * t);
        if uniform {
            for (e, f) in exps.iter_mut().zip(&factors) {
                *e *= f;
            }
        } else {
            exps = rates.iter().map(|l| (l * t).exp()).collect();
        }
        let column = times.len();
        for (k, e) in exps.iter().enumerate() {
            chunk[(k, column)] = *e;
        }
        values.push(
            layout
                .outputs
                .iter()
                .map(|y| {
                    y.amplitudes
                        .iter()
                        .zip(&exps)
                        .map(|(a, e)| (a * e).re)
                        .sum()
                })
                .collect(),
        );
        times.push(t);
        if times.len() == HISTORY_CHUNK {
            flush(&mut times, &mut values, &chunk)?;
        }
        previous = Some(t);
    }
    if !times.is_empty() {
        flush(&mut times, &mut values, &chunk)?;
    }
    Ok(())
}
