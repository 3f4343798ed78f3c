//! The roots known exactly: the poles of the modes outside the loop (and of a filter that
//! nothing reaches, `g = 0`), and the deflated twins ([`super::deflation`]).

use faer::c64;

use super::data::{LoopData, PoleRoot};
use super::deflation::deflated_vectors;
use crate::numeric::secular::error::GeneralPolesError;

/// The exact roots and their radii: the poles of the decoupled modes and of a filter that
/// nothing reaches (`g = 0`), and the deflated twins (radius 0). A mode whose `g bₖ sₖ`
/// underflows to 0 with `bₖ, sₖ ≠ 0` is decoupled to rounding; its radius is the
/// first-order shift of its poles, in log₂ (it underflows to 0 unless `|p − p̄|` is tiny):
///
/// ```text
/// |λ − p| ≈ |g bₖ sₖ| |H(p) p| / |p − p̄| · 1/|1 + H(p) p Σ_{m≠k} βₘ/dₘ(p)|,  radius 4×
/// ```
pub(super) fn exact_roots(data: &LoopData) -> Result<(Vec<PoleRoot>, Vec<f64>), GeneralPolesError> {
    let n = data.modes();
    let mut roots: Vec<PoleRoot> = Vec::new();
    let mut radii = Vec::new();
    let exact = |pole| PoleRoot {
        pole,
        offset: c64::new(0.0, 0.0),
        exact: true,
        origin: false,
    };
    for k in (0..n).filter(|&k| data.decoupled(k)) {
        let (b, s) = (data.actuator[k], data.feedback[k]);
        if (b != 0.0 || s != 0.0) && data.g > 0.0 && (b == 0.0 || s == 0.0) {
            return Err(GeneralPolesError::HalfCoupled {
                mode: k,
                actuator: b,
                feedback: s,
            });
        }
        for side in 0..2 {
            roots.push(exact(2 * k + side));
            radii.push(if b != 0.0 && data.g > 0.0 {
                underflow_radius(data, k, side)
            } else {
                0.0
            });
        }
    }
    if let Some(f) = &data.filter {
        if data.g == 0.0 {
            for j in 0..f.count() {
                roots.push(exact(2 * n + j));
                radii.push(0.0);
            }
        }
    }
    for (j, twin) in data.twins.iter().enumerate() {
        let Some(i) = twin else { continue };
        let p = data.pole(j);
        let (_, yv) = deflated_vectors(
            n,
            (i / 2, j / 2),
            &data.omegas,
            &data.actuator,
            &data.feedback,
            p,
        );
        if yv == c64::new(0.0, 0.0) {
            return Err(GeneralPolesError::Defective {
                pole: p,
                first: i / 2,
                second: j / 2,
            });
        }
        roots.push(exact(j));
        radii.push(0.0);
    }
    Ok((roots, radii))
}

/// The radius of [`exact_roots`] for pole `side` of mode `k` with an underflowing weight.
fn underflow_radius(data: &LoopData, k: usize, side: usize) -> f64 {
    let p = data.pole(2 * k + side);
    let other = data.pole(2 * k + 1 - side);
    let mut h = c64::new(1.0, 0.0);
    if let Some(f) = &data.filter {
        h = c64::new(f.numerator, 0.0);
        for q in f.poles.iter().take(f.count()) {
            h /= p - q;
        }
    }
    let hp = h * p;
    let mut rest = c64::new(0.0, 0.0);
    for m in (0..data.modes()).filter(|&m| m != k && !data.decoupled(m)) {
        let [p0, p1] = data.mode_poles[m];
        rest += ((p - p0) * (p - p1)).inv() * data.weight(m);
    }
    let denominator = (c64::new(1.0, 0.0) + hp * rest).norm();
    let log = data.g.log2()
        + data.actuator[k].abs().log2()
        + data.feedback[k].abs().log2()
        + hp.norm().log2()
        - (p - other).norm().log2()
        - denominator.log2()
        + 2.0;
    let radius = log.clamp(-1100.0, 1100.0).exp2();
    if radius.is_finite() {
        radius
    } else {
        f64::INFINITY
    }
}
