//! The full `smartbeam paper` study (Figure 4 at 91 aspect ratios × 2 tip-mass settings ×
//! 2 theories with calibration, on the base mesh and on 20, 40, 80 and 160 elements;
//! Figure 5, mesh study, frequency check; about 50 s per sample) and the Figure 4 sweep
//! alone, on rayon's default pool (all cores). Results in `benches/README.md`.

use divan::Bencher;
use smartbeam::study::paper::{run_paper, PaperOptions};
use smartbeam::study::sweep::{run_sweep, Axis, Compare, SweepSpec};
use smartbeam::Case;

fn main() {
    faer::set_global_parallelism(faer::Par::Seq);
    divan::main();
}

fn paper_case() -> Case {
    Case::from_toml(include_str!("../cases/paper.toml"), "cases/paper.toml").unwrap()
}

#[divan::bench(sample_count = 3)]
fn full_paper_study(bencher: Bencher) {
    let base = paper_case();
    let options = PaperOptions::default();
    bencher.bench(|| run_paper(&base, &options, &|| {}, &|| false).unwrap());
}

#[divan::bench(sample_count = 3)]
fn figure4_sweep(bencher: Bencher) {
    let base = paper_case();
    let spec = SweepSpec {
        axes: vec![
            Axis::parse("beam.aspect_ratio=5:50:0.5").unwrap(),
            Axis::parse("tip_mass=off,on").unwrap(),
        ],
        compare: Compare::Theory,
    };
    bencher.bench(|| run_sweep(&base, &spec, None, &|| {}, &|| false).unwrap());
}
