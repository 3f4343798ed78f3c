//! Static tip deflections of the uniform cantilever under a transverse tip force.

use super::UniformBeam;

/// Static tip deflection of a cantilever under tip load P: P L³/(3EI) + P L/kGA.
///
/// Bending plus shear deflection of a Timoshenko cantilever under a transverse tip force
/// `P` (N), in the direction of `P` (m).
pub fn timoshenko_tip_deflection(beam: &UniformBeam, load: f64) -> f64 {
    let l = beam.length;
    load * l.powi(3) / (3.0 * beam.bending_stiffness) + load * l / beam.shear_stiffness
}

/// P L³/(3 EI)
///
/// Static tip deflection (m) of an Euler–Bernoulli cantilever under a tip force `P` (N).
pub fn euler_bernoulli_tip_deflection(beam: &UniformBeam, load: f64) -> f64 {
    load * beam.length.powi(3) / (3.0 * beam.bending_stiffness)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytical::root_counting::{mat2_inv, segment_stiffness};
    use crate::analytical::test_beams::rect;
    use crate::analytical::{Params, Theory};

    #[test]
    fn static_tip_deflections() {
        // P L³/(3EI) (+ P L/kGA for Timoshenko), checked against the transfer-matrix
        // machinery at ω = 0 (flexibility of the whole beam as a single segment: w/L per
        // unit V = P L²/EI is 1/3 + s²), which exercises the shear/moment sign conventions.
        let beam = rect(4.0);
        let p = 1234.5;
        let eb = euler_bernoulli_tip_deflection(&beam, p);
        let t = timoshenko_tip_deflection(&beam, p);
        let l = beam.length;
        assert!((eb / (p * l.powi(3) / (3.0 * beam.bending_stiffness)) - 1.0).abs() < 1e-15);
        assert!((t - eb - p * l / beam.shear_stiffness).abs() < 1e-15 * t);
        let params = Params::new(&beam, None, Theory::Timoshenko);
        let (_, _, _, k22) = segment_stiffness(0.0, params.s2, params.r2);
        let flexibility = mat2_inv(&k22);
        let w = flexibility[0][0] * p * l * l / beam.bending_stiffness * l;
        assert!((w / t - 1.0).abs() < 1e-12, "{w} vs {t}");
        let rigid = UniformBeam {
            shear_stiffness: f64::INFINITY,
            ..beam
        };
        assert_eq!(timoshenko_tip_deflection(&rigid, p), eb);
    }
}
