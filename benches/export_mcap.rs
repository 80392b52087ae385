//! Exporting a 30-simulated-second trial to MCAP (re-run and write); target 2 s.

use criterion::{criterion_group, criterion_main, Criterion};
use intent_teleop::bench::{ExportMcap30s, Workload};

fn export_mcap_30s(c: &mut Criterion) {
    let mut w = ExportMcap30s::new(7);
    c.bench_function("export_mcap_30s", |b| b.iter(|| w.run_once()));
}

criterion_group! {
    name = benches;
    // Criterion's plots need a system font; the figures are not needed here.
    config = Criterion::default().without_plots().sample_size(10);
    targets = export_mcap_30s
}
criterion_main!(benches);
