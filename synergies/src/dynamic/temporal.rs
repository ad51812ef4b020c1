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

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::{DynamicModel, LATENT, Latent, Work};
use crate::dataset::{Dataset, NUM_STEPS, Pattern, step_time};
use crate::error::{Result, SynergiesError};
use crate::gmm::{Gmm, GmmConfig, Gmr, SampleConfig, standard_normal};
use crate::taxonomy::grasp_by_feix_id;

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
        Ok(DynamicTemporal { types, sample: sample.clone() })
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
