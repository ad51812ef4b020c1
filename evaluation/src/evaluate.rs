//! The evaluation of a data set as one call: [`evaluate`] fits the static model, loads (and
//! checks) the dynamic one, computes every figure of [`EvaluationReport`] and keeps the models
//! for the plots ([`Evaluation::save_plots`]).
use std::path::{Path, PathBuf};

use synergrasp_synergies::dynamic::{DynamicConfig, DynamicModel, DynamicTemporal, Split};
use synergrasp_synergies::{DEFAULT_K, Dataset, Pattern, StaticConfig, StaticModel};

use crate::contacts::contacts_report;
use crate::dynamic_figures::{dynamic_report, load_dynamic};
use crate::figures::EvaluationReport;
use crate::recording::{pair_means_report, recording_report};
use crate::static_figures::static_report;

/// What to evaluate besides the data set (the options of `synergrasp evaluate`).
#[derive(Clone, Debug)]
pub struct EvaluateConfig {
    /// Number of static synergies (default 8).
    pub k: usize,
    /// Seed of the GMM fits and of the generated patterns (default 0).
    pub seed: u64,
    /// A dynamic model to evaluate too (`synergrasp train-dynamic --out`); it must have been
    /// trained on the data set (the hashes are compared).
    pub dynamic: Option<PathBuf>,
    /// Its per-type models (`train-dynamic --save-temporal`); without them they are fitted with
    /// the default settings.
    pub dynamic_temporal: Option<PathBuf>,
}

impl Default for EvaluateConfig {
    fn default() -> Self {
        EvaluateConfig { k: DEFAULT_K, seed: 0, dynamic: None, dynamic_temporal: None }
    }
}

/// The figures with the models they were computed from.
pub struct Evaluation {
    /// The figures (the JSON of `synergrasp evaluate --out`).
    pub report: EvaluationReport,
    /// The fitted static model.
    pub static_model: StaticModel,
    /// The dynamic model and its per-type models, when one was evaluated.
    pub dynamic: Option<(DynamicModel, DynamicTemporal)>,
    /// The seed of the generated patterns (Figs. 9a, 9b).
    pub seed: u64,
}

/// Evaluates the data set `ds` (read from `data`, named in the errors): see [`EvaluationReport`].
pub fn evaluate(ds: &Dataset, data: &Path, cfg: &EvaluateConfig) -> Result<Evaluation, String> {
    let mut scfg = StaticConfig { k: cfg.k, ..StaticConfig::default() };
    scfg.gmm.seed = cfg.seed;
    let (model, _) = StaticModel::fit(ds, &scfg).map_err(|e| e.to_string())?;
    // the dynamic files first: a mismatch is reported before anything is computed
    let dynamic = match &cfg.dynamic {
        Some(p) => Some(load_dynamic(p, cfg.dynamic_temporal.as_deref(), ds, data, &model.dataset_hash)?),
        None => None,
    };
    // the held-out figures use the dynamic model's test split, or the one it would be trained with
    let split = match &dynamic {
        Some((m, _)) => m.split.clone(),
        None => {
            let d = DynamicConfig::default();
            Split::stratified(ds, d.train_fraction, d.val_fraction, d.split_seed).map_err(|e| e.to_string())?
        }
    };
    let static_ = static_report(ds, &model, &split)?;
    let recording = recording_report(ds, &scfg)?;
    let pair_means = pair_means_report(ds, scfg.k)?;
    let dynamic_fig = match &dynamic {
        Some((m, _)) => Some(dynamic_report(ds, m)?),
        None => None,
    };
    // Fig. 11: the same final contacts with the demonstrated and the decoded forces
    let static_decoded: Vec<Pattern> = ds.forces.iter().map(|p| model.reproduce(p)).collect();
    let dynamic_decoded: Option<Vec<Pattern>> = dynamic.as_ref().map(|(m, _)| m.reconstruct(&ds.forces));
    let mut decoded: Vec<(&str, &[Pattern])> = vec![("static", &static_decoded)];
    if let Some(d) = &dynamic_decoded {
        decoded.push(("dynamic", d));
    }
    let grasp_quality = crate::grasp_quality::evaluate(ds, &decoded)?;
    let contacts = contacts_report(ds);
    let report = EvaluationReport { static_, recording, pair_means, dynamic: dynamic_fig, grasp_quality, contacts };
    Ok(Evaluation { report, static_model: model, dynamic, seed: cfg.seed })
}

impl Evaluation {
    /// The figures as the JSON of `synergrasp evaluate --out` (pretty-printed).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.report).expect("plain values")
    }

    /// Writes the PNG plots into `dir` (created): Figs. 2, 3, 8 and 9a; with a dynamic model
    /// Figs. 6, 7, 8b and 9b; with final contacts Fig. 11 (see [`crate::plots`]).
    pub fn save_plots(&self, ds: &Dataset, dir: &Path) -> Result<(), String> {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let r = &self.report;
        crate::plots::static_plots(dir, ds, &self.static_model, &r.static_, self.seed)?;
        if let (Some((m, t)), Some(d)) = (&self.dynamic, &r.dynamic) {
            crate::plots::dynamic_plots(dir, ds, m, t, &r.static_, d, self.seed)?;
        }
        if let Some(q) = &r.grasp_quality {
            crate::plots::fig11(dir, q)?;
        }
        Ok(())
    }
}
