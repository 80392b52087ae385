//! The study runner: the same study gives the same bytes for 1 and 2 threads; shards merged are
//! identical to an unsharded run; a run killed part way and resumed gives the same result as one
//! never interrupted, and resuming refuses a changed study; a killed run never leaves files that
//! look complete; bad inputs are refused before any trial starts.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn exe() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_intent-teleop"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn scratch(name: &str) -> PathBuf {
    let d = common::path("target/tmp/study_runner").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A small study: 2 subjects x 1 target x 2 modes x `reps`, 2 simulated seconds each.
fn study(dir: &Path, reps: u32, extra: &str) -> PathBuf {
    let root = common::path("");
    let text = format!(
        "name = \"mini\"\nseed = 99\nscenes = [\"{r}scenes/default.toml\"]\nsubjects = [\"{r}subjects/s1-skilled.toml\", \"{r}subjects/s4-unskilled.toml\"]\n\
         targets = [\"C1/top\"]\nmodes = [\"hmm\", \"max-projection\"]\nrepetitions = {reps}\nmodel = \"{r}results/models/default.json\"\n\
         [task]\ntimeout_s = 2.0\n{extra}",
        r = root.display().to_string() + "/"
    );
    let p = dir.join("mini.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn run(args: &[&str]) -> Output {
    exe().args(args).output().unwrap()
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn same_bytes_for_one_and_two_threads_and_for_merged_shards() {
    let dir = scratch("determinism");
    let s = study(&dir, 3, "");
    let s = s.to_str().unwrap();
    let one = dir.join("one");
    let two = dir.join("two");
    ok(&run(&[
        "run",
        s,
        "--threads",
        "1",
        "--quiet",
        "--out",
        one.to_str().unwrap(),
    ]));
    ok(&run(&[
        "run",
        s,
        "--threads",
        "2",
        "--quiet",
        "--out",
        two.to_str().unwrap(),
    ]));
    for f in ["trials.csv", "ticks.csv"] {
        assert!(
            read(&one.join(f)) == read(&two.join(f)),
            "{f} differs between 1 and 2 threads"
        );
    }
    let trials = String::from_utf8(read(&one.join("trials.csv"))).unwrap();
    assert_eq!(trials.lines().count(), 1 + 2 * 2 * 3);
    // Three shards, merged.
    let mut shard_dirs = Vec::new();
    for i in 0..3 {
        let d = dir.join(format!("shard{i}"));
        ok(&run(&[
            "run",
            s,
            "--shard",
            &format!("{i}/3"),
            "--quiet",
            "--out",
            d.to_str().unwrap(),
        ]));
        shard_dirs.push(d);
    }
    let merged = dir.join("merged");
    let mut args = vec!["merge".to_string(), merged.display().to_string()];
    args.extend(shard_dirs.iter().map(|d| d.display().to_string()));
    let refs: Vec<&str> = args.iter().map(|a| a.as_str()).collect();
    ok(&run(&refs));
    for f in ["trials.csv", "ticks.csv"] {
        assert!(
            read(&one.join(f)) == read(&merged.join(f)),
            "merged {f} differs from the unsharded run"
        );
    }
    // A missing shard is refused.
    let bad = run(&[
        "merge",
        dir.join("m2").to_str().unwrap(),
        shard_dirs[0].to_str().unwrap(),
        shard_dirs[1].to_str().unwrap(),
    ]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("missing"));
    // The plan lists the trials with their seeds.
    let plan = run(&["plan", s]);
    ok(&plan);
    assert_eq!(
        String::from_utf8_lossy(&plan.stdout).lines().count(),
        1 + 12
    );
}

#[test]
fn a_killed_run_resumes_to_the_same_result() {
    let dir = scratch("resume");
    // 40 trials: three chunks.
    let s = study(&dir, 10, "");
    let s_str = s.to_str().unwrap().to_string();
    let whole = dir.join("whole");
    ok(&run(&[
        "run",
        &s_str,
        "--quiet",
        "--out",
        whole.to_str().unwrap(),
    ]));
    let out = dir.join("killed");
    let mut child = exe()
        .args([
            "run",
            &s_str,
            "--quiet",
            "--threads",
            "1",
            "--out",
            out.to_str().unwrap(),
        ])
        .spawn()
        .unwrap();
    let first_chunk = out.join(".partial/chunk-000000000.trials.csv");
    let t0 = std::time::Instant::now();
    while !first_chunk.exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    let _ = child.wait();
    assert!(
        out.join(".partial").exists(),
        "the run finished before it could be killed"
    );
    // Nothing that looks complete.
    assert!(!out.join("manifest.json").exists() && !out.join("trials.csv").exists());
    // Without --resume: refused. With a changed study: refused.
    let again = run(&["run", &s_str, "--quiet", "--out", out.to_str().unwrap()]);
    assert_eq!(again.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--resume"));
    let original = std::fs::read_to_string(&s).unwrap();
    std::fs::write(&s, original.replace("seed = 99", "seed = 98")).unwrap();
    let changed = run(&[
        "run",
        &s_str,
        "--quiet",
        "--resume",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(changed.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&changed.stderr).contains("changed"),
        "{}",
        String::from_utf8_lossy(&changed.stderr)
    );
    std::fs::write(&s, original).unwrap();
    ok(&run(&[
        "run",
        &s_str,
        "--quiet",
        "--resume",
        "--out",
        out.to_str().unwrap(),
    ]));
    for f in ["trials.csv", "ticks.csv"] {
        assert!(
            read(&whole.join(f)) == read(&out.join(f)),
            "resumed {f} differs from the uninterrupted run"
        );
    }
    assert!(!out.join(".partial").exists());
}

#[test]
fn bad_inputs_are_refused_before_any_trial() {
    let dir = scratch("bad");
    let good = std::fs::read_to_string(study(&dir, 1, "")).unwrap();
    let cases = [
        (
            good.replace("s4-unskilled.toml", "nobody.toml"),
            "nobody.toml",
        ),
        (good.replace("\"C1/top\"", "\"C9/top\""), "C9/top"),
        (
            good.replace("\"max-projection\"", "\"telepathy\""),
            "telepathy",
        ),
        (good.replace("default.json", "none.json"), "none.json"),
        (
            good.replace("scenes/default.toml", "scenes/nowhere.toml"),
            "nowhere.toml",
        ),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        let p = dir.join(format!("bad{i}.toml"));
        std::fs::write(&p, text).unwrap();
        let out_dir = dir.join(format!("out{i}"));
        let out = run(&[
            "run",
            p.to_str().unwrap(),
            "--quiet",
            "--out",
            out_dir.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(1), "case {i}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(needle),
            "case {i}: `{err}` does not name `{needle}`"
        );
        assert!(
            !out_dir.exists(),
            "case {i}: an output folder was made before the inputs were checked"
        );
    }
    let s = dir.join("bad0.toml");
    std::fs::write(&s, &good).unwrap();
    let out = run(&["run", s.to_str().unwrap(), "--shard", "5/4"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("5/4"));
    // An output folder that cannot be made: a path under a file.
    let file = dir.join("a-file");
    std::fs::write(&file, "x").unwrap();
    let out = run(&[
        "run",
        s.to_str().unwrap(),
        "--quiet",
        "--out",
        file.join("sub").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("a-file"));
}
