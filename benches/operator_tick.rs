//! One tick of the synthetic operator (view history, noise, planning, clutching); target
//! median 2 us.

use criterion::{criterion_group, criterion_main, Criterion};
// The workloads are the program's own (`intent-teleop bench`), not the library's.
#[allow(dead_code, unused_imports)]
#[path = "../src/cli/bench/workloads/mod.rs"]
mod workloads;

use workloads::{OperatorTick, Workload};

fn operator_tick(c: &mut Criterion) {
    let mut w = OperatorTick::new(1);
    c.bench_function("operator_tick", |b| b.iter(|| w.run_once()));
}

criterion_group! {
    name = benches;
    // Criterion's plots need a system font; the figures are not needed here.
    config = Criterion::default().without_plots();
    targets = operator_tick
}
criterion_main!(benches);
