//! The evaluation of synergrasp: the figures of the paper (Starke et al., "Temporal Force
//! Synergies in Human Grasping") computed on a demonstration data set, their plots, the speed
//! figures and `REPORT.md`. The command line (`synergrasp evaluate`, `bench`, `ablate`,
//! `reproduce`) and the Python bindings (`synergrasp.evaluation`) call these functions; what
//! they print or write is made here.
//!
//! # What it computes
//!
//! 1. [`evaluate()`] fits the static synergy model (PCA + per-type GMM/GMR, [`EvaluateConfig::k`]
//!    synergies) to a data set and, given one, checks and loads a dynamic model; it computes an
//!    [`EvaluationReport`], the JSON of `synergrasp evaluate --out`:
//!    - [`StaticReport`] (`static_figures`): reproduction error over all grasps, per grasp type
//!      and per (object, grasp type) pair, explained variance, grasp-type separation;
//!    - [`RecordingReport`] and [`PairMeansReport`] (`recording`): how the recorded forces
//!      relate to the commanded targets, and how much of the error lies between the pairs;
//!    - [`DynamicReport`] (`dynamic_figures`): the dynamic model's reconstruction error on its
//!      test split and all grasps, per type, separation;
//!    - [`GraspQualityReport`] ([`grasp_quality`]): the paper's Fig. 11, epsilon of the
//!      demonstrated against the decoded forces on the same final contacts;
//!    - [`ContactsReport`] ([`contacts`]): whether each grasp type's grasps carry the contacts
//!      the taxonomy requires, how much of the commanded pattern touches, and the force outside
//!      every sensor zone.
//! 2. [`Evaluation::save_plots`] draws the paper's Figs. 2, 3, 6-9 and 11 as PNG files
//!    ([`plots`]); [`evaluation_text`] is the summary `synergrasp evaluate` prints.
//! 3. [`bench::measure`] measures the environment's speed against raw MuJoCo ([`BenchReport`]).
//! 4. [`training_summary`] is the summary of a dynamic model's training; [`write_ablation`] writes the files of an ablation run (CSV, JSON, markdown, plots).
//! 5. [`report::write`] reads the results of a `synergrasp reproduce` folder into their typed
//!    structs ([`report::ReportInputs`]: a missing field is an error naming the file, a renamed
//!    one a compile error here) and writes `REPORT.md`; [`stages::run_stages`] runs the
//!    reproduction's stages, skipping those whose inputs have not changed.
//!
//! Every result is a serde struct that is written and read back as the same JSON (non-finite
//! floats, which JSON writes as `null`, read back as NaN).

mod ablation;
pub mod bench;
pub mod contacts;
mod dynamic_figures;
mod evaluate;
mod figures;
pub mod grasp_quality;
pub mod plots;
mod recording;
pub mod report;
pub mod stages;
mod static_figures;
mod summary;
mod training;

pub use ablation::write_ablation;
pub use bench::{BenchConfig, BenchReport};
pub use contacts::{ContactsReport, TypeContacts};
pub use evaluate::{EvaluateConfig, Evaluation, evaluate};
pub use figures::{DynamicReport, EvaluationReport, PairError, PairMeansReport, RecordingReport, RecordingType, StaticReport, TypeError};
pub use grasp_quality::GraspQualityReport;
pub use summary::{evaluation_text, grasp_quality_text};
pub use training::{TrainingSummary, training_summary};
