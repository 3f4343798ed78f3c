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
    use smartbeam::analysis::closed_loop::{ClosedLoop, Route};
    let plant = smartbeam::analysis::plant_modes::PlantModes::with_shapes(model).unwrap();
    ClosedLoop::with_route(model, &plant, law, gain, Route::Dense).unwrap()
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
    pub coordinates: smartbeam::analysis::closed_loop::Coordinates,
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

/// The eigenvalues of the physical first-order form of `M Δ″ + C Δ′ + K Δ = 0` from the
/// assembled `M`, `K` and `damping` `C`, by faer's dense eigen-decomposition of the state
/// matrix in `[Δ; Δ′/σ]`, `σ = √‖M⁻¹K‖`, so that both off-diagonal blocks have norm σ (faer
/// does not balance; unscaled, the identity block is lost against `M⁻¹K`). The stiff high
/// modes lose accuracy (≈ ε (σ/|λ|)²): compare the lowest.
pub fn physical_loop_eigenvalues(model: &Model, damping: &faer::Mat<f64>) -> Vec<faer::c64> {
    use faer::linalg::solvers::Solve;
    let n = model.dofs();
    let lu = model.mass.partial_piv_lu();
    let mk = lu.solve(&model.stiffness);
    let mc = lu.solve(damping);
    let sigma = mk.norm_l2().sqrt();
    let a = faer::Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, false) => sigma * f64::from(u8::from(j - n == i)),
        (false, true) => -mk[(i - n, j)] / sigma,
        (false, false) => -mc[(i - n, j - n)],
        _ => 0.0,
    });
    let eigen = faer::linalg::solvers::Eigen::new_from_real(a.as_ref()).unwrap();
    (0..2 * n).map(|k| eigen.S()[k]).collect()
}
