//! The static model's figures ([`StaticReport`]): reproduction error over all grasps, per grasp
//! type and per (object, grasp type) pair, explained variance, grasp-type separation.
use std::collections::BTreeMap;

use synergrasp_synergies::dynamic::Split;
use synergrasp_synergies::metrics::{held_out_accuracy, lda_accuracy, separation_accuracy};
use synergrasp_synergies::pca::{Pca, pattern_rmse};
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

/// The largest k of `rmse_n_by_k`.
pub const MAX_K_REPORTED: usize = 12;

/// RMSE (N) of grasp `i` reproduced through `pca`.
fn grasp_rmse_n(ds: &Dataset, pca: &Pca, i: usize) -> f64 {
    pattern_rmse(&ds.forces[i], &pca.reconstruct(&ds.forces[i])) * ds.max_force_n
}

/// A PCA with `k` synergies fitted to the frames of the grasps `fit`.
fn fit_on(ds: &Dataset, fit: &[usize], k: usize) -> Result<Pca, String> {
    Pca::fit(fit.iter().flat_map(|&i| ds.forces[i].iter()), k).map_err(|e| e.to_string())
}

/// The final frames' `k` synergy coordinates of every grasp, row-major `[N, k]`.
fn final_synergies(ds: &Dataset, pca: &Pca) -> Vec<f64> {
    let mut s = vec![0.0f32; pca.k()];
    ds.forces
        .iter()
        .flat_map(|p| {
            pca.encode_into(&p[NUM_STEPS - 1], &mut s);
            s.iter().map(|&v| v as f64).collect::<Vec<_>>()
        })
        .collect()
}

/// Each grasp reproduced by a PCA with `k` synergies fitted without its object's grasps: the
/// mean grasp RMSE (N), None with fewer than two objects.
fn leave_object_out_rmse_n(ds: &Dataset, k: usize) -> Result<Option<f64>, String> {
    let mut objects: Vec<usize> = ds.object_id.clone();
    objects.sort_unstable();
    objects.dedup();
    if objects.len() < 2 {
        return Ok(None);
    }
    let mut rmse = Vec::with_capacity(ds.len());
    for o in objects {
        let (held, rest): (Vec<usize>, Vec<usize>) = (0..ds.len()).partition(|&i| ds.object_id[i] == o);
        let pca = fit_on(ds, &rest, k)?;
        rmse.extend(held.iter().map(|&i| grasp_rmse_n(ds, &pca, i)));
    }
    Ok(Some(mean(&rmse)))
}

/// The static model's figures on `ds`; the held-out separation figures on `split`'s test grasps.
pub fn static_report(ds: &Dataset, model: &StaticModel, split: &Split) -> Result<StaticReport, String> {
    let rmse: Vec<f64> = ds.forces.iter().map(|p| model.reproduction_rmse_n(p)).collect();
    let k = model.k();
    let finals = final_synergies(ds, &model.pca);
    let rmse_n = mean(&rmse);
    let all: Vec<usize> = (0..ds.len()).collect();
    let full = fit_on(ds, &all, MAX_K_REPORTED)?;
    let rmse_n_by_k = (1..=MAX_K_REPORTED)
        .map(|kk| full.with_k(kk).map(|p| mean(&all.iter().map(|&i| grasp_rmse_n(ds, &p, i)).collect::<Vec<_>>())).map_err(|e| e.to_string()))
        .collect::<Result<Vec<_>, _>>()?;
    let leave_object_out = leave_object_out_rmse_n(ds, k)?;
    // held out: synergies and classifiers from the training and validation grasps only
    let fit: Vec<usize> = split.train.iter().chain(&split.val).copied().collect();
    let (sep_test, lda_test) = if split.test.is_empty() || fit.len() < 2 {
        (None, None)
    } else {
        let feats = final_synergies(ds, &fit_on(ds, &fit, k)?);
        (held_out_accuracy(&feats, k, &ds.grasp_type, &fit, &split.test).ok(), lda_accuracy(&feats, k, &ds.grasp_type, &fit, &split.test).ok())
    };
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
        rmse_pct_by_k: rmse_n_by_k.iter().map(|r| 100.0 * r / ds.max_force_n).collect(),
        rmse_n_by_k,
        rmse_n_leave_object_out: leave_object_out,
        rmse_pct_leave_object_out: leave_object_out.map(|r| 100.0 * r / ds.max_force_n),
        separation_num_test: split.test.len(),
        separation_accuracy_test: sep_test,
        separation_accuracy_lda_test: lda_test,
    })
}

#[cfg(test)]
mod tests {
    use synergrasp_synergies::{NUM_CHANNELS, StaticConfig};

    use super::*;

    /// Grasps of two types on two objects: type 9 presses channels 0..6, type 2 channels 6..12,
    /// object 0 at a level of 0.3 to 0.5, object 1 adds channels 12..18; rising over the window.
    fn data() -> Dataset {
        let mut ds = Dataset::new(30.0);
        for i in 0..40 {
            let (feix, object) = ([9u8, 2][i % 2], (i / 2) % 2);
            let level = 0.3 + 0.2 * ((i * 7) % 10) as f32 / 10.0;
            let mut p = [[0.0f32; NUM_CHANNELS]; NUM_STEPS];
            for (t, fr) in p.iter_mut().enumerate() {
                let rise = t as f32 / (NUM_STEPS - 1) as f32;
                for (c, v) in fr.iter_mut().enumerate() {
                    let on = if feix == 9 { c < 6 } else { (6..12).contains(&c) } || (object == 1 && c >= 12);
                    *v = if on { level * rise * (1.0 + 0.05 * ((c + i) % 3) as f32) } else { 0.0 };
                }
            }
            ds.forces.push(p);
            ds.grasp_type.push(feix);
            ds.object_id.push(object);
        }
        ds
    }

    #[test]
    fn held_out_figures_fall_with_k_miss_a_left_out_subspace_and_separate_distinct_types() {
        let ds = data();
        let (model, _) = StaticModel::fit(&ds, &StaticConfig { k: 4, ..StaticConfig::default() }).unwrap();
        let split = Split::stratified(&ds, 0.8, 0.1, 0).unwrap();
        let r = static_report(&ds, &model, &split).unwrap();
        assert_eq!(r.rmse_n_by_k.len(), MAX_K_REPORTED);
        assert!(r.rmse_n_by_k.windows(2).all(|w| w[1] <= w[0] + 1e-9), "{:?}", r.rmse_n_by_k);
        assert!((r.rmse_n_by_k[3] - r.rmse_n).abs() < 1e-6, "k = 4 from the 12-synergy fit is the model's: {} vs {}", r.rmse_n_by_k[3], r.rmse_n);
        assert!((r.rmse_pct_by_k[0] - 100.0 * r.rmse_n_by_k[0] / 30.0).abs() < 1e-9);
        // object 1's channels 12..18 vary in no grasp of object 0: left out, they are not reproduced
        let out = r.rmse_n_leave_object_out.unwrap();
        assert!(out > 2.0 * r.rmse_n, "leave-object-out {out} N vs in-sample {} N", r.rmse_n);
        assert_eq!(r.separation_num_test, split.test.len());
        assert_eq!(r.separation_accuracy_test, Some(1.0));
        assert_eq!(r.separation_accuracy_lda_test, Some(1.0));
    }
}
