//! Reading the model: DOF counts, node positions, the state at a point of the beam and
//! the rows that sample it, rigid-body modes, a perturbed copy for probes.

use crate::element::{self, ElementVector};
use crate::error::{Error, Quantity, Result};

use super::assembly::{Model, PointState, HALF_BANDWIDTH};
use super::mesh::{add_element_row, element_at, element_dofs};

impl Model {
    /// This model with the response's reference point at `x` (m, `0 < x ≤ L`): its
    /// initial deflection there and its settling measured there (a beam whose tip a
    /// support holds). Errors name [`Quantity::ReferencePosition`].
    pub fn with_reference(mut self, x: f64) -> Result<Model> {
        if !(x.is_finite() && x > 0.0 && x <= self.length * (1.0 + 4.0 * f64::EPSILON)) {
            return Err(Error::invalid(
                Quantity::ReferencePosition,
                format!("must lie on the beam, 0 < x ≤ L (got {x:e} m)"),
            ));
        }
        self.reference_deflection_row = self.deflection_row_at(x);
        self.reference_position = x.min(self.length);
        if self.reference_deflection_row.iter().all(|c| *c == 0.0) {
            return Err(Error::invalid(
                Quantity::ReferencePosition,
                "is a point whose deflection a support holds at zero; choose another point",
            ));
        }
        Ok(self)
    }

    /// The channels, numbered from 1 along the beam, for messages: `1 (root), 2 (outer)`
    /// (`none` without a channel).
    pub(crate) fn channel_names(&self) -> String {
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
    pub(crate) fn nodal_states(&self, dofs: &[f64]) -> Vec<PointState> {
        self.node_positions()
            .into_iter()
            .map(|x| self.state_at(x, dofs))
            .collect()
    }

    /// The load row of a transverse force at `x` (N → generalised forces): the deflection
    /// shape functions of the element holding `x`.
    pub(crate) fn deflection_row_at(&self, x: f64) -> Vec<f64> {
        let x = x.clamp(0.0, self.length);
        let (e, xi) = element_at(&self.mesh, &self.layout, x);
        let xi = xi.clamp(0.0, 1.0);
        let local = element::deflection_shape(xi, self.mesh[e].rigidity_ratio, self.mesh[e].length);
        let mut row = vec![0.0; self.dofs()];
        add_element_row(&mut row, &self.node_dofs, e, &local, 1.0);
        row
    }
}
