//! The static synergy model: a PCA over all force frames and, per grasp type, a GMM over (t, s)
//! with its regression E_g(t), Var_g(t); reproduction and generation of force patterns.
//!
//! Time is normalised: step i of 46 is t_i = i / 45 ([`crate::dataset::step_time`]). A grasp type's
//! GMM is fitted to the points (t_i, s_i) of all its grasps, s_i = W_k (f_i - mu). Its seed is
//! `gmm.seed + feix_id`, so that each type's fit is reproducible on its own.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::channels::NUM_CHANNELS;
use crate::dataset::{Dataset, NUM_STEPS, Pattern, step_time};
use crate::error::{Result, SynergiesError};
use crate::gmm::{FitReport, Gmm, GmmConfig, Gmr, SampleConfig};
use crate::pca::{DEFAULT_K, Pca, pattern_rmse};
use crate::taxonomy::grasp_by_feix_id;

/// Settings of the static model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StaticConfig {
    /// Number of synergies k. Default 8 (the paper's).
    pub k: usize,
    /// The per-type GMM fit. Default [`GmmConfig::default`] (5 Gaussians).
    pub gmm: GmmConfig,
    /// Sampling of new patterns. Default [`SampleConfig::default`].
    pub sample: SampleConfig,
}

impl Default for StaticConfig {
    fn default() -> Self {
        StaticConfig { k: DEFAULT_K, gmm: GmmConfig::default(), sample: SampleConfig::default() }
    }
}

/// The model of one grasp type.
#[derive(Clone, Debug, PartialEq)]
pub struct GraspTypeModel {
    /// Feix id.
    pub feix_id: u8,
    /// Number of grasps fitted.
    pub num_grasps: usize,
    /// GMM over (t, s), dimension 1 + k.
    pub gmm: Gmm,
    /// Its regression of s on t.
    pub gmr: Gmr,
}

/// PCA + per-type GMMs.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticModel {
    /// The synergies.
    pub pca: Pca,
    /// The force in newtons that 1.0 stands for.
    pub max_force_n: f64,
    /// [`Dataset::content_hash`] of the data fitted.
    pub dataset_hash: String,
    /// Per grasp type present in the data, in the order of the taxonomy.
    pub types: Vec<GraspTypeModel>,
    /// The settings of the fit.
    pub config: StaticConfig,
}

/// The per-type fit reports of [`StaticModel::fit`].
pub type FitReports = Vec<(u8, FitReport)>;

impl StaticModel {
    /// Fits the PCA to all frames and a GMM to each grasp type present.
    pub fn fit(ds: &Dataset, cfg: &StaticConfig) -> Result<(StaticModel, FitReports)> {
        ds.validate()?;
        let pca = Pca::fit_dataset(ds, cfg.k)?;
        let mut types = Vec::new();
        let mut reports = Vec::new();
        for feix in ds.grasp_types_present() {
            let idx = ds.indices_of_type(feix);
            let data = type_points(&pca, ds, &idx);
            let gcfg = GmmConfig { seed: cfg.gmm.seed.wrapping_add(feix as u64), ..cfg.gmm.clone() };
            let name = grasp_by_feix_id(feix).map_or("?", |g| g.name);
            let (gmm, rep) = Gmm::fit(&data, 1 + cfg.k, &gcfg).map_err(|e| SynergiesError::Numerical {
                context: format!("GMM fit of grasp type {name} (Feix {feix}, {} grasps)", idx.len()),
                message: e.to_string(),
            })?;
            let gmr = gmm.regression()?;
            types.push(GraspTypeModel { feix_id: feix, num_grasps: idx.len(), gmm, gmr });
            reports.push((feix, rep));
        }
        Ok((StaticModel { pca, max_force_n: ds.max_force_n, dataset_hash: ds.content_hash(), types, config: cfg.clone() }, reports))
    }

    /// Number of synergies k.
    pub fn k(&self) -> usize {
        self.pca.k()
    }

    /// The model of a grasp type, by Feix id.
    pub fn type_model(&self, feix_id: u8) -> Result<&GraspTypeModel> {
        self.types.iter().find(|t| t.feix_id == feix_id).ok_or_else(|| {
            SynergiesError::invalid(
                "grasp type",
                format!(
                    "Feix id {feix_id} is not in the model; it has {}",
                    self.types.iter().map(|t| format!("{} ({})", t.feix_id, grasp_by_feix_id(t.feix_id).map_or("?", |g| g.name))).collect::<Vec<_>>().join(", ")
                ),
            )
        })
    }

    /// A pattern reproduced through the k synergies (encode, decode; not clipped).
    pub fn reproduce(&self, p: &Pattern) -> Pattern {
        self.pca.reconstruct(p)
    }

    /// Reproduction RMSE of one pattern over its 46 x 18 values, newtons.
    pub fn reproduction_rmse_n(&self, p: &Pattern) -> f64 {
        pattern_rmse(p, &self.reproduce(p)) * self.max_force_n
    }

    /// E_g(t_i) at the 46 steps, row-major `[46][k]` (synergy coordinates).
    pub fn mean_trajectory(&self, feix_id: u8) -> Result<Vec<f64>> {
        let m = self.type_model(feix_id)?;
        let times: Vec<f64> = (0..NUM_STEPS).map(step_time).collect();
        Ok(m.gmr.evaluate(&times).0)
    }

    /// The GMR mean pattern of a grasp type: E_g(t_i) decoded and clipped to 0..1.
    pub fn mean_pattern(&self, feix_id: u8) -> Result<Pattern> {
        let traj = self.mean_trajectory(feix_id)?;
        Ok(self.decode_clipped(&traj))
    }

    /// `n` new patterns of a grasp type, sampled within Var_g(t) ([`Gmr::sample`] with the model's
    /// [`SampleConfig`]), decoded and clipped to 0..1. Deterministic for a seed.
    pub fn generate(&self, feix_id: u8, n: usize, seed: u64) -> Result<Vec<Pattern>> {
        let m = self.type_model(feix_id)?;
        let times: Vec<f64> = (0..NUM_STEPS).map(step_time).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        Ok((0..n).map(|_| self.decode_clipped(&m.gmr.sample(&times, &self.config.sample, &mut rng))).collect())
    }

    /// Decodes a trajectory (row-major `[46][k]`, f64) and clips to 0..1.
    pub fn decode_clipped(&self, traj: &[f64]) -> Pattern {
        let k = self.k();
        let mut p = [[0.0f32; NUM_CHANNELS]; NUM_STEPS];
        let mut s = vec![0.0f32; k];
        for (i, f) in p.iter_mut().enumerate() {
            for a in 0..k {
                s[a] = traj[i * k + a] as f32;
            }
            self.pca.decode_into(&s, f);
            f.iter_mut().for_each(|v| *v = v.clamp(0.0, 1.0));
        }
        p
    }
}

/// The (t, s) points of the given grasps, row-major [n * 46, 1 + k].
fn type_points(pca: &Pca, ds: &Dataset, idx: &[usize]) -> Vec<f64> {
    let k = pca.k();
    let mut s = vec![0.0f32; k];
    let mut out = Vec::with_capacity(idx.len() * NUM_STEPS * (1 + k));
    for &i in idx {
        for (t, f) in ds.forces[i].iter().enumerate() {
            pca.encode_into(f, &mut s);
            out.push(step_time(t));
            out.extend(s.iter().map(|&v| v as f64));
        }
    }
    out
}
