//! Exporting a 30-simulated-second trial to MCAP (re-run and write); target 2 s.

use criterion::{criterion_group, criterion_main, Criterion};
// The workloads are the program's own (`intent-teleop bench`), not the library's.
#[allow(dead_code, unused_imports)]
#[path = "../src/cli/bench/workloads/mod.rs"]
mod workloads;

use workloads::{ExportMcap30s, Workload};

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
