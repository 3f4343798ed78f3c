//! Regression, not a reference: old case files keep their numbers bit for bit (issue 11's
//! requirement when segments, supports and channels were added). The values below were
//! printed by the binary of commit 6cbe9c3, before any of them existed; the checks
//! compare bit patterns (see `same`). Their correctness is shown elsewhere (the closed-form and exact
//! references of the other test files); here only that they did not move.

use smartbeam::analysis::statics::StaticLoad;
use smartbeam::Case;

fn paper(sets: &[&str]) -> Case {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    smartbeam::paper_case().with_set("test", &sets).unwrap()
}

/// Equal bits on the machine that recorded the values (x86-64 with AVX-512, where this
/// was checked); faer chooses its SIMD kernels at run time, so on another CPU the last bits
/// may differ: there the values must agree to 1e-12.
fn same(what: &str, ours: f64, before: f64) {
    let exact = ours.to_bits() == before.to_bits();
    eprintln!(
        "{what}: {}",
        if exact {
            "same bits"
        } else {
            "differs in the last bits"
        }
    );
    assert!(
        (ours - before).abs() <= 1e-12 * before.abs(),
        "{what}: {ours:e} vs {before:e}"
    );
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx512f") {
        assert!(exact, "{what}: {ours:e} vs {before:e} (bits)");
    }
}

#[test]
fn the_paper_case_keeps_its_numbers() {
    let run = paper(&[]).simulate_into(None).unwrap();
    same("gain", run.gain, 1633.2012910644694);
    same("peak voltage", run.peak_voltage, 500.00000828183164);
    same(
        "settling time",
        run.settling_time.unwrap(),
        0.07463953844197599,
    );
    let modes = paper(&[]).frequencies(3).unwrap();
    for (f, before) in modes.frequencies_hz.iter().zip([
        1728.4911825422082,
        10348.199359208023,
        27253.384217708925,
    ]) {
        same("frequency", *f, before);
    }
    let statics = paper(&[]).statics(StaticLoad::Voltage(100.0)).unwrap();
    same(
        "tip deflection",
        statics.tip_deflection,
        7.3842182108812515e-06,
    );
    same(
        "sensor voltage",
        statics.sensor_voltages[0],
        0.9195397246470255,
    );
}

#[test]
fn euler_bernoulli_and_the_mismatched_law_keep_their_numbers() {
    let run = paper(&["beam.theory=euler-bernoulli", "beam.elements=7"])
        .simulate_into(None)
        .unwrap();
    same("gain", run.gain, 1803.5806124313128);
    same("peak voltage", run.peak_voltage, 500.00000052088);
    same(
        "settling time",
        run.settling_time.unwrap(),
        0.06572559016273175,
    );
}

#[test]
fn the_mismatched_law_on_a_fine_mesh_keeps_its_growing_mode() {
    let run = paper(&["control.law=euler-bernoulli", "beam.elements=40"])
        .stability()
        .unwrap();
    same("gain", run.gain.gain, 277.8466485135447);
    same(
        "largest Re λ",
        run.stability.max_real_part,
        8549.084550224792,
    );
}
