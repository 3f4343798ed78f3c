//! The settings of a closed-loop computation: [`ResponseOptions`] (initial condition,
//! horizon, output grid, limits, the loop's regularisations) and the [`Route`] that solves
//! the loop. Plain data: they sit below every solver, so that the plant, the closed loop and
//! the response all read them without importing each other.

use serde::Serialize;

use crate::budget::Limits;
use crate::dynamics::LoopDynamics;
use crate::error::{require_positive, Quantity, Result};

/// Default `W(L,0)/L` (paper: 5 % of the length).
pub const DEFAULT_TIP_DEFLECTION_RATIO: f64 = 0.05;

/// How the closed loop is solved.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Route {
    /// Secular equation and residues: O(N²) per gain, certified eigenvalue disks.
    #[default]
    Structured,
    /// Dense eigen-decomposition of the state matrix: O(N³) per gain, needs all mode
    /// shapes ([`PlantModes::with_shapes`](crate::analysis::plant_modes::PlantModes::with_shapes)).
    Dense,
}

impl Route {
    /// The route a loop of `channels` channels takes: the dense one for several (the
    /// structured route's secular equation is that of a rank-one feedback), else `route`.
    pub fn for_channels(route: Route, channels: usize) -> Route {
        if channels > 1 {
            Route::Dense
        } else {
            route
        }
    }
}

/// Options of a response computation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ResponseOptions {
    /// `W(L,0)/L`.
    pub tip_deflection_ratio: f64,
    /// Horizon (s); `None`: until settled, capped at [`DEFAULT_HORIZON_PERIODS`](crate::analysis::response::DEFAULT_HORIZON_PERIODS).
    pub end_time: Option<f64>,
    /// Output step of the time history (s); `None`: [`DEFAULT_POINTS_PER_PERIOD`](crate::analysis::response::DEFAULT_POINTS_PER_PERIOD) per
    /// period of the first mode.
    pub output_step: Option<f64>,
    /// Time step of the Newmark integrator for saturated loops (s); `None`: the step for
    /// the modes that carry the response (see `simulate_saturated`'s documentation).
    pub time_step: Option<f64>,
    /// Sample the time histories (`false`, the default, for runs that need only the
    /// summary numbers: a history can be long; case files and [`crate::Case::simulate`]
    /// turn it on).
    pub record_history: bool,
    /// End of the sampled histories (s), overriding the automatic window (to show several
    /// runs over a common window); it does not change the horizon or the peak window.
    pub history_end: Option<f64>,
    /// Limits of a run's time steps and of the recorded history (see [`crate::budget`]).
    pub limits: Limits,
    /// How the linear closed loop is solved (the dense route is the check).
    pub route: Route,
    /// The loop's regularisations (damping, amplifier bandwidth, modal truncation); the
    /// default is the paper's ideal loop.
    pub dynamics: LoopDynamics,
}

impl Default for ResponseOptions {
    fn default() -> Self {
        ResponseOptions {
            tip_deflection_ratio: DEFAULT_TIP_DEFLECTION_RATIO,
            end_time: None,
            output_step: None,
            time_step: None,
            record_history: false,
            history_end: None,
            limits: Limits::default(),
            route: Route::Structured,
            dynamics: LoopDynamics::default(),
        }
    }
}

impl ResponseOptions {
    /// Checks the values; key paths are those of the case file.
    pub fn validate(&self) -> Result<()> {
        require_positive(Quantity::TipDeflectionRatio, self.tip_deflection_ratio)?;
        if let Some(t) = self.end_time {
            require_positive(Quantity::EndTime, t)?;
        }
        if let Some(t) = self.output_step {
            require_positive(Quantity::OutputStep, t)?;
        }
        if let Some(t) = self.time_step {
            require_positive(Quantity::TimeStep, t)?;
        }
        self.dynamics.validate()
    }
}
