//! How the recording relates to what the demonstrator commanded ([`RecordingReport`]), and where
//! the static error lies between the (object, grasp type) pairs ([`PairMeansReport`]).
use std::collections::BTreeMap;

use synergrasp_synergies::pca::pattern_rmse;
use synergrasp_synergies::{Dataset, NUM_CHANNELS, NUM_STEPS, Pattern, StaticConfig};

use crate::figures::{PairMeansReport, RecordingReport, RecordingType};
use crate::static_figures::{mean, type_name};

/// A touch reading above this (N) counts as contact in [`RecordingReport`].
pub const CONTACT_N: f64 = 0.3;

/// Sums over the grasps `idx`: (force on channels without a target, all force, loaded values in
/// contact, of them within 10 %).
fn recording_sums(ds: &Dataset, targets: &[Pattern], idx: &[usize]) -> (f64, f64, usize, usize) {
    let contact = (CONTACT_N / ds.max_force_n) as f32;
    let (mut off, mut all, mut touching, mut within) = (0.0, 0.0, 0, 0);
    for &i in idx {
        for (f, t) in ds.forces[i].iter().zip(&targets[i]) {
            for c in 0..NUM_CHANNELS {
                all += f[c] as f64;
                if t[c] == 0.0 {
                    off += f[c] as f64;
                } else if f[c] > contact {
                    touching += 1;
                    within += usize::from(((f[c] - t[c]) / t[c]).abs() < 0.10);
                }
            }
        }
    }
    (off, all, touching, within)
}

/// The recording's figures, `None` without targets.
pub fn recording_report(ds: &Dataset, cfg: &StaticConfig) -> Result<Option<RecordingReport>, String> {
    let Some(targets) = &ds.targets else { return Ok(None) };
    let ratio = |a: f64, b: f64| if b > 0.0 { a / b } else { 0.0 };
    let mut per_type = BTreeMap::new();
    // the totals are the sums of the types' sums (every grasp has one type)
    let (mut off, mut all, mut touching, mut within) = (0.0, 0.0, 0, 0);
    for feix in ds.grasp_types_present() {
        let idx = ds.indices_of_type(feix);
        let (o, a, t, w) = recording_sums(ds, targets, &idx);
        per_type.insert(type_name(feix), RecordingType { n: idx.len(), off_target_share: ratio(o, a), loaded_within_10pct: ratio(w as f64, t as f64) });
        (off, all, touching, within) = (off + o, all + a, touching + t, within + w);
    }
    let zeroed: Vec<Pattern> = ds
        .forces
        .iter()
        .zip(targets)
        .map(|(p, t)| std::array::from_fn(|s| std::array::from_fn(|c| if t[s][c] == 0.0 { 0.0 } else { p[s][c] })))
        .collect();
    let (rmse_pct_off_target_zeroed, _) = static_figures(&zeroed, cfg.k)?;
    let (rmse_pct_targets, components_95_targets) = static_figures(targets, cfg.k)?;
    Ok(Some(RecordingReport {
        off_target_share: ratio(off, all),
        loaded_within_10pct: ratio(within as f64, touching as f64),
        rmse_pct_off_target_zeroed,
        rmse_pct_targets,
        components_95_targets,
        per_type,
    }))
}

/// The static k reproduction RMSE (% of max force, the mean over patterns) and the components
/// for 95 % of the variance of `patterns`, a PCA fitted on them.
pub fn static_figures(patterns: &[Pattern], k: usize) -> Result<(f64, usize), String> {
    let pca = synergrasp_synergies::pca::Pca::fit(patterns.iter().flatten(), k).map_err(|e| e.to_string())?;
    // pattern_rmse is in units of max force, so x 100 is the percentage
    Ok((100.0 * mean(&patterns.iter().map(|p| pattern_rmse(p, &pca.reconstruct(p))).collect::<Vec<_>>()), pca.components_for(0.95)))
}

/// [`PairMeansReport`] of the data set.
pub fn pair_means_report(ds: &Dataset, k: usize) -> Result<PairMeansReport, String> {
    let mut pairs: BTreeMap<(u8, usize), Vec<usize>> = BTreeMap::new();
    for i in 0..ds.len() {
        pairs.entry((ds.grasp_type[i], ds.object_id[i])).or_default().push(i);
    }
    let mut means: Vec<Pattern> = ds.forces.clone();
    for idx in pairs.values() {
        let mut m = [[0.0f64; NUM_CHANNELS]; NUM_STEPS];
        for &i in idx {
            for (ms, fs) in m.iter_mut().zip(&ds.forces[i]) {
                for (a, &b) in ms.iter_mut().zip(fs) {
                    *a += b as f64 / idx.len() as f64;
                }
            }
        }
        for &i in idx {
            means[i] = m.map(|s| s.map(|v| v as f32));
        }
    }
    let frames = (ds.len() * NUM_STEPS) as f64;
    let mut mean_frame = [0.0f64; NUM_CHANNELS];
    for f in ds.forces.iter().flatten() {
        for (a, &b) in mean_frame.iter_mut().zip(f) {
            *a += b as f64 / frames;
        }
    }
    let (mut within, mut total) = (0.0f64, 0.0f64);
    for (p, m) in ds.forces.iter().zip(&means) {
        for (f, mf) in p.iter().zip(m) {
            for c in 0..NUM_CHANNELS {
                within += (f[c] as f64 - mf[c] as f64).powi(2);
                total += (f[c] as f64 - mean_frame[c]).powi(2);
            }
        }
    }
    let (rmse_pct, components_95) = static_figures(&means, k)?;
    Ok(PairMeansReport { pairs: pairs.len(), rmse_pct, components_95, within_pair_variance_share: if total > 0.0 { within / total } else { 0.0 } })
}
