//! Adversarial tests of `smartbeam::analysis::regularised` (the general-pole secular
//! equation of the damped, filtered rank-one loop) against faer's dense eigenvalues of
//! `closed_loop::regularised_state_matrix`.
//!
//! Every eigenvalue of the dense matrix must be matched to a distinct computed root within
//! its `error_bound` plus the dense solver's own error (faer has no balancing: of order
//! `ε ‖A‖ κ`, `κ` the eigenvalue's condition number from the explicit eigenvectors).

use std::time::Instant;

use faer::c64;
use smartbeam::analysis::closed_loop::regularised_state_matrix;
use smartbeam::analysis::regularised::{solve, Filter, LoopData, RegularisedLoop};
use smartbeam::dynamics::Amplifier;

// ---------------------------------------------------------------------------------------
// Deterministic PRNG (splitmix64).

struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    fn log_uniform(&mut self, a: f64, b: f64) -> f64 {
        (a.ln() + (b.ln() - a.ln()) * self.uniform()).exp()
    }
    fn normal(&mut self) -> f64 {
        let u = self.uniform().max(1e-300);
        let v = self.uniform();
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len())]
    }
}

// ---------------------------------------------------------------------------------------
// A case and its check.

#[derive(Clone, Debug)]
struct Case {
    omegas: Vec<f64>,
    zetas: Vec<f64>,
    b: Vec<f64>,
    s: Vec<f64>,
    g: f64,
    /// `(ω_c rad/s, order)`.
    filter: Option<(f64, u8)>,
}

impl Case {
    /// Sorts the modes by frequency (the API wants ascending `omegas`).
    fn sorted(mut self) -> Self {
        let mut idx: Vec<usize> = (0..self.omegas.len()).collect();
        idx.sort_by(|&i, &j| self.omegas[i].total_cmp(&self.omegas[j]));
        let p = |v: &Vec<f64>| idx.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        self.zetas = p(&self.zetas);
        self.b = p(&self.b);
        self.s = p(&self.s);
        self.omegas = p(&self.omegas);
        self
    }

    fn data(&self) -> Result<LoopData, String> {
        let filter = self.filter.map(|(wc, order)| {
            Filter::new(&Amplifier {
                bandwidth: wc / (2.0 * std::f64::consts::PI),
                order,
            })
        });
        LoopData::new(
            self.omegas.clone(),
            self.zetas.clone(),
            self.b.clone(),
            self.s.clone(),
            self.g,
            filter,
        )
    }
}

#[derive(Debug, Default)]
struct Outcome {
    problems: Vec<String>,
    /// Worst `distance / (error_bound + dense tolerance)` over matched eigenvalues.
    worst_accuracy: f64,
    /// Worst `radius / |λ|` over roots with `κ < 1e3`.
    worst_radius: f64,
    /// Worst `distance / |λ|` against the dense eigenvalue, for roots with `κ < 1e3`.
    worst_distance: f64,
    clustered: usize,
    seconds: f64,
}

/// The dense solver's error model: `C ε ‖A‖_F κ`, plus `1e-9 |λ|` slack.
const DENSE_FACTOR: f64 = 64.0;

fn check(case: &Case) -> Outcome {
    let mut out = Outcome::default();
    let data = match case.data() {
        Ok(d) => d,
        Err(e) => {
            out.problems.push(format!("LoopData::new refused: {e}"));
            return out;
        }
    };
    let m = data.state_size();
    let a = regularised_state_matrix(&data);
    let start = Instant::now();
    let solved = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        solve(data.clone(), true, None)
    }));
    out.seconds = start.elapsed().as_secs_f64();
    if out.seconds > 10.0 {
        out.problems.push(format!(
            "solve took {:.1} s (N = {})",
            out.seconds,
            case.omegas.len()
        ));
    }
    let solved: RegularisedLoop = match solved {
        Err(_) => {
            out.problems.push("solve panicked".into());
            return out;
        }
        Ok(Err(e)) => {
            out.problems.push(format!("solve returned Err: {e}"));
            return out;
        }
        Ok(Ok(s)) => s,
    };
    out.clustered = solved.clustered;
    if solved.roots.len() != m || solved.radii.len() != m {
        out.problems.push(format!(
            "{} roots / {} radii, expected {m}",
            solved.roots.len(),
            solved.radii.len()
        ));
        return out;
    }
    let lambdas: Vec<c64> = (0..m).map(|k| solved.eigenvalue(k)).collect();
    let bounds: Vec<f64> = (0..m).map(|k| solved.error_bound(k)).collect();
    let kappas: Vec<f64> = (0..m)
        .map(|k| {
            let kappa = solved.coordinate(k, &[]).1;
            if kappa.is_finite() {
                kappa.max(1.0)
            } else {
                f64::INFINITY
            }
        })
        .collect();
    for k in 0..m {
        if !(lambdas[k].re.is_finite() && lambdas[k].im.is_finite()) || !(bounds[k] >= 0.0) {
            out.problems.push(format!(
                "root {k}: non-finite {:?} ± {:e}",
                lambdas[k], bounds[k]
            ));
            return out;
        }
    }
    // Conjugate symmetry: each non-real root has a distinct partner equal to its conjugate.
    let mut partner_used = vec![false; m];
    for k in 0..m {
        if lambdas[k].im == 0.0 || partner_used[k] {
            continue;
        }
        let tol = 1e-14 * lambdas[k].norm();
        let partner = (0..m).find(|&j| {
            j != k && !partner_used[j] && (lambdas[j] - lambdas[k].conj()).norm() <= tol
        });
        match partner {
            Some(j) => {
                partner_used[j] = true;
                partner_used[k] = true;
            }
            None => out
                .problems
                .push(format!("root {k} = {:?} has no conjugate", lambdas[k])),
        }
    }
    // Dense reference.
    let norm_a = a.norm_l2();
    let eigen = match faer::linalg::solvers::Eigen::new_from_real(a.as_ref()) {
        Ok(e) => e,
        Err(e) => {
            out.problems
                .push(format!("(reference) dense eigen failed: {e:?}"));
            return out;
        }
    };
    let dense: Vec<c64> = (0..m).map(|k| eigen.S()[k]).collect();
    let mut pairs: Vec<(f64, usize, usize)> = Vec::with_capacity(m * m);
    for (i, d) in dense.iter().enumerate() {
        for (k, l) in lambdas.iter().enumerate() {
            pairs.push(((d - l).norm(), i, k));
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut dense_of = vec![usize::MAX; m];
    let mut comp_used = vec![false; m];
    for (_, i, k) in pairs {
        if dense_of[i] == usize::MAX && !comp_used[k] {
            dense_of[i] = k;
            comp_used[k] = true;
        }
    }
    let mut reported = 0;
    for i in 0..m {
        let k = dense_of[i];
        let dist = (dense[i] - lambdas[k]).norm();
        let tol = 1e-9 * lambdas[k].norm() + DENSE_FACTOR * f64::EPSILON * norm_a * kappas[k];
        let ratio = dist / (bounds[k] + tol);
        out.worst_accuracy = out.worst_accuracy.max(ratio);
        if kappas[k] < 1e3 && lambdas[k].norm() > 0.0 {
            out.worst_distance = out.worst_distance.max(dist / lambdas[k].norm());
        }
        if !(ratio <= 1.0) && reported < 6 {
            reported += 1;
            out.problems.push(format!(
                "dense {:?} vs root {k} = {:?} (pole {}): |Δ| = {dist:.3e} > bound {:.3e} + \
                 dense tol {tol:.3e} (κ = {:.2e})",
                dense[i], lambdas[k], solved.roots[k].pole, bounds[k], kappas[k]
            ));
        }
    }
    // Radius sanity on well-conditioned roots.
    let mut loose = 0;
    for k in 0..m {
        let size = lambdas[k].norm();
        if kappas[k] < 1e3 && size > 0.0 {
            let rel = solved.radii[k] / size;
            out.worst_radius = out.worst_radius.max(rel);
            if rel > 1e-6 && loose < 4 {
                loose += 1;
                out.problems.push(format!(
                    "root {k} = {:?}: radius {:.3e} = {rel:.2e}|λ| with κ = {:.2e}",
                    lambdas[k], solved.radii[k], kappas[k]
                ));
            }
        }
    }
    out
}

// ---------------------------------------------------------------------------------------
// Case generators.

const DAMPINGS: [f64; 8] = [0.0, 1e-4, 0.01, 0.3, 0.999, 1.001, 5.0, 2.0];

#[derive(Clone, Copy, Debug)]
enum Spread {
    LogUniform,
    Clustered,
    NearlyRepeated,
}

#[derive(Clone, Copy, Debug)]
enum Damp {
    Fixed(f64),
    Mixed,
    Rayleigh,
}

#[derive(Clone, Copy, Debug)]
enum FilterAt {
    None,
    Below(u8),
    Among(u8),
    Above(u8),
}

#[derive(Clone, Copy, Debug)]
struct Recipe {
    n: usize,
    spread: Spread,
    damp: Damp,
    collocated: bool,
    decoupled_fraction: f64,
    /// `βₖ ~ gamma ω_ref`.
    gamma: f64,
    filter: FilterAt,
}

fn frequencies(rng: &mut Rng, n: usize, spread: Spread) -> Vec<f64> {
    match spread {
        Spread::LogUniform => (0..n).map(|_| rng.log_uniform(1e2, 1e9)).collect(),
        Spread::Clustered => {
            let mut w = rng.log_uniform(1e2, 1e8);
            let mut out = Vec::with_capacity(n);
            for _ in 0..n {
                out.push(w);
                let gap = if rng.uniform() < 0.1 {
                    rng.log_uniform(1e-1, 1.0)
                } else {
                    rng.log_uniform(1e-6, 1e-3)
                };
                w *= 1.0 + gap;
            }
            out
        }
        Spread::NearlyRepeated => {
            let mut out = Vec::with_capacity(n);
            while out.len() < n {
                let w = rng.log_uniform(1e2, 1e9);
                out.push(w);
                if out.len() < n {
                    let gap = rng.pick(&[1e-15, 1e-13, 1e-11, 1e-9, 1e-7]);
                    out.push(w * (1.0 + gap));
                }
            }
            out
        }
    }
}

fn build(rng: &mut Rng, r: &Recipe) -> Case {
    let omegas = frequencies(rng, r.n, r.spread);
    let zetas: Vec<f64> = match r.damp {
        Damp::Fixed(z) => vec![z; r.n],
        Damp::Mixed => (0..r.n).map(|_| rng.pick(&DAMPINGS)).collect(),
        Damp::Rayleigh => {
            // ζ = a/(2ω) + bω/2 with ζ = 1 at two frequencies inside the range.
            let lo = omegas.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = omegas.iter().copied().fold(0.0, f64::max);
            let w1 = lo * (hi / lo).powf(rng.range(-0.1, 0.4));
            let w2 = lo * (hi / lo).powf(rng.range(0.6, 1.1));
            // Solve a/(2w) + b w/2 = 1 at w1 and w2.
            let bb = 2.0 / (w1 + w2);
            let aa = bb * w1 * w2;
            let zeta_min = aa.sqrt() * bb.sqrt();
            let scale = rng.pick(&[1.0, 0.2, 0.01 / zeta_min.max(1e-300)]);
            omegas
                .iter()
                .map(|w| scale * (aa / (2.0 * w) + bb * w / 2.0))
                .map(|z| {
                    if (z - 1.0).abs() <= 2e-9 {
                        1.0 + 3e-9
                    } else {
                        z
                    }
                })
                .collect()
        }
    };
    let mut b: Vec<f64> = (0..r.n)
        .map(|_| rng.normal() * rng.log_uniform(0.1, 10.0))
        .collect();
    let mut s: Vec<f64> = if r.collocated {
        b.clone()
    } else {
        (0..r.n)
            .map(|_| rng.normal() * rng.log_uniform(0.1, 10.0))
            .collect()
    };
    for k in 0..r.n {
        if rng.uniform() < r.decoupled_fraction {
            b[k] = 0.0;
            s[k] = 0.0;
        }
    }
    let coupled: Vec<usize> = (0..r.n).filter(|&k| b[k] != 0.0).collect();
    let mean_bs = if coupled.is_empty() {
        1.0
    } else {
        coupled.iter().map(|&k| (b[k] * s[k]).abs()).sum::<f64>() / coupled.len() as f64
    };
    let lo = omegas.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = omegas.iter().copied().fold(0.0, f64::max);
    let w_ref = match rng.below(3) {
        0 => lo,
        1 => hi,
        _ => (lo * hi).sqrt(),
    };
    let g = r.gamma * w_ref / mean_bs;
    let filter = match r.filter {
        FilterAt::None => None,
        FilterAt::Below(o) => Some((lo * rng.log_uniform(1e-3, 0.5), o)),
        FilterAt::Among(o) => Some((rng.log_uniform(lo, hi), o)),
        FilterAt::Above(o) => Some((hi * rng.log_uniform(2.0, 1e3), o)),
    };
    Case {
        omegas,
        zetas,
        b,
        s,
        g,
        filter,
    }
    .sorted()
}

fn random_recipe(rng: &mut Rng, max_n: usize) -> Recipe {
    let n = if rng.uniform() < 0.5 {
        1 + rng.below(6)
    } else {
        1 + rng.below(max_n)
    };
    let spread = match rng.below(3) {
        0 => Spread::LogUniform,
        1 => Spread::Clustered,
        _ => Spread::NearlyRepeated,
    };
    let damp = match rng.below(3) {
        0 => Damp::Fixed(rng.pick(&DAMPINGS)),
        1 => Damp::Mixed,
        _ => Damp::Rayleigh,
    };
    let order = 1 + rng.below(2) as u8;
    let filter = match rng.below(4) {
        0 => FilterAt::None,
        1 => FilterAt::Below(order),
        2 => FilterAt::Among(order),
        _ => FilterAt::Above(order),
    };
    Recipe {
        n,
        spread,
        damp,
        collocated: rng.uniform() < 0.5,
        decoupled_fraction: rng.pick(&[0.0, 0.0, 0.2, 0.7]),
        gamma: rng.pick(&[0.0, 1e-12, 1e-8, 1e-4, 1e-2, 0.3, 1.0, 3.0, 30.0, 1e3, 1e6]),
        filter,
    }
}

/// Runs `count` random cases, returning the failures and the worst ratios of the passes.
fn sweep(seed: u64, count: usize, max_n: usize) -> (Vec<(Recipe, Case, Outcome)>, Stats) {
    let mut rng = Rng(seed);
    let mut failures = Vec::new();
    let mut stats = Stats::default();
    for _ in 0..count {
        let recipe = random_recipe(&mut rng, max_n);
        let case = build(&mut rng, &recipe);
        let outcome = check(&case);
        if outcome.problems.is_empty() {
            stats.add(&outcome);
        } else {
            failures.push((recipe, case, outcome));
        }
    }
    (failures, stats)
}

#[derive(Debug, Default)]
struct Stats {
    cases: usize,
    worst_accuracy: f64,
    worst_radius: f64,
    worst_distance: f64,
    clustered_cases: usize,
    slowest: f64,
}

impl Stats {
    fn add(&mut self, o: &Outcome) {
        self.cases += 1;
        self.worst_accuracy = self.worst_accuracy.max(o.worst_accuracy);
        self.worst_radius = self.worst_radius.max(o.worst_radius);
        self.worst_distance = self.worst_distance.max(o.worst_distance);
        self.clustered_cases += (o.clustered > 0) as usize;
        self.slowest = self.slowest.max(o.seconds);
    }
}

fn report(failures: &[(Recipe, Case, Outcome)], stats: &Stats) {
    eprintln!("passing cases: {stats:?}");
    for (recipe, case, outcome) in failures {
        eprintln!("FAIL {recipe:?}");
        if case.omegas.len() <= 6 {
            eprintln!("  {case:?}");
        } else {
            eprintln!("  g = {:e}, filter = {:?}", case.g, case.filter);
        }
        for p in &outcome.problems {
            eprintln!("  - {p}");
        }
    }
}

#[test]
#[ignore]
fn explore() {
    let seed: u64 = std::env::var("SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let count: usize = std::env::var("COUNT")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300);
    let max_n: usize = std::env::var("MAXN")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(40);
    let (failures, stats) = sweep(seed, count, max_n);
    report(&failures, &stats);
    eprintln!("{} failures of {count}", failures.len());
}

#[test]
#[ignore]
fn explore_repeated() {
    let mut rng = Rng(7);
    for &gap in &[
        0.0, 1e-15, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6,
    ] {
        let mut fails = Vec::new();
        let mut total = 0;
        for &zeta in &[0.0, 1e-4, 0.01, 0.3, 0.999, 1.001, 5.0] {
            for &collocated in &[true, false] {
                for &gamma in &[1e-12, 1e-4, 0.3, 30.0] {
                    for filter in [None, Some((0.1, 1u8)), Some((3.0, 2u8))] {
                        total += 1;
                        let w = 1e4;
                        let b = vec![rng.range(0.5, 2.0), rng.range(0.5, 2.0)];
                        let s = if collocated {
                            b.clone()
                        } else {
                            vec![rng.range(-2.0, 2.0), rng.range(0.5, 2.0)]
                        };
                        let case = Case {
                            omegas: vec![w, w * (1.0 + gap)],
                            zetas: vec![zeta, zeta],
                            b: b.clone(),
                            s: s.clone(),
                            g: gamma * w / (b[0] * s[0]).abs().max(1e-3),
                            filter: filter.map(|(f, o)| (f * w, o)),
                        };
                        let o = check(&case);
                        if !o.problems.is_empty() {
                            if gap != 0.0 {
                                eprintln!("{case:?}");
                            }
                            fails.push(format!(
                                "ζ={zeta} coll={collocated} γ={gamma} filt={filter:?}: {}",
                                o.problems[0]
                            ));
                        }
                    }
                }
            }
        }
        eprintln!("gap {gap:e}: {} / {total} fail", fails.len());
        for f in fails.iter().take(4) {
            eprintln!("   {f}");
        }
    }
}

fn debug_case(case: &Case) {
    let data = case.data().unwrap();
    let a = regularised_state_matrix(&data);
    let eigen = faer::linalg::solvers::Eigen::new_from_real(a.as_ref()).unwrap();
    let mut dense: Vec<c64> = (0..data.state_size()).map(|k| eigen.S()[k]).collect();
    dense.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    eprintln!("dense: {dense:?}");
    for certified in [false, true] {
        match solve(data.clone(), certified, None) {
            Ok(s) => {
                for k in 0..s.roots.len() {
                    eprintln!(
                        "  cert={certified} root {k}: {:?} pole {} r {:e} κ {:e}",
                        s.eigenvalue(k),
                        s.roots[k].pole,
                        s.radii[k],
                        s.coordinate(k, &[]).1
                    );
                }
            }
            Err(e) => eprintln!("  cert={certified} Err {e}"),
        }
    }
}

#[test]
#[ignore]
fn debug_b() {
    debug_case(&Case {
        omegas: vec![10000.0, 10000.00000001],
        zetas: vec![1.001, 1.001],
        b: vec![1.8958570150790965, 1.3156170544344366],
        s: vec![-1.7206886056519006, 1.9209210161404942],
        g: 3.0654351805136094e-9,
        filter: Some((1000.0, 1)),
    });
    debug_case(&Case {
        omegas: vec![10000.0, 10000.000000000011],
        zetas: vec![0.3, 0.3],
        b: vec![1.9731641599365082, 1.9815691139909155],
        s: vec![0.010740775392496626, 1.1217801740959417],
        g: 4.7184694409649067e-7,
        filter: Some((1000.0, 1)),
    });
}

/// The first word-class of a problem (for "still fails the same way").
fn kind(o: &Outcome) -> Option<String> {
    o.problems.first().map(|p| p.chars().take(28).collect())
}

/// Greedy delta-debugging: drops modes while the case fails the same way.
fn minimise(case: &Case) -> Case {
    let target = kind(&check(case));
    let mut best = case.clone();
    loop {
        let mut improved = false;
        for k in 0..best.omegas.len() {
            if best.omegas.len() == 1 {
                break;
            }
            let mut c = best.clone();
            c.omegas.remove(k);
            c.zetas.remove(k);
            c.b.remove(k);
            c.s.remove(k);
            if kind(&check(&c)) == target {
                best = c;
                improved = true;
                break;
            }
        }
        if !improved {
            break;
        }
    }
    if best.filter.is_some() {
        let mut c = best.clone();
        c.filter = None;
        if kind(&check(&c)) == target {
            best = c;
        }
    }
    best
}

#[test]
#[ignore]
fn explore_minimise() {
    let seed: u64 = std::env::var("SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2);
    let count: usize = std::env::var("COUNT")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(300);
    let max_n: usize = std::env::var("MAXN")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(40);
    let (failures, _) = sweep(seed, count, max_n);
    for (_, case, o) in failures.iter() {
        if o.problems[0].contains("radius") {
            continue;
        }
        let m = minimise(case);
        let mo = check(&m);
        eprintln!(
            "MIN {:?}\n   {}",
            m,
            mo.problems.first().cloned().unwrap_or_default()
        );
    }
}

#[test]
#[ignore]
fn debug_c() {
    let base = Case {
        omegas: vec![361797082.31054, 361797082.31415796],
        zetas: vec![0.0001, 0.0001],
        b: vec![-0.14678314890723193, -0.942624057515135],
        s: vec![-0.16540063957980772, 0.4858648527077496],
        g: 1.5049318812194639,
        filter: Some((40.40939654601623, 1)),
    };
    debug_case(&base);
    for (label, f) in [
        ("no filter", None),
        ("filter 1e4", Some((1e4, 1u8))),
        ("filter 1e8", Some((1e8, 1u8))),
        ("bw 40", Some((40.4, 2u8))),
    ] {
        let mut c = base.clone();
        c.filter = f;
        eprintln!("--- {label}: {:?}", check(&c).problems);
    }
    for g in [1e-6, 1e-3, 1e-1, 1.0, 10.0, 1e3] {
        let mut c = base.clone();
        c.g = g;
        eprintln!("--- g {g}: {:?}", check(&c).problems);
    }
}

#[test]
#[ignore]
fn explore_gap_map() {
    for &zeta in &[0.0, 0.01, 2.0] {
        for &colloc in &[true, false] {
            eprintln!("ζ = {zeta}, collocated = {colloc}: rows gap, cols γ = 1e-16..1e-2 step 1e2  (. ok, E err, X wrong)");
            for &gap in &[1e-15, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 3e-9, 1e-8] {
                let mut line = format!("  gap {gap:7.0e} ");
                for e in (-16..=-2).step_by(2) {
                    let gamma = 10f64.powi(e);
                    let w = 1e6;
                    let case = Case {
                        omegas: vec![w, w * (1.0 + gap)],
                        zetas: vec![zeta, zeta],
                        b: vec![1.0, 0.7],
                        s: if colloc {
                            vec![1.0, 0.7]
                        } else {
                            vec![1.0, -0.7]
                        },
                        g: gamma * w,
                        filter: None,
                    };
                    let o = check(&case);
                    line.push(match o.problems.first() {
                        None => '.',
                        Some(p) if p.contains("Err") => 'E',
                        Some(_) => 'X',
                    });
                }
                eprintln!("{line}");
            }
        }
    }
}
