//! One physics step of the default scene (arm, gripper, table, six objects); target median 25 us.

use criterion::{criterion_group, criterion_main, Criterion};
use intent_teleop::bench::{PhysicsStep, Workload};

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
