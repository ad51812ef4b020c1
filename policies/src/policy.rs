//! The [`Policy`] trait and the simple policies: [`Random`], [`HumanPrior`], [`Replay`].

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use synergrasp_env::GraspEnv;
use synergrasp_synergies::Dataset;

use crate::error::{PolicyError, Result};

/// A policy: observation (and, for scripted policies, the environment's scenario) -> action.
pub trait Policy: Send {
    /// A short name for reports.
    fn name(&self) -> String;
    /// Called after every `env.reset`.
    fn reset(&mut self, _env: &GraspEnv) -> Result<()> {
        Ok(())
    }
    /// Writes the action for `obs` (the environment's current observation) into `action`
    /// (length `env.action_dim()`).
    fn act(&mut self, env: &GraspEnv, obs: &[f32], action: &mut [f32]) -> Result<()>;
}

/// Uniform actions in [-1, 1], from a seeded ChaCha8 generator (re-seeded at
/// `seed + episode` on each reset, so a rollout is reproducible).
pub struct Random {
    seed: u64,
    episode: u64,
    rng: ChaCha8Rng,
}

impl Random {
    /// A random policy with a seed.
    pub fn new(seed: u64) -> Random {
        Random { seed, episode: 0, rng: ChaCha8Rng::seed_from_u64(seed) }
    }
}

impl Policy for Random {
    fn name(&self) -> String {
        "random".into()
    }
    fn reset(&mut self, _env: &GraspEnv) -> Result<()> {
        self.rng = ChaCha8Rng::seed_from_u64(self.seed.wrapping_add(self.episode));
        self.episode += 1;
        Ok(())
    }
    fn act(&mut self, _env: &GraspEnv, _obs: &[f32], action: &mut [f32]) -> Result<()> {
        action.iter_mut().for_each(|a| *a = 2.0 * self.rng.random::<f32>() - 1.0);
        Ok(())
    }
}

/// Follows the human-like mean E_g(t) of the episode's grasp type in the environment's space
/// (the zero action in residual mode).
#[derive(Default)]
pub struct HumanPrior;

impl Policy for HumanPrior {
    fn name(&self) -> String {
        "human-prior".into()
    }
    fn act(&mut self, env: &GraspEnv, _obs: &[f32], action: &mut [f32]) -> Result<()> {
        env.action_map().prior_action(env.grasp_type().index, env.step_index(), action);
        Ok(())
    }
}

/// Replays a demonstration encoded into the environment's space: at each reset, one of the
/// data set's demonstrations of the episode's grasp type (of the same object when there are
/// any), chosen by a seeded generator, its 46 frames encoded (static: PCA, dynamic: the
/// encoder's latent means, raw: the frames).
pub struct Replay {
    data: Dataset,
    rng: ChaCha8Rng,
    actions: Vec<f32>,
    /// Index of the demonstration being replayed.
    pub current: Option<usize>,
}

impl Replay {
    /// Replays demonstrations of `data`, chosen with `seed`.
    pub fn new(data: Dataset, seed: u64) -> Replay {
        Replay { data, rng: ChaCha8Rng::seed_from_u64(seed), actions: Vec::new(), current: None }
    }
}

impl Policy for Replay {
    fn name(&self) -> String {
        "replay".into()
    }
    fn reset(&mut self, env: &GraspEnv) -> Result<()> {
        let g = env.grasp_type();
        let object = env.info().object;
        let of_type = self.data.indices_of_type(g.feix_id);
        if of_type.is_empty() {
            return Err(PolicyError::InvalidValue {
                field: "replay".into(),
                message: format!("the data set has no demonstration of grasp type '{}'; it has Feix ids {:?}", g.name, self.data.grasp_types_present()),
            });
        }
        let names = synergrasp_env::objects::objects();
        let same: Vec<usize> = of_type.iter().copied().filter(|&i| names.iter().any(|o| o.index == self.data.object_id[i] && o.name == object)).collect();
        let pool = if same.is_empty() { &of_type } else { &same };
        let i = pool[self.rng.random_range(0..pool.len())];
        self.current = Some(i);
        self.actions = env.action_map().encode(&self.data.forces[i], g.index);
        Ok(())
    }
    fn act(&mut self, env: &GraspEnv, _obs: &[f32], action: &mut [f32]) -> Result<()> {
        let d = env.action_dim();
        let i = env.step_index().min(synergrasp_synergies::NUM_STEPS - 1);
        if self.actions.len() < (i + 1) * d {
            return Err(PolicyError::InvalidValue { field: "replay".into(), message: "act called before reset".into() });
        }
        action.copy_from_slice(&self.actions[i * d..(i + 1) * d]);
        Ok(())
    }
}
