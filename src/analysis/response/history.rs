//! The sampled histories of a simulation: [`TimeHistory`] (in memory), [`HistorySink`]
//! (streamed), one [`HistorySample`] per output time, the per-channel layout
//! [`HistoryChannels`], and the refusal of a history that exceeds the limits.

use serde::Serialize;

use crate::analysis::options::ResponseOptions;
use crate::error::Result;
use crate::model::Model;

/// Sampled time histories (all the same length).
#[derive(Debug, Clone, Default, Serialize)]
pub struct TimeHistory {
    /// Time `t` (s).
    pub time: Vec<f64>,
    /// `W(L,t)` (m).
    pub tip_deflection: Vec<f64>,
    /// `φ(L,t)` (rad).
    pub tip_rotation: Vec<f64>,
    /// Actuator voltage `V(t)` (V).
    pub voltage: Vec<f64>,
    /// Lyapunov functional `F(t)`, eq. 17 with the tip-mass terms (J).
    pub energy: Vec<f64>,
    /// `dF/dt` of the actuators (W): the power `Σ_j J1_j V_j (D_j·Δ′)` the applied
    /// voltages put into the beam (eq. 19); with structural damping `F` falls faster, by the
    /// damping's own loss.
    pub energy_rate: Vec<f64>,
    /// Sensor voltages `V_k = q_k/C_s` (V), one series per sensor (eq. 15).
    pub sensor_voltages: Vec<Vec<f64>>,
    /// Sensor currents `i_k = dq_k/dt` (A), one series per sensor (eq. 16).
    pub sensor_currents: Vec<Vec<f64>>,
    /// With several channels, every channel's applied voltage `V_j(t)` (V), one series per
    /// channel in channel order (the first is `voltage`); empty for one channel.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub channel_voltages: Vec<Vec<f64>>,
    /// With several channels, the channel (numbered from 1 at `x = 0`) of each series of
    /// `sensor_voltages` and `sensor_currents`, which then hold every channel's sensors in
    /// channel order; empty for one channel (whose sensors they are).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub sensor_channels: Vec<usize>,
}

/// One sample of the time histories, as it is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistorySample<'a> {
    /// Time `t` (s).
    pub time: f64,
    /// `W(L,t)` (m).
    pub tip_deflection: f64,
    /// `φ(L,t)` (rad).
    pub tip_rotation: f64,
    /// Actuator voltage `V(t)` (V) (the first channel's when there are several).
    pub voltage: f64,
    /// Lyapunov functional `F(t)` (J).
    pub energy: f64,
    /// `dF/dt` of the actuators (W), as [`TimeHistory::energy_rate`].
    pub energy_rate: f64,
    /// Sensor voltages (V), one per sensor: with several channels every channel's sensors,
    /// in channel order ([`HistoryChannels`]).
    pub sensor_voltages: &'a [f64],
    /// Sensor currents (A), one per sensor, in the order of `sensor_voltages`.
    pub sensor_currents: &'a [f64],
    /// With several channels every channel's applied voltage (V), in channel order (the
    /// first is `voltage`); empty for one channel.
    pub channel_voltages: &'a [f64],
}

/// The per-channel layout of a history: the number of sensors of each channel. A beam of
/// one channel (or none) has the single-channel history (`voltage`, `sensorK_…`); a beam
/// of several has every channel's voltage and every channel's sensors, in channel order.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize)]
pub struct HistoryChannels {
    /// Sensors of each channel (one entry for one channel, or for none: the model's
    /// sensor rows).
    pub sensors: Vec<usize>,
}

impl HistoryChannels {
    /// The layout of `model`'s history.
    pub fn of(model: &Model) -> Self {
        if model.channels.is_empty() {
            return Self::single(0);
        }
        HistoryChannels {
            sensors: model
                .channels
                .iter()
                .map(|c| c.sensor_charge_rows.len())
                .collect(),
        }
    }

    /// The layout of a history of one channel with `sensors` sensors.
    pub fn single(sensors: usize) -> Self {
        HistoryChannels {
            sensors: vec![sensors],
        }
    }

    /// The layout of a recorded history ([`TimeHistory::channel_voltages`],
    /// [`TimeHistory::sensor_channels`]).
    pub fn of_history(history: &TimeHistory) -> Self {
        if history.channel_voltages.len() <= 1 {
            return HistoryChannels::single(history.sensor_voltages.len());
        }
        HistoryChannels {
            sensors: (1..=history.channel_voltages.len())
                .map(|j| history.sensor_channels.iter().filter(|c| **c == j).count())
                .collect(),
        }
    }

    /// Whether there are several channels (and so per-channel columns).
    pub fn several(&self) -> bool {
        self.sensors.len() > 1
    }

    /// Number of channels whose voltages the samples carry in `channel_voltages` (0 for
    /// one channel).
    pub(crate) fn voltage_count(&self) -> usize {
        if self.several() {
            self.sensors.len()
        } else {
            0
        }
    }

    /// Total number of sensors (series of `sensor_voltages`).
    pub(crate) fn sensor_count(&self) -> usize {
        self.sensors.iter().sum()
    }

    /// The channel (from 1) of each sensor series with several channels; empty for one.
    pub fn sensor_channels(&self) -> Vec<usize> {
        if !self.several() {
            return Vec::new();
        }
        self.sensors
            .iter()
            .enumerate()
            .flat_map(|(j, n)| std::iter::repeat_n(j + 1, *n))
            .collect()
    }

    /// An empty history of this layout.
    pub(crate) fn empty_history(&self) -> TimeHistory {
        let sensors = self.sensor_count();
        TimeHistory {
            sensor_voltages: vec![Vec::new(); sensors],
            sensor_currents: vec![Vec::new(); sensors],
            channel_voltages: vec![Vec::new(); self.voltage_count()],
            sensor_channels: self.sensor_channels(),
            ..TimeHistory::default()
        }
    }
}

/// Receives the samples of a history as they are computed, so that a long history can be
/// streamed to a file in constant memory ([`TimeHistory`] keeps them all in memory).
pub trait HistorySink {
    /// Takes one sample (in time order).
    fn record(&mut self, sample: &HistorySample) -> Result<()>;

    /// Whether the samples go to a file (checked against the output limit) rather than
    /// memory (checked against the memory limit).
    fn to_file(&self) -> bool {
        false
    }
}

impl TimeHistory {
    /// Whether no sample was recorded.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
}

impl HistorySink for TimeHistory {
    fn record(&mut self, sample: &HistorySample) -> Result<()> {
        self.time.push(sample.time);
        self.tip_deflection.push(sample.tip_deflection);
        self.tip_rotation.push(sample.tip_rotation);
        self.voltage.push(sample.voltage);
        self.energy.push(sample.energy);
        self.energy_rate.push(sample.energy_rate);
        self.sensor_voltages
            .resize(sample.sensor_voltages.len(), Vec::new());
        self.sensor_currents
            .resize(sample.sensor_currents.len(), Vec::new());
        for (series, v) in self.sensor_voltages.iter_mut().zip(sample.sensor_voltages) {
            series.push(*v);
        }
        for (series, i) in self.sensor_currents.iter_mut().zip(sample.sensor_currents) {
            series.push(*i);
        }
        self.channel_voltages
            .resize(sample.channel_voltages.len(), Vec::new());
        for (series, v) in self
            .channel_voltages
            .iter_mut()
            .zip(sample.channel_voltages)
        {
            series.push(*v);
        }
        Ok(())
    }
}

/// Values per history row: time, W, φ, V, F, dF/dt, two per sensor (of every channel)
/// and, with several channels, one voltage per channel.
fn history_values(model: &Model) -> usize {
    let layout = HistoryChannels::of(model);
    6 + 2 * layout.sensor_count() + layout.voltage_count()
}

/// The quantity that sets the length of a history, for messages.
fn history_keys(options: &ResponseOptions) -> crate::Quantity {
    match (options.end_time, options.output_step) {
        (Some(_), _) => crate::Quantity::EndTime,
        (None, Some(_)) => crate::Quantity::OutputStep,
        (None, None) => crate::Quantity::Simulation,
    }
}

/// Refuses a history of `rows` rows that exceeds the limits (before any is computed).
pub(super) fn check_history(
    model: &Model,
    options: &ResponseOptions,
    sink: &dyn HistorySink,
    rows: f64,
) -> Result<()> {
    options.limits.check_history(
        rows,
        history_values(model),
        sink.to_file(),
        history_keys(options),
    )
}

pub(super) fn empty_history(model: &Model) -> TimeHistory {
    HistoryChannels::of(model).empty_history()
}
