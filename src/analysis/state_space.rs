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
//! **Physical coordinates**: `x = [Δ; Δ′; a]` (the nodal `W, φ` of nodes 1…n, then their
//! rates), by the exact change of variables `Δ = Φ Ω⁻¹ z₁`, `Δ′ = Φ z₂`; it needs every mode
//! (no truncation). Its `A` has the blocks `[0, I; −M⁻¹K, −M⁻¹(C + G J1² D rᵀ)]`.
//!
//! `x0` is the paper's initial state (the static tip-load shape with `W(L,0)` the case's
//! ratio of `L`, at rest) in the same coordinates.

use faer::Mat;
use serde::Serialize;

use crate::analysis::plant_modes::PlantModes;
use crate::control::ControlLaw;
use crate::error::{Error, Result};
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
        match text {
            "open" => Ok(LoopKind::Open),
            "closed" => Ok(LoopKind::Closed),
            _ => Err(Error::invalid(
                "loop",
                format!("must be \"open\" or \"closed\" (got {text:?})"),
            )),
        }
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
        match text {
            "modal" => Ok(Coordinates::Modal),
            "physical" => Ok(Coordinates::Physical),
            _ => Err(Error::invalid(
                "coordinates",
                format!("must be \"modal\" or \"physical\" (got {text:?})"),
            )),
        }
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
    /// Input names: `voltage`, `tip_load`.
    pub inputs: Vec<String>,
    /// Output names (see the module documentation).
    pub outputs: Vec<String>,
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

/// Index of the `voltage` input.
const VOLTAGE_INPUT: usize = 0;
/// Index of the `tip_load` input.
const TIP_LOAD_INPUT: usize = 1;

/// Builds the state-space model of `plant` (of `model`) under `law`: the open loop for
/// `gain = None`, else the closed loop at `gain`; `ratio` is `W(L,0)/L` of `x0`.
pub fn build(
    model: &Model,
    plant: &PlantModes,
    law: ControlLaw,
    gain: Option<f64>,
    ratio: f64,
    coordinates: Coordinates,
) -> Result<StateSpace> {
    crate::analysis::response::require_free_reference(model)?;
    if model.channels.len() > 1 {
        return Err(Error::invalid(
            "beam.segments",
            format!(
                "the state-space export of a beam of {} channels (one voltage input and \
                 feedback per channel) is not built yet; simulate and stability handle them",
                model.channels.len()
            ),
        ));
    }
    if let Some(g) = gain {
        if !(g.is_finite() && g >= 0.0) {
            return Err(Error::invalid(
                "control.gain",
                format!("must be a finite number ≥ 0 (got {g})"),
            ));
        }
    }
    let n = plant.len();
    let j1 = model.section.actuation_coefficient;
    let (amp_states, cutoff, order) = match &plant.amplifier {
        None => (0, 0.0, 0),
        Some(a) => (a.order as usize, a.angular_cutoff(), a.order),
    };
    let size = 2 * n + amp_states;
    let mut a = Mat::<f64>::zeros(size, size);
    for k in 0..n {
        let w = plant.omegas[k];
        a[(k, n + k)] = w;
        a[(n + k, k)] = -w;
        a[(n + k, n + k)] = -2.0 * plant.damping_ratios[k] * w;
    }
    let mut b = Mat::<f64>::zeros(size, 2);
    for k in 0..n {
        b[(n + k, TIP_LOAD_INPUT)] = plant.tip_deflection[k];
    }
    // The row of the voltage at the actuator, and where the commanded voltage enters.
    let mut applied = vec![0.0; size];
    if amp_states == 0 {
        for k in 0..n {
            b[(n + k, VOLTAGE_INPUT)] = j1 * plant.actuator[k];
        }
    } else {
        let first = 2 * n;
        for k in 0..n {
            a[(n + k, first)] = j1 * plant.actuator[k];
        }
        applied[first] = 1.0;
        if order == 1 {
            a[(first, first)] = -cutoff;
            b[(first, VOLTAGE_INPUT)] = cutoff;
        } else {
            a[(first, first + 1)] = cutoff;
            a[(first + 1, first)] = -cutoff;
            a[(first + 1, first + 1)] = -std::f64::consts::SQRT_2 * cutoff;
            b[(first + 1, VOLTAGE_INPUT)] = cutoff;
        }
    }

    // Outputs.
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
    for (j, charge) in plant.sensor_charges.iter().enumerate() {
        let row = displacement_row(charge);
        let capacitance = model.sensor_capacitances[j];
        outputs.push(format!("sensor{}_charge", j + 1));
        outputs.push(format!("sensor{}_voltage", j + 1));
        let voltage: Vec<f64> = row.iter().map(|c| c / capacitance).collect();
        c_rows.push(row);
        c_rows.push(voltage);
    }
    let feedback = if law == ControlLaw::None {
        None
    } else {
        let s = plant.feedback(law);
        let mut row = vec![0.0; size];
        for k in 0..n {
            row[n + k] = j1 * s[k];
        }
        outputs.push("feedback_rate".into());
        c_rows.push(row.clone());
        Some(row)
    };
    outputs.push("voltage".into());
    let voltage_output = c_rows.len();
    c_rows.push(applied);
    let mut d = vec![vec![0.0; 2]; c_rows.len()];
    if amp_states == 0 {
        d[voltage_output][VOLTAGE_INPUT] = 1.0;
    }

    // Close the loop: V = −G y + v.
    if let (Some(g), Some(y)) = (gain, &feedback) {
        for i in 0..size {
            let bi = b[(i, VOLTAGE_INPUT)];
            if bi != 0.0 {
                for j in 0..size {
                    a[(i, j)] -= g * bi * y[j];
                }
            }
        }
        if amp_states == 0 {
            for j in 0..size {
                c_rows[voltage_output][j] -= g * y[j];
            }
        }
    }

    let mut x0 = plant.initial_state(ratio, model.length);
    x0.resize(size, 0.0);
    let mut states: Vec<String> = (1..=n)
        .map(|k| format!("mode{k}_displacement"))
        .chain((1..=n).map(|k| format!("mode{k}_velocity")))
        .collect();
    match amp_states {
        0 => {}
        1 => states.push("amplifier_voltage".into()),
        _ => {
            states.push("amplifier_voltage".into());
            states.push("amplifier_rate".into());
        }
    }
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
        inputs: vec!["voltage".into(), "tip_load".into()],
        outputs,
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
                "coordinates",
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
