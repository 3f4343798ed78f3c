//! The linear closed loop in mass-normalised modal coordinates: its eigenvalues, their
//! certified signs, and its exact outputs.
//!
//! With all `N = 2n` plant modes `Δ = Φ q` (`ΦᵀMΦ = I`, `ΦᵀKΦ = Ω²`,
//! [`crate::analysis::plant_modes`]) and the feedback `V = −G J1 (r · Δ′)`
//! ([`crate::control`]), the loop `M Δ″ + G J1² D rᵀ Δ′ + K Δ = 0` becomes, with the scaled
//! state `z = [Ω q; q′]`,
//!
//! ```text
//! z′ = A z,   A = [  0    Ω ]  = S + u vᵀ,   u = [0; −g b],  v = [0; s],  g = G J1²,
//!                 [ −Ω   −Ĉ ]                 Ĉ = g b sᵀ,  b = Φᵀ D,  s = Φᵀ r
//! F = ½ Δ′ᵀ M Δ′ + ½ Δᵀ K Δ = ½ ‖z‖²,    dF/dt = −z₂ᵀ Ĉ z₂
//! ```
//!
//! an exact change of variables (no modal truncation), whose scaling keeps every entry a
//! frequency or a modal damping term (no balancing is needed). Two routes solve it:
//!
//! - **structured** (the default, [`Route::Structured`]): the eigenvalues are the roots of
//!   the secular equation `1 + λ g Σ bₖ sₖ/(λ² + ωₖ²) = 0` ([`crate::numeric::secular`]),
//!   O(N²) per gain, each enclosed in a certified disk. No eigenvector is formed: by the
//!   Sherman–Morrison formula the Laplace transform of an output `y = h·z` is
//!   ```text
//!   Y(λ) = hᵀ(λ − A)⁻¹ z₀ = P_h(λ) + Q_h(λ) R(λ) / f(λ)
//!   Q_h(λ) = hᵀ(λ − S)⁻¹u = −g Σₖ bₖ (h₁ₖ ωₖ + h₂ₖ λ)/(λ² + ωₖ²)
//!   R(λ)   = vᵀ(λ − S)⁻¹z₀ = Σₖ sₖ (−ωₖ z₁ₖ + λ z₂ₖ)/(λ² + ωₖ²)
//!   ```
//!   (`P_h = hᵀ(λ − S)⁻¹z₀` has only the plant poles, which cancel), so the amplitude of
//!   `e^{λⱼt}` in `y` is the residue `Q_h(λⱼ) R(λⱼ)/f′(λⱼ)`: O(N) per mode and output. A
//!   deflated mode (`bₖ sₖ = 0`, `λ = ±iωₖ` exactly) has the residue of `P_h` and of the
//!   factor that keeps its pole.
//! - **dense** ([`Route::Dense`]): faer's real nonsymmetric eigen-decomposition of `A`,
//!   O(N³) per gain, eigenvalue errors bounded to first order by `4 κ η` — the check of the
//!   structured route.
//!
//! A beam of several actuator channels ([`crate::model::Channel`]) has decentralised
//! feedback `V_j = −G_j J1_j (r_j · Δ′)`: the damping block is `Σ_j g_j b_j s_jᵀ` of rank m
//! ([`ClosedLoop::channels`]), and the loop always takes the dense route
//! ([`Route::for_channels`]): the secular equation above is that of a rank-one feedback.
//! With every channel collocated the loop is dissipative, `dF/dt = −Σ_j g_j (b_j·z₂)²`.

use faer::linalg::solvers::DenseSolveCore;
use faer::{c64, Mat};
use serde::Serialize;

use crate::analysis::plant_modes::PlantModes;
use crate::analysis::regularised::{self, Filter, LoopData, RegularisedLoop};
use crate::control::ControlLaw;
use crate::dynamics::Amplifier;
use crate::error::{Error, Result};
use crate::model::Model;
use crate::numeric::exponential_sum::ExponentialSum;
use crate::numeric::secular::{self, secular_roots_with, Root, SecularRoots};

// (Transitional: `Route` lives in `analysis::options`; this path is kept until the
// study's files are moved, then removed.)
#[doc(hidden)]
pub use crate::analysis::options::Route;

/// Largest accepted eigenpair residual `‖A v − λ v‖ / (‖A‖ ‖v‖)`.
const EIGEN_RESIDUAL_TOLERANCE: f64 = 1e-10;

/// Safety factor on the first-order eigenvalue error bound `κₖ ηₖ` of the dense route (it
/// covers the second-order term and the rounding in the residual and in `V⁻¹`).
const ERROR_BOUND_SAFETY: f64 = 4.0;

/// Modal actuator entries `|bₖ|` at or below this fraction of `‖b‖` count as zero when the
/// observability of a collocated loop is decided (the round-off level of `Φᵀ D`, with a wide
/// margin).
const OBSERVABILITY_TOLERANCE: f64 = 1e-10;

/// Relative gap `(Ωₖ₊₁ − Ωₖ)/Ωₖ₊₁` below which two plant frequencies count as repeated.
const REPEATED_FREQUENCY_TOLERANCE: f64 = 1e-10;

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

/// One actuator channel of a loop of several channels (decentralised collocated rate
/// feedback, `V_j = −G_j J1_j (r_j · Δ′)`).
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

    /// The scale `σ_j = √(ω_c g_j)` of this channel's filter states behind `amplifier`
    /// (the applied moment is `J1_j V_j = σ_j x_{j,1}`, [`crate::analysis::regularised`]).
    pub fn filter_scale(&self, amplifier: &Amplifier) -> f64 {
        (amplifier.angular_cutoff() * self.damping()).sqrt()
    }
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
    /// Modal actuator vector `b = Φᵀ D` (N).
    pub modal_actuator: Vec<f64>,
    /// Modal feedback row `s = Φᵀ r` (N); zeros without control.
    pub modal_feedback: Vec<f64>,
    /// Every channel of a loop of several (empty for one channel, which `gain`,
    /// `actuation_coefficient`, `modal_actuator` and `modal_feedback` describe): the
    /// damping block is `Σ_j g_j b_j s_jᵀ` (dense route).
    pub channels: Vec<LoopChannel>,
    /// How it was solved.
    pub route: Route,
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
    /// The dense decomposition (dense route only).
    pub dense: Option<DenseLoop>,
    /// The roots in pole-offset form (structured route only), in `eigenvalues`' order.
    roots: Option<Vec<Root>>,
    /// Structural damping ratio of each plant mode (zeros: the paper's undamped beam).
    pub damping_ratios: Vec<f64>,
    /// The amplifier's low-pass (`None`: instantaneous).
    pub amplifier: Option<Amplifier>,
    /// The regularised loop's roots and explicit eigenvectors (structured route of a loop
    /// with damping or a filter, [`crate::analysis::regularised`]).
    regularised: Option<RegularisedLoop>,
}

/// The modal coordinates of an initial state `z₀`, in the form the route needs:
/// `weights[k] = cₖ` with `z₀ = Σ vₖ cₖ` (dense), or the residue factor
/// `R(λₖ)/f′(λₖ)` of each eigenvalue (structured; for a deflated mode the factor of
/// its kept pole).
#[derive(Debug, Clone)]
pub struct Coordinates {
    /// One per eigenvalue.
    pub weights: Vec<c64>,
    /// Structured route, deflated modes with `sₖ = 0`: `R(iωₖ)/f(iωₖ)`.
    extra: Vec<c64>,
    /// The initial state.
    z0: Vec<f64>,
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
                "undecided: {} eigenvalues have |Re lambda| within their error bound (or, \
                 under collocated feedback, at the round-off level of a mode's coupling)",
                self.undecided_modes
            ),
        }
    }
}

impl ClosedLoop {
    /// Builds and solves the loop of `model` under `law` with gain `gain ≥ 0` (structured
    /// route).
    pub fn new(model: &Model, law: ControlLaw, gain: f64) -> Result<Self> {
        Self::with_plant(model, &PlantModes::new(model)?, law, gain)
    }

    /// As [`new`](Self::new), reusing the plant modes of `model` (structured route).
    pub fn with_plant(
        model: &Model,
        plant: &PlantModes,
        law: ControlLaw,
        gain: f64,
    ) -> Result<Self> {
        Self::with_route(model, plant, law, gain, Route::Structured)
    }

    /// As [`with_plant`](Self::with_plant) on the given route ([`Route::Dense`] needs
    /// [`PlantModes::with_shapes`]).
    pub fn with_route(
        model: &Model,
        plant: &PlantModes,
        law: ControlLaw,
        gain: f64,
        route: Route,
    ) -> Result<Self> {
        let j1 = model.section.actuation_coefficient;
        if !(gain.is_finite() && gain >= 0.0) {
            return Err(Error::invalid("control.gain", "must be finite and ≥ 0"));
        }
        match Route::for_channels(route, 1 + plant.other_channels.len()) {
            Route::Structured if plant.regularised() => {
                Self::regularised(plant, law, gain, j1, true, None)
            }
            Route::Structured => Self::structured(plant, law, gain, j1, true, None),
            Route::Dense if plant.shapes.is_none() => Err(Error::Numerical {
                stage: "closed-loop eigen-decomposition",
                detail: "the dense route needs the plant mode shapes (PlantModes::with_shapes)"
                    .into(),
            }),
            Route::Dense => Self::dense(plant, law, gain, j1),
        }
    }

    /// [`with_route`](Self::with_route) for a search over gains:
    ///
    /// - `certified = false`: an uncertified estimate, for a search that certifies its
    ///   answer afterwards (structured route: no enclosures, no residuals or condition
    ///   numbers; the error bounds are 0 and the signs those of the computed real parts).
    ///   The dense route is always the dense route.
    /// - `previous`: the same loop at another gain, whose roots start the Newton iteration
    ///   (the same result, found faster).
    pub fn continued(
        model: &Model,
        plant: &PlantModes,
        law: ControlLaw,
        gain: f64,
        route: Route,
        certified: bool,
        previous: Option<&ClosedLoop>,
    ) -> Result<Self> {
        match Route::for_channels(route, 1 + plant.other_channels.len()) {
            Route::Structured if plant.regularised() => {
                let j1 = model.section.actuation_coefficient;
                let hint = previous.and_then(|p| {
                    let g = p.gain * p.actuation_coefficient * p.actuation_coefficient;
                    p.regularised.as_ref().map(|r| (&r.roots[..], g))
                });
                Self::regularised(plant, law, gain, j1, certified, hint)
            }
            Route::Structured => {
                let j1 = model.section.actuation_coefficient;
                let hint = previous.and_then(|p| {
                    let g = p.gain * p.actuation_coefficient * p.actuation_coefficient;
                    p.roots.as_deref().map(|roots| (roots, g))
                });
                Self::structured(plant, law, gain, j1, certified, hint)
            }
            Route::Dense => Self::with_route(model, plant, law, gain, route),
        }
    }

    /// The structured route: certified roots of the secular equation, and per root its
    /// residual and condition number from the explicit eigenvectors
    /// `v = [−Ω D⁻¹ b; −λ D⁻¹ b]`, `y = [Ω D⁻¹ s; −λ D⁻¹ s]` (`D = diag(λ² + ωₖ²)`):
    /// `A v − λ v = [0; b f(λ)]`, `yᵀ v = −f′(λ)/g`.
    fn structured(
        plant: &PlantModes,
        law: ControlLaw,
        gain: f64,
        j1: f64,
        certified: bool,
        hint: Option<(&[Root], f64)>,
    ) -> Result<Self> {
        use rayon::prelude::*;
        let omegas = plant.omegas.clone();
        let modal_actuator = plant.actuator.clone();
        let modal_feedback = plant.feedback(law);
        let damping = gain * j1 * j1;
        let found = secular_roots_with(
            &omegas,
            &modal_actuator,
            &modal_feedback,
            damping,
            certified,
            hint,
        );
        let SecularRoots { roots, radii, .. } = found?;
        let norm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
        let (b_norm, s_norm) = (norm(&modal_actuator), norm(&modal_feedback));
        let state_norm = (2.0 * omegas.iter().map(|w| w * w).sum::<f64>()
            + (damping * b_norm * s_norm).powi(2))
        .sqrt();
        let diagnose = |root: &Root| -> (f64, f64) {
            if root.deflated {
                return (0.0, 1.0);
            }
            let lambda = root.value();
            let l2 = lambda.norm_sqr();
            let e = root.square_offset();
            let (mut vv, mut yy) = (0.0, 0.0);
            let mut sum = c64::new(0.0, 0.0);
            let mut derivative = c64::new(0.0, 0.0);
            for k in 0..omegas.len() {
                let (b, s) = (modal_actuator[k], modal_feedback[k]);
                if b == 0.0 && s == 0.0 {
                    continue;
                }
                let d = root.square_plus(e, omegas[k]);
                let inv = fast_inverse(d);
                let size = (l2 + omegas[k] * omegas[k]) * inv.norm_sqr();
                vv += b * b * size;
                yy += s * s * size;
                let t = inv * (damping * b * s);
                sum += t;
                derivative += t - t * inv * lambda * lambda * 2.0;
            }
            let f = c64::new(1.0, 0.0) + lambda * sum;
            let residual = b_norm * f.norm() / (state_norm * vv.sqrt());
            let condition = (vv * yy).sqrt() * damping / derivative.norm();
            (residual, condition)
        };
        let diagnostics: Vec<(f64, f64)> = if !certified {
            vec![(0.0, f64::NAN); roots.len()]
        } else if roots.len() >= 256 {
            roots.par_iter().map(diagnose).collect()
        } else {
            roots.iter().map(diagnose).collect()
        };
        let eigen_residual = diagnostics.iter().map(|d| d.0).fold(0.0, f64::max);
        if eigen_residual.is_nan() || eigen_residual > EIGEN_RESIDUAL_TOLERANCE {
            return Err(Error::EigenResidual {
                stage: "closed-loop eigenvalues (secular equation)",
                residual: eigen_residual,
                tolerance: EIGEN_RESIDUAL_TOLERANCE,
            });
        }
        let eigenvalues: Vec<c64> = roots.iter().map(Root::value).collect();
        let deflated: Vec<bool> = roots.iter().map(|r| r.deflated).collect();
        let structure = LoopStructure::of(plant, &modal_feedback, damping);
        let (signs, basis) = decide_signs(&eigenvalues, &radii, &deflated, structure, gain)?;
        Ok(ClosedLoop {
            law,
            gain,
            actuation_coefficient: j1,
            omegas,
            modal_actuator,
            modal_feedback,
            channels: Vec::new(),
            route: Route::Structured,
            eigenvalues,
            real_part_bounds: radii.clone(),
            error_bounds: radii,
            condition_numbers: diagnostics.iter().map(|d| d.1).collect(),
            signs,
            basis,
            eigen_residual,
            state_norm,
            certified,
            dense: None,
            roots: Some(roots),
            damping_ratios: plant.damping_ratios.clone(),
            amplifier: None,
            regularised: None,
        })
    }

    /// The structured route of a loop with damping or an amplifier filter: certified
    /// roots of the general secular equation and explicit eigenvectors
    /// ([`crate::analysis::regularised`]), O(N²) per gain.
    fn regularised(
        plant: &PlantModes,
        law: ControlLaw,
        gain: f64,
        j1: f64,
        certified: bool,
        hint: Option<(&[regularised::PoleRoot], f64)>,
    ) -> Result<Self> {
        use rayon::prelude::*;
        let omegas = plant.omegas.clone();
        let modal_actuator = plant.actuator.clone();
        let modal_feedback = plant.feedback(law);
        let g = gain * j1 * j1;
        let data = loop_data(plant, &modal_feedback, g)?;
        let solved = regularised::solve(data, certified, hint)?;
        let count = solved.roots.len();
        let eigenvalues: Vec<c64> = (0..count).map(|k| solved.eigenvalue(k)).collect();
        let state_norm = regularised_state_norm(&solved.data);
        let diagnose = |k: usize| -> (f64, f64) {
            let (_, condition, vv) = solved.coordinate(k, &[]);
            (solved.residual(k, vv) / state_norm, condition)
        };
        let diagnostics: Vec<(f64, f64)> = if !certified {
            vec![(0.0, f64::NAN); count]
        } else if count >= 256 {
            (0..count).into_par_iter().map(diagnose).collect()
        } else {
            (0..count).map(diagnose).collect()
        };
        let eigen_residual = diagnostics.iter().map(|d| d.0).fold(0.0, f64::max);
        if eigen_residual.is_nan() || eigen_residual > EIGEN_RESIDUAL_TOLERANCE {
            return Err(Error::EigenResidual {
                stage: regularised::STAGE,
                residual: eigen_residual,
                tolerance: EIGEN_RESIDUAL_TOLERANCE,
            });
        }
        let exact: Vec<bool> = solved
            .roots
            .iter()
            .zip(&eigenvalues)
            .map(|(r, l)| r.exact && l.re == 0.0)
            .collect();
        let error_bounds: Vec<f64> = (0..count).map(|k| solved.error_bound(k)).collect();
        let sign_bounds: Vec<f64> = (0..count).map(|k| solved.real_part_bound(k)).collect();
        let structure = LoopStructure::of(plant, &modal_feedback, g);
        let (signs, basis) = decide_signs(&eigenvalues, &sign_bounds, &exact, structure, gain)?;
        Ok(ClosedLoop {
            law,
            gain,
            actuation_coefficient: j1,
            omegas,
            modal_actuator,
            modal_feedback,
            channels: Vec::new(),
            route: Route::Structured,
            eigenvalues,
            error_bounds,
            real_part_bounds: sign_bounds,
            condition_numbers: diagnostics.iter().map(|d| d.1).collect(),
            signs,
            basis,
            eigen_residual,
            state_norm,
            certified,
            dense: None,
            roots: None,
            damping_ratios: plant.damping_ratios.clone(),
            amplifier: plant.amplifier,
            regularised: Some(solved),
        })
    }

    /// The dense route: eigen-decomposition of the 2N × 2N state matrix.
    fn dense(plant: &PlantModes, law: ControlLaw, gain: f64, j1: f64) -> Result<Self> {
        let n_modes = plant.omegas.len();
        let omegas = plant.omegas.clone();
        let modal_actuator = plant.actuator.clone();
        let modal_feedback = plant.feedback(law);
        let damping = gain * j1 * j1;
        let channels = loop_channels(plant, law, gain, j1)?;
        let regularised_data = if plant.regularised() && channels.is_empty() {
            Some(loop_data(plant, &modal_feedback, damping)?)
        } else {
            None
        };
        let size = match &regularised_data {
            Some(data) => data.state_size(),
            None if !channels.is_empty() => {
                2 * n_modes + channels.len() * plant.amplifier.map_or(0, |a| a.order as usize)
            }
            None => 2 * n_modes,
        };
        let state_matrix = match &regularised_data {
            Some(data) => regularised_state_matrix(data),
            None if !channels.is_empty() => channels_state_matrix(plant, &channels),
            None => Mat::<f64>::from_fn(size, size, |i, j| match (i < n_modes, j < n_modes) {
                (true, false) if j - n_modes == i => omegas[i],
                (false, true) if i - n_modes == j => -omegas[j],
                (false, false) => {
                    -damping * modal_actuator[i - n_modes] * modal_feedback[j - n_modes]
                }
                _ => 0.0,
            }),
        };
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
        // Residuals with the structure of A (diagonal blocks Ω and rank-one Ĉ): O(N²);
        // for a regularised loop, from the product A V (O(N³), as the decomposition).
        let mut eigen_residual: f64 = 0.0;
        let mut backward_errors = vec![0.0; size];
        let general = regularised_data.is_some() || !channels.is_empty();
        if general {
            let complex =
                Mat::<c64>::from_fn(size, size, |i, j| c64::new(state_matrix[(i, j)], 0.0));
            let product = &complex * &eigenvectors;
            for k in 0..size {
                let (mut residual, mut norm_v) = (0.0, 0.0);
                for i in 0..size {
                    residual +=
                        (product[(i, k)] - eigenvectors[(i, k)] * eigenvalues[k]).norm_sqr();
                    norm_v += eigenvectors[(i, k)].norm_sqr();
                }
                backward_errors[k] = residual.sqrt() / norm_v.sqrt();
                eigen_residual = eigen_residual.max(residual.sqrt() / (state_norm * norm_v.sqrt()));
            }
        }
        for k in (0..size).filter(|_| !general) {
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
            return Err(Error::EigenResidual {
                stage: "closed-loop eigen-decomposition",
                residual: eigen_residual,
                tolerance: EIGEN_RESIDUAL_TOLERANCE,
            });
        }
        // Left eigenvectors and first-order error bounds: |δλ| ≤ κ η.
        let structure = if channels.is_empty() {
            LoopStructure::of(plant, &modal_feedback, damping)
        } else {
            LoopStructure::of_channels(plant, &channels)
        };
        let floor = size as f64 * f64::EPSILON * state_norm;
        let (left_eigenvectors, conditions) = if structure.symmetric_damping {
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
            return Err(Error::Defective {
                stage: "closed-loop eigen-decomposition",
                detail: format!("eigenvalue condition numbers are not finite at G = {gain:e}"),
            });
        }
        let (signs, basis) = decide_signs(
            &eigenvalues,
            &error_bounds,
            &vec![false; size],
            structure,
            gain,
        )?;
        Ok(ClosedLoop {
            law,
            gain,
            actuation_coefficient: j1,
            omegas,
            modal_actuator,
            modal_feedback,
            channels,
            route: Route::Dense,
            certified: true,
            eigenvalues,
            dense: Some(DenseLoop {
                state_matrix,
                eigenvectors,
                left_eigenvectors,
            }),
            roots: None,
            damping_ratios: plant.damping_ratios.clone(),
            amplifier: plant.amplifier,
            regularised: None,
            real_part_bounds: error_bounds.clone(),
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
        if self.damping_ratios.iter().all(|z| *z > 0.0) {
            // Positive definite structural damping: dF/dt < 0 for every motion.
            return true;
        }
        // Every mode seen by some channel (for distinct frequencies a mode stays undamped
        // only if every channel's bₖ vanishes).
        let actuators = self.channel_actuators();
        let norms: Vec<f64> = actuators
            .iter()
            .map(|b| b.iter().map(|x| x * x).sum::<f64>().sqrt())
            .collect();
        let observable = (0..self.omegas.len()).all(|k| {
            actuators
                .iter()
                .zip(&norms)
                .any(|(b, norm)| b[k].abs() > OBSERVABILITY_TOLERANCE * norm)
        });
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

    /// Size of the state `z`: `2N`, plus the amplifier filter's states (one filter per
    /// channel).
    pub fn state_size(&self) -> usize {
        let filters = self.channels.len().max(1);
        2 * self.modes_count() + filters * self.amplifier.map_or(0, |a| a.order as usize)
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
    pub fn rate_output(&self, projection: &[f64]) -> Vec<f64> {
        let n = self.modes_count();
        let mut h = vec![0.0; self.state_size()];
        h[n..2 * n].copy_from_slice(projection);
        h
    }

    /// The largest rate the feedback can impose, `max_j g_j ‖b_j‖ ‖s_j‖` (1/s).
    fn feedback_rate(&self) -> f64 {
        let norm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
        if self.channels.is_empty() {
            let g = self.gain * self.actuation_coefficient * self.actuation_coefficient;
            return g * norm(&self.modal_actuator) * norm(&self.modal_feedback);
        }
        self.channels
            .iter()
            .map(|c| c.damping() * norm(&c.modal_actuator) * norm(&c.modal_feedback))
            .fold(0.0, f64::max)
    }

    /// The modal actuator vectors `b_j` of every channel (one for a loop of one channel).
    pub fn channel_actuators(&self) -> Vec<&[f64]> {
        if self.channels.is_empty() {
            vec![&self.modal_actuator]
        } else {
            self.channels
                .iter()
                .map(|c| &c.modal_actuator[..])
                .collect()
        }
    }

    /// Output vectors of every channel's applied voltage `V_j = −G_j J1_j (s_j · z₂)` (V),
    /// in channel order ([`voltage_output`](Self::voltage_output) for one channel).
    pub fn voltage_outputs(&self) -> Vec<Vec<f64>> {
        if self.channels.is_empty() {
            return vec![self.voltage_output()];
        }
        let n = self.modes_count();
        self.channels
            .iter()
            .enumerate()
            .map(|(j, c)| {
                let mut h = vec![0.0; self.state_size()];
                if let Some(amplifier) = &self.amplifier {
                    // V_j = σ_j x_{j,1} / J1_j, the first state of channel j's filter.
                    let first = 2 * n + j * amplifier.order as usize;
                    h[first] = c.filter_scale(amplifier) / c.actuation_coefficient;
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
        let coefficients: Vec<f64> = if self.channels.is_empty() {
            vec![self.actuation_coefficient]
        } else {
            self.channels
                .iter()
                .map(|c| c.actuation_coefficient)
                .collect()
        };
        self.voltage_outputs()
            .iter()
            .zip(actuators)
            .zip(coefficients)
            .map(|((h, b), j1)| j1 * dot(h, z) * dot(b, &z[n..2 * n]))
            .sum()
    }

    /// Output vector of the applied actuator voltage (V): `V = −G J1 (s · z₂)`, or with an
    /// amplifier filter its output `V = σ x₁ / J1` ([`crate::analysis::regularised`]); of the
    /// first channel when there are several.
    pub fn voltage_output(&self) -> Vec<f64> {
        if !self.channels.is_empty() {
            return self.voltage_outputs().swap_remove(0);
        }
        let n = self.modes_count();
        let mut h = vec![0.0; self.state_size()];
        if let Some(amplifier) = &self.amplifier {
            let g = self.gain * self.actuation_coefficient * self.actuation_coefficient;
            let sigma = (amplifier.angular_cutoff() * g).sqrt();
            h[2 * n] = sigma / self.actuation_coefficient;
            return h;
        }
        let g = -self.gain * self.actuation_coefficient;
        for k in 0..n {
            h[n + k] = g * self.modal_feedback[k];
        }
        h
    }

    /// The modal coordinates of an initial state `z₀` ([`Coordinates`]), and the relative
    /// error with which they reproduce it: `‖V c − z₀‖ / ‖z₀‖` (dense), or for the
    /// structured route the error of the initial-value identity `Σₖ aₖ = h·z₀` of the output
    /// `h = z₀`, relative to `max(‖z₀‖², Σ |aₖ|)` (large only for a nearly defective `A`).
    pub fn initial_coordinates(&self, z0: &[f64]) -> (Coordinates, f64) {
        // A plant state is extended by the amplifier's states, at rest.
        let mut padded;
        let z0 = if z0.len() < self.state_size() {
            padded = z0.to_vec();
            padded.resize(self.state_size(), 0.0);
            &padded[..]
        } else {
            z0
        };
        if let Some(solved) = &self.regularised {
            return self.regularised_coordinates(solved, z0);
        }
        match (&self.dense, &self.roots) {
            (Some(dense), _) => self.dense_coordinates(dense, z0),
            (None, Some(roots)) => self.structured_coordinates(roots, z0),
            (None, None) => unreachable!("a closed loop has one route"),
        }
    }

    fn dense_coordinates(&self, dense: &DenseLoop, z0: &[f64]) -> (Coordinates, f64) {
        use faer::linalg::solvers::Solve;
        let size = z0.len();
        let vectors = &dense.eigenvectors;
        let c: Vec<c64> = match &dense.left_eigenvectors {
            Some(inverse) => (0..size)
                .map(|k| (0..size).map(|i| inverse[(k, i)] * z0[i]).sum())
                .collect(),
            None => {
                let mut rhs = Mat::<c64>::from_fn(size, 1, |i, _| c64::new(z0[i], 0.0));
                vectors.partial_piv_lu().solve_in_place(rhs.as_mut());
                (0..size).map(|i| rhs[(i, 0)]).collect()
            }
        };
        let mut error = 0.0;
        for i in 0..size {
            let mut v = c64::new(0.0, 0.0);
            for k in 0..size {
                v += vectors[(i, k)] * c[k];
            }
            error += (v - c64::new(z0[i], 0.0)).norm_sqr();
        }
        let norm = z0.iter().map(|x| x * x).sum::<f64>().sqrt();
        let coordinates = Coordinates {
            weights: c,
            extra: Vec::new(),
            z0: z0.to_vec(),
        };
        (coordinates, error.sqrt() / norm.max(f64::MIN_POSITIVE))
    }

    fn regularised_coordinates(&self, solved: &RegularisedLoop, z0: &[f64]) -> (Coordinates, f64) {
        use rayon::prelude::*;
        let count = solved.roots.len();
        let coordinate = |k: usize| -> c64 {
            if self.eigenvalues[k].im < 0.0 {
                return c64::new(0.0, 0.0);
            }
            solved.coordinate(k, z0).0
        };
        let weights: Vec<c64> = if count >= 256 {
            (0..count).into_par_iter().map(coordinate).collect()
        } else {
            (0..count).map(coordinate).collect()
        };
        let coordinates = Coordinates {
            weights,
            extra: Vec::new(),
            z0: z0.to_vec(),
        };
        if !self.certified {
            return (coordinates, 0.0);
        }
        let y = self.output(z0, &coordinates);
        let at_zero: f64 = y.amplitudes.iter().map(|a| a.re).sum();
        let size: f64 = y.amplitudes.iter().map(|a| a.norm()).sum();
        let target: f64 = z0.iter().map(|x| x * x).sum();
        let error = (at_zero - target).abs() / target.max(size).max(f64::MIN_POSITIVE);
        (coordinates, error)
    }

    fn structured_coordinates(&self, roots: &[Root], z0: &[f64]) -> (Coordinates, f64) {
        use rayon::prelude::*;
        let n = self.modes_count();
        let (omegas, b, s) = (&self.omegas, &self.modal_actuator, &self.modal_feedback);
        let g = self.gain * self.actuation_coefficient * self.actuation_coefficient;
        let read: Vec<usize> = (0..n).filter(|&i| s[i] != 0.0).collect();
        let read_omegas: Vec<f64> = read.iter().map(|&i| omegas[i]).collect();
        let read_position: Vec<f64> = read.iter().map(|&i| -omegas[i] * z0[i] * s[i]).collect();
        let read_rate: Vec<f64> = read.iter().map(|&i| z0[n + i] * s[i]).collect();
        let read_weights: Vec<f64> = read.iter().map(|&i| g * b[i] * s[i]).collect();
        let factor = |j: usize| -> (c64, c64) {
            let root = &roots[j];
            if root.value().im < 0.0 {
                return (c64::new(0.0, 0.0), c64::new(0.0, 0.0));
            }
            let k = root.mode;
            if root.deflated {
                // f(iωₖ) and R(iωₖ) without mode k: real denominators ωᵢ² − ωₖ².
                let w = omegas[k];
                let lambda = c64::new(0.0, w);
                let (mut f, mut r) = (c64::new(1.0, 0.0), c64::new(0.0, 0.0));
                for i in (0..n).filter(|&i| i != k) {
                    let d = (omegas[i] - w) * (omegas[i] + w);
                    f += lambda * (g * b[i] * s[i] / d);
                    r += (c64::new(-omegas[i] * z0[i], 0.0) + lambda * z0[n + i]) * (s[i] / d);
                }
                let own = c64::new(z0[n + k], z0[k]) * 0.5; // ½(i z₁ₖ + z₂ₖ)
                return if s[k] != 0.0 {
                    (own * s[k] / f, c64::new(0.0, 0.0))
                } else {
                    (c64::new(0.0, 0.0), r / f)
                };
            }
            // R(λ) = Σ sᵢ (−ωᵢ z₀ᵢ + λ z₀,N+i)/Dᵢ and f′(λ)/… = Σ wᵢ/Dᵢ − 2λ² Σ wᵢ/Dᵢ²,
            // wᵢ = g bᵢ sᵢ, over the modes the feedback reads (sᵢ ≠ 0).
            let lambda = root.value();
            let e = root.square_offset();
            let ([u1, u2, w1], [w2]) = secular::cauchy_sums(
                root.pole,
                e,
                &read_omegas,
                [&read_position, &read_rate, &read_weights],
                [&read_weights],
            );
            let r = u1 + lambda * u2;
            let derivative = w1 - lambda * lambda * w2 * 2.0;
            (r / derivative, c64::new(0.0, 0.0))
        };
        let factors: Vec<(c64, c64)> = if roots.len() >= 256 {
            (0..roots.len()).into_par_iter().map(factor).collect()
        } else {
            (0..roots.len()).map(factor).collect()
        };
        let coordinates = Coordinates {
            weights: factors.iter().map(|f| f.0).collect(),
            extra: factors.iter().map(|f| f.1).collect(),
            z0: z0.to_vec(),
        };
        if !self.certified {
            // (An estimate: its answer is checked when it is certified.)
            return (coordinates, 0.0);
        }
        // Initial-value identity of the output h = z₀: Σ aₖ = ‖z₀‖².
        let y = self.output(z0, &coordinates);
        let at_zero: f64 = y.amplitudes.iter().map(|a| a.re).sum();
        let size: f64 = y.amplitudes.iter().map(|a| a.norm()).sum();
        let target: f64 = z0.iter().map(|x| x * x).sum();
        let error = (at_zero - target).abs() / target.max(size).max(f64::MIN_POSITIVE);
        (coordinates, error)
    }

    /// The exact output `h · z(t)` for initial coordinates `c`, as a sum of exponentials.
    ///
    /// The signal is real, so the eigenvalues come in conjugate pairs with conjugate
    /// amplitudes: each pair is kept once, `2 Re(a e^{λt})` for `Im λ > 0`, halving the work
    /// of every later evaluation.
    pub fn output(&self, h: &[f64], c: &Coordinates) -> ExponentialSum {
        self.outputs(&[h], c).pop().expect("one output")
    }

    /// [`output`](Self::output) of several output vectors at once (sharing the per-mode
    /// work of the structured route).
    pub fn outputs(&self, hs: &[&[f64]], c: &Coordinates) -> Vec<ExponentialSum> {
        use rayon::prelude::*;
        let representatives: Vec<(usize, f64)> = self.pair_representatives().collect();
        // The structured route's residues, `h · rₖ = ρₖ (−g) Σᵢ bᵢ (hᵢ ωᵢ + h_{N+i} λₖ)/Dᵢ`
        // over the coupled modes (bᵢ ≠ 0), as Cauchy sums of the weights p = bᵢ hᵢ ωᵢ and
        // q = bᵢ h_{N+i}: the same terms as `residues`, without a call per component.
        let n = self.modes_count();
        let coupled: Vec<usize> = (0..n).filter(|&i| self.modal_actuator[i] != 0.0).collect();
        let coupled_omegas: Vec<f64> = coupled.iter().map(|&i| self.omegas[i]).collect();
        let weights: Vec<(Vec<f64>, Vec<f64>)> = hs
            .iter()
            .map(|h| {
                let b = &self.modal_actuator;
                (
                    coupled
                        .iter()
                        .map(|&i| b[i] * h[i] * self.omegas[i])
                        .collect(),
                    coupled.iter().map(|&i| b[i] * h[n + i]).collect(),
                )
            })
            .collect();
        let g = self.gain * self.actuation_coefficient * self.actuation_coefficient;
        let amplitude = |&(k, weight): &(usize, f64)| -> Vec<c64> {
            if let (None, Some(roots)) = (&self.dense, &self.roots) {
                let root = &roots[k];
                if !root.deflated {
                    let (lambda, e) = (root.value(), root.square_offset());
                    let scale = c.weights[k] * (-g * weight);
                    let mut values = Vec::with_capacity(hs.len());
                    for pair in weights.chunks(2) {
                        if let [(p1, q1), (p2, q2)] = pair {
                            let ([a, b, c, d], []) = secular::cauchy_sums(
                                root.pole,
                                e,
                                &coupled_omegas,
                                [p1, q1, p2, q2],
                                [],
                            );
                            values.push((a + lambda * b) * scale);
                            values.push((c + lambda * d) * scale);
                        } else {
                            let (p, q) = &pair[0];
                            let ([a, b], []) =
                                secular::cauchy_sums(root.pole, e, &coupled_omegas, [p, q], []);
                            values.push((a + lambda * b) * scale);
                        }
                    }
                    return values;
                }
            }
            let mut values = vec![c64::new(0.0, 0.0); hs.len()];
            self.residues(k, c, |i, r| {
                for (value, h) in values.iter_mut().zip(hs) {
                    *value += r * h[i];
                }
            });
            values.iter().map(|v| v * weight).collect()
        };
        let amplitudes: Vec<Vec<c64>> = if representatives.len() * hs.len() >= 512 {
            representatives.par_iter().map(amplitude).collect()
        } else {
            representatives.iter().map(amplitude).collect()
        };
        let rates: Vec<c64> = representatives
            .iter()
            .map(|&(k, _)| self.output_rate(k))
            .collect();
        (0..hs.len())
            .map(|o| ExponentialSum {
                amplitudes: amplitudes.iter().map(|a| a[o]).collect(),
                rates: rates.clone(),
            })
            .collect()
    }

    /// Calls `visit(i, rᵢ)` with every nonzero component `rᵢ` (index into `z`, 2N) of the
    /// residue vector of eigenvalue `k` in the state `z(t) = Σₖ rₖ e^{λₖt}`.
    fn residues(&self, k: usize, c: &Coordinates, mut visit: impl FnMut(usize, c64)) {
        let n = self.modes_count();
        if let Some(solved) = &self.regularised {
            let weight = c.weights[k];
            solved.right(k, |i, v| visit(i, v * weight));
            return;
        }
        if let Some(dense) = &self.dense {
            let vectors = &dense.eigenvectors;
            for i in 0..vectors.nrows() {
                visit(i, vectors[(i, k)] * c.weights[k]);
            }
            return;
        }
        let roots = self.roots.as_ref().expect("a closed loop has one route");
        let root = &roots[k];
        let (omegas, b) = (&self.omegas, &self.modal_actuator);
        let g = self.gain * self.actuation_coefficient * self.actuation_coefficient;
        let rho = c.weights[k];
        if root.deflated {
            let m = root.mode;
            let z0 = &c.z0;
            // The plant pole's own residue ½[[1, −i], [i, 1]] z₀ₘ.
            let (z1, z2) = (z0[m], z0[n + m]);
            let mut own = (c64::new(0.5 * z1, -0.5 * z2), c64::new(0.5 * z2, 0.5 * z1));
            if self.modal_feedback[m] == 0.0 && b[m] != 0.0 {
                // Residue of Q_h at iωₘ times R(iωₘ)/f(iωₘ): −g bₘ ½(−i, 1).
                let x = c.extra[k] * (-g * b[m] * 0.5);
                own.0 += c64::new(0.0, -1.0) * x;
                own.1 += x;
            }
            visit(m, own.0);
            visit(n + m, own.1);
            if rho != c64::new(0.0, 0.0) {
                let w = omegas[m];
                for i in (0..n).filter(|&i| i != m && b[i] != 0.0) {
                    let d = (omegas[i] - w) * (omegas[i] + w);
                    let x = rho * (-g * b[i] / d);
                    visit(i, x * omegas[i]);
                    visit(n + i, x * c64::new(0.0, w));
                }
            }
            return;
        }
        let lambda = root.value();
        let e = root.square_offset();
        for i in 0..n {
            if b[i] == 0.0 {
                continue;
            }
            let x = rho * fast_inverse(root.square_plus(e, omegas[i])) * (-g * b[i]);
            visit(i, x * omegas[i]);
            visit(n + i, x * lambda);
        }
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

    /// The residue vectors `rₖ` of the state (×2 for a conjugate pair), one per
    /// [`pair_representatives`](Self::pair_representatives): `z(t) = Re Σ rₖ e^{λₖt}`.
    pub fn state_modes(&self, c: &Coordinates) -> Vec<Vec<c64>> {
        let size = self.state_size();
        self.pair_representatives()
            .map(|(k, weight)| {
                let mut r = vec![c64::new(0.0, 0.0); size];
                self.residues(k, c, |i, x| r[i] += x * weight);
                r
            })
            .collect()
    }

    /// The state `z(t)` (O(N²)).
    pub fn state_at(&self, c: &Coordinates, t: f64) -> Vec<f64> {
        let mut z = vec![0.0; self.state_size()];
        for (k, weight) in self.pair_representatives() {
            let phase = (self.eigenvalues[k] * t).exp() * weight;
            self.residues(k, c, |i, r| z[i] += (r * phase).re);
        }
        z
    }

    /// `F(t) = ½ ‖z(t)‖²` (J).
    pub fn energy_at(&self, c: &Coordinates, t: f64) -> f64 {
        0.5 * self.state_at(c, t).iter().map(|x| x * x).sum::<f64>()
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
        let mut signs: Vec<Sign> = order.iter().map(|&k| self.signs[k]).collect();
        // A dissipative loop with a mode coupled to the feedback only at the round-off
        // level (|bₖ| ≤ OBSERVABILITY_TOLERANCE ‖b‖, e.g. a mode a symmetric layout cannot
        // see): its certified Re λ < 0 holds for the computed data only; the exact beam's may
        // be 0. Such an eigenvalue, |Re λ| ≤ OBSERVABILITY_TOLERANCE² × the largest feedback
        // rate, cannot tell decay from none: undecided.
        if self.basis == VerdictBasis::Structure && !self.every_mode_damped() {
            let floor = OBSERVABILITY_TOLERANCE * OBSERVABILITY_TOLERANCE * self.feedback_rate();
            for (sign, l) in signs.iter_mut().zip(&eigenvalues) {
                if *sign == Sign::Negative && l[0].abs() <= floor {
                    *sign = Sign::Undecided;
                }
            }
        }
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
        // Modes the feedback cannot reach keep Re λ = 0 exactly.
        let undamped_modes = signs.iter().filter(|s| **s == Sign::Zero).count();
        let verdict = match self.basis {
            VerdictBasis::NoFeedback => Verdict::Marginal,
            VerdictBasis::Structure if undamped_modes > 0 => Verdict::Marginal,
            VerdictBasis::Structure => {
                if undecided_modes == 0 || self.every_mode_damped() {
                    Verdict::AsymptoticallyStable
                } else if (0..self.omegas.len())
                    .all(|k| self.channel_actuators().iter().any(|b| b[k] != 0.0))
                {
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
                } else if undamped_modes > 0 {
                    Verdict::Marginal
                } else {
                    Verdict::AsymptoticallyStable
                }
            }
        };
        let max_real_part_error = self
            .eigenvalues
            .iter()
            .zip(&self.real_part_bounds)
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

/// `1/z` ([`crate::numeric::secular`]'s reciprocal, as a complex number).
#[inline]
fn fast_inverse(z: c64) -> c64 {
    let (re, im) = crate::numeric::secular::reciprocal(z);
    c64::new(re, im)
}

/// What the form of the loop decides about the signs of `Re λ`, for every route.
#[derive(Debug, Clone, Copy)]
struct LoopStructure {
    /// No feedback reaches the plant and no filter adds states: with no damping either,
    /// `A` is skew-symmetric.
    no_feedback: bool,
    /// The damping block is symmetric (collocated feedback or none, and no filter, which
    /// would break the symmetry): `Aᵀ = P A P`, and `A + Aᵀ ⪯ 0` with `G ≥ 0`.
    symmetric_damping: bool,
    /// Some structural damping.
    damped: bool,
}

impl LoopStructure {
    /// Of the loop on `plant` with feedback row `feedback` and `g = G J1²`.
    fn of(plant: &PlantModes, feedback: &[f64], g: f64) -> Self {
        let no_feedback = g == 0.0 || feedback.iter().all(|x| *x == 0.0);
        let unfiltered = plant.amplifier.is_none();
        LoopStructure {
            no_feedback: no_feedback && unfiltered,
            symmetric_damping: unfiltered && (no_feedback || collocated(&plant.actuator, feedback)),
            damped: plant.damping_ratios.iter().any(|z| *z > 0.0),
        }
    }
}

impl LoopStructure {
    /// Of the loop of several channels: symmetric damping when every channel is
    /// collocated (`s_j ∥ b_j`, positive) or silent.
    fn of_channels(plant: &PlantModes, channels: &[LoopChannel]) -> Self {
        let silent =
            |c: &LoopChannel| c.damping() == 0.0 || c.modal_feedback.iter().all(|x| *x == 0.0);
        let no_feedback = channels.iter().all(silent);
        // (A filter's states break the symmetry, as for one channel.)
        let unfiltered = plant.amplifier.is_none();
        LoopStructure {
            no_feedback: no_feedback && unfiltered,
            symmetric_damping: unfiltered
                && channels
                    .iter()
                    .all(|c| silent(c) || collocated(&c.modal_actuator, &c.modal_feedback)),
            damped: plant.damping_ratios.iter().any(|z| *z > 0.0),
        }
    }
}

/// The channels of a loop of several (empty for one): `G_j = G · ratio_j`, `J1_j`, `b_j`,
/// `s_j`. With an amplifier filter every channel has its own (the same low-pass).
fn loop_channels(
    plant: &PlantModes,
    law: ControlLaw,
    gain: f64,
    j1: f64,
) -> Result<Vec<LoopChannel>> {
    if plant.other_channels.is_empty() {
        return Ok(Vec::new());
    }
    let first = LoopChannel {
        gain: gain * plant.gain_ratio(0),
        actuation_coefficient: j1,
        modal_actuator: plant.actuator.clone(),
        modal_feedback: plant.feedback(law),
    };
    Ok(std::iter::once(first)
        .chain(
            plant
                .other_channels
                .iter()
                .enumerate()
                .map(|(j, c)| LoopChannel {
                    gain: gain * plant.gain_ratio(j + 1),
                    actuation_coefficient: c.actuation_coefficient,
                    modal_actuator: c.actuator.clone(),
                    modal_feedback: c.feedback(law),
                }),
        )
        .collect())
}

/// `A = [[0, Ω], [−Ω, −2ζΩ − Σ_j g_j b_j s_jᵀ]]` of a loop of several channels; with an
/// amplifier filter, channel `j`'s filter states `x_j` follow the plant's (as for one
/// channel, [`regularised_state_matrix`]): `q″ ∋ σ_j b_j x_{j,1}`, the filter driven by
/// `−σ_j s_jᵀq′`, `σ_j = √(ω_c g_j)`.
fn channels_state_matrix(plant: &PlantModes, channels: &[LoopChannel]) -> Mat<f64> {
    let n = plant.omegas.len();
    let order = plant.amplifier.map_or(0, |a| a.order as usize);
    let size = 2 * n + channels.len() * order;
    let mut a = plant_state_block(size, &plant.omegas, &plant.damping_ratios);
    if let Some(amplifier) = &plant.amplifier {
        let w = amplifier.angular_cutoff();
        for (j, c) in channels.iter().enumerate() {
            let sigma = c.filter_scale(amplifier);
            let first = 2 * n + j * order;
            let last = first + order - 1;
            for k in 0..n {
                a[(n + k, first)] = sigma * c.modal_actuator[k];
                a[(last, n + k)] = -sigma * c.modal_feedback[k];
            }
            if order == 1 {
                a[(first, first)] = -w;
            } else {
                a[(first, first + 1)] = w;
                a[(first + 1, first)] = -w;
                a[(first + 1, first + 1)] = -std::f64::consts::SQRT_2 * w;
            }
        }
        return a;
    }
    for c in channels {
        let g = c.damping();
        for i in 0..n {
            for j in 0..n {
                a[(n + i, n + j)] -= g * c.modal_actuator[i] * c.modal_feedback[j];
            }
        }
    }
    a
}

/// The sign of each `Re λ` and the basis of the verdict: exactly zero for a loop without
/// feedback and for deflated modes, else from the error bound; a dissipative loop with a
/// certified positive real part is an error (the eigenvalues have lost their accuracy).
fn decide_signs(
    eigenvalues: &[c64],
    bounds: &[f64],
    deflated: &[bool],
    structure: LoopStructure,
    gain: f64,
) -> Result<(Vec<Sign>, VerdictBasis)> {
    let skew = structure.no_feedback && !structure.damped;
    let dissipative = !skew && structure.symmetric_damping;
    let signs: Vec<Sign> = eigenvalues
        .iter()
        .zip(bounds)
        .zip(deflated)
        .map(|((l, bound), deflated)| {
            if skew || *deflated {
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
        if let Some(k) = (0..signs.len()).find(|&k| signs[k] == Sign::Positive) {
            return Err(Error::Numerical {
                stage: "closed-loop eigen-decomposition",
                detail: format!(
                    "Re λ = {:e} 1/s (error bound {:e}) for a collocated, dissipative loop at \
                     G = {gain:e}: the eigenvalues have lost their accuracy",
                    eigenvalues[k].re, bounds[k]
                ),
            });
        }
    }
    let basis = if skew {
        VerdictBasis::NoFeedback
    } else if dissipative {
        VerdictBasis::Structure
    } else {
        VerdictBasis::ErrorBounds
    };
    Ok((signs, basis))
}

/// The regularised loop's data from the plant modes, feedback row `s` and `g = G J1²`.
fn loop_data(plant: &PlantModes, feedback: &[f64], g: f64) -> Result<LoopData> {
    LoopData::new(
        plant.omegas.clone(),
        plant.damping_ratios.clone(),
        plant.actuator.clone(),
        feedback.to_vec(),
        g,
        plant.amplifier.as_ref().map(Filter::new),
    )
}

/// `‖A‖_F` of the regularised loop's state matrix ([`regularised_state_matrix`]).
fn regularised_state_norm(data: &LoopData) -> f64 {
    let n = data.modes();
    let g = data.g;
    let norm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
    let (b, s) = (norm(&data.actuator), norm(&data.feedback));
    let mut sum: f64 = (0..n)
        .map(|k| {
            let w = data.omegas[k];
            2.0 * w * w + (2.0 * data.zetas[k] * w).powi(2)
        })
        .sum();
    match &data.filter {
        None => sum += (g * b * s).powi(2),
        Some(f) => {
            let sigma = data.filter_scale();
            sum += sigma * sigma * (b * b + s * s);
            let w = f.cutoff;
            sum += if f.order == 1 { w * w } else { 4.0 * w * w };
        }
    }
    sum.sqrt()
}

/// A `size × size` state matrix holding the plant's block of `z = [Ω q; q′; …]`:
/// `[[0, Ω], [−Ω, −2ζΩ]]` in its first `2N` rows and columns, zeros elsewhere.
pub(crate) fn plant_state_block(size: usize, omegas: &[f64], zetas: &[f64]) -> Mat<f64> {
    let n = omegas.len();
    let mut a = Mat::<f64>::zeros(size, size);
    for k in 0..n {
        let w = omegas[k];
        a[(k, n + k)] = w;
        a[(n + k, k)] = -w;
        a[(n + k, n + k)] = -2.0 * zetas[k] * w;
    }
    a
}

/// The regularised loop's state matrix `A` (M × M, [`crate::analysis::regularised`]):
/// the dense route's check of the structured one.
pub fn regularised_state_matrix(data: &LoopData) -> Mat<f64> {
    let n = data.modes();
    let mut a = plant_state_block(data.state_size(), &data.omegas, &data.zetas);
    match &data.filter {
        None => {
            for i in 0..n {
                for j in 0..n {
                    a[(n + i, n + j)] -= data.g * data.actuator[i] * data.feedback[j];
                }
            }
        }
        Some(f) => {
            let sigma = data.filter_scale();
            let last = 2 * n + f.count() - 1;
            for k in 0..n {
                a[(n + k, 2 * n)] = sigma * data.actuator[k];
                a[(last, n + k)] = -sigma * data.feedback[k];
            }
            let w = f.cutoff;
            if f.order == 1 {
                a[(2 * n, 2 * n)] = -w;
            } else {
                a[(2 * n, 2 * n + 1)] = w;
                a[(2 * n + 1, 2 * n)] = -w;
                a[(2 * n + 1, 2 * n + 1)] = -std::f64::consts::SQRT_2 * w;
            }
        }
    }
    a
}
