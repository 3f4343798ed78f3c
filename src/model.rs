//! The finite-element model of the cantilever: uniform mesh, assembly, clamp, tip mass,
//! actuator vector `D` (eq. 28) and output rows.
//!
//! DOF numbering after the clamp at node 0 is removed: node `i = 1..=n` carries
//! `W_i` at index `2(i−1)` and `φ_i` at index `2(i−1)+1`; the free end is node `n`.
//! The equations of motion are (eq. 25 with the misprint fixed, physics notes):
//!
//! ```text
//! M Δ″ + K Δ = D M^a(t),   M^a = J1 V(t)
//! ```

use faer::Mat;
use serde::Serialize;

use crate::element::{self, ElementVector, Theory};
use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::laminate::Section;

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

/// The beam as modelled: theory, length and mesh.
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

/// The assembled cantilever model.
#[derive(Debug, Clone)]
pub struct Model {
    /// Theory of the elements.
    pub theory: Theory,
    /// Section properties used.
    pub section: Section,
    /// Length `L` (m).
    pub length: f64,
    /// Number of elements `n`.
    pub elements: usize,
    /// Element length `h_e = L/n` (m).
    pub element_length: f64,
    /// Rigidity ratio `ν` of the elements (0 for Euler–Bernoulli).
    pub rigidity_ratio: f64,
    /// The tip mass, if any.
    pub tip_mass: Option<TipMass>,
    /// Point masses and grounded springs along the beam.
    pub attachments: Attachments,
    /// Global mass matrix `M` (2n × 2n), including the tip mass.
    pub mass: Mat<f64>,
    /// Global stiffness matrix `K` (2n × 2n).
    pub stiffness: Mat<f64>,
    /// Actuator influence vector `D` (2n), eq. 28: generalised force per unit moment `M^a`.
    pub actuator: Vec<f64>,
    /// Output row of the tip deflection: `W(L) = c·Δ` (m).
    pub tip_deflection_row: Vec<f64>,
    /// Output row of the tip rotation: `φ(L) = c·Δ` (rad).
    pub tip_rotation_row: Vec<f64>,
    /// Output row of the tip slope from the element interpolation: `W′(L) = c·Δ`. For
    /// Euler–Bernoulli it equals `−φ(L)`; for Timoshenko it differs by the last element's
    /// shear strain.
    pub tip_slope_row: Vec<f64>,
    /// One row per sensor layer: its charge `q_k = c·Δ` (C), eq. 14b (Timoshenko) or 14a
    /// (Euler–Bernoulli, via `W′(L)`).
    pub sensor_charge_rows: Vec<Vec<f64>>,
    /// Capacitance `C_s` of each sensor layer (F): `ε33 b L / t_s`.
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
        require_positive("laminate.bending_stiffness", section.bending_stiffness)?;
        require_positive("laminate.shear_stiffness", section.shear_stiffness)?;
        require_positive("laminate.mass_per_length", section.mass_per_length)?;
        if let Some(tip) = &tip_mass {
            tip.validate()?;
        }
        attachments.validate(beam.length)?;
        let n = beam.elements;
        let element_length = beam.length / n as f64;
        let nu = element::rigidity_ratio(beam.theory, section, element_length);
        let me = element::mass_matrix(beam.theory, section, element_length);
        let ke = element::stiffness_matrix(beam.theory, section, element_length);
        let de = element::actuator_vector(nu, element_length);
        let dofs = 2 * n;
        let mut mass = Mat::<f64>::zeros(dofs, dofs);
        let mut stiffness = Mat::<f64>::zeros(dofs, dofs);
        let mut actuator = vec![0.0; dofs];
        for e in 0..n {
            let map = element_dofs(e);
            for (a, ga) in map.iter().enumerate() {
                let Some(ga) = *ga else { continue };
                actuator[ga] += de[a];
                for (b, gb) in map.iter().enumerate() {
                    let Some(gb) = *gb else { continue };
                    mass[(ga, gb)] += me[a][b];
                    stiffness[(ga, gb)] += ke[a][b];
                }
            }
        }
        let (tip_w, tip_phi) = (dofs - 2, dofs - 1);
        if let Some(tip) = &tip_mass {
            let block = tip.mass_block();
            for (a, ga) in [tip_w, tip_phi].into_iter().enumerate() {
                for (b, gb) in [tip_w, tip_phi].into_iter().enumerate() {
                    mass[(ga, gb)] += block[a][b];
                }
            }
        }
        // Attachments through the shape functions of the element that holds them (a node:
        // the nodal DOFs themselves); the contributions stay inside the element's block.
        let at = |x: f64| {
            let (e, xi) = element_at(x, element_length, n);
            let xi = xi.clamp(0.0, 1.0);
            (
                element_dofs(e),
                element::deflection_shape(xi, nu, element_length),
                element::rotation_shape(xi, nu, element_length),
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
        let unit = |index: usize| {
            let mut row = vec![0.0; dofs];
            row[index] = 1.0;
            row
        };
        let tip_deflection_row = unit(tip_w);
        let tip_rotation_row = unit(tip_phi);
        let tip_slope_row = scatter_element_row(
            n - 1,
            &element::deflection_shape_slope(1.0, nu, element_length),
            dofs,
        );
        // Eq. 14b: q = b d31 Y z̄ [φ(L) − φ(0)], φ(0) = 0 at the clamp. Eq. 14a: the same
        // with φ = −W′, W′(L) from the element interpolation (= −φ(L) exactly for ν = 0).
        let sensing_row = match beam.theory {
            Theory::Timoshenko => tip_rotation_row.clone(),
            Theory::EulerBernoulli => tip_slope_row.iter().map(|c| -c).collect(),
        };
        let sensor_charge_rows = section
            .sensors
            .iter()
            .map(|s| {
                sensing_row
                    .iter()
                    .map(|c| s.charge_coefficient * c)
                    .collect()
            })
            .collect();
        let sensor_capacitances = section
            .sensors
            .iter()
            .map(|s| s.capacitance_per_length * beam.length)
            .collect();
        Ok(Model {
            theory: beam.theory,
            section: section.clone(),
            length: beam.length,
            elements: n,
            element_length,
            rigidity_ratio: nu,
            tip_mass,
            attachments: attachments.clone(),
            mass,
            stiffness,
            actuator,
            tip_deflection_row,
            tip_rotation_row,
            tip_slope_row,
            sensor_charge_rows,
            sensor_capacitances,
        })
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

    /// Number of free DOFs, `2n`.
    pub fn dofs(&self) -> usize {
        2 * self.elements
    }

    /// Node positions `x_i = i h_e`, `i = 0..=n` (m).
    pub fn node_positions(&self) -> Vec<f64> {
        (0..=self.elements)
            .map(|i| i as f64 * self.element_length)
            .collect()
    }

    /// The nodal values `(W_i, φ_i)` of the DOF vector `dofs` at every node, the clamp's
    /// zeros included (the DOFs themselves, no interpolation).
    pub fn nodal_values(&self, dofs: &[f64]) -> Vec<(f64, f64)> {
        (0..=self.elements)
            .map(|i| node_dof(i).map_or((0.0, 0.0), |g| (dofs[g], dofs[g + 1])))
            .collect()
    }

    /// Interpolates the displacement field at `x ∈ [0, L]` from the DOF vector `dofs`
    /// (eq. 22).
    pub fn state_at(&self, x: f64, dofs: &[f64]) -> PointState {
        let x = x.clamp(0.0, self.length);
        let (e, xi) = element_at(x, self.element_length, self.elements);
        let (nu, h) = (self.rigidity_ratio, self.element_length);
        let local: [f64; 4] = std::array::from_fn(|a| element_dofs(e)[a].map_or(0.0, |g| dofs[g]));
        let dot = |n: ElementVector| n.iter().zip(local).map(|(a, b)| a * b).sum::<f64>();
        PointState {
            x,
            deflection: dot(element::deflection_shape(xi, nu, h)),
            rotation: dot(element::rotation_shape(xi, nu, h)),
            slope: dot(element::deflection_shape_slope(xi, nu, h)),
            curvature: dot(element::rotation_shape_slope(xi, nu, h)),
        }
    }

    /// Nodal states `(x_i, W_i, φ_i, ...)` at all nodes including the clamp.
    pub fn nodal_states(&self, dofs: &[f64]) -> Vec<PointState> {
        self.node_positions()
            .into_iter()
            .map(|x| self.state_at(x, dofs))
            .collect()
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

/// The element holding `x` of a mesh of `elements` elements of length `element_length`,
/// and the local coordinate `ξ = (x − x_e)/h_e` there (the last element holds `x = L`).
fn element_at(x: f64, element_length: f64, elements: usize) -> (usize, f64) {
    let e = ((x / element_length) as usize).min(elements - 1);
    (e, (x - e as f64 * element_length) / element_length)
}

/// The global index of node `i`'s `W` (its `φ` follows); `None` for the clamped node 0.
fn node_dof(i: usize) -> Option<usize> {
    (i > 0).then(|| 2 * (i - 1))
}

/// Global indices of element `e`'s local DOFs `(W₁, φ₁, W₂, φ₂)`; `None` for the clamped
/// node 0.
fn element_dofs(e: usize) -> [Option<usize>; 4] {
    let (a, b) = (node_dof(e), node_dof(e + 1));
    [a, a.map(|g| g + 1), b, b.map(|g| g + 1)]
}

/// A global row from the local row `local` of element `e`.
fn scatter_element_row(e: usize, local: &ElementVector, dofs: usize) -> Vec<f64> {
    let mut row = vec![0.0; dofs];
    for (a, g) in element_dofs(e).iter().enumerate() {
        if let Some(g) = g {
            row[*g] += local[a];
        }
    }
    row
}

/// `row · x`.
pub fn dot(row: &[f64], x: &[f64]) -> f64 {
    row.iter().zip(x).map(|(a, b)| a * b).sum()
}
