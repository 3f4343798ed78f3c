//! Static analysis: `K Δ = f` under a tip load, a transverse force anywhere, or actuator
//! voltages on every channel or one per channel.

use faer::Mat;
use serde::Serialize;

use crate::error::{require_finite, Error, Quantity, Result};
use crate::model::{dot, Model, PointState};
use crate::numeric::dense;

/// A static load case.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StaticLoad {
    /// Transverse force `P` at the free end, in +z (N).
    TipLoad(f64),
    /// The same voltage `V` (V) on every actuator channel: actuation moment `M^a = J1 V`
    /// (eq. 20), generalised force `D M^a` (eq. 28).
    Voltage(f64),
    /// One voltage `V_j` (V) per channel, in the model's channel order:
    /// `f = Σ_j D_j J1_j V_j`.
    ChannelVoltages(Vec<f64>),
    /// A transverse force `P` (N, +z) at `x` (m): `f = P N^w(x)`.
    PointLoad {
        /// Position `x` (m), `0 ≤ x ≤ L`.
        x: f64,
        /// Force `P` (N).
        force: f64,
    },
}

/// The static response of one actuator channel.
#[derive(Debug, Clone, Serialize)]
pub struct ChannelStatics {
    /// The channel's name ([`crate::model::Channel::name`]).
    pub name: String,
    /// Its patch `[x_s, x_e]` (m).
    pub span: [f64; 2],
    /// The voltage applied to it (V).
    pub voltage: f64,
    /// `φ(x_e) − φ(x_s)` (rad).
    pub rotation_difference: f64,
    /// Charge of each of its sensor layers (C), eq. 14.
    pub sensor_charges: Vec<f64>,
    /// Open-circuit voltage of each sensor layer `q / C_s` (V), eq. 15.
    pub sensor_voltages: Vec<f64>,
}

/// Result of a static analysis.
#[derive(Debug, Clone, Serialize)]
pub struct StaticResult {
    /// The load applied.
    pub load: StaticLoad,
    /// `W(L)` (m).
    pub tip_deflection: f64,
    /// `φ(L)` (rad).
    pub tip_rotation: f64,
    /// `W′(L)` from the element interpolation (rad).
    pub tip_slope: f64,
    /// Charge of each sensor layer of the first channel (C), eq. 14.
    pub sensor_charges: Vec<f64>,
    /// Open-circuit voltage of each of those sensor layers `q_k / C_s` (V), eq. 15.
    pub sensor_voltages: Vec<f64>,
    /// Every channel's response (one for the paper's beam).
    pub channels: Vec<ChannelStatics>,
    /// The DOF vector `Δ` (free DOFs).
    pub displacements: Vec<f64>,
    /// The deflected shape at the nodes, supports included.
    pub shape: Vec<PointState>,
}

/// The voltage on each channel under `load` (zeros for a mechanical load).
fn channel_voltages(model: &Model, load: &StaticLoad) -> Vec<f64> {
    match load {
        StaticLoad::Voltage(v) => vec![*v; model.channels.len()],
        StaticLoad::ChannelVoltages(v) => v.clone(),
        _ => vec![0.0; model.channels.len()],
    }
}

/// The load vector `f` of a load case.
pub(crate) fn load_vector(model: &Model, load: &StaticLoad) -> Vec<f64> {
    match load {
        StaticLoad::TipLoad(p) => model.tip_deflection_row.iter().map(|c| c * p).collect(),
        StaticLoad::PointLoad { x, force } => model
            .deflection_row_at(*x)
            .iter()
            .map(|c| c * force)
            .collect(),
        StaticLoad::Voltage(_) | StaticLoad::ChannelVoltages(_) => {
            let mut f = vec![0.0; model.dofs()];
            for (channel, v) in model.channels.iter().zip(channel_voltages(model, load)) {
                let moment = channel.actuation_coefficient * v;
                for (fi, d) in f.iter_mut().zip(&channel.actuator) {
                    *fi += d * moment;
                }
            }
            f
        }
    }
}

/// Checks a load case against the model: finite values, one voltage per channel, a
/// position on the beam, and a beam that is not a mechanism ([`Quantity::TipLoad`],
/// [`Quantity::Voltage`], [`Quantity::ChannelVoltage`], [`Quantity::LoadPosition`],
/// [`Quantity::PointForce`], [`Quantity::Supports`]).
pub(crate) fn validate_load(model: &Model, load: &StaticLoad) -> Result<()> {
    match load {
        StaticLoad::TipLoad(p) => require_finite(Quantity::TipLoad, *p)?,
        StaticLoad::Voltage(v) => require_finite(Quantity::Voltage, *v)?,
        StaticLoad::ChannelVoltages(v) => {
            if v.len() != model.channels.len() {
                return Err(Error::invalid(
                    Quantity::Voltage,
                    format!(
                        "gives {} voltages; the beam has {} channels ({})",
                        v.len(),
                        model.channels.len(),
                        model.channel_names()
                    ),
                ));
            }
            for (j, v) in v.iter().enumerate() {
                require_finite(Quantity::ChannelVoltage { channel: j }, *v)?;
            }
        }
        StaticLoad::PointLoad { x, force } => {
            require_finite(Quantity::PointForce, *force)?;
            if !(x.is_finite() && (0.0..=model.length * (1.0 + 4.0 * f64::EPSILON)).contains(x)) {
                return Err(Error::invalid(
                    Quantity::LoadPosition,
                    format!(
                        "must lie on the beam, 0 ≤ x ≤ L = {:e} m (got {x:e} m; \
                         `position=` takes a fraction of L)",
                        model.length
                    ),
                ));
            }
        }
    }
    let rigid = model.rigid_body_modes();
    if rigid > 0 {
        return Err(Error::invalid(
            Quantity::Supports,
            format!(
                "the beam is a mechanism: supports left = {}, right = {} and the grounded \
                 springs leave {rigid} rigid-body motion{} free, so a static load has no \
                 unique solution; hold the beam with a support or a grounded spring",
                model.layout.left,
                model.layout.right,
                if rigid == 1 { "" } else { "s" }
            ),
        ));
    }
    if matches!(load, StaticLoad::TipLoad(_) | StaticLoad::PointLoad { .. })
        && load_vector(
            model,
            &StaticLoad::PointLoad {
                x: point(model, load),
                force: 1.0,
            },
        )
        .iter()
        .all(|f| *f == 0.0)
    {
        let key = if matches!(load, StaticLoad::TipLoad(_)) {
            Quantity::TipLoad
        } else {
            Quantity::LoadPosition
        };
        return Err(Error::invalid(
            key,
            format!(
                "the load acts at x = {:e} m, which a support holds: it goes into the support \
                 and moves nothing",
                point(model, load)
            ),
        ));
    }
    Ok(())
}

/// Where a mechanical load acts (m): the tip for a tip load.
fn point(model: &Model, load: &StaticLoad) -> f64 {
    match load {
        StaticLoad::PointLoad { x, .. } => *x,
        _ => model.length,
    }
}

/// Solves `K Δ = f`.
pub fn solve_static(model: &Model, load: StaticLoad) -> Result<StaticResult> {
    validate_load(model, &load)?;
    let f = load_vector(model, &load);
    let mut rhs = Mat::<f64>::from_fn(f.len(), 1, |i, _| f[i]);
    dense::solve_spd_in_place(model.stiffness.as_ref(), &mut rhs, "static solve")?;
    let displacements: Vec<f64> = (0..f.len()).map(|i| rhs[(i, 0)]).collect();
    let charges = |rows: &[Vec<f64>]| -> Vec<f64> {
        rows.iter().map(|row| dot(row, &displacements)).collect()
    };
    let voltages = channel_voltages(model, &load);
    let channels: Vec<ChannelStatics> = model
        .channels
        .iter()
        .zip(voltages)
        .map(|(c, voltage)| {
            let sensor_charges = charges(&c.sensor_charge_rows);
            ChannelStatics {
                name: c.name.clone(),
                span: [c.start, c.end],
                voltage,
                rotation_difference: dot(&c.rotation_row, &displacements),
                sensor_voltages: sensor_charges
                    .iter()
                    .zip(&c.sensor_capacitances)
                    .map(|(q, cap)| q / cap)
                    .collect(),
                sensor_charges,
            }
        })
        .collect();
    // The first channel's sensors (none without a channel), also listed on their own.
    let (sensor_charges, sensor_voltages) = channels
        .first()
        .map(|c| (c.sensor_charges.clone(), c.sensor_voltages.clone()))
        .unwrap_or_default();
    Ok(StaticResult {
        load,
        tip_deflection: dot(&model.tip_deflection_row, &displacements),
        tip_rotation: dot(&model.tip_rotation_row, &displacements),
        tip_slope: dot(&model.tip_slope_row, &displacements),
        sensor_charges,
        sensor_voltages,
        channels,
        shape: model.nodal_states(&displacements),
        displacements,
    })
}
