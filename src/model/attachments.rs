//! What is attached to the beam besides its laminate: a tip body ([`TipMass`]), point
//! masses and springs anywhere along it ([`Attachments`]).

use serde::Serialize;

use crate::error::{
    require_non_negative, require_positive, BodyProperty, Error, PointMassField, Quantity, Result,
    SpringField,
};

/// A rigid body attached at the free end (eqs. 10, 12, 17).
///
/// Its centre lies a distance `offset = c` beyond the tip on the beam axis; its kinetic
/// energy is `½ M_t (W′_t(L) − c φ_t(L))² + ½ I_o φ_t(L)²` (dots: time derivatives).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TipMass {
    /// Mass `M_t` (kg).
    pub mass: f64,
    /// Offset `c` of its centre beyond the beam tip (m).
    pub offset: f64,
    /// Rotary inertia `I_o` about its own centre, about the y axis (kg·m²).
    pub rotary_inertia: f64,
}

impl TipMass {
    /// A solid sphere of density `density` (kg/m³) and radius `radius` (m) touching the
    /// tip: `M_t = ρ (4/3) π c³`, offset `c`, `I_o = (2/5) M_t c²` (paper: aluminium,
    /// `c = h/4`).
    pub fn sphere(density: f64, radius: f64) -> Self {
        let mass = density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        TipMass {
            mass,
            offset: radius,
            rotary_inertia: 0.4 * mass * radius * radius,
        }
    }

    /// Checks the values ([`Quantity::TipMass`]).
    pub fn validate(&self) -> Result<()> {
        require_positive(Quantity::TipMass(BodyProperty::Mass), self.mass)?;
        require_non_negative(Quantity::TipMass(BodyProperty::Offset), self.offset)?;
        require_non_negative(
            Quantity::TipMass(BodyProperty::RotaryInertia),
            self.rotary_inertia,
        )
    }

    /// The 2×2 mass block it adds to the tip `(W, φ)` DOFs:
    ///
    /// ```text
    /// [  M_t       −M_t c       ]
    /// [ −M_t c     M_t c² + I_o ]
    /// ```
    pub(crate) fn mass_block(&self) -> [[f64; 2]; 2] {
        let (m, c) = (self.mass, self.offset);
        [[m, -m * c], [-m * c, m * c * c + self.rotary_inertia]]
    }
}

/// A rigid body attached to the beam at `x` (`[[masses]]`): a point mass with its centre
/// `offset` from the beam axis along `x` and its rotary inertia, like [`TipMass`] but
/// anywhere. Its kinetic energy `½ m (Ẇ − c φ̇)² + ½ I_o φ̇²` at `x` enters `M` through the
/// element's shape functions at `x`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PointMass {
    /// Position `x` along the beam (m), `0 ≤ x ≤ L`.
    pub x: f64,
    /// The body as a tip body: mass, offset, rotary inertia.
    pub body: TipMass,
}

/// Grounded springs at `x` (`[[springs]]`): a translational `k_t` (N/m) on `W(x)` and a
/// rotational `k_r` (N·m/rad) on `φ(x)`, strain energy `½ k_t W(x)² + ½ k_r φ(x)²`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spring {
    /// Position `x` along the beam (m), `0 ≤ x ≤ L`.
    pub x: f64,
    /// Translational stiffness `k_t` (N/m).
    pub translational: f64,
    /// Rotational stiffness `k_r` (N·m/rad).
    pub rotational: f64,
}

/// Point masses and grounded springs along the beam (none: the paper's beam).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Attachments {
    /// Point masses, in the order given.
    pub masses: Vec<PointMass>,
    /// Grounded springs, in the order given.
    pub springs: Vec<Spring>,
}

impl Attachments {
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.masses.is_empty() && self.springs.is_empty()
    }

    /// Checks the values against the beam length `length` ([`Quantity::PointMass`],
    /// [`Quantity::Spring`]).
    pub fn validate(&self, length: f64) -> Result<()> {
        let inside = |key: Quantity, x: f64| -> Result<()> {
            if x.is_finite() && (0.0..=length * (1.0 + 4.0 * f64::EPSILON)).contains(&x) {
                Ok(())
            } else {
                Err(Error::invalid(
                    key,
                    format!("must lie on the beam, 0 ≤ x ≤ L = {length:e} m (got {x:e} m)"),
                ))
            }
        };
        for (i, m) in self.masses.iter().enumerate() {
            let mass = |field| Quantity::PointMass { index: i, field };
            inside(mass(PointMassField::Position), m.x)?;
            m.body.validate().map_err(|e| match e {
                Error::Invalid {
                    quantity: Quantity::TipMass(property),
                    rule,
                } => Error::invalid(mass(PointMassField::Body(property)), rule),
                other => other,
            })?;
        }
        for (i, k) in self.springs.iter().enumerate() {
            let spring = |field| Quantity::Spring { index: i, field };
            inside(spring(SpringField::Position), k.x)?;
            require_non_negative(spring(SpringField::Translational), k.translational)?;
            require_non_negative(spring(SpringField::Rotational), k.rotational)?;
        }
        Ok(())
    }
}
