//! A 30-simulated-second closed-loop trial with physics at 1 kHz; target 0.5 s (60x real time).

use criterion::{criterion_group, criterion_main, Criterion};
// The workloads are the program's own (`intent-teleop bench`), not the library's.
#[allow(dead_code, unused_imports)]
#[path = "../src/cli/bench/workloads/mod.rs"]
mod workloads;

use workloads::{Trial30s, Workload};

fn trial_30s(c: &mut Criterion) {
    let mut w = Trial30s::new(7);
    c.bench_function("trial_30s", |b| b.iter(|| w.run_once()));
}

criterion_group! {
    name = benches;
    // Criterion's plots need a system font; the figures are not needed here.
    config = Criterion::default().without_plots().sample_size(10);
    targets = trial_30s
}
criterion_main!(benches);
