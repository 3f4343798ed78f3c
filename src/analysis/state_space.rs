//! The beam as a linear state-space model, for control toolboxes:
//! `x′ = A x + B u`, `y = C x + D u`.
//!
//! **Modal coordinates** (the default; the coordinates the solvers use,
//! [`crate::analysis::closed_loop`]): with the plant modes kept by the case
//! (`Δ = Φ q`, `ΦᵀMΦ = I`, [`crate::analysis::plant_modes`]) the state is
//!
//! ```text
//! x = [Ω q; q′; a]      (a: the amplifier's states, when the loop has one)
//! q″ + 2ζΩ q′ + Ω² q = J1 b V_a + c P,     b = Φᵀ D,  c = Φᵀ c_W
//! ```
//!
//! so that `½‖(Ω q, q′)‖²` is the mechanical energy `F` (eq. 17). `V_a` is the voltage at
//! the actuator: the input `V` itself for the paper's ideal amplifier, else the output of
//! the low-pass `V_a′ = ω_c (V − V_a)` (first order) or
//! `V_a = a₁, a₁′ = ω_c a₂, a₂′ = ω_c (V − a₁) − √2 ω_c a₂` (Butterworth).
//!
//! **Inputs**: `voltage` (V, the commanded actuator voltage; in the closed loop it adds to
//! the controller's `−G y`) and `tip_load` (N, the force `P` at `x = L` in `+z`).
//!
//! **Outputs**: `tip_deflection` `W(L)` (m), `tip_rotation` `φ(L)` (rad), each sensor's
//! `sensorK_charge` (C, eq. 14) and `sensorK_voltage` `q/C_s` (V, eq. 15), the
//! `feedback_rate` `y = J1 (r·Δ′)` of the law (`J1 φ̇(L)` for eq. 21b, `−J1 Ẇ′(L)` for
//! eq. 21a; absent without a law), so that the law is `V = −G y`, and `voltage`, the
//! voltage at the actuator (V).
//!
//! **Closed loop**: `V = −G y + v`, `v` the `voltage` input: `A_cl = A − G B_V C_y`.
//!
//! **Several channels** (patches, [`crate::model::Channel`], along `x`): one commanded
//! voltage per channel, `voltage_1 … voltage_m` (numbered from `x = 0`, as
//! `static --voltage 1=…`; [`StateSpace::channels`] names them), then `tip_load`;
//! `q″ + 2ζΩ q′ + Ω² q = Σ_j J1_j b_j V_j + c P` with `b_j = Φᵀ D_j`. Every per-channel
//! output carries its channel's number: `sensorK_charge_j`, `sensorK_voltage_j` (the
//! sensors of channel j's laminate, over its patch), `feedback_rate_j`
//! `y_j = J1_j (r_j·Δ′)` (`r_j` the patch's rotation difference for eq. 21b, minus its
//! slope difference for 21a, [`ControlLaw::channel_feedback_row`]) and `voltage_j`; the
//! closed loop is decentralised, `V_j = −G_j y_j + v_j` with `G_j = G ·`
//! [`PlantModes::gain_ratio`]`(j)` ([`StateSpace::channel_gains`]):
//! `A_cl = A − Σ_j G_j B_{V_j} C_{y_j}`, the loop `simulate` and `stability` solve. An
//! amplifier filter is one filter per channel (states `amplifier_voltage_j`, …); the
//! closed loop's calibration refuses it (key `control.bandwidth`), a fixed gain does not.
//! A beam of one channel keeps the names above (`voltage`, `feedback_rate`, …).
//!
//! **Physical coordinates**: `x = [Δ; Δ′; a]` (the nodal `W, φ` of nodes 1…n, then their
//! rates), by the exact change of variables `Δ = Φ Ω⁻¹ z₁`, `Δ′ = Φ z₂`; it needs every mode
//! (no truncation). Its `A` has the blocks
//! `[0, I; −M⁻¹K, −M⁻¹(C + Σ_j G_j J1_j² D_j r_jᵀ)]`.
//!
//! `x0` is the paper's initial state (the static tip-load shape with `W(L,0)` the case's
//! ratio of `L`, at rest) in the same coordinates.

use faer::Mat;
use serde::Serialize;

use crate::analysis::plant_modes::PlantModes;
use crate::control::{AddedStates, ControlLaw, Feedback};
use crate::error::{Error, Quantity, Result};
use crate::model::Model;

/// Open or closed loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LoopKind {
    /// The plant (and amplifier) alone, from the commanded voltage and tip load.
    Open,
    /// With the case's law at the case's gain.
    Closed,
}

impl std::str::FromStr for LoopKind {
    type Err = Error;
    fn from_str(text: &str) -> Result<Self> {
        one_of(
            text,
            [("open", LoopKind::Open), ("closed", LoopKind::Closed)],
            Quantity::LoopKind,
        )
    }
}

/// The value named `text` among two `(name, value)` choices, or an error about `quantity`
/// naming both.
fn one_of<T: Copy>(text: &str, choices: [(&str, T); 2], quantity: Quantity) -> Result<T> {
    match choices.iter().find(|(name, _)| *name == text) {
        Some((_, value)) => Ok(*value),
        None => Err(Error::invalid(
            quantity,
            format!(
                "must be \"{}\" or \"{}\" (got {text:?})",
                choices[0].0, choices[1].0
            ),
        )),
    }
}

/// Which state coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Coordinates {
    /// `[Ω q; q′]` of the mass-normalised plant modes (the solvers' coordinates).
    Modal,
    /// `[Δ; Δ′]`, the nodal deflections and rotations and their rates.
    Physical,
}

impl std::str::FromStr for Coordinates {
    type Err = Error;
    fn from_str(text: &str) -> Result<Self> {
        one_of(
            text,
            [
                ("modal", Coordinates::Modal),
                ("physical", Coordinates::Physical),
            ],
            Quantity::Coordinates,
        )
    }
}

/// A linear state-space model with named signals (matrices row-major: `a[i][j]`).
#[derive(Debug, Clone, Serialize)]
pub struct StateSpace {
    /// Open or closed loop.
    pub kind: LoopKind,
    /// The state coordinates.
    pub coordinates: Coordinates,
    /// The law (of the closed loop, and of the `feedback_rate` output).
    pub law: ControlLaw,
    /// The gain `G` of the closed loop (`None` for the open loop).
    pub gain: Option<f64>,
    /// `A` (states × states, 1/s).
    #[serde(rename = "A")]
    pub a: Vec<Vec<f64>>,
    /// `B` (states × inputs).
    #[serde(rename = "B")]
    pub b: Vec<Vec<f64>>,
    /// `C` (outputs × states).
    #[serde(rename = "C")]
    pub c: Vec<Vec<f64>>,
    /// `D` (outputs × inputs).
    #[serde(rename = "D")]
    pub d: Vec<Vec<f64>>,
    /// The paper's initial state in these coordinates.
    pub x0: Vec<f64>,
    /// State names.
    pub states: Vec<String>,
    /// Input names: `voltage`, `tip_load` (several channels: `voltage_1 … voltage_m`,
    /// `tip_load`).
    pub inputs: Vec<String>,
    /// Output names (see the module documentation).
    pub outputs: Vec<String>,
    /// The channels' names along `x` (patch names, [`crate::model::Channel::name`]) when
    /// there are several: `voltage_j` is the voltage of `channels[j − 1]` (empty, and
    /// absent from the JSON, for one channel).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub channels: Vec<String>,
    /// The closed loop's gain `G_j` of every channel when there are several (`G` times
    /// the channel's ratio of `control.gain = [G1, G2, …]`; empty, and absent from the
    /// JSON, for the open loop and for one channel, whose gain is `gain`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub channel_gains: Vec<f64>,
}

impl StateSpace {
    /// The index of the output called `name`.
    pub fn output(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|o| o == name)
    }

    /// The index of the input called `name`.
    pub fn input(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|o| o == name)
    }
}

/// One actuator channel as the export sees it: `J1_j`, `b_j = Φᵀ D_j`, `s_j = Φᵀ r_j`
/// (`None` without a law), its sensors' `Φᵀ c_q` and capacitances, `G_j / G`.
struct ExportChannel<'a> {
    j1: f64,
    actuator: &'a [f64],
    feedback: Option<Vec<f64>>,
    sensor_charges: &'a [Vec<f64>],
    capacitances: &'a [f64],
    gain_ratio: f64,
}

/// The channels of `plant` under `law`, along `x` (a model without a channel carries one
/// silent channel: zeros, [`PlantModes::channels`]).
fn export_channels(plant: &PlantModes, law: ControlLaw) -> Vec<ExportChannel<'_>> {
    plant
        .channels
        .iter()
        .enumerate()
        .map(|(j, modes)| ExportChannel {
            j1: modes.actuation_coefficient,
            actuator: &modes.actuator,
            feedback: (law != ControlLaw::None).then(|| modes.feedback(law)),
            sensor_charges: &modes.sensor_charges,
            capacitances: &modes.sensor_capacitances,
            gain_ratio: plant.gain_ratio(j),
        })
        .collect()
}

/// Builds the state-space model of `plant` (of `model`) under `law`: the open loop for
/// `gain = None`, else the closed loop at `gain` (channel `j` at `G_j = G ·`
/// [`PlantModes::gain_ratio`]`(j)`); `ratio` is `W(L,0)/L` of `x0`.
///
/// A beam of `m > 1` channels has the inputs `voltage_1 … voltage_m` (numbered from
/// `x = 0`, as `static --voltage 1=…`), then `tip_load`, and every per-channel output
/// carries its channel's number: `sensorK_charge_j`, `sensorK_voltage_j`,
/// `feedback_rate_j`, `voltage_j`. A beam of one channel keeps the names `voltage`,
/// `sensorK_charge`, `feedback_rate`, ….
pub fn build(
    model: &Model,
    plant: &PlantModes,
    law: ControlLaw,
    gain: Option<f64>,
    ratio: f64,
    coordinates: Coordinates,
) -> Result<StateSpace> {
    crate::analysis::response::require_free_reference(model)?;
    if let Some(g) = gain {
        if !(g.is_finite() && g >= 0.0) {
            return Err(Error::invalid(
                Quantity::Gain,
                format!("must be a finite number ≥ 0 (got {g})"),
            ));
        }
    }
    let channels = export_channels(plant, law);
    let m = channels.len();
    let several = m > 1;
    // The suffix of channel j's signals: none for one channel (the names before channels).
    let suffix = |j: usize| {
        if several {
            format!("_{}", j + 1)
        } else {
            String::new()
        }
    };
    let n = plant.len();
    // One amplifier per channel (the same filter on every channel's voltage).
    let feedback = Feedback::new(law, plant.amplifier.as_ref());
    let states = feedback.added_states.as_ref();
    let order = feedback.states_per_channel();
    let amp_states = m * order;
    let size = 2 * n + amp_states;
    let (mut a, b, applied) = input_matrices(plant, &channels, size, states);
    let OutputRows {
        names: outputs,
        rows: mut c_rows,
        feedback,
        voltage_outputs,
        d,
    } = output_rows(plant, &channels, size, applied, order, &suffix);
    let channel_gains = close_loop(
        &channels,
        gain,
        several,
        (&mut a, &b, order),
        &feedback,
        (&mut c_rows, &voltage_outputs),
    );
    let mut x0 = plant.initial_state(ratio, model.length);
    x0.resize(size, 0.0);
    let states = state_names(n, m, order, &suffix);
    let c = Mat::<f64>::from_fn(c_rows.len(), size, |i, j| c_rows[i][j]);
    let (a, b, c, x0, states) = match coordinates {
        Coordinates::Modal => (a, b, c, x0, states),
        Coordinates::Physical => {
            let (a, b, c, x0) = to_physical(model, plant, a, b, c, &x0, amp_states)?;
            // The free DOFs in their order: node i's `W{i}`, `phi{i}` (nodes from 0 at x = 0;
            // for the paper's cantilever node 0 is the clamp and the names start at 1).
            let dofs: Vec<String> = model
                .node_dofs
                .iter()
                .enumerate()
                .flat_map(|(i, [w, p])| [w.map(|_| format!("W{i}")), p.map(|_| format!("phi{i}"))])
                .flatten()
                .collect();
            let mut names = dofs.clone();
            names.extend(dofs.iter().map(|d| format!("{d}_rate")));
            names.extend(states[2 * n..].iter().cloned());
            (a, b, c, x0, names)
        }
    };
    let rows = |m: &Mat<f64>| -> Vec<Vec<f64>> {
        (0..m.nrows())
            .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
            .collect()
    };
    let system = StateSpace {
        kind: if gain.is_some() {
            LoopKind::Closed
        } else {
            LoopKind::Open
        },
        coordinates,
        law,
        gain,
        a: rows(&a),
        b: rows(&b),
        c: rows(&c),
        d,
        x0,
        states,
        inputs: (0..m)
            .map(|j| format!("voltage{}", suffix(j)))
            .chain(["tip_load".to_string()])
            .collect(),
        outputs,
        channels: if several {
            model.channels.iter().map(|c| c.name.clone()).collect()
        } else {
            Vec::new()
        },
        channel_gains,
    };
    let finite = |m: &Vec<Vec<f64>>| m.iter().flatten().all(|v| v.is_finite());
    if !(finite(&system.a)
        && finite(&system.b)
        && finite(&system.c)
        && system.x0.iter().all(|v| v.is_finite()))
    {
        return Err(Error::Numerical {
            stage: "state-space model",
            detail: "a matrix entry is not finite".into(),
        });
    }
    Ok(system)
}

/// The plant's `A` (with every channel's filter states) and the inputs `B` (a voltage per
/// channel, then the tip load), and each channel's row of its applied voltage behind a
/// filter.
fn input_matrices(
    plant: &PlantModes,
    channels: &[ExportChannel],
    size: usize,
    states: Option<&AddedStates>,
) -> (Mat<f64>, Mat<f64>, Vec<Vec<f64>>) {
    let n = plant.len();
    let m = channels.len();
    let tip_load_input = m;
    let mut a =
        crate::analysis::closed_loop::plant_state_block(size, &plant.omegas, &plant.damping_ratios);
    let mut b = Mat::<f64>::zeros(size, m + 1);
    for k in 0..n {
        b[(n + k, tip_load_input)] = plant.tip_deflection[k];
    }
    // Each channel's row of the voltage at its actuator, and where its commanded voltage
    // enters.
    let mut applied = vec![vec![0.0; size]; m];
    for (j, channel) in channels.iter().enumerate() {
        let Some(states) = states else {
            for k in 0..n {
                b[(n + k, j)] = channel.j1 * channel.actuator[k];
            }
            continue;
        };
        // The added states in volts: the first is the applied voltage, the last is driven
        // by the commanded one (`H(0) = 1`).
        let order = states.order;
        let first = 2 * n + j * order;
        for k in 0..n {
            a[(n + k, first)] = channel.j1 * channel.actuator[k];
        }
        applied[j][first] = 1.0;
        for r in 0..order {
            for s in 0..order {
                a[(first + r, first + s)] = states.entry(r, s);
            }
        }
        b[(first + order - 1, j)] = states.scale;
    }

    (a, b, applied)
}

/// The output rows `C` and `D`, their names, each channel's feedback row and the index of
/// its voltage output.
struct OutputRows {
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
    feedback: Vec<Option<Vec<f64>>>,
    voltage_outputs: Vec<usize>,
    d: Vec<Vec<f64>>,
}

fn output_rows(
    plant: &PlantModes,
    channels: &[ExportChannel],
    size: usize,
    mut applied: Vec<Vec<f64>>,
    order: usize,
    suffix: &dyn Fn(usize) -> String,
) -> OutputRows {
    let n = plant.len();
    let m = channels.len();
    let displacement_row = |projection: &[f64]| {
        let mut row = vec![0.0; size];
        for k in 0..n {
            row[k] = projection[k] / plant.omegas[k];
        }
        row
    };
    let mut outputs: Vec<String> = vec!["tip_deflection".into(), "tip_rotation".into()];
    let mut c_rows = vec![
        displacement_row(&plant.tip_deflection),
        displacement_row(&plant.tip_rotation),
    ];
    for (j, channel) in channels.iter().enumerate() {
        for (k, charge) in channel.sensor_charges.iter().enumerate() {
            let row = displacement_row(charge);
            let capacitance = channel.capacitances[k];
            outputs.push(format!("sensor{}_charge{}", k + 1, suffix(j)));
            outputs.push(format!("sensor{}_voltage{}", k + 1, suffix(j)));
            let voltage: Vec<f64> = row.iter().map(|c| c / capacitance).collect();
            c_rows.push(row);
            c_rows.push(voltage);
        }
    }
    let feedback: Vec<Option<Vec<f64>>> = channels
        .iter()
        .enumerate()
        .map(|(j, channel)| {
            channel.feedback.as_ref().map(|s| {
                let mut row = vec![0.0; size];
                for k in 0..n {
                    row[n + k] = channel.j1 * s[k];
                }
                outputs.push(format!("feedback_rate{}", suffix(j)));
                c_rows.push(row.clone());
                row
            })
        })
        .collect();
    let voltage_outputs: Vec<usize> = (0..m)
        .map(|j| {
            outputs.push(format!("voltage{}", suffix(j)));
            c_rows.push(std::mem::take(&mut applied[j]));
            c_rows.len() - 1
        })
        .collect();
    let mut d = vec![vec![0.0; m + 1]; c_rows.len()];
    if order == 0 {
        for (j, row) in voltage_outputs.iter().enumerate() {
            d[*row][j] = 1.0;
        }
    }

    OutputRows {
        names: outputs,
        rows: c_rows,
        feedback,
        voltage_outputs,
        d,
    }
}

/// Closes the loop `V_j = −G_j y_j + v_j` on every channel (`gain = None`: the open loop):
/// `A ← A − G_j B_j y_j`, and without a filter the voltage output `C_V ← C_V − G_j y_j`.
/// Returns the channel gains of a loop of several channels (empty for one).
fn close_loop(
    channels: &[ExportChannel],
    gain: Option<f64>,
    several: bool,
    (a, b, order): (&mut Mat<f64>, &Mat<f64>, usize),
    feedback: &[Option<Vec<f64>>],
    (c_rows, voltage_outputs): (&mut [Vec<f64>], &[usize]),
) -> Vec<f64> {
    let size = a.nrows();
    let mut channel_gains = Vec::new();
    if let Some(g) = gain {
        for (j, channel) in channels.iter().enumerate() {
            let g_j = g * channel.gain_ratio;
            if several {
                channel_gains.push(g_j);
            }
            let Some(y) = &feedback[j] else { continue };
            for i in 0..size {
                let bi = b[(i, j)];
                if bi != 0.0 {
                    for l in 0..size {
                        a[(i, l)] -= g_j * bi * y[l];
                    }
                }
            }
            if order == 0 {
                for l in 0..size {
                    c_rows[voltage_outputs[j]][l] -= g_j * y[l];
                }
            }
        }
    }

    channel_gains
}

/// The modal states' names, then the filters' (`amplifier_voltage_j`, `amplifier_rate_j`).
fn state_names(n: usize, m: usize, order: usize, suffix: &dyn Fn(usize) -> String) -> Vec<String> {
    let mut states: Vec<String> = (1..=n)
        .map(|k| format!("mode{k}_displacement"))
        .chain((1..=n).map(|k| format!("mode{k}_velocity")))
        .collect();
    for j in 0..m {
        if order >= 1 {
            states.push(format!("amplifier_voltage{}", suffix(j)));
        }
        if order >= 2 {
            states.push(format!("amplifier_rate{}", suffix(j)));
        }
    }
    states
}

/// The physical-coordinate model `T A T⁻¹, T B, C T⁻¹, T x0` with
/// `T = diag(Φ Ω⁻¹, Φ, I)`, `T⁻¹ = diag(Ω ΦᵀM, ΦᵀM, I)`.
#[allow(clippy::type_complexity)]
fn to_physical(
    model: &Model,
    plant: &PlantModes,
    a: Mat<f64>,
    b: Mat<f64>,
    c: Mat<f64>,
    x0: &[f64],
    amp_states: usize,
) -> Result<(Mat<f64>, Mat<f64>, Mat<f64>, Vec<f64>)> {
    let dofs = model.dofs();
    let n = plant.len();
    let shapes = match &plant.shapes {
        Some(shapes) if n == dofs => shapes,
        _ => {
            return Err(Error::invalid(
                Quantity::Coordinates,
                format!(
                    "physical coordinates need every plant mode, and the case keeps {n} of \
                     {dofs} (beam.max_frequency or beam.modes): export in modal coordinates"
                ),
            ))
        }
    };
    let size = 2 * n + amp_states;
    let phys = 2 * dofs + amp_states;
    let mass_shapes = &model.mass * shapes; // M Φ
    let mut t = Mat::<f64>::zeros(phys, size);
    let mut t_inv = Mat::<f64>::zeros(size, phys);
    for i in 0..dofs {
        for k in 0..n {
            t[(i, k)] = shapes[(i, k)] / plant.omegas[k];
            t[(dofs + i, n + k)] = shapes[(i, k)];
            t_inv[(k, i)] = plant.omegas[k] * mass_shapes[(i, k)];
            t_inv[(n + k, dofs + i)] = mass_shapes[(i, k)];
        }
    }
    for j in 0..amp_states {
        t[(2 * dofs + j, 2 * n + j)] = 1.0;
        t_inv[(2 * n + j, 2 * dofs + j)] = 1.0;
    }
    let a = &t * &a * &t_inv;
    let b = &t * &b;
    let c = &c * &t_inv;
    let x0 = (0..phys)
        .map(|i| (0..size).map(|j| t[(i, j)] * x0[j]).sum())
        .collect();
    Ok((a, b, c, x0))
}
