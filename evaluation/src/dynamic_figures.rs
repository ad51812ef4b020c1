//! The dynamic model's figures ([`DynamicReport`]): reconstruction error on its test split and
//! on all grasps, per grasp type, grasp-type separation of the final latent state.
use std::path::Path;

use synergrasp_synergies::dynamic::temporal::final_latents;
use synergrasp_synergies::dynamic::{DynamicModel, DynamicTemporal, LATENT};
use synergrasp_synergies::gmm::{GmmConfig, SampleConfig};
use synergrasp_synergies::metrics::{held_out_accuracy, separation_accuracy};
use synergrasp_synergies::pca::pattern_rmse;
use synergrasp_synergies::{Dataset, Pattern};

use crate::figures::DynamicReport;
use crate::static_figures::{mean, per_type};

/// The dynamic model at `path` and its per-type models (read from `temporal`, or without it fitted
/// here with the default settings, as `synergrasp train-dynamic` does), checked against the data
/// set `ds` (read from `data`, content hash `hash`) and each other: its test split indexes
/// that data set.
pub fn load_dynamic(path: &Path, temporal: Option<&Path>, ds: &Dataset, data: &Path, hash: &str) -> Result<(DynamicModel, DynamicTemporal), String> {
    let model = DynamicModel::load(path).map_err(|e| e.to_string())?;
    if model.dataset_hash != hash {
        return Err(format!(
            "{}: the dynamic model was trained on the data set with hash {}, but {} has hash {hash}; evaluate it on its own data set (its test split indexes that one)",
            path.display(),
            model.dataset_hash,
            data.display()
        ));
    }
    let n = model.split.train.len() + model.split.val.len() + model.split.test.len();
    if n != ds.len() || model.split.test.iter().any(|&i| i >= ds.len()) {
        return Err(format!("{}: its split covers {n} grasps, the data set has {}", path.display(), ds.len()));
    }
    let temporal = match temporal {
        Some(p) => DynamicTemporal::load_for(p, &model).map_err(|e| e.to_string())?,
        None => DynamicTemporal::fit(&model, ds, &GmmConfig::default(), &SampleConfig::default()).map_err(|e| e.to_string())?,
    };
    Ok((model, temporal))
}

/// The dynamic model's figures on `ds`.
pub fn dynamic_report(ds: &Dataset, model: &DynamicModel) -> Result<DynamicReport, String> {
    let rec = model.reconstruct(&ds.forces);
    let rmse: Vec<f64> = ds.forces.iter().zip(&rec).map(|(p, r)| pattern_rmse(p, r) * ds.max_force_n).collect();
    let test: Vec<f64> = model.split.test.iter().map(|&i| rmse[i]).collect();
    let test_patterns: Vec<Pattern> = model.split.test.iter().map(|&i| ds.forces[i]).collect();
    let (rmse_n_test, rmse_n_all) = (mean(&test), mean(&rmse));
    let latents = final_latents(model, &ds.forces);
    let sep = separation_accuracy(&latents, LATENT, &ds.grasp_type).map_err(|e| e.to_string())?;
    let fit: Vec<usize> = model.split.train.iter().chain(&model.split.val).copied().collect();
    let sep_test = held_out_accuracy(&latents, LATENT, &ds.grasp_type, &fit, &model.split.test).ok();
    Ok(DynamicReport {
        latent: LATENT,
        epochs_trained: model.epochs_trained,
        rmse_n_test,
        rmse_pct_test: 100.0 * rmse_n_test / ds.max_force_n,
        rmse_n_all,
        rmse_pct_all: 100.0 * rmse_n_all / ds.max_force_n,
        rmse_pct_test_pooled: 100.0 * model.reconstruction_rmse(&test_patterns),
        rmse_pct_all_pooled: 100.0 * model.reconstruction_rmse(&ds.forces),
        num_test: test.len(),
        num_grasps: ds.len(),
        max_force_n: ds.max_force_n,
        separation_accuracy: sep,
        separation_accuracy_test: sep_test,
        dataset_hash: model.dataset_hash.clone(),
        tensors_sha256: model.tensors_sha256(),
        per_type: per_type(ds, &rmse),
    })
}
