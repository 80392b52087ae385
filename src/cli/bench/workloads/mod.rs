//! Seeded workloads of the program's hot paths, shared by the criterion benchmarks
//! (`benches/`) and `intent-teleop bench`, so both measure the same thing.

use std::time::{Duration, Instant};

/// One benchmarked hot path.
pub trait Workload {
    /// What `intent-teleop bench` reports it as: its name, target and simulated seconds.
    fn target(&self) -> Target;
    /// Runs one operation.
    fn run_once(&mut self);
    /// The name reported by `intent-teleop bench` (`ik_tick`, ...).
    fn name(&self) -> &'static str {
        self.target().name
    }
    /// The target median time of one operation, nanoseconds.
    fn target_ns(&self) -> f64 {
        self.target().ns
    }
    /// Simulated seconds one operation covers, for a real-time factor (None: not a simulation).
    fn simulated_s(&self) -> Option<f64> {
        self.target().simulated_s
    }
    /// A figure of how well the operation does its job, measured apart from the timing (None:
    /// none).
    fn quality(&self) -> Option<Quality> {
        None
    }
}

/// A workload's name, its target median time and the simulated seconds one operation covers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// The name reported by `intent-teleop bench` (`ik_tick`, ...).
    pub name: &'static str,
    /// The target median time of one operation, nanoseconds.
    pub ns: f64,
    /// Simulated seconds one operation covers (None: not a simulation).
    pub simulated_s: Option<f64>,
}

impl Target {
    /// `name` with a target of `ns` nanoseconds, not a simulation.
    pub fn new(name: &'static str, ns: f64) -> Self {
        Self {
            name,
            ns,
            simulated_s: None,
        }
    }

    /// The same, one operation covering `s` simulated seconds.
    pub fn simulating(self, s: f64) -> Self {
        Self {
            simulated_s: Some(s),
            ..self
        }
    }
}

/// 256 seeded joint states of `dh`'s arm, each joint 5% of its range inside its limits.
fn joint_states(
    dh: &intent_teleop::kinematics::DhTable,
    rng: &mut rand::rngs::ChaCha8Rng,
) -> Vec<[f64; 7]> {
    use rand::RngExt;
    (0..256)
        .map(|_| {
            let mut q = [0.0; 7];
            for (j, lim) in dh.limits.iter().enumerate() {
                let margin = 0.05 * (lim.upper - lim.lower);
                q[j] = rng.random_range(lim.lower + margin..lim.upper - margin);
            }
            q
        })
        .collect()
}

/// 256 seeded commanded increments: up to 1 mm in translation and 5 mrad in rotation per axis.
fn increments(rng: &mut rand::rngs::ChaCha8Rng) -> Vec<intent_teleop::kinematics::Twist> {
    use rand::RngExt;
    (0..256)
        .map(|_| {
            intent_teleop::kinematics::Twist::from_fn(
                |r, _| if r < 3 { 1e-3 } else { 5e-3 } * rng.random_range(-1.0..1.0),
            )
        })
        .collect()
}

/// The next of 256 precomputed inputs: `*i` modulo 256, and `*i` moved on by one.
#[inline]
fn next_of_256(i: &mut usize) -> usize {
    let k = *i & 255;
    *i = i.wrapping_add(1);
    k
}

/// How well a timed operation does its job: what a faster version must keep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quality {
    /// Its name in `intent-teleop bench` (`physics_step_tracking`).
    pub name: &'static str,
    /// The figure.
    pub value: f64,
    /// The most it may be.
    pub at_most: f64,
    /// Its unit (`mrad`).
    pub unit: &'static str,
}

mod kinematics;
mod operator;
mod physics;
mod recognizer;
mod study;
mod trial;

pub use kinematics::{IkTick, PipelineTick};
pub use operator::OperatorTick;
// The tracking figure alone is also read by tests/physics_tracking.rs.
#[allow(unused_imports)]
pub use physics::physics_tracking_rad;
pub use physics::{PhysicsStep, DEFAULT_SCENE_TOML, WMRA7_URDF};
pub use recognizer::RecognizerUpdate;
pub use study::{study_peak_memory_bytes, StudyThroughput};
pub use trial::{default_study, ExportMcap30s, Trial30s};

/// This process's resident-set high-water mark, bytes (Linux `/proc/self/status` `VmHWM`).
pub fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// The median time of one operation of `w`, nanoseconds: batches of operations are timed for
/// about `budget`, and the median over batches is taken.
pub fn measure(w: &mut dyn Workload, budget: Duration) -> f64 {
    // Warm up and size a batch to about 1 ms.
    let start = Instant::now();
    let mut n = 0u64;
    while start.elapsed() < Duration::from_millis(20) {
        w.run_once();
        n += 1;
    }
    let per_op = start.elapsed().as_secs_f64() / n.max(1) as f64;
    let batch = ((1e-3 / per_op).ceil() as u64).max(1);
    let mut samples = Vec::new();
    // A slow operation (a whole trial or study) counts its warm-up run and takes three samples.
    let min_samples = if per_op > 0.1 {
        samples.push(per_op * 1e9);
        3
    } else {
        5
    };
    let start = Instant::now();
    while start.elapsed() < budget || samples.len() < min_samples {
        let t = Instant::now();
        for _ in 0..batch {
            w.run_once();
        }
        samples.push(t.elapsed().as_secs_f64() * 1e9 / batch as f64);
    }
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// Every workload, seeded.
pub fn all_workloads(seed: u64) -> Vec<Box<dyn Workload>> {
    vec![
        Box::new(IkTick::new(seed)),
        Box::new(PipelineTick::new(seed)),
        Box::new(OperatorTick::new(seed)),
        Box::new(PhysicsStep::new()),
        Box::new(RecognizerUpdate::new(seed)),
        Box::new(Trial30s::new(seed)),
        Box::new(ExportMcap30s::new(seed)),
        Box::new(StudyThroughput::new(seed, 1)),
        Box::new(StudyThroughput::new(seed, 2)),
    ]
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_bench_names_are_the_ones_results_and_ci_read() {
        let names: Vec<&str> = super::all_workloads(1).iter().map(|w| w.name()).collect();
        assert_eq!(
            names,
            [
                "ik_tick",
                "pipeline_tick",
                "operator_tick",
                "physics_step",
                "recognizer_update",
                "trial_30s",
                "export_mcap_30s",
                "study_100_trials_1_thread",
                "study_100_trials_2_threads",
            ]
        );
    }
}
