//! One physics step of the default scene (arm, gripper, table, six objects); target median 25 us.

use criterion::{criterion_group, criterion_main, Criterion};
// The workloads are the program's own (`intent-teleop bench`), not the library's.
#[allow(dead_code, unused_imports)]
#[path = "../src/cli/bench/workloads/mod.rs"]
mod workloads;

use workloads::{PhysicsStep, Workload};

fn physics_step(c: &mut Criterion) {
    let mut w = PhysicsStep::new();
    c.bench_function("physics_step", |b| b.iter(|| w.run_once()));
}

criterion_group! {
    name = benches;
    // Criterion's plots need a system font; the figures are not needed here.
    config = Criterion::default().without_plots();
    targets = physics_step
}
criterion_main!(benches);
