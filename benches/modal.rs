//! Assembly and modal analysis of the paper's beam (Timoshenko, L/h = 10, tip mass) for
//! 10, 100 and 1000 elements. Results are recorded in `benches/README.md`.

use divan::Bencher;
use smartbeam::analysis::modal::modal;
use smartbeam::analysis::modal_projections::modal_projections;
use smartbeam::model::Model;
use smartbeam::Case;

fn main() {
    divan::main();
}

fn paper_case(elements: usize) -> Case {
    let text = include_str!("../cases/paper.toml");
    Case::from_toml(text, "cases/paper.toml")
        .unwrap()
        .with_set("--set", &[format!("beam.elements={elements}")])
        .unwrap()
}

#[divan::bench(args = [10, 100, 1000], sample_count = 10)]
fn assembly(bencher: Bencher, elements: usize) {
    let case = paper_case(elements);
    bencher.bench(|| Model::new(&case.section, &case.beam, case.tip_mass).unwrap());
}

/// All 2n natural frequencies (no mode shapes).
#[divan::bench(args = [10, 100, 1000], sample_count = 10)]
fn modal_frequencies(bencher: Bencher, elements: usize) {
    let model = paper_case(elements).model().unwrap();
    bencher.bench(|| modal(&model, 0).unwrap());
}

/// All frequencies and the lowest 10 mass-normalised mode shapes.
#[divan::bench(args = [10, 100, 1000], sample_count = 5)]
fn modal_with_shapes(bencher: Bencher, elements: usize) {
    let model = paper_case(elements).model().unwrap();
    bencher.bench(|| modal(&model, 10).unwrap());
}

/// All frequencies and the projections of every mass-normalised mode onto 5 rows (actuator,
/// tip deflection, rotation and slope, first sensor charge), O(n² b), no mode shapes
/// stored (`analysis::modal_projections`).
#[divan::bench(args = [100, 1000], sample_count = 5)]
fn modal_projections_5_rows(bencher: Bencher, elements: usize) {
    let model = paper_case(elements).model().unwrap();
    let rows: Vec<&[f64]> = vec![
        &model.channels[0].actuator,
        &model.tip_deflection_row,
        &model.tip_rotation_row,
        &model.tip_slope_row,
        &model.channels[0].sensor_charge_rows[0],
    ];
    bencher.bench(|| modal_projections(&model, &rows).unwrap());
}

/// The dense route the projections replace: all frequencies and all 2n mode shapes.
#[divan::bench(args = [100, 1000], sample_count = 3)]
fn modal_all_shapes(bencher: Bencher, elements: usize) {
    let model = paper_case(elements).model().unwrap();
    bencher.bench(|| modal(&model, model.dofs()).unwrap());
}
