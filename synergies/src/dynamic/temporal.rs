//! The dynamic space over time, per grasp type: a GMM over (t, s) with its regression (as the static
//! model's), and generation from the pooled mean and variance of the type's latent sequences (the
//! paper's section V-B).
//!
//! Every grasp is encoded to its latent means mu_i and log-variances lv_i (i = 0..45). Per grasp
//! type g with grasps n = 1..N: the GMM is fitted to the points (t_i, mu_(n,i)); the pooled mean is
//! m_i = 1/N sum_n mu_(n,i) and the pooled variance, per latent dimension, the variance of the
//! mixture of the grasps' Gaussians N(mu_(n,i), exp(lv_(n,i))):
//! v_i = 1/N sum_n (exp(lv_(n,i)) + mu_(n,i)^2) - m_i^2. A new pattern decodes
//! s_i = m_i + sqrt(v_i) z_i with z_i an AR(1) sequence of standard normal vectors (the static
//! model's [`SampleConfig::correlation_time`]), step by step through the decoder, clipped to 0..1.
//!
//! # The file
//!
//! [`DynamicTemporal::save`] writes safetensors with float64 little-endian tensors, per grasp type
//! (Feix id `<feix>`):
//!
//! | name | shape | |
//! |---|---|---|
//! | `gmm.<feix>.weights` | `[K]` | the GMM over (t, s) |
//! | `gmm.<feix>.means` | `[K, 9]` | |
//! | `gmm.<feix>.covariances` | `[K, 9, 9]` | |
//! | `pooled.<feix>.mean` | `[46, 8]` | pooled mean m_i |
//! | `pooled.<feix>.var` | `[46, 8]` | pooled variance v_i |
//!
//! and the safetensors `__metadata__` key `synergrasp` holding a JSON [`TemporalHeader`]: format,
//! version, latent dimension, steps, the data set's hash, the identity of the dynamic model whose
//! latent space it lives in (the `tensors_sha256` of that model's file), the grasp types, the GMM
//! fit's and the sampling's settings and a checksum of the tensors. The regressions are rebuilt
//! from the GMMs on load ([`Gmm::from_parts`], [`Gmm::regression`]), so they are bitwise those of
//! the fit. A temporal model is only meaningful with its own dynamic model:
//! [`DynamicTemporal::check_matches`] (or [`DynamicTemporal::load_for`]) refuses another one.

use std::path::Path;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use safetensors::Dtype;
use safetensors::tensor::TensorView;
use serde::{Deserialize, Serialize};

use super::{DynamicModel, LATENT, Latent, Work};
use crate::dataset::{Dataset, NUM_STEPS, Pattern, step_time};
use crate::error::{Result, SynergiesError};
use crate::gmm::{Gmm, GmmConfig, Gmr, SampleConfig, standard_normal};
use crate::model_io::{
    HeaderGraspType, f64_le_bytes, load_model_file, read_f64_tensor, read_model_header, save_model_bytes, serialize_model, tensors_sha256,
};
use crate::taxonomy::grasp_by_feix_id;

/// The `format` of a dynamic temporal model file.
pub const TEMPORAL_FORMAT: &str = "synergrasp-dynamic-temporal";
/// The version written; files of other versions are refused.
pub const TEMPORAL_VERSION: u32 = 1;

/// The JSON header of a dynamic temporal model file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TemporalHeader {
    /// Always [`TEMPORAL_FORMAT`].
    pub format: String,
    /// [`TEMPORAL_VERSION`].
    pub version: u32,
    /// Dimension of the dynamic synergy space (8).
    pub latent: usize,
    /// Time steps of a pattern (46).
    pub num_steps: usize,
    /// [`crate::Dataset::content_hash`] of the data fitted (and the dynamic model's training data).
    pub dataset_hash: String,
    /// [`DynamicModel::tensors_sha256`] of the dynamic model whose latent space this is.
    pub dynamic_model_sha256: String,
    /// The grasp types, in the model's order.
    pub grasp_types: Vec<HeaderGraspType>,
    /// The GMM fit's settings.
    pub gmm: GmmConfig,
    /// The sampling's settings.
    pub sample: SampleConfig,
    /// SHA-256 (hex) over the tensors (name, length, bytes; by name).
    pub tensors_sha256: String,
}

/// One grasp type in the dynamic space.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicTypeModel {
    /// Feix id.
    pub feix_id: u8,
    /// Number of grasps.
    pub num_grasps: usize,
    /// GMM over (t, s), dimension 1 + 8.
    pub gmm: Gmm,
    /// Its regression of s on t.
    pub gmr: Gmr,
    /// Pooled mean m_i per step.
    pub pooled_mean: Vec<[f64; LATENT]>,
    /// Pooled variance v_i per step (per latent dimension).
    pub pooled_var: Vec<[f64; LATENT]>,
}

/// The per-type models of a data set in a dynamic model's space.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicTemporal {
    /// Per grasp type present, in the order of [`Dataset::grasp_types_present`].
    pub types: Vec<DynamicTypeModel>,
    /// Sampling of new patterns.
    pub sample: SampleConfig,
    /// The GMM fit's settings (type g used the seed `gmm.seed + feix id`).
    pub gmm: GmmConfig,
    /// [`Dataset::content_hash`] of the data fitted.
    pub dataset_hash: String,
    /// [`DynamicModel::tensors_sha256`] of the dynamic model it was fitted with.
    pub dynamic_model_sha256: String,
}

/// Latent means and log-variances `[46]` of each pattern.
pub fn encode_mean_logvar(model: &DynamicModel, patterns: &[Pattern]) -> Vec<(Vec<Latent>, Vec<Latent>)> {
    let mut out = Vec::with_capacity(patterns.len());
    for chunk in patterns.chunks(64) {
        let mut w = Work::<f32>::new(NUM_STEPS, chunk.len());
        for (bi, p) in chunk.iter().enumerate() {
            w.set_input(bi, p);
        }
        w.forward(&model.params, model.config.activation, false);
        for bi in 0..chunk.len() {
            let get = |v: &[f32]| -> Vec<Latent> {
                (0..NUM_STEPS)
                    .map(|t| {
                        let r = (t * chunk.len() + bi) * LATENT;
                        let mut s = [0.0; LATENT];
                        s.copy_from_slice(&v[r..r + LATENT]);
                        s
                    })
                    .collect()
            };
            out.push((get(w.mu()), get(w.logvar())));
        }
    }
    out
}

/// The final latent mean (step 45) of each pattern, row-major `[N, 8]` (for
/// [`crate::metrics::separation_accuracy`]).
pub fn final_latents(model: &DynamicModel, patterns: &[Pattern]) -> Vec<f64> {
    model.encode_means(patterns).iter().flat_map(|m| m[NUM_STEPS - 1].iter().map(|&v| v as f64).collect::<Vec<_>>()).collect()
}

impl DynamicTemporal {
    /// Fits every grasp type of `ds` (seed of type g: `gmm.seed + feix id`, as the static model's).
    /// `ds` should be the data set the dynamic model was trained on; the result records its hash
    /// and the model's identity ([`Self::check_matches`]).
    pub fn fit(model: &DynamicModel, ds: &Dataset, gmm: &GmmConfig, sample: &SampleConfig) -> Result<DynamicTemporal> {
        let enc = encode_mean_logvar(model, &ds.forces);
        let mut types = Vec::new();
        for feix in ds.grasp_types_present() {
            let idx = ds.indices_of_type(feix);
            let mut data = Vec::with_capacity(idx.len() * NUM_STEPS * (1 + LATENT));
            let mut sum = vec![[0.0f64; LATENT]; NUM_STEPS];
            let mut sum2 = vec![[0.0f64; LATENT]; NUM_STEPS];
            for &g in &idx {
                let (mu, lv) = &enc[g];
                for i in 0..NUM_STEPS {
                    data.push(step_time(i));
                    for k in 0..LATENT {
                        let m = mu[i][k] as f64;
                        data.push(m);
                        sum[i][k] += m;
                        sum2[i][k] += (lv[i][k] as f64).exp() + m * m;
                    }
                }
            }
            let n = idx.len() as f64;
            let pooled_mean: Vec<[f64; LATENT]> = sum.iter().map(|s| s.map(|v| v / n)).collect();
            let pooled_var: Vec<[f64; LATENT]> =
                sum2.iter().zip(&pooled_mean).map(|(s2, m)| std::array::from_fn(|k| (s2[k] / n - m[k] * m[k]).max(0.0))).collect();
            let gcfg = GmmConfig { seed: gmm.seed.wrapping_add(feix as u64), ..gmm.clone() };
            let name = grasp_by_feix_id(feix).map_or("?", |g| g.name);
            let (g, _) = Gmm::fit(&data, 1 + LATENT, &gcfg).map_err(|e| SynergiesError::Numerical {
                context: format!("dynamic-space GMM fit of grasp type {name} (Feix {feix}, {} grasps)", idx.len()),
                message: e.to_string(),
            })?;
            let gmr = g.regression()?;
            types.push(DynamicTypeModel { feix_id: feix, num_grasps: idx.len(), gmm: g, gmr, pooled_mean, pooled_var });
        }
        Ok(DynamicTemporal {
            types,
            sample: sample.clone(),
            gmm: gmm.clone(),
            dataset_hash: ds.content_hash(),
            dynamic_model_sha256: model.tensors_sha256(),
        })
    }

    /// The model of a grasp type.
    pub fn type_model(&self, feix_id: u8) -> Result<&DynamicTypeModel> {
        self.types.iter().find(|t| t.feix_id == feix_id).ok_or_else(|| {
            SynergiesError::invalid("grasp type", format!("Feix id {feix_id} is not fitted; fitted: {:?}", self.types.iter().map(|t| t.feix_id).collect::<Vec<_>>()))
        })
    }

    /// The GMR mean E_g(t_i) at the 46 steps.
    pub fn mean_trajectory(&self, feix_id: u8) -> Result<Vec<Latent>> {
        let m = self.type_model(feix_id)?;
        let times: Vec<f64> = (0..NUM_STEPS).map(step_time).collect();
        let (mean, _) = m.gmr.evaluate(&times);
        Ok(mean.chunks_exact(LATENT).map(|c| std::array::from_fn(|k| c[k] as f32)).collect())
    }

    /// `n` new patterns of a grasp type from its pooled mean and variance, deterministic for a seed.
    pub fn generate(&self, model: &DynamicModel, feix_id: u8, n: usize, seed: u64) -> Result<Vec<Pattern>> {
        let m = self.type_model(feix_id)?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut dec = model.decoder();
        let tau = self.sample.correlation_time;
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            dec.reset();
            let mut z = [0.0f64; LATENT];
            let mut p: Pattern = [[0.0; crate::NUM_CHANNELS]; NUM_STEPS];
            for i in 0..NUM_STEPS {
                let rho = if i == 0 {
                    0.0
                } else if tau.is_infinite() {
                    1.0
                } else if tau <= 0.0 {
                    0.0
                } else {
                    (-(step_time(i) - step_time(i - 1)) / tau).exp()
                };
                let innov = (1.0 - rho * rho).max(0.0).sqrt();
                let mut s = [0.0f32; LATENT];
                for k in 0..LATENT {
                    z[k] = rho * z[k] + innov * standard_normal(&mut rng);
                    s[k] = (m.pooled_mean[i][k] + self.sample.scale * m.pooled_var[i][k].sqrt() * z[k]) as f32;
                }
                let f = dec.step(&s);
                for c in 0..crate::NUM_CHANNELS {
                    p[i][c] = f[c].clamp(0.0, 1.0);
                }
            }
            out.push(p);
        }
        Ok(out)
    }
}

impl DynamicTemporal {
    /// Whether this was fitted in the latent space of `model`: the same weights (the model file's
    /// tensor checksum) and the same training data. An error says which differs and what to do.
    pub fn check_matches(&self, model: &DynamicModel) -> Result<()> {
        let sha = model.tensors_sha256();
        if sha != self.dynamic_model_sha256 {
            return Err(SynergiesError::invalid(
                "dynamic temporal model",
                format!(
                    "fitted in the latent space of the dynamic model with tensors_sha256 {}, but the dynamic model given has {sha} \
                     (trained on data set {}): use the temporal file written with that model (`synergrasp train-dynamic --save-temporal`)",
                    self.dynamic_model_sha256, model.dataset_hash
                ),
            ));
        }
        if model.dataset_hash != self.dataset_hash {
            return Err(SynergiesError::invalid(
                "dynamic temporal model",
                format!("fitted to data set {}, but its dynamic model was trained on data set {}", self.dataset_hash, model.dataset_hash),
            ));
        }
        Ok(())
    }

    /// The JSON header, without the tensors' checksum (filled in by [`Self::to_bytes`]).
    pub fn header(&self) -> TemporalHeader {
        TemporalHeader {
            format: TEMPORAL_FORMAT.into(),
            version: TEMPORAL_VERSION,
            latent: LATENT,
            num_steps: NUM_STEPS,
            dataset_hash: self.dataset_hash.clone(),
            dynamic_model_sha256: self.dynamic_model_sha256.clone(),
            grasp_types: self
                .types
                .iter()
                .map(|t| HeaderGraspType {
                    feix_id: t.feix_id,
                    name: grasp_by_feix_id(t.feix_id).map_or("?", |g| g.name).into(),
                    num_grasps: t.num_grasps,
                    num_components: t.gmm.num_components(),
                })
                .collect(),
            gmm: self.gmm.clone(),
            sample: self.sample.clone(),
            tensors_sha256: String::new(),
        }
    }

    /// The model as safetensors bytes. The sampling and fit settings must be finite (JSON has no
    /// infinity).
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let s = &self.sample;
        let g = &self.gmm;
        for (name, v) in [("sample.correlation_time", s.correlation_time), ("sample.scale", s.scale), ("gmm.tol", g.tol), ("gmm.reg_covar", g.reg_covar), ("gmm.reg_dof", g.reg_dof)] {
            if !v.is_finite() {
                return Err(SynergiesError::invalid(name, format!("{v} cannot be stored in the JSON header; use a finite value")));
            }
        }
        let mut owned: Vec<(String, Vec<usize>, Vec<u8>)> = Vec::with_capacity(5 * self.types.len());
        for t in &self.types {
            let (kc, d) = (t.gmm.num_components(), t.gmm.dim());
            if d != 1 + LATENT || t.pooled_mean.len() != NUM_STEPS || t.pooled_var.len() != NUM_STEPS {
                return Err(SynergiesError::invalid(
                    format!("dynamic temporal model of Feix id {}", t.feix_id),
                    format!("GMM of dim {d} and {} / {} pooled steps; expected dim {} and {NUM_STEPS} steps", t.pooled_mean.len(), t.pooled_var.len(), 1 + LATENT),
                ));
            }
            let f = t.feix_id;
            owned.push((format!("gmm.{f}.weights"), vec![kc], f64_le_bytes(t.gmm.weights())));
            owned.push((format!("gmm.{f}.means"), vec![kc, d], f64_le_bytes(t.gmm.means())));
            owned.push((format!("gmm.{f}.covariances"), vec![kc, d, d], f64_le_bytes(t.gmm.covariances())));
            owned.push((format!("pooled.{f}.mean"), vec![NUM_STEPS, LATENT], f64_le_bytes(t.pooled_mean.as_flattened())));
            owned.push((format!("pooled.{f}.var"), vec![NUM_STEPS, LATENT], f64_le_bytes(t.pooled_var.as_flattened())));
        }
        let mut header = self.header();
        header.tensors_sha256 = tensors_sha256(owned.iter().map(|(n, _, b)| (n.as_str(), b.as_slice())));
        let header = serde_json::to_string(&header).map_err(|e| SynergiesError::invalid("dynamic temporal header", e.to_string()))?;
        serialize_model(&owned, Dtype::F64, header)
    }

    /// Writes the model as a safetensors file.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        save_model_bytes(path.as_ref(), self.to_bytes()?)
    }

    /// Reads a model file; every error names the file. It does not check the pairing with a
    /// dynamic model: [`Self::load_for`] does.
    pub fn load(path: impl AsRef<Path>) -> Result<DynamicTemporal> {
        load_model_file(path.as_ref(), Self::from_bytes)
    }

    /// Reads a model file and checks that it belongs to `model` ([`Self::check_matches`]); every
    /// error names the file.
    pub fn load_for(path: impl AsRef<Path>, model: &DynamicModel) -> Result<DynamicTemporal> {
        let path = path.as_ref();
        let t = Self::load(path)?;
        t.check_matches(model).map_err(|e| SynergiesError::format(path, e.to_string()))?;
        Ok(t)
    }

    /// Parses safetensors bytes (errors name the file as `<bytes>`; [`Self::load`] puts the path in).
    pub fn from_bytes(b: &[u8]) -> Result<DynamicTemporal> {
        let ferr = |m: String| SynergiesError::format(Path::new("<bytes>"), m);
        // the format first, so that another synergrasp model file is named as such
        let (st, v): (_, serde_json::Value) = read_model_header(b)?;
        let (format, version) = (v.get("format").and_then(|f| f.as_str()).unwrap_or("?"), v.get("version").and_then(|f| f.as_u64()));
        if format != TEMPORAL_FORMAT || version != Some(TEMPORAL_VERSION as u64) {
            return Err(ferr(format!(
                "format {format} version {}; this build reads {TEMPORAL_FORMAT} version {TEMPORAL_VERSION} (written by `synergrasp train-dynamic --save-temporal`)",
                version.map_or("?".into(), |v| v.to_string())
            )));
        }
        let h: TemporalHeader = serde_json::from_value(v).map_err(|e| ferr(format!("bad JSON header: {e}")))?;
        if h.latent != LATENT || h.num_steps != NUM_STEPS {
            return Err(ferr(format!("latent dimension {} and {} steps; this build has {LATENT} and {NUM_STEPS}", h.latent, h.num_steps)));
        }
        let listed: Vec<(String, TensorView<'_>)> = st.tensors();
        let sum = tensors_sha256(listed.iter().map(|(n, t)| (n.as_str(), t.data())));
        if sum != h.tensors_sha256 {
            return Err(ferr(format!("tensor data checksum {sum} differs from the header's {}: the file is corrupt", h.tensors_sha256)));
        }
        if listed.len() != 5 * h.grasp_types.len() {
            return Err(ferr(format!("{} tensors for {} grasp types; a temporal model has 5 per type", listed.len(), h.grasp_types.len())));
        }
        let d = 1 + LATENT;
        let mut types: Vec<DynamicTypeModel> = Vec::with_capacity(h.grasp_types.len());
        for g in &h.grasp_types {
            let f = g.feix_id;
            if grasp_by_feix_id(f).is_none() {
                return Err(ferr(format!("grasp type with Feix id {f} is not in the taxonomy")));
            }
            if types.iter().any(|t| t.feix_id == f) {
                return Err(ferr(format!("grasp type with Feix id {f} is listed twice")));
            }
            if g.num_grasps == 0 {
                return Err(ferr(format!("grasp type with Feix id {f} has 0 grasps")));
            }
            let kc = g.num_components;
            let w = read_f64_tensor(&st, &format!("gmm.{f}.weights"), &[kc])?;
            let m = read_f64_tensor(&st, &format!("gmm.{f}.means"), &[kc, d])?;
            let c = read_f64_tensor(&st, &format!("gmm.{f}.covariances"), &[kc, d, d])?;
            let gmm = Gmm::from_parts(d, w, m, c).map_err(|e| ferr(format!("GMM of Feix id {f}: {e}")))?;
            let gmr = gmm.regression().map_err(|e| ferr(format!("GMR of Feix id {f}: {e}")))?;
            let rows = |name: String| -> Result<Vec<[f64; LATENT]>> {
                let v = read_f64_tensor(&st, &name, &[NUM_STEPS, LATENT])?;
                Ok(v.chunks_exact(LATENT).map(|c| std::array::from_fn(|k| c[k])).collect())
            };
            let pooled_mean = rows(format!("pooled.{f}.mean"))?;
            let pooled_var = rows(format!("pooled.{f}.var"))?;
            if pooled_var.iter().flatten().any(|&v| v < 0.0) {
                return Err(SynergiesError::Array {
                    path: Path::new("<bytes>").to_path_buf(),
                    array: format!("pooled.{f}.var"),
                    message: "holds a negative variance".into(),
                });
            }
            types.push(DynamicTypeModel { feix_id: f, num_grasps: g.num_grasps, gmm, gmr, pooled_mean, pooled_var });
        }
        Ok(DynamicTemporal { types, sample: h.sample, gmm: h.gmm, dataset_hash: h.dataset_hash, dynamic_model_sha256: h.dynamic_model_sha256 })
    }
}
