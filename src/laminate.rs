//! Laminate → section properties (paper eqs. 8–9, 14, 20).
//!
//! Layers are listed bottom (`z = −h/2`) to top (`z = +h/2`). The paper's model (eq. 1) has
//! no axial displacement of the centre line, which holds only for a laminate symmetric about
//! its mid-plane, driven by a symmetric actuator pair with opposite piezoelectric strain: a
//! stack that breaks this is rejected, not silently mis-modelled.

use serde::{Deserialize, Serialize};

use crate::error::{require_positive, Error, LayerField, Quantity, Result};
use crate::material::Material;

/// Default shear correction factor `k` of `kGA` (paper, after eq. 9).
pub const DEFAULT_SHEAR_CORRECTION: f64 = 5.0 / 6.0;

/// Relative tolerance on layer thicknesses when checking mirror symmetry.
const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// What a layer does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Role {
    /// Passive structure.
    Host,
    /// Piezoelectric actuator, driven by the control voltage `V` (both layers of a pair
    /// share one voltage, eq. 20).
    Actuator,
    /// Piezoelectric sensor with electrodes covering the whole beam (eqs. 14–16).
    Sensor,
}

impl std::fmt::Display for Role {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Role::Host => "host",
            Role::Actuator => "actuator",
            Role::Sensor => "sensor",
        })
    }
}

/// One lamina.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Layer {
    /// Its material.
    pub material: Material,
    /// Thickness `t` (m).
    pub thickness: f64,
    /// What it does.
    pub role: Role,
}

/// A validated symmetric laminate of width `b`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Laminate {
    /// Layers, bottom to top.
    pub layers: Vec<Layer>,
    /// Width `b` (m), the same for all layers.
    pub width: f64,
}

/// The electrical constants of one sensor layer (eqs. 14–16).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensorConstants {
    /// Index of the layer in the stack (0 = bottom).
    pub layer: usize,
    /// Material name.
    pub material: String,
    /// Signed distance `z̄_k` from the mid-plane to the layer's centre (m): negative below.
    pub centroid: f64,
    /// Layer thickness `t_s` (m).
    pub thickness: f64,
    /// Charge per unit rotation difference, `b d′31 Y_s z̄_k` (C/rad):
    /// `q_k = b d′31 Y_s z̄_k [φ(L) − φ(0)]` (eq. 14b; eq. 14a with `φ = −W′`).
    pub charge_coefficient: f64,
    /// Capacitance per unit length of electrode, `ε33 b / t_s` (F/m); the sensor's
    /// capacitance is `C_s = ε33 b L / t_s` for an electrode over the whole beam.
    pub capacitance_per_length: f64,
}

/// Section properties of the laminate (paper, after eq. 9, and eq. 20).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Section {
    /// Width `b` (m).
    pub width: f64,
    /// Total thickness `h` (m).
    pub thickness: f64,
    /// `I1 = b ∫ ρ dz`: mass per unit length (kg/m).
    pub mass_per_length: f64,
    /// `I3 = b ∫ ρ z² dz`: rotary inertia per unit length (kg·m).
    pub rotary_inertia: f64,
    /// `(EI)ᵇ = b ∫ Y z² dz`: bending stiffness (N·m²).
    pub bending_stiffness: f64,
    /// `(GA)ᵇ = k b ∫ G_xz dz`: shear stiffness including the correction `k` (N).
    pub shear_stiffness: f64,
    /// Shear correction factor `k` used in `shear_stiffness`.
    pub shear_correction: f64,
    /// `J1 = 2 b Y_a d′31 z̄_a` (eq. 20), summed over symmetric actuator pairs: actuation
    /// moment per volt, `M^a = J1 V` (N·m/V). Negative for PZT (`d31 < 0`); 0 without
    /// actuators.
    pub actuation_coefficient: f64,
    /// Sensor layers, bottom to top.
    pub sensors: Vec<SensorConstants>,
}

impl Laminate {
    /// Validates and builds a laminate (errors name the layer by its index,
    /// [`Quantity::Layer`]).
    pub fn new(layers: Vec<Layer>, width: f64) -> Result<Self> {
        require_positive(Quantity::LaminateWidth, width)?;
        if layers.is_empty() {
            return Err(Error::invalid(
                Quantity::Layers,
                "the laminate needs at least one layer",
            ));
        }
        for (i, layer) in layers.iter().enumerate() {
            let field = |field| Quantity::Layer { index: i, field };
            require_positive(field(LayerField::Thickness), layer.thickness)?;
            layer.material.validate().map_err(|e| match e {
                Error::Invalid {
                    quantity: Quantity::Material { name, property },
                    rule,
                } => Error::invalid(field(LayerField::Material { name, property }), rule),
                other => other,
            })?;
        }
        let laminate = Laminate { layers, width };
        laminate.check_symmetry()?;
        laminate.check_piezo_layers()?;
        Ok(laminate)
    }

    /// Total thickness `h` (m).
    pub fn thickness(&self) -> f64 {
        self.layers.iter().map(|l| l.thickness).sum()
    }

    /// Layer bounds `(z0, z1)` from the mid-plane (m), bottom to top.
    pub(crate) fn layer_bounds(&self) -> Vec<(f64, f64)> {
        let mut z = -0.5 * self.thickness();
        self.layers
            .iter()
            .map(|l| {
                let z0 = z;
                z += l.thickness;
                (z0, z)
            })
            .collect()
    }

    fn check_symmetry(&self) -> Result<()> {
        let n = self.layers.len();
        let h = self.thickness();
        for i in 0..n / 2 {
            let (a, b) = (&self.layers[i], &self.layers[n - 1 - i]);
            let same = a.material == b.material
                && a.role == b.role
                && (a.thickness - b.thickness).abs() <= SYMMETRY_TOLERANCE * h;
            if !same {
                return Err(Error::invalid(
                    Quantity::Layer {
                        index: n - 1 - i,
                        field: LayerField::Whole,
                    },
                    format!(
                        "the laminate must be symmetric about its mid-plane: layer {i} \
                         ({}, {} m, {}) is mirrored by layer {} ({}, {} m, {}); the paper's \
                         model (eq. 1: no axial motion of the centre line, no \
                         extension–bending coupling) does not hold for an unsymmetric stack",
                        a.material.name,
                        a.thickness,
                        a.role,
                        n - 1 - i,
                        b.material.name,
                        b.thickness,
                        b.role
                    ),
                ));
            }
        }
        Ok(())
    }

    fn check_piezo_layers(&self) -> Result<()> {
        let n = self.layers.len();
        for (i, layer) in self.layers.iter().enumerate() {
            let key = Quantity::Layer {
                index: i,
                field: LayerField::Role,
            };
            let on_mid_plane = n % 2 == 1 && i == n / 2;
            match layer.role {
                Role::Host => {}
                Role::Actuator | Role::Sensor if on_mid_plane => {
                    return Err(Error::invalid(
                        key,
                        format!(
                            "a {} on the mid-plane has no lever arm (z̄ = 0): it neither bends \
                             the beam nor senses bending; piezo layers must come in a \
                             symmetric pair off the mid-plane",
                            layer.role
                        ),
                    ))
                }
                Role::Actuator | Role::Sensor if layer.material.d31 == 0.0 => {
                    return Err(Error::invalid(
                        key,
                        format!(
                            "a {} layer needs a piezoelectric material, but {} has d31 = 0",
                            layer.role, layer.material.name
                        ),
                    ))
                }
                Role::Sensor if layer.material.permittivity.is_none() => {
                    return Err(Error::invalid(
                        key,
                        format!(
                            "a sensor layer needs the permittivity of its material for its \
                             capacitance; give materials.{}.permittivity (F/m)",
                            layer.material.name
                        ),
                    ))
                }
                Role::Actuator | Role::Sensor => {}
            }
        }
        Ok(())
    }

    /// Section properties with shear correction factor `k` (eqs. 8–9, 14, 20):
    ///
    /// ```text
    /// I1  = b Σ ρ_k (z1 − z0)          I3 = b Σ ρ_k (z1³ − z0³)/3
    /// EI  = b Σ Y_k (z1³ − z0³)/3      kGA = k b Σ G_k (z1 − z0)
    /// J1  = Σ_pairs 2 b Y_a d′31 z̄_a   (z̄_a > 0, the top layer of each pair)
    /// sensor k:  b d′31 Y_s z̄_k (C/rad),   ε33 b / t_s (F/m)
    /// ```
    pub fn section(&self, shear_correction: f64) -> Result<Section> {
        require_positive(Quantity::ShearCorrection, shear_correction)?;
        if shear_correction > 1.0 {
            return Err(Error::invalid(
                Quantity::ShearCorrection,
                format!("must be in (0, 1] (got {shear_correction})"),
            ));
        }
        let b = self.width;
        let mut section = Section {
            width: b,
            thickness: self.thickness(),
            mass_per_length: 0.0,
            rotary_inertia: 0.0,
            bending_stiffness: 0.0,
            shear_stiffness: 0.0,
            shear_correction,
            actuation_coefficient: 0.0,
            sensors: Vec::new(),
        };
        for (i, (layer, (z0, z1))) in self.layers.iter().zip(self.layer_bounds()).enumerate() {
            let m = &layer.material;
            let thickness = z1 - z0;
            let second_moment = (z1.powi(3) - z0.powi(3)) / 3.0;
            let centroid = 0.5 * (z0 + z1);
            section.mass_per_length += b * m.density * thickness;
            section.rotary_inertia += b * m.density * second_moment;
            section.bending_stiffness += b * m.youngs_modulus * second_moment;
            section.shear_stiffness += shear_correction * b * m.shear_modulus * thickness;
            match layer.role {
                Role::Host => {}
                // Each layer of a pair contributes b Y d31 |z̄| (its field is reversed
                // relative to its mirror), so the pair gives 2 b Y d31 z̄_a (eq. 20).
                Role::Actuator => {
                    section.actuation_coefficient += b * m.youngs_modulus * m.d31 * centroid.abs();
                }
                Role::Sensor => section.sensors.push(SensorConstants {
                    layer: i,
                    material: m.name.clone(),
                    centroid,
                    thickness,
                    charge_coefficient: b * m.d31 * m.youngs_modulus * centroid,
                    capacitance_per_length: m.permittivity.unwrap_or(f64::NAN) * b / thickness,
                }),
            }
        }
        Ok(section)
    }
}
