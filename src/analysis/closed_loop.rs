//! The linear closed loop in mass-normalised modal coordinates, its eigen-decomposition and
//! stability.
//!
//! With all `N = 2n` plant modes `Δ = Φ q` (`ΦᵀMΦ = I`, `ΦᵀKΦ = Ω²`) and the feedback
//! `V = −G J1 (r · Δ′)` ([`crate::control`]), the loop `M Δ″ + G J1² D rᵀ Δ′ + K Δ = 0`
//! becomes, with the scaled state `z = [Ω q; q′]`,
//!
//! ```text
//! z′ = A z,   A = [  0    Ω ]      Ĉ = G J1² b sᵀ,  b = Φᵀ D,  s = Φᵀ r
//!                 [ −Ω   −Ĉ ]
//! F = ½ Δ′ᵀ M Δ′ + ½ Δᵀ K Δ = ½ ‖z‖²,    dF/dt = −z₂ᵀ Ĉ z₂
//! ```
//!
//! This is an exact change of variables (no modal truncation). Its scaling is what makes the
//! eigenvalues trustworthy: every entry of `A` is a frequency or a modal damping term, so an
//! unbalanced eigen-solve of the raw `[[0, I], [−M⁻¹K, −M⁻¹C]]` (whose entries span ~20
//! orders of magnitude and which faer does not balance) is never needed. Eigenpairs are
//! checked by their residuals.

use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::{c64, Mat};
use serde::Serialize;

use crate::analysis::exponential::ExponentialSum;
use crate::analysis::modal::modal;
use crate::control::ControlLaw;
use crate::error::{Error, Result};
use crate::model::Model;

/// Largest accepted eigenpair residual `‖A v − λ v‖ / (‖A‖ ‖v‖)`.
const EIGEN_RESIDUAL_TOLERANCE: f64 = 1e-10;

/// Safety factor on the first-order eigenvalue error bound `κₖ ηₖ` (it covers the
/// second-order term and the rounding in the residual and in `V⁻¹`).
const ERROR_BOUND_SAFETY: f64 = 4.0;

/// Modal actuator entries `|bₖ|` at or below this fraction of `‖b‖` count as zero when the
/// observability of a collocated loop is decided (the round-off level of `Φᵀ D`, with a wide
/// margin).
const OBSERVABILITY_TOLERANCE: f64 = 1e-10;

/// Relative gap `(Ωₖ₊₁ − Ωₖ)/Ωₖ₊₁` below which two plant frequencies count as repeated.
const REPEATED_FREQUENCY_TOLERANCE: f64 = 1e-10;

/// All plant modes of a model, mass-normalised (`ΦᵀMΦ = I`): independent of the control,
/// so computed once per model and shared by every gain tried.
#[derive(Debug, Clone)]
pub struct PlantModes {
    /// Natural frequencies `Ω` (rad/s), ascending (N = n_dofs).
    pub omegas: Vec<f64>,
    /// Mode shapes `Φ` (n_dofs × N).
    pub modes: Mat<f64>,
}

impl PlantModes {
    /// Modal analysis of `model` with all mode shapes.
    pub fn new(model: &Model) -> Result<Self> {
        let dofs = model.dofs();
        let plant = modal(model, dofs)?;
        let modes = Mat::<f64>::from_fn(dofs, dofs, |i, k| plant.mode_shapes[k][i]);
        Ok(PlantModes {
            omegas: plant.angular_frequencies,
            modes,
        })
    }

    /// `Φᵀ row`.
    pub fn project(&self, row: &[f64]) -> Vec<f64> {
        project(&self.modes, row)
    }
}

/// `Φᵀ row` for mode shapes `Φ` (n_dofs × N), one entry per mode.
fn project(modes: &Mat<f64>, row: &[f64]) -> Vec<f64> {
    (0..modes.ncols())
        .map(|k| (0..modes.nrows()).map(|i| modes[(i, k)] * row[i]).sum())
        .collect()
}

/// The linear closed loop of one model, law and gain.
#[derive(Debug, Clone)]
pub struct ClosedLoop {
    /// The law.
    pub law: ControlLaw,
    /// The gain `G`.
    pub gain: f64,
    /// `J1` of the model (N·m/V).
    pub actuation_coefficient: f64,
    /// Plant natural frequencies `Ω` (rad/s), ascending (N).
    pub omegas: Vec<f64>,
    /// Mass-normalised plant modes `Φ` (n_dofs × N), columns ascending in frequency.
    pub modes: Mat<f64>,
    /// Modal actuator vector `b = Φᵀ D` (N).
    pub modal_actuator: Vec<f64>,
    /// Modal feedback row `s = Φᵀ r` (N); zeros without control.
    pub modal_feedback: Vec<f64>,
    /// The state matrix `A` (2N × 2N).
    pub state_matrix: Mat<f64>,
    /// Its eigenvalues `λ` (1/s).
    pub eigenvalues: Vec<c64>,
    /// Its eigenvectors `V` (columns).
    pub eigenvectors: Mat<c64>,
    /// `V⁻¹` (its rows are the left eigenvectors `yₖᴴ` with `yₖᴴ vₖ = 1`), when it was
    /// needed: for a symmetric damping block (collocated law or no feedback) the left
    /// eigenvectors follow from the right ones (`Aᵀ = P A P`, `P = diag(I, −I)`) and `None`
    /// is stored.
    pub left_eigenvectors: Option<Mat<c64>>,
    /// Error bound of each eigenvalue (1/s): `|λₖ − λ̃ₖ| ≤ error_bounds[k]` to first order,
    /// `4 κₖ ηₖ` with the condition number `κₖ = ‖yₖ‖‖vₖ‖/|yₖᴴvₖ|` and the backward error
    /// `ηₖ = max(‖A vₖ − λₖ vₖ‖/‖vₖ‖, 2N ε ‖A‖)`.
    pub error_bounds: Vec<f64>,
    /// Eigenvalue condition numbers `κₖ = ‖yₖ‖‖vₖ‖/|yₖᴴvₖ|`.
    pub condition_numbers: Vec<f64>,
    /// The sign of each `Re λₖ`, decided by its error bound or by the structure of the loop.
    pub signs: Vec<Sign>,
    /// How the stability verdict is decided.
    pub basis: VerdictBasis,
    /// Largest eigenpair residual `‖A v − λ v‖ / (‖A‖ ‖v‖)`.
    pub eigen_residual: f64,
    /// `‖A‖_F`.
    pub state_norm: f64,
}

/// The sign of one eigenvalue's real part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Sign {
    /// `Re λ < 0`: certified by the error bound, or by the structure of the loop.
    Negative,
    /// `Re λ = 0` exactly (a loop without feedback: `A` is skew-symmetric).
    Zero,
    /// `Re λ > 0`: certified by the error bound.
    Positive,
    /// `|Re λ̃|` is within its error bound: the numbers cannot decide.
    Undecided,
}

/// How a stability verdict was reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum VerdictBasis {
    /// No feedback (`G = 0` or law `none`): `A` is skew-symmetric, every `Re λ = 0`.
    NoFeedback,
    /// Collocated feedback: `Re λ ≤ 0` exactly, and `Re λ < 0` for all modes iff every
    /// plant mode is observable through the feedback (`bₖ ≠ 0`) and no frequency repeats.
    Structure,
    /// Each eigenvalue's sign from its error bound (non-collocated feedback).
    ErrorBounds,
}

/// The least-damped closed-loop mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LeastDamped {
    /// Its frequency `|Im λ|/2π` (Hz).
    pub frequency_hz: f64,
    /// Its damping ratio `ζ = −Re λ / |λ|` (negative when growing).
    pub damping_ratio: f64,
    /// `Re λ` (1/s).
    pub real_part: f64,
}

/// Stability verdict of a linear loop: one definition, used by every command and study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// All `Re λ < 0` (certified): every disturbance decays.
    AsymptoticallyStable,
    /// `Re λ ≤ 0` with some `Re λ = 0` exactly (no feedback, or a collocated loop with a
    /// plant mode the feedback cannot see): nothing grows, something never decays.
    Marginal,
    /// Some `Re λ > 0` (certified): the loop drives a mode unstable.
    Unstable,
    /// No eigenvalue is certified positive, but some `|Re λ|` is within its error bound.
    Undecided,
}

/// Closed-loop eigenvalues and what they say.
#[derive(Debug, Clone, Serialize)]
pub struct Stability {
    /// Eigenvalues `[Re λ, Im λ]` (1/s), sorted by `|Im λ|` then `Re λ`.
    pub eigenvalues: Vec<[f64; 2]>,
    /// Largest real part (1/s).
    pub max_real_part: f64,
    /// Its error bound (1/s).
    pub max_real_part_error: f64,
    /// `true` only for an asymptotically stable loop.
    pub stable: bool,
    /// The verdict.
    pub verdict: Verdict,
    /// The mode with the smallest damping ratio.
    pub least_damped: LeastDamped,
    /// The mode with the largest real part.
    pub least_stable: LeastDamped,
    /// Largest eigenpair residual (see [`ClosedLoop::eigen_residual`]).
    pub eigen_residual: f64,
    /// How the verdict was decided.
    pub basis: VerdictBasis,
    /// Error bound of each eigenvalue in `eigenvalues`' order (1/s).
    pub error_bounds: Vec<f64>,
    /// Sign of each `Re λ` in `eigenvalues`' order.
    pub signs: Vec<Sign>,
    /// Growing modes `[Re λ, Im λ]` with `Im λ ≥ 0` (certified `Re λ > 0`), ascending in
    /// frequency.
    pub growing_modes: Vec<[f64; 2]>,
    /// Number of eigenvalues whose sign the numbers cannot decide.
    pub undecided_modes: usize,
}

impl Stability {
    /// The verdict in words, with the reason when it is not a plain "stable".
    pub fn describe(&self) -> String {
        match self.verdict {
            Verdict::AsymptoticallyStable => "asymptotically stable".into(),
            Verdict::Marginal => "marginally stable (some mode never decays)".into(),
            Verdict::Unstable => format!("UNSTABLE ({} growing modes)", self.growing_modes.len()),
            Verdict::Undecided => format!(
                "undecided: {} eigenvalues have |Re lambda| within their error bound",
                self.undecided_modes
            ),
        }
    }
}

impl ClosedLoop {
    /// Builds and eigen-decomposes the loop of `model` under `law` with gain `gain ≥ 0`.
    pub fn new(model: &Model, law: ControlLaw, gain: f64) -> Result<Self> {
        Self::with_plant(model, &PlantModes::new(model)?, law, gain)
    }

    /// As [`new`](Self::new), reusing the plant modes of `model`.
    pub fn with_plant(
        model: &Model,
        plant: &PlantModes,
        law: ControlLaw,
        gain: f64,
    ) -> Result<Self> {
        let n_modes = plant.omegas.len();
        let omegas = plant.omegas.clone();
        let modes = plant.modes.clone();
        let modal_actuator = plant.project(&model.actuator);
        let modal_feedback = match law.feedback_row(model) {
            Some(row) => plant.project(&row),
            None => vec![0.0; n_modes],
        };
        let j1 = model.section.actuation_coefficient;
        let damping = gain * j1 * j1;
        let size = 2 * n_modes;
        let state_matrix =
            Mat::<f64>::from_fn(size, size, |i, j| match (i < n_modes, j < n_modes) {
                (true, false) if j - n_modes == i => omegas[i],
                (false, true) if i - n_modes == j => -omegas[j],
                (false, false) => {
                    -damping * modal_actuator[i - n_modes] * modal_feedback[j - n_modes]
                }
                _ => 0.0,
            });
        let eigen =
            faer::linalg::solvers::Eigen::new_from_real(state_matrix.as_ref()).map_err(|e| {
                Error::Numerical {
                    stage: "closed-loop eigen-decomposition",
                    detail: format!("{e:?}"),
                }
            })?;
        let eigenvectors = eigen.U().to_owned();
        let eigenvalues: Vec<c64> = (0..size).map(|k| eigen.S()[k]).collect();
        let state_norm = state_matrix.norm_l2();
        // Residuals with the structure of A (diagonal blocks Ω and rank-one Ĉ): O(N²).
        let mut eigen_residual: f64 = 0.0;
        let mut backward_errors = vec![0.0; size];
        for k in 0..size {
            let v = |i: usize| eigenvectors[(i, k)];
            let sy: c64 = (0..n_modes)
                .map(|j| v(n_modes + j) * modal_feedback[j])
                .sum();
            let mut residual = 0.0;
            let mut norm_v = 0.0;
            for i in 0..n_modes {
                let top = v(n_modes + i) * omegas[i] - eigenvalues[k] * v(i);
                let bottom = -v(i) * omegas[i]
                    - sy * (damping * modal_actuator[i])
                    - eigenvalues[k] * v(n_modes + i);
                residual += top.norm_sqr() + bottom.norm_sqr();
                norm_v += v(i).norm_sqr() + v(n_modes + i).norm_sqr();
            }
            backward_errors[k] = residual.sqrt() / norm_v.sqrt();
            eigen_residual = eigen_residual.max(residual.sqrt() / (state_norm * norm_v.sqrt()));
        }
        if eigen_residual.is_nan() || eigen_residual > EIGEN_RESIDUAL_TOLERANCE {
            return Err(Error::Numerical {
                stage: "closed-loop eigen-decomposition",
                detail: format!(
                    "eigenpair residual {eigen_residual:.2e} exceeds {EIGEN_RESIDUAL_TOLERANCE:.0e}"
                ),
            });
        }
        // Left eigenvectors and first-order error bounds: |δλ| ≤ κ η.
        let no_feedback = damping == 0.0 || modal_feedback.iter().all(|x| *x == 0.0);
        let symmetric_damping = no_feedback || collocated(&modal_actuator, &modal_feedback);
        let floor = size as f64 * f64::EPSILON * state_norm;
        let (left_eigenvectors, conditions) = if symmetric_damping {
            // Aᵀ = P A P with P = diag(I, −I) when Ĉ is symmetric, so the left eigenvector
            // of λ is y = P v̄ and κ = ‖v‖² / |vᵀ P v|: O(N) per eigenvalue, no inverse.
            let conditions = (0..size)
                .map(|k| {
                    let (mut xx, mut xpx) = (0.0, c64::new(0.0, 0.0));
                    for i in 0..size {
                        let x = eigenvectors[(i, k)];
                        xx += x.norm_sqr();
                        xpx += if i < n_modes { x * x } else { -(x * x) };
                    }
                    xx / xpx.norm()
                })
                .collect::<Vec<f64>>();
            (None, conditions)
        } else {
            let inverse = eigenvectors.partial_piv_lu().inverse();
            let conditions = (0..size)
                .map(|k| {
                    let (mut xx, mut yy, mut yx) = (0.0, 0.0, c64::new(0.0, 0.0));
                    for i in 0..size {
                        xx += eigenvectors[(i, k)].norm_sqr();
                        yy += inverse[(k, i)].norm_sqr();
                        yx += inverse[(k, i)] * eigenvectors[(i, k)];
                    }
                    (xx * yy).sqrt() / yx.norm()
                })
                .collect::<Vec<f64>>();
            (Some(inverse), conditions)
        };
        let error_bounds: Vec<f64> = conditions
            .iter()
            .zip(&backward_errors)
            .map(|(condition, eta)| ERROR_BOUND_SAFETY * condition * eta.max(floor))
            .collect();
        if error_bounds.iter().any(|b| !b.is_finite()) {
            return Err(Error::Numerical {
                stage: "closed-loop eigen-decomposition",
                detail: format!(
                    "eigenvalue condition numbers are not finite at G = {gain:e} (defective \
                     state matrix)"
                ),
            });
        }
        let dissipative = !no_feedback && damping > 0.0 && symmetric_damping;
        let signs: Vec<Sign> = eigenvalues
            .iter()
            .zip(&error_bounds)
            .map(|(l, bound)| {
                if no_feedback {
                    Sign::Zero
                } else if l.re < -bound {
                    Sign::Negative
                } else if l.re > *bound {
                    Sign::Positive
                } else {
                    Sign::Undecided
                }
            })
            .collect();
        if dissipative {
            if let Some(k) = (0..size).find(|&k| signs[k] == Sign::Positive) {
                return Err(Error::Numerical {
                    stage: "closed-loop eigen-decomposition",
                    detail: format!(
                        "Re λ = {:e} 1/s (error bound {:e}) for a collocated, dissipative \
                         loop at G = {gain:e}: the eigenvalues have lost their accuracy",
                        eigenvalues[k].re, error_bounds[k]
                    ),
                });
            }
        }
        let basis = if no_feedback {
            VerdictBasis::NoFeedback
        } else if dissipative {
            VerdictBasis::Structure
        } else {
            VerdictBasis::ErrorBounds
        };
        Ok(ClosedLoop {
            law,
            gain,
            actuation_coefficient: j1,
            omegas,
            modes,
            modal_actuator,
            modal_feedback,
            state_matrix,
            eigenvalues,
            eigenvectors,
            left_eigenvectors,
            error_bounds,
            condition_numbers: conditions,
            signs,
            basis,
            eigen_residual,
            state_norm,
        })
    }

    /// For a dissipative loop: whether every plant mode is observable through the feedback
    /// (`|bₖ| > OBSERVABILITY_TOLERANCE ‖b‖`) and no plant frequency repeats, i.e. (Hautus
    /// test on the undamped modes) whether `Re λ < 0` for every closed-loop eigenvalue.
    fn every_mode_damped(&self) -> bool {
        let b = &self.modal_actuator;
        let norm = b.iter().map(|x| x * x).sum::<f64>().sqrt();
        let observable = b.iter().all(|x| x.abs() > OBSERVABILITY_TOLERANCE * norm);
        let distinct = self
            .omegas
            .windows(2)
            .all(|w| w[1] - w[0] > REPEATED_FREQUENCY_TOLERANCE * w[1]);
        observable && distinct
    }

    /// The exponents to use for the outputs: `λₖ`, with `Re λₖ` set to 0 where a dissipative
    /// loop's computed value is not certified negative (the structure gives `Re λ ≤ 0`, so
    /// the component is then bounded, never growing), and to the smallest positive value
    /// where a non-dissipative loop's sign is undecided (it may grow: no settling can be
    /// certified).
    fn output_rate(&self, k: usize) -> c64 {
        let lambda = self.eigenvalues[k];
        match (self.signs[k], self.dissipative()) {
            (Sign::Zero, _) | (Sign::Undecided, true) => c64::new(0.0, lambda.im),
            (Sign::Undecided, false) => c64::new(lambda.re.max(f64::MIN_POSITIVE), lambda.im),
            _ => lambda,
        }
    }

    /// Number of plant modes `N`.
    pub fn modes_count(&self) -> usize {
        self.omegas.len()
    }

    /// The scaled modal state `z = [Ω Φᵀ M Δ; Φᵀ M Δ′]` of physical `Δ`, `Δ′`.
    pub fn modal_state(&self, model: &Model, displacement: &[f64], velocity: &[f64]) -> Vec<f64> {
        let q = project(
            &self.modes,
            &crate::linalg::matvec(model.mass.as_ref(), displacement),
        );
        let qd = project(
            &self.modes,
            &crate::linalg::matvec(model.mass.as_ref(), velocity),
        );
        q.iter()
            .zip(&self.omegas)
            .map(|(q, w)| w * q)
            .chain(qd)
            .collect()
    }

    /// Physical `(Δ, Δ′)` of a modal state `z`.
    pub fn physical_state(&self, z: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = self.modes_count();
        let dofs = self.modes.nrows();
        let mut displacement = vec![0.0; dofs];
        let mut velocity = vec![0.0; dofs];
        for k in 0..n {
            let q = z[k] / self.omegas[k];
            for i in 0..dofs {
                displacement[i] += self.modes[(i, k)] * q;
                velocity[i] += self.modes[(i, k)] * z[n + k];
            }
        }
        (displacement, velocity)
    }

    /// Output vector `h` (2N) with `row · Δ = h · z`.
    pub fn displacement_output(&self, row: &[f64]) -> Vec<f64> {
        let n = self.modes_count();
        let mut h = vec![0.0; 2 * n];
        for (k, p) in project(&self.modes, row).into_iter().enumerate() {
            h[k] = p / self.omegas[k];
        }
        h
    }

    /// Output vector `h` (2N) with `row · Δ′ = h · z`.
    pub fn rate_output(&self, row: &[f64]) -> Vec<f64> {
        let mut h = vec![0.0; self.modes_count()];
        h.extend(project(&self.modes, row));
        h
    }

    /// Output vector of the actuator voltage `V = −G J1 (s · z₂)` (V).
    pub fn voltage_output(&self) -> Vec<f64> {
        let n = self.modes_count();
        let mut h = vec![0.0; 2 * n];
        let g = -self.gain * self.actuation_coefficient;
        for k in 0..n {
            h[n + k] = g * self.modal_feedback[k];
        }
        h
    }

    /// Modal coordinates `c = V⁻¹ z₀` of an initial state, and the relative reconstruction
    /// error `‖V c − z₀‖ / ‖z₀‖` (large only for a nearly defective `A`).
    pub fn initial_coordinates(&self, z0: &[f64]) -> (Vec<c64>, f64) {
        let size = z0.len();
        let c: Vec<c64> = match &self.left_eigenvectors {
            Some(inverse) => (0..size)
                .map(|k| (0..size).map(|i| inverse[(k, i)] * z0[i]).sum())
                .collect(),
            None => {
                let mut rhs = Mat::<c64>::from_fn(size, 1, |i, _| c64::new(z0[i], 0.0));
                self.eigenvectors
                    .partial_piv_lu()
                    .solve_in_place(rhs.as_mut());
                (0..size).map(|i| rhs[(i, 0)]).collect()
            }
        };
        let mut error = 0.0;
        for i in 0..size {
            let mut v = c64::new(0.0, 0.0);
            for k in 0..size {
                v += self.eigenvectors[(i, k)] * c[k];
            }
            error += (v - c64::new(z0[i], 0.0)).norm_sqr();
        }
        let norm = z0.iter().map(|x| x * x).sum::<f64>().sqrt();
        (c, error.sqrt() / norm.max(f64::MIN_POSITIVE))
    }

    /// The exact output `h · z(t)` for initial coordinates `c`, as a sum of exponentials.
    ///
    /// The signal is real, so the eigenvalues come in conjugate pairs with conjugate
    /// amplitudes: each pair is kept once, `2 Re(a e^{λt})` for `Im λ > 0`, halving the work
    /// of every later evaluation.
    pub fn output(&self, h: &[f64], c: &[c64]) -> ExponentialSum {
        let size = h.len();
        let mut amplitudes = Vec::with_capacity(size / 2 + 1);
        let mut rates = Vec::with_capacity(size / 2 + 1);
        for (k, weight) in self.pair_representatives() {
            let mut hv = c64::new(0.0, 0.0);
            for i in 0..size {
                hv += self.eigenvectors[(i, k)] * h[i];
            }
            amplitudes.push(hv * c[k] * weight);
            rates.push(self.output_rate(k));
        }
        ExponentialSum { amplitudes, rates }
    }

    /// The eigenvalues that stand for their conjugate pairs, `(k, weight)` with `Im λₖ ≥ 0`
    /// and weight 2 for a pair (`2 Re(a e^{λt})`), 1 for a real eigenvalue: the order of the
    /// components of every [`output`](Self::output).
    pub fn pair_representatives(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.eigenvalues
            .iter()
            .enumerate()
            .filter(|(_, l)| l.im >= 0.0)
            .map(|(k, l)| (k, if l.im > 0.0 { 2.0 } else { 1.0 }))
    }

    /// Whether `A + Aᵀ ⪯ 0` holds exactly (collocated feedback with `G > 0`): then
    /// `Re λ ≤ 0` for every eigenvalue, whatever the rounding.
    pub fn dissipative(&self) -> bool {
        self.basis == VerdictBasis::Structure
    }

    /// A first-order bound of how far the eigenvalue errors can move an output `y` of
    /// [`output`](Self::output) anywhere on `[0, window]`:
    ///
    /// ```text
    /// |δy(t)| ≤ Σₖ |aₖ| δλₖ t e^{Re λₖ t} ≤ Σₖ |aₖ| δλₖ min(T, 1/(e |Re λₖ|))
    /// ```
    ///
    /// with `δλₖ` the [`error_bounds`](Self::error_bounds) (`y` must come from `output`).
    pub fn output_error(&self, y: &ExponentialSum, window: f64) -> f64 {
        let bounds = self
            .pair_representatives()
            .map(|(k, _)| self.error_bounds[k]);
        y.amplitudes
            .iter()
            .zip(&y.rates)
            .zip(bounds)
            .map(|((a, l), bound)| {
                let exposure = if l.re < 0.0 {
                    window.min(1.0 / (std::f64::consts::E * -l.re))
                } else {
                    window * (l.re * window).exp()
                };
                a.norm() * bound * exposure
            })
            .sum()
    }

    /// The state `z(t) = Σ vₖ cₖ e^{λₖ t}` (real part).
    pub fn state_at(&self, c: &[c64], t: f64) -> Vec<f64> {
        let size = c.len();
        let weights: Vec<c64> = (0..size)
            .map(|k| c[k] * (self.eigenvalues[k] * t).exp())
            .collect();
        (0..size)
            .map(|i| {
                (0..size)
                    .map(|k| (self.eigenvectors[(i, k)] * weights[k]).re)
                    .sum()
            })
            .collect()
    }

    /// `F(t) = ½ ‖z(t)‖²` (J), conjugate pairs summed once.
    pub fn energy_at(&self, c: &[c64], t: f64) -> f64 {
        let size = c.len();
        let mut z = vec![0.0; size];
        for (k, weight) in self.pair_representatives() {
            let w = c[k] * (self.eigenvalues[k] * t).exp() * weight;
            for (i, zi) in z.iter_mut().enumerate() {
                *zi += (self.eigenvectors[(i, k)] * w).re;
            }
        }
        0.5 * z.iter().map(|x| x * x).sum::<f64>()
    }

    /// Stability from the eigenvalues and their certified signs.
    pub fn stability(&self) -> Stability {
        let mut order: Vec<usize> = (0..self.eigenvalues.len()).collect();
        let key = |k: usize| self.eigenvalues[k];
        order.sort_by(|&a, &b| {
            key(a)
                .im
                .abs()
                .total_cmp(&key(b).im.abs())
                .then(key(a).re.total_cmp(&key(b).re))
        });
        let eigenvalues: Vec<[f64; 2]> = order.iter().map(|&k| [key(k).re, key(k).im]).collect();
        let error_bounds: Vec<f64> = order.iter().map(|&k| self.error_bounds[k]).collect();
        let signs: Vec<Sign> = order.iter().map(|&k| self.signs[k]).collect();
        let describe = |l: &c64| LeastDamped {
            frequency_hz: l.im.abs() / (2.0 * std::f64::consts::PI),
            damping_ratio: -l.re / l.norm(),
            real_part: l.re,
        };
        let least_stable = self
            .eigenvalues
            .iter()
            .max_by(|a, b| a.re.total_cmp(&b.re))
            .map(describe)
            .expect("at least one eigenvalue");
        let least_damped = self
            .eigenvalues
            .iter()
            .map(describe)
            .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
            .expect("at least one eigenvalue");
        let growing_modes: Vec<[f64; 2]> = eigenvalues
            .iter()
            .zip(&signs)
            .filter(|(l, s)| **s == Sign::Positive && l[1] >= 0.0)
            .map(|(l, _)| *l)
            .collect();
        let undecided_modes = signs.iter().filter(|s| **s == Sign::Undecided).count();
        let verdict = match self.basis {
            VerdictBasis::NoFeedback => Verdict::Marginal,
            VerdictBasis::Structure => {
                if undecided_modes == 0 || self.every_mode_damped() {
                    Verdict::AsymptoticallyStable
                } else if self.modal_actuator.iter().all(|x| x.abs() > 0.0) {
                    // Some |bₖ| or frequency gap at the round-off level: cannot decide.
                    Verdict::Undecided
                } else {
                    Verdict::Marginal
                }
            }
            VerdictBasis::ErrorBounds => {
                if !growing_modes.is_empty() {
                    Verdict::Unstable
                } else if undecided_modes > 0 {
                    Verdict::Undecided
                } else {
                    Verdict::AsymptoticallyStable
                }
            }
        };
        let max_real_part_error = self
            .eigenvalues
            .iter()
            .zip(&self.error_bounds)
            .max_by(|a, b| a.0.re.total_cmp(&b.0.re))
            .map_or(0.0, |(_, bound)| *bound);
        Stability {
            eigenvalues,
            max_real_part: least_stable.real_part,
            max_real_part_error,
            stable: verdict == Verdict::AsymptoticallyStable,
            verdict,
            least_damped,
            least_stable,
            eigen_residual: self.eigen_residual,
            basis: self.basis,
            error_bounds,
            signs,
            growing_modes,
            undecided_modes,
        }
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
