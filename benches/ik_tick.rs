//! One IK tick of the 7-DOF arm (FK + Jacobian + WLN/SR solve); target median 1 us.

use criterion::{criterion_group, criterion_main, Criterion};
// The workloads are the program's own (`intent-teleop bench`), not the library's.
#[allow(dead_code, unused_imports)]
#[path = "../src/cli/bench/workloads/mod.rs"]
mod workloads;

use workloads::{IkTick, Workload};

fn ik_tick(c: &mut Criterion) {
    let mut w = IkTick::new(7);
    c.bench_function("ik_tick", |b| b.iter(|| w.run_once()));
}

criterion_group! {
    name = benches;
    // Criterion's plots need a system font; the figures are not needed here.
    config = Criterion::default().without_plots();
    targets = ik_tick
}
criterion_main!(benches);
