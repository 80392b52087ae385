//! The physics workload's arm follows its moving joint targets as a dynamic multibody under
//! motors: it lags them (a kinematic arm would not), by less than the 0.4 mrad the physics
//! must keep however it is made faster (`intent-teleop bench` reports it beside physics_step).

// The physics workload is `intent-teleop bench`'s, not the library's.
#[allow(dead_code, unused_imports)]
#[path = "../src/cli/bench/workloads/mod.rs"]
mod workloads;

#[test]
fn the_arm_tracks_its_targets_within_the_budget_and_is_not_kinematic() {
    let worst = workloads::physics_tracking_rad(2.0);
    assert!(worst < 0.4e-3, "{} mrad", worst * 1e3);
    assert!(
        worst > 1e-6,
        "{} mrad: the arm does not lag at all",
        worst * 1e3
    );
}
