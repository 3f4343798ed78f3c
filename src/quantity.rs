//! The input quantities the library checks, named in physics terms.
//!
//! An input error ([`Error::Invalid`](crate::error::Error::Invalid)) names the offending
//! [`Quantity`]: the gain `G`, the thickness of layer 2, the time step. Its `Display` is a
//! physical name (with the symbol and unit where there is one), so that a library user who
//! never wrote a case file reads what is wrong in the model's terms. Which case-file key
//! sets a quantity is the case loader's business: `case::key_of` is the one map, and errors
//! that come through a [`Case`](crate::Case) name the key (`control.gain`,
//! `laminate.layers[2].thickness`) with its line and column.
//!
//! Indices of layers, segments, point masses and springs count from 0, as the case file's
//! arrays do; channels are numbered from 1 at `x = 0`, as every message numbers them.

use std::fmt;

/// An input quantity the library checks, in physics terms.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Quantity {
    /// The laminate's width `b` (m).
    LaminateWidth,
    /// The laminate's stack of layers as a whole (e.g. none given).
    Layers,
    /// One layer of the laminate (from 0 at the bottom).
    Layer {
        /// Its index, from 0 at the bottom.
        index: usize,
        /// What of it.
        field: LayerField,
    },
    /// A property of a material, by the material's name.
    Material {
        /// The material's name (`PZT`).
        name: String,
        /// Which property.
        property: MaterialProperty,
    },
    /// The shear correction factor `k` of `kGA`.
    ShearCorrection,
    /// The beam's length `L` (m).
    BeamLength,
    /// The number of elements of a beam of one segment.
    Elements,
    /// A section property of a beam of one segment.
    Section(SectionProperty),
    /// The beam's segments as a whole (none, lengths that do not fit together, …).
    Segments,
    /// One segment of a beam of several (from 0 at `x = 0`).
    Segment {
        /// Its index, from 0 at `x = 0`.
        index: usize,
        /// What of it.
        field: SegmentField,
    },
    /// The mesh as a whole (too few elements for its supports).
    Mesh,
    /// The end supports and the grounded springs together (a mechanism).
    Supports,
    /// The support at `x = L`.
    RightSupport,
    /// The tip body.
    TipMass(BodyProperty),
    /// A point mass along the beam (from 0, in the order given).
    PointMass {
        /// Its index, from 0.
        index: usize,
        /// What of it.
        field: PointMassField,
    },
    /// A grounded spring along the beam (from 0, in the order given).
    Spring {
        /// Its index, from 0.
        index: usize,
        /// What of it.
        field: SpringField,
    },
    /// The feedback law.
    ControlLaw,
    /// The loop gain `G` (or the gains of the channels together).
    Gain,
    /// The voltage limit `V_max` (V): the calibration's target, or the clip level.
    VoltageLimit,
    /// How the gain is calibrated (common, or per channel).
    Calibration,
    /// The clipping of the commanded voltage at the limit.
    Saturation,
    /// The controller as a whole (neither a gain nor a limit given, …).
    Controller,
    /// The amplifier's cut-off frequency `f_c` (Hz).
    AmplifierBandwidth,
    /// The order of the amplifier's low-pass filter.
    FilterOrder,
    /// The modal damping ratio `ζ` of every mode.
    ModalDampingRatio,
    /// The mass-proportional Rayleigh coefficient `α` (1/s).
    RayleighMass,
    /// The stiffness-proportional Rayleigh coefficient `β` (s).
    RayleighStiffness,
    /// The truncation frequency `f_max` (Hz) of the plant modes kept.
    MaxFrequency,
    /// The number of plant modes kept.
    ModeCount,
    /// The initial tip deflection ratio `W(L,0)/L`.
    TipDeflectionRatio,
    /// The response's reference point `x` (m): its initial deflection and its settling.
    ReferencePosition,
    /// The time step `Δt` (s) of the time integration.
    TimeStep,
    /// The end time (s) of a simulation.
    EndTime,
    /// The step (s) between history samples.
    OutputStep,
    /// A simulation as a whole (the size of its history, …).
    Simulation,
    /// A static tip load `P` (N).
    TipLoad,
    /// A static voltage `V` (V) on every channel.
    Voltage,
    /// A static voltage on one channel.
    ChannelVoltage {
        /// The channel's index, from 0 at `x = 0` (messages number it from 1).
        channel: usize,
    },
    /// The force `P` (N) of a static point load.
    PointForce,
    /// The position `x` (m) of a static point load.
    LoadPosition,
    /// Which loop a state-space model is of (open or closed).
    LoopKind,
    /// Which coordinates a state-space model is in (modal or physical).
    Coordinates,
    /// A row of [`modal_projections`](crate::analysis::modal_projections::modal_projections).
    ProjectionRow {
        /// Its index, from 0.
        index: usize,
    },
    /// The input of a closed-form reference ([`crate::analytical`]).
    ClosedForm,
    /// A key that names itself: for the layers that own key names (the case loader, the
    /// command line's flags, the studies' override axes, the Python module's arguments),
    /// never for the numerical core.
    Key(String),
}

/// What of a layer.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum LayerField {
    /// The layer as a whole (material, thickness and role together: the mirror of a pair).
    Whole,
    /// Its thickness `t` (m).
    Thickness,
    /// Its role (host, actuator, sensor).
    Role,
    /// A property of its material.
    Material {
        /// The material's name.
        name: String,
        /// Which property.
        property: MaterialProperty,
    },
}

/// A material property.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum MaterialProperty {
    /// Young's modulus `Y` (Pa).
    YoungsModulus,
    /// The transverse shear modulus `G_xz` (Pa).
    ShearModulus,
    /// The mass density `ρ` (kg/m³).
    Density,
    /// The piezoelectric strain constant `d′31` (m/V).
    D31,
    /// The permittivity `ε33` (F/m).
    Permittivity,
}

/// A section property.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum SectionProperty {
    /// The bending stiffness `EI` (N·m²).
    BendingStiffness,
    /// The shear stiffness `kGA` (N).
    ShearStiffness,
    /// The mass per length `I1` (kg/m).
    MassPerLength,
}

/// What of a segment.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum SegmentField {
    /// Its length (m).
    Length,
    /// Its number of elements.
    Elements,
    /// The patch (actuator channel) it belongs to.
    Patch,
    /// A section property of its laminate.
    Section {
        /// The laminate's name.
        laminate: String,
        /// Which property.
        property: SectionProperty,
    },
}

/// A property of a rigid body attached to the beam.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum BodyProperty {
    /// Its mass (kg).
    Mass,
    /// The offset `c` of its centre (m).
    Offset,
    /// Its rotary inertia `I_o` about its centre (kg·m²).
    RotaryInertia,
}

/// What of a point mass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum PointMassField {
    /// Its position `x` (m).
    Position,
    /// A property of the body.
    Body(BodyProperty),
}

/// What of a grounded spring.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum SpringField {
    /// Its position `x` (m).
    Position,
    /// The translational stiffness `k_t` (N/m).
    Translational,
    /// The rotational stiffness `k_r` (N·m/rad).
    Rotational,
}

impl Quantity {
    /// A [`Quantity::Key`]: for the layers that own key names, never the numerical core.
    pub fn key(key: impl Into<String>) -> Self {
        Quantity::Key(key.into())
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Quantity::LaminateWidth => f.write_str("laminate width b (m)"),
            Quantity::Layers => f.write_str("laminate layers"),
            Quantity::Layer { index, field } => match field {
                LayerField::Whole => write!(f, "layer {index}"),
                LayerField::Thickness => write!(f, "layer {index} thickness (m)"),
                LayerField::Role => write!(f, "layer {index} role"),
                LayerField::Material { name, property } => {
                    write!(f, "layer {index} material {name}: {property}")
                }
            },
            Quantity::Material { name, property } => write!(f, "material {name}: {property}"),
            Quantity::ShearCorrection => f.write_str("shear correction factor k"),
            Quantity::BeamLength => f.write_str("beam length L (m)"),
            Quantity::Elements => f.write_str("number of elements"),
            Quantity::Section(property) => write!(f, "{property}"),
            Quantity::Segments => f.write_str("beam segments"),
            Quantity::Segment { index, field } => match field {
                SegmentField::Length => write!(f, "segment {index} length (m)"),
                SegmentField::Elements => write!(f, "segment {index} number of elements"),
                SegmentField::Patch => write!(f, "segment {index} patch"),
                SegmentField::Section { laminate, property } => {
                    write!(f, "segment {index} (laminate {laminate}) {property}")
                }
            },
            Quantity::Mesh => f.write_str("mesh"),
            Quantity::Supports => f.write_str("supports"),
            Quantity::RightSupport => f.write_str("support at x = L"),
            Quantity::TipMass(BodyProperty::Mass) => f.write_str("tip mass M_t (kg)"),
            Quantity::TipMass(property) => write!(f, "tip mass {property}"),
            Quantity::PointMass { index, field } => match field {
                PointMassField::Position => write!(f, "point mass {index} position x (m)"),
                PointMassField::Body(property) => write!(f, "point mass {index} {property}"),
            },
            Quantity::Spring { index, field } => match field {
                SpringField::Position => write!(f, "spring {index} position x (m)"),
                SpringField::Translational => write!(f, "spring {index} stiffness k_t (N/m)"),
                SpringField::Rotational => {
                    write!(f, "spring {index} rotational stiffness k_r (N·m/rad)")
                }
            },
            Quantity::ControlLaw => f.write_str("control law"),
            Quantity::Gain => f.write_str("gain G"),
            Quantity::VoltageLimit => f.write_str("voltage limit V_max (V)"),
            Quantity::Calibration => f.write_str("gain calibration"),
            Quantity::Saturation => f.write_str("voltage saturation"),
            Quantity::Controller => f.write_str("controller"),
            Quantity::AmplifierBandwidth => f.write_str("amplifier bandwidth f_c (Hz)"),
            Quantity::FilterOrder => f.write_str("amplifier filter order"),
            Quantity::ModalDampingRatio => f.write_str("modal damping ratio ζ"),
            Quantity::RayleighMass => f.write_str("Rayleigh mass coefficient α (1/s)"),
            Quantity::RayleighStiffness => f.write_str("Rayleigh stiffness coefficient β (s)"),
            Quantity::MaxFrequency => f.write_str("truncation frequency f_max (Hz)"),
            Quantity::ModeCount => f.write_str("number of plant modes kept"),
            Quantity::TipDeflectionRatio => f.write_str("initial tip deflection W(L,0)/L"),
            Quantity::ReferencePosition => f.write_str("reference point x (m)"),
            Quantity::TimeStep => f.write_str("time step Δt (s)"),
            Quantity::EndTime => f.write_str("end time (s)"),
            Quantity::OutputStep => f.write_str("output step (s)"),
            Quantity::Simulation => f.write_str("simulation"),
            Quantity::TipLoad => f.write_str("tip load P (N)"),
            Quantity::Voltage => f.write_str("voltage V (V)"),
            Quantity::ChannelVoltage { channel } => {
                write!(f, "voltage of channel {} (V)", channel + 1)
            }
            Quantity::PointForce => f.write_str("point load P (N)"),
            Quantity::LoadPosition => f.write_str("point load position x (m)"),
            Quantity::LoopKind => f.write_str("loop (open or closed)"),
            Quantity::Coordinates => f.write_str("state coordinates"),
            Quantity::ProjectionRow { index } => write!(f, "projection row {index}"),
            Quantity::ClosedForm => f.write_str("closed-form reference"),
            Quantity::Key(key) => f.write_str(key),
        }
    }
}

impl fmt::Display for MaterialProperty {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            MaterialProperty::YoungsModulus => "Young's modulus Y (Pa)",
            MaterialProperty::ShearModulus => "shear modulus G_xz (Pa)",
            MaterialProperty::Density => "density ρ (kg/m³)",
            MaterialProperty::D31 => "piezoelectric constant d′31 (m/V)",
            MaterialProperty::Permittivity => "permittivity ε33 (F/m)",
        })
    }
}

impl fmt::Display for BodyProperty {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            BodyProperty::Mass => "mass (kg)",
            BodyProperty::Offset => "offset c (m)",
            BodyProperty::RotaryInertia => "rotary inertia I_o (kg·m²)",
        })
    }
}

impl fmt::Display for SectionProperty {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SectionProperty::BendingStiffness => "bending stiffness EI (N·m²)",
            SectionProperty::ShearStiffness => "shear stiffness kGA (N)",
            SectionProperty::MassPerLength => "mass per length I1 (kg/m)",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_physical() {
        let layer = Quantity::Layer {
            index: 2,
            field: LayerField::Thickness,
        };
        assert_eq!(layer.to_string(), "layer 2 thickness (m)");
        assert_eq!(
            Quantity::VoltageLimit.to_string(),
            "voltage limit V_max (V)"
        );
        assert_eq!(
            Quantity::ChannelVoltage { channel: 0 }.to_string(),
            "voltage of channel 1 (V)"
        );
        assert_eq!(Quantity::key("--voltage").to_string(), "--voltage");
    }

    #[test]
    fn body_properties_of_tip_and_point_masses() {
        let tip = |p| Quantity::TipMass(p).to_string();
        let point = |p| {
            Quantity::PointMass {
                index: 1,
                field: PointMassField::Body(p),
            }
            .to_string()
        };
        assert_eq!(tip(BodyProperty::Mass), "tip mass M_t (kg)");
        assert_eq!(tip(BodyProperty::Offset), "tip mass offset c (m)");
        assert_eq!(
            tip(BodyProperty::RotaryInertia),
            "tip mass rotary inertia I_o (kg·m²)"
        );
        assert_eq!(point(BodyProperty::Mass), "point mass 1 mass (kg)");
        assert_eq!(point(BodyProperty::Offset), "point mass 1 offset c (m)");
        assert_eq!(
            point(BodyProperty::RotaryInertia),
            "point mass 1 rotary inertia I_o (kg·m²)"
        );
    }
}
