//! The unit tests' beams, tip bodies and comparison helper, shared by the submodules' tests,
//! and where their reference values come from.

use super::beam::{SegmentTheory, TipBody, UniformBeam};
use super::cantilever::Cantilever;
use super::params::frequency_scale;

// -----------------------------------------------------------------------------------
// Test beams. Rectangular steel section: L = 0.5 m, width 0.03 m, h = L/(L/h),
// E = 210 GPa, ν = 0.3, ρ = 7850 kg/m³, k = 5/6 (so I₃/I₁ = h²/12, s² = 3.12 r²).
//
// Reference values marked "mpmath shooting" come from an independent script (kept out
// of the repository) that integrates the *dimensional* equations in 40-digit arithmetic
// with the exact transfer matrix and solves the free-end conditions; its seeds and root
// counts come from a Chebyshev collocation eigenproblem of the same equations and
// boundary rows (A v = ω² B v; N = 90…160 points for Timoshenko, 34…42 for EB; no root
// bracketing), which agreed with every shooting value to < 3e-6 (Timoshenko) and
// < 3e-5 (EB) for L/h = 2, 3, 5, 10, 20, 50, 100, tips none/"body"/"heavy", 12 modes;
// `analytical` reproduces all 42 of those spectra to ≤ 7e-16. Essential part:
//
//   mp.mp.dps = 40
//   # y = (W, φ, Q = kGA (W′+φ), M = EI φ′);  W′ = Q/kGA − φ,  φ′ = M/EI,
//   # Q′ = −ω² I₁ W,  M′ = Q − ω² I₃ φ   (EB: W′ = −φ, I₃ = 0)
//   A = mp.matrix([[0, -1, 1/kGA, 0], [0, 0, 0, 1/EI],
//                  [-w*w*I1, 0, 0, 0], [0, -w*w*I3, 1, 0]])
//   T = mp.expm(A * L)                       # y(L) = T y(0),  y(0) = (0, 0, Q0, M0)
//   for col in (2, 3):
//       W, ph, Q, M = (T[i, col] for i in range(4))
//       r1 = Q - w*w*Mt*(W - c*ph)           # shear BC with tip body
//       r2 = M + w*w*Mt*c*(W - c*ph) - w*w*Io*ph   # moment BC with tip body
//   det = r1[Q0]*r2[M0] - r2[Q0]*r1[M0];  mp.findroot(det, seed, tol=1e-60)
//   # accepted only if det changes sign over root·(1 ± 1e-25)
//
// Tip bodies: "body" = (M_t, c, I_o) = (5 kg, 0.04 m, 0.01 kg·m²);
// "heavy" = (20 I₁L, 0.1 m, 0.05 kg·m²).
// -----------------------------------------------------------------------------------

pub(super) fn rect(slenderness: f64) -> UniformBeam {
    let (l, b, e, nu, rho, k) = (0.5, 0.03, 210e9, 0.3, 7850.0, 5.0 / 6.0);
    let h = l / slenderness;
    let g = e / (2.0 * (1.0 + nu));
    let area = b * h;
    let second_moment = b * h.powi(3) / 12.0;
    UniformBeam {
        mass_per_length: rho * area,
        rotary_inertia_per_length: rho * second_moment,
        bending_stiffness: e * second_moment,
        shear_stiffness: k * g * area,
        length: l,
    }
}

pub(super) const BODY: TipBody = TipBody {
    mass: 5.0,
    offset: 0.04,
    rotary_inertia: 0.01,
};

pub(super) fn heavy(beam: &UniformBeam) -> TipBody {
    TipBody {
        mass: 20.0 * beam.mass_per_length * beam.length,
        offset: 0.1,
        rotary_inertia: 0.05,
    }
}

pub(super) fn lambda(beam: &UniformBeam, omega: f64) -> f64 {
    (omega / frequency_scale(beam)).sqrt()
}

pub(super) fn assert_close(got: &[f64], expected: &[f64], tol: f64, what: &str) {
    assert_eq!(got.len(), expected.len(), "{what}: length");
    for (k, (g, e)) in got.iter().zip(expected).enumerate() {
        let rel = (g / e - 1.0).abs();
        assert!(
            rel <= tol,
            "{what}: mode {}: got {g}, expected {e}, rel {rel:e}",
            k + 1
        );
    }
}

/// The first `n` natural frequencies (rad/s) of the cantilever under `theory`.
fn cantilever(
    theory: SegmentTheory,
    beam: &UniformBeam,
    tip: Option<&TipBody>,
    n: usize,
) -> Vec<f64> {
    let cantilever = Cantilever::new(theory, beam, tip).unwrap();
    cantilever.frequencies(n).unwrap()
}

/// The first `n` natural frequencies (rad/s) of the Timoshenko cantilever.
pub(super) fn timoshenko(beam: &UniformBeam, tip: Option<&TipBody>, n: usize) -> Vec<f64> {
    cantilever(SegmentTheory::Timoshenko, beam, tip, n)
}

/// The first `n` natural frequencies (rad/s) of the Euler–Bernoulli cantilever.
pub(super) fn euler_bernoulli(beam: &UniformBeam, tip: Option<&TipBody>, n: usize) -> Vec<f64> {
    cantilever(SegmentTheory::EulerBernoulli, beam, tip, n)
}
