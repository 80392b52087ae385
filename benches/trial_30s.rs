//! A 30-simulated-second closed-loop trial with physics at 1 kHz; target 0.5 s (60x real time).

use criterion::{criterion_group, criterion_main, Criterion};
use intent_teleop::bench::{Trial30s, Workload};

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
