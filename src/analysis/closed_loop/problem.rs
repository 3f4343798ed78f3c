//! The closed loop's types: the problem ([`LoopProblem`]) and its dispatch to a route, the
//! solved loop ([`ClosedLoop`]) with what its route computed ([`Solution`], [`DenseLoop`]),
//! its channels ([`LoopChannel`]) and the coordinates of an initial state
//! ([`ModalCoordinates`]); the route files add their `impl ClosedLoop` blocks.

use faer::{c64, Mat};

use super::stability::{Sign, VerdictBasis};
use crate::analysis::options::Route;
use crate::analysis::plant_modes::PlantModes;
use crate::analysis::regularised::RegularisedLoop;
use crate::control::{AddedStates, ControlLaw, Feedback};
use crate::error::{Error, Result};
use crate::model::Model;
use crate::numeric::secular::Root;

/// Largest accepted eigenpair residual `‖A v − λ v‖ / (‖A‖ ‖v‖)`.
pub(super) const EIGEN_RESIDUAL_TOLERANCE: f64 = 1e-10;

/// One actuator channel of a loop (decentralised rate feedback, `V_j = −G_j J1_j (r_j · Δ′)`):
/// a loop has m ≥ 1 of them, the paper's beam one.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopChannel {
    /// Its gain `G_j` (the loop's gain times the channel's ratio).
    pub gain: f64,
    /// `J1_j` (N·m/V).
    pub actuation_coefficient: f64,
    /// `b_j = Φᵀ D_j` (N).
    pub modal_actuator: Vec<f64>,
    /// `s_j = Φᵀ r_j` (N).
    pub modal_feedback: Vec<f64>,
}

impl LoopChannel {
    /// `g_j = G_j J1_j²`.
    pub fn damping(&self) -> f64 {
        self.gain * self.actuation_coefficient * self.actuation_coefficient
    }

    /// The scale `σ_j = √(scale · g_j)` of this channel's added states (the applied
    /// moment is `J1_j V_j = σ_j x_{j,1}`, [`crate::control::AddedStates`]).
    pub(crate) fn filter_scale(&self, states: &AddedStates) -> f64 {
        states.sigma(self.damping())
    }
}

/// A closed loop before it is solved: the plant modes (with the loop's damping,
/// [`PlantModes::with_dynamics`]; one channel or several, each with its gain ratio), the
/// law as the loop sees it ([`Feedback`]: what it measures, the states it adds, today the
/// amplifier's filter) and the gain. A route solves it ([`solve`](Self::solve)) into the
/// [`ClosedLoop`] whose [`Solution`] holds exactly what that route computed:
///
/// ```text
/// LoopProblem { plant, feedback, G } ──solve(route)──▶ ClosedLoop { eigenvalues, bounds, signs,
///                                                              solution: Structured | Regularised | Dense }
/// ```
#[derive(Debug, Clone)]
pub struct LoopProblem<'a> {
    /// The plant modes.
    pub plant: &'a PlantModes,
    /// The law, what it measures and the states it adds.
    pub feedback: Feedback,
    /// The gain `G ≥ 0` (channel `j` has `G_j = G ·` its ratio).
    pub gain: f64,
}

impl<'a> LoopProblem<'a> {
    /// The loop of `model`'s plant modes `plant` under `law` (through the plant's
    /// amplifier, [`PlantModes::amplifier`]) at `gain` (finite, ≥ 0).
    pub fn new(plant: &'a PlantModes, law: ControlLaw, gain: f64) -> Result<Self> {
        if !(gain.is_finite() && gain >= 0.0) {
            return Err(Error::invalid(
                crate::Quantity::Gain,
                "must be finite and ≥ 0",
            ));
        }
        Ok(LoopProblem {
            plant,
            feedback: Feedback::new(law, plant.amplifier.as_ref()),
            gain,
        })
    }

    /// Channel `j` of the loop: `G_j = G · ratio_j`, `J1_j`, `b_j`, `s_j`.
    pub(super) fn channel(&self, j: usize) -> LoopChannel {
        let c = &self.plant.channels[j];
        LoopChannel {
            gain: self.gain * self.plant.gain_ratio(j),
            actuation_coefficient: c.actuation_coefficient,
            modal_actuator: c.actuator.clone(),
            modal_feedback: c.feedback(self.feedback.law),
        }
    }

    /// Every channel of the loop, m ≥ 1, in channel order (with an amplifier filter every
    /// channel has its own, the same low-pass).
    pub(super) fn loop_channels(&self) -> Vec<LoopChannel> {
        (0..self.channels()).map(|j| self.channel(j)).collect()
    }

    /// Number of actuator channels `m`.
    pub fn channels(&self) -> usize {
        self.plant.channels.len()
    }

    /// Whether the loop has more than the paper's ideal dynamics: structural damping or
    /// states added by the feedback path (a truncation alone keeps the loop's form).
    pub fn regularised(&self) -> bool {
        self.feedback.added_states.is_some() || self.plant.damping_ratios.iter().any(|z| *z != 0.0)
    }

    /// Solves the loop on `route` (certified). Several channels always take the dense
    /// route ([`Route::for_channels`]); the structured route of a plant with damping or a
    /// filter is the general-pole solver.
    pub fn solve(&self, route: Route) -> Result<ClosedLoop> {
        match Route::for_channels(route, self.channels()) {
            Route::Structured if self.regularised() => {
                ClosedLoop::solve_regularised(self, true, None)
            }
            Route::Structured => ClosedLoop::solve_structured(self, true, None),
            Route::Dense if self.plant.shapes.is_none() => Err(Error::Numerical {
                stage: "closed-loop eigen-decomposition",
                detail: "the dense route needs the plant mode shapes (PlantModes::with_shapes)"
                    .into(),
            }),
            Route::Dense => ClosedLoop::solve_dense(self),
        }
    }

    /// [`solve`](Self::solve) for a search over gains:
    ///
    /// - `certified = false`: an uncertified estimate, for a search that certifies its
    ///   answer afterwards (structured route: no enclosures, no residuals or condition
    ///   numbers; the error bounds are 0 and the signs those of the computed real parts).
    ///   The dense route is always the dense route.
    /// - `previous`: the same loop at another gain, whose roots start the Newton iteration
    ///   (the same result, found faster).
    pub fn solve_continued(
        &self,
        route: Route,
        certified: bool,
        previous: Option<&ClosedLoop>,
    ) -> Result<ClosedLoop> {
        let previous_damping = |p: &ClosedLoop| p.single_channel().damping();
        match Route::for_channels(route, self.channels()) {
            Route::Structured if self.regularised() => {
                let hint = previous.and_then(|p| match &p.solution {
                    Solution::Regularised(r) => Some((&r.roots[..], previous_damping(p))),
                    _ => None,
                });
                ClosedLoop::solve_regularised(self, certified, hint)
            }
            Route::Structured => {
                let hint = previous.and_then(|p| match &p.solution {
                    Solution::Structured(roots) => Some((&roots[..], previous_damping(p))),
                    _ => None,
                });
                ClosedLoop::solve_structured(self, certified, hint)
            }
            Route::Dense => self.solve(route),
        }
    }
}

/// What every route computes of the spectrum ([`ClosedLoop`]'s fields of the same names).
pub(super) struct Spectrum {
    pub(super) eigenvalues: Vec<c64>,
    pub(super) error_bounds: Vec<f64>,
    pub(super) real_part_bounds: Vec<f64>,
    pub(super) condition_numbers: Vec<f64>,
    pub(super) signs: Vec<Sign>,
    pub(super) basis: VerdictBasis,
    pub(super) eigen_residual: f64,
    pub(super) state_norm: f64,
    pub(super) certified: bool,
}

impl Spectrum {
    /// The spectrum of a structured route (one channel's rank-one loop), from its roots'
    /// values and bounds, its per-eigenvalue diagnostics `(residual, condition number)`
    /// (whose largest residual the route has checked) and its sign decisions.
    pub(super) fn of_structured_route(
        eigenvalues: Vec<c64>,
        (error_bounds, real_part_bounds): (Vec<f64>, Vec<f64>),
        diagnostics: &[(f64, f64)],
        (signs, basis): (Vec<Sign>, VerdictBasis),
        state_norm: f64,
        certified: bool,
    ) -> Self {
        Spectrum {
            eigenvalues,
            error_bounds,
            real_part_bounds,
            condition_numbers: diagnostics.iter().map(|d| d.1).collect(),
            signs,
            basis,
            eigen_residual: diagnostics.iter().map(|d| d.0).fold(0.0, f64::max),
            state_norm,
            certified,
        }
    }
}

/// The linear closed loop of one model, law and gain.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    /// The law.
    pub law: ControlLaw,
    /// The gain `G`.
    pub gain: f64,
    /// Plant natural frequencies `Ω` (rad/s), ascending (N).
    pub omegas: Vec<f64>,
    /// Every channel of the loop, m ≥ 1 (the paper's beam: one, with `G_1 = G`): its gain,
    /// `J1_j`, `b_j = Φᵀ D_j` and `s_j = Φᵀ r_j` (zeros without control). The damping block
    /// is `Σ_j g_j b_j s_jᵀ`; the structured routes solve the rank-one loop of one channel.
    pub channels: Vec<LoopChannel>,
    /// The eigenvalues `λ` (1/s), all 2N.
    pub eigenvalues: Vec<c64>,
    /// Error bound of each eigenvalue (1/s): structured route, the radius of its certified
    /// disk (exactly one eigenvalue of `A` in it); dense route, `4 κₖ ηₖ` to first order,
    /// with the backward error `ηₖ = max(‖A vₖ − λₖ vₖ‖/‖vₖ‖, 2N ε ‖A‖)`.
    pub error_bounds: Vec<f64>,
    /// Eigenvalue condition numbers `κₖ = ‖yₖ‖‖vₖ‖/|yₖᴴvₖ|`.
    pub condition_numbers: Vec<f64>,
    /// The sign of each `Re λₖ`, decided by its error bound or by the structure of the loop.
    pub signs: Vec<Sign>,
    /// Bound of the error of each `Re λₖ` (1/s): `error_bounds`, except on the regularised
    /// structured route, where the rounding of the reported value counts only in the real
    /// part ([`RegularisedLoop::real_part_bound`]).
    pub real_part_bounds: Vec<f64>,
    /// How the stability verdict is decided.
    pub basis: VerdictBasis,
    /// Largest eigenpair residual `‖A v − λ v‖ / (‖A‖ ‖v‖)`.
    pub eigen_residual: f64,
    /// `‖A‖_F`.
    pub state_norm: f64,
    /// Whether the eigenvalues are certified (always, except for an estimate of
    /// [`ClosedLoop::continued`]).
    pub certified: bool,
    /// Structural damping ratio of each plant mode (zeros: the paper's undamped beam).
    pub damping_ratios: Vec<f64>,
    /// The states the law's feedback path adds to each channel (`None`: none, the
    /// paper's instantaneous amplifier; today the amplifier's low-pass).
    pub added_states: Option<AddedStates>,
    /// What the route computed: the secular roots, the general-pole roots with their
    /// explicit eigenvectors, or the dense decomposition.
    pub solution: Solution,
}

/// What a route computed, and nothing else: each variant holds exactly the data its
/// outputs are formed from.
#[derive(Debug, Clone)]
pub enum Solution {
    /// The structured route of the undamped loop: the secular roots in pole-offset form,
    /// in `eigenvalues`' order ([`Root`](crate::analysis::closed_loop::Root)).
    Structured(Vec<Root>),
    /// The structured route of a loop with damping or an amplifier filter: the roots of the
    /// general-pole secular equation and their explicit eigenvectors
    /// ([`crate::analysis::regularised`]).
    Regularised(RegularisedLoop),
    /// The dense route: the state matrix and its eigen-decomposition.
    Dense(DenseLoop),
}

impl Solution {
    /// The route that computed it.
    pub fn route(&self) -> Route {
        match self {
            Solution::Structured(_) | Solution::Regularised(_) => Route::Structured,
            Solution::Dense(_) => Route::Dense,
        }
    }
}

impl ClosedLoop {
    /// Builds and solves the loop of `model` under `law` with gain `gain ≥ 0` (structured
    /// route).
    pub fn new(model: &Model, law: ControlLaw, gain: f64) -> Result<Self> {
        Self::with_plant(&PlantModes::new(model)?, law, gain)
    }

    /// As [`new`](Self::new), reusing the plant modes of `model` (structured route).
    pub fn with_plant(plant: &PlantModes, law: ControlLaw, gain: f64) -> Result<Self> {
        Self::with_route(plant, law, gain, Route::Structured)
    }

    /// As [`with_plant`](Self::with_plant) on the given route ([`Route::Dense`] needs
    /// [`PlantModes::with_shapes`]): [`LoopProblem::new`] then [`LoopProblem::solve`].
    pub fn with_route(
        plant: &PlantModes,
        law: ControlLaw,
        gain: f64,
        route: Route,
    ) -> Result<Self> {
        LoopProblem::new(plant, law, gain)?.solve(route)
    }

    /// [`with_route`](Self::with_route) for a search over gains
    /// ([`LoopProblem::solve_continued`]).
    pub fn continued(
        plant: &PlantModes,
        law: ControlLaw,
        gain: f64,
        route: Route,
        certified: bool,
        previous: Option<&ClosedLoop>,
    ) -> Result<Self> {
        LoopProblem::new(plant, law, gain)?.solve_continued(route, certified, previous)
    }

    /// The loop of `problem` as a route solved it: the plant frequencies `Ω`, every
    /// channel, the spectrum and what else the route computed.
    pub(super) fn from_parts(
        problem: &LoopProblem,
        omegas: Vec<f64>,
        channels: Vec<LoopChannel>,
        spectrum: Spectrum,
        solution: Solution,
    ) -> ClosedLoop {
        ClosedLoop {
            law: problem.feedback.law,
            gain: problem.gain,
            omegas,
            channels,
            eigenvalues: spectrum.eigenvalues,
            error_bounds: spectrum.error_bounds,
            real_part_bounds: spectrum.real_part_bounds,
            condition_numbers: spectrum.condition_numbers,
            signs: spectrum.signs,
            basis: spectrum.basis,
            eigen_residual: spectrum.eigen_residual,
            state_norm: spectrum.state_norm,
            certified: spectrum.certified,
            solution,
            damping_ratios: problem.plant.damping_ratios.clone(),
            added_states: problem.feedback.added_states.clone(),
        }
    }

    /// Number of plant modes `N`.
    pub fn modes_count(&self) -> usize {
        self.omegas.len()
    }

    /// Size of the state `z`: `2N`, plus the added states of every channel.
    pub fn state_size(&self) -> usize {
        let filters = self.channels.len();
        2 * self.modes_count() + filters * self.added_states.as_ref().map_or(0, |a| a.order)
    }

    /// The loop's only channel, of a structured route's rank-one loop (the first channel
    /// of a loop of several).
    pub(super) fn single_channel(&self) -> &LoopChannel {
        &self.channels[0]
    }

    /// Output vector `h` with `row · Δ = h · z`, from the row's projection `Φᵀ row`.
    pub fn displacement_output(&self, projection: &[f64]) -> Vec<f64> {
        let mut h = vec![0.0; self.state_size()];
        for (k, p) in projection.iter().enumerate() {
            h[k] = p / self.omegas[k];
        }
        h
    }

    /// Output vector `h` with `row · Δ′ = h · z`, from the row's projection `Φᵀ row`.
    pub(crate) fn rate_output(&self, projection: &[f64]) -> Vec<f64> {
        let n = self.modes_count();
        let mut h = vec![0.0; self.state_size()];
        h[n..2 * n].copy_from_slice(projection);
        h
    }

    /// The largest rate the feedback can impose, `max_j g_j ‖b_j‖ ‖s_j‖` (1/s).
    pub(super) fn feedback_rate(&self) -> f64 {
        let norm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
        self.channels
            .iter()
            .map(|c| c.damping() * norm(&c.modal_actuator) * norm(&c.modal_feedback))
            .fold(0.0, f64::max)
    }

    /// The modal actuator vectors `b_j` of every channel.
    pub(crate) fn channel_actuators(&self) -> Vec<&[f64]> {
        self.channels
            .iter()
            .map(|c| &c.modal_actuator[..])
            .collect()
    }

    /// Output vectors of every channel's applied voltage `V_j = −G_j J1_j (s_j · z₂)` (V),
    /// in channel order; with an amplifier filter its output `V_j = σ_j x_{j,1} / J1_j`
    /// ([`crate::analysis::regularised`]).
    pub fn voltage_outputs(&self) -> Vec<Vec<f64>> {
        let n = self.modes_count();
        self.channels
            .iter()
            .enumerate()
            .map(|(j, c)| {
                let mut h = vec![0.0; self.state_size()];
                if let Some(states) = &self.added_states {
                    // V_j = σ_j x_{j,1} / J1_j, the first state of channel j's filter.
                    let first = 2 * n + j * states.order;
                    h[first] = c.filter_scale(states) / c.actuation_coefficient;
                    return h;
                }
                for k in 0..n {
                    h[n + k] = -c.gain * c.actuation_coefficient * c.modal_feedback[k];
                }
                h
            })
            .collect()
    }

    /// The power the actuators put into the beam at the state `z`,
    /// `dF/dt = Σ_j J1_j V_j (b_j·z₂)` (eq. 19 per channel, `V_j` the applied voltage:
    /// `−G_j J1_j (s_j·z₂)` without a filter, so `−Σ_j g_j (b_j·z₂)(s_j·z₂) ≤ 0` for
    /// collocated channels; the filter's output with one). Structural damping's own loss is
    /// not included.
    pub fn energy_rate(&self, z: &[f64]) -> f64 {
        let n = self.modes_count();
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let actuators = self.channel_actuators();
        let coefficients: Vec<f64> = self
            .channels
            .iter()
            .map(|c| c.actuation_coefficient)
            .collect();
        self.voltage_outputs()
            .iter()
            .zip(actuators)
            .zip(coefficients)
            .map(|((h, b), j1)| j1 * dot(h, z) * dot(b, &z[n..2 * n]))
            .sum()
    }
}

/// Whether the feedback is collocated with the actuator, `s = α b` with `α > 0` (to
/// round-off): then `Ĉ = G J1² α b bᵀ ⪰ 0` and `dF/dt = −z₂ᵀĈz₂ ≤ 0`.
pub fn collocated(b: &[f64], s: &[f64]) -> bool {
    let bb: f64 = b.iter().map(|x| x * x).sum();
    let ss: f64 = s.iter().map(|x| x * x).sum();
    let bs: f64 = b.iter().zip(s).map(|(x, y)| x * y).sum();
    bb > 0.0 && ss > 0.0 && bs > 0.0 && (bs * bs - bb * ss).abs() <= 1e-12 * bb * ss
}

/// `1/z` ([`crate::numeric::secular`]'s reciprocal, as a complex number).
#[inline]
pub(super) fn fast_inverse(z: c64) -> c64 {
    let (re, im) = crate::numeric::secular::reciprocal(z);
    c64::new(re, im)
}

/// The dense route's decomposition.
#[derive(Debug, Clone)]
pub struct DenseLoop {
    /// The state matrix `A` (2N × 2N).
    pub state_matrix: Mat<f64>,
    /// Its eigenvectors `V` (columns).
    pub eigenvectors: Mat<c64>,
    /// `V⁻¹` (its rows are the left eigenvectors `yₖᴴ` with `yₖᴴ vₖ = 1`), when it was
    /// needed: for a symmetric damping block (collocated law or no feedback) the left
    /// eigenvectors follow from the right ones (`Aᵀ = P A P`, `P = diag(I, −I)`) and `None`
    /// is stored.
    pub left_eigenvectors: Option<Mat<c64>>,
}

/// The modal coordinates of an initial state `z₀`, in the form the route needs:
/// `weights[k] = cₖ` with `z₀ = Σ vₖ cₖ` (dense), or the residue factor
/// `R(λₖ)/f′(λₖ)` of each eigenvalue (structured; for a deflated mode the factor of
/// its kept pole).
#[derive(Debug, Clone)]
pub struct ModalCoordinates {
    /// One per eigenvalue.
    pub weights: Vec<c64>,
    /// Structured route, deflated modes with `sₖ = 0`: `R(iωₖ)/f(iωₖ)`.
    pub(super) extra: Vec<c64>,
    /// The initial state.
    pub(super) z0: Vec<f64>,
}
