//! [`VecEnv`]: N environments stepped together from one call, in parallel (rayon), with
//! stable-baselines3's semantics: an environment whose episode ends is reset at once, its last
//! observation and info kept as the terminal ones, and the batch never needs a reset call after
//! the first.

use std::sync::Arc;

use rayon::prelude::*;

use crate::config::EnvConfig;
use crate::error::{EnvError, Result};
use crate::grasp_env::{GraspEnv, StepInfo, check_action};
use crate::models::SynergyModels;

/// What one environment of the batch reported in the last step.
#[derive(Clone, Debug)]
pub struct Slot {
    /// The reward.
    pub reward: f64,
    /// The episode ended by dropping the object.
    pub terminated: bool,
    /// The episode ended by time or instability.
    pub truncated: bool,
    /// The info of the step (for a finished episode: of its last step, before the reset).
    pub info: StepInfo,
    /// For a finished episode, its last observation (the batch's observation is the new
    /// episode's first); empty otherwise.
    pub terminal_observation: Vec<f32>,
}

/// A batch of [`GraspEnv`]s. Environment i is seeded seed + i, so it equals a single
/// environment seeded seed + i (and then reset without a seed after each episode).
pub struct VecEnv {
    envs: Vec<GraspEnv>,
    obs: Vec<f32>,
    slots: Vec<Slot>,
    started: bool,
}

impl VecEnv {
    /// `num_envs` environments of one configuration, sharing one copy of the synergy models.
    pub fn new(config: EnvConfig, num_envs: usize) -> Result<VecEnv> {
        config.validate()?;
        let models = SynergyModels::load(config.static_model.as_deref(), config.dynamic_model.as_deref(), config.dynamic_temporal.as_deref())?;
        Self::with_models(config, num_envs, models)
    }

    /// [`Self::new`] with given models.
    pub fn with_models(config: EnvConfig, num_envs: usize, models: Arc<SynergyModels>) -> Result<VecEnv> {
        if num_envs == 0 {
            return Err(EnvError::InvalidValue { field: "num_envs".into(), message: "must be at least 1".into() });
        }
        let first = GraspEnv::with_models(config.clone(), models.clone())?;
        let mut envs = vec![first];
        // the worlds' pre-shapes are computed per environment; in parallel
        let rest: Result<Vec<GraspEnv>> = (1..num_envs).into_par_iter().map(|_| GraspEnv::with_models(config.clone(), models.clone())).collect();
        envs.extend(rest?);
        let d = envs[0].observation_dim();
        let slot = Slot { reward: 0.0, terminated: false, truncated: false, info: *envs[0].info(), terminal_observation: Vec::with_capacity(d) };
        Ok(VecEnv { obs: vec![0.0; num_envs * d], slots: vec![slot; num_envs], envs, started: false })
    }

    /// Number of environments.
    pub fn num_envs(&self) -> usize {
        self.envs.len()
    }

    /// The environments (for their spaces and attributes).
    pub fn envs(&self) -> &[GraspEnv] {
        &self.envs
    }

    /// Mutable access to one environment (e.g. to reset it alone).
    pub fn env_mut(&mut self, i: usize) -> &mut GraspEnv {
        &mut self.envs[i]
    }

    /// The batch's observations, row-major `[num_envs, observation_dim]`.
    pub fn observations(&self) -> &[f32] {
        &self.obs
    }

    /// What each environment reported in the last step.
    pub fn slots(&self) -> &[Slot] {
        &self.slots
    }

    /// Resets every environment: with a seed, environment i is seeded seed + i.
    pub fn reset(&mut self, seed: Option<u64>) -> Result<&[f32]> {
        let d = self.envs[0].observation_dim();
        self.envs
            .par_iter_mut()
            .zip(self.obs.par_chunks_mut(d))
            .zip(self.slots.par_iter_mut())
            .enumerate()
            .try_for_each(|(i, ((env, obs), slot))| -> Result<()> {
                let o = env.reset(seed.map(|s| s.wrapping_add(i as u64)))?;
                obs.copy_from_slice(o);
                slot.info = *env.info();
                slot.terminal_observation.clear();
                (slot.reward, slot.terminated, slot.truncated) = (0.0, false, false);
                Ok(())
            })?;
        self.started = true;
        Ok(&self.obs)
    }

    /// Steps every environment with its action (row-major `[num_envs, action_dim]`). All actions
    /// are checked before any environment steps, so an error changes nothing. Finished episodes
    /// are reset (without a seed) before this returns.
    pub fn step(&mut self, actions: &[f32]) -> Result<()> {
        if !self.started {
            return Err(EnvError::NeedsReset { message: "step called before reset; call reset first".into() });
        }
        let (n, a) = (self.envs.len(), self.envs[0].action_dim());
        if actions.len() != n * a {
            return Err(EnvError::InvalidAction {
                message: format!("the batch of actions has {} values; {n} environments x {a} action values = {} are needed", actions.len(), n * a),
            });
        }
        for (i, chunk) in actions.chunks_exact(a).enumerate() {
            check_action(chunk, a, Some(i))?;
        }
        let d = self.envs[0].observation_dim();
        self.envs
            .par_iter_mut()
            .zip(self.obs.par_chunks_mut(d))
            .zip(self.slots.par_iter_mut())
            .zip(actions.par_chunks_exact(a))
            .try_for_each(|(((env, obs), slot), act)| -> Result<()> {
                let s = env.step(act)?;
                (slot.reward, slot.terminated, slot.truncated) = (s.reward, s.terminated, s.truncated);
                slot.info = *env.info();
                slot.terminal_observation.clear();
                if s.terminated || s.truncated {
                    slot.terminal_observation.extend_from_slice(env.observation());
                    obs.copy_from_slice(env.reset(None)?);
                } else {
                    obs.copy_from_slice(env.observation());
                }
                Ok(())
            })
    }
}
