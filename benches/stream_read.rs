//! Reading the recorded Geomagic session from memory: the 2743-row pose CSV, and the MCAP's
//! pose and joint-state topics (the latter with FK through the device URDF); target: each well
//! under 50 ms.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use intent_teleop::kinematics::Chain;
use intent_teleop::operator::streams::{read_mcap, read_pose_csv, ReadOptions};

fn file(rel: &str) -> Vec<u8> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel);
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn stream_read(c: &mut Criterion) {
    let csv = file("data/recordings/wpi_geomagic_touch_pose.csv");
    let mcap = file("data/recordings/wpi_geomagic_touch_pose.mcap");
    let urdf = String::from_utf8(file("data/recordings/geomagic.urdf")).expect("UTF-8 URDF");
    let chain = Chain::from_urdf_str(&urdf, "base", "stylus").expect("the device chain");
    let opts = ReadOptions::default();
    c.bench_function("stream_read/pose_csv_2743", |b| {
        b.iter(|| read_pose_csv(black_box(&csv[..]), &opts).map(|s| s.len()))
    });
    c.bench_function("stream_read/mcap_pose_2743", |b| {
        b.iter(|| {
            read_mcap(black_box(&mcap[..]), Some("/phantom/pose"), None, &opts).map(|s| s.len())
        })
    });
    c.bench_function("stream_read/mcap_joint_states_2743", |b| {
        b.iter(|| {
            read_mcap(
                black_box(&mcap[..]),
                Some("/phantom/joint_states"),
                Some(&chain),
                &opts,
            )
            .map(|s| s.len())
        })
    });
}

// No plots: criterion's plotters backend finds no font with this package's plotters features
// (ab_glyph without a registered font) and panics while drawing.
criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = stream_read
}
criterion_main!(benches);
