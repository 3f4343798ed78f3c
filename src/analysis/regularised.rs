//! The closed loop with structural damping and an amplifier filter
//! ([`crate::dynamics`]): certified eigenvalues by a secular equation with general poles,
//! and explicit eigenvectors, O(N²) per gain.
//!
//! In mass-normalised modal coordinates the plant is `q″ + 2ZΩ q′ + Ω² q = b u`
//! (`Z = diag(ζₖ)`), the actuator moment is `u = J1 V`, and the applied voltage follows
//! the commanded one `V_cmd = −G J1 sᵀq′` through the amplifier `H(λ) = c_H / d_H(λ)`
//! (`H = 1` without a filter; `ω_c/(λ + ω_c)`; or `ω_c²/(λ² + √2 ω_c λ + ω_c²)`). The
//! state is `z = [Ω q; q′; x]`, `x` the filter states scaled by `σ = √(ω_c g)`
//! (`u = σ x₁`; second order `x₂ = x₁′/ω_c`), `g = G J1²`:
//!
//! ```text
//! ωₖqₖ′ = ωₖ q′ₖ
//! q″ₖ   = −ωₖ(ωₖqₖ) − 2ζₖωₖ q′ₖ + bₖ u,      u = −g sᵀq′  (no filter)  or  σ x₁
//! x₁′   = −ω_c x₁ − σ sᵀq′                               (first order)
//! x₁′   = ω_c x₂,  x₂′ = −ω_c x₁ − √2 ω_c x₂ − σ sᵀq′     (Butterworth)
//! ```
//!
//! By the determinant lemma its eigenvalues are the roots of
//!
//! ```text
//! f(λ) = 1 + H(λ) λ Σₖ βₖ / dₖ(λ),   dₖ(λ) = λ² + 2ζₖωₖλ + ωₖ² = (λ − pₖ)(λ − p̄ₖ),  βₖ = g bₖ sₖ
//! ```
//!
//! whose poles are the damped plant poles `pₖ = −ζₖωₖ ± iωₖ√(1 − ζₖ²)` (two real ones for
//! an overdamped mode) and the filter's poles. `det(λ − A) = d_H Πₖ dₖ f` is monic of
//! degree `M = 2N + m`. A mode with `bₖ = sₖ = 0` (or every mode at `g = 0`) keeps its
//! poles exactly.
//!
//! The roots are found and certified by the general-pole secular solver, a numerical
//! kernel on plain data (`crate::numeric::secular::general_poles`: Newton from every pole,
//! Aberth–Ehrlich on the failures, Weierstrass–Gerschgorin disks of `det(λ − A)`; coupled
//! modes sharing a pole exactly deflated as LAPACK's `dlaed2` does, nearly equal ones
//! deflated into Newton's starts ([`RegularisedLoop::deflated`]); a root much nearer 0
//! than its pole stored from 0, [`PoleRoot::origin`]). This file is its translation from
//! the loop's types ([`Filter::new`] from the [`Amplifier`], [`LoopData::new`] with the
//! crate's error) and the loop's explicit eigenvectors.
//!
//! The eigenvectors are explicit (columns of `λ − A` solved mode by mode):
//!
//! ```text
//! right  v: mode k  bₖ [ωₖ; λ] / dₖ(λ)  (× σ with a filter),  x = 1  (x₂ = λ/ω_c)
//! left   y: mode k  sₖ [−ωₖ; λ] / dₖ(λ)  (× −σ with a filter), x₁ = 1 or (λ + √2ω_c)/ω_c, x₂ = 1
//! ```
//!
//! so the modal coordinates of an initial state are `yᵀz₀ / yᵀv` and every output is a
//! sum over the eigenvalues, O(M) per eigenvalue.

use faer::c64;

use crate::control::{AddedStates, StatesKind};
use crate::dynamics::Amplifier;
use crate::numeric::secular::general_poles::{deflated_vectors, general_roots, GeneralRoots};
pub use crate::numeric::secular::general_poles::{Filter, LoopData, PoleRoot};
use crate::numeric::secular::GeneralPolesError;

impl Filter {
    /// From the amplifier.
    pub fn new(amplifier: &Amplifier) -> Self {
        Self::of_states(&AddedStates::low_pass(amplifier))
    }

    /// From states added by a feedback path: every [`StatesKind`] is one this equation
    /// solves (a first- or second-order low-pass in the realisation of the module
    /// documentation). A kind it does not solve must be sent to the dense route where it
    /// is added ([`LoopProblem::regularised`](crate::analysis::closed_loop::LoopProblem::regularised)
    /// and this match).
    pub fn of_states(states: &AddedStates) -> Self {
        let StatesKind::LowPass { order } = states.kind;
        let poles = &states.poles;
        Filter {
            order,
            cutoff: states.scale,
            numerator: states.numerator,
            poles: [poles[0], *poles.get(1).unwrap_or(&poles[0])],
        }
    }
}

impl LoopData {
    /// Checks and completes the data ([`LoopData::checked`]), failing with the crate's
    /// error.
    pub fn new(
        omegas: Vec<f64>,
        zetas: Vec<f64>,
        actuator: Vec<f64>,
        feedback: Vec<f64>,
        g: f64,
        filter: Option<Filter>,
    ) -> crate::Result<Self> {
        Self::checked((omegas, zetas), (actuator, feedback, g), filter).map_err(numerical)
    }
}

/// The solved regularised loop.
#[derive(Debug, Clone)]
pub struct RegularisedLoop {
    /// The data.
    pub data: LoopData,
    /// Every eigenvalue (conjugate pairs adjacent, `Im > 0` first; real ones once).
    pub roots: Vec<PoleRoot>,
    /// Certified radius of each about the exact `π + δ` (0 for an exact one; 0 everywhere
    /// when not certified); [`RegularisedLoop::error_bound`] adds the rounding of `fl(π + δ)`.
    pub radii: Vec<f64>,
    /// Roots in clusters of overlapping disks.
    pub clustered: usize,
    /// Roots found from the deflation of nearly equal poles (their Newton iterations
    /// started at the deflated values; certified like the others).
    pub deflated: usize,
}

impl RegularisedLoop {
    /// `λ` of root `k`.
    pub fn eigenvalue(&self, k: usize) -> c64 {
        let r = &self.roots[k];
        let v = self.data.value(r);
        if v.im.abs() <= 1e-300 {
            c64::new(v.re, 0.0)
        } else {
            v
        }
    }

    /// `|λ_true − fl(π + δ)|` bound of root `k` (1/s): its radius and the rounding of the
    /// reported value.
    pub fn error_bound(&self, k: usize) -> f64 {
        let r = &self.roots[k];
        if r.exact || self.radii[k] == 0.0 {
            return self.radii[k];
        }
        self.radii[k] + 2.0 * f64::EPSILON * self.eigenvalue(k).norm()
    }

    /// `|Re λ_true − Re fl(π + δ)|` bound of root `k` (1/s): the radius and the rounding of
    /// `Re π + Re δ` only, which decides the sign of a weakly coupled undamped mode
    /// (`Re π = 0`, `Re λ = Re δ`) however small it is next to `|λ|`.
    pub fn real_part_bound(&self, k: usize) -> f64 {
        let r = &self.roots[k];
        if r.exact || self.radii[k] == 0.0 {
            return self.radii[k];
        }
        self.radii[k] + 2.0 * f64::EPSILON * self.eigenvalue(k).re.abs()
    }

    /// `dₖ(λ)` factors of root `r` for every mode: `(λ − pₖ, λ − p̄ₖ)`.
    fn mode_factors(&self, r: &PoleRoot, k: usize) -> (c64, c64) {
        let pi = self.data.reference(r);
        let [p0, p1] = self.data.mode_poles(k);
        ((pi - p0) + r.offset, (pi - p1) + r.offset)
    }

    /// Calls `visit(index, component)` with the right eigenvector of root `k`.
    pub fn right(&self, k: usize, mut visit: impl FnMut(usize, c64)) {
        let d = &self.data;
        let n = d.modes();
        let r = &self.roots[k];
        let lambda = self.eigenvalue(k);
        if let Some(exact) = self.exact_vectors(r, lambda) {
            for (i, v, _) in exact {
                visit(i, v);
            }
            return;
        }
        let scale = d.filter_scale();
        for m in 0..n {
            let b = d.actuator[m];
            if b == 0.0 {
                continue;
            }
            let (a, c) = self.mode_factors(r, m);
            let x = (a * c).inv() * (b * scale);
            visit(m, x * d.omegas[m]);
            visit(n + m, x * lambda);
        }
        if let Some(f) = &d.filter {
            visit(2 * n, c64::new(1.0, 0.0));
            if f.order == 2 {
                visit(2 * n + 1, lambda / f.cutoff);
            }
        }
    }

    /// For an exact root (a decoupled mode's or filter's pole): its `(index, v, y)`
    /// components (the eigenvectors of its own block).
    fn exact_vectors(&self, r: &PoleRoot, lambda: c64) -> Option<Vec<(usize, c64, c64)>> {
        if !r.exact {
            return None;
        }
        let d = &self.data;
        let n = d.modes();
        if let Some(twin) = d.twin(r.pole) {
            let modes = (twin / 2, r.pole / 2);
            let (vectors, _) =
                deflated_vectors(n, modes, &d.omegas, &d.actuator, &d.feedback, lambda);
            Some(vectors)
        } else if r.pole < 2 * n {
            let m = r.pole / 2;
            let w = c64::new(d.omegas[m], 0.0);
            Some(vec![(m, w, -w), (n + m, lambda, lambda)])
        } else {
            let f = d.filter.expect("a filter pole");
            if f.order == 1 {
                Some(vec![(2 * n, c64::new(1.0, 0.0), c64::new(1.0, 0.0))])
            } else {
                let h = lambda / f.cutoff;
                Some(vec![
                    (2 * n, c64::new(1.0, 0.0), c64::new(1.0, 0.0)),
                    (2 * n + 1, h, -h),
                ])
            }
        }
    }

    /// `(yᵀz / yᵀv, κ, ‖v‖²)` of root `k`: its modal coordinate of the state `z` (zeros
    /// beyond `z.len()`), its condition number `‖y‖‖v‖/|yᵀv|` and the squared norm of its
    /// right eigenvector, in one pass over the modes.
    pub fn coordinate(&self, k: usize, z: &[f64]) -> (c64, f64, f64) {
        let d = &self.data;
        let n = d.modes();
        let r = &self.roots[k];
        let lambda = self.eigenvalue(k);
        let at = |i: usize| z.get(i).copied().unwrap_or(0.0);
        let zero = c64::new(0.0, 0.0);
        let (mut yv, mut yz, mut yy, mut vv) = (zero, zero, 0.0, 0.0);
        if let Some(exact) = self.exact_vectors(r, lambda) {
            for (i, v, y) in exact {
                yv += y * v;
                yz += y * at(i);
                yy += y.norm_sqr();
                vv += v.norm_sqr();
            }
            return (yz / yv, (yy * vv).sqrt() / yv.norm(), vv);
        }
        let right_scale = d.filter_scale();
        let left_scale = if d.filter.is_some() {
            -right_scale
        } else {
            1.0
        };
        for m in 0..n {
            let (b, s) = (d.actuator[m], d.feedback[m]);
            if b == 0.0 && s == 0.0 {
                continue;
            }
            let (a, c) = self.mode_factors(r, m);
            let inv = (a * c).inv();
            let (vb, ys) = (inv * (b * right_scale), inv * (s * left_scale));
            let (v1, v2) = (vb * d.omegas[m], vb * lambda);
            let (y1, y2) = (ys * (-d.omegas[m]), ys * lambda);
            yv += y1 * v1 + y2 * v2;
            yz += y1 * at(m) + y2 * at(n + m);
            yy += y1.norm_sqr() + y2.norm_sqr();
            vv += v1.norm_sqr() + v2.norm_sqr();
        }
        if let Some(f) = &d.filter {
            let one = c64::new(1.0, 0.0);
            let (v1, v2, y1, y2) = if f.order == 1 {
                (one, zero, one, zero)
            } else {
                (
                    one,
                    lambda / f.cutoff,
                    (lambda + std::f64::consts::SQRT_2 * f.cutoff) / f.cutoff,
                    one,
                )
            };
            yv += y1 * v1 + y2 * v2;
            yz += y1 * at(2 * n) + y2 * at(2 * n + 1);
            yy += y1.norm_sqr() + y2.norm_sqr();
            vv += v1.norm_sqr() + v2.norm_sqr();
        }
        (yz / yv, (yy * vv).sqrt() / yv.norm(), vv)
    }

    /// `‖A v − λ v‖ / ‖v‖` of root `k`'s explicit eigenvector: only the row that closes
    /// the loop is not satisfied identically, by `f(λ)` times a known factor.
    /// `vv`: `‖v‖²` from [`RegularisedLoop::coordinate`].
    pub fn residual(&self, k: usize, vv: f64) -> f64 {
        let r = &self.roots[k];
        if r.exact {
            return 0.0;
        }
        let d = &self.data;
        let (big_f, _, _) = d.pole_free(r);
        let lambda = self.eigenvalue(k);
        // f = F/(λ − π); the row's factor: ‖b‖ (no filter), |λ + ω_c| or |d_H(λ)|/ω_c.
        let e = (d.reference(r) - d.pole(r.pole)) + r.offset;
        let f = if e == c64::new(0.0, 0.0) {
            f64::INFINITY
        } else {
            (big_f / e).norm()
        };
        let factor = match &d.filter {
            None => d.actuator.iter().map(|b| b * b).sum::<f64>().sqrt(),
            Some(filter) => {
                let mut p = c64::new(1.0, 0.0);
                for h in filter.poles.iter().take(filter.count()) {
                    p *= lambda - h;
                }
                if filter.order == 2 {
                    p.norm() / filter.cutoff
                } else {
                    p.norm()
                }
            }
        };
        factor * f / vv.sqrt()
    }
}

/// Solves the loop: Newton from every pole (continued from `hint`, the roots at gain
/// `hint_g`, when given), Aberth–Ehrlich when that fails, certified unless `certified` is
/// `false`.
pub fn solve(
    data: LoopData,
    certified: bool,
    hint: Option<(&[PoleRoot], f64)>,
) -> crate::Result<RegularisedLoop> {
    solve_checked(data, certified, hint).map_err(numerical)
}

/// The stage of this module's failures.
pub const STAGE: &str = "closed-loop eigenvalues (regularised secular equation)";

/// The crate's error for a failure of the general-pole solver, with the route that solves
/// the loops it refuses.
fn numerical(error: GeneralPolesError) -> crate::Error {
    use GeneralPolesError::*;
    let detail = match &error {
        SharedPole { .. } | HalfCoupled { .. } | Defective { .. } => {
            format!("{error}; use simulation.closed_loop = \"dense\"")
        }
        Unsolved(_) => format!("{error}; simulation.closed_loop = \"dense\" solves such loops"),
        _ => error.to_string(),
    };
    crate::Error::Numerical {
        stage: STAGE,
        detail,
    }
}

fn solve_checked(
    data: LoopData,
    certified: bool,
    hint: Option<(&[PoleRoot], f64)>,
) -> Result<RegularisedLoop, GeneralPolesError> {
    let found: GeneralRoots = general_roots(&data, certified, hint)?;
    Ok(RegularisedLoop {
        data,
        roots: found.roots,
        radii: found.radii,
        clustered: found.clustered,
        deflated: found.deflated,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solve_one(omega: f64, zeta: f64, b: f64, g: f64, filter: Option<Filter>) -> Vec<c64> {
        let data = LoopData::new(vec![omega], vec![zeta], vec![b], vec![b], g, filter).unwrap();
        let solved = solve(data, true, None).unwrap();
        (0..solved.roots.len())
            .map(|k| solved.eigenvalue(k))
            .collect()
    }

    #[test]
    fn damped_mode_without_feedback_keeps_its_poles() {
        let roots = solve_one(100.0, 0.02, 1.0, 0.0, None);
        let expected = c64::new(-2.0, 100.0 * (1.0f64 - 0.0004).sqrt());
        assert!(roots.iter().any(|r| (r - expected).norm() < 1e-12));
        assert!(roots.iter().any(|r| (r - expected.conj()).norm() < 1e-12));
    }

    #[test]
    fn one_mode_with_damping_is_the_quadratic() {
        // λ² + (2ζω + g b²) λ + ω² = 0.
        for (omega, zeta, b, g) in [(3.0, 0.01, 0.5, 0.1), (1e4, 0.05, 2e3, 8e-5)] {
            let roots = solve_one(omega, zeta, b, g, None);
            let c = 2.0 * zeta * omega + g * b * b;
            let disc: f64 = c * c - 4.0 * omega * omega;
            let exact = c64::new(-c / 2.0, (-disc).sqrt() / 2.0);
            assert!(
                roots.iter().any(|r| (r - exact).norm() < 1e-12 * omega),
                "{roots:?} vs {exact:?}"
            );
        }
    }
}
