//! A study file crosses scenes, subjects, targets, modes and repetitions into a plan whose ids
//! run from 0 and whose seeds come from the study seed and the simulated person (scene, subject,
//! target, repetition) alone, the same in every mode; shards partition the plan; bad study files
//! are errors naming line and field.

use std::collections::BTreeSet;

use intent_teleop::study::{person_seed, Mode, Person, Shard, Study, StudyError};
use intent_teleop::toml_error::TomlError;

const STUDY: &str = r#"
name = "pilot"
seed = 42
scenes = ["../scenes/default.toml"]
subjects = ["../subjects/a.toml", "../subjects/b.toml"]
targets = ["C1/top", "P2/front", "B1/side"]
modes = ["unassisted", "max-projection", "hmm", "oracle"]
repetitions = 2
"#;

fn scene_names() -> Vec<String> {
    vec!["default".into()]
}

fn subject_ids() -> Vec<String> {
    vec!["a".into(), "b".into()]
}

fn targets() -> Vec<Vec<String>> {
    vec![["C1/top", "C1/side0", "P2/front", "B1/side"]
        .iter()
        .map(|s| s.to_string())
        .collect()]
}

#[test]
fn plan_crosses_everything_with_stable_ids_and_seeds() {
    let study = Study::from_toml_str(STUDY).unwrap();
    let plan = study
        .plan(&targets(), &scene_names(), &subject_ids())
        .unwrap();
    assert_eq!(plan.len(), 2 * 3 * 4 * 2);
    // The seeds come from the scene's name and the subject's id, not the paths to their files.
    let subjects = ["a", "b"];
    for (i, t) in plan.iter().enumerate() {
        assert_eq!(t.id, i as u64);
        let person = Person {
            scene: "default",
            subject: subjects[t.subject],
            target: &t.target,
            first_target: None,
            repetition: t.repetition,
        };
        assert_eq!(t.seed, person_seed(42, &person));
    }
    // Subject-major, then target, mode, repetition.
    assert_eq!(
        (
            plan[0].subject,
            plan[0].target.as_str(),
            plan[0].mode,
            plan[0].repetition
        ),
        (0, "C1/top", Mode::Unassisted, 0)
    );
    assert_eq!((plan[1].mode, plan[1].repetition), (Mode::Unassisted, 1));
    assert_eq!(plan[2].mode, Mode::MaxProjection);
    assert_eq!(plan[24].subject, 1);
    // One seed per simulated person, shared by its modes, different between persons.
    let persons: BTreeSet<(usize, &str, u32)> = plan
        .iter()
        .map(|t| (t.subject, t.target.as_str(), t.repetition))
        .collect();
    let seeds: BTreeSet<u64> = plan.iter().map(|t| t.seed).collect();
    assert_eq!(seeds.len(), persons.len(), "seeds collide");
    for t in &plan {
        let same = plan.iter().filter(|u| {
            (u.subject, &u.target, u.repetition) == (t.subject, &t.target, t.repetition)
        });
        assert!(same.clone().all(|u| u.seed == t.seed));
        assert_eq!(same.count(), 4, "one trial per mode");
    }
    // "all" takes every target of the scene.
    let all =
        Study::from_toml_str(&STUDY.replace(r#"["C1/top", "P2/front", "B1/side"]"#, "\"all\""))
            .unwrap();
    assert_eq!(
        all.plan(&targets(), &scene_names(), &subject_ids())
            .unwrap()
            .len(),
        2 * 4 * 4 * 2
    );
}

#[test]
fn moving_the_files_keeps_the_seeds() {
    let here = Study::from_toml_str(STUDY).unwrap();
    let moved = Study::from_toml_str(&STUDY.replace("../", "../../elsewhere/")).unwrap();
    let seeds = |s: &Study| -> Vec<u64> {
        s.plan(&targets(), &scene_names(), &subject_ids())
            .unwrap()
            .iter()
            .map(|t| t.seed)
            .collect()
    };
    assert_eq!(seeds(&here), seeds(&moved));
    // Another subject id is another person.
    let other = here
        .plan(&targets(), &scene_names(), &["a".into(), "c".into()])
        .unwrap();
    let same = here
        .plan(&targets(), &scene_names(), &subject_ids())
        .unwrap();
    assert!(other
        .iter()
        .zip(&same)
        .all(|(o, s)| (o.seed == s.seed) == (o.subject == 0)));
}

#[test]
fn seeds_depend_on_the_study_seed_and_the_person_only() {
    let targets: Vec<String> = (0..1000).map(|i| format!("T{i}/g")).collect();
    let seed = |study: u64, scene: &str, subject: &str, target: &str, repetition: u32| {
        person_seed(
            study,
            &Person {
                scene,
                subject,
                target,
                first_target: None,
                repetition,
            },
        )
    };
    let all: BTreeSet<u64> = targets
        .iter()
        .flat_map(|t| (0..100).map(move |r| (t, r)))
        .map(|(t, r)| seed(7, "s.toml", "a.toml", t, r))
        .collect();
    assert_eq!(all.len(), 100_000);
    let base = seed(7, "s.toml", "a.toml", "C1/top", 3);
    assert_eq!(base, seed(7, "s.toml", "a.toml", "C1/top", 3));
    for other in [
        seed(8, "s.toml", "a.toml", "C1/top", 3),
        seed(7, "t.toml", "a.toml", "C1/top", 3),
        seed(7, "s.toml", "b.toml", "C1/top", 3),
        seed(7, "s.toml", "a.toml", "C1/side0", 3),
        seed(7, "s.toml", "a.toml", "C1/top", 4),
        // The parts are separated: moving a character from one to the next changes the seed.
        seed(7, "s.toml", "a.tomlC", "1/top", 3),
    ] {
        assert_ne!(base, other);
    }
}

#[test]
fn shards_partition_the_plan() {
    let study = Study::from_toml_str(STUDY).unwrap();
    let plan = study
        .plan(&targets(), &scene_names(), &subject_ids())
        .unwrap();
    for n in 1..=5u64 {
        let mut seen = vec![0; plan.len()];
        for i in 0..n {
            let s: Shard = format!("{i}/{n}").parse().unwrap();
            for t in plan.iter().filter(|t| s.contains(t.id)) {
                seen[t.id as usize] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1), "{n} shards");
    }
    for bad in ["3/3", "1", "a/2", "0/0", "-1/2"] {
        assert!(
            matches!(bad.parse::<Shard>(), Err(StudyError::Shard(_))),
            "{bad}"
        );
    }
}

fn invalid(text: &str) -> (usize, String) {
    match Study::from_toml_str(text) {
        Err(StudyError::Toml(TomlError {
            line,
            field: Some(field),
            ..
        })) => (line, field),
        Err(StudyError::Toml(TomlError {
            line,
            message,
            column: Some(_),
            ..
        })) => (line, message),
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_study_files_name_line_and_field() {
    let (line, msg) = invalid(&STUDY.replace("repetitions = 2", "repetitions = 2\nrepeats = 3"));
    assert_eq!(line, 9);
    assert!(msg.contains("repeats"), "{msg}");
    let (line, field) = invalid(&STUDY.replace("\"hmm\", \"oracle\"", "\"hmm\", \"psychic\""));
    assert_eq!((line, field.as_str()), (7, "modes"));
    let (_, field) = invalid(&STUDY.replace("\"hmm\", \"oracle\"", "\"hmm\", \"hmm\""));
    assert_eq!(field, "modes");
    let (line, field) = invalid(&STUDY.replace("repetitions = 2", "repetitions = 0"));
    assert_eq!((line, field.as_str()), (8, "repetitions"));
    let (line, field) = invalid(&STUDY.replace("name = \"pilot\"", "name = \"../up\""));
    assert_eq!((line, field.as_str()), (2, "name"));
    let (_, field) = invalid(&STUDY.replace(
        "targets = [\"C1/top\", \"P2/front\", \"B1/side\"]",
        "targets = \"some\"",
    ));
    assert_eq!(field, "targets");
    let (_, field) = invalid(&format!("{STUDY}\n[teleop.gains]\ns_u = 0.5\ns_d = 0.5\n"));
    assert_eq!(field, "teleop");
    // A target a scene does not have is found before any trial runs.
    let study = Study::from_toml_str(&STUDY.replace("B1/side", "Z9/top")).unwrap();
    let err = study
        .plan(&targets(), &scene_names(), &subject_ids())
        .unwrap_err()
        .to_string();
    assert!(err.contains("Z9/top") && err.contains("C1/side0"), "{err}");
}

#[test]
fn one_grasp_per_object_takes_the_objects_grasps_in_turn() {
    let text = STUDY.replace(
        "targets = [\"C1/top\", \"P2/front\", \"B1/side\"]",
        "targets = \"one-grasp-per-object\"",
    );
    let study = Study::from_toml_str(&text).unwrap();
    // Three objects of 2, 3 and 2 grasps: object 0 takes grasp 0, object 1 grasp 1, object 2
    // grasp 2 mod 2 = 0.
    let labels: Vec<String> = [
        "C1/top", "C1/side", "P2/top", "P2/front", "P2/right", "B1/top", "B1/side",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let plan = study
        .plan(&[labels], &scene_names(), &subject_ids())
        .unwrap();
    let chosen: BTreeSet<&str> = plan.iter().map(|t| t.target.as_str()).collect();
    assert_eq!(
        chosen,
        ["C1/top", "P2/front", "B1/top"].into_iter().collect()
    );
    assert_eq!(plan.len(), 2 * 3 * 4 * 2);
    // Any other rule name is refused with the field.
    let bad = STUDY.replace(
        "targets = [\"C1/top\", \"P2/front\", \"B1/side\"]",
        "targets = \"some\"",
    );
    let e = Study::from_toml_str(&bad).unwrap_err().to_string();
    assert!(
        e.contains("targets") && e.contains("one-grasp-per-object"),
        "{e}"
    );
}

/// A study with `[change_of_mind]` appended.
fn with_change(section: &str) -> Result<Study, StudyError> {
    Study::from_toml_str(&format!("{STUDY}\n[change_of_mind]\n{section}"))
}

#[test]
fn a_change_of_mind_adds_trials_after_the_others_and_leaves_them_as_they_were() {
    let plain = Study::from_toml_str(STUDY)
        .unwrap()
        .plan(&targets(), &scene_names(), &subject_ids())
        .unwrap();
    let study = with_change("after_s = 2.5\nmodes = [\"unassisted\", \"hmm\"]\n").unwrap();
    let c = study.change_of_mind.as_ref().unwrap();
    assert_eq!((c.after_s, c.first.name()), (2.5, "next-object"));
    let plan = study
        .plan(&targets(), &scene_names(), &subject_ids())
        .unwrap();
    // The direct trials first, exactly as without the section; then one per (subject, target,
    // mode of the section, repetition).
    assert_eq!(&plan[..plain.len()], &plain[..]);
    let changes = &plan[plain.len()..];
    assert_eq!(changes.len(), 2 * 3 * 2 * 2);
    // The next object's first target: C1 -> P2, P2 -> B1, B1 -> C1 (after the last, the first).
    let first = |target: &str| {
        changes
            .iter()
            .find(|t| t.target == target)
            .and_then(|t| t.first_target.clone())
    };
    assert_eq!(first("C1/top").as_deref(), Some("P2/front"));
    assert_eq!(first("P2/front").as_deref(), Some("B1/side"));
    assert_eq!(first("B1/side").as_deref(), Some("C1/top"));
    let subjects = ["a", "b"];
    for (i, t) in changes.iter().enumerate() {
        assert_eq!(t.id, (plain.len() + i) as u64);
        assert!(matches!(t.mode, Mode::Unassisted | Mode::Hmm));
        // The person who changes their mind is another person: the first target is in the seed,
        // which is still the same in every mode.
        let person = Person {
            scene: "default",
            subject: subjects[t.subject],
            target: &t.target,
            first_target: t.first_target.as_deref(),
            repetition: t.repetition,
        };
        assert_eq!(t.seed, person_seed(42, &person));
        let direct = plain
            .iter()
            .find(|d| {
                d.subject == t.subject && d.target == t.target && d.repetition == t.repetition
            })
            .unwrap();
        assert_ne!(t.seed, direct.seed);
        let other_mode = changes
            .iter()
            .find(|d| {
                d.subject == t.subject
                    && d.target == t.target
                    && d.repetition == t.repetition
                    && d.mode != t.mode
            })
            .unwrap();
        assert_eq!(t.seed, other_mode.seed);
    }
}

#[test]
fn a_change_of_mind_that_cannot_be_is_refused_naming_its_field() {
    let field_of = |section: &str| match with_change(section) {
        Err(StudyError::Toml(TomlError {
            field: Some(field), ..
        })) => field,
        other => panic!("{section}: expected an invalid field, got {other:?}"),
    };
    // At or after the timeout (120 s by default), or not after the start.
    assert_eq!(field_of("after_s = 120.0\n"), "change_of_mind.after_s");
    assert_eq!(field_of("after_s = 0.0\n"), "change_of_mind.after_s");
    assert_eq!(
        field_of("after_s = 2.0\nfirst = \"random\"\n"),
        "change_of_mind.first"
    );
    assert_eq!(
        field_of("after_s = 2.0\nmodes = [\"goal\"]\n"),
        "change_of_mind.modes"
    );
    assert_eq!(
        field_of("after_s = 2.0\nmodes = []\n"),
        "change_of_mind.modes"
    );
    assert_eq!(
        field_of("after_s = 2.0\nmodes = [\"hmm\", \"hmm\"]\n"),
        "change_of_mind.modes"
    );
    assert!(matches!(
        with_change("after = 2.0\n"),
        Err(StudyError::Toml(TomlError {
            column: Some(_),
            ..
        }))
    ));
    // Targets on one object leave nobody to change their mind for.
    let one_object = Study::from_toml_str(&format!(
        "{}\n[change_of_mind]\nafter_s = 2.0\n",
        STUDY.replace(
            r#"targets = ["C1/top", "P2/front", "B1/side"]"#,
            r#"targets = ["C1/top", "C1/side0"]"#
        )
    ))
    .unwrap();
    match one_object.plan(&targets(), &scene_names(), &subject_ids()) {
        Err(StudyError::Toml(TomlError {
            field: Some(field),
            message,
            ..
        })) => {
            assert_eq!(field, "change_of_mind.first");
            assert!(message.contains("two objects"), "{message}");
        }
        other => panic!("expected an error, got {other:?}"),
    }
}
