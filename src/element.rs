//! The Friedman–Kosmatka Timoshenko element and the Euler–Bernoulli element
//! (paper eqs. 22–28, with the misprint of eq. 24a fixed as in `physics-notes.md`).
//!
//! Both elements use the nodal degrees of freedom `Δ = (W₁, φ₁, W₂, φ₂)` (eq. 23): deflection
//! `W` (m) and section rotation `φ` (rad) about +y with `u = zφ`. For Euler–Bernoulli the
//! rigidity ratio is `ν = 0` and the same shape functions satisfy `N^φ = −dN^w/dx`, i.e.
//! `φ = −W′`, so the two models share their DOFs and can exchange states and controllers.
//! (The paper's remark on flipping the signs of the 2nd and 4th shape functions for
//! Euler–Bernoulli refers to a slope DOF `θ = W′`; with the rotation DOF used here no flip
//! is needed: the functions of eq. 24 at `ν = 0` already give `φ = −W′`.)
//!
//! Local coordinate `ξ = η/h_e ∈ [0, 1]`, element length `h_e` (m).

use serde::{Deserialize, Serialize};

use crate::laminate::Section;

/// Beam theory of a model (and of a controller).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Theory {
    /// Shear-deformable beam with rotary inertia (eqs. 8–10, 24 with `ν > 0`, 26a, 27a).
    Timoshenko,
    /// Shear-rigid beam without rotary inertia (eqs. 11–12, 24 with `ν = 0`, 26b, 27b).
    EulerBernoulli,
}

impl Theory {
    /// Both theories, Euler–Bernoulli first (the order of the paper's comparisons).
    pub const ALL: [Theory; 2] = [Theory::EulerBernoulli, Theory::Timoshenko];

    /// The case-file spelling (`timoshenko`, `euler-bernoulli`).
    pub fn key(self) -> &'static str {
        match self {
            Theory::Timoshenko => "timoshenko",
            Theory::EulerBernoulli => "euler-bernoulli",
        }
    }
}

impl std::fmt::Display for Theory {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Theory::Timoshenko => "Timoshenko",
            Theory::EulerBernoulli => "Euler–Bernoulli",
        })
    }
}

/// A 4×4 element matrix in the DOF order `(W₁, φ₁, W₂, φ₂)`.
pub type ElementMatrix = [[f64; 4]; 4];

/// A 4-vector of element shape-function values in the DOF order `(W₁, φ₁, W₂, φ₂)`.
pub type ElementVector = [f64; 4];

/// Rigidity ratio `ν` of an element (after eq. 24):
///
/// ```text
/// ν = 12 (EI)ᵇ / (h_e² (GA)ᵇ)   Timoshenko
/// ν = 0                          Euler–Bernoulli
/// ```
pub(crate) fn rigidity_ratio(theory: Theory, section: &Section, element_length: f64) -> f64 {
    match theory {
        Theory::Timoshenko => {
            12.0 * section.bending_stiffness
                / (element_length * element_length * section.shear_stiffness)
        }
        Theory::EulerBernoulli => 0.0,
    }
}

/// Deflection shape functions `N^w(ξ)` (eq. 24a, third entry corrected to `2ξ³`):
///
/// ```text
/// N^w₁ =  (2ξ³ − 3ξ² − νξ + 1 + ν) / (1+ν)
/// N^w₂ = −h_e (ξ³ − (2 + ν/2)ξ² + (1 + ν/2)ξ) / (1+ν)
/// N^w₃ = −(2ξ³ − 3ξ² − νξ) / (1+ν)
/// N^w₄ = −h_e (ξ³ − (1 − ν/2)ξ² − (ν/2)ξ) / (1+ν)
/// ```
pub(crate) fn deflection_shape(xi: f64, nu: f64, element_length: f64) -> ElementVector {
    let (h, s) = (element_length, 1.0 / (1.0 + nu));
    let (x2, x3) = (xi * xi, xi * xi * xi);
    [
        s * (2.0 * x3 - 3.0 * x2 - nu * xi + 1.0 + nu),
        -h * s * (x3 - (2.0 + 0.5 * nu) * x2 + (1.0 + 0.5 * nu) * xi),
        -s * (2.0 * x3 - 3.0 * x2 - nu * xi),
        -h * s * (x3 - (1.0 - 0.5 * nu) * x2 - 0.5 * nu * xi),
    ]
}

/// Slope of the deflection shape functions, `dN^w/dx = (1/h_e) dN^w/dξ` (1/m for the W
/// entries, dimensionless for the φ entries):
///
/// ```text
/// h_e dN^w₁/dx =  (6ξ² − 6ξ − ν) / (1+ν)
/// h_e dN^w₂/dx = −h_e (3ξ² − (4 + ν)ξ + 1 + ν/2) / (1+ν)
/// h_e dN^w₃/dx = −(6ξ² − 6ξ − ν) / (1+ν)
/// h_e dN^w₄/dx = −h_e (3ξ² − (2 − ν)ξ − ν/2) / (1+ν)
/// ```
pub(crate) fn deflection_shape_slope(xi: f64, nu: f64, element_length: f64) -> ElementVector {
    let (h, s) = (element_length, 1.0 / (1.0 + nu));
    let x2 = xi * xi;
    [
        s * (6.0 * x2 - 6.0 * xi - nu) / h,
        -s * (3.0 * x2 - (4.0 + nu) * xi + 1.0 + 0.5 * nu),
        -s * (6.0 * x2 - 6.0 * xi - nu) / h,
        -s * (3.0 * x2 - (2.0 - nu) * xi - 0.5 * nu),
    ]
}

/// Rotation shape functions `N^φ(ξ)` (eq. 24b):
///
/// ```text
/// N^φ₁ = −6 (ξ² − ξ) / ((1+ν) h_e)
/// N^φ₂ =  (3ξ² − (4 + ν)ξ + 1 + ν) / (1+ν)
/// N^φ₃ =  6 (ξ² − ξ) / ((1+ν) h_e)
/// N^φ₄ =  (3ξ² − (2 − ν)ξ) / (1+ν)
/// ```
pub(crate) fn rotation_shape(xi: f64, nu: f64, element_length: f64) -> ElementVector {
    let (h, s) = (element_length, 1.0 / (1.0 + nu));
    let x2 = xi * xi;
    [
        -6.0 * s * (x2 - xi) / h,
        s * (3.0 * x2 - (4.0 + nu) * xi + 1.0 + nu),
        6.0 * s * (x2 - xi) / h,
        s * (3.0 * x2 - (2.0 - nu) * xi),
    ]
}

/// Derivative of the rotation shape functions, `dN^φ/dx` (the curvature `κ = φ′`, eq. 2a):
///
/// ```text
/// h_e dN^φ₁/dx = −6 (2ξ − 1) / ((1+ν) h_e)
/// h_e dN^φ₂/dx =  (6ξ − (4 + ν)) / (1+ν)
/// h_e dN^φ₃/dx =  6 (2ξ − 1) / ((1+ν) h_e)
/// h_e dN^φ₄/dx =  (6ξ − (2 − ν)) / (1+ν)
/// ```
pub(crate) fn rotation_shape_slope(xi: f64, nu: f64, element_length: f64) -> ElementVector {
    let (h, s) = (element_length, 1.0 / (1.0 + nu));
    [
        -6.0 * s * (2.0 * xi - 1.0) / (h * h),
        s * (6.0 * xi - (4.0 + nu)) / h,
        6.0 * s * (2.0 * xi - 1.0) / (h * h),
        s * (6.0 * xi - (2.0 - nu)) / h,
    ]
}

/// Gauss–Legendre points and weights on `[0, 1]`, 4 points: exact for polynomials up to
/// degree 7. The integrands below are of degree ≤ 6 (`N^w N^wᵀ`), so the matrices are the
/// exact integrals of eqs. 26–27.
const GAUSS_POINTS: [(f64, f64); 4] = {
    const A: f64 = 0.339_981_043_584_856_26;
    const B: f64 = 0.861_136_311_594_052_6;
    const WA: f64 = 0.652_145_154_862_546_1;
    const WB: f64 = 0.347_854_845_137_453_9;
    [
        (0.5 * (1.0 - B), 0.5 * WB),
        (0.5 * (1.0 - A), 0.5 * WA),
        (0.5 * (1.0 + A), 0.5 * WA),
        (0.5 * (1.0 + B), 0.5 * WB),
    ]
};

/// The element matrix `∫₀^{h_e} [ c₁ N₁ N₁ᵀ + c₂ N₂ N₂ᵀ ] dη` of eqs. 26–27 by
/// [`GAUSS_POINTS`], `element_length = h_e`: `terms(ξ, ν)` gives `[(N₁, c₁), (N₂, c₂)]` at
/// `ξ`, the term of both theories and the one Timoshenko adds (Euler–Bernoulli drops it).
fn integrate(
    theory: Theory,
    section: &Section,
    element_length: f64,
    terms: impl Fn(f64, f64) -> [(ElementVector, f64); 2],
) -> ElementMatrix {
    let nu = rigidity_ratio(theory, section, element_length);
    let mut matrix = [[0.0; 4]; 4];
    for (xi, weight) in GAUSS_POINTS {
        let dx = weight * element_length;
        let [(both, c_both), (timoshenko, c_timoshenko)] = terms(xi, nu);
        add_outer(&mut matrix, &both, c_both * dx);
        if theory == Theory::Timoshenko {
            add_outer(&mut matrix, &timoshenko, c_timoshenko * dx);
        }
    }
    matrix
}

/// Adds `factor · a aᵀ` to `matrix`.
fn add_outer(matrix: &mut ElementMatrix, a: &ElementVector, factor: f64) {
    for i in 0..4 {
        for j in 0..4 {
            matrix[i][j] += factor * a[i] * a[j];
        }
    }
}

/// Consistent element mass matrix (eq. 26):
///
/// ```text
/// Timoshenko (26a):       Mₑ = ∫₀^{h_e} [ I1 N^w N^wᵀ + I3 N^φ N^φᵀ ] dη
/// Euler–Bernoulli (26b):  Mₑ = ∫₀^{h_e}   I1 N^w N^wᵀ dη             (no rotary inertia)
/// ```
/// `I1` (kg/m), `I3` (kg·m) from `section`; `element_length = h_e` (m).
pub(crate) fn mass_matrix(theory: Theory, section: &Section, element_length: f64) -> ElementMatrix {
    integrate(theory, section, element_length, |xi, nu| {
        [
            (
                deflection_shape(xi, nu, element_length),
                section.mass_per_length,
            ),
            (
                rotation_shape(xi, nu, element_length),
                section.rotary_inertia,
            ),
        ]
    })
}

/// Element stiffness matrix (eq. 27):
///
/// ```text
/// Timoshenko (27a):       Kₑ = ∫ [ (EI)ᵇ N^φ′ N^φ′ᵀ + (GA)ᵇ (N^φ + N^w′)(N^φ + N^w′)ᵀ ] dη
/// Euler–Bernoulli (27b):  Kₑ = ∫   (EI)ᵇ N^φ′ N^φ′ᵀ dη        (ν = 0, N^φ′ = −N^w″)
/// ```
/// `EI` (N·m²), `kGA` (N) from `section`; `element_length = h_e` (m).
pub(crate) fn stiffness_matrix(
    theory: Theory,
    section: &Section,
    element_length: f64,
) -> ElementMatrix {
    integrate(theory, section, element_length, |xi, nu| {
        let rotation = rotation_shape(xi, nu, element_length);
        let slope = deflection_shape_slope(xi, nu, element_length);
        let shear_strain: ElementVector = std::array::from_fn(|i| rotation[i] + slope[i]);
        [
            (
                rotation_shape_slope(xi, nu, element_length),
                section.bending_stiffness,
            ),
            (shear_strain, section.shear_stiffness),
        ]
    })
}

/// Element actuator vector (eq. 28) for an actuator pair covering the element:
///
/// ```text
/// Dₑ = ∫₀^{h_e} dN^φ/dη dη = N^φ(1) − N^φ(0) = (0, −1, 0, 1)
/// ```
/// The generalised force of the actuation moment `M^a = J1 V` is `Dₑ M^a`. Summed over a
/// fully covered beam it is a concentrated moment `M^a` at the free end.
pub(crate) fn actuator_vector(nu: f64, element_length: f64) -> ElementVector {
    let start = rotation_shape(0.0, nu, element_length);
    let end = rotation_shape(1.0, nu, element_length);
    std::array::from_fn(|i| end[i] - start[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    const NU: f64 = 0.37;
    const H: f64 = 0.013;

    #[test]
    fn shape_functions_interpolate_the_nodal_values() {
        // Reference: the defining nodal conditions of eq. 24 (physics notes, "Element").
        for nu in [0.0, NU] {
            let close =
                |a: ElementVector, b: [f64; 4]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-14);
            assert!(close(deflection_shape(0.0, nu, H), [1.0, 0.0, 0.0, 0.0]));
            assert!(close(deflection_shape(1.0, nu, H), [0.0, 0.0, 1.0, 0.0]));
            assert!(close(rotation_shape(0.0, nu, H), [0.0, 1.0, 0.0, 0.0]));
            assert!(close(rotation_shape(1.0, nu, H), [0.0, 0.0, 0.0, 1.0]));
        }
    }

    #[test]
    fn shear_strain_is_constant_over_the_element() {
        // Friedman & Kosmatka (1993): the interpolation makes γ = W′ + φ constant, which is
        // what removes shear locking.
        let at = |xi: f64| {
            let (w, p) = (deflection_shape_slope(xi, NU, H), rotation_shape(xi, NU, H));
            std::array::from_fn::<f64, 4, _>(|i| w[i] + p[i])
        };
        let first = at(0.0);
        for xi in [0.2, 0.5, 0.9, 1.0] {
            for (a, b) in at(xi).iter().zip(first) {
                assert!((a - b).abs() < 1e-12 * (1.0 + b.abs()));
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let step = 1e-6;
        for xi in [0.1, 0.45, 0.8] {
            let (wp, wm) = (
                deflection_shape(xi + step, NU, H),
                deflection_shape(xi - step, NU, H),
            );
            let (pp, pm) = (
                rotation_shape(xi + step, NU, H),
                rotation_shape(xi - step, NU, H),
            );
            let ws = deflection_shape_slope(xi, NU, H);
            let ps = rotation_shape_slope(xi, NU, H);
            for i in 0..4 {
                let dw = (wp[i] - wm[i]) / (2.0 * step * H);
                let dp = (pp[i] - pm[i]) / (2.0 * step * H);
                assert!((dw - ws[i]).abs() < 1e-6 * (1.0 + ws[i].abs()), "dN^w_{i}");
                assert!((dp - ps[i]).abs() < 1e-6 * (1.0 + ps[i].abs()), "dN^φ_{i}");
            }
        }
    }

    #[test]
    fn euler_bernoulli_functions_give_rotation_equal_to_minus_slope() {
        // Physics notes: with ν = 0, N^φ = −dN^w/dx.
        for xi in [0.0, 0.3, 0.7, 1.0] {
            let w = deflection_shape_slope(xi, 0.0, H);
            let p = rotation_shape(xi, 0.0, H);
            for i in 0..4 {
                assert!((p[i] + w[i]).abs() < 1e-12);
            }
        }
    }

    fn test_section() -> Section {
        Section {
            width: 0.01,
            thickness: 0.004,
            mass_per_length: 0.3,
            rotary_inertia: 4e-7,
            bending_stiffness: 5.0,
            shear_stiffness: 1.2e6,
            shear_correction: 5.0 / 6.0,
            actuation_coefficient: -1e-3,
            sensors: vec![],
        }
    }

    #[test]
    fn timoshenko_stiffness_is_the_closed_form_friedman_kosmatka_matrix() {
        // Reference: the exact Timoshenko element stiffness (Przemieniecki 1968, Friedman &
        // Kosmatka 1993 eq. 20) for slope DOFs θ = W′:
        //   EI/((1+ν)h³) [12, 6h, −12, 6h; 6h, (4+ν)h², −6h, (2−ν)h²; ...]
        // transformed to rotation DOFs φ = −θ (sign flip of rows/columns 2 and 4).
        let s = test_section();
        let h = 0.02;
        let nu = rigidity_ratio(Theory::Timoshenko, &s, h);
        let c = s.bending_stiffness / ((1.0 + nu) * h * h * h);
        let theta = [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, (4.0 + nu) * h * h, -6.0 * h, (2.0 - nu) * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, (2.0 - nu) * h * h, -6.0 * h, (4.0 + nu) * h * h],
        ];
        let sign = [1.0, -1.0, 1.0, -1.0];
        let k = stiffness_matrix(Theory::Timoshenko, &s, h);
        for i in 0..4 {
            for j in 0..4 {
                let expected = c * theta[i][j] * sign[i] * sign[j];
                assert!(
                    (k[i][j] - expected).abs() < 1e-10 * c * h * h,
                    "K[{i}][{j}] = {} vs {expected}",
                    k[i][j]
                );
            }
        }
    }

    #[test]
    fn euler_bernoulli_mass_is_the_closed_form_consistent_mass() {
        // Reference: the classical consistent mass of the Hermite beam element,
        // I1 h/420 [156, 22h, 54, −13h; 22h, 4h², 13h, −3h²; ...], in φ = −θ DOFs.
        let s = test_section();
        let h = 0.02;
        let c = s.mass_per_length * h / 420.0;
        let theta = [
            [156.0, 22.0 * h, 54.0, -13.0 * h],
            [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
            [54.0, 13.0 * h, 156.0, -22.0 * h],
            [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
        ];
        let sign = [1.0, -1.0, 1.0, -1.0];
        let m = mass_matrix(Theory::EulerBernoulli, &s, h);
        for i in 0..4 {
            for j in 0..4 {
                let expected = c * theta[i][j] * sign[i] * sign[j];
                assert!((m[i][j] - expected).abs() < 1e-13 * c * 156.0);
            }
        }
    }

    #[test]
    fn actuator_vector_is_the_rotation_difference() {
        assert_eq!(actuator_vector(NU, H), [0.0, -1.0, 0.0, 1.0]);
    }
}
