//! Peak memory of a 1,000-trial study run as the study runner runs it; target under 300 MB.
//! (Memory, not time: a plain harness that prints the process's high-water mark.)

// The workloads are the program's own (`intent-teleop bench`), not the library's.
#[allow(dead_code, unused_imports)]
#[path = "../src/cli/bench/workloads/mod.rs"]
mod workloads;

fn main() {
    match workloads::study_peak_memory_bytes(1000, 2, 7) {
        Some(bytes) => {
            let mb = bytes as f64 / 1e6;
            println!("study_1000_trials_peak_memory: {mb:.1} MB (target 300 MB)");
            if mb > 300.0 {
                std::process::exit(1);
            }
        }
        None => println!("study_1000_trials_peak_memory: not reported by this system"),
    }
}
