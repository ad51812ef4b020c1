//! From an action in [-1, 1]^dim to 18 target forces: the action spaces of [`crate::GraspEnv`].
//!
//! Each space has coordinates v (dimension `dim`) that a decoder turns into a normalised force
//! frame f in 0..1 (x F_max newtons, F_max the models' largest force):
//! - `dynamic`: v = s in R^8, one step of the LSTM decoder (its state carried through the
//!   episode); `static`: v = s in R^k, f = mu + W_k^T s; `raw`: v = f.
//! - `absolute` mode: v = c + a * h, with c and h the centre and half width of the human-like
//!   region: the smallest box that holds E_g(t_i) +- 2 sd_g(t_i) for every fitted grasp type g and
//!   step i (static synergies beyond the model's k: c = 0, h = 3 sqrt(lambda_j)); raw: c = h = 0.5,
//!   so a = -1 is 0 N and a = 1 is F_max.
//! - `residual` mode: v = E_g(t_i) + r * a * sd_g(t_i), with E_g and sd_g the GMR mean and
//!   standard deviation (square root of the diagonal of Var_g) of the scenario's grasp type at
//!   step i, r = `residual_scale` (raw: E_g and Var_g of the static model mapped through W).
//!
//! Frames are clipped to 0..1 before scaling to newtons. Everything after construction is
//! allocation-free.

use synergrasp_synergies::dataset::step_time;
use synergrasp_synergies::dynamic::{DynamicDecoder, LATENT};
use synergrasp_synergies::{GRASP_TYPES, NUM_CHANNELS, NUM_GRASP_TYPES, NUM_STEPS, Pattern, Pca};

use crate::config::{ActionMode, ActionType, EnvConfig};
use crate::error::{EnvError, Result};
use crate::models::SynergyModels;

/// The human-like mean and standard deviation of one grasp type at the 46 steps, row-major
/// `[46][dim]`.
#[derive(Clone, Debug)]
struct Prior {
    mean: Vec<f64>,
    sd: Vec<f64>,
}

enum Decoder {
    Dynamic(Box<DynamicDecoder>),
    Static(Pca),
    Raw,
}

/// The action map of one environment.
pub struct ActionMap {
    kind: ActionType,
    mode: ActionMode,
    dim: usize,
    residual_scale: f64,
    max_force_n: f64,
    center: Vec<f64>,
    half: Vec<f64>,
    /// Per taxonomy index; `None` for a type the models were not fitted on.
    priors: Vec<Option<Prior>>,
    decoder: Decoder,
    scratch: Vec<f32>,
    /// The dynamic model, for encoding demonstrations (not on the hot path).
    models: std::sync::Arc<SynergyModels>,
}

impl ActionMap {
    /// The map of a configuration. `needed` lists the taxonomy indices of the grasp types the
    /// environment will use: in residual mode each must have a fitted prior.
    pub fn new(cfg: &EnvConfig, models: std::sync::Arc<SynergyModels>, needed: &[usize]) -> Result<ActionMap> {
        let st = &models.static_model;
        let max_force_n = st.max_force_n;
        let k_model = st.k();
        let (dim, decoder) = match cfg.action_type {
            ActionType::Dynamic => (LATENT, Decoder::Dynamic(Box::new(models.dynamic.decoder()))),
            ActionType::Static => {
                let pca = st.pca.with_k(cfg.synergies).map_err(|e| EnvError::InvalidValue { field: "synergies".into(), message: e.to_string() })?;
                (cfg.synergies, Decoder::Static(pca))
            }
            ActionType::Raw => (NUM_CHANNELS, Decoder::Raw),
        };
        let times: Vec<f64> = (0..NUM_STEPS).map(step_time).collect();
        let mut priors: Vec<Option<Prior>> = vec![None; NUM_GRASP_TYPES];
        for g in GRASP_TYPES.iter() {
            let prior = match cfg.action_type {
                ActionType::Dynamic => models.temporal.type_model(g.feix_id).ok().map(|m| {
                    let (mean, cov) = m.gmr.evaluate(&times);
                    Prior { mean, sd: diag_sd(&cov, LATENT) }
                }),
                ActionType::Static if cfg.synergies <= k_model => st.type_model(g.feix_id).ok().map(|m| {
                    let (mean, cov) = m.gmr.evaluate(&times);
                    let k = cfg.synergies;
                    let mean = (0..NUM_STEPS).flat_map(|i| mean[i * k_model..i * k_model + k].to_vec()).collect();
                    let sd = diag_sd(&cov, k_model);
                    let sd = (0..NUM_STEPS).flat_map(|i| sd[i * k_model..i * k_model + k].to_vec()).collect();
                    Prior { mean, sd }
                }),
                ActionType::Static => None,
                ActionType::Raw => st.type_model(g.feix_id).ok().map(|m| {
                    let (mean, cov) = m.gmr.evaluate(&times);
                    let w = st.pca.components();
                    let mut pm = Vec::with_capacity(NUM_STEPS * NUM_CHANNELS);
                    let mut psd = Vec::with_capacity(NUM_STEPS * NUM_CHANNELS);
                    let mut frame = [0.0f32; NUM_CHANNELS];
                    let s: Vec<f32> = Vec::with_capacity(k_model);
                    let mut s = s;
                    for i in 0..NUM_STEPS {
                        s.clear();
                        s.extend(mean[i * k_model..(i + 1) * k_model].iter().map(|&v| v as f32));
                        st.pca.decode_into(&s, &mut frame);
                        let c = &cov[i * k_model * k_model..(i + 1) * k_model * k_model];
                        for ch in 0..NUM_CHANNELS {
                            pm.push((frame[ch] as f64).clamp(0.0, 1.0));
                            let mut var = 0.0;
                            for a in 0..k_model {
                                for b in 0..k_model {
                                    var += w[a][ch] * c[a * k_model + b] * w[b][ch];
                                }
                            }
                            psd.push(var.max(0.0).sqrt());
                        }
                    }
                    Prior { mean: pm, sd: psd }
                }),
            };
            priors[g.index] = prior;
        }
        if cfg.action_mode == ActionMode::Residual {
            for &gi in needed {
                if priors[gi].is_none() {
                    let fitted: Vec<&str> = GRASP_TYPES.iter().filter(|g| priors[g.index].is_some()).map(|g| g.name).collect();
                    return Err(EnvError::InvalidValue {
                        field: "action_mode".into(),
                        message: format!(
                            "residual mode needs the human prior of grasp type '{}', which the {} model has no fit of (k = {}); fitted types: {}",
                            GRASP_TYPES[gi].name,
                            cfg.action_type,
                            k_model,
                            fitted.join(", ")
                        ),
                    });
                }
            }
        }
        let (center, half) = match cfg.action_type {
            ActionType::Raw => (vec![0.5; dim], vec![0.5; dim]),
            _ => {
                // the smallest box holding E_g(t_i) +- 2 sd_g(t_i) of every fitted type and step
                let (mut lo, mut hi) = (vec![f64::INFINITY; dim], vec![f64::NEG_INFINITY; dim]);
                for p in priors.iter().flatten() {
                    for (n, (m, sd)) in p.mean.iter().zip(&p.sd).enumerate() {
                        let j = n % dim;
                        lo[j] = lo[j].min(m - 2.0 * sd);
                        hi[j] = hi[j].max(m + 2.0 * sd);
                    }
                }
                let lambda = st.pca.variances();
                (0..dim)
                    .map(|j| {
                        if lo[j].is_finite() && hi[j] > lo[j] {
                            (0.5 * (lo[j] + hi[j]), 0.5 * (hi[j] - lo[j]))
                        } else {
                            // a static synergy beyond the model's k: +-3 sd of the data
                            (0.0, 3.0 * lambda[j].max(1e-12).sqrt())
                        }
                    })
                    .unzip()
            }
        };
        if priors.iter().all(Option::is_none) && cfg.action_type == ActionType::Dynamic {
            return Err(EnvError::Model { message: "the dynamic temporal model has no grasp types".into() });
        }
        Ok(ActionMap {
            kind: cfg.action_type,
            mode: cfg.action_mode,
            dim,
            residual_scale: cfg.residual_scale,
            max_force_n,
            center,
            half,
            priors,
            decoder,
            scratch: vec![0.0; dim],
            models,
        })
    }

    /// Dimension of the action.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// F_max: the force (N) that 1.0 of a normalised frame stands for.
    pub fn max_force_n(&self) -> f64 {
        self.max_force_n
    }

    /// Whether the grasp type (taxonomy index) has a human prior in this space.
    pub fn has_prior(&self, grasp_index: usize) -> bool {
        self.priors[grasp_index].is_some()
    }

    /// Starts an episode (the dynamic decoder's state to zero).
    pub fn reset(&mut self) {
        if let Decoder::Dynamic(d) = &mut self.decoder {
            d.reset();
        }
    }

    /// The space coordinate of action component `j` at step `i`.
    fn coordinate(&self, a: f64, grasp_index: usize, i: usize, j: usize) -> f64 {
        match self.mode {
            ActionMode::Absolute => self.center[j] + a * self.half[j],
            ActionMode::Residual => {
                let p = self.priors[grasp_index].as_ref().expect("checked at construction");
                p.mean[i * self.dim + j] + self.residual_scale * a * p.sd[i * self.dim + j]
            }
        }
    }

    /// Decodes the action at control step `step` (0..46) of an episode of grasp type
    /// `grasp_index` into target forces (N). `action` must have `dim` finite values (checked by
    /// the caller); values outside [-1, 1] are clipped.
    pub fn decode(&mut self, action: &[f32], grasp_index: usize, step: usize, out: &mut [f64; NUM_CHANNELS]) {
        let i = step.min(NUM_STEPS - 1);
        for j in 0..self.dim {
            let a = (action[j] as f64).clamp(-1.0, 1.0);
            self.scratch[j] = self.coordinate(a, grasp_index, i, j) as f32;
        }
        let mut frame = [0.0f32; NUM_CHANNELS];
        match &mut self.decoder {
            Decoder::Dynamic(d) => {
                let mut s = [0.0f32; LATENT];
                s.copy_from_slice(&self.scratch);
                d.step_into(&s, &mut frame);
            }
            Decoder::Static(pca) => pca.decode_into(&self.scratch, &mut frame),
            Decoder::Raw => frame.copy_from_slice(&self.scratch),
        }
        for c in 0..NUM_CHANNELS {
            out[c] = (frame[c] as f64).clamp(0.0, 1.0) * self.max_force_n;
        }
    }

    /// The action whose coordinates are `v` (clipped to [-1, 1]).
    fn action_of(&self, v: &[f64], grasp_index: usize, i: usize, out: &mut [f32]) {
        for j in 0..self.dim {
            let a = match self.mode {
                ActionMode::Absolute => (v[j] - self.center[j]) / self.half[j],
                ActionMode::Residual => {
                    let p = self.priors[grasp_index].as_ref().expect("checked at construction");
                    let sd = self.residual_scale * p.sd[i * self.dim + j];
                    if sd > 0.0 { (v[j] - p.mean[i * self.dim + j]) / sd } else { 0.0 }
                }
            };
            out[j] = a.clamp(-1.0, 1.0) as f32;
        }
    }

    /// The action that follows the grasp type's human-like mean E_g(t) at control step `step`
    /// (zero in residual mode); zeros where the type has no prior.
    pub fn prior_action(&self, grasp_index: usize, step: usize, out: &mut [f32]) {
        let i = step.min(NUM_STEPS - 1);
        match (&self.priors[grasp_index], self.mode) {
            (Some(p), ActionMode::Absolute) => {
                let v = &p.mean[i * self.dim..(i + 1) * self.dim];
                for j in 0..self.dim {
                    out[j] = ((v[j] - self.center[j]) / self.half[j]).clamp(-1.0, 1.0) as f32;
                }
            }
            _ => out[..self.dim].iter_mut().for_each(|v| *v = 0.0),
        }
    }

    /// A demonstration encoded into the space: the 46 actions, row-major `[46][dim]`, that
    /// replay it (clipped to [-1, 1]): static by the PCA, dynamic by the encoder's latent means,
    /// raw as the frames themselves.
    pub fn encode(&self, pattern: &Pattern, grasp_index: usize) -> Vec<f32> {
        let mut out = vec![0.0f32; NUM_STEPS * self.dim];
        let mut v = vec![0.0f64; self.dim];
        let latents = matches!(self.kind, ActionType::Dynamic).then(|| self.models.dynamic.encode_means(std::slice::from_ref(pattern)).remove(0));
        let mut s = vec![0.0f32; self.dim];
        for i in 0..NUM_STEPS {
            match (&self.decoder, &latents) {
                (Decoder::Dynamic(_), Some(l)) => v.iter_mut().zip(&l[i]).for_each(|(a, &b)| *a = b as f64),
                (Decoder::Static(pca), _) => {
                    pca.encode_into(&pattern[i], &mut s);
                    v.iter_mut().zip(&s).for_each(|(a, &b)| *a = b as f64);
                }
                _ => v.iter_mut().zip(&pattern[i]).for_each(|(a, &b)| *a = b as f64),
            }
            let mode_ok = self.mode == ActionMode::Absolute || self.priors[grasp_index].is_some();
            if mode_ok {
                self.action_of(&v, grasp_index, i, &mut out[i * self.dim..(i + 1) * self.dim]);
            }
        }
        out
    }
}

fn diag_sd(cov: &[f64], k: usize) -> Vec<f64> {
    cov.chunks_exact(k * k).flat_map(|c| (0..k).map(move |j| c[j * k + j].max(0.0).sqrt())).collect()
}
