//! The data a closed form is computed from: a uniform beam's properties, the rigid tip body
//! and the beam theory (plain `f64` in SI units; the constructors of the problems check
//! them).

use crate::element::Theory;

/// Uniform beam properties for the closed forms (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformBeam {
    /// `I₁`, mass per unit length (kg/m).
    pub mass_per_length: f64,
    /// `I₃`, rotary inertia per unit length (kg·m); `ρI` for a homogeneous section.
    pub rotary_inertia_per_length: f64,
    /// `EI`, bending stiffness (N·m²).
    pub bending_stiffness: f64,
    /// `kGA`, shear stiffness (N). `f64::INFINITY` gives a shear-rigid (Rayleigh) beam.
    pub shear_stiffness: f64,
    /// `L`, length (m).
    pub length: f64,
}

/// Rigid body attached at the free end `x = L`; see the module documentation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipBody {
    /// `M_t`, mass (kg).
    pub mass: f64,
    /// `c`, distance of the body's centre beyond the tip along the beam axis (m).
    pub offset: f64,
    /// `I_o`, rotary inertia about the body's own centre, about an axis parallel to `y`
    /// (kg·m²).
    pub rotary_inertia: f64,
}

/// Beam theory of a uniform beam or of one segment of a stepped beam.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SegmentTheory {
    /// Timoshenko: deflection `W` (m) and section rotation `φ` (rad) independent, shear
    /// stiffness `kGA` (N) and rotary inertia `I₃` (kg·m) of [`UniformBeam`] included.
    Timoshenko,
    /// Euler–Bernoulli: `φ = −W′`; uses `I₁` (kg/m), `EI` (N·m²) and `L` (m) only.
    EulerBernoulli,
}

impl From<Theory> for SegmentTheory {
    /// The theory of the finite elements ([`Theory`]) as that of the closed forms.
    fn from(theory: Theory) -> Self {
        match theory {
            Theory::Timoshenko => SegmentTheory::Timoshenko,
            Theory::EulerBernoulli => SegmentTheory::EulerBernoulli,
        }
    }
}
