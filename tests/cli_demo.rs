//! `intent-teleop demo` end to end on a small study: results, figures and report, and it says
//! where they are.

mod common;

#[test]
fn demo_writes_results_figures_and_a_report_and_says_where() {
    let root = common::path("");
    let study = format!(
        "name = \"demo-small\"\nseed = 3\nscenes = [\"{0}/scenes/default.toml\"]\n\
         subjects = [\"{0}/subjects/s1-skilled.toml\"]\ntargets = [\"C1/top\"]\n\
         modes = [\"max-projection\", \"hmm\"]\nrepetitions = 1\n\
         model = \"{0}/results/models/default.json\"\n\n[task]\ntimeout_s = 4.0\n",
        root.display()
    );
    let study_path = common::scratch_file("demo-small/study.toml", &study);
    let out = study_path.with_file_name("results");
    let _ = std::fs::remove_dir_all(&out);
    let (code, stdout, stderr) = common::run_cli(&[
        "demo",
        "--study",
        study_path.to_str().expect("utf-8"),
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    for f in ["manifest.json", "trials.csv", "ticks.csv", "report.md"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let figures: Vec<_> = std::fs::read_dir(out.join("figures"))
        .expect("figures/")
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().ends_with(".png"))
        .collect();
    assert!(figures.len() >= 5, "{} PNG figures", figures.len());
    let report = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    for f in &figures {
        let link = format!("](figures/{})", f.file_name().to_string_lossy());
        assert!(report.contains(&link), "report.md does not embed {link}");
    }
    assert!(
        stdout.contains("report.md") && stdout.contains("figures/"),
        "{stdout}"
    );
    assert!(
        stdout.contains("max-projection") && stdout.contains("hmm"),
        "{stdout}"
    );
}
