//! A study of 100 short trials on one and on two threads; two threads should give at least 1.8
//! times one thread's throughput.

use criterion::{criterion_group, criterion_main, Criterion};
// The workloads are the program's own (`intent-teleop bench`), not the library's.
#[allow(dead_code, unused_imports)]
#[path = "../src/cli/bench/workloads/mod.rs"]
mod workloads;

use workloads::{StudyThroughput, Workload};

fn study(c: &mut Criterion) {
    for threads in [1, 2] {
        let mut w = StudyThroughput::new(7, threads);
        c.bench_function(w.name(), |b| b.iter(|| w.run_once()));
    }
}

criterion_group! {
    name = benches;
    // Criterion's plots need a system font; the figures are not needed here.
    config = Criterion::default().without_plots().sample_size(10);
    targets = study
}
criterion_main!(benches);
