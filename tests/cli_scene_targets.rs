//! `intent-teleop scene targets`: every target's preshape in the arm's base frame, as the scene
//! computes it, with the home pose's tool frame first.

mod common;

use intent_teleop::scene::Scene;

#[test]
fn scene_targets_prints_the_scene_s_preshapes_and_the_home_tool_frame() {
    let (code, stdout, stderr) = common::run_cli(&["scene", "targets", "scenes/default.toml"]);
    assert_eq!(code, 0, "{stderr}");
    let text = std::fs::read_to_string(common::path("scenes/default.toml")).expect("scene");
    let scene = Scene::from_toml_str(&text).expect("the default scene parses");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines[0], "label,x_m,y_m,z_m,qx,qy,qz,qw");
    let targets = scene.targets();
    assert_eq!(lines.len(), 2 + targets.len());
    let row = |l: &str| -> (String, Vec<f64>) {
        let mut f = l.split(',');
        let label = f.next().expect("label").to_string();
        (label, f.map(|v| v.parse().expect("a number")).collect())
    };
    for (line, t) in lines[2..].iter().zip(&targets) {
        let (label, v) = row(line);
        assert_eq!(label, t.label);
        let p = t.pose_arm.translation;
        let q = t.pose_arm.quaternion();
        let want = [p.x, p.y, p.z, q.i, q.j, q.k, q.w];
        for (a, b) in v.iter().zip(want) {
            assert!((a - b).abs() < 1e-12, "{label}: {v:?} vs {want:?}");
        }
    }
    // The home row is the tool frame at the home joints (the arm's DH chain, which its URDF
    // equals to 1e-12).
    let (label, v) = row(lines[1]);
    assert_eq!(label, "home");
    let home = intent_teleop::kinematics::DhTable::wmra7()
        .to_chain()
        .fk(&scene.arm.home_q)
        .expect("FK at home");
    let p = home.translation;
    let q = home.quaternion();
    for (a, b) in v.iter().zip([p.x, p.y, p.z, q.i, q.j, q.k, q.w]) {
        assert!((a - b).abs() < 1e-9, "home: {v:?}");
    }
    let (code, _, stderr) = common::run_cli(&["scene", "targets", "scenes/missing.toml"]);
    assert_ne!(code, 0);
    assert!(stderr.contains("scenes/missing.toml"), "{stderr}");
}
