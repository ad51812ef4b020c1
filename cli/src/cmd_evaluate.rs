//! `synergrasp evaluate`: fits the static synergy model (PCA + per-type GMM/GMR) to a data set
//! and reports its figures as JSON, with PNG plots of the paper's Figs. 2, 3, 8 and 9a; given a
//! dynamic model (`--dynamic`, and its per-type models `--dynamic-temporal`), also the dynamic
//! model's figures and the plots of Figs. 6, 7, 8 (static vs dynamic) and 9b.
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
//! final state ([`separation_accuracy`]): static, the final frame's k synergies; dynamic, the
//! final latent mean.
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use serde::Serialize;
use synergrasp_synergies::dynamic::temporal::final_latents;
use synergrasp_synergies::dynamic::{DynamicModel, DynamicTemporal, LATENT};
use synergrasp_synergies::gmm::{GmmConfig, SampleConfig};
use synergrasp_synergies::metrics::separation_accuracy;
use synergrasp_synergies::pca::pattern_rmse;
use synergrasp_synergies::taxonomy::grasp_by_feix_id;
use synergrasp_synergies::{Dataset, NUM_CHANNELS, NUM_STEPS, Pattern, StaticConfig, StaticModel};

use crate::grasp_quality::GraspQualityReport;

/// Arguments of `synergrasp evaluate`.
#[derive(clap::Args, Debug)]
pub struct EvaluateArgs {
    /// The data set (.npz).
    #[arg(long)]
    pub data: PathBuf,
    /// Output: the figures as JSON, written to this file.
    #[arg(long)]
    pub out: PathBuf,
    /// Also write PNG plots into this folder (created).
    #[arg(long)]
    pub save_plots: Option<PathBuf>,
    /// Also write the fitted static model (safetensors) to this file.
    #[arg(long)]
    pub save_static_model: Option<PathBuf>,
    /// Overwrite existing output files (and write into a non-empty plots folder).
    #[arg(long)]
    pub force: bool,
    /// Number of static synergies.
    #[arg(long, default_value_t = 8)]
    pub k: usize,
    /// Seed of the GMM fits and of the generated patterns.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Also evaluate this dynamic model (`synergrasp train-dynamic --out`): adds the JSON section
    /// `dynamic` (reconstruction RMSE on its test split and on all grasps, per type, grasp-type
    /// separation) and the plots of Figs. 6, 7, 8b and 9b. It must have been trained on --data
    /// (the data set hashes are compared): its test split indexes that data set.
    #[arg(long)]
    pub dynamic: Option<PathBuf>,
    /// The dynamic model's per-type models (`synergrasp train-dynamic --save-temporal`); they must
    /// belong to --dynamic. Without it they are fitted here with the default settings, as
    /// train-dynamic does.
    #[arg(long, requires = "dynamic")]
    pub dynamic_temporal: Option<PathBuf>,
}

/// Reproduction error of one grasp type.
#[derive(Clone, Debug, Serialize)]
pub struct TypeError {
    /// Grasps of the type.
    pub n: usize,
    /// Mean over its grasps of the grasp RMSE, N.
    pub rmse_n: f64,
    /// 100 rmse_n / max_force_n.
    pub rmse_pct: f64,
}

/// Reproduction error of one (object, grasp type) pair.
#[derive(Clone, Debug, Serialize)]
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
#[derive(Clone, Debug, Serialize)]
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
    /// [`Dataset::content_hash`] of the data set.
    pub dataset_hash: String,
    /// Per grasp type, keyed by taxonomy name (sorted by name).
    pub per_type: BTreeMap<String, TypeError>,
    /// Per (object, grasp type) pair, keyed `"<object>/<grasp type>"` (sorted; an object id
    /// outside `synergrasp list objects` is named `object_<id>`).
    pub per_pair: BTreeMap<String, PairError>,
}

/// The dynamic model's figures.
#[derive(Clone, Debug, Serialize)]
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
    /// [`Dataset::content_hash`] of the data set (the model's training data).
    pub dataset_hash: String,
    /// [`DynamicModel::tensors_sha256`]: the weights evaluated.
    pub tensors_sha256: String,
    /// Per grasp type over all its grasps, keyed by taxonomy name (sorted by name).
    pub per_type: BTreeMap<String, TypeError>,
}

/// How the recorded forces relate to the commanded targets (data sets with `targets`).
#[derive(Clone, Debug, Serialize)]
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
#[derive(Clone, Debug, Serialize)]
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
#[derive(Clone, Debug, Serialize)]
pub struct RecordingType {
    /// Grasps of the type.
    pub n: usize,
    /// See [`RecordingReport::off_target_share`].
    pub off_target_share: f64,
    /// See [`RecordingReport::loaded_within_10pct`].
    pub loaded_within_10pct: f64,
}

/// A touch reading above this (N) counts as contact in [`RecordingReport`].
const CONTACT_N: f64 = 0.3;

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
fn recording_report(ds: &Dataset, cfg: &StaticConfig) -> Result<Option<RecordingReport>, String> {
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
fn static_figures(patterns: &[Pattern], k: usize) -> Result<(f64, usize), String> {
    let pca = synergrasp_synergies::pca::Pca::fit(patterns.iter().flatten(), k).map_err(|e| e.to_string())?;
    // pattern_rmse is in units of max force, so x 100 is the percentage
    Ok((100.0 * mean(&patterns.iter().map(|p| pattern_rmse(p, &pca.reconstruct(p))).collect::<Vec<_>>()), pca.components_for(0.95)))
}

/// [`PairMeansReport`] of the data set.
fn pair_means_report(ds: &Dataset, k: usize) -> Result<PairMeansReport, String> {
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

#[derive(Serialize)]
struct Report {
    #[serde(rename = "static")]
    static_: StaticReport,
    #[serde(skip_serializing_if = "Option::is_none")]
    recording: Option<RecordingReport>,
    pair_means: PairMeansReport,
    #[serde(skip_serializing_if = "Option::is_none")]
    dynamic: Option<DynamicReport>,
    #[serde(skip_serializing_if = "Option::is_none")]
    grasp_quality: Option<GraspQualityReport>,
}

/// Runs the subcommand.
pub fn run(args: &EvaluateArgs) -> ExitCode {
    match evaluate(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("synergrasp evaluate: {e}");
            ExitCode::FAILURE
        }
    }
}

fn type_name(feix: u8) -> String {
    grasp_by_feix_id(feix).map_or_else(|| format!("feix_{feix}"), |g| g.name.to_string())
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// Per grasp type: the mean of `rmse_n` over its grasps.
fn per_type(ds: &Dataset, rmse_n: &[f64]) -> BTreeMap<String, TypeError> {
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
fn per_pair(ds: &Dataset, rmse_n: &[f64]) -> BTreeMap<String, PairError> {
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

fn print_per_type(per_type: &BTreeMap<String, TypeError>) {
    println!("{:<20} {:>4} {:>9} {:>8}", "grasp type", "n", "rmse_n", "rmse_%");
    for (name, t) in per_type {
        println!("{:<20} {:>4} {:>9.4} {:>8.3}", name, t.n, t.rmse_n, t.rmse_pct);
    }
}

/// The static model's figures on `ds`.
fn static_report(ds: &Dataset, model: &StaticModel) -> Result<StaticReport, String> {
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

/// The dynamic model and its per-type models, checked against the data set and each other.
fn load_dynamic(args: &EvaluateArgs, path: &Path, ds: &Dataset, hash: &str) -> Result<(DynamicModel, DynamicTemporal), String> {
    let model = DynamicModel::load(path).map_err(|e| e.to_string())?;
    if model.dataset_hash != hash {
        return Err(format!(
            "{}: the dynamic model was trained on the data set with hash {}, but {} has hash {hash}; evaluate it on its own data set (its test split indexes that one)",
            path.display(),
            model.dataset_hash,
            args.data.display()
        ));
    }
    let n = model.split.train.len() + model.split.val.len() + model.split.test.len();
    if n != ds.len() || model.split.test.iter().any(|&i| i >= ds.len()) {
        return Err(format!("{}: its split covers {n} grasps, the data set has {}", path.display(), ds.len()));
    }
    let temporal = match &args.dynamic_temporal {
        Some(p) => DynamicTemporal::load_for(p, &model).map_err(|e| e.to_string())?,
        None => {
            println!("no --dynamic-temporal: fitting the dynamic space's per-type models here (default settings)");
            DynamicTemporal::fit(&model, ds, &GmmConfig::default(), &SampleConfig::default()).map_err(|e| e.to_string())?
        }
    };
    Ok((model, temporal))
}

/// The dynamic model's figures on `ds`.
fn dynamic_report(ds: &Dataset, model: &DynamicModel) -> Result<DynamicReport, String> {
    let rec = model.reconstruct(&ds.forces);
    let rmse: Vec<f64> = ds.forces.iter().zip(&rec).map(|(p, r)| pattern_rmse(p, r) * ds.max_force_n).collect();
    let test: Vec<f64> = model.split.test.iter().map(|&i| rmse[i]).collect();
    let test_patterns: Vec<Pattern> = model.split.test.iter().map(|&i| ds.forces[i]).collect();
    let (rmse_n_test, rmse_n_all) = (mean(&test), mean(&rmse));
    let sep = separation_accuracy(&final_latents(model, &ds.forces), LATENT, &ds.grasp_type).map_err(|e| e.to_string())?;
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
        dataset_hash: model.dataset_hash.clone(),
        tensors_sha256: model.tensors_sha256(),
        per_type: per_type(ds, &rmse),
    })
}

fn evaluate(args: &EvaluateArgs) -> Result<(), String> {
    let ds = Dataset::load(&args.data).map_err(|e| e.to_string())?;
    let outputs = crate::output::Policy::new(args.force);
    outputs.file("--out", &args.out)?;
    outputs.maybe_file("--save-static-model", args.save_static_model.as_ref())?;
    if let Some(dir) = &args.save_plots {
        outputs.folder("--save-plots", dir)?;
    }
    let mut cfg = StaticConfig { k: args.k, ..StaticConfig::default() };
    cfg.gmm.seed = args.seed;
    let (model, _) = StaticModel::fit(&ds, &cfg).map_err(|e| e.to_string())?;
    // the dynamic files first: a mismatch is reported before anything is written
    let dynamic = match &args.dynamic {
        Some(p) => Some(load_dynamic(args, p, &ds, &model.dataset_hash)?),
        None => None,
    };
    let report = static_report(&ds, &model)?;
    println!(
        "static k = {}: reproduction RMSE {:.4} N = {:.3} % of max force {:.2} N; {} components for 95 % explained variance; separation accuracy {:.3}",
        report.k, report.rmse_n, report.rmse_pct, report.max_force_n, report.components_95, report.separation_accuracy
    );
    let cum: Vec<String> = report.cumulative_explained_variance.iter().map(|v| format!("{v:.4}")).collect();
    println!("cumulative explained variance: {}", cum.join(" "));
    print_per_type(&report.per_type);
    let mut worst: Vec<(&String, &PairError)> = report.per_pair.iter().collect();
    worst.sort_by(|a, b| b.1.squared_error_share.total_cmp(&a.1.squared_error_share));
    let worst: Vec<String> = worst.iter().take(5).map(|(k, p)| format!("{k} {:.1} %", 100.0 * p.squared_error_share)).collect();
    println!("pairs with the largest share of the squared error: {}", worst.join(", "));
    let recording = recording_report(&ds, &cfg)?;
    if let Some(r) = &recording {
        println!(
            "recording: {:.1} % of the recorded force on channels without a target; loaded channels in contact within 10 % of their target {:.1} % of the time; static k = {} RMSE with the untargeted channels zeroed {:.3} %",
            100.0 * r.off_target_share,
            100.0 * r.loaded_within_10pct,
            cfg.k,
            r.rmse_pct_off_target_zeroed
        );
        println!("commanded targets: static k = {} RMSE {:.3} %, {} components for 95 %", cfg.k, r.rmse_pct_targets, r.components_95_targets);
    }
    let pair_means = pair_means_report(&ds, cfg.k)?;
    println!(
        "pair means ({} (object, grasp type) pairs, each grasp replaced by its pair's mean pattern): static k = {} RMSE {:.3} %, {} components for 95 %; {:.1} % of the variance lies within the pairs",
        pair_means.pairs,
        cfg.k,
        pair_means.rmse_pct,
        pair_means.components_95,
        100.0 * pair_means.within_pair_variance_share
    );
    let dyn_report = match &dynamic {
        Some((m, _)) => {
            let d = dynamic_report(&ds, m)?;
            println!(
                "dynamic ({} epochs): reconstruction RMSE test {:.4} N = {:.3} % ({} grasps), all {:.4} N = {:.3} % (pooled over values: test {:.3} %, all {:.3} %); separation accuracy {:.3}",
                d.epochs_trained, d.rmse_n_test, d.rmse_pct_test, d.num_test, d.rmse_n_all, d.rmse_pct_all, d.rmse_pct_test_pooled, d.rmse_pct_all_pooled, d.separation_accuracy
            );
            print_per_type(&d.per_type);
            Some(d)
        }
        None => None,
    };
    // Fig. 11: the same final contacts with the demonstrated and the decoded forces
    let static_decoded: Vec<Pattern> = ds.forces.iter().map(|p| model.reproduce(p)).collect();
    let dynamic_decoded: Option<Vec<Pattern>> = dynamic.as_ref().map(|(m, _)| m.reconstruct(&ds.forces));
    let mut decoded: Vec<(&str, &[Pattern])> = vec![("static", &static_decoded)];
    if let Some(d) = &dynamic_decoded {
        decoded.push(("dynamic", d));
    }
    let quality = crate::grasp_quality::evaluate(&ds, &decoded)?;
    match &quality {
        Some(q) => crate::grasp_quality::print(q),
        None => println!(
            "grasp quality (Fig. 11) left out: {} has no final contacts with their channels (`final_contacts` and `final_contact_channel`; `synergrasp demos` records both)",
            args.data.display()
        ),
    }
    let json = serde_json::to_string_pretty(&Report { static_: report.clone(), recording: recording.clone(), pair_means, dynamic: dyn_report.clone(), grasp_quality: quality.clone() }).expect("plain values");
    std::fs::write(&args.out, json).map_err(|e| format!("cannot write {}: {e}", args.out.display()))?;
    if let Some(p) = &args.save_static_model {
        model.save(p).map_err(|e| e.to_string())?;
    }
    if let Some(dir) = &args.save_plots {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        plots::all(dir, &ds, &model, &report, args.seed)?;
        if let (Some((m, t)), Some(d)) = (&dynamic, &dyn_report) {
            plots::dynamic(dir, &ds, m, t, &report, d, args.seed)?;
        }
        if let Some(q) = &quality {
            plots::fig11(dir, q)?;
        }
    }
    Ok(())
}

/// Pattern helpers shared by the plots.
fn pattern_n(p: &Pattern, max_force_n: f64) -> [[f64; NUM_CHANNELS]; NUM_STEPS] {
    std::array::from_fn(|i| std::array::from_fn(|c| p[i][c] as f64 * max_force_n))
}

mod plots {
    //! The PNG plots (plotters, bitmap backend). Text needs a TrueType font: plotters' `ab_glyph`
    //! feature is given the first of `$SYNERGRASP_FONT` and the usual DejaVu Sans paths that
    //! exists; without one the plots are drawn without any text.
    use plotters::prelude::*;
    use synergrasp_synergies::CHANNELS;
    use synergrasp_synergies::Gmr;
    use synergrasp_synergies::dataset::step_time;

    use super::*;

    type Res = Result<(), String>;

    fn err<E: std::fmt::Display>(e: E) -> String {
        format!("plot: {e}")
    }

    /// Whether text can be drawn (a font is registered once, see [`crate::plot_font`]).
    fn font() -> bool {
        crate::plot_font()
    }

    const COLORS: [RGBColor; 3] = [RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(31, 119, 180)];
    const STATIC_COLOR: RGBColor = RGBColor(31, 119, 180);
    const DYNAMIC_COLOR: RGBColor = RGBColor(214, 39, 40);

    /// Writes the static model's plots into `dir`: Figs. 2, 3, 8 and 9a.
    pub fn all(dir: &Path, ds: &Dataset, model: &StaticModel, report: &StaticReport, seed: u64) -> Res {
        let text = font();
        fig2(&dir.join("fig2_synergy_trajectories.png"), ds, model, text)?;
        fig3(&dir.join("fig3_gmr_means.png"), model, text)?;
        fig8(&dir.join("fig8_reproduction_error.png"), report, text)?;
        fig9a(&dir.join("fig9a_palmar_pinch.png"), ds, model, seed, text)?;
        Ok(())
    }

    /// Writes the dynamic model's plots into `dir`: Figs. 6, 7, 8b (per-type error, static vs
    /// dynamic) and 9b.
    pub fn dynamic(dir: &Path, ds: &Dataset, model: &DynamicModel, temporal: &DynamicTemporal, st: &StaticReport, dy: &DynamicReport, seed: u64) -> Res {
        let text = font();
        fig6(&dir.join("fig6_dynamic_trajectories.png"), ds, model, temporal, text)?;
        fig7(&dir.join("fig7_dynamic_gmr_means.png"), temporal, text)?;
        fig8b(&dir.join("fig8b_reproduction_error_static_vs_dynamic.png"), st, dy, text)?;
        fig9b(&dir.join("fig9b_palmar_pinch_dynamic.png"), ds, model, temporal, seed, text)?;
        Ok(())
    }

    fn grid(n: usize) -> (usize, usize) {
        let cols = (n as f64).sqrt().ceil().max(1.0) as usize;
        (n.div_ceil(cols).max(1), cols)
    }

    type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>;

    /// A chart in `area` over t in 0..1 and y in `y`, with a caption when text is available.
    fn chart<'a, DB: DrawingBackend + 'a>(
        area: &'a DrawingArea<DB, plotters::coord::Shift>,
        caption: &str,
        x: std::ops::Range<f64>,
        y: std::ops::Range<f64>,
        text: bool,
        x_desc: &str,
        y_desc: &str,
    ) -> Result<Chart<'a, DB>, String> {
        let mut b = ChartBuilder::on(area);
        b.margin(8);
        if text {
            b.caption(caption, ("sans-serif", 16)).x_label_area_size(28).y_label_area_size(40);
        }
        let mut c = b.build_cartesian_2d(x, y).map_err(err)?;
        let mut m = c.configure_mesh();
        m.light_line_style(WHITE.mix(0.0));
        if text {
            m.x_desc(x_desc).y_desc(y_desc).x_labels(5).y_labels(5).label_style(("sans-serif", 11));
        } else {
            m.x_labels(0).y_labels(0);
        }
        m.draw().map_err(err)?;
        Ok(c)
    }

    fn range(vals: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
        let (lo, hi) = vals.fold((f64::MAX, f64::MIN), |(l, h), v| (l.min(v), h.max(v)));
        if lo > hi {
            return 0.0..1.0;
        }
        let pad = 0.05 * (hi - lo).max(1e-6);
        (lo - pad)..(hi + pad)
    }

    /// A GMR evaluated at the 46 steps: mean `[46][dim]` and the standard deviation of each
    /// output dimension.
    struct Band {
        mean: Vec<Vec<f64>>,
        sd: Vec<Vec<f64>>,
    }

    impl Band {
        fn of(gmr: &Gmr) -> Band {
            let times: Vec<f64> = (0..NUM_STEPS).map(step_time).collect();
            let (m, c) = gmr.evaluate(&times);
            let k = gmr.out_dim();
            Band {
                mean: (0..NUM_STEPS).map(|i| m[i * k..(i + 1) * k].to_vec()).collect(),
                sd: (0..NUM_STEPS).map(|i| (0..k).map(|a| c[i * k * k + a * k + a].max(0.0).sqrt()).collect()).collect(),
            }
        }
        /// mean + s sd of dimension a at step i.
        fn at(&self, i: usize, a: usize, s: f64) -> f64 {
            self.mean[i][a] + s * self.sd[i][a]
        }
        /// The values of the band edges of dimensions `0..n` at `sds` standard deviations.
        fn edges(&self, n: usize, sds: f64) -> impl Iterator<Item = f64> + '_ {
            (0..NUM_STEPS).flat_map(move |i| (0..n).flat_map(move |a| [self.at(i, a, -sds), self.at(i, a, sds)]))
        }
    }

    /// Draws the mean of dimension `a` with a filled band of +-`sds` standard deviations.
    fn draw_band<DB: DrawingBackend>(c: &mut Chart<'_, DB>, b: &Band, a: usize, sds: f64, color: RGBColor) -> Res {
        let upper = (0..NUM_STEPS).map(|i| (step_time(i), b.at(i, a, sds)));
        let lower = (0..NUM_STEPS).rev().map(|i| (step_time(i), b.at(i, a, -sds)));
        let poly: Vec<(f64, f64)> = upper.chain(lower).collect();
        c.draw_series(std::iter::once(Polygon::new(poly, color.mix(0.15).filled()))).map_err(err)?;
        c.draw_series(LineSeries::new((0..NUM_STEPS).map(|i| (step_time(i), b.mean[i][a])), color.stroke_width(2))).map_err(err)?;
        Ok(())
    }

    /// What [`trajectory_panels`] draws: every grasp's trajectory in the first `n3` coordinates
    /// over time (`traj[g][i][a]`), optionally each type's GMR mean +-1 sd (`bands`, in the order
    /// of the data set's types) and a red circle at the type's mean start point s(0) (`start`).
    struct Trajectories<'a> {
        traj: &'a [Vec<Vec<f64>>],
        n3: usize,
        bands: Option<&'a [Band]>,
        start: bool,
        y_desc: &'a str,
    }

    /// One panel per grasp type of [`Trajectories`].
    fn trajectory_panels(path: &Path, ds: &Dataset, p: &Trajectories<'_>, text: bool) -> Res {
        let types = ds.grasp_types_present();
        let (rows, cols) = grid(types.len());
        let root = BitMapBackend::new(path, (360 * cols as u32, 260 * rows as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let colors = &COLORS[..p.n3.min(COLORS.len())];
        let mut y = range(p.traj.iter().flat_map(|s| s.iter().flat_map(|f| f[..colors.len()].iter().copied())));
        if let Some(bands) = p.bands {
            let b = range(bands.iter().flat_map(|b| b.edges(colors.len(), 1.0)));
            y = y.start.min(b.start)..y.end.max(b.end);
        }
        for (ti, (area, &feix)) in root.split_evenly((rows, cols)).iter().zip(&types).enumerate() {
            let idx = ds.indices_of_type(feix);
            let mut c = chart(area, &format!("{} (n={})", type_name(feix), idx.len()), 0.0..1.0, y.clone(), text, "t", p.y_desc)?;
            for &i in &idx {
                for (a, color) in colors.iter().enumerate() {
                    let pts = p.traj[i].iter().enumerate().map(|(t, s)| (step_time(t), s[a]));
                    c.draw_series(LineSeries::new(pts, color.mix(0.35).stroke_width(1))).map_err(err)?;
                }
            }
            if let Some(b) = p.bands.and_then(|b| b.get(ti)) {
                for (a, color) in colors.iter().enumerate() {
                    draw_band(&mut c, b, a, 1.0, *color)?;
                }
            }
            if p.start {
                for a in 0..colors.len() {
                    let s0 = idx.iter().map(|&i| p.traj[i][0][a]).sum::<f64>() / idx.len().max(1) as f64;
                    c.draw_series(std::iter::once(Circle::new((0.0, s0), 5, COLORS[0].stroke_width(2)))).map_err(err)?;
                }
            }
        }
        root.present().map_err(err)
    }

    /// Fig. 2: each grasp's trajectory in the first three synergies over time, one panel per type.
    fn fig2(path: &Path, ds: &Dataset, model: &StaticModel, text: bool) -> Res {
        let k = model.k();
        let traj: Vec<Vec<Vec<f64>>> = ds
            .forces
            .iter()
            .map(|p| {
                let s = model.pca.encode_pattern(p);
                (0..NUM_STEPS).map(|i| s[i * k..(i + 1) * k].iter().map(|&v| v as f64).collect()).collect()
            })
            .collect();
        trajectory_panels(path, ds, &Trajectories { traj: &traj, n3: k.min(3), bands: None, start: false, y_desc: "s1 s2 s3" }, text)
    }

    /// Fig. 6: each grasp's trajectory in the first three dynamic synergies (latent means) over
    /// time, with its type's GMR mean +-1 sd and a red circle at the mean start s(0), one panel
    /// per type.
    fn fig6(path: &Path, ds: &Dataset, model: &DynamicModel, temporal: &DynamicTemporal, text: bool) -> Res {
        let traj: Vec<Vec<Vec<f64>>> =
            model.encode_means(&ds.forces).iter().map(|seq| seq.iter().map(|s| s.iter().map(|&v| v as f64).collect()).collect()).collect();
        // the bands in the order of the data set's types (the temporal model's order, checked)
        let bands: Vec<Band> = ds.grasp_types_present().iter().map(|&f| temporal.type_model(f).map(|t| Band::of(&t.gmr))).collect::<Result<_, _>>().map_err(err)?;
        trajectory_panels(path, ds, &Trajectories { traj: &traj, n3: LATENT.min(3), bands: Some(&bands), start: true, y_desc: "dynamic s1 s2 s3" }, text)
    }

    /// Fig. 3: GMR mean E_g(t) of the first three synergies with +-2 sd, one panel per type.
    fn fig3(path: &Path, model: &StaticModel, text: bool) -> Res {
        let (rows, cols) = grid(model.types.len());
        let root = BitMapBackend::new(path, (360 * cols as u32, 260 * rows as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let n3 = model.k().min(3);
        let bands: Vec<Band> = model.types.iter().map(|t| Band::of(&t.gmr)).collect();
        let y = range(bands.iter().flat_map(|b| b.edges(n3, 2.0)));
        for ((area, t), b) in root.split_evenly((rows, cols)).iter().zip(&model.types).zip(&bands) {
            let mut c = chart(area, &format!("{} GMR", type_name(t.feix_id)), 0.0..1.0, y.clone(), text, "t", "E(s1..s3)")?;
            for (a, color) in COLORS.iter().enumerate().take(n3) {
                draw_band(&mut c, b, a, 2.0, *color)?;
            }
        }
        root.present().map_err(err)
    }

    /// Fig. 7: the GMR means E_g(t) +-1 sd of all grasp types together, one panel per dynamic
    /// synergy (the first three): how the types separate in the dynamic space.
    fn fig7(path: &Path, temporal: &DynamicTemporal, text: bool) -> Res {
        let n3 = LATENT.min(3);
        let root = BitMapBackend::new(path, (420 * n3 as u32, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let bands: Vec<Band> = temporal.types.iter().map(|t| Band::of(&t.gmr)).collect();
        let y = range(bands.iter().flat_map(|b| b.edges(n3, 1.0)));
        for (a, area) in root.split_evenly((1, n3)).iter().enumerate() {
            let mut c = chart(area, &format!("dynamic s{} GMR by grasp type", a + 1), 0.0..1.0, y.clone(), text, "t", &format!("E(s{})", a + 1))?;
            for (ti, (t, b)) in temporal.types.iter().zip(&bands).enumerate() {
                let color = Palette99::pick(ti).to_rgba();
                let rgb = RGBColor(color.0, color.1, color.2);
                draw_band(&mut c, b, a, 1.0, rgb)?;
                if text && a == 0 {
                    // the legend entry: a line series of one point carries the label
                    c.draw_series(LineSeries::new(std::iter::once((0.0, b.mean[0][a])), rgb.stroke_width(2)))
                        .map_err(err)?
                        .label(type_name(t.feix_id))
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], rgb.stroke_width(2)));
                }
            }
            if text && a == 0 {
                c.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).label_font(("sans-serif", 10)).draw().map_err(err)?;
            }
        }
        root.present().map_err(err)
    }

    /// A bar chart on a segmented axis: per name one bar per series (side by side), and a
    /// horizontal line per series at its overall value.
    fn bars(path: &Path, caption: &str, y_desc: &str, names: &[&String], series: &[(&str, RGBColor, Vec<f64>, f64)], text: bool) -> Res {
        let width = 140 * names.len().max(8) as u32;
        let root = BitMapBackend::new(path, (width, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        // headroom above the tallest bar for the legend (upper right), so that it covers no bar
        let headroom = if text && series.len() > 1 { 1.4 } else { 1.15 };
        let ymax = series.iter().flat_map(|s| s.2.iter().copied().chain([s.3])).fold(1e-6, f64::max) * headroom;
        let n = names.len().max(1);
        let mut b = ChartBuilder::on(&root);
        b.margin(10);
        if text {
            b.caption(caption, ("sans-serif", 18)).x_label_area_size(40).y_label_area_size(50);
        }
        // a segmented 0..m has m + 1 segments
        let mut c = b.build_cartesian_2d((0..n - 1).into_segmented(), 0.0..ymax).map_err(err)?;
        let mut m = c.configure_mesh();
        m.disable_x_mesh();
        let lbl = |x: &SegmentValue<usize>| match x {
            SegmentValue::CenterOf(i) => names.get(*i).map_or(String::new(), |s| s.to_string()),
            _ => String::new(),
        };
        if text {
            m.x_labels(n)
                .x_label_formatter(&lbl)
                .x_label_style(("sans-serif", 10))
                .y_desc(y_desc)
                .label_style(("sans-serif", 11));
            m.draw().map_err(err)?;
        } else {
            m.x_labels(0).y_labels(0).draw().map_err(err)?;
        }
        // each segment is cut into equal slots, one per series, 8 px apart at the segment's edges
        let plot_px = width.saturating_sub(20 + if text { 50 } else { 0 }) as f64;
        let seg = plot_px / n as f64;
        let ns = series.len().max(1);
        let slot = (seg - 16.0) / ns as f64;
        for (si, (label, color, values, overall)) in series.iter().enumerate() {
            let (left, right) = (8.0 + si as f64 * slot, 8.0 + (ns - 1 - si) as f64 * slot);
            let color = *color;
            let drawn = c
                .draw_series(values.iter().enumerate().map(|(i, &v)| {
                    let mut r = Rectangle::new([(SegmentValue::Exact(i), 0.0), (SegmentValue::Exact(i + 1), v)], color.filled());
                    r.set_margin(0, 0, left as u32, right as u32);
                    r
                }))
                .map_err(err)?;
            if text && ns > 1 {
                drawn.label(*label).legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled()));
            }
            c.draw_series(std::iter::once(PathElement::new(vec![(SegmentValue::Exact(0), *overall), (SegmentValue::Last, *overall)], color.mix(0.8).stroke_width(2))))
                .map_err(err)?;
        }
        if text && ns > 1 {
            c.configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 12))
                .draw()
                .map_err(err)?;
        }
        root.present().map_err(err)
    }

    /// Fig. 8: reproduction error per grasp type, % of the max force.
    fn fig8(path: &Path, report: &StaticReport, text: bool) -> Res {
        let names: Vec<&String> = report.per_type.keys().collect();
        let caption = format!("static k={} reproduction error: {:.3} % of {:.1} N (all grasps)", report.k, report.rmse_pct, report.max_force_n);
        let values: Vec<f64> = report.per_type.values().map(|t| t.rmse_pct).collect();
        bars(path, &caption, "RMSE, % of max force", &names, &[("static", STATIC_COLOR, values, report.rmse_pct)], text)
    }

    /// Fig. 8b: reproduction error per grasp type, static and dynamic side by side (all grasps),
    /// lines at the overall values.
    fn fig8b(path: &Path, st: &StaticReport, dy: &DynamicReport, text: bool) -> Res {
        let names: Vec<&String> = st.per_type.keys().filter(|n| dy.per_type.contains_key(*n)).collect();
        let caption = format!(
            "reproduction error, all grasps: static k={} {:.3} %, dynamic {:.3} % (test split {:.3} %) of {:.1} N",
            st.k, st.rmse_pct, dy.rmse_pct_all, dy.rmse_pct_test, st.max_force_n
        );
        let s: Vec<f64> = names.iter().map(|n| st.per_type[*n].rmse_pct).collect();
        let d: Vec<f64> = names.iter().map(|n| dy.per_type[*n].rmse_pct).collect();
        bars(path, &caption, "RMSE, % of max force", &names, &[("static", STATIC_COLOR, s, st.rmse_pct), ("dynamic", DYNAMIC_COLOR, d, dy.rmse_pct_all)], text)
    }

    /// Fig. 11: epsilon of the demonstrated, static- and dynamic-decoded forces on the same final
    /// contacts per grasp type (bars) and over all grasps (lines), Simox mode
    /// (`fig11_grasp_quality_simox.png`, with the paper's values in the caption) and exact mode
    /// (`fig11b_grasp_quality_exact.png`).
    pub fn fig11(dir: &Path, q: &GraspQualityReport) -> Res {
        let text = font();
        let names: Vec<&String> = q.per_type.keys().collect();
        let colors = [("demonstrated", RGBColor(90, 90, 90)), ("static", STATIC_COLOR), ("dynamic", DYNAMIC_COLOR)];
        for (file, simox) in [("fig11_grasp_quality_simox.png", true), ("fig11b_grasp_quality_exact.png", false)] {
            let pick = |g: &crate::grasp_quality::Group| if simox { g.simox.clone() } else { g.exact.clone() };
            let overall = pick(&q.overall);
            let series: Vec<(&str, RGBColor, Vec<f64>, f64)> = colors
                .iter()
                .filter(|(v, _)| overall.contains_key(*v))
                .map(|&(v, color)| (v, color, q.per_type.values().map(|g| pick(g)[v].mean).collect(), overall[v].mean))
                .collect();
            let means: Vec<String> = series.iter().map(|s| if simox { format!("{} {:.3}", s.0, s.3) } else { format!("{} {:.4}", s.0, s.3) }).collect();
            let caption = if simox {
                format!("Fig. 11, Simox epsilon ({} grasps): {} (paper: demonstrated {:.3}, synergy {:.3})", q.num_grasps, means.join(", "), crate::grasp_quality::PAPER_DEMONSTRATED, crate::grasp_quality::PAPER_SYNERGY)
            } else {
                format!("Fig. 11, exact force-weighted epsilon ({} grasps, forces / F_max): {}", q.num_grasps, means.join(", "))
            };
            bars(&dir.join(file), &caption, if simox { "epsilon (Simox)" } else { "epsilon (exact, forces / F_max)" }, &names, &series, text)?;
        }
        Ok(())
    }

    /// The type of Fig. 9: palmar pinch (Feix 9), or the first type of `present` without one.
    fn fig9_type(present: &[u8]) -> Option<u8> {
        present.iter().copied().find(|&f| f == 9).or(present.first().copied())
    }

    /// Demonstrated (left) and generated (right) force patterns of one grasp type, per loaded
    /// channel (at most 6), in N, with the `mean` pattern in black.
    fn patterns(path: &Path, ds: &Dataset, feix: u8, generated: &[Pattern], mean: &Pattern, space: &str, text: bool) -> Res {
        let name = type_name(feix);
        let g = grasp_by_feix_id(feix);
        let channels: Vec<usize> = (0..NUM_CHANNELS).filter(|&c| g.is_none_or(|g| g.channels.contains(c))).collect();
        let demo: Vec<_> = ds.indices_of_type(feix).iter().map(|&i| pattern_n(&ds.forces[i], ds.max_force_n)).collect();
        let generated: Vec<_> = generated.iter().map(|p| pattern_n(p, ds.max_force_n)).collect();
        let mean = pattern_n(mean, ds.max_force_n);
        let ymax = demo.iter().chain(&generated).flat_map(|p| p.iter().flat_map(|r| channels.iter().map(move |&c| r[c]))).fold(1e-6, f64::max) * 1.05;
        let root = BitMapBackend::new(path, (1000, 240 * channels.len().clamp(1, 6) as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let shown = &channels[..channels.len().min(6)];
        let areas = root.split_evenly((shown.len().max(1), 2));
        for (r, &ch) in shown.iter().enumerate() {
            for (col, (label, pats)) in [("demonstrated", &demo), (space, &generated)].into_iter().enumerate() {
                let area = &areas[2 * r + col];
                let mut c = chart(area, &format!("{name} {label}: {}", CHANNELS[ch].name), 0.0..1.0, 0.0..ymax, text, "t", "N")?;
                for p in pats.iter() {
                    c.draw_series(LineSeries::new((0..NUM_STEPS).map(|i| (step_time(i), p[i][ch])), COLORS[2].mix(0.3))).map_err(err)?;
                }
                c.draw_series(LineSeries::new((0..NUM_STEPS).map(|i| (step_time(i), mean[i][ch])), BLACK.stroke_width(2))).map_err(err)?;
            }
        }
        root.present().map_err(err)
    }

    /// Fig. 9a: demonstrated and generated (static space) force patterns of a palmar pinch (or of
    /// the first type when the data has no palmar pinch); black: the decoded GMR mean.
    fn fig9a(path: &Path, ds: &Dataset, model: &StaticModel, seed: u64, text: bool) -> Res {
        let Some(feix) = fig9_type(&model.types.iter().map(|t| t.feix_id).collect::<Vec<_>>()) else { return Ok(()) };
        let n = ds.indices_of_type(feix).len().clamp(5, 30);
        let generated = model.generate(feix, n, seed).map_err(|e| e.to_string())?;
        let mean = model.mean_pattern(feix).map_err(|e| e.to_string())?;
        patterns(path, ds, feix, &generated, &mean, "generated", text)
    }

    /// Fig. 9b: the same for the dynamic space: patterns generated from the type's pooled mean and
    /// variance through the step decoder; black: the decoded GMR mean E_g(t), clipped to 0..1.
    fn fig9b(path: &Path, ds: &Dataset, model: &DynamicModel, temporal: &DynamicTemporal, seed: u64, text: bool) -> Res {
        let Some(feix) = fig9_type(&temporal.types.iter().map(|t| t.feix_id).collect::<Vec<_>>()) else { return Ok(()) };
        let n = ds.indices_of_type(feix).len().clamp(5, 30);
        let generated = temporal.generate(model, feix, n, seed).map_err(|e| e.to_string())?;
        let frames = model.decode(&[temporal.mean_trajectory(feix).map_err(|e| e.to_string())?]).remove(0);
        let mut mean: Pattern = [[0.0; NUM_CHANNELS]; NUM_STEPS];
        for (m, f) in mean.iter_mut().zip(&frames) {
            for c in 0..NUM_CHANNELS {
                m[c] = f[c].clamp(0.0, 1.0);
            }
        }
        patterns(path, ds, feix, &generated, &mean, "generated (dynamic)", text)
    }
}
