//! The finite-element model of the beam: segments and their mesh, assembly, supports, tip
//! mass, point masses and springs, the actuator channels (`D_j`, eq. 28 and the remark on
//! partial patches after eq. 25) and the output rows.
//!
//! DOF numbering: node by node along `x`, `W_i` before `φ_i`, skipping what the supports
//! hold ([`crate::support`]). For the paper's cantilever (clamped at node 0, free at node
//! `n`) node `i = 1..=n` carries `W_i` at index `2(i−1)` and `φ_i` at `2(i−1)+1`.
//! The equations of motion are (eq. 25 with the misprint fixed, physics notes):
//!
//! ```text
//! M Δ″ + K Δ = Σ_j D_j M^a_j(t),   M^a_j = J1_j V_j(t)
//! ```

use faer::Mat;
use serde::Serialize;

use crate::element::{self, ElementVector, Theory};
use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::laminate::Section;
use crate::support::Support;

/// Half-bandwidth of `M` and `K` in the DOF numbering above: a DOF couples with at most
/// the 3 following ones (its own node's other DOF and the next node's two).
pub const HALF_BANDWIDTH: usize = 3;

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

    /// Checks the values; key paths are those of the case file's `[tip_mass]` table.
    pub fn validate(&self) -> Result<()> {
        require_positive("tip_mass.mass", self.mass)?;
        require_non_negative("tip_mass.offset", self.offset)?;
        require_non_negative("tip_mass.rotary_inertia", self.rotary_inertia)
    }

    /// The 2×2 mass block it adds to the tip `(W, φ)` DOFs:
    ///
    /// ```text
    /// [  M_t       −M_t c       ]
    /// [ −M_t c     M_t c² + I_o ]
    /// ```
    pub fn mass_block(&self) -> [[f64; 2]; 2] {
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

    /// Checks the values against the beam length `length` (keys of the case file).
    pub fn validate(&self, length: f64) -> Result<()> {
        let inside = |key: String, x: f64| -> Result<()> {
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
            inside(format!("masses[{i}].position"), m.x)?;
            m.body.validate().map_err(|e| match e {
                Error::Invalid { key, rule } => {
                    Error::invalid(key.replacen("tip_mass", &format!("masses[{i}]"), 1), rule)
                }
                other => other,
            })?;
        }
        for (i, k) in self.springs.iter().enumerate() {
            inside(format!("springs[{i}].position"), k.x)?;
            require_non_negative(&format!("springs[{i}].translational"), k.translational)?;
            require_non_negative(&format!("springs[{i}].rotational"), k.rotational)?;
        }
        Ok(())
    }
}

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
    pub fn channel_groups(&self) -> Result<Vec<(String, Vec<usize>)>> {
        let layout = self;
        let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
        for (i, segment) in layout.segments.iter().enumerate() {
            // A beam of one segment is always one channel (its sensors are outputs even
            // without an actuator pair, J1 = 0); otherwise unactuated segments are bare.
            if segment.section.actuation_coefficient == 0.0 && layout.segments.len() > 1 {
                if segment.patch.is_some() {
                    return Err(Error::invalid(
                        format!("beam.segments[{i}].patch"),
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
                                format!("beam.segments[{i}].patch"),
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
                            format!("beam.segments[{i}].patch"),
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

    /// Checks the segments (key paths of the case file: `beam.segments[i]....`, or
    /// `beam....` for a single segment).
    pub fn validate(&self) -> Result<()> {
        if self.segments.is_empty() {
            return Err(Error::invalid(
                "beam.segments",
                "needs at least one segment",
            ));
        }
        let single = self.segments.len() == 1;
        for (i, s) in self.segments.iter().enumerate() {
            let key = |k: &str| {
                if single {
                    format!("beam.{k}")
                } else {
                    format!("beam.segments[{i}].{k}")
                }
            };
            require_positive(&key("length"), s.length)?;
            if s.elements == 0 {
                return Err(Error::invalid(key("elements"), "must be at least 1"));
            }
            let lam = |k: &str| {
                if single {
                    format!("laminate.{k}")
                } else {
                    format!("beam.segments[{i}].laminate ({}): {k}", s.laminate)
                }
            };
            require_positive(&lam("bending_stiffness"), s.section.bending_stiffness)?;
            require_positive(&lam("shear_stiffness"), s.section.shear_stiffness)?;
            require_positive(&lam("mass_per_length"), s.section.mass_per_length)?;
        }
        // Element lengths that differ too much make K ill-conditioned (element stiffness
        // ∝ EI/h³): a ratio of 5e3 moved the first frequency by 4e-3 and flipped a static
        // slope at 2e4, with no solver failing. Refuse it.
        let lengths = self.segments.iter().map(|s| s.length / s.elements as f64);
        let (shortest, longest) =
            lengths.fold((f64::INFINITY, 0.0f64), |(a, b), h| (a.min(h), b.max(h)));
        if longest > MAX_ELEMENT_LENGTH_RATIO * shortest {
            return Err(Error::invalid(
                "beam.segments",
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

/// An actuator channel: a patch (one or more contiguous segments of a laminate with an
/// actuator pair) driven by one voltage `V_j`, with its sensor layers.
///
/// Eq. 25 with the remark on partial patches: the patch over `[x_s, x_e]` applies the
/// moment `M^a_j = J1_j V_j` at its ends, generalised force `D_j M^a_j` with
/// `D_j · Δ = φ(x_e) − φ(x_s)`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Channel {
    /// Its name: the patch name, the segment (`segments[i]`), or `beam` for a beam of one
    /// segment.
    pub name: String,
    /// Start `x_s` of the patch (m).
    pub start: f64,
    /// End `x_e` of the patch (m).
    pub end: f64,
    /// Indices of its segments.
    pub segments: Vec<usize>,
    /// `J1_j` of its laminate (N·m/V), eq. 20.
    pub actuation_coefficient: f64,
    /// Actuator influence vector `D_j` (free DOFs): `D_j · Δ = φ(x_e) − φ(x_s)`.
    pub actuator: Vec<f64>,
    /// Row of the rotation difference `φ(x_e) − φ(x_s)` (exactly ±1 on the nodal DOFs):
    /// the feedback of eq. 21b is `V_j = −G J1_j d/dt` of it, and for a full-length patch
    /// on a cantilever it is the tip rotation.
    pub rotation_row: Vec<f64>,
    /// Row of the slope difference `W′(x_e) − W′(x_s)` from the patch's own elements, with
    /// `W′ = 0` at an end that sits on a support holding the rotation (the Euler–Bernoulli
    /// design model's clamp): the feedback of eq. 21a is `V_j = +G J1_j d/dt` of it.
    pub slope_row: Vec<f64>,
    /// One row per sensor layer of its laminate: the charge `q = c·Δ` (C), eq. 14b
    /// (Timoshenko, `φ(x_e) − φ(x_s)`) or 14a (Euler–Bernoulli, via the slope row).
    pub sensor_charge_rows: Vec<Vec<f64>>,
    /// Capacitance of each sensor layer `ε33 b (x_e − x_s) / t_s` (F).
    pub sensor_capacitances: Vec<f64>,
    /// Its gain relative to the loop's, `G_j / G` (1 unless `control.gain` lists one gain
    /// per channel): the channel's amplifier setting.
    pub gain_ratio: f64,
}

/// The assembled model of the beam.
#[derive(Debug, Clone)]
pub struct Model {
    /// Theory of the elements.
    pub theory: Theory,
    /// The reference section: that of the first channel's laminate, or of the first
    /// segment when no segment is actuated (the only one for a uniform beam).
    pub section: Section,
    /// Length `L` (m).
    pub length: f64,
    /// Number of elements `n`.
    pub elements: usize,
    /// The segments, supports and theory the model was built from.
    pub layout: Layout,
    /// The mesh, element by element along `x`.
    pub mesh: Vec<MeshElement>,
    /// The global indices of each node's `(W, φ)`; `None` where a support holds it.
    pub node_dofs: Vec<[Option<usize>; 2]>,
    /// The tip mass, if any.
    pub tip_mass: Option<TipMass>,
    /// Point masses and grounded springs along the beam.
    pub attachments: Attachments,
    /// Global mass matrix `M` (free DOFs), including the tip mass.
    pub mass: Mat<f64>,
    /// Global stiffness matrix `K` (free DOFs).
    pub stiffness: Mat<f64>,
    /// The actuator channels, along `x`.
    pub channels: Vec<Channel>,
    /// Actuator influence vector `D` of the first channel (eq. 28): generalised force per
    /// unit moment `M^a` (zeros without a channel).
    pub actuator: Vec<f64>,
    /// Output row of the tip deflection: `W(L) = c·Δ` (m).
    pub tip_deflection_row: Vec<f64>,
    /// Output row of the tip rotation: `φ(L) = c·Δ` (rad).
    pub tip_rotation_row: Vec<f64>,
    /// Output row of the tip slope from the element interpolation: `W′(L) = c·Δ`. For
    /// Euler–Bernoulli it equals `−φ(L)`; for Timoshenko it differs by the last element's
    /// shear strain.
    pub tip_slope_row: Vec<f64>,
    /// Where the closed-loop response starts and settles (m): the initial state is the
    /// static shape under a force there, scaled to `W(x_r, 0) = ratio · L`, and the
    /// settling time is that of `W(x_r, t)`. `L` (the tip, the paper's) unless
    /// `initial.position` moves it ([`Model::with_reference`]).
    pub reference_position: f64,
    /// The row of `W(x_r)` (m): [`Model::tip_deflection_row`] for the tip.
    pub reference_deflection_row: Vec<f64>,
    /// The first channel's sensor charge rows (C), eq. 14 ([`Channel::sensor_charge_rows`]).
    pub sensor_charge_rows: Vec<Vec<f64>>,
    /// The first channel's sensor capacitances (F).
    pub sensor_capacitances: Vec<f64>,
}

/// Deflection, rotation and their derivatives at a point of the beam.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PointState {
    /// Position `x` (m).
    pub x: f64,
    /// Deflection `W(x)` (m).
    pub deflection: f64,
    /// Rotation `φ(x)` (rad).
    pub rotation: f64,
    /// Slope `W′(x)` (rad).
    pub slope: f64,
    /// Curvature `φ′(x)` (1/m).
    pub curvature: f64,
}

impl Model {
    /// Assembles the cantilever model of `beam` with `section` and an optional tip mass.
    pub fn new(section: &Section, beam: &Beam, tip_mass: Option<TipMass>) -> Result<Model> {
        Model::with_attachments(section, beam, tip_mass, &Attachments::default())
    }

    /// [`Model::new`] with point masses and grounded springs along the beam.
    pub fn with_attachments(
        section: &Section,
        beam: &Beam,
        tip_mass: Option<TipMass>,
        attachments: &Attachments,
    ) -> Result<Model> {
        require_positive("beam.length", beam.length)?;
        if beam.elements == 0 {
            return Err(Error::invalid("beam.elements", "must be at least 1"));
        }
        Model::assemble(&Layout::cantilever(section, beam), tip_mass, attachments)
    }

    /// Assembles the model of a segmented beam with its supports, an optional tip mass at
    /// `x = L` and attachments.
    pub fn assemble(
        layout: &Layout,
        tip_mass: Option<TipMass>,
        attachments: &Attachments,
    ) -> Result<Model> {
        layout.validate()?;
        if let Some(tip) = &tip_mass {
            tip.validate()?;
        }
        let length = layout.length();
        attachments.validate(length)?;
        let n = layout.elements();
        let theory = layout.theory;
        // The mesh: equal elements within each segment, nodes on every segment boundary.
        let mut mesh = Vec::with_capacity(n);
        let mut segment_start = 0.0;
        for (index, segment) in layout.segments.iter().enumerate() {
            let h = segment.length / segment.elements as f64;
            let nu = element::rigidity_ratio(theory, &segment.section, h);
            for k in 0..segment.elements {
                mesh.push(MeshElement {
                    start: segment_start + k as f64 * h,
                    end: segment_start + (k + 1) as f64 * h,
                    length: h,
                    rigidity_ratio: nu,
                    segment: index,
                });
            }
            segment_start += segment.length;
        }
        let node_dofs = number_dofs(n, layout.left, layout.right);
        let dofs = node_dofs.iter().flatten().flatten().count();
        if dofs == 0 {
            return Err(Error::invalid(
                "beam",
                "a single element held at both ends has no free DOF; use more elements",
            ));
        }
        let mut mass = Mat::<f64>::zeros(dofs, dofs);
        let mut stiffness = Mat::<f64>::zeros(dofs, dofs);
        // Element matrices once per segment (they are equal within a segment).
        for (index, segment) in layout.segments.iter().enumerate() {
            let h = segment.length / segment.elements as f64;
            let me = element::mass_matrix(theory, &segment.section, h);
            let ke = element::stiffness_matrix(theory, &segment.section, h);
            for e in (0..n).filter(|&e| mesh[e].segment == index) {
                let map = element_dofs(&node_dofs, e);
                for (a, ga) in map.iter().enumerate() {
                    let Some(ga) = *ga else { continue };
                    for (b, gb) in map.iter().enumerate() {
                        let Some(gb) = *gb else { continue };
                        mass[(ga, gb)] += me[a][b];
                        stiffness[(ga, gb)] += ke[a][b];
                    }
                }
            }
        }
        let tip = node_dofs[n];
        if let Some(body) = &tip_mass {
            let block = body.mass_block();
            for (a, ga) in tip.iter().enumerate() {
                let Some(ga) = *ga else { continue };
                for (b, gb) in tip.iter().enumerate() {
                    let Some(gb) = *gb else { continue };
                    mass[(ga, gb)] += block[a][b];
                }
            }
        }
        // Attachments through the shape functions of the element that holds them (a node:
        // the nodal DOFs themselves); the contributions stay inside the element's block.
        let at = |x: f64| {
            let (e, xi) = element_at(&mesh, layout, x);
            let xi = xi.clamp(0.0, 1.0);
            let (nu, h) = (mesh[e].rigidity_ratio, mesh[e].length);
            (
                element_dofs(&node_dofs, e),
                element::deflection_shape(xi, nu, h),
                element::rotation_shape(xi, nu, h),
            )
        };
        for m in &attachments.masses {
            let (map, w, p) = at(m.x);
            let c = m.body.offset;
            let moved: ElementVector = std::array::from_fn(|a| w[a] - c * p[a]);
            add_outer(&mut mass, &map, &moved, m.body.mass);
            add_outer(&mut mass, &map, &p, m.body.rotary_inertia);
        }
        for k in &attachments.springs {
            let (map, w, p) = at(k.x);
            add_outer(&mut stiffness, &map, &w, k.translational);
            add_outer(&mut stiffness, &map, &p, k.rotational);
        }
        let unit = |index: Option<usize>| {
            let mut row = vec![0.0; dofs];
            if let Some(index) = index {
                row[index] = 1.0;
            }
            row
        };
        let last = &mesh[n - 1];
        let tip_deflection_row = unit(tip[0]);
        let tip_rotation_row = unit(tip[1]);
        let tip_slope_row = scatter_element_row(
            &node_dofs,
            n - 1,
            &element::deflection_shape_slope(1.0, last.rigidity_ratio, last.length),
            dofs,
        );
        let channels = channels(layout, &mesh, &node_dofs, dofs)?;
        let section = channels
            .first()
            .map_or(&layout.segments[0], |c| &layout.segments[c.segments[0]])
            .section
            .clone();
        let first = channels.first();
        Ok(Model {
            theory,
            section,
            length,
            elements: n,
            layout: layout.clone(),
            actuator: first.map_or_else(|| vec![0.0; dofs], |c| c.actuator.clone()),
            sensor_charge_rows: first.map_or_else(Vec::new, |c| c.sensor_charge_rows.clone()),
            sensor_capacitances: first.map_or_else(Vec::new, |c| c.sensor_capacitances.clone()),
            channels,
            mesh,
            node_dofs,
            tip_mass,
            attachments: attachments.clone(),
            mass,
            stiffness,
            reference_position: length,
            reference_deflection_row: tip_deflection_row.clone(),
            tip_deflection_row,
            tip_rotation_row,
            tip_slope_row,
        })
    }

    /// This model with the response's reference point at `x` (m, `0 < x ≤ L`): its
    /// initial deflection there and its settling measured there (a beam whose tip a
    /// support holds). Key `initial.position`.
    pub fn with_reference(mut self, x: f64) -> Result<Model> {
        if !(x.is_finite() && x > 0.0 && x <= self.length * (1.0 + 4.0 * f64::EPSILON)) {
            return Err(Error::invalid(
                "initial.position",
                format!("must lie on the beam, 0 < x ≤ L (got {x:e} m)"),
            ));
        }
        self.reference_deflection_row = self.deflection_row_at(x);
        self.reference_position = x.min(self.length);
        if self.reference_deflection_row.iter().all(|c| *c == 0.0) {
            return Err(Error::invalid(
                "initial.position",
                "is a point whose deflection a support holds at zero; choose another point",
            ));
        }
        Ok(self)
    }

    /// The channels, numbered from 1 along the beam, for messages: `1 (root), 2 (outer)`
    /// (`none` without a channel).
    pub fn channel_names(&self) -> String {
        let names: Vec<String> = self
            .channels
            .iter()
            .enumerate()
            .map(|(j, c)| format!("{} ({})", j + 1, c.name))
            .collect();
        if names.is_empty() {
            "none".into()
        } else {
            names.join(", ")
        }
    }

    /// Number of rigid-body modes the supports and grounded springs leave free (0, 1 or
    /// 2): the rank deficiency of the rigid motions `W = a + b x`, `φ = −b` on everything
    /// that holds the beam. A model with one is a mechanism: no static solution under a
    /// general load, zero natural frequencies.
    pub fn rigid_body_modes(&self) -> usize {
        // Rows (coefficient of a, coefficient of b) of each constraint on (a, b).
        let mut rows: Vec<[f64; 2]> = Vec::new();
        let ends = [(0.0, self.layout.left), (self.length, self.layout.right)];
        for (x, support) in ends {
            if support.holds_deflection() {
                rows.push([1.0, x]);
            }
            if support.holds_rotation() {
                rows.push([0.0, -1.0]);
            }
        }
        for k in &self.attachments.springs {
            if k.translational > 0.0 {
                rows.push([1.0, k.x]);
            }
            if k.rotational > 0.0 {
                rows.push([0.0, -1.0]);
            }
        }
        // Rank of the r × 2 matrix with columns scaled by (1, L).
        let scaled: Vec<[f64; 2]> = rows.iter().map(|r| [r[0], r[1] / self.length]).collect();
        let any = scaled.iter().any(|r| r[0] != 0.0 || r[1] != 0.0);
        let two = scaled.iter().enumerate().any(|(i, p)| {
            scaled[i + 1..]
                .iter()
                .any(|q| (p[0] * q[1] - p[1] * q[0]).abs() > 1e-12)
        });
        2 - usize::from(any) - usize::from(two)
    }

    /// This model with every entry of `K` and `M` in the band multiplied by
    /// `1 + direction · s_ij · relative`, with fixed pseudo-random signs `s_ij = s_ji = ±1`
    /// (`direction = ±1` flips them all): the model as known to rounding, for a probe of how
    /// sensitive a result is to the errors of the model data and of the computations on
    /// them (whose backward errors are of this kind).
    pub fn perturbed(&self, relative: f64, direction: f64) -> Model {
        let mut model = self.clone();
        let n = self.dofs();
        let sign = |i: usize, j: usize, salt: u64| {
            let mut z = ((i as u64) << 32 ^ j as u64 ^ salt).wrapping_add(0x9E37_79B9_7F4A_7C15);
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            if (z ^ (z >> 31)) & 1 == 0 {
                direction
            } else {
                -direction
            }
        };
        for (matrix, salt) in [(&mut model.stiffness, 0x5eed), (&mut model.mass, 0xa11e)] {
            for j in 0..n {
                for i in j..(j + HALF_BANDWIDTH + 1).min(n) {
                    let v = matrix[(i, j)] * (1.0 + sign(i, j, salt) * relative);
                    matrix[(i, j)] = v;
                    matrix[(j, i)] = v;
                }
            }
        }
        model
    }

    /// Number of free DOFs (`2n` for the paper's cantilever).
    pub fn dofs(&self) -> usize {
        self.mass.nrows()
    }

    /// Node positions `x_i`, `i = 0..=n` (m).
    pub fn node_positions(&self) -> Vec<f64> {
        self.mesh
            .iter()
            .map(|e| e.start)
            .chain(self.mesh.last().map(|e| e.end))
            .collect()
    }

    /// The nodal values `(W_i, φ_i)` of the DOF vector `dofs` at every node, the supports'
    /// zeros included (the DOFs themselves, no interpolation).
    pub fn nodal_values(&self, dofs: &[f64]) -> Vec<(f64, f64)> {
        self.node_dofs
            .iter()
            .map(|[w, p]| (w.map_or(0.0, |g| dofs[g]), p.map_or(0.0, |g| dofs[g])))
            .collect()
    }

    /// Interpolates the displacement field at `x ∈ [0, L]` from the DOF vector `dofs`
    /// (eq. 22).
    pub fn state_at(&self, x: f64, dofs: &[f64]) -> PointState {
        let x = x.clamp(0.0, self.length);
        let (e, xi) = element_at(&self.mesh, &self.layout, x);
        let (nu, h) = (self.mesh[e].rigidity_ratio, self.mesh[e].length);
        let map = element_dofs(&self.node_dofs, e);
        let local: [f64; 4] = std::array::from_fn(|a| map[a].map_or(0.0, |g| dofs[g]));
        let dot = |n: ElementVector| n.iter().zip(local).map(|(a, b)| a * b).sum::<f64>();
        PointState {
            x,
            deflection: dot(element::deflection_shape(xi, nu, h)),
            rotation: dot(element::rotation_shape(xi, nu, h)),
            slope: dot(element::deflection_shape_slope(xi, nu, h)),
            curvature: dot(element::rotation_shape_slope(xi, nu, h)),
        }
    }

    /// Nodal states `(x_i, W_i, φ_i, ...)` at all nodes including the supports.
    pub fn nodal_states(&self, dofs: &[f64]) -> Vec<PointState> {
        self.node_positions()
            .into_iter()
            .map(|x| self.state_at(x, dofs))
            .collect()
    }

    /// The load row of a transverse force at `x` (N → generalised forces): the deflection
    /// shape functions of the element holding `x`.
    pub fn deflection_row_at(&self, x: f64) -> Vec<f64> {
        let x = x.clamp(0.0, self.length);
        let (e, xi) = element_at(&self.mesh, &self.layout, x);
        let xi = xi.clamp(0.0, 1.0);
        let local = element::deflection_shape(xi, self.mesh[e].rigidity_ratio, self.mesh[e].length);
        let mut row = vec![0.0; self.dofs()];
        add_element_row(&mut row, &self.node_dofs, e, &local, 1.0);
        row
    }
}

/// Adds `factor · u uᵀ` (an element-local vector) into `matrix` at the DOFs `map`.
fn add_outer(matrix: &mut Mat<f64>, map: &[Option<usize>; 4], u: &ElementVector, factor: f64) {
    for (a, ga) in map.iter().enumerate() {
        let Some(ga) = *ga else { continue };
        for (b, gb) in map.iter().enumerate() {
            let Some(gb) = *gb else { continue };
            matrix[(ga, gb)] += factor * u[a] * u[b];
        }
    }
}

/// The element of `mesh` (from `layout`) holding `x`, and the local coordinate
/// `ξ = (x − x_e)/h_e` there: within the segment holding `x`, element
/// `⌊(x − x_s)/h_e⌋` (the last one holds the segment's end; `ξ` may exceed 1 by rounding).
fn element_at(mesh: &[MeshElement], layout: &Layout, x: f64) -> (usize, f64) {
    let candidate = mesh.partition_point(|m| m.start <= x).saturating_sub(1);
    let segment = mesh[candidate].segment;
    let first: usize = layout.segments[..segment].iter().map(|s| s.elements).sum();
    let count = layout.segments[segment].elements;
    let (start, h) = (mesh[first].start, mesh[first].length);
    let e = first + (((x - start) / h) as usize).min(count - 1);
    (e, (x - mesh[e].start) / h)
}

/// Global indices of element `e`'s local DOFs `(W₁, φ₁, W₂, φ₂)`; `None` where a support
/// holds them.
fn element_dofs(node_dofs: &[[Option<usize>; 2]], e: usize) -> [Option<usize>; 4] {
    let ([w1, p1], [w2, p2]) = (node_dofs[e], node_dofs[e + 1]);
    [w1, p1, w2, p2]
}

/// A global row from the local row `local` of element `e`.
fn scatter_element_row(
    node_dofs: &[[Option<usize>; 2]],
    e: usize,
    local: &ElementVector,
    dofs: usize,
) -> Vec<f64> {
    let mut row = vec![0.0; dofs];
    add_element_row(&mut row, node_dofs, e, local, 1.0);
    row
}

/// Adds `factor · local` (element `e`'s local row) into the global `row`.
fn add_element_row(
    row: &mut [f64],
    node_dofs: &[[Option<usize>; 2]],
    e: usize,
    local: &ElementVector,
    factor: f64,
) {
    for (a, g) in element_dofs(node_dofs, e).iter().enumerate() {
        if let Some(g) = g {
            row[*g] += factor * local[a];
        }
    }
}

/// The global indices of each node's `(W, φ)` for a mesh of `elements` elements: numbered
/// node by node, `W` before `φ`, skipping what the supports hold. For the paper's
/// cantilever node `i ≥ 1` has `W` at `2(i−1)` and `φ` at `2(i−1)+1`.
fn number_dofs(elements: usize, left: Support, right: Support) -> Vec<[Option<usize>; 2]> {
    let mut next = 0;
    (0..=elements)
        .map(|i| {
            let support = if i == 0 {
                Some(left)
            } else if i == elements {
                Some(right)
            } else {
                None
            };
            let held = [
                support.is_some_and(Support::holds_deflection),
                support.is_some_and(Support::holds_rotation),
            ];
            held.map(|held| {
                (!held).then(|| {
                    next += 1;
                    next - 1
                })
            })
        })
        .collect()
}

/// The actuator channels of `layout`: every actuated segment, contiguous segments of the
/// same laminate and patch name merged.
fn channels(
    layout: &Layout,
    mesh: &[MeshElement],
    node_dofs: &[[Option<usize>; 2]],
    dofs: usize,
) -> Result<Vec<Channel>> {
    let groups = layout.channel_groups()?;
    let nodes_before: Vec<usize> = layout
        .segments
        .iter()
        .scan(0, |count, s| {
            let first = *count;
            *count += s.elements;
            Some(first)
        })
        .collect();
    let held_rotation = |node: usize| {
        (node == 0 && layout.left.holds_rotation())
            || (node == mesh.len() && layout.right.holds_rotation())
    };
    Ok(groups
        .into_iter()
        .map(|(name, members)| {
            let first = members[0];
            let last = members[members.len() - 1];
            let first_element = nodes_before[first];
            let end_element = nodes_before[last] + layout.segments[last].elements;
            let section = &layout.segments[first].section;
            // D_j: the element actuator vectors (eq. 28) summed over the patch.
            let mut actuator = vec![0.0; dofs];
            for e in first_element..end_element {
                let de = element::actuator_vector(mesh[e].rigidity_ratio, mesh[e].length);
                for (a, g) in element_dofs(node_dofs, e).iter().enumerate() {
                    if let Some(g) = g {
                        actuator[*g] += de[a];
                    }
                }
            }
            // φ(x_e) − φ(x_s), exactly ±1 on the nodal DOFs.
            let mut rotation_row = vec![0.0; dofs];
            if let Some(g) = node_dofs[end_element][1] {
                rotation_row[g] += 1.0;
            }
            if let Some(g) = node_dofs[first_element][1] {
                rotation_row[g] -= 1.0;
            }
            // W′(x_e) − W′(x_s) from the patch's own end elements.
            let mut slope_row = vec![0.0; dofs];
            if !held_rotation(end_element) {
                let e = &mesh[end_element - 1];
                let local = element::deflection_shape_slope(1.0, e.rigidity_ratio, e.length);
                add_element_row(&mut slope_row, node_dofs, end_element - 1, &local, 1.0);
            }
            if !held_rotation(first_element) {
                let e = &mesh[first_element];
                let local = element::deflection_shape_slope(0.0, e.rigidity_ratio, e.length);
                add_element_row(&mut slope_row, node_dofs, first_element, &local, -1.0);
            }
            // Eq. 14b: q = b d31 Y z̄ [φ(x_e) − φ(x_s)]. Eq. 14a: the same with φ = −W′.
            let sensing_row: Vec<f64> = match layout.theory {
                Theory::Timoshenko => rotation_row.clone(),
                Theory::EulerBernoulli => slope_row.iter().map(|c| -c).collect(),
            };
            let start = mesh[first_element].start;
            let end = if end_element == mesh.len() {
                layout.length()
            } else {
                mesh[end_element].start
            };
            let patch_length: f64 = members.iter().map(|&i| layout.segments[i].length).sum();
            Channel {
                name,
                start,
                end,
                segments: members,
                actuation_coefficient: section.actuation_coefficient,
                sensor_charge_rows: section
                    .sensors
                    .iter()
                    .map(|s| {
                        sensing_row
                            .iter()
                            .map(|c| s.charge_coefficient * c)
                            .collect()
                    })
                    .collect(),
                sensor_capacitances: section
                    .sensors
                    .iter()
                    .map(|s| s.capacitance_per_length * patch_length)
                    .collect(),
                actuator,
                rotation_row,
                slope_row,
                gain_ratio: 1.0,
            }
        })
        .collect())
}

/// `row · x`.
pub fn dot(row: &[f64], x: &[f64]) -> f64 {
    row.iter().zip(x).map(|(a, b)| a * b).sum()
}
