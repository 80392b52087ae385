//! One recognition tick of the three recognisers (HMM, maximum projection, goal inference), six
//! objects with four grasps each; target median 3 us.

use criterion::{criterion_group, criterion_main, Criterion};
// The workloads are the program's own (`intent-teleop bench`), not the library's.
#[allow(dead_code, unused_imports)]
#[path = "../src/cli/bench/workloads/mod.rs"]
mod workloads;

use workloads::{RecognizerUpdate, Workload};

fn recognizer_update(c: &mut Criterion) {
    let mut w = RecognizerUpdate::new(7);
    c.bench_function("recognizer_update", |b| b.iter(|| w.run_once()));
}

criterion_group! {
    name = benches;
    // Criterion's plots need a system font; the figures are not needed here.
    config = Criterion::default().without_plots();
    targets = recognizer_update
}
criterion_main!(benches);
