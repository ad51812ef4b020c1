//! [`Mlp`]: a stable-baselines3 `MlpPolicy`'s deterministic actor, exported to safetensors by
//! `python -m synergrasp.export`, run with ndarray.
//!
//! # The file format (`synergrasp-mlp-v1`)
//! A safetensors file with f32 tensors
//! - `mlp.{i}.weight` `[out, in]` and `mlp.{i}.bias` `[out]` for the hidden layers i = 0, 1, ..
//!   (SB3's `mlp_extractor.policy_net`),
//! - `action.weight` `[action_dim, last]` and `action.bias` `[action_dim]` (SB3's `action_net`),
//! - optionally `obs_rms.mean` and `obs_rms.var` `[obs_dim]` (a `VecNormalize`'s statistics),
//!
//! and the metadata `format` = `synergrasp-mlp-v1`, `activation` = `tanh` | `relu`, and with
//! `obs_rms`: `obs_clip` and `obs_epsilon` (decimal numbers). The action is
//! `clip(W_a h_L + b_a, -1, 1)` with `h_0 = x`, `h_(i+1) = act(W_i h_i + b_i)` and x the observation,
//! normalised as `clip((obs - mean) / sqrt(var + eps), -clip, clip)` when `obs_rms` is there:
//! what SB3's `predict(obs, deterministic=True)` computes for a Box action space.

use std::path::Path;

use ndarray::{Array1, Array2};
use safetensors::SafeTensors;
use synergrasp_env::GraspEnv;

use crate::error::{PolicyError, Result};
use crate::policy::Policy;

/// The activation of the hidden layers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Activation {
    /// tanh (SB3's default for PPO and A2C).
    Tanh,
    /// max(0, x).
    Relu,
}

/// An exported MLP actor.
#[derive(Clone, Debug)]
pub struct Mlp {
    layers: Vec<(Array2<f32>, Array1<f32>)>,
    action: (Array2<f32>, Array1<f32>),
    activation: Activation,
    obs_rms: Option<(Array1<f32>, Array1<f32>, f32)>,
    name: String,
    x: Array1<f32>,
}

fn bad(path: &str, message: impl Into<String>) -> PolicyError {
    PolicyError::InvalidValue { field: format!("MLP file {path}"), message: message.into() }
}

impl Mlp {
    /// Loads a `synergrasp-mlp-v1` file.
    pub fn load(path: impl AsRef<Path>) -> Result<Mlp> {
        let p = path.as_ref();
        let bytes = std::fs::read(p).map_err(|e| bad(&p.display().to_string(), format!("cannot read it: {e}")))?;
        Self::from_bytes(&bytes, &p.display().to_string())
    }

    /// Parses a `synergrasp-mlp-v1` file's bytes (`origin` names it in errors).
    pub fn from_bytes(bytes: &[u8], origin: &str) -> Result<Mlp> {
        let (_, meta) = SafeTensors::read_metadata(bytes).map_err(|e| bad(origin, format!("not a safetensors file: {e}")))?;
        let meta = meta.metadata().clone().unwrap_or_default();
        if meta.get("format").map(String::as_str) != Some("synergrasp-mlp-v1") {
            return Err(bad(origin, format!("metadata `format` is {:?}, expected \"synergrasp-mlp-v1\"", meta.get("format"))));
        }
        let activation = match meta.get("activation").map(String::as_str) {
            Some("tanh") => Activation::Tanh,
            Some("relu") => Activation::Relu,
            other => return Err(bad(origin, format!("metadata `activation` is {other:?}; valid: \"tanh\", \"relu\""))),
        };
        let st = SafeTensors::deserialize(bytes).map_err(|e| bad(origin, e.to_string()))?;
        let tensor = |name: &str, rank: usize| -> Result<(Vec<usize>, Vec<f32>)> {
            let t = st.tensor(name).map_err(|_| bad(origin, format!("tensor `{name}` is missing")))?;
            if t.dtype() != safetensors::Dtype::F32 || t.shape().len() != rank {
                return Err(bad(origin, format!("tensor `{name}` must be f32 of rank {rank}, is {:?} {:?}", t.dtype(), t.shape())));
            }
            let v: Vec<f32> = t.data().chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
            if v.iter().any(|x| !x.is_finite()) {
                return Err(bad(origin, format!("tensor `{name}` has non-finite values")));
            }
            Ok((t.shape().to_vec(), v))
        };
        let dense = |prefix: &str| -> Result<(Array2<f32>, Array1<f32>)> {
            let (ws, w) = tensor(&format!("{prefix}.weight"), 2)?;
            let (bs, b) = tensor(&format!("{prefix}.bias"), 1)?;
            if bs[0] != ws[0] {
                return Err(bad(origin, format!("`{prefix}.bias` has {} values for {} outputs", bs[0], ws[0])));
            }
            Ok((Array2::from_shape_vec((ws[0], ws[1]), w).expect("shape checked"), Array1::from_vec(b)))
        };
        let mut layers = Vec::new();
        while st.tensor(&format!("mlp.{}.weight", layers.len())).is_ok() {
            layers.push(dense(&format!("mlp.{}", layers.len()))?);
        }
        let action = dense("action")?;
        let mut width = action.0.ncols();
        for (i, (w, _)) in layers.iter().enumerate().rev() {
            if w.nrows() != width {
                return Err(bad(origin, format!("layer mlp.{i} has {} outputs, the next layer takes {width}", w.nrows())));
            }
            width = w.ncols();
        }
        let obs_rms = if st.tensor("obs_rms.mean").is_ok() {
            let (_, mean) = tensor("obs_rms.mean", 1)?;
            let (_, var) = tensor("obs_rms.var", 1)?;
            let num = |k: &str| -> Result<f32> {
                meta.get(k).and_then(|v| v.parse().ok()).ok_or_else(|| bad(origin, format!("metadata `{k}` (a number) is missing")))
            };
            let (clip, eps) = (num("obs_clip")?, num("obs_epsilon")?);
            if !(clip.is_finite() && clip > 0.0) {
                return Err(bad(origin, format!("metadata `obs_clip` is {clip}; it must be a finite number > 0")));
            }
            if !(eps.is_finite() && eps >= 0.0) {
                return Err(bad(origin, format!("metadata `obs_epsilon` is {eps}; it must be a finite number >= 0")));
            }
            if let Some(i) = var.iter().position(|&v| v < 0.0 || v + eps <= 0.0) {
                return Err(bad(origin, format!("obs_rms.var[{i}] is {}; variances must be >= 0 (and var + obs_epsilon > 0)", var[i])));
            }
            if mean.len() != width || var.len() != width {
                return Err(bad(origin, format!("obs_rms has {} / {} values for {width} inputs", mean.len(), var.len())));
            }
            let scale = Array1::from_vec(var.iter().map(|v| 1.0 / (v + eps).sqrt()).collect());
            Some((Array1::from_vec(mean), scale, clip))
        } else {
            None
        };
        Ok(Mlp { layers, action, activation, obs_rms, name: format!("mlp:{origin}"), x: Array1::zeros(width) })
    }

    /// Inputs (observation length) and outputs (action length).
    pub fn dims(&self) -> (usize, usize) {
        (self.x.len(), self.action.0.nrows())
    }

    /// The deterministic action for an observation.
    pub fn predict(&mut self, obs: &[f32], action: &mut [f32]) -> Result<()> {
        let (n_in, n_out) = self.dims();
        if obs.len() != n_in || action.len() != n_out {
            return Err(PolicyError::InvalidValue {
                field: "MLP".into(),
                message: format!("the network maps {n_in} observation values to {n_out} action values; got {} and {}", obs.len(), action.len()),
            });
        }
        for (x, &o) in self.x.iter_mut().zip(obs) {
            *x = o;
        }
        if let Some((mean, scale, clip)) = &self.obs_rms {
            self.x = ((&self.x - mean) * scale).mapv(|v| v.clamp(-clip, *clip));
        }
        let mut h = self.x.clone();
        for (w, b) in &self.layers {
            h = w.dot(&h) + b;
            match self.activation {
                Activation::Tanh => h.mapv_inplace(f32::tanh),
                Activation::Relu => h.mapv_inplace(|v| v.max(0.0)),
            }
        }
        let a = self.action.0.dot(&h) + &self.action.1;
        for (o, v) in action.iter_mut().zip(a.iter()) {
            *o = v.clamp(-1.0, 1.0);
        }
        Ok(())
    }
}

impl Policy for Mlp {
    fn name(&self) -> String {
        self.name.clone()
    }
    fn reset(&mut self, env: &GraspEnv) -> Result<()> {
        let (n_in, n_out) = self.dims();
        if n_in != env.observation_dim() || n_out != env.action_dim() {
            return Err(PolicyError::InvalidValue {
                field: "MLP".into(),
                message: format!(
                    "the network maps {n_in} -> {n_out}, the environment has observations of {} and actions of {} (was it trained with another action_type?)",
                    env.observation_dim(),
                    env.action_dim()
                ),
            });
        }
        Ok(())
    }
    fn act(&mut self, _env: &GraspEnv, obs: &[f32], action: &mut [f32]) -> Result<()> {
        self.predict(obs, action)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fuzzer's findings (fuzz/regressions/mlp/): bad normalisation metadata was accepted.
    #[test]
    fn bad_normalisation_metadata_is_refused_naming_the_field() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/regressions/mlp");
        let mut seen = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let p = entry.unwrap().path();
            let e = Mlp::load(&p).expect_err(&format!("{} was accepted", p.display())).to_string();
            let field = if e.contains("obs_clip") { "obs_clip" } else if e.contains("obs_epsilon") { "obs_epsilon" } else { "obs_rms.var" };
            assert!(e.contains(field), "{}: {e}", p.display());
            seen += 1;
        }
        assert!(seen >= 6);
    }
}
