//! The markdown report (`report.md`): the study's design from the manifest, tables per mode and
//! subject, paired comparisons with 95% intervals and Wilcoxon p-values, and the results held
//! against the excerpt's findings (SPEC.md section 13), from the result files alone.
//!
//! The files: `inputs.rs` (what the report is drawn from), `phases.rs` (each trial's coarse
//! approach and fine positioning), `paired.rs` (paired comparisons and the pairing of trials),
//! `findings.rs` (the results held against the excerpt's findings), `mind.rs`
//! (trials in which the simulated person changes their mind), `format.rs` (how numbers are
//! written) and `text.rs` (the markdown itself).

mod findings;
mod format;
mod inputs;
mod mind;
mod paired;
mod phases;
mod text;

pub use findings::{assess_findings, Finding, Verdict};
pub use inputs::{modes_present, Figure, ReportInputs};
pub use paired::{pairs, Paired};
pub use phases::{phase_counts, PhaseCollector, PhaseCounts, FINE_PHASE_M};
pub use text::render;
