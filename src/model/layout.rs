//! The beam's geometry: a uniform [`Beam`], or [`Segment`]s of named laminates with
//! patches and supports ([`Layout`]), and the mesh elements it is cut into.

use serde::Serialize;

use crate::element::Theory;
use crate::error::{require_positive, Error, Quantity, Result, SectionProperty, SegmentField};
use crate::laminate::Section;
use crate::support::Support;

/// Largest accepted ratio of the longest to the shortest element of a segmented mesh
/// ([`Layout::validate`]).
pub const MAX_ELEMENT_LENGTH_RATIO: f64 = 100.0;

/// The beam as modelled: theory, length and mesh of a uniform beam (one segment).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Beam {
    /// Which theory the elements follow.
    pub theory: Theory,
    /// Length `L` (m).
    pub length: f64,
    /// Number of equal elements `n`.
    pub elements: usize,
}

impl Beam {
    /// A beam of `elements` elements whose length is `aspect_ratio` times the laminate's
    /// total thickness: `L = (L/h) h`.
    ///
    /// ```
    /// use smartbeam::{element::Theory, model::Beam};
    /// let laminate = &smartbeam::paper_case().laminate;
    /// let beam = Beam::from_aspect_ratio(Theory::Timoshenko, laminate, 10.0, 10);
    /// assert!((beam.length - 10.0 * 3.72e-3).abs() < 1e-12 * beam.length);
    /// ```
    pub fn from_aspect_ratio(
        theory: Theory,
        laminate: &crate::laminate::Laminate,
        aspect_ratio: f64,
        elements: usize,
    ) -> Beam {
        Beam {
            theory,
            length: aspect_ratio * laminate.thickness(),
            elements,
        }
    }
}

/// One uniform stretch of the beam (`[[beam.segments]]`): its laminate's section and its
/// share of the mesh.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Segment {
    /// Name of its laminate in the case file (`laminate` for `[laminate]`).
    pub laminate: String,
    /// The laminate's section properties.
    #[serde(skip)]
    pub section: Section,
    /// Length (m).
    pub length: f64,
    /// Number of equal elements.
    pub elements: usize,
    /// The patch it belongs to: contiguous segments of the same laminate with the same
    /// patch name are one actuator channel (`None`: an actuated segment is a channel of
    /// its own).
    pub patch: Option<String>,
}

/// The beam's segments, bottom (`x = 0`) to tip (`x = L`), and its end supports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Layout {
    /// Which theory the elements follow.
    pub theory: Theory,
    /// The segments, in order along `x`; their lengths add up to `L`.
    pub segments: Vec<Segment>,
    /// Support at `x = 0`.
    pub left: Support,
    /// Support at `x = L`.
    pub right: Support,
}

impl Layout {
    /// The paper's layout: one segment of `section` over the whole `beam`, clamped at
    /// `x = 0` and free at `x = L`.
    pub fn cantilever(section: &Section, beam: &Beam) -> Layout {
        Layout {
            theory: beam.theory,
            segments: vec![Segment {
                laminate: "laminate".into(),
                section: section.clone(),
                length: beam.length,
                elements: beam.elements,
                patch: None,
            }],
            left: Support::Clamped,
            right: Support::Free,
        }
    }

    /// Total length `L = Σ` segment lengths (m).
    pub fn length(&self) -> f64 {
        self.segments.iter().map(|s| s.length).sum()
    }

    /// Total number of elements.
    pub fn elements(&self) -> usize {
        self.segments.iter().map(|s| s.elements).sum()
    }

    /// The actuator channels' names and segments: every actuated segment, contiguous
    /// segments of the same laminate with the same `patch` merged (a beam of one segment
    /// is always one channel, its sensors outputs even without actuators). Errors: a patch
    /// on a laminate without actuators, a patch name on segments that are not contiguous,
    /// a patch over two laminates.
    pub(crate) fn channel_groups(&self) -> Result<Vec<(String, Vec<usize>)>> {
        let layout = self;
        let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
        for (i, segment) in layout.segments.iter().enumerate() {
            // A beam of one segment is always one channel (its sensors are outputs even
            // without an actuator pair, J1 = 0); otherwise unactuated segments are bare.
            if segment.section.actuation_coefficient == 0.0 && layout.segments.len() > 1 {
                if segment.patch.is_some() {
                    return Err(Error::invalid(
                        Quantity::Segment {
                            index: i,
                            field: SegmentField::Patch,
                        },
                        format!(
                            "laminate `{}` has no actuator pair, so the segment cannot be part of \
                             a patch (channel)",
                            segment.laminate
                        ),
                    ));
                }
                continue;
            }
            let joins = match (&segment.patch, groups.last()) {
                (Some(name), Some((last, members))) => {
                    let previous = &layout.segments[*members.last().unwrap_or(&i)];
                    if last == name && members.last() == Some(&(i - 1)) {
                        if previous.laminate != segment.laminate {
                            return Err(Error::invalid(
                                Quantity::Segment {
                                    index: i,
                                    field: SegmentField::Patch,
                                },
                                format!(
                                    "patch `{name}` spans laminates `{}` and `{}`; one patch is \
                                     one laminate",
                                    previous.laminate, segment.laminate
                                ),
                            ));
                        }
                        true
                    } else {
                        false
                    }
                }
                _ => false,
            };
            if joins {
                if let Some((_, members)) = groups.last_mut() {
                    members.push(i);
                }
                continue;
            }
            let name = match &segment.patch {
                Some(name) => {
                    if groups.iter().any(|(n, _)| n == name) {
                        return Err(Error::invalid(
                            Quantity::Segment {
                                index: i,
                                field: SegmentField::Patch,
                            },
                            format!(
                                "patch `{name}` is used by segments that are not contiguous; \
                                 give each patch its own name"
                            ),
                        ));
                    }
                    name.clone()
                }
                None if layout.segments.len() == 1 => "beam".into(),
                None => format!("segments[{i}]"),
            };
            groups.push((name, vec![i]));
        }
        Ok(groups)
    }

    /// Checks the segments ([`Quantity::Segment`]; a beam of one segment is the beam:
    /// [`Quantity::BeamLength`], [`Quantity::Elements`], [`Quantity::Section`]).
    pub fn validate(&self) -> Result<()> {
        if self.segments.is_empty() {
            return Err(Error::invalid(
                Quantity::Segments,
                "needs at least one segment",
            ));
        }
        let single = self.segments.len() == 1;
        for (i, s) in self.segments.iter().enumerate() {
            let key = |whole: Quantity, field: SegmentField| {
                if single {
                    whole
                } else {
                    Quantity::Segment { index: i, field }
                }
            };
            require_positive(key(Quantity::BeamLength, SegmentField::Length), s.length)?;
            if s.elements == 0 {
                return Err(Error::invalid(
                    key(Quantity::Elements, SegmentField::Elements),
                    "must be at least 1",
                ));
            }
            let lam = |property| {
                let laminate = s.laminate.clone();
                key(
                    Quantity::Section(property),
                    SegmentField::Section { laminate, property },
                )
            };
            require_positive(
                lam(SectionProperty::BendingStiffness),
                s.section.bending_stiffness,
            )?;
            require_positive(
                lam(SectionProperty::ShearStiffness),
                s.section.shear_stiffness,
            )?;
            require_positive(
                lam(SectionProperty::MassPerLength),
                s.section.mass_per_length,
            )?;
        }
        // Element lengths that differ too much make K ill-conditioned (element stiffness
        // ∝ EI/h³): a ratio of 5e3 moved the first frequency by 4e-3 and flipped a static
        // slope at 2e4, with no solver failing. Refuse it.
        let lengths = self.segments.iter().map(|s| s.length / s.elements as f64);
        let (shortest, longest) =
            lengths.fold((f64::INFINITY, 0.0f64), |(a, b), h| (a.min(h), b.max(h)));
        if longest > MAX_ELEMENT_LENGTH_RATIO * shortest {
            return Err(Error::invalid(
                Quantity::Segments,
                format!(
                    "the elements' lengths differ by a factor {:.3e} (from {shortest:.3e} m to \
                     {longest:.3e} m), above {MAX_ELEMENT_LENGTH_RATIO}: the stiffness matrix \
                     would be too ill-conditioned to trust; give the short segments fewer \
                     elements or the long ones more",
                    longest / shortest
                ),
            ));
        }
        self.channel_groups().map(|_| ())
    }
}

/// One finite element of the mesh.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MeshElement {
    /// Position of its first node `x_e` (m).
    pub start: f64,
    /// Position of its second node (m).
    pub end: f64,
    /// Its length `h_e` (m).
    pub length: f64,
    /// Its rigidity ratio `ν` (0 for Euler–Bernoulli).
    pub rigidity_ratio: f64,
    /// Index of the segment it belongs to.
    pub segment: usize,
}
