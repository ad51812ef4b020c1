//! The summary of a dynamic model's training (`synergrasp train-dynamic`, its `--save-json`):
//! the reconstruction RMSE per split and the grasp-type separation of the final latent state
//! against that of the final frame's static synergies.
use serde::{Deserialize, Serialize};
use synergrasp_policies::ablation::nan_if_null;
use synergrasp_synergies::dynamic::temporal::final_latents;
use synergrasp_synergies::dynamic::{DynamicModel, LATENT};
use synergrasp_synergies::metrics::separation_accuracy;
use synergrasp_synergies::{DEFAULT_K, Dataset, NUM_STEPS, Pca};

/// A trained dynamic model's figures on its data set (the fields in alphabetical order, as the
/// JSON has always listed them). RMSE: over all values of the split at once, `rmse_pct_*` in % of
/// the data set's max force, `rmse_n_*` in N.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs, reason = "the fields are the split's figures named in the struct's docs")]
pub struct TrainingSummary {
    /// [`Dataset::content_hash`] of the training data.
    pub dataset_hash: String,
    /// Epochs trained.
    pub epochs: usize,
    /// Grasps in the data set.
    pub grasps: usize,
    /// max_force_n of the data set.
    pub max_force_n: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub rmse_n_all: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub rmse_n_test: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub rmse_n_train: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub rmse_n_val: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub rmse_pct_all: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub rmse_pct_test: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub rmse_pct_train: f64,
    #[serde(deserialize_with = "nan_if_null")]
    pub rmse_pct_val: f64,
    /// Leave-one-out nearest-centroid accuracy of the grasp type from the final latent mean
    /// (left out where it cannot be computed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub separation_accuracy_dynamic: Option<f64>,
    /// The same from the final frame's static synergies (k = 8), for comparison.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub separation_accuracy_static: Option<f64>,
    /// Grasp types of the per-type models, when they were fitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temporal_grasp_types: Option<usize>,
    /// [`DynamicModel::tensors_sha256`]: the weights.
    pub tensors_sha256: String,
}

/// The summary of `model` on its data set `ds`; `temporal_grasp_types` is the number of grasp
/// types of its per-type models, when they were fitted.
pub fn training_summary(model: &DynamicModel, ds: &Dataset, temporal_grasp_types: Option<usize>) -> TrainingSummary {
    let pick = |idx: &[usize]| idx.iter().map(|&i| ds.forces[i]).collect::<Vec<_>>();
    let rmse = |set: &[synergrasp_synergies::Pattern]| model.reconstruction_rmse(set);
    let (train, val, test, all) = (rmse(&pick(&model.split.train)), rmse(&pick(&model.split.val)), rmse(&pick(&model.split.test)), rmse(&ds.forces));
    // grasp-type separation (leave-one-out nearest centroid) of the final latent state, against
    // that of the final frame's static synergies
    let (mut dynamic_sep, mut static_sep) = (None, None);
    let dynamic = separation_accuracy(&final_latents(model, &ds.forces), LATENT, &ds.grasp_type);
    if let (Ok(dynamic), Ok(pca)) = (dynamic, Pca::fit_dataset(ds, DEFAULT_K)) {
        let mut s = vec![0.0f32; DEFAULT_K];
        let feats: Vec<f64> = ds
            .forces
            .iter()
            .flat_map(|p| {
                pca.encode_into(&p[NUM_STEPS - 1], &mut s);
                s.iter().map(|&v| v as f64).collect::<Vec<_>>()
            })
            .collect();
        dynamic_sep = Some(dynamic);
        static_sep = separation_accuracy(&feats, DEFAULT_K, &ds.grasp_type).ok();
    }
    let f = ds.max_force_n;
    TrainingSummary {
        dataset_hash: model.dataset_hash.clone(),
        epochs: model.epochs_trained,
        grasps: ds.len(),
        max_force_n: f,
        rmse_n_all: all * f,
        rmse_n_test: test * f,
        rmse_n_train: train * f,
        rmse_n_val: val * f,
        rmse_pct_all: 100.0 * all,
        rmse_pct_test: 100.0 * test,
        rmse_pct_train: 100.0 * train,
        rmse_pct_val: 100.0 * val,
        separation_accuracy_dynamic: dynamic_sep,
        separation_accuracy_static: static_sep,
        temporal_grasp_types,
        tensors_sha256: model.tensors_sha256(),
    }
}
