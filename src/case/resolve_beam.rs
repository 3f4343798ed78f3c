//! Resolution of the structure: `[materials.NAME]`, `[laminate]` and `[laminates.NAME]`,
//! `[beam]` and its `[[beam.segments]]`, `[tip_mass]`, `[[masses]]` and `[[springs]]` → the
//! laminates, the layout along the beam, the tip mass and the attachments.

use std::collections::BTreeMap;

use super::keys::key_of;
use super::locate::blame_changed_mirror;
use super::overrides::OverrideLayer;
use super::schema::{
    BeamInput, CaseInput, LaminateInput, MaterialInput, SegmentInput, TipMassInput,
};
use crate::element::Theory;
use crate::error::{require_positive, Error, Quantity, Result};
use crate::laminate::{Laminate, Layer, Section, DEFAULT_SHEAR_CORRECTION};
use crate::material::{builtin_material, builtin_materials, Material};
use crate::model::{Attachments, Beam, Layout, PointMass, Segment, Spring, TipMass};
use crate::support::Support;

/// Number of elements when the case does not say (the paper's 10).
pub const DEFAULT_ELEMENTS: usize = 10;

/// The most elements one segment may ask for (their sum then cannot overflow; the
/// resource budget refuses far fewer).
const MAX_SEGMENT_ELEMENTS: usize = 1 << 32;

/// The structure of a case: what the finite-element model is assembled from.
pub(super) struct Structure {
    /// The reference laminate: `[laminate]`, else the first segment's.
    pub(super) laminate: Laminate,
    /// Its section.
    pub(super) section: Section,
    /// Theory, length and mesh.
    pub(super) beam: Beam,
    /// `L/h` (of the reference laminate).
    pub(super) aspect_ratio: f64,
    /// The segments and the end supports.
    pub(super) layout: Layout,
    /// The tip mass, if any.
    pub(super) tip_mass: Option<TipMass>,
    /// Point masses and grounded springs.
    pub(super) attachments: Attachments,
}

/// The named stacks `[laminates.NAME]`, with their sections.
type Named = BTreeMap<String, (Laminate, Section)>;

/// A material by name, for the key that names it: `find(key, name)`.
type Find<'a> = dyn Fn(String, &str) -> Result<Material> + 'a;

/// The structure of the case `input`; `override_layers` to blame the layer of a mirrored
/// pair that an override changed.
pub(super) fn resolve_structure(
    input: &CaseInput,
    override_layers: &[OverrideLayer],
) -> Result<Structure> {
    let materials = resolve_materials(&input.materials)?;
    let find = |key: String, name: &str| find_material(&materials, key, name);
    let shear_correction = input
        .beam
        .shear_correction
        .unwrap_or(DEFAULT_SHEAR_CORRECTION);
    let named = resolve_named_laminates(&input.laminates, &find, shear_correction)?;
    let main = match &input.laminate {
        Some(lam) => {
            let laminate = resolve_laminate("laminate", lam, &find, override_layers)?;
            let section = laminate.section(shear_correction)?;
            Some((laminate, section))
        }
        None => None,
    };
    let (laminate, section) = reference_laminate(&main, input.beam.segments.first(), &named)?;
    let thickness = laminate.thickness();
    let length = absolute_or_ratio(
        ("beam", "length", "m", input.beam.length),
        ("aspect_ratio", "L/h", input.beam.aspect_ratio),
        thickness,
    )?;
    let layout = resolve_layout(&input.beam, length, &section, &main, &named)?;
    let elements = layout.elements();
    let tip_mass = input
        .tip_mass
        .as_ref()
        .map(|t| resolve_tip_mass(t, thickness, &find))
        .transpose()?;
    let attachments = resolve_attachments(input, length)?;
    Ok(Structure {
        laminate,
        section,
        beam: Beam {
            theory: input.beam.theory,
            length,
            elements,
        },
        aspect_ratio: length / thickness,
        layout,
        tip_mass,
        attachments,
    })
}

/// The material `name` (built in or `[materials.NAME]`), or an error at `key` listing the
/// known ones.
fn find_material(materials: &[Material], key: String, name: &str) -> Result<Material> {
    materials
        .iter()
        .find(|m| m.name == name)
        .cloned()
        .ok_or_else(|| {
            let known: Vec<&str> = materials.iter().map(|m| m.name.as_str()).collect();
            Error::invalid_key(
                key,
                format!(
                    "unknown material `{name}`; known materials: {} (define others in \
                     [materials.NAME])",
                    known.join(", ")
                ),
            )
        })
}

/// `[laminates.NAME]` → the named stacks and their sections.
fn resolve_named_laminates(
    inputs: &BTreeMap<String, LaminateInput>,
    find: &Find,
    shear_correction: f64,
) -> Result<Named> {
    let mut named = BTreeMap::new();
    for (name, lam) in inputs {
        if name == "laminate" {
            return Err(Error::invalid_key(
                "laminates.laminate",
                "the name `laminate` means [laminate]; give the stack another name",
            ));
        }
        let laminate = resolve_laminate(&format!("laminates.{name}"), lam, find, &[])?;
        let section = laminate
            .section(shear_correction)
            .map_err(|e| rekey(e, "laminate.", &format!("laminates.{name}.")))?;
        named.insert(name.clone(), (laminate, section));
    }
    Ok(named)
}

/// The reference laminate: `[laminate]` (`main`), else the first segment's.
fn reference_laminate(
    main: &Option<(Laminate, Section)>,
    first: Option<&SegmentInput>,
    named: &Named,
) -> Result<(Laminate, Section)> {
    match (main, first) {
        (Some(main), _) => Ok(main.clone()),
        (None, Some(first)) => match first.laminate.as_deref() {
            Some(name) => named
                .get(name)
                .cloned()
                .ok_or_else(|| unknown_laminate(0, name, named)),
            None => Err(Error::invalid_key(
                "beam.segments[0].laminate",
                "names no laminate and there is no [laminate] table: give `laminate = \"NAME\"` \
                     of a [laminates.NAME] table",
            )),
        },
        (None, None) => Err(Error::invalid_key(
            "laminate",
            "missing table [laminate] (the beam's stack; or [laminates.NAME] stacks used by \
             [[beam.segments]])",
        )),
    }
}

/// `[beam]` → the layout: one segment of the reference laminate (`section`) with
/// `beam.elements`, or the `[[beam.segments]]`; the end supports (clamped–free unless
/// `left`, `right` say otherwise).
fn resolve_layout(
    beam: &BeamInput,
    length: f64,
    section: &Section,
    main: &Option<(Laminate, Section)>,
    named: &Named,
) -> Result<Layout> {
    let left = beam.left.unwrap_or(Support::Clamped);
    let right = beam.right.unwrap_or(Support::Free);
    if beam.segments.is_empty() {
        let elements = beam.elements.unwrap_or(DEFAULT_ELEMENTS);
        if elements == 0 {
            return Err(Error::invalid_key("beam.elements", "must be at least 1"));
        }
        return Ok(Layout {
            theory: beam.theory,
            segments: vec![Segment {
                laminate: "laminate".into(),
                section: section.clone(),
                length,
                elements,
                patch: None,
            }],
            left,
            right,
        });
    }
    if beam.elements.is_some() {
        return Err(Error::invalid_key(
            "beam.elements",
            "with [[beam.segments]] give `elements` in each segment instead",
        ));
    }
    resolve_segments(
        beam.theory,
        &beam.segments,
        length,
        main,
        named,
        left,
        right,
    )
}

/// One stack (`[laminate]` or `[laminates.NAME]`, key prefix `prefix`) → a [`Laminate`].
fn resolve_laminate(
    prefix: &str,
    lam: &LaminateInput,
    find: &Find,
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
        return Err(Error::invalid_key(
            format!("{prefix}.layers"),
            format!(
                "the laminate needs at least one layer: add [[{prefix}.layers]] tables with \
                 `material`, `thickness` and `role`, bottom to top"
            ),
        ));
    }
    for (i, layer) in layers.iter().enumerate() {
        require_positive(
            Quantity::key(format!("{prefix}.layers[{i}].thickness")),
            layer.thickness,
        )?;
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

/// An error's key ([`key_of`] its quantity) with `from` at its start replaced by `to`.
fn rekey(error: Error, from: &str, to: &str) -> Error {
    match error {
        Error::Invalid { quantity, rule } if key_of(&quantity).starts_with(from) && from != to => {
            Error::invalid_key(key_of(&quantity).replacen(from, to, 1), rule)
        }
        other => other,
    }
}

/// Segment `i` names a laminate `name` that is not defined.
fn unknown_laminate(i: usize, name: &str, named: &Named) -> Error {
    let known: Vec<&str> = named.keys().map(String::as_str).collect();
    Error::invalid_key(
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

/// `[[beam.segments]]` → the layout: each segment's laminate, its length (`fraction` of
/// `L` or `length` in m; at most one segment without either takes the rest of `L`), its
/// elements and patch.
fn resolve_segments(
    theory: Theory,
    inputs: &[SegmentInput],
    length: f64,
    main: &Option<(Laminate, Section)>,
    named: &Named,
    left: Support,
    right: Support,
) -> Result<Layout> {
    let mut segments = Vec::with_capacity(inputs.len());
    let mut rest = None;
    for (i, s) in inputs.iter().enumerate() {
        let (name, section) = segment_laminate(i, s, main, named)?;
        let segment_length = segment_length(i, s, length, &mut rest)?;
        let key = format!("beam.segments[{i}].elements");
        if s.elements == 0 {
            return Err(Error::invalid_key(key, "must be at least 1"));
        }
        if s.elements > MAX_SEGMENT_ELEMENTS {
            return Err(Error::invalid_key(
                key,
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
    cover_the_length(&mut segments, rest, length)?;
    let layout = Layout {
        theory,
        segments,
        left,
        right,
    };
    layout.validate()?;
    Ok(layout)
}

/// Segment `i`'s laminate: its name and section (`[laminates.NAME]`, or `[laminate]` when
/// it names none).
fn segment_laminate(
    i: usize,
    s: &SegmentInput,
    main: &Option<(Laminate, Section)>,
    named: &Named,
) -> Result<(String, Section)> {
    match s.laminate.as_deref() {
        Some(name) => Ok((
            name.to_string(),
            named
                .get(name)
                .map(|(_, section)| section.clone())
                .ok_or_else(|| unknown_laminate(i, name, named))?,
        )),
        None => match main {
            Some((_, section)) => Ok(("laminate".to_string(), section.clone())),
            None => Err(Error::invalid_key(
                format!("beam.segments[{i}].laminate"),
                "names no laminate and there is no [laminate] table",
            )),
        },
    }
}

/// Segment `i`'s length (m) from `fraction` (of `length`) or `length`; 0 for the one
/// segment that gives neither (it takes the rest of `L`: its index is put in `rest`).
fn segment_length(
    i: usize,
    s: &SegmentInput,
    length: f64,
    rest: &mut Option<usize>,
) -> Result<f64> {
    let key = |k: &str| format!("beam.segments[{i}].{k}");
    match (s.fraction, s.length) {
        (Some(f), None) => {
            if !(f.is_finite() && f > 0.0 && f <= 1.0) {
                return Err(Error::invalid_key(
                    key("fraction"),
                    format!("must be a fraction of L, 0 < fraction ≤ 1 (got {f})"),
                ));
            }
            Ok(f * length)
        }
        (None, Some(l)) => {
            require_positive(Quantity::key(key("length")), l)?;
            Ok(l)
        }
        (Some(_), Some(_)) => Err(Error::invalid_key(
            key("fraction"),
            "give `fraction` (of L) or `length` (m), not both",
        )),
        (None, None) => {
            if let Some(j) = *rest {
                return Err(Error::invalid_key(
                    key("fraction"),
                    format!(
                        "segments {j} and {i} both leave out `fraction` and `length`; only \
                         one segment may take the rest of L"
                    ),
                ));
            }
            *rest = Some(i);
            Ok(0.0)
        }
    }
}

/// The segments cover `L`: segment `rest` (if any) takes what the others leave, else their
/// lengths add up to `L` (to `1e-9 L`).
fn cover_the_length(segments: &mut [Segment], rest: Option<usize>, length: f64) -> Result<()> {
    let given: f64 = segments.iter().map(|s| s.length).sum();
    let tolerance = 1e-9 * length;
    match rest {
        Some(j) => {
            let remainder = length - given;
            if remainder <= tolerance {
                return Err(Error::invalid_key(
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
                return Err(Error::invalid_key(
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
    Ok(())
}

/// `[[masses]]` and `[[springs]]`: positions as `position` (a fraction of `L`) or `x` (m).
fn resolve_attachments(input: &CaseInput, length: f64) -> Result<Attachments> {
    let place = |table: &str, i: usize, position: Option<f64>, x: Option<f64>| -> Result<f64> {
        match (position, x) {
            (Some(p), None) => {
                if p.is_finite() && (0.0..=1.0).contains(&p) {
                    Ok(p * length)
                } else {
                    Err(Error::invalid_key(
                        format!("{table}[{i}].position"),
                        format!("must be a fraction of the length, 0 ≤ position ≤ 1 (got {p})"),
                    ))
                }
            }
            (None, Some(x)) => Ok(x),
            (Some(_), Some(_)) => Err(Error::invalid_key(
                format!("{table}[{i}].position"),
                "give `position` (a fraction of L) or `x` (m), not both",
            )),
            (None, None) => Err(Error::invalid_key(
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

/// A length given either absolutely (`table.key`, m) or as a ratio to the laminate
/// thickness (`table.ratio_key`): exactly one of the two, positive.
fn absolute_or_ratio(
    (table, key, unit, absolute): (&str, &str, &str, Option<f64>),
    (ratio_key, ratio_meaning, ratio): (&str, &str, Option<f64>),
    thickness: f64,
) -> Result<f64> {
    match (absolute, ratio) {
        (Some(value), None) => {
            require_positive(Quantity::key(format!("{table}.{key}")), value)?;
            Ok(value)
        }
        (None, Some(r)) => {
            require_positive(Quantity::key(format!("{table}.{ratio_key}")), r)?;
            Ok(r * thickness)
        }
        (Some(_), Some(_)) => Err(Error::invalid_key(
            format!("{table}.{key}"),
            format!("give exactly one of `{key}` ({unit}) and `{ratio_key}` ({ratio_meaning}), not both"),
        )),
        (None, None) => Err(Error::invalid_key(
            table,
            format!("give exactly one of `{key}` ({unit}) and `{ratio_key}` ({ratio_meaning})"),
        )),
    }
}

/// The built-in materials, with `[materials.NAME]` added or overriding them.
fn resolve_materials(inputs: &BTreeMap<String, MaterialInput>) -> Result<Vec<Material>> {
    let mut materials = builtin_materials();
    for (name, input) in inputs {
        let key = format!("materials.{name}");
        let base = builtin_material(name);
        let need = |field: &str, value: Option<f64>, base: Option<f64>| {
            value.or(base).ok_or_else(|| {
                Error::invalid_key(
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
        material.validate()?;
        materials.retain(|m| m.name != *name);
        materials.push(material);
    }
    Ok(materials)
}

/// `[tip_mass]`: a sphere of a material, or an explicit body.
fn resolve_tip_mass(input: &TipMassInput, thickness: f64, find: &Find) -> Result<TipMass> {
    let sphere = input.material.is_some() || input.radius.is_some() || input.radius_ratio.is_some();
    let explicit = input.mass.is_some() || input.offset.is_some() || input.rotary_inertia.is_some();
    match (sphere, explicit) {
        (true, true) => Err(Error::invalid_key(
            "tip_mass",
            "give either a sphere (`material` with `radius` or `radius_ratio`) or an explicit \
             body (`mass`, `offset`, `rotary_inertia`), not both",
        )),
        (false, false) => Err(Error::invalid_key(
            "tip_mass",
            "give a sphere (`material` with `radius` or `radius_ratio`) or an explicit body \
             (`mass`, optional `offset` and `rotary_inertia`); leave the table out for no tip \
             mass",
        )),
        (true, false) => {
            let name = input.material.as_deref().ok_or_else(|| {
                Error::invalid_key("tip_mass", "a spherical tip mass needs a `material`")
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
                Error::invalid_key("tip_mass", "an explicit tip body needs its `mass` (kg)")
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
