//! The data of the general-pole secular equation (plant poles, weights, filter) and its
//! pole-free evaluations: `Fᵢ = (λ − πᵢ) f(λ)` from an offset, and `p/p′` of the monic
//! determinant for the Aberth–Ehrlich iteration.

use faer::c64;

use super::deflation;
use crate::numeric::secular::error::GeneralPolesError;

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
    pub(super) mode_poles: Vec<[c64; 2]>,
    /// `Some(i)`: this mode pole equals pole `i` of another coupled mode exactly and is
    /// deflated onto it ([`deflation`]).
    pub(super) twins: Vec<Option<usize>>,
}

impl LoopData {
    /// Checks and completes the data: the modes `(ω, ζ)`, the coupling `(b, s, g)` and the
    /// filter; the poles of every mode and the twins to deflate.
    pub fn checked(
        (omegas, zetas): (Vec<f64>, Vec<f64>),
        (actuator, feedback, g): (Vec<f64>, Vec<f64>, f64),
        filter: Option<Filter>,
    ) -> Result<Self, GeneralPolesError> {
        let n = omegas.len();
        if zetas.len() != n || actuator.len() != n || feedback.len() != n {
            return Err(GeneralPolesError::Inconsistent);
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
            return Err(GeneralPolesError::NonFinite);
        }
        if omegas.iter().any(|w| *w <= 0.0) || zetas.iter().any(|z| *z < 0.0) {
            return Err(GeneralPolesError::OutOfRange);
        }
        let mut mode_poles = Vec::with_capacity(n);
        for (&w, &z) in omegas.iter().zip(&zetas) {
            if (z - 1.0).abs() <= CRITICAL_DAMPING_GAP {
                return Err(GeneralPolesError::CriticallyDamped {
                    frequency_hz: w / (2.0 * std::f64::consts::PI),
                    zeta: z,
                });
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

    /// The two poles `[p, p̄]` (or two real ones) of mode `k`.
    pub(crate) fn mode_poles(&self, k: usize) -> [c64; 2] {
        self.mode_poles[k]
    }

    /// `Some(i)`: pole `j` is deflated onto its twin, pole `i` of another coupled mode.
    pub(crate) fn twin(&self, j: usize) -> Option<usize> {
        self.twins.get(j).copied().flatten()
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

    pub(super) fn weight(&self, k: usize) -> f64 {
        self.g * self.actuator[k] * self.feedback[k]
    }

    /// Whether mode `k` is outside the loop (`βₖ = 0`): its poles are eigenvalues.
    pub(super) fn decoupled(&self, k: usize) -> bool {
        self.weight(k) == 0.0
    }

    /// `(F, F′, bound of the rounding of F)` of `Fᵢ(λ) = (λ − πᵢ) f(λ)` at root `r`
    /// (`i` its pole, `λ` its reference plus its offset).
    pub(crate) fn pole_free(&self, r: &PoleRoot) -> (c64, c64, f64) {
        self.pole_free_at(r.pole, self.reference(r), r.offset)
    }

    /// [`LoopData::pole_free`] at `λ = R + δ` for a reference `R`: `πᵢ` (then `λ − πᵢ = δ`
    /// exactly) or 0 for a root near 0 (`λ = δ`, every `λ − πⱼ = δ − πⱼ`).
    pub(super) fn pole_free_at(&self, i: usize, reference: c64, delta: c64) -> (c64, c64, f64) {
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
    pub(crate) fn reference(&self, r: &PoleRoot) -> c64 {
        if r.origin {
            c64::new(0.0, 0.0)
        } else {
            self.pole(r.pole)
        }
    }

    /// `λ = R + δ` of root `r` (`R` its reference).
    pub(crate) fn value(&self, r: &PoleRoot) -> c64 {
        self.reference(r) + r.offset
    }

    /// `p(λ)/p′(λ)` of `p = d_H Π dₖ f` over the coupled modes, and whether `f(λ)` is at
    /// its rounding level.
    pub(super) fn newton_correction(&self, lambda: c64) -> (c64, bool) {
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
    pub(super) fn coupled_poles(&self) -> Vec<usize> {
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
