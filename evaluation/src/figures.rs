//! The figures of the data-set evaluation, as typed results ([`EvaluationReport`] is the JSON
//! that `synergrasp evaluate --out` writes and `REPORT.md` is made from): the static synergy
//! model (PCA + per-type GMM/GMR) fitted to a data set, with PNG plots of the paper's Figs. 2, 3,
//! 8 and 9a; given a dynamic model (`--dynamic`, and its per-type models `--dynamic-temporal`),
//! also the dynamic model's figures and the plots of Figs. 6, 7, 8 (static vs dynamic) and 9b.
//!
//! JSON: `{"static": {"k", "rmse_n", "rmse_pct", "explained_variance": [18 ratios],
//! "cumulative_explained_variance": [18], "components_95", "num_grasps", "max_force_n",
//! "separation_accuracy", "dataset_hash", "per_type": {"<name>": {"n", "rmse_n", "rmse_pct"}},
//! "per_pair": {"<object>/<grasp name>": {"n", "rmse_n", "rmse_pct", "squared_error_share"}}},
//! "dynamic": {"latent", "epochs_trained", "rmse_n_test", "rmse_pct_test", "rmse_n_all",
//! "rmse_pct_all", "rmse_pct_test_pooled", "rmse_pct_all_pooled", "num_test", "num_grasps",
//! "max_force_n", "separation_accuracy", "dataset_hash", "tensors_sha256", "per_type": {..}}}`
//! (`dynamic` only with `--dynamic`), and `"grasp_quality"`: the paper's Fig. 11, epsilon of the
//! demonstrated vs the static- (and with `--dynamic`, dynamic-) decoded forces on the same final
//! contacts, exact and Simox mode, per type and overall (`{"num_grasps", "skipped", "variants",
//! "paper_simox", "simox_params", "simox_samples_per_part", "contact_set_changed",
//! "exact_mean_abs_diff", "overall": {"n", "exact": {"<variant>":
//! {"mean", "lo", "hi", "force_closure"}}, "simox": {..}}, "per_type": {"<name>": {..}}}`; see
//! [`crate::grasp_quality`]; only for a data set with `final_contacts` and `final_contact_channel`).
//!
//! A grasp's RMSE is taken over its 46 x 18 values in N (static: reproduction through the k
//! synergies; dynamic: reconstruction from the latent means, no noise; neither clipped); `rmse_n*`
//! is the mean over grasps (all grasps, or the test split recorded in the dynamic model);
//! pct = 100 rmse_n / max_force_n. `rmse_pct_*_pooled` is the RMSE over all values of the
//! split at once, the figure `synergrasp train-dynamic` prints: the root of the mean of the
//! grasps' squared RMSEs, so never below the mean over grasps. `per_type` is over all grasps of
//! each type; `per_pair` over those of each (object, grasp type) pair, with the pair's share of
//! the squared static error: where the error lies.
//!
//! For a data set with `targets` (the commanded forces), also `"recording": {"off_target_share",
//! "loaded_within_10pct", "rmse_pct_off_target_zeroed", "per_type": {"<name>": {"n",
//! "off_target_share", "loaded_within_10pct"}}}`: how much of the recorded force lands on
//! channels without a target, how often a loaded channel in contact is within 10 % of its target,
//! and the static error the data set would have without the untargeted force (see
//! [`RecordingReport`]), and the commanded targets' own static error (`"rmse_pct_targets"`,
//! `"components_95_targets"`).
//!
//! `"pair_means": {"pairs", "rmse_pct", "components_95", "within_pair_variance_share"}`: the
//! static k error and the components for 95 % of the data set with every grasp replaced by the
//! mean pattern of its (object, grasp type) pair, and the share of the variance that lies
//! within the pairs (see [`PairMeansReport`]): how much of the error comes from the pairs' mean
//! patterns differing, how much from the grasps of one pair differing.
//!
//! Plots of Fig. 11: `fig11_grasp_quality_simox.png` and `fig11b_grasp_quality_exact.png`.
//!
//! `separation_accuracy`: leave-one-out nearest-centroid accuracy of the grasp type from the
//! final state ([`synergrasp_synergies::metrics::separation_accuracy`]): static, the final
//! frame's k synergies; dynamic, the final latent mean. The dynamic model was trained with a
//! contrastive loss on the type labels of its training grasps, so its leave-one-out figure scores
//! mostly its own training data: the held-out figures are `dynamic.separation_accuracy_test`
//! (its test split) against `static.separation_accuracy_test` (unsupervised synergies, the same
//! test grasps) and `static.separation_accuracy_lda_test` (a supervised static baseline: LDA on
//! the static synergies with the same labels; [`synergrasp_synergies::metrics::lda_accuracy`]).
//!
//! Also in `static`: `rmse_n_by_k` / `rmse_pct_by_k` (k = 1..=12) and `rmse_n_leave_object_out`
//! / `rmse_pct_leave_object_out` (each grasp reproduced by a PCA fitted without its object: how
//! the synergies carry over to an object they were not fitted on).
use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::contacts::ContactsReport;
use crate::grasp_quality::GraspQualityReport;

/// Reproduction error of one grasp type.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TypeError {
    /// Grasps of the type.
    pub n: usize,
    /// Mean over its grasps of the grasp RMSE, N.
    pub rmse_n: f64,
    /// 100 rmse_n / max_force_n.
    pub rmse_pct: f64,
}

/// Reproduction error of one (object, grasp type) pair.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairError {
    /// Grasps of the pair.
    pub n: usize,
    /// Mean over its grasps of the grasp RMSE, N.
    pub rmse_n: f64,
    /// 100 rmse_n / max_force_n.
    pub rmse_pct: f64,
    /// Share of the data set's squared reproduction error (summed over all grasps, steps and
    /// channels) that falls on the pair's grasps: where the error lies.
    pub squared_error_share: f64,
}

/// The static model's figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StaticReport {
    /// Number of synergies.
    pub k: usize,
    /// Mean grasp RMSE, N.
    pub rmse_n: f64,
    /// 100 rmse_n / max_force_n.
    pub rmse_pct: f64,
    /// Explained variance ratio of each of the 18 components.
    pub explained_variance: Vec<f64>,
    /// Cumulative explained variance.
    pub cumulative_explained_variance: Vec<f64>,
    /// Components needed for 95 % explained variance.
    pub components_95: usize,
    /// Grasps in the data set.
    pub num_grasps: usize,
    /// max_force_n of the data set.
    pub max_force_n: f64,
    /// Leave-one-out nearest-centroid accuracy of the grasp type from the final frame's k
    /// synergies.
    pub separation_accuracy: f64,
    /// [`synergrasp_synergies::Dataset::content_hash`] of the data set.
    pub dataset_hash: String,
    /// Per grasp type, keyed by taxonomy name (sorted by name).
    pub per_type: BTreeMap<String, TypeError>,
    /// Per (object, grasp type) pair, keyed `"<object>/<grasp type>"` (sorted; an object id
    /// outside `synergrasp list objects` is named `object_<id>`).
    pub per_pair: BTreeMap<String, PairError>,
    /// Mean grasp RMSE (N) with k = 1..=12 synergies (index k - 1), the PCA fitted to all grasps.
    #[serde(default)]
    pub rmse_n_by_k: Vec<f64>,
    /// 100 rmse_n_by_k / max_force_n.
    #[serde(default)]
    pub rmse_pct_by_k: Vec<f64>,
    /// Mean grasp RMSE (N) with k synergies, each grasp reproduced by a PCA fitted without its
    /// object's grasps (leave one object out); None with one object.
    #[serde(default)]
    pub rmse_n_leave_object_out: Option<f64>,
    /// 100 rmse_n_leave_object_out / max_force_n.
    #[serde(default)]
    pub rmse_pct_leave_object_out: Option<f64>,
    /// Test grasps of the held-out separation figures (the dynamic model's test split, or the
    /// default stratified 80/10/10 split).
    #[serde(default)]
    pub separation_num_test: usize,
    /// Nearest-centroid accuracy of the grasp type on the test grasps, from the final frame's k
    /// synergies of a PCA fitted to the training and validation grasps, centroids from those
    /// (unsupervised synergies; held out).
    #[serde(default)]
    pub separation_accuracy_test: Option<f64>,
    /// The supervised static baseline: linear discriminant analysis of the same final-frame
    /// synergies, trained on the training and validation grasps' types, scored on the test grasps.
    #[serde(default)]
    pub separation_accuracy_lda_test: Option<f64>,
}

/// The dynamic model's figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DynamicReport {
    /// Dimension of the dynamic synergy space.
    pub latent: usize,
    /// Epochs the model was trained.
    pub epochs_trained: usize,
    /// Mean grasp RMSE over the model's test split, N.
    pub rmse_n_test: f64,
    /// 100 rmse_n_test / max_force_n.
    pub rmse_pct_test: f64,
    /// Mean grasp RMSE over all grasps, N.
    pub rmse_n_all: f64,
    /// 100 rmse_n_all / max_force_n.
    pub rmse_pct_all: f64,
    /// RMSE over all values of the test split at once, % of max force (train-dynamic's figure).
    pub rmse_pct_test_pooled: f64,
    /// RMSE over all values of all grasps at once, % of max force.
    pub rmse_pct_all_pooled: f64,
    /// Grasps in the test split.
    pub num_test: usize,
    /// Grasps in the data set.
    pub num_grasps: usize,
    /// max_force_n of the data set.
    pub max_force_n: f64,
    /// Leave-one-out nearest-centroid accuracy of the grasp type from the final latent mean.
    pub separation_accuracy: f64,
    /// Nearest-centroid accuracy of the grasp type on the model's test grasps, centroids of the
    /// final latent means of its training and validation grasps (held out; the model was trained
    /// with the type labels on those).
    #[serde(default)]
    pub separation_accuracy_test: Option<f64>,
    /// [`synergrasp_synergies::Dataset::content_hash`] of the data set (the model's training data).
    pub dataset_hash: String,
    /// [`synergrasp_synergies::dynamic::DynamicModel::tensors_sha256`]: the weights evaluated.
    pub tensors_sha256: String,
    /// Per grasp type over all its grasps, keyed by taxonomy name (sorted by name).
    pub per_type: BTreeMap<String, TypeError>,
}

/// How the recorded forces relate to the commanded targets (data sets with `targets`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecordingReport {
    /// Share of the recorded force (summed over grasps, steps and channels) on channels whose
    /// target is zero at that step: phalanges pressed onto the object without being loaded.
    pub off_target_share: f64,
    /// Of the (grasp, step, loaded channel) values whose channel touches (above 0.3 N), the
    /// fraction within 10 % of its target.
    pub loaded_within_10pct: f64,
    /// The static k reproduction RMSE (the definition, % of max force) of the recorded
    /// forces with every channel without a target set to zero, a PCA fitted on them: what the
    /// static error would be if those phalanges carried nothing.
    pub rmse_pct_off_target_zeroed: f64,
    /// The static k error (% of max force) of the commanded targets themselves, a PCA fitted
    /// on them: what the demonstrator asked for compresses this well.
    pub rmse_pct_targets: f64,
    /// Components for 95 % of the targets' variance.
    pub components_95_targets: usize,
    /// Per grasp type (sorted by name): grasps, `off_target_share`, `loaded_within_10pct`.
    pub per_type: BTreeMap<String, RecordingType>,
}

/// The data set with every grasp replaced by the mean pattern of its (object, grasp type)
/// pair: the part of the static error that no within-pair consistency of the demonstrations
/// could remove.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairMeansReport {
    /// (object, grasp type) pairs in the data set.
    pub pairs: usize,
    /// Static k reproduction RMSE (% of max force) of the pair means, a PCA fitted on them.
    pub rmse_pct: f64,
    /// Components for 95 % of the pair means' variance.
    pub components_95: usize,
    /// Share of the data set's variance (the squared deviations of every frame from the mean
    /// frame) that lies between the grasps and their pair's mean pattern.
    pub within_pair_variance_share: f64,
}

/// [`RecordingReport`] of one grasp type.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecordingType {
    /// Grasps of the type.
    pub n: usize,
    /// See [`RecordingReport::off_target_share`].
    pub off_target_share: f64,
    /// See [`RecordingReport::loaded_within_10pct`].
    pub loaded_within_10pct: f64,
}

/// The whole evaluation: the JSON of `synergrasp evaluate --out` (sections without data are left
/// out: `recording` without targets, `dynamic` without a dynamic model, `grasp_quality` without
/// final contacts).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvaluationReport {
    /// The static model's figures.
    #[serde(rename = "static")]
    pub static_: StaticReport,
    /// How the recording relates to its commanded targets (data sets with `targets`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recording: Option<RecordingReport>,
    /// The data set's pair means.
    pub pair_means: PairMeansReport,
    /// The dynamic model's figures (with a dynamic model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dynamic: Option<DynamicReport>,
    /// The paper's Fig. 11 (data sets with final contacts).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grasp_quality: Option<GraspQualityReport>,
    /// Whether the grasps make the contacts their types require.
    pub contacts: ContactsReport,
}
