//! The static model's figures ([`StaticReport`]): reproduction error over all grasps, per grasp
//! type and per (object, grasp type) pair, explained variance, grasp-type separation.
use std::collections::BTreeMap;

use synergrasp_synergies::metrics::separation_accuracy;
use synergrasp_synergies::taxonomy::grasp_by_feix_id;
use synergrasp_synergies::{Dataset, NUM_STEPS, StaticModel};

use crate::figures::{PairError, StaticReport, TypeError};

/// The taxonomy name of a Feix id (`feix_<id>` for one outside the taxonomy).
pub fn type_name(feix: u8) -> String {
    grasp_by_feix_id(feix).map_or_else(|| format!("feix_{feix}"), |g| g.name.to_string())
}

/// The mean of `v` (0 for no values).
pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// Per grasp type: the mean of `rmse_n` over its grasps.
pub fn per_type(ds: &Dataset, rmse_n: &[f64]) -> BTreeMap<String, TypeError> {
    let mut out = BTreeMap::new();
    for feix in ds.grasp_types_present() {
        let idx = ds.indices_of_type(feix);
        let r: Vec<f64> = idx.iter().map(|&i| rmse_n[i]).collect();
        let m = mean(&r);
        out.insert(type_name(feix), TypeError { n: idx.len(), rmse_n: m, rmse_pct: 100.0 * m / ds.max_force_n });
    }
    out
}

/// Per (object, grasp type) pair: the mean of `rmse_n` over its grasps and its share of the
/// summed squared error (every grasp has 46 x 18 values, so the shares of the grasps' squared
/// RMSEs are those of the squared errors).
pub fn per_pair(ds: &Dataset, rmse_n: &[f64]) -> BTreeMap<String, PairError> {
    let objects = synergrasp_env::objects::objects();
    let object_name = |id: usize| objects.get(id).map_or_else(|| format!("object_{id}"), |o| o.name.to_string());
    let mut pairs: BTreeMap<String, Vec<usize>> = BTreeMap::new();
    for i in 0..ds.len() {
        pairs.entry(format!("{}/{}", object_name(ds.object_id[i]), type_name(ds.grasp_type[i]))).or_default().push(i);
    }
    let total: f64 = rmse_n.iter().map(|r| r * r).sum();
    pairs
        .into_iter()
        .map(|(key, idx)| {
            let m = mean(&idx.iter().map(|&i| rmse_n[i]).collect::<Vec<_>>());
            let sq: f64 = idx.iter().map(|&i| rmse_n[i] * rmse_n[i]).sum();
            let share = if total > 0.0 { sq / total } else { 0.0 };
            (key, PairError { n: idx.len(), rmse_n: m, rmse_pct: 100.0 * m / ds.max_force_n, squared_error_share: share })
        })
        .collect()
}

/// The static model's figures on `ds`.
pub fn static_report(ds: &Dataset, model: &StaticModel) -> Result<StaticReport, String> {
    let rmse: Vec<f64> = ds.forces.iter().map(|p| model.reproduction_rmse_n(p)).collect();
    let k = model.k();
    let mut s = vec![0.0f32; k];
    let finals: Vec<f64> = ds
        .forces
        .iter()
        .flat_map(|p| {
            model.pca.encode_into(&p[NUM_STEPS - 1], &mut s);
            s.iter().map(|&v| v as f64).collect::<Vec<_>>()
        })
        .collect();
    let rmse_n = mean(&rmse);
    Ok(StaticReport {
        k,
        rmse_n,
        rmse_pct: 100.0 * rmse_n / ds.max_force_n,
        explained_variance: model.pca.explained_variance_ratio().to_vec(),
        cumulative_explained_variance: model.pca.cumulative_explained_variance().to_vec(),
        components_95: model.pca.components_for(0.95),
        num_grasps: ds.len(),
        max_force_n: ds.max_force_n,
        separation_accuracy: separation_accuracy(&finals, k, &ds.grasp_type).map_err(|e| e.to_string())?,
        dataset_hash: model.dataset_hash.clone(),
        per_type: per_type(ds, &rmse),
        per_pair: per_pair(ds, &rmse),
    })
}
