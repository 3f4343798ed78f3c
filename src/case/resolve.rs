//! Resolution: a case file read into its schema → a validated [`Case`] (materials,
//! laminate, beam, tip mass, controller, response options and the warnings).

use std::collections::BTreeMap;
use std::path::Path;

use super::locate::blame_changed_mirror;
use super::schema::{
    CaseInput, GainInput, LaminateInput, MaterialInput, SegmentInput, TipMassInput,
};
use super::{
    Case, OverrideLayer, DEFAULT_ELEMENTS, DEFAULT_VOLTAGE_LIMIT, MAX_CALIBRATED_ASPECT_RATIO,
    MAX_LINEAR_TIP_DEFLECTION_RATIO, MIN_BEAM_ASPECT_RATIO,
};
use crate::analysis::response::{ResponseOptions, DEFAULT_TIP_DEFLECTION_RATIO};
use crate::budget::Limits;
use crate::control::{ControlLaw, Controller};
use crate::dynamics::{Amplifier, Damping, LoopDynamics, Truncation};
use crate::error::{require_positive, Error, Result};
use crate::laminate::Section;
use crate::laminate::{Laminate, Layer, DEFAULT_SHEAR_CORRECTION};
use crate::material::{builtin_material, builtin_materials, Material};
use crate::model::{Attachments, Beam, Layout, PointMass, Segment, Spring, TipMass};
use crate::support::Support;

pub(super) fn resolve(
    input: CaseInput,
    file: &Path,
    text: &str,
    overrides: &[String],
    override_layers: &[OverrideLayer],
) -> Result<Case> {
    let materials = resolve_materials(&input.materials)?;
    let find = |key: String, name: &str| {
        materials
            .iter()
            .find(|m| m.name == name)
            .cloned()
            .ok_or_else(|| {
                let known: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
                Error::invalid(
                    key,
                    format!(
                        "unknown material `{name}`; known materials: {} (define others in \
                         [materials.NAME])",
                        known.join(", ")
                    ),
                )
            })
    };
    let shear_correction = input
        .beam
        .shear_correction
        .unwrap_or(DEFAULT_SHEAR_CORRECTION);
    let mut named = BTreeMap::new();
    for (name, lam) in &input.laminates {
        if name == "laminate" {
            return Err(Error::invalid(
                "laminates.laminate",
                "the name `laminate` means [laminate]; give the stack another name",
            ));
        }
        let laminate = resolve_laminate(&format!("laminates.{name}"), lam, &find, &[])?;
        let section = laminate
            .section(shear_correction)
            .map_err(|e| rekey(e, "laminate.", &format!("laminates.{name}.")))?;
        named.insert(name.clone(), (laminate, section));
    }
    let main = match &input.laminate {
        Some(lam) => {
            let laminate = resolve_laminate("laminate", lam, &find, override_layers)?;
            let section = laminate.section(shear_correction)?;
            Some((laminate, section))
        }
        None => None,
    };
    let segments = &input.beam.segments;
    // The reference laminate: [laminate], else the first segment's.
    let (laminate, section) = match (&main, segments.first()) {
        (Some(main), _) => main.clone(),
        (None, Some(first)) => match first.laminate.as_deref() {
            Some(name) => named
                .get(name)
                .cloned()
                .ok_or_else(|| unknown_laminate(0, name, &named))?,
            None => return Err(Error::invalid(
                "beam.segments[0].laminate",
                "names no laminate and there is no [laminate] table: give `laminate = \"NAME\"` \
                     of a [laminates.NAME] table",
            )),
        },
        (None, None) => {
            return Err(Error::invalid(
                "laminate",
                "missing table [laminate] (the beam's stack; or [laminates.NAME] stacks used by \
                 [[beam.segments]])",
            ))
        }
    };
    let thickness = laminate.thickness();
    let length = absolute_or_ratio(
        ("beam", "length", "m", input.beam.length),
        ("aspect_ratio", "L/h", input.beam.aspect_ratio),
        thickness,
    )?;
    let left = input.beam.left.unwrap_or(Support::Clamped);
    let right = input.beam.right.unwrap_or(Support::Free);
    let layout = if segments.is_empty() {
        let elements = input.beam.elements.unwrap_or(DEFAULT_ELEMENTS);
        if elements == 0 {
            return Err(Error::invalid("beam.elements", "must be at least 1"));
        }
        Layout {
            theory: input.beam.theory,
            segments: vec![Segment {
                laminate: "laminate".into(),
                section: section.clone(),
                length,
                elements,
                patch: None,
            }],
            left,
            right,
        }
    } else {
        if input.beam.elements.is_some() {
            return Err(Error::invalid(
                "beam.elements",
                "with [[beam.segments]] give `elements` in each segment instead",
            ));
        }
        resolve_segments(
            input.beam.theory,
            segments,
            length,
            &main,
            &named,
            left,
            right,
        )?
    };
    let elements = layout.elements();
    let tip_mass = input
        .tip_mass
        .as_ref()
        .map(|t| resolve_tip_mass(t, thickness, &find))
        .transpose()?;
    let attachments = resolve_attachments(&input, length)?;
    let control = &input.control;
    let law = control
        .law
        .unwrap_or(ControlLaw::designed_for(input.beam.theory));
    let voltage_limit = match (control.gain.is_some(), control.voltage_limit, law) {
        (false, None, ControlLaw::Timoshenko | ControlLaw::EulerBernoulli) => {
            Some(DEFAULT_VOLTAGE_LIMIT)
        }
        (_, limit, _) => limit,
    };
    let channel_count = layout.channel_groups()?.len();
    let (gain, channel_gain_ratios) = resolve_gains(control.gain.as_ref(), channel_count)?;
    let controller = Controller::new(law, gain, voltage_limit, control.saturate.unwrap_or(false))?;
    let controller = match control.calibrate.as_deref() {
        None | Some("common") => controller,
        Some("per-channel") => controller.calibrated_per_channel()?,
        Some(other) => {
            return Err(Error::invalid(
                "control.calibrate",
                format!("unknown value `{other}`: \"common\" (the default) or \"per-channel\""),
            ))
        }
    };
    let actuated = layout
        .segments
        .iter()
        .any(|s| s.section.actuation_coefficient != 0.0);
    if layout.segments.len() > 1 && !actuated && law != ControlLaw::None {
        return Err(Error::invalid(
            "control.law",
            "no segment's laminate has an actuator pair, so there is nothing to control: \
             give a segment a laminate with role = \"actuator\" layers, or law = \"none\"",
        ));
    }
    let response = ResponseOptions {
        tip_deflection_ratio: input
            .initial
            .tip_deflection_ratio
            .unwrap_or(DEFAULT_TIP_DEFLECTION_RATIO),
        end_time: input.simulation.end_time,
        output_step: input.simulation.output_step,
        time_step: input.simulation.time_step,
        record_history: true,
        history_end: None,
        limits: Limits::default(),
        route: input.simulation.closed_loop.unwrap_or_default(),
        dynamics: resolve_dynamics(&input)?,
    };
    response.validate()?;
    if controller.saturation.is_some() && !response.dynamics.is_ideal() {
        return Err(Error::invalid(
            "control.saturate",
            "the saturated (Newmark) simulation has neither damping, nor an amplifier filter, \
             nor a modal truncation: remove [damping], control.bandwidth and \
             beam.max_frequency/beam.modes, or the saturation",
        ));
    }
    let aspect_ratio = length / thickness;
    let mut warnings = Vec::new();
    let length_key = if input.beam.length.is_some() {
        "beam.length"
    } else {
        "beam.aspect_ratio"
    };
    if aspect_ratio < MIN_BEAM_ASPECT_RATIO {
        warnings.push(format!(
            "{length_key}: L/h = {} is not a beam: beam theories (Timoshenko and \
             Euler–Bernoulli alike) need a length of at least a few thicknesses \
             (L/h ≥ {MIN_BEAM_ASPECT_RATIO}); the results are not physical",
            short_number(aspect_ratio)
        ));
    }
    if aspect_ratio > MAX_CALIBRATED_ASPECT_RATIO {
        warnings.push(format!(
            "{length_key}: L/h = {} is very slender: above L/h ≈ \
             {MAX_CALIBRATED_ASPECT_RATIO} the gain calibration to a voltage limit may find no \
             gain (the peak voltage no longer reaches the limit); give control.gain instead, \
             or a smaller L/h",
            short_number(aspect_ratio)
        ));
    }
    if response.tip_deflection_ratio > MAX_LINEAR_TIP_DEFLECTION_RATIO {
        warnings.push(format!(
            "initial.tip_deflection_ratio: W(L,0)/L = {} is far outside linear \
             (small-deflection) theory, which the model is (valid for W/L ≲ \
             {MAX_LINEAR_TIP_DEFLECTION_RATIO}); the response only scales with it",
            short_number(response.tip_deflection_ratio)
        ));
    }
    Ok(Case {
        file: file.to_path_buf(),
        text: text.to_string(),
        overrides: overrides.to_vec(),
        layers: override_layers.to_vec(),
        limits: Limits::default(),
        warnings,
        laminate,
        section,
        beam: Beam {
            theory: input.beam.theory,
            length,
            elements,
        },
        layout,
        channel_gain_ratios,
        initial_position: match input.initial.position {
            Some(p) if !(p.is_finite() && p > 0.0 && p <= 1.0) => {
                return Err(Error::invalid(
                    "initial.position",
                    format!("must be a fraction of L, 0 < position ≤ 1 (got {p})"),
                ))
            }
            other => other,
        },
        aspect_ratio,
        tip_mass,
        attachments,
        controller,
        response,
    })
}

/// One stack (`[laminate]` or `[laminates.NAME]`, key prefix `prefix`) → a [`Laminate`].
fn resolve_laminate(
    prefix: &str,
    lam: &LaminateInput,
    find: &dyn Fn(String, &str) -> Result<Material>,
    override_layers: &[OverrideLayer],
) -> Result<Laminate> {
    let mut layers = Vec::with_capacity(lam.layers.len());
    for (i, layer) in lam.layers.iter().enumerate() {
        layers.push(Layer {
            material: find(format!("{prefix}.layers[{i}].material"), &layer.material)?,
            thickness: layer.thickness,
            role: layer.role,
        });
    }
    if layers.is_empty() {
        return Err(Error::invalid(
            format!("{prefix}.layers"),
            format!(
                "the laminate needs at least one layer: add [[{prefix}.layers]] tables with \
                 `material`, `thickness` and `role`, bottom to top"
            ),
        ));
    }
    for (i, layer) in layers.iter().enumerate() {
        require_positive(&format!("{prefix}.layers[{i}].thickness"), layer.thickness)?;
    }
    let layer_count = layers.len();
    let thickness: f64 = layers.iter().map(|l| l.thickness).sum();
    let width = absolute_or_ratio(
        (prefix, "width", "m", lam.width),
        ("width_ratio", "b/h", lam.width_ratio),
        thickness,
    )?;
    Laminate::new(layers, width)
        .map_err(|e| blame_changed_mirror(e, layer_count, override_layers))
        .map_err(|e| rekey(e, "laminate.", &format!("{prefix}.")))
}

/// An error's key with `from` at its start replaced by `to`.
fn rekey(error: Error, from: &str, to: &str) -> Error {
    match error {
        Error::Invalid { key, rule } if key.starts_with(from) && from != to => {
            Error::invalid(key.replacen(from, to, 1), rule)
        }
        other => other,
    }
}

fn unknown_laminate(i: usize, name: &str, named: &BTreeMap<String, (Laminate, Section)>) -> Error {
    let known: Vec<&str> = named.keys().map(String::as_str).collect();
    Error::invalid(
        format!("beam.segments[{i}].laminate"),
        format!(
            "no laminate `{name}`; defined: {} (a [laminates.NAME] table; omit `laminate` for \
             [laminate])",
            if known.is_empty() {
                "none".to_string()
            } else {
                known.join(", ")
            }
        ),
    )
}

/// The most elements one segment may ask for (their sum then cannot overflow; the
/// resource budget refuses far fewer).
const MAX_SEGMENT_ELEMENTS: usize = 1 << 32;

/// `[[beam.segments]]` → the layout: each segment's laminate, its length (`fraction` of
/// `L` or `length` in m; at most one segment without either takes the rest of `L`), its
/// elements and patch.
fn resolve_segments(
    theory: crate::element::Theory,
    inputs: &[SegmentInput],
    length: f64,
    main: &Option<(Laminate, Section)>,
    named: &BTreeMap<String, (Laminate, Section)>,
    left: Support,
    right: Support,
) -> Result<Layout> {
    let mut segments = Vec::with_capacity(inputs.len());
    let mut rest = None;
    for (i, s) in inputs.iter().enumerate() {
        let key = |k: &str| format!("beam.segments[{i}].{k}");
        let (name, section) = match s.laminate.as_deref() {
            Some(name) => (
                name.to_string(),
                named
                    .get(name)
                    .map(|(_, section)| section.clone())
                    .ok_or_else(|| unknown_laminate(i, name, named))?,
            ),
            None => match main {
                Some((_, section)) => ("laminate".to_string(), section.clone()),
                None => {
                    return Err(Error::invalid(
                        key("laminate"),
                        "names no laminate and there is no [laminate] table",
                    ))
                }
            },
        };
        let segment_length = match (s.fraction, s.length) {
            (Some(f), None) => {
                if !(f.is_finite() && f > 0.0 && f <= 1.0) {
                    return Err(Error::invalid(
                        key("fraction"),
                        format!("must be a fraction of L, 0 < fraction ≤ 1 (got {f})"),
                    ));
                }
                f * length
            }
            (None, Some(l)) => {
                require_positive(&key("length"), l)?;
                l
            }
            (Some(_), Some(_)) => {
                return Err(Error::invalid(
                    key("fraction"),
                    "give `fraction` (of L) or `length` (m), not both",
                ))
            }
            (None, None) => {
                if let Some(j) = rest {
                    return Err(Error::invalid(
                        key("fraction"),
                        format!(
                            "segments {j} and {i} both leave out `fraction` and `length`; only \
                             one segment may take the rest of L"
                        ),
                    ));
                }
                rest = Some(i);
                0.0
            }
        };
        if s.elements == 0 {
            return Err(Error::invalid(key("elements"), "must be at least 1"));
        }
        if s.elements > MAX_SEGMENT_ELEMENTS {
            return Err(Error::invalid(
                key("elements"),
                format!(
                    "{} elements is beyond any mesh this program can hold (at most \
                     {MAX_SEGMENT_ELEMENTS})",
                    s.elements
                ),
            ));
        }
        segments.push(Segment {
            laminate: name,
            section,
            length: segment_length,
            elements: s.elements,
            patch: s.patch.clone(),
        });
    }
    let given: f64 = segments.iter().map(|s| s.length).sum();
    let tolerance = 1e-9 * length;
    match rest {
        Some(j) => {
            let remainder = length - given;
            if remainder <= tolerance {
                return Err(Error::invalid(
                    format!("beam.segments[{j}]"),
                    format!(
                        "takes the rest of L, but the other segments already cover {} of L",
                        crate::text::short_number(given / length)
                    ),
                ));
            }
            segments[j].length = remainder;
        }
        None => {
            if (given - length).abs() > tolerance {
                return Err(Error::invalid(
                    "beam.segments",
                    format!(
                        "the segments cover {} of L = {length:e} m, not all of it: make the \
                         fractions add up to 1, or leave `fraction` out of one segment to give \
                         it the rest",
                        crate::text::short_number(given / length)
                    ),
                ));
            }
        }
    }
    let layout = Layout {
        theory,
        segments,
        left,
        right,
    };
    layout.validate()?;
    Ok(layout)
}

/// `control.gain` → the loop's gain `G` and each channel's `G_j / G` (empty: all at `G`).
/// A list gives one gain per channel (numbered from x = 0); `G` is the largest.
fn resolve_gains(input: Option<&GainInput>, channels: usize) -> Result<(Option<f64>, Vec<f64>)> {
    match input {
        None => Ok((None, Vec::new())),
        Some(GainInput::One(g)) => Ok((Some(*g), Vec::new())),
        Some(GainInput::Each(gains)) => {
            if gains.len() != channels {
                return Err(Error::invalid(
                    "control.gain",
                    format!(
                        "gives {} gains; the beam has {channels} actuator channel{} (one gain \
                         per channel from x = 0, or one number for all)",
                        gains.len(),
                        if channels == 1 { "" } else { "s" }
                    ),
                ));
            }
            for (j, g) in gains.iter().enumerate() {
                if !(g.is_finite() && *g >= 0.0) {
                    return Err(Error::invalid(
                        format!("control.gain[{j}]"),
                        format!("must be a finite number ≥ 0 (got {g})"),
                    ));
                }
            }
            let largest = gains.iter().copied().fold(0.0, f64::max);
            let ratios = if largest > 0.0 && gains.iter().any(|g| *g != largest) {
                gains.iter().map(|g| g / largest).collect()
            } else {
                Vec::new()
            };
            Ok((Some(largest), ratios))
        }
    }
}

/// `[[masses]]` and `[[springs]]`: positions as `position` (a fraction of `L`) or `x` (m).
fn resolve_attachments(input: &CaseInput, length: f64) -> Result<Attachments> {
    let place = |table: &str, i: usize, position: Option<f64>, x: Option<f64>| -> Result<f64> {
        match (position, x) {
            (Some(p), None) => {
                if p.is_finite() && (0.0..=1.0).contains(&p) {
                    Ok(p * length)
                } else {
                    Err(Error::invalid(
                        format!("{table}[{i}].position"),
                        format!("must be a fraction of the length, 0 ≤ position ≤ 1 (got {p})"),
                    ))
                }
            }
            (None, Some(x)) => Ok(x),
            (Some(_), Some(_)) => Err(Error::invalid(
                format!("{table}[{i}].position"),
                "give `position` (a fraction of L) or `x` (m), not both",
            )),
            (None, None) => Err(Error::invalid(
                format!("{table}[{i}]"),
                "needs `position` (a fraction of L) or `x` (m)",
            )),
        }
    };
    let mut attachments = Attachments::default();
    for (i, m) in input.masses.iter().enumerate() {
        attachments.masses.push(PointMass {
            x: place("masses", i, m.position, m.x)?,
            body: TipMass {
                mass: m.mass,
                offset: m.offset.unwrap_or(0.0),
                rotary_inertia: m.rotary_inertia.unwrap_or(0.0),
            },
        });
    }
    for (i, k) in input.springs.iter().enumerate() {
        attachments.springs.push(Spring {
            x: place("springs", i, k.position, k.x)?,
            translational: k.translational.unwrap_or(0.0),
            rotational: k.rotational.unwrap_or(0.0),
        });
    }
    attachments.validate(length)?;
    Ok(attachments)
}

/// The loop's regularisations: `[damping]`, `control.bandwidth`/`filter_order`,
/// `beam.max_frequency`/`beam.modes` ([`crate::dynamics`]).
fn resolve_dynamics(input: &CaseInput) -> Result<LoopDynamics> {
    let damping = match (input.damping.modal_ratio, input.damping.rayleigh) {
        (None, None) => Damping::None,
        (Some(ratio), None) => Damping::Modal { ratio },
        (None, Some([alpha, beta])) => Damping::Rayleigh { alpha, beta },
        (Some(_), Some(_)) => {
            return Err(Error::invalid(
                "damping.modal_ratio",
                "give one of `modal_ratio` (ζ of every mode) and `rayleigh = [α, β]`, not both",
            ))
        }
    };
    let amplifier = match (input.control.bandwidth, input.control.filter_order) {
        (None, None) => None,
        (None, Some(_)) => {
            return Err(Error::invalid(
                "control.filter_order",
                "needs control.bandwidth (the amplifier's cut-off frequency, Hz)",
            ))
        }
        (Some(bandwidth), order) => Some(Amplifier {
            bandwidth,
            order: order.unwrap_or(1),
        }),
    };
    let truncation = match (input.beam.max_frequency, input.beam.modes) {
        (None, None) => Truncation::All,
        (Some(hz), None) => Truncation::MaxFrequency(hz),
        (None, Some(n)) => Truncation::Modes(n),
        (Some(_), Some(_)) => {
            return Err(Error::invalid(
                "beam.max_frequency",
                "give one of `max_frequency` (Hz) and `modes` (a count), not both",
            ))
        }
    };
    // (Its values are checked with the other response options, `ResponseOptions::validate`.)
    Ok(LoopDynamics {
        damping,
        amplifier,
        truncation,
    })
}

/// `value` in plain notation for moderate magnitudes, else in exponent form (`1e300`).
fn short_number(value: f64) -> String {
    if value == 0.0 || (1e-3..1e6).contains(&value.abs()) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

/// A length given either absolutely (`table.key`, m) or as a ratio to the laminate
/// thickness (`table.ratio_key`): exactly one of the two, positive.
fn absolute_or_ratio(
    (table, key, unit, absolute): (&str, &str, &str, Option<f64>),
    (ratio_key, ratio_meaning, ratio): (&str, &str, Option<f64>),
    thickness: f64,
) -> Result<f64> {
    match (absolute, ratio) {
        (Some(value), None) => {
            require_positive(&format!("{table}.{key}"), value)?;
            Ok(value)
        }
        (None, Some(r)) => {
            require_positive(&format!("{table}.{ratio_key}"), r)?;
            Ok(r * thickness)
        }
        (Some(_), Some(_)) => Err(Error::invalid(
            format!("{table}.{key}"),
            format!("give exactly one of `{key}` ({unit}) and `{ratio_key}` ({ratio_meaning}), not both"),
        )),
        (None, None) => Err(Error::invalid(
            table,
            format!("give exactly one of `{key}` ({unit}) and `{ratio_key}` ({ratio_meaning})"),
        )),
    }
}

fn resolve_materials(inputs: &BTreeMap<String, MaterialInput>) -> Result<Vec<Material>> {
    let mut materials = builtin_materials();
    for (name, input) in inputs {
        let key = format!("materials.{name}");
        let base = builtin_material(name);
        let need = |field: &str, value: Option<f64>, base: Option<f64>| {
            value.or(base).ok_or_else(|| {
                Error::invalid(
                    key.clone(),
                    format!("`{field}` is required for `{name}`, which is not a built-in material"),
                )
            })
        };
        let material = Material {
            name: name.clone(),
            youngs_modulus: need(
                "youngs_modulus",
                input.youngs_modulus,
                base.as_ref().map(|b| b.youngs_modulus),
            )?,
            shear_modulus: need(
                "shear_modulus",
                input.shear_modulus,
                base.as_ref().map(|b| b.shear_modulus),
            )?,
            density: need("density", input.density, base.as_ref().map(|b| b.density))?,
            d31: input.d31.or(base.as_ref().map(|b| b.d31)).unwrap_or(0.0),
            permittivity: input
                .permittivity
                .or(base.as_ref().and_then(|b| b.permittivity)),
        };
        material.validate(&key)?;
        materials.retain(|m| m.name != *name);
        materials.push(material);
    }
    Ok(materials)
}

fn resolve_tip_mass(
    input: &TipMassInput,
    thickness: f64,
    find: &dyn Fn(String, &str) -> Result<Material>,
) -> Result<TipMass> {
    let sphere = input.material.is_some() || input.radius.is_some() || input.radius_ratio.is_some();
    let explicit = input.mass.is_some() || input.offset.is_some() || input.rotary_inertia.is_some();
    match (sphere, explicit) {
        (true, true) => Err(Error::invalid(
            "tip_mass",
            "give either a sphere (`material` with `radius` or `radius_ratio`) or an explicit \
             body (`mass`, `offset`, `rotary_inertia`), not both",
        )),
        (false, false) => Err(Error::invalid(
            "tip_mass",
            "give a sphere (`material` with `radius` or `radius_ratio`) or an explicit body \
             (`mass`, optional `offset` and `rotary_inertia`); leave the table out for no tip \
             mass",
        )),
        (true, false) => {
            let name = input.material.as_deref().ok_or_else(|| {
                Error::invalid("tip_mass", "a spherical tip mass needs a `material`")
            })?;
            let material = find("tip_mass.material".into(), name)?;
            let radius = absolute_or_ratio(
                ("tip_mass", "radius", "m", input.radius),
                ("radius_ratio", "c/h", input.radius_ratio),
                thickness,
            )?;
            Ok(TipMass::sphere(material.density, radius))
        }
        (false, true) => {
            let mass = input.mass.ok_or_else(|| {
                Error::invalid("tip_mass", "an explicit tip body needs its `mass` (kg)")
            })?;
            let tip = TipMass {
                mass,
                offset: input.offset.unwrap_or(0.0),
                rotary_inertia: input.rotary_inertia.unwrap_or(0.0),
            };
            tip.validate()?;
            Ok(tip)
        }
    }
}
