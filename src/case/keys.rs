//! The one map from the library's [`Quantity`] to the case-file key that sets it: the
//! numerical core names what is wrong in physics terms, the case names where it is written.

use crate::error::{
    BodyProperty, Error, LayerField, MaterialProperty, PointMassField, Quantity, SectionProperty,
    SegmentField, SpringField,
};

/// The case-file key path of `quantity` (`control.gain`, `laminate.layers[2].thickness`);
/// a [`Quantity::Key`] is its own key. Quantities that are not keys of the file (the static
/// loads, the state-space choices) map to the names the case's messages have always used
/// for them (`tip_load`, `voltage[2]`, `load.x`, `coordinates`).
pub fn key_of(quantity: &Quantity) -> String {
    match quantity {
        Quantity::LaminateWidth => "laminate.width".into(),
        Quantity::Layers => "laminate.layers".into(),
        Quantity::Layer { index, field } => match field {
            LayerField::Whole => format!("laminate.layers[{index}]"),
            LayerField::Thickness => format!("laminate.layers[{index}].thickness"),
            LayerField::Role => format!("laminate.layers[{index}].role"),
            LayerField::Material { name, property } => format!(
                "laminate.layers[{index}].material ({name}).{}",
                material_key(*property)
            ),
        },
        Quantity::Material { name, property } => {
            format!("materials.{name}.{}", material_key(*property))
        }
        Quantity::ShearCorrection => "beam.shear_correction".into(),
        Quantity::BeamLength => "beam.length".into(),
        Quantity::Elements => "beam.elements".into(),
        Quantity::Section(property) => format!("laminate.{}", section_key(*property)),
        Quantity::Segments => "beam.segments".into(),
        Quantity::Segment { index, field } => match field {
            SegmentField::Length => format!("beam.segments[{index}].length"),
            SegmentField::Elements => format!("beam.segments[{index}].elements"),
            SegmentField::Patch => format!("beam.segments[{index}].patch"),
            SegmentField::Section { laminate, property } => format!(
                "beam.segments[{index}].laminate ({laminate}): {}",
                section_key(*property)
            ),
        },
        Quantity::Mesh | Quantity::Supports => "beam".into(),
        Quantity::RightSupport => "beam.right".into(),
        Quantity::TipMass(property) => format!("tip_mass.{}", body_key(*property)),
        Quantity::PointMass { index, field } => match field {
            PointMassField::Position => format!("masses[{index}].position"),
            PointMassField::Body(property) => format!("masses[{index}].{}", body_key(*property)),
        },
        Quantity::Spring { index, field } => match field {
            SpringField::Position => format!("springs[{index}].position"),
            SpringField::Translational => format!("springs[{index}].translational"),
            SpringField::Rotational => format!("springs[{index}].rotational"),
        },
        Quantity::ControlLaw => "control.law".into(),
        Quantity::Gain => "control.gain".into(),
        Quantity::VoltageLimit => "control.voltage_limit".into(),
        Quantity::Calibration => "control.calibrate".into(),
        Quantity::Saturation => "control.saturate".into(),
        Quantity::Controller => "control".into(),
        Quantity::AmplifierBandwidth => "control.bandwidth".into(),
        Quantity::FilterOrder => "control.filter_order".into(),
        Quantity::ModalDampingRatio => "damping.modal_ratio".into(),
        Quantity::RayleighMass => "damping.rayleigh[0]".into(),
        Quantity::RayleighStiffness => "damping.rayleigh[1]".into(),
        Quantity::MaxFrequency => "beam.max_frequency".into(),
        Quantity::ModeCount => "beam.modes".into(),
        Quantity::TipDeflectionRatio => "initial.tip_deflection_ratio".into(),
        Quantity::ReferencePosition => "initial.position".into(),
        Quantity::TimeStep => "simulation.time_step".into(),
        Quantity::EndTime => "simulation.end_time".into(),
        Quantity::OutputStep => "simulation.output_step".into(),
        Quantity::Simulation => "simulation".into(),
        Quantity::TipLoad => "tip_load".into(),
        Quantity::Voltage => "voltage".into(),
        Quantity::ChannelVoltage { channel } => format!("voltage[{}]", channel + 1),
        Quantity::PointForce => "load.P".into(),
        Quantity::LoadPosition => "load.x".into(),
        Quantity::LoopKind => "loop".into(),
        Quantity::Coordinates => "coordinates".into(),
        Quantity::ProjectionRow { index } => format!("rows[{index}]"),
        Quantity::ClosedForm => "analytical".into(),
        Quantity::Key(key) => key.clone(),
    }
}

/// `error` with its quantity named by its case-file key ([`key_of`]): what a case user
/// reads when the error is not located in the file (the command line and the Python module
/// pass every error through this).
pub fn keyed(error: Error) -> Error {
    match error {
        Error::Invalid { quantity, rule } if !matches!(quantity, Quantity::Key(_)) => {
            Error::invalid_key(key_of(&quantity), rule)
        }
        other => other,
    }
}

fn material_key(property: MaterialProperty) -> &'static str {
    match property {
        MaterialProperty::YoungsModulus => "youngs_modulus",
        MaterialProperty::ShearModulus => "shear_modulus",
        MaterialProperty::Density => "density",
        MaterialProperty::D31 => "d31",
        MaterialProperty::Permittivity => "permittivity",
    }
}

fn section_key(property: SectionProperty) -> &'static str {
    match property {
        SectionProperty::BendingStiffness => "bending_stiffness",
        SectionProperty::ShearStiffness => "shear_stiffness",
        SectionProperty::MassPerLength => "mass_per_length",
    }
}

fn body_key(property: BodyProperty) -> &'static str {
    match property {
        BodyProperty::Mass => "mass",
        BodyProperty::Offset => "offset",
        BodyProperty::RotaryInertia => "rotary_inertia",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_of_quantities() {
        let cases = [
            (
                Quantity::Layer {
                    index: 2,
                    field: LayerField::Thickness,
                },
                "laminate.layers[2].thickness",
            ),
            (
                Quantity::Layer {
                    index: 1,
                    field: LayerField::Material {
                        name: "PZT".into(),
                        property: MaterialProperty::D31,
                    },
                },
                "laminate.layers[1].material (PZT).d31",
            ),
            (
                Quantity::Segment {
                    index: 2,
                    field: SegmentField::Patch,
                },
                "beam.segments[2].patch",
            ),
            (
                Quantity::PointMass {
                    index: 1,
                    field: PointMassField::Body(BodyProperty::RotaryInertia),
                },
                "masses[1].rotary_inertia",
            ),
            (Quantity::RayleighMass, "damping.rayleigh[0]"),
            (Quantity::ChannelVoltage { channel: 1 }, "voltage[2]"),
            (Quantity::key("--voltage"), "--voltage"),
        ];
        for (quantity, key) in cases {
            assert_eq!(key_of(&quantity), key);
        }
        let keyed = keyed(Error::invalid(Quantity::TimeStep, "must be > 0"));
        assert_eq!(keyed.to_string(), "simulation.time_step: must be > 0");
    }

    /// The numerical core names quantities, never case keys: no `Quantity::Key` there.
    #[test]
    fn the_core_names_no_key() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let core = [
            "analysis",
            "analytical",
            "control",
            "model",
            "numeric",
            "budget.rs",
            "dynamics.rs",
            "element.rs",
            "laminate.rs",
            "material.rs",
            "support.rs",
        ];
        let mut files = Vec::new();
        let mut stack: Vec<_> = core.iter().map(|c| root.join(c)).collect();
        while let Some(path) = stack.pop() {
            if path.is_dir() {
                for entry in std::fs::read_dir(&path).expect("readable") {
                    stack.push(entry.expect("readable").path());
                }
            } else if path.extension().is_some_and(|e| e == "rs") {
                files.push(path);
            }
        }
        assert!(files.len() > 20, "{files:?}");
        for file in files {
            let text = std::fs::read_to_string(&file).expect("readable");
            for needle in ["Quantity::Key", "Quantity::key(", "invalid_key("] {
                assert!(!text.contains(needle), "{} uses {needle}", file.display());
            }
        }
    }
}
