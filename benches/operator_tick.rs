//! One tick of the synthetic operator (view history, noise, planning, clutching); target
//! median 2 us.

use criterion::{criterion_group, criterion_main, Criterion};
use intent_teleop::bench::{OperatorTick, Workload};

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
