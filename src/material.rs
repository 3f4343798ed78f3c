//! Materials and the built-in library (the paper's Table 1).

use serde::Serialize;

use crate::error::{require_finite, require_positive, MaterialProperty, Quantity, Result};

/// Vacuum permittivity ε₀ (F/m).
pub const VACUUM_PERMITTIVITY: f64 = 8.854_187_812_8e-12;

/// A linear elastic, possibly piezoelectric, material (SI units).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Material {
    /// Name as used in case files (`PVF2`, `PZT`, `Al`, or a user name).
    pub name: String,
    /// Young's modulus `Y` (Pa).
    pub youngs_modulus: f64,
    /// Transverse shear modulus `G_xz` (Pa).
    pub shear_modulus: f64,
    /// Mass density `ρ` (kg/m³).
    pub density: f64,
    /// Piezoelectric strain constant `d′31` (m/V); 0 for a passive material.
    pub d31: f64,
    /// Permittivity `ε33` at constant stress (F/m), needed only for sensor layers.
    pub permittivity: Option<f64>,
}

impl Material {
    /// Checks the material's values (errors name [`Quantity::Material`]).
    pub fn validate(&self) -> Result<()> {
        let of = |property| Quantity::Material {
            name: self.name.clone(),
            property,
        };
        require_positive(of(MaterialProperty::YoungsModulus), self.youngs_modulus)?;
        require_positive(of(MaterialProperty::ShearModulus), self.shear_modulus)?;
        require_positive(of(MaterialProperty::Density), self.density)?;
        require_finite(of(MaterialProperty::D31), self.d31)?;
        if let Some(permittivity) = self.permittivity {
            require_positive(of(MaterialProperty::Permittivity), permittivity)?;
        }
        Ok(())
    }
}

/// The built-in materials: the paper's Table 1.
///
/// | name | Y (GPa) | G_xz (GPa) | d31 (pm/V) | ρ (kg/m³) | ε33 (F/m) |
/// |------|---------|------------|------------|-----------|-----------|
/// | PVF2 | 2.0     | 0.77       | 23         | 1780      | 106e-12   |
/// | PZT  | 81.3    | 25.65      | −123       | 7500      | —         |
/// | Al   | 73      | 29.2       | 0          | 2840      | —         |
///
/// The paper gives no permittivity. For PVF2 we use the piezo-film datasheet value
/// `ε33 = 106e-12 F/m` (relative permittivity ≈ 12, AMP "Piezo Film Sensors" technical
/// manual, the paper's ref. 12), a reasonable documented default; override it
/// with `[materials.PVF2] permittivity = ...`. PZT and Al are not used as sensors in the
/// paper and carry none.
pub(crate) fn builtin_materials() -> Vec<Material> {
    vec![
        Material {
            name: "PVF2".into(),
            youngs_modulus: 2.0e9,
            shear_modulus: 0.77e9,
            density: 1780.0,
            d31: 23e-12,
            permittivity: Some(106e-12),
        },
        Material {
            name: "PZT".into(),
            youngs_modulus: 81.3e9,
            shear_modulus: 25.65e9,
            density: 7500.0,
            d31: -123e-12,
            permittivity: None,
        },
        Material {
            name: "Al".into(),
            youngs_modulus: 73e9,
            shear_modulus: 29.2e9,
            density: 2840.0,
            d31: 0.0,
            permittivity: None,
        },
    ]
}

/// Looks a built-in material up by name (case-sensitive).
pub fn builtin_material(name: &str) -> Option<Material> {
    builtin_materials().into_iter().find(|m| m.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_1_values_are_built_in() {
        let pzt = builtin_material("PZT").unwrap();
        assert_eq!(pzt.youngs_modulus, 81.3e9);
        assert_eq!(pzt.d31, -123e-12);
        let al = builtin_material("Al").unwrap();
        assert_eq!(al.shear_modulus, 29.2e9);
        assert!(builtin_material("steel").is_none());
        for m in builtin_materials() {
            m.validate().unwrap();
        }
    }
}
