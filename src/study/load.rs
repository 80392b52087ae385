//! A study and everything it names (scenes, their arms' URDFs, subjects, the model), loaded and
//! checked before any trial starts; and the building and running of one trial of it. The
//! command line, the benchmarks and the tests all run trials through here.

use std::path::{Path, PathBuf};

use super::files::{read, relative_to, FileProblem};
use super::plan::{fnv1a64, Study, StudyError, TrialSpec};
use super::record::TrialObserver;
use super::schema::TrialRecord;
use super::trial::{run_trial, MindChange, TrialError, TrialLabels, TrialSetup};
use crate::intent::{build_recognizers, FeatureExtractor, ModelBank};
use crate::kinematics::Chain;
use crate::operator::subject::Skill;
use crate::operator::subject::SubjectError;
use crate::operator::{InputSource, SubjectProfile, SyntheticOperator};
use crate::scene::{Scene, Target};
use crate::teleop::FrameMapping;
use crate::toml_error::TomlError;

/// A scene with its arm: the parsed file, the URDF text, the chain from base to tip and the
/// scene's targets in order.
#[derive(Debug, Clone)]
pub struct LoadedScene {
    /// The scene.
    pub scene: Scene,
    /// Its arm's URDF.
    pub urdf_text: String,
    /// The arm's chain, base link to tip link.
    pub chain: Chain,
    /// Every grasp of every object, in order.
    pub targets: Vec<Target>,
}

impl LoadedScene {
    /// Reads a scene file and its arm's URDF (relative to the scene file).
    pub fn load(path: &Path) -> Result<Self, LoadError> {
        Self::from_file_text(read(path), path)
    }

    /// A scene file's text (or why it could not be read) from `path`, and its arm's URDF
    /// (relative to `path`).
    fn from_file_text(
        text: Result<String, FileProblem<SceneLoadError>>,
        path: &Path,
    ) -> Result<Self, LoadError> {
        let in_scene = |source| LoadError::Scene {
            path: path.to_path_buf(),
            source,
        };
        let scene = Scene::from_toml_str(&text.map_err(in_scene)?)
            .map_err(|e| in_scene(FileProblem::Invalid(e.into())))?;
        let urdf_path = relative_to(path, &scene.arm.urdf);
        // The error names both files: the URDF, and the scene that names it.
        let urdf_text = std::fs::read_to_string(&urdf_path).map_err(|source| {
            in_scene(FileProblem::Invalid(SceneLoadError::Urdf {
                path: urdf_path.clone(),
                source,
            }))
        })?;
        Self::from_parts(scene, urdf_text).map_err(|e| in_scene(FileProblem::Invalid(e)))
    }

    /// A scene file's text and its arm's URDF text (the benchmarks' bundled files).
    pub fn from_strs(scene_toml: &str, urdf_text: &str) -> Result<Self, SceneLoadError> {
        let scene = Scene::from_toml_str(scene_toml)?;
        Self::from_parts(scene, urdf_text.to_string())
    }

    fn from_parts(scene: Scene, urdf_text: String) -> Result<Self, SceneLoadError> {
        let chain = Chain::from_urdf_str(&urdf_text, &scene.arm.base_link, &scene.arm.tip_link)?;
        scene.check_arm(&chain)?;
        Ok(Self {
            targets: scene.targets(),
            scene,
            urdf_text,
            chain,
        })
    }
}

/// Why a scene and its arm do not go together.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SceneLoadError {
    /// The scene file is not valid, or does not fit the arm.
    #[error(transparent)]
    Scene(#[from] TomlError),
    /// The arm's URDF, named by the scene's `arm.urdf`, could not be read.
    #[error("reading the arm's URDF named by arm.urdf {}", path.display())]
    Urdf {
        /// The URDF file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The arm's chain could not be built from the URDF.
    #[error("building the arm from its URDF")]
    Arm(#[from] crate::kinematics::KinematicsError),
}

/// Why a study file's study cannot be run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum StudyFileError {
    /// The study file is not valid.
    #[error(transparent)]
    Invalid(#[from] StudyError),
    /// It names no model: every recogniser runs in every mode, so every study needs the HMM's.
    #[error("it names no model: give `model = \"...\"` (train one with `intent-teleop train`)")]
    NoModel,
    /// What it names does not go together (a model that does not fit a scene's targets, a plan
    /// that names a target a scene does not have).
    #[error(transparent)]
    Trials(Box<TrialError>),
}

impl From<TrialError> for StudyFileError {
    fn from(e: TrialError) -> Self {
        StudyFileError::Trials(Box::new(e))
    }
}

/// A model that does not fit a scene.
#[derive(Debug, thiserror::Error)]
#[error("it does not fit the scene `{scene}`")]
pub struct ModelMismatch {
    /// The scene's name.
    pub scene: String,
    /// Why.
    #[source]
    pub source: Box<crate::intent::IntentError>,
}

/// A study, or one of the files it names, that could not be loaded: which file, and why.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// The study file could not be read, is not valid, or names what does not go together.
    #[error("{} the study {}", .source.verb(), .path.display())]
    Study {
        /// The study file.
        path: PathBuf,
        /// Why.
        #[source]
        source: FileProblem<StudyFileError>,
    },
    /// A scene file (or its arm's URDF) could not be read, or is not valid.
    #[error("{} the scene {}", .source.verb(), .path.display())]
    Scene {
        /// The scene file.
        path: PathBuf,
        /// Why.
        #[source]
        source: FileProblem<SceneLoadError>,
    },
    /// A subject file could not be read, or is not valid.
    #[error("{} the subject {}", .source.verb(), .path.display())]
    Subject {
        /// The subject file.
        path: PathBuf,
        /// Why.
        #[source]
        source: FileProblem<SubjectError>,
    },
    /// A model file could not be read, or does not fit a scene.
    #[error("{} the model {}", .source.verb(), .path.display())]
    Model {
        /// The model file.
        path: PathBuf,
        /// Why.
        #[source]
        source: FileProblem<ModelMismatch>,
    },
}

impl LoadError {
    /// The file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            LoadError::Study { path, .. }
            | LoadError::Scene { path, .. }
            | LoadError::Subject { path, .. }
            | LoadError::Model { path, .. } => path,
        }
    }
}

/// A study with everything it names, checked.
#[derive(Debug, Clone)]
pub struct LoadedStudy {
    /// The study.
    pub study: Study,
    /// Its file.
    pub path: PathBuf,
    /// Its scenes, in order.
    pub scenes: Vec<LoadedScene>,
    /// Its subjects, in order.
    pub subjects: Vec<SubjectProfile>,
    /// The model bank, checked against each scene (one per scene).
    pub models: Vec<ModelBank>,
    /// What the recognisers observe, per scene: its targets with the model's thresholds.
    pub features: Vec<FeatureExtractor>,
    /// Fingerprint of the study file and every file it names.
    pub hash: u64,
}

impl LoadedStudy {
    /// Reads a study file and every file it names (relative to it), and checks its plan.
    pub fn load(path: &Path) -> Result<Self, LoadError> {
        let in_study = |source| LoadError::Study {
            path: path.to_path_buf(),
            source,
        };
        let invalid = |e: StudyFileError| in_study(FileProblem::Invalid(e));
        let text = read(path).map_err(in_study)?;
        let study = Study::from_toml_str(&text).map_err(|e| invalid(e.into()))?;
        let mut fingerprint = text.into_bytes();
        let mut scenes = Vec::new();
        for s in &study.scenes {
            let p = relative_to(path, s);
            let text = read(&p);
            if let Ok(text) = &text {
                fingerprint.extend(text.bytes());
            }
            scenes.push(LoadedScene::from_file_text(text, &p)?);
        }
        let mut subjects = Vec::new();
        for s in &study.subjects {
            let p = relative_to(path, s);
            let text = read(&p).map_err(|source| LoadError::Subject {
                path: p.clone(),
                source,
            })?;
            fingerprint.extend(text.bytes());
            subjects.push(subject_from_text(&text, &p)?);
        }
        let Some(m) = &study.model else {
            return Err(invalid(StudyFileError::NoModel));
        };
        let p = relative_to(path, m);
        let text = read(&p).map_err(|source| LoadError::Model {
            path: p.clone(),
            source,
        })?;
        fingerprint.extend(text.bytes());
        let models = scenes
            .iter()
            .map(|s| model_from_text(&text, &p, s))
            .collect::<Result<Vec<_>, _>>()?;
        Self::new(study, path, scenes, subjects, models, fnv1a64(&fingerprint))
            .map_err(|e| invalid(e.into()))
    }

    /// A study from parts already loaded: `models` holds one bank per scene.
    pub fn new(
        study: Study,
        path: &Path,
        scenes: Vec<LoadedScene>,
        subjects: Vec<SubjectProfile>,
        models: Vec<ModelBank>,
        hash: u64,
    ) -> Result<Self, TrialError> {
        if models.len() != scenes.len() {
            return Err(TrialError::ModelCount {
                scenes: scenes.len(),
                models: models.len(),
            });
        }
        let features = scenes
            .iter()
            .zip(&models)
            .map(|(s, m)| FeatureExtractor::new(*m.features(), &s.targets))
            .collect::<Result<Vec<_>, _>>()?;
        let loaded = Self {
            study,
            path: path.to_path_buf(),
            scenes,
            subjects,
            models,
            features,
            hash,
        };
        loaded.study.plan(
            &loaded.target_labels(),
            &loaded.scene_names(),
            &loaded.subject_ids(),
        )?;
        Ok(loaded)
    }

    /// Every scene's target labels, in order.
    pub fn target_labels(&self) -> Vec<Vec<String>> {
        self.scenes
            .iter()
            .map(|s| s.targets.iter().map(|t| t.label.clone()).collect())
            .collect()
    }

    /// The study's trials, in id order (an error only for a study changed since it was
    /// loaded: [`LoadedStudy::new`] checks the plan).
    pub fn plan(&self) -> Result<Vec<TrialSpec>, StudyError> {
        self.study.plan(
            &self.target_labels(),
            &self.scene_names(),
            &self.subject_ids(),
        )
    }

    /// Every scene's name, in order (the simulated persons' seeds use it).
    pub fn scene_names(&self) -> Vec<String> {
        self.scenes.iter().map(|s| s.scene.name.clone()).collect()
    }

    /// Every subject's id, in order (the simulated persons' seeds use it).
    pub fn subject_ids(&self) -> Vec<String> {
        self.subjects.iter().map(|s| s.id.clone()).collect()
    }

    /// What the trial `spec` is, for its records.
    pub fn labels(&self, spec: &TrialSpec) -> TrialLabels {
        let subject = self.subjects.get(spec.subject);
        TrialLabels {
            trial_id: spec.id,
            subject: subject.map_or(String::new(), |s| s.id.clone()),
            skill: subject.map_or(Skill::Skilled, |s| s.skill),
            target: spec.target.clone(),
            mode: spec.mode,
            repetition: spec.repetition,
            seed: spec.seed,
            change_of_mind: spec.first_target.as_ref().map(|first| MindChange {
                first_target: first.clone(),
                at_s: self
                    .study
                    .change_of_mind
                    .as_ref()
                    .map_or(f64::INFINITY, |c| c.after_s),
            }),
        }
    }

    /// Everything the trials of scene `scene` share.
    pub fn setup(&self, scene: usize) -> Result<TrialSetup<'_>, TrialError> {
        let (Some(s), Some(features)) = (self.scenes.get(scene), self.features.get(scene)) else {
            return Err(TrialError::NoScene(scene));
        };
        Ok(TrialSetup {
            scene: &s.scene,
            urdf: &s.urdf_text,
            chain: &s.chain,
            targets: &s.targets,
            features,
            teleop: self.study.teleop,
            physics: self.study.physics,
            task: self.study.task,
            assist: self.study.assist,
        })
    }

    /// Runs the trial `spec` with its synthetic subject; the observer receives every tick.
    pub fn run_trial(
        &self,
        spec: &TrialSpec,
        observer: &mut dyn TrialObserver,
    ) -> Result<TrialRecord, TrialError> {
        self.run_trial_in(&self.setup(spec.scene)?, spec, observer)
    }

    /// [`LoadedStudy::run_trial`] in a setup of the trial's scene changed from
    /// [`LoadedStudy::setup`]'s (another task criterion, say).
    pub fn run_trial_in(
        &self,
        setup: &TrialSetup,
        spec: &TrialSpec,
        observer: &mut dyn TrialObserver,
    ) -> Result<TrialRecord, TrialError> {
        let subject = self
            .subjects
            .get(spec.subject)
            .ok_or(TrialError::NoSubject(spec.subject))?;
        let teleop = &self.study.teleop;
        let mapping = FrameMapping::new(teleop.frame)
            .with_scale(teleop.translation_scale, teleop.rotation_scale);
        let mut operator = SyntheticOperator::new(subject, &mapping, &teleop.omni, spec.seed)?;
        self.run_input_in(setup, spec, &self.labels(spec), &mut operator, observer)
    }

    /// Runs the trial `spec` with any source of master motion (a recording, say) in the
    /// subject's place, under `labels`.
    pub fn run_input(
        &self,
        spec: &TrialSpec,
        labels: &TrialLabels,
        input: &mut dyn InputSource,
        observer: &mut dyn TrialObserver,
    ) -> Result<TrialRecord, TrialError> {
        self.run_input_in(&self.setup(spec.scene)?, spec, labels, input, observer)
    }

    fn run_input_in(
        &self,
        setup: &TrialSetup,
        spec: &TrialSpec,
        labels: &TrialLabels,
        input: &mut dyn InputSource,
        observer: &mut dyn TrialObserver,
    ) -> Result<TrialRecord, TrialError> {
        let bank = self
            .models
            .get(spec.scene)
            .ok_or(TrialError::NoScene(spec.scene))?;
        if let (Some(first), None) = (&spec.first_target, &self.study.change_of_mind) {
            return Err(TrialError::NoChangeTime(first.clone()));
        }
        let mut recognizers = build_recognizers(bank, setup.scene, &self.study.recognizer)?;
        run_trial(setup, labels, input, &mut recognizers, observer)
    }
}

/// Reads a subject file.
pub fn load_subject(path: &Path) -> Result<SubjectProfile, LoadError> {
    let text = read(path).map_err(|source| LoadError::Subject {
        path: path.to_path_buf(),
        source,
    })?;
    subject_from_text(&text, path)
}

/// Reads a model file and checks it against a scene.
pub fn load_model(path: &Path, scene: &LoadedScene) -> Result<ModelBank, LoadError> {
    let text = read(path).map_err(|source| LoadError::Model {
        path: path.to_path_buf(),
        source,
    })?;
    model_from_text(&text, path, scene)
}

fn subject_from_text(text: &str, path: &Path) -> Result<SubjectProfile, LoadError> {
    SubjectProfile::from_toml_str(text).map_err(|e| LoadError::Subject {
        path: path.to_path_buf(),
        source: FileProblem::Invalid(e),
    })
}

fn model_from_text(text: &str, path: &Path, scene: &LoadedScene) -> Result<ModelBank, LoadError> {
    ModelBank::from_json_str_for_scene(text, &scene.scene).map_err(|source| LoadError::Model {
        path: path.to_path_buf(),
        source: FileProblem::Invalid(ModelMismatch {
            scene: scene.scene.name.clone(),
            source: Box::new(source),
        }),
    })
}
