//! Shared builders for the reference-problem tests.
#![allow(dead_code)]

use smartbeam::element::Theory;
use smartbeam::laminate::{Laminate, Layer, Role, Section, DEFAULT_SHEAR_CORRECTION};
use smartbeam::material::builtin_material;
use smartbeam::model::{Beam, Model, TipMass};

/// The paper's stack: PVF2 0.11 / PZT 0.5 / Al 2.5 / PZT 0.5 / PVF2 0.11 mm, b = 2h.
pub fn paper_laminate() -> Laminate {
    let layer = |name: &str, t: f64, role: Role| Layer {
        material: builtin_material(name).unwrap(),
        thickness: t,
        role,
    };
    let layers = vec![
        layer("PVF2", 0.11e-3, Role::Sensor),
        layer("PZT", 0.5e-3, Role::Actuator),
        layer("Al", 2.5e-3, Role::Host),
        layer("PZT", 0.5e-3, Role::Actuator),
        layer("PVF2", 0.11e-3, Role::Sensor),
    ];
    Laminate::new(layers, 2.0 * 3.72e-3).unwrap()
}

/// Section of the paper's stack with k = 5/6.
pub fn paper_section() -> Section {
    paper_laminate().section(DEFAULT_SHEAR_CORRECTION).unwrap()
}

/// The paper's beam at aspect ratio `aspect_ratio` with `elements` elements.
pub fn paper_model(
    theory: Theory,
    aspect_ratio: f64,
    elements: usize,
    tip: Option<TipMass>,
) -> Model {
    let section = paper_section();
    let beam = Beam {
        theory,
        length: aspect_ratio * section.thickness,
        elements,
    };
    Model::new(&section, &beam, tip).unwrap()
}

/// The paper's aluminium tip sphere, c = h/4.
pub fn paper_tip_mass() -> TipMass {
    TipMass::sphere(2840.0, 3.72e-3 / 4.0)
}

/// Least-squares slope of log(y) against log(x).
pub fn log_log_slope(x: &[f64], y: &[f64]) -> f64 {
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// Relative difference |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Runs the `smartbeam` binary from the repository root.
pub fn run_smartbeam(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_smartbeam"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run smartbeam")
}

/// A fresh, empty scratch directory unique to this test process.
pub fn scratch_dir(prefix: &str, name: &str) -> std::path::PathBuf {
    let dir =
        std::env::temp_dir().join(format!("smartbeam-{prefix}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The closed loop on the dense route (all mode shapes, dense eigen-decomposition): the
/// check of the structured route.
pub fn dense_loop(
    model: &Model,
    law: smartbeam::control::ControlLaw,
    gain: f64,
) -> smartbeam::analysis::closed_loop::ClosedLoop {
    use smartbeam::analysis::closed_loop::ClosedLoop;
    use smartbeam::analysis::options::Route;
    let plant = smartbeam::analysis::plant_modes::PlantModes::with_shapes(model).unwrap();
    ClosedLoop::with_route(&plant, law, gain, Route::Dense).unwrap()
}

/// xorshift64*: deterministic test data.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [0, 1).
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn between(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// 5-point Gauss–Legendre nodes and weights on [−1, 1].
pub const GAUSS_LEGENDRE_5: [(f64, f64); 5] = [
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.0, 0.568_888_888_888_888_9),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// `∫ f` over `[t0, t1]` by 5-point Gauss–Legendre on `panels` equal panels, for each of
/// the `m` components `f` returns.
pub fn integrate_panels(
    t0: f64,
    t1: f64,
    panels: usize,
    m: usize,
    f: impl Fn(f64) -> Vec<f64>,
) -> Vec<f64> {
    let width = (t1 - t0) / panels as f64;
    let mut sum = vec![0.0; m];
    for p in 0..panels {
        let centre = t0 + (p as f64 + 0.5) * width;
        for (x, weight) in GAUSS_LEGENDRE_5 {
            for (s, v) in sum.iter_mut().zip(f(centre + 0.5 * width * x)) {
                *s += weight * v * 0.5 * width;
            }
        }
    }
    sum
}

/// The exact closed-loop response of `closed` on `plant` (dense, with shapes) from the
/// paper's initial state `W(x_r, 0) = ratio · L`, evaluated in physical coordinates.
pub struct PhysicalResponse<'a> {
    pub model: &'a smartbeam::model::Model,
    pub plant: &'a smartbeam::analysis::plant_modes::PlantModes,
    pub closed: &'a smartbeam::analysis::closed_loop::ClosedLoop,
    pub coordinates: smartbeam::analysis::closed_loop::ModalCoordinates,
}

impl<'a> PhysicalResponse<'a> {
    pub fn new(
        model: &'a smartbeam::model::Model,
        plant: &'a smartbeam::analysis::plant_modes::PlantModes,
        closed: &'a smartbeam::analysis::closed_loop::ClosedLoop,
        ratio: f64,
    ) -> Self {
        let (d0, v0) = smartbeam::analysis::response::initial_state(model, ratio).unwrap();
        let z0 = plant.modal_state(model, &d0, &v0).unwrap();
        let (coordinates, _) = closed.initial_coordinates(&z0);
        PhysicalResponse {
            model,
            plant,
            closed,
            coordinates,
        }
    }

    /// `(Δ, Δ′)` at `t`.
    pub fn state(&self, t: f64) -> (Vec<f64>, Vec<f64>) {
        let z = self.closed.state_at(&self.coordinates, t);
        self.plant.physical_state(&z).unwrap()
    }

    /// The mechanical energy `F = ½ Δ′ᵀMΔ′ + ½ ΔᵀKΔ` at `t` from the assembled matrices.
    pub fn energy(&self, t: f64) -> f64 {
        let (d, v) = self.state(t);
        smartbeam::analysis::response::mechanical_energy(self.model, &d, &v)
    }
}

/// The closed loop of several channels in physical coordinates, assembled from the model's
/// own matrices and rows (independent of the code's modal loop): `M Δ″ + K Δ = Σ_j D_j
/// J1_j V_j`, the commanded `V_j = −G_j J1_j (r_j·Δ′)` applied directly or through a
/// low-pass of `order` at `cutoff` (rad/s) per channel (`τV′ + V = V_cmd`, or
/// `V″ + √2 ω_c V′ + ω_c² V = ω_c² V_cmd`).
///
/// The state is `[Δ; Δ′/σ; κ_j V_j (, κ_j V_j′/ω_c)]` with `σ = √‖M⁻¹K‖` and `κ_j` balancing
/// each channel's coupling (faer does not balance; a diagonal similarity keeps the
/// eigenvalues). [`PhysicalLoop::state`] maps `(Δ, Δ′, V, V′)` to it.
pub struct PhysicalLoop {
    pub a: faer::Mat<f64>,
    pub dofs: usize,
    pub sigma: f64,
    pub order: usize,
    pub kappa: Vec<f64>,
    pub cutoff: f64,
}

impl PhysicalLoop {
    pub fn new(
        model: &Model,
        law: smartbeam::control::ControlLaw,
        gains: &[f64],
        filter: Option<(usize, f64)>,
    ) -> Self {
        use faer::linalg::solvers::Solve;
        use faer::Mat;
        let n = model.dofs();
        let m = model.channels.len();
        assert_eq!(gains.len(), m);
        let lu = model.mass.partial_piv_lu();
        let mk = lu.solve(&model.stiffness);
        let sigma = mk.norm_l2().sqrt();
        let rows: Vec<Vec<f64>> = model
            .channels
            .iter()
            .map(|c| law.channel_feedback_row(c).unwrap())
            .collect();
        // M⁻¹ D_j J1_j: the acceleration per volt of channel j.
        let per_volt: Vec<Vec<f64>> = model
            .channels
            .iter()
            .map(|c| {
                let rhs = Mat::<f64>::from_fn(n, 1, |i, _| c.actuator[i] * c.actuation_coefficient);
                let x = lu.solve(&rhs);
                (0..n).map(|i| x[(i, 0)]).collect()
            })
            .collect();
        let (order, cutoff) = filter.unwrap_or((0, 0.0));
        let size = 2 * n + m * order;
        let mut a = Mat::<f64>::zeros(size, size);
        for i in 0..n {
            a[(i, n + i)] = sigma;
            for j in 0..n {
                a[(n + i, j)] = -mk[(i, j)] / sigma;
            }
        }
        let norm = |x: &[f64]| x.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut kappa = vec![1.0; m];
        for c in 0..m {
            let command: Vec<f64> = rows[c]
                .iter()
                .map(|r| -gains[c] * model.channels[c].actuation_coefficient * r)
                .collect();
            if order == 0 {
                // v′ ∋ M⁻¹D_c J1_c V_cmd,c with V_cmd from v = σ · state.
                for i in 0..n {
                    for j in 0..n {
                        a[(n + i, n + j)] += per_volt[c][i] * command[j];
                    }
                }
                continue;
            }
            let first = 2 * n + c * order;
            let into = norm(&per_volt[c]) / sigma;
            let from = cutoff * norm(&command) * sigma;
            kappa[c] = if into > 0.0 && from > 0.0 {
                (into / from).sqrt()
            } else {
                1.0
            };
            let k = kappa[c];
            for i in 0..n {
                a[(n + i, first)] = per_volt[c][i] / (sigma * k);
            }
            let last = first + order - 1;
            for j in 0..n {
                a[(last, n + j)] = k * cutoff * command[j] * sigma;
            }
            if order == 1 {
                a[(first, first)] = -cutoff;
            } else {
                // x₁ = κV, x₂ = κV′/ω_c: x₁′ = ω_c x₂, x₂′ = ω_c(κV_cmd − x₁) − √2 ω_c x₂.
                a[(first, first + 1)] = cutoff;
                a[(first + 1, first)] = -cutoff;
                a[(first + 1, first + 1)] = -std::f64::consts::SQRT_2 * cutoff;
            }
        }
        PhysicalLoop {
            a,
            dofs: n,
            sigma,
            order,
            kappa,
            cutoff,
        }
    }

    /// The eigenvalues (faer's dense decomposition).
    pub fn eigenvalues(&self) -> Vec<faer::c64> {
        let eigen = faer::linalg::solvers::Eigen::new_from_real(self.a.as_ref()).unwrap();
        (0..self.a.nrows()).map(|k| eigen.S()[k]).collect()
    }

    /// The state of `(Δ, Δ′)` with every filter at rest.
    pub fn state(&self, displacement: &[f64], velocity: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; self.a.nrows()];
        x[..self.dofs].copy_from_slice(displacement);
        for (x, v) in x[self.dofs..2 * self.dofs].iter_mut().zip(velocity) {
            *x = v / self.sigma;
        }
        x
    }

    /// The applied voltage of channel `j` in the state `x`.
    pub fn voltage(&self, x: &[f64], j: usize) -> f64 {
        x[2 * self.dofs + j * self.order] / self.kappa[j]
    }
}

/// The damping matrix `C = Σ_j G_j J1_j² D_j r_jᵀ` of decentralised rate feedback on
/// `model`'s channels under `law`, channel `j` at `gains[j]`, assembled from the model's
/// own rows (`D_j`, [`smartbeam::control::ControlLaw::channel_feedback_row`]).
pub fn channels_damping(
    model: &Model,
    law: smartbeam::control::ControlLaw,
    gains: &[f64],
) -> faer::Mat<f64> {
    let n = model.dofs();
    let mut c = faer::Mat::<f64>::zeros(n, n);
    for (ch, g_j) in model.channels.iter().zip(gains) {
        let r = law.channel_feedback_row(ch).unwrap();
        let g = g_j * ch.actuation_coefficient * ch.actuation_coefficient;
        for i in 0..n {
            for j in 0..n {
                c[(i, j)] += g * ch.actuator[i] * r[j];
            }
        }
    }
    c
}

/// The case file `cases/NAME` of the repository with `--set`-style overrides `sets`.
pub fn case_file_with(name: &str, sets: &[&str]) -> smartbeam::Case {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("cases")
            .join(name),
    )
    .unwrap();
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    smartbeam::Case::from_toml(&text, name)
        .unwrap()
        .with_set("test", &sets)
        .unwrap()
}

/// `cases/two-channel.toml` with overrides `sets`.
pub fn two_channel(sets: &[&str]) -> smartbeam::Case {
    case_file_with("two-channel.toml", sets)
}

/// How far eigenvalues are from a reference set: each of `ours` matched to the nearest of
/// `reference`; returns `(worst |λ − λ_ref|/|λ|, worst |Re λ − Re λ_ref| / max(|Re λ|,
/// re_floor·|λ|), how many were compared)`.
pub fn eigenvalue_match<'a>(
    ours: impl IntoIterator<Item = &'a faer::c64>,
    reference: &[faer::c64],
    re_floor: f64,
) -> (f64, f64, usize) {
    let (mut worst, mut worst_re, mut compared) = (0.0f64, 0.0f64, 0);
    for x in ours {
        let nearest = reference
            .iter()
            .min_by(|a, b| (x - *a).norm().total_cmp(&(x - *b).norm()))
            .expect("a reference eigenvalue");
        worst = worst.max((x - nearest).norm() / x.norm());
        worst_re = worst_re.max((x.re - nearest.re).abs() / x.re.abs().max(re_floor * x.norm()));
        compared += 1;
    }
    (worst, worst_re, compared)
}
