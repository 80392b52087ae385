//! The study as a library: a study built in code is the one its file says; the runner writes
//! the same bytes into memory as into a folder, resumes an interrupted folder, and its shards
//! merge back into the whole; observers combine, and `()` observes nothing without changing the
//! trial.

mod common;

use std::path::{Path, PathBuf};

use intent_teleop::study::merge::{merge_shards, ShardMergeError};
use intent_teleop::study::{
    ChunkRows, CsvObserver, FileSink, Headers, LoadedStudy, Manifest, MemorySink, Mode, ResultSink,
    RunError, Runner, Shard, Study, StudyBuilder, TaskCriterion, Tick, TrialObserver, TrialRecord,
};

fn scratch(name: &str) -> PathBuf {
    let d = common::path("target/tmp/study_library").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// 2 subjects x 1 target x 2 modes x 5 repetitions: 20 trials, two chunks, 2 s each.
const MINI: &str = r#"name = "mini"
seed = 99
scenes = ["scenes/default.toml"]
subjects = ["subjects/s1-skilled.toml", "subjects/s4-unskilled.toml"]
targets = ["C1/top"]
modes = ["hmm", "max-projection"]
repetitions = 5
model = "results/models/default.json"

[task]
timeout_s = 2.0
"#;

/// The mini study (plus `extra`) written as `file`, its files named by absolute paths.
fn mini(file: &str, extra: &str) -> LoadedStudy {
    let path = common::path("target/tmp/study_library").join(format!("{file}.toml"));
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    let root = common::path("");
    let text = MINI.replace("\"scenes/", &format!("\"{}/scenes/", root.display()));
    let text = text.replace("\"subjects/", &format!("\"{}/subjects/", root.display()));
    let text = text.replace("\"results/", &format!("\"{}/results/", root.display()));
    std::fs::write(&path, format!("{text}{extra}")).unwrap();
    LoadedStudy::load(&path).unwrap()
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn the_builder_makes_the_study_its_file_says() {
    let text = r#"name = "trial"
seed = 7
scenes = ["scenes/default.toml"]
subjects = ["subjects/s1-skilled.toml"]
targets = ["C1/top", "B2/top"]
modes = ["hmm", "unassisted"]
repetitions = 3
model = "results/models/default.json"

[task]
position_tolerance_mm = 8.0
orientation_tolerance_deg = 4.0
hold_s = 0.25
timeout_s = 12.0
"#;
    let from_file = Study::from_toml_str(text).unwrap();
    let built = StudyBuilder::new("trial", 7)
        .scene("scenes/default.toml")
        .subject("subjects/s1-skilled.toml")
        .target("C1/top")
        .target("B2/top")
        .mode(Mode::Hmm)
        .mode(Mode::Unassisted)
        .repetitions(3)
        .model("results/models/default.json")
        .task(TaskCriterion {
            position_tolerance_mm: 8.0,
            orientation_tolerance_deg: 4.0,
            hold_s: 0.25,
            timeout_s: 12.0,
        })
        .build()
        .unwrap();
    assert_eq!(built, from_file);
    // A setting left out is the file's default.
    let short = Study::from_toml_str(
        "name = \"x\"\nseed = 1\nscenes = [\"a.toml\"]\nsubjects = [\"b.toml\"]\n\
         targets = [\"C1/top\"]\nmodes = [\"goal\"]\n",
    )
    .unwrap();
    let built = StudyBuilder::new("x", 1)
        .scene("a.toml")
        .subject("b.toml")
        .target("C1/top")
        .mode(Mode::Goal)
        .build()
        .unwrap();
    assert_eq!(built, short);
}

#[test]
fn the_builder_refuses_what_a_study_file_refuses() {
    let base = || {
        StudyBuilder::new("x", 1)
            .scene("a.toml")
            .subject("b.toml")
            .target("C1/top")
    };
    let no_mode = base().build().unwrap_err();
    assert_eq!(no_mode.field, "modes");
    let twice = base().mode(Mode::Hmm).mode(Mode::Hmm).build().unwrap_err();
    assert_eq!(twice.field, "modes");
    let hold = base()
        .mode(Mode::Hmm)
        .task(TaskCriterion {
            hold_s: 5.0,
            timeout_s: 5.0,
            ..TaskCriterion::default()
        })
        .build()
        .unwrap_err();
    assert!(hold.field.starts_with("task."), "{hold}");
    let name = StudyBuilder::new("../up", 1)
        .scene("a.toml")
        .subject("b.toml")
        .target("C1/top")
        .mode(Mode::Hmm)
        .build()
        .unwrap_err();
    assert_eq!(name.field, "name");
    let none = StudyBuilder::new("x", 1)
        .subject("b.toml")
        .target("C1/top")
        .mode(Mode::Hmm)
        .build()
        .unwrap_err();
    assert_eq!(none.field, "scenes");
    // The file says the same of the same study.
    for text in [
        "name = \"x\"\nseed = 1\nscenes = [\"a.toml\"]\nsubjects = [\"b.toml\"]\ntargets = [\"C1/top\"]\nmodes = []\n",
        "name = \"x\"\nseed = 1\nscenes = [\"a.toml\"]\nsubjects = [\"b.toml\"]\ntargets = [\"C1/top\"]\nmodes = [\"hmm\", \"hmm\"]\n",
    ] {
        assert!(Study::from_toml_str(text).is_err(), "{text}");
    }
}

#[test]
fn memory_and_folder_sinks_hold_the_same_bytes() {
    let loaded = mini("memory", "");
    let runner = Runner::new(&loaded).unwrap().threads(2);
    let mut memory = MemorySink::default();
    let summary = runner.run(&mut memory).unwrap();
    assert_eq!((summary.trials, summary.ran), (20, 20));
    assert_eq!(memory.chunks.len(), 2);
    let dir = scratch("folder");
    let mut files = FileSink::new(dir.join("mini"));
    Runner::new(&loaded)
        .unwrap()
        .threads(1)
        .run(&mut files)
        .unwrap();
    for name in ["trials.csv", "ticks.csv"] {
        let bytes = memory.file(name).unwrap();
        assert!(bytes.len() > 1000, "{name}");
        assert!(
            bytes == read(&dir.join("mini").join(name)),
            "{name} differs"
        );
    }
    assert_eq!(memory.file("scores.csv"), None);
    assert!(!dir.join("mini/.partial").exists());
    let manifest: Manifest =
        serde_json::from_slice(&read(&dir.join("mini/manifest.json"))).unwrap();
    assert!(manifest.complete);
    assert_eq!(
        Some(&manifest.study),
        memory.manifest.as_ref().map(|m| &m.study)
    );
    // A finished folder is not overwritten unless asked.
    let again = Runner::new(&loaded)
        .unwrap()
        .run(&mut FileSink::new(dir.join("mini")));
    assert!(matches!(again, Err(RunError::Finished { .. })), "{again:?}");
}

/// A folder sink that fails on its second chunk, as a killed run stops.
struct FailSecond(FileSink, usize);

impl ResultSink for FailSecond {
    fn begin(&mut self, draft: &Manifest) -> Result<(), RunError> {
        self.0.begin(draft)
    }
    fn has_chunk(&mut self, first_id: u64) -> Result<bool, RunError> {
        self.0.has_chunk(first_id)
    }
    fn chunk(&mut self, rows: ChunkRows) -> Result<(), RunError> {
        self.1 += 1;
        if self.1 == 2 {
            return Err(RunError::Io {
                action: "writing",
                path: PathBuf::from("stopped"),
                source: std::io::Error::other("stopped"),
            });
        }
        self.0.chunk(rows)
    }
    fn finish(
        &mut self,
        headers: &Headers,
        first_ids: &[u64],
        manifest: &Manifest,
    ) -> Result<(), RunError> {
        self.0.finish(headers, first_ids, manifest)
    }
}

#[test]
fn an_interrupted_folder_resumes_to_the_same_bytes() {
    let loaded = mini("resume", "");
    let mut memory = MemorySink::default();
    Runner::new(&loaded).unwrap().run(&mut memory).unwrap();
    let dir = scratch("resume").join("mini");
    let stopped = Runner::new(&loaded)
        .unwrap()
        .run(&mut FailSecond(FileSink::new(&dir), 0));
    assert!(stopped.is_err());
    assert!(dir.join(".partial").is_dir());
    assert!(
        !dir.join("trials.csv").exists(),
        "a stopped run left a result"
    );
    let refused = Runner::new(&loaded).unwrap().run(&mut FileSink::new(&dir));
    assert!(
        matches!(refused, Err(RunError::Interrupted { .. })),
        "{refused:?}"
    );
    // Another study does not continue it.
    let other = mini("resume-changed", "\n[physics]\n");
    let changed = Runner::new(&other)
        .unwrap()
        .run(&mut FileSink::new(&dir).resume(true));
    assert!(
        matches!(changed, Err(RunError::Changed { .. })),
        "{changed:?}"
    );
    let resumed = Runner::new(&loaded)
        .unwrap()
        .run(&mut FileSink::new(&dir).resume(true))
        .unwrap();
    assert_eq!(
        (resumed.trials, resumed.ran),
        (20, 4),
        "only the second chunk runs"
    );
    for name in ["trials.csv", "ticks.csv"] {
        assert!(
            memory.file(name).unwrap() == read(&dir.join(name)),
            "{name} differs"
        );
    }
}

#[test]
fn shards_run_apart_merge_into_the_whole() {
    let loaded = mini("shards", "");
    let mut whole = MemorySink::default();
    Runner::new(&loaded).unwrap().run(&mut whole).unwrap();
    let dir = scratch("shards");
    let shards: Vec<PathBuf> = (0..3).map(|i| dir.join(format!("shard-{i}"))).collect();
    for (i, s) in shards.iter().enumerate() {
        Runner::new(&loaded)
            .unwrap()
            .shard(Shard {
                index: i as u64,
                count: 3,
            })
            .run(&mut FileSink::new(s))
            .unwrap();
    }
    let merged = merge_shards(&dir.join("merged"), &shards).unwrap();
    assert_eq!(merged.trials, 20);
    assert_eq!(merged.shard, Shard::ALL);
    for name in ["trials.csv", "ticks.csv"] {
        assert!(
            whole.file(name).unwrap() == read(&dir.join("merged").join(name)),
            "merged {name} differs"
        );
    }
    let missing = merge_shards(&dir.join("partial"), &shards[..2]);
    assert!(
        matches!(
            missing,
            Err(ShardMergeError::Missing { index: 2, count: 3 })
        ),
        "{missing:?}"
    );
    let twice = merge_shards(
        &dir.join("twice"),
        &[shards[0].clone(), shards[0].clone(), shards[1].clone()],
    );
    assert!(
        matches!(twice, Err(ShardMergeError::Twice { index: 0, .. })),
        "{twice:?}"
    );
    assert!(matches!(
        merge_shards(&dir.join("none"), &[]),
        Err(ShardMergeError::NoShards)
    ));
    assert!(!dir.join("partial/manifest.json").exists());
}

/// Counts what it observes.
#[derive(Default)]
struct Count {
    ticks: u64,
    trials: Vec<TrialRecord>,
}

impl TrialObserver for Count {
    fn observe_tick(&mut self, _tick: &Tick) -> std::io::Result<()> {
        self.ticks += 1;
        Ok(())
    }
    fn observe_trial(&mut self, trial: &TrialRecord) -> std::io::Result<()> {
        self.trials.push(trial.clone());
        Ok(())
    }
}

#[test]
fn observers_combine_and_nothing_observes_nothing() {
    let loaded = mini("observers", "");
    let spec = loaded.plan().unwrap().into_iter().nth(3).unwrap();
    let alone = loaded.run_trial(&spec, &mut ()).unwrap();
    let (mut a, mut b) = (Count::default(), Count::default());
    let mut csv = CsvObserver::new(Vec::new(), Vec::new(), None::<Vec<u8>>);
    let mut nothing = ();
    let mut all: Vec<&mut dyn TrialObserver> = vec![&mut a, &mut csv, &mut nothing, &mut b];
    let seen = loaded.run_trial(&spec, &mut all).unwrap();
    // (Debug, since a record holds NaN where a time is undefined.)
    assert_eq!(
        format!("{alone:?}"),
        format!("{seen:?}"),
        "an observer changed the trial"
    );
    assert!(a.ticks > 100, "{} ticks", a.ticks);
    assert_eq!(a.ticks, b.ticks);
    assert_eq!(format!("{:?}", a.trials), format!("{:?}", [&seen]));
    assert_eq!(format!("{:?}", b.trials), format!("{:?}", [&seen]));
    let tick_rows = csv.ticks.iter().filter(|&&c| c == b'\n').count() as u64;
    assert_eq!(tick_rows, a.ticks);
    assert_eq!(csv.trials.iter().filter(|&&c| c == b'\n').count(), 1);
}
