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
//! The method is that of [`crate::numeric::secular`] with complex poles: each root is
//! stored as an offset from a pole (`λ = πᵢ + δ`, every difference `λ − πⱼ` formed as
//! `(πᵢ − πⱼ) + δ`), found by Newton's method on the pole-free `Fᵢ = (λ − πᵢ) f(λ)` from
//! `δ = 0`, with the Aberth–Ehrlich iteration on all roots when Newton fails, and then
//! certified by the Weierstrass–Gerschgorin disks of `det(λ − A)` (exactly one eigenvalue
//! in each isolated disk, `k` in a component of `k`; rounding bounded, radius doubled).
//! Coupled modes sharing a pole exactly are deflated first (`regularised/deflation.rs`,
//! after LAPACK's `dlaed2`), and a root much nearer 0 than its pole is stored from 0
//! ([`PoleRoot::origin`]).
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

use crate::dynamics::Amplifier;

mod certificate;
mod deflation;
mod roots;
mod search;

use search::coupled_roots;

/// Most Newton steps per root.
const MAX_NEWTON_STEPS: usize = 80;

/// Most Aberth sweeps.
const MAX_ABERTH_SWEEPS: usize = 600;

/// Damping ratios within this of 1 are refused (a double pole: a defective plant block).
const CRITICAL_DAMPING_GAP: f64 = 1e-9;

/// The amplifier filter as the loop sees it.
#[derive(Debug, Clone, Copy)]
pub struct Filter {
    /// 1 or 2.
    pub order: u8,
    /// `ω_c` (rad/s).
    pub cutoff: f64,
    /// The numerator `c_H` of `H = c_H / d_H`.
    pub numerator: f64,
    /// Its poles (the second unused for order 1).
    pub poles: [c64; 2],
}

impl Filter {
    /// From the amplifier.
    pub fn new(amplifier: &Amplifier) -> Self {
        let (poles, numerator) = amplifier.poles();
        Filter {
            order: amplifier.order,
            cutoff: amplifier.angular_cutoff(),
            numerator,
            poles: [poles[0], *poles.get(1).unwrap_or(&poles[0])],
        }
    }

    /// Number of filter states (its order).
    pub fn count(&self) -> usize {
        self.order as usize
    }
}

/// The open loop: plant modes, damping, feedback and filter.
#[derive(Debug, Clone)]
pub struct LoopData {
    /// `ωₖ` (rad/s), ascending.
    pub omegas: Vec<f64>,
    /// `ζₖ`.
    pub zetas: Vec<f64>,
    /// `b = Φᵀ D`.
    pub actuator: Vec<f64>,
    /// `s = Φᵀ r`.
    pub feedback: Vec<f64>,
    /// `g = G J1²`.
    pub g: f64,
    /// The amplifier, if any.
    pub filter: Option<Filter>,
    /// The two poles of each mode: `[p, p̄]` (`Im p > 0`) or two real ones.
    mode_poles: Vec<[c64; 2]>,
    /// `Some(i)`: this mode pole equals pole `i` of another coupled mode exactly and is
    /// deflated onto it ([`deflation`]).
    twins: Vec<Option<usize>>,
}

impl LoopData {
    /// Checks and completes the data.
    pub fn new(
        omegas: Vec<f64>,
        zetas: Vec<f64>,
        actuator: Vec<f64>,
        feedback: Vec<f64>,
        g: f64,
        filter: Option<Filter>,
    ) -> crate::Result<Self> {
        Self::checked(omegas, zetas, actuator, feedback, g, filter).map_err(numerical)
    }

    fn checked(
        omegas: Vec<f64>,
        zetas: Vec<f64>,
        actuator: Vec<f64>,
        feedback: Vec<f64>,
        g: f64,
        filter: Option<Filter>,
    ) -> Result<Self, String> {
        let n = omegas.len();
        if zetas.len() != n || actuator.len() != n || feedback.len() != n {
            return Err("inconsistent modal data".into());
        }
        if !g.is_finite()
            || g < 0.0
            || omegas
                .iter()
                .chain(&zetas)
                .chain(&actuator)
                .chain(&feedback)
                .any(|x| !x.is_finite())
        {
            return Err("non-finite modal data or gain".into());
        }
        if omegas.iter().any(|w| *w <= 0.0) || zetas.iter().any(|z| *z < 0.0) {
            return Err("the plant frequencies must be positive, the damping ratios ≥ 0".into());
        }
        let mut mode_poles = Vec::with_capacity(n);
        for (&w, &z) in omegas.iter().zip(&zetas) {
            if (z - 1.0).abs() <= CRITICAL_DAMPING_GAP {
                return Err(format!(
                    "a mode at {:.6e} Hz is critically damped (ζ = {z}): its double pole makes \
                     the loop defective; change the damping slightly",
                    w / (2.0 * std::f64::consts::PI)
                ));
            }
            mode_poles.push(if z < 1.0 {
                let p = c64::new(-z * w, w * ((1.0 - z) * (1.0 + z)).sqrt());
                [p, p.conj()]
            } else {
                let root = ((z - 1.0) * (z + 1.0)).sqrt();
                // The slow pole without cancellation: −ω/(ζ + √(ζ² − 1)).
                [
                    c64::new(-w / (z + root), 0.0),
                    c64::new(-w * (z + root), 0.0),
                ]
            });
        }
        let coupled: Vec<bool> = (0..n)
            .map(|k| g * actuator[k] * feedback[k] != 0.0)
            .collect();
        let twins = deflation::twins(&mode_poles, &coupled)?;
        Ok(LoopData {
            omegas,
            zetas,
            actuator,
            feedback,
            g,
            filter,
            mode_poles,
            twins,
        })
    }

    /// Number of modes `N`.
    pub fn modes(&self) -> usize {
        self.omegas.len()
    }

    /// The state's size `M = 2N + m`.
    pub fn state_size(&self) -> usize {
        2 * self.modes() + self.filter.map_or(0, |f| f.count())
    }

    /// `σ = √(ω_c g)` (1 without a filter).
    pub fn filter_scale(&self) -> f64 {
        self.filter.map_or(1.0, |f| (f.cutoff * self.g).sqrt())
    }

    /// Pole `j`: `2k`, `2k + 1` those of mode `k`, `2N + i` the filter's.
    pub fn pole(&self, j: usize) -> c64 {
        let n2 = 2 * self.modes();
        if j < n2 {
            self.mode_poles[j / 2][j % 2]
        } else {
            self.filter.expect("a filter pole").poles[j - n2]
        }
    }

    fn weight(&self, k: usize) -> f64 {
        self.g * self.actuator[k] * self.feedback[k]
    }

    /// Whether mode `k` is outside the loop (`βₖ = 0`): its poles are eigenvalues.
    fn decoupled(&self, k: usize) -> bool {
        self.weight(k) == 0.0
    }

    /// `(F, F′, bound of the rounding of F)` of `Fᵢ(λ) = (λ − πᵢ) f(λ)` at root `r`
    /// (`i` its pole, `λ` its reference plus its offset).
    fn pole_free(&self, r: &PoleRoot) -> (c64, c64, f64) {
        self.pole_free_at(r.pole, self.reference(r), r.offset)
    }

    /// [`LoopData::pole_free`] at `λ = R + δ` for a reference `R`: `πᵢ` (then `λ − πᵢ = δ`
    /// exactly) or 0 for a root near 0 (`λ = δ`, every `λ − πⱼ = δ − πⱼ`).
    fn pole_free_at(&self, i: usize, reference: c64, delta: c64) -> (c64, c64, f64) {
        let n = self.modes();
        let pi = reference;
        let own_pole = self.pole(i);
        let lambda = pi + delta;
        // `λ − πᵢ` (`δ` exactly when the reference is the pole).
        let e = (pi - own_pole) + delta;
        let own_mode = (i < 2 * n).then_some(i / 2);
        let one = c64::new(1.0, 0.0);
        let (mut s, mut ds, mut size) = (c64::new(0.0, 0.0), c64::new(0.0, 0.0), 0.0);
        let (mut own, mut own_prime) = (c64::new(0.0, 0.0), c64::new(0.0, 0.0));
        for k in 0..n {
            let beta = self.weight(k);
            if beta == 0.0 {
                continue;
            }
            let [p0, p1] = self.mode_poles[k];
            let a = (pi - p0) + delta;
            let c = (pi - p1) + delta;
            // The own mode, and a mode with a pole equal to the own one (deflation): the
            // factor `(λ − πᵢ)` cancels exactly.
            let shared = if Some(k) == own_mode {
                Some(if i % 2 == 0 { c } else { a })
            } else if own_mode.is_some() && own_pole == p0 {
                Some(c)
            } else if own_mode.is_some() && own_pole == p1 {
                Some(a)
            } else {
                None
            };
            if let Some(other) = shared {
                let inv = other.inv();
                own += inv * beta;
                own_prime -= (inv * inv) * beta;
                continue;
            }
            // 1/(a c) once; (1/a + 1/c) = (a + c)/(a c).
            let inv = (a * c).inv();
            let t = inv * beta;
            s += t;
            ds -= t * (a + c) * inv;
            size += t.re.abs() + t.im.abs();
        }
        // The filter factor without the own pole: Φ̃ = c_H / Π (λ − hⱼ), L = Σ 1/(λ − hⱼ).
        let (mut phi, mut log) = (one, c64::new(0.0, 0.0));
        if let Some(filter) = &self.filter {
            phi = c64::new(filter.numerator, 0.0);
            for (j, h) in filter.poles.iter().take(filter.count()).enumerate() {
                if i == 2 * n + j {
                    continue;
                }
                let eh = (pi - h) + delta;
                phi /= eh;
                log += eh.inv();
            }
        }
        let phi_lambda = phi * lambda;
        let phi_lambda_prime = phi * (one - lambda * log);
        let (f, f_prime, magnitude) = if own_mode.is_some() {
            let inner = e * s + own;
            (
                e + phi_lambda * inner,
                one + phi_lambda_prime * inner + phi_lambda * (s + e * ds + own_prime),
                e.norm() + phi_lambda.norm() * (e.norm() * size + own.norm()),
            )
        } else {
            (
                e + phi_lambda * s,
                one + phi_lambda_prime * s + phi_lambda * ds,
                e.norm() + phi_lambda.norm() * size,
            )
        };
        let terms = n as f64 + 8.0;
        // The rounding of `e` itself when the reference is not the pole, times `∂F/∂e`
        // (1, or `1 + Φλ s` with the own mode).
        let e_error = if reference == own_pole {
            0.0
        } else {
            let sensitivity = if own_mode.is_some() {
                1.0 + (phi_lambda * s).norm()
            } else {
                1.0
            };
            2.0 * f64::EPSILON * (own_pole.norm() + lambda.norm()) * sensitivity
        };
        (
            f,
            f_prime,
            16.0 * terms * f64::EPSILON * magnitude + e_error,
        )
    }

    /// The reference point of root `r`: its pole, or 0 ([`PoleRoot::origin`]).
    fn reference(&self, r: &PoleRoot) -> c64 {
        if r.origin {
            c64::new(0.0, 0.0)
        } else {
            self.pole(r.pole)
        }
    }

    /// `λ = R + δ` of root `r` (`R` its reference).
    fn value(&self, r: &PoleRoot) -> c64 {
        self.reference(r) + r.offset
    }

    /// `p(λ)/p′(λ)` of `p = d_H Π dₖ f` over the coupled modes, and whether `f(λ)` is at
    /// its rounding level.
    fn newton_correction(&self, lambda: c64) -> (c64, bool) {
        let one = c64::new(1.0, 0.0);
        let (mut s, mut ds, mut log, mut size) = (
            c64::new(0.0, 0.0),
            c64::new(0.0, 0.0),
            c64::new(0.0, 0.0),
            0.0,
        );
        for k in 0..self.modes() {
            let beta = self.weight(k);
            if beta == 0.0 {
                continue;
            }
            let [p0, p1] = self.mode_poles[k];
            let (ia, ic) = ((lambda - p0).inv(), (lambda - p1).inv());
            let t = ia * ic * beta;
            s += t;
            ds -= t * (ia + ic);
            log += ia + ic;
            size += t.re.abs() + t.im.abs();
        }
        let (mut phi, mut phi_log) = (one, c64::new(0.0, 0.0));
        if let Some(filter) = &self.filter {
            phi = c64::new(filter.numerator, 0.0);
            for h in filter.poles.iter().take(filter.count()) {
                let e = lambda - h;
                phi /= e;
                phi_log += e.inv();
            }
            log += phi_log;
        }
        // The deflated poles are not roots of the deflated polynomial.
        for (j, _) in self.twins.iter().enumerate().filter(|(_, t)| t.is_some()) {
            log -= (lambda - self.pole(j)).inv();
        }
        let f = one + phi * lambda * s;
        let f_prime = phi * (one - lambda * phi_log) * s + phi * lambda * ds;
        let at_rounding = f.norm()
            <= 16.0
                * (self.modes() as f64 + 8.0)
                * f64::EPSILON
                * (1.0 + (phi * lambda).norm() * size);
        (f / (f_prime + f * log), at_rounding)
    }

    /// The poles of the coupled part, as indices.
    fn coupled_poles(&self) -> Vec<usize> {
        let n = self.modes();
        let mut poles: Vec<usize> = (0..n)
            .filter(|&k| !self.decoupled(k))
            .flat_map(|k| [2 * k, 2 * k + 1])
            .filter(|&j| self.twins[j].is_none())
            .collect();
        if self.g > 0.0 {
            if let Some(f) = &self.filter {
                poles.extend((0..f.count()).map(|j| 2 * n + j));
            }
        }
        poles
    }
}

/// One eigenvalue `λ = π + δ` of the loop (or `λ = δ`, [`PoleRoot::origin`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoleRoot {
    /// Index of its pole ([`LoopData::pole`]): the factor `(λ − π)` taken out of `f` for
    /// it, one root per pole.
    pub pole: usize,
    /// `λ − π` (1/s), or `λ` itself when `origin`.
    pub offset: c64,
    /// `true` when `λ` is the pole exactly (a decoupled mode, a deflated twin, or `g = 0`).
    pub exact: bool,
    /// `true` when the offset is measured from 0 (`λ = δ`): a root with `|λ| ≤ 1e-6 |π|`,
    /// which `π + δ` would quantise to `ε |π|`, or the conjugate of a root on a pole that is
    /// not the conjugate of its own (so that the pair is exactly conjugate).
    pub origin: bool,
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
        let [p0, p1] = self.data.mode_poles[k];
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
        if let Some(twin) = d.twins.get(r.pole).copied().flatten() {
            let modes = (twin / 2, r.pole / 2);
            let (vectors, _) =
                deflation::deflated_vectors(n, modes, &d.omegas, &d.actuator, &d.feedback, lambda);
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

fn numerical(detail: String) -> crate::Error {
    crate::Error::Numerical {
        stage: STAGE,
        detail,
    }
}

fn solve_checked(
    data: LoopData,
    certified: bool,
    hint: Option<(&[PoleRoot], f64)>,
) -> Result<RegularisedLoop, String> {
    let (mut roots, mut all_radii) = deflation::exact_roots(&data)?;
    let mut starts = vec![c64::new(0.0, 0.0); data.state_size()];
    if let Some((previous, previous_g)) = hint {
        if previous_g > 0.0 && data.g > 0.0 {
            let size = starts.len();
            for r in previous
                .iter()
                .filter(|r| !r.exact && !r.origin && r.pole < size)
            {
                starts[r.pole] = r.offset * (data.g / previous_g);
            }
        }
    }
    let (all, radii, clustered) = coupled_roots(&data, certified, &starts)?;
    roots.extend(all);
    all_radii.extend(radii);
    Ok(RegularisedLoop {
        data,
        roots,
        radii: all_radii,
        clustered,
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
