//! The plant modes a closed loop needs: every natural frequency and the projections of
//! every mass-normalised mode onto the model's few fixed rows.
//!
//! The closed loop ([`crate::analysis::closed_loop`]: rank one for one channel, rank m for
//! several) and its outputs only ever use `Φᵀ r` for the actuator vectors `D_j`, the
//! feedback rows and the output rows, and the initial state's modal coordinates (N = the
//! number of free DOFs, `2n` for the paper's cantilever). These are computed once per model and shared
//! by every gain tried:
//!
//! - the structured route ([`PlantModes::new`]) keeps only those projections, O(N) numbers
//!   per row, never an `N × N` matrix of mode shapes;
//! - the dense route ([`PlantModes::with_shapes`]) also keeps all mode shapes `Φ`: the
//!   check of the structured route, and what a physical state needs.
//!
//! [`PlantModes::with_dynamics`] applies the loop's regularisations
//! ([`crate::dynamics`]): it drops the modes beyond a truncation (the initial state below
//! is then the truncated model's own static shape, scaled to the same tip deflection) and
//! attaches the modal damping ratios and the amplifier.
//!
//! The initial state is the static deflection under a tip load (paper, Numerical
//! simulation): `Δ₀ = K⁻¹ f`, `f` the unit load on the tip deflection (whose load vector is
//! the tip-deflection row `c_W`), so that its modal coordinates are
//! `q₀ = Φᵀ M K⁻¹ f = Ω⁻² Φᵀ c_W` (from `K Φ = M Φ Ω²`, `Φᵀ M Φ = I`), scaled to
//! `W(L, 0) = ratio · L`.

use faer::Mat;

use crate::analysis::modal::modal;
use crate::analysis::modal_projections::modal_projections;
use crate::analysis::options::Route;
use crate::control::ControlLaw;
use crate::dynamics::{Amplifier, LoopDynamics, Truncation};
use crate::error::{Error, Result};
use crate::model::{Channel, Model};

/// The modal projections of one actuator channel's rows.
#[derive(Debug, Clone)]
pub struct ChannelModes {
    /// `J1_j` of the channel (N·m/V).
    pub actuation_coefficient: f64,
    /// `b_j = Φᵀ D_j` (N).
    pub actuator: Vec<f64>,
    /// `Φᵀ` of its rotation-difference row (N).
    pub rotation: Vec<f64>,
    /// `Φᵀ` of its slope-difference row (N).
    pub slope: Vec<f64>,
    /// `Φᵀ c_q` of each of its sensors' charge rows ([`crate::model::Channel::sensor_charge_rows`]),
    /// for the histories of every channel's sensors and the state-space export's outputs.
    pub sensor_charges: Vec<Vec<f64>>,
    /// Each of its sensors' capacitance `C_s` (F), [`crate::model::Channel::sensor_capacitances`]
    /// (sensor voltage = charge / `C_s`).
    pub sensor_capacitances: Vec<f64>,
}

impl ChannelModes {
    /// The modal feedback row `s_j` of `law` on this channel (zeros without control).
    pub fn feedback(&self, law: ControlLaw) -> Vec<f64> {
        modal_feedback(law, &self.rotation, &self.slope)
    }

    fn truncate(&mut self, kept: usize) {
        for v in [&mut self.actuator, &mut self.rotation, &mut self.slope] {
            v.truncate(kept);
        }
        for v in &mut self.sensor_charges {
            v.truncate(kept);
        }
    }
}

/// All plant modes of a model, mass-normalised (`ΦᵀMΦ = I`), as projections.
#[derive(Debug, Clone)]
pub struct PlantModes {
    /// Natural frequencies `Ω` (rad/s), ascending (N = n_dofs).
    pub omegas: Vec<f64>,
    /// `Φᵀ c_W`, the tip-deflection row (N).
    pub tip_deflection: Vec<f64>,
    /// `Φᵀ` of the reference point's deflection row ([`Model::reference_deflection_row`]):
    /// the tip deflection's unless `initial.position` moves it (N).
    pub reference_deflection: Vec<f64>,
    /// `Φᵀ c_φ`, the tip-rotation row (N).
    pub tip_rotation: Vec<f64>,
    /// `Φᵀ c_W′`, the tip-slope row (N).
    pub tip_slope: Vec<f64>,
    /// Every actuator channel's projections, m ≥ 1, in the model's channel order (the
    /// paper's beam: one, whose rotation and slope differences are the tip's). A model
    /// without a channel has one silent placeholder: `b = 0`, no sensor, the tip's rows
    /// as its feedback rows and the reference section's `J1`.
    pub channels: Vec<ChannelModes>,
    /// `G_j / G` of every channel when there are several (`G` the loop's gain; empty: all
    /// channels at `G`), set by [`PlantModes::with_gain_ratios`].
    pub gain_ratios: Vec<f64>,
    /// All mode shapes `Φ` (n_dofs × N), dense route only.
    pub shapes: Option<Mat<f64>>,
    /// Structural damping ratio `ζₖ` of each mode (N; zeros for the paper's undamped
    /// beam), set by [`PlantModes::with_dynamics`].
    pub damping_ratios: Vec<f64>,
    /// The amplifier's low-pass between the commanded and the applied voltage (`None`:
    /// instantaneous), set by [`PlantModes::with_dynamics`]: the loop's feedback path takes
    /// it as the states it adds to each channel ([`crate::control::Feedback`]).
    pub amplifier: Option<Amplifier>,
}

impl PlantModes {
    /// The structured route: frequencies and projections only, by banded inverse
    /// iteration ([`crate::analysis::modal_projections`], O(n² b), O(n) memory per row).
    pub fn new(model: &Model) -> Result<Self> {
        closed_loop_model(model)?;
        let channels = loop_channels(model);
        let first = &channels[0];
        let (rotation, slope) = feedback_rows(model, first);
        // The rows in the order they have always been projected in: the first channel's
        // actuator, the tip rows, its sensors, its feedback rows where they differ from the
        // tip's, every other channel's rows, then their sensors.
        let mut rows: Vec<&[f64]> = vec![
            &first.actuator,
            &model.tip_deflection_row,
            &model.tip_rotation_row,
            &model.tip_slope_row,
        ];
        rows.extend(first.sensor_charge_rows.iter().map(|r| r.as_slice()));
        rows.extend(rotation.iter().chain(&slope).map(|r| r.as_slice()));
        for c in channels.iter().skip(1) {
            rows.extend([&c.actuator[..], &c.rotation_row[..], &c.slope_row[..]]);
        }
        for c in channels.iter().skip(1) {
            rows.extend(c.sensor_charge_rows.iter().map(|r| r.as_slice()));
        }
        let moved = model.reference_deflection_row != model.tip_deflection_row;
        if moved {
            rows.push(&model.reference_deflection_row);
        }
        let found = modal_projections(model, &rows)?;
        let mut projections = found.projections.into_iter();
        let mut next = || projections.next().expect("one projection per row");
        let (actuator, tip_deflection, tip_rotation, tip_slope) = (next(), next(), next(), next());
        let sensor_charges = first.sensor_charge_rows.iter().map(|_| next()).collect();
        let mut modes = vec![ChannelModes {
            actuation_coefficient: first.actuation_coefficient,
            actuator,
            rotation: rotation.map_or_else(|| tip_rotation.clone(), |_| next()),
            slope: slope.map_or_else(|| tip_slope.clone(), |_| next()),
            sensor_charges,
            sensor_capacitances: first.sensor_capacitances.clone(),
        }];
        for c in channels.iter().skip(1) {
            modes.push(ChannelModes {
                actuation_coefficient: c.actuation_coefficient,
                actuator: next(),
                rotation: next(),
                slope: next(),
                sensor_charges: Vec::new(),
                sensor_capacitances: c.sensor_capacitances.clone(),
            });
        }
        for (m, c) in modes.iter_mut().zip(channels.iter()).skip(1) {
            m.sensor_charges = c.sensor_charge_rows.iter().map(|_| next()).collect();
        }
        let reference_deflection = if moved {
            next()
        } else {
            tip_deflection.clone()
        };
        Ok(PlantModes {
            reference_deflection,
            channels: modes,
            gain_ratios: gain_ratios(model),
            omegas: found.angular_frequencies,
            tip_deflection,
            tip_rotation,
            tip_slope,
            shapes: None,
            damping_ratios: vec![0.0; model.dofs()],
            amplifier: None,
        })
    }

    /// The dense route: all mode shapes kept (O(N³) time, O(N²) memory).
    pub fn with_shapes(model: &Model) -> Result<Self> {
        closed_loop_model(model)?;
        let dofs = model.dofs();
        let plant = modal(model, dofs)?;
        let shapes = Mat::<f64>::from_fn(dofs, dofs, |i, k| plant.mode_shapes[k][i]);
        let project = |row: &[f64]| project(&shapes, row);
        let tip_rotation = project(&model.tip_rotation_row);
        let tip_slope = project(&model.tip_slope_row);
        let channels = loop_channels(model);
        let (rotation, slope) = feedback_rows(model, &channels[0]);
        let modes = channels
            .iter()
            .enumerate()
            .map(|(j, c)| {
                let own =
                    |row: &Option<Vec<f64>>, tip: &Vec<f64>, channel_row: &[f64]| match (j, row) {
                        (0, None) => tip.clone(),
                        (0, Some(r)) => project(r),
                        _ => project(channel_row),
                    };
                ChannelModes {
                    actuation_coefficient: c.actuation_coefficient,
                    actuator: project(&c.actuator),
                    rotation: own(&rotation, &tip_rotation, &c.rotation_row),
                    slope: own(&slope, &tip_slope, &c.slope_row),
                    sensor_charges: c.sensor_charge_rows.iter().map(|r| project(r)).collect(),
                    sensor_capacitances: c.sensor_capacitances.clone(),
                }
            })
            .collect();
        Ok(PlantModes {
            omegas: plant.angular_frequencies,
            tip_deflection: project(&model.tip_deflection_row),
            reference_deflection: project(&model.reference_deflection_row),
            tip_rotation,
            tip_slope,
            channels: modes,
            gain_ratios: gain_ratios(model),
            shapes: Some(shapes),
            damping_ratios: vec![0.0; dofs],
            amplifier: None,
        })
    }

    /// The plant modes a closed-loop route needs: projections only for
    /// [`Route::Structured`], all shapes for [`Route::Dense`].
    /// A model of several channels always takes the dense route (the structured one is
    /// rank one).
    pub fn for_route(model: &Model, route: Route) -> Result<Self> {
        match Route::for_channels(route, model.channels.len()) {
            Route::Structured => Self::new(model),
            Route::Dense => Self::with_shapes(model),
        }
    }

    /// The plant with the loop's regularisations ([`LoopDynamics`]): the modes beyond the
    /// truncation dropped (with their projections and shapes), every kept mode's damping
    /// ratio, the amplifier. Errors when no mode is kept.
    pub fn with_dynamics(mut self, dynamics: &LoopDynamics) -> Result<Self> {
        dynamics.validate()?;
        let kept = dynamics.truncation.kept(&self.omegas);
        if kept == 0 {
            let key = match dynamics.truncation {
                Truncation::Modes(_) => crate::Quantity::ModeCount,
                _ => crate::Quantity::MaxFrequency,
            };
            return Err(Error::invalid(
                key,
                format!(
                    "keeps no plant mode (the lowest is at {:.4} Hz)",
                    self.omegas.first().copied().unwrap_or(0.0) / (2.0 * std::f64::consts::PI)
                ),
            ));
        }
        if kept < self.omegas.len() {
            for v in [
                &mut self.omegas,
                &mut self.tip_deflection,
                &mut self.reference_deflection,
                &mut self.tip_rotation,
                &mut self.tip_slope,
            ] {
                v.truncate(kept);
            }
            for c in &mut self.channels {
                c.truncate(kept);
            }
            if let Some(shapes) = &self.shapes {
                let dofs = shapes.nrows();
                self.shapes = Some(Mat::<f64>::from_fn(dofs, kept, |i, k| shapes[(i, k)]));
            }
        }
        self.damping_ratios = self
            .omegas
            .iter()
            .map(|w| dynamics.damping.ratio(*w))
            .collect();
        self.amplifier = dynamics.amplifier;
        Ok(self)
    }

    /// These modes with channel `j` at `G_j = ratios[j] · G` (one ratio per channel, each
    /// finite and ≥ 0). Key `control.gain`.
    pub fn with_gain_ratios(mut self, ratios: &[f64]) -> Result<Self> {
        let channels = self.channels.len();
        if ratios.len() != channels {
            return Err(Error::invalid(
                crate::Quantity::Gain,
                format!("gives {} gains for {channels} channels", ratios.len()),
            ));
        }
        if ratios.iter().any(|r| !(r.is_finite() && *r >= 0.0)) {
            return Err(Error::invalid(
                crate::Quantity::Gain,
                "every gain must be finite and ≥ 0",
            ));
        }
        self.gain_ratios = if ratios.iter().all(|r| *r == 1.0) {
            Vec::new()
        } else {
            ratios.to_vec()
        };
        Ok(self)
    }

    /// `G_j / G` of channel `j` (0: the first).
    pub fn gain_ratio(&self, j: usize) -> f64 {
        self.gain_ratios.get(j).copied().unwrap_or(1.0)
    }

    /// Number of modes `N`.
    pub fn len(&self) -> usize {
        self.omegas.len()
    }

    /// Whether there are no modes.
    pub fn is_empty(&self) -> bool {
        self.omegas.is_empty()
    }

    /// The paper's initial state in scaled modal coordinates, `z₀ = [Ω q₀; 0]`, with
    /// `W(L, 0) = ratio · length` (see the module documentation); at the reference point
    /// ([`Model::reference_position`]) instead of the tip when it was moved.
    pub fn initial_state(&self, ratio: f64, length: f64) -> Vec<f64> {
        let unit: Vec<f64> = self
            .reference_deflection
            .iter()
            .zip(&self.omegas)
            .map(|(c, w)| c / (w * w))
            .collect();
        let tip: f64 = unit
            .iter()
            .zip(&self.reference_deflection)
            .map(|(q, c)| q * c)
            .sum();
        let scale = ratio * length / tip;
        unit.iter()
            .zip(&self.omegas)
            .map(|(q, w)| w * q * scale)
            .chain(std::iter::repeat_n(0.0, self.len()))
            .collect()
    }

    /// `Φᵀ row` (dense route only).
    pub fn project(&self, row: &[f64]) -> Option<Vec<f64>> {
        self.shapes.as_ref().map(|shapes| project(shapes, row))
    }

    /// The scaled modal state `z = [Ω Φᵀ M Δ; Φᵀ M Δ′]` of a physical state (dense route
    /// only).
    pub fn modal_state(
        &self,
        model: &Model,
        displacement: &[f64],
        velocity: &[f64],
    ) -> Option<Vec<f64>> {
        let shapes = self.shapes.as_ref()?;
        let q = project(
            shapes,
            &crate::numeric::dense::matvec(model.mass.as_ref(), displacement),
        );
        let qd = project(
            shapes,
            &crate::numeric::dense::matvec(model.mass.as_ref(), velocity),
        );
        Some(
            q.iter()
                .zip(&self.omegas)
                .map(|(q, w)| w * q)
                .chain(qd)
                .collect(),
        )
    }

    /// Physical `(Δ, Δ′)` of a scaled modal state `z` (dense route only).
    pub fn physical_state(&self, z: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
        let shapes = self.shapes.as_ref()?;
        let n = self.len();
        let dofs = shapes.nrows();
        let mut displacement = vec![0.0; dofs];
        let mut velocity = vec![0.0; dofs];
        for k in 0..n {
            let q = z[k] / self.omegas[k];
            for i in 0..dofs {
                displacement[i] += shapes[(i, k)] * q;
                velocity[i] += shapes[(i, k)] * z[n + k];
            }
        }
        Some((displacement, velocity))
    }
}

/// The modal feedback row `s = Φᵀ r` of what `law` measures, from a channel's projected
/// rotation- and slope-difference rows (zeros when it measures nothing).
fn modal_feedback(law: ControlLaw, rotation: &[f64], slope: &[f64]) -> Vec<f64> {
    law.measured()
        .row(rotation, slope)
        .unwrap_or_else(|| vec![0.0; rotation.len()])
}

/// The channels' `G_j / G` when some differs from 1 (empty otherwise).
fn gain_ratios(model: &Model) -> Vec<f64> {
    if model.channels.iter().all(|c| c.gain_ratio == 1.0) {
        Vec::new()
    } else {
        model.channels.iter().map(|c| c.gain_ratio).collect()
    }
}

/// The model's channels, or for a model without one a silent placeholder (no actuator,
/// no sensor, the tip's rotation and slope rows, the reference section's `J1`).
fn loop_channels(model: &Model) -> std::borrow::Cow<'_, [Channel]> {
    if !model.channels.is_empty() {
        return std::borrow::Cow::Borrowed(&model.channels);
    }
    let dofs = model.dofs();
    std::borrow::Cow::Owned(vec![Channel {
        name: String::new(),
        start: 0.0,
        end: model.length,
        segments: Vec::new(),
        actuation_coefficient: model.section.actuation_coefficient,
        actuator: vec![0.0; dofs],
        rotation_row: model.tip_rotation_row.clone(),
        slope_row: model.tip_slope_row.clone(),
        sensor_charge_rows: Vec::new(),
        sensor_capacitances: Vec::new(),
        gain_ratio: 1.0,
    }])
}

/// The first channel's rotation- and slope-difference rows where they differ from the tip
/// rows (`None`: the tip row is the channel's, as for the paper's beam).
fn feedback_rows(model: &Model, channel: &Channel) -> (Option<Vec<f64>>, Option<Vec<f64>>) {
    let differs = |row: &Vec<f64>, tip: &Vec<f64>| (row != tip).then(|| row.clone());
    (
        differs(&channel.rotation_row, &model.tip_rotation_row),
        differs(&channel.slope_row, &model.tip_slope_row),
    )
}

/// Refuses a model the closed loop of this crate cannot take yet: a mechanism (its
/// rigid-body modes have no stiffness, the scaled state `Ω q` loses them).
pub(crate) fn closed_loop_model(model: &Model) -> Result<()> {
    let rigid = model.rigid_body_modes();
    if rigid > 0 {
        return Err(Error::invalid(
            crate::Quantity::Supports,
            format!(
                "the closed loop needs a beam held against rigid-body motion: supports left = \
                 {}, right = {} leave {rigid} rigid-body mode{} free (statics refuse it too; \
                 `modal` reports them as zero frequencies)",
                model.layout.left,
                model.layout.right,
                if rigid == 1 { "" } else { "s" }
            ),
        ));
    }
    Ok(())
}

/// `Φᵀ row` for mode shapes `Φ` (n_dofs × N), one entry per mode.
fn project(modes: &Mat<f64>, row: &[f64]) -> Vec<f64> {
    (0..modes.ncols())
        .map(|k| (0..modes.nrows()).map(|i| modes[(i, k)] * row[i]).sum())
        .collect()
}
