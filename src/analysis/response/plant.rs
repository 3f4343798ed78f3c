//! What a response needs that does not depend on the gain ([`Plant`]: the plant modes with
//! the loop's regularisations, the initial state), the paper's initial condition, and the
//! closed loop of a model on the route of its options.

use super::simulation::DEFAULT_HORIZON_PERIODS;
use crate::analysis::closed_loop::ClosedLoop;
use crate::analysis::options::{ResponseOptions, Route};
use crate::analysis::plant_modes::PlantModes;
use crate::analysis::statics::{solve_static, StaticLoad};
use crate::control::ControlLaw;
use crate::error::{Error, Result};
use crate::model::Model;

/// The paper's initial state `(Δ₀, Δ′₀ = 0)`: the static shape under a force at the
/// reference point ([`Model::reference_position`], the tip unless moved) with
/// `W(x_r, 0) = ratio · L`.
pub fn initial_state(model: &Model, ratio: f64) -> Result<(Vec<f64>, Vec<f64>)> {
    require_free_reference(model)?;
    let at_tip = model.reference_deflection_row == model.tip_deflection_row;
    let load = if at_tip {
        StaticLoad::TipLoad(1.0)
    } else {
        StaticLoad::PointLoad {
            x: model.reference_position,
            force: 1.0,
        }
    };
    let unit = solve_static(model, load)?;
    let at = crate::model::dot(&model.reference_deflection_row, &unit.displacements);
    let scale = ratio * model.length / if at_tip { unit.tip_deflection } else { at };
    let displacement: Vec<f64> = unit.displacements.iter().map(|d| d * scale).collect();
    Ok((displacement, vec![0.0; model.dofs()]))
}

/// Refuses a response from a reference point a support holds (the paper's tip deflection
/// on a beam whose right end is pinned or clamped, without `initial.position`).
pub(crate) fn require_free_reference(model: &Model) -> Result<()> {
    if model.reference_deflection_row.iter().all(|c| *c == 0.0) {
        return Err(Error::invalid(
            crate::Quantity::RightSupport,
            format!(
                "the response starts from the paper's initial condition, a tip deflection \
                 W(L, 0) = ratio · L, which right = {} holds at zero: give \
                 initial.position (a fraction of L) to start from the static shape under a \
                 force there and to measure the settling there",
                model.layout.right
            ),
        ));
    }
    Ok(())
}

/// Period of the first plant mode (s).
pub(super) fn first_period(closed: &ClosedLoop) -> f64 {
    2.0 * std::f64::consts::PI / closed.omegas[0]
}

/// What a response needs that does not depend on the gain: plant modes (owned, or lent by
/// the caller), initial state.
pub(crate) struct Plant<'a> {
    pub(crate) modes: std::borrow::Cow<'a, PlantModes>,
    /// The initial state in scaled modal coordinates `z₀ = [Ω q₀; q₀′]`.
    pub(crate) z0: Vec<f64>,
    pub(crate) route: Route,
}

impl Plant<'static> {
    pub(crate) fn new(model: &Model, options: &ResponseOptions) -> Result<Self> {
        let modes = PlantModes::for_route(model, options.route)?;
        Plant::with_modes(model, std::borrow::Cow::Owned(modes), options)
    }
}

impl<'a> Plant<'a> {
    /// With the loop's regularisations of `options.dynamics` applied to `modes`
    /// ([`PlantModes::with_dynamics`], idempotent).
    pub(crate) fn with_modes(
        model: &Model,
        modes: std::borrow::Cow<'a, PlantModes>,
        options: &ResponseOptions,
    ) -> Result<Self> {
        let modes = if options.dynamics.is_ideal() {
            modes
        } else {
            std::borrow::Cow::Owned(modes.into_owned().with_dynamics(&options.dynamics)?)
        };
        require_free_reference(model)?;
        let z0 = modes.initial_state(options.tip_deflection_ratio, model.length);
        Ok(Plant {
            modes,
            z0,
            route: Route::for_channels(options.route, model.channels.len()),
        })
    }

    /// This plant with channel `j` at `G_j = ratios[j] · G` ([`PlantModes::with_gain_ratios`];
    /// `ratios` empty: as it is).
    pub(crate) fn with_gain_ratios(&self, ratios: &[f64]) -> Result<Plant<'static>> {
        let modes = if ratios.is_empty() {
            self.modes.as_ref().clone()
        } else {
            self.modes.as_ref().clone().with_gain_ratios(ratios)?
        };
        Ok(Plant {
            modes: std::borrow::Cow::Owned(modes),
            z0: self.z0.clone(),
            route: self.route,
        })
    }
}

/// The plant modes of `model` on `options.route` with the regularisations of
/// `options.dynamics` ([`PlantModes::with_dynamics`]).
pub fn plant_modes(model: &Model, options: &ResponseOptions) -> Result<PlantModes> {
    // (`with_dynamics` of the ideal loop changes nothing: zero ratios, all modes kept.)
    PlantModes::for_route(model, options.route)?.with_dynamics(&options.dynamics)
}

/// The linear closed loop of `model` under `law` at `gain`, on `options.route` with the
/// regularisations of `options.dynamics`.
pub fn closed_loop(
    model: &Model,
    law: ControlLaw,
    gain: f64,
    options: &ResponseOptions,
) -> Result<ClosedLoop> {
    let plant = Plant::new(model, options)?;
    ClosedLoop::with_route(&plant.modes, law, gain, plant.route)
}

pub(super) fn default_horizon(closed: &ClosedLoop, options: &ResponseOptions) -> f64 {
    options
        .end_time
        .unwrap_or(DEFAULT_HORIZON_PERIODS * first_period(closed))
}
