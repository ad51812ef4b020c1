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

/// The scripted demonstrator of the data set ([`crate::demonstrator`]) as a policy in the raw
/// absolute action space: at each reset it draws its parameters for seed + episode, plans its
/// force level from the contacts as the grasp goes, and commands its targets as
/// a = 2 f / F_max - 1. The environment's own object randomisation stands in for the
/// demonstrator's (its mass and friction are read from the episode's model).
pub struct Demonstrator {
    cfg: crate::DemoConfig,
    seed: u64,
    episode: u64,
    strategy: Option<crate::demonstrator::DemoStrategy>,
    observed: usize,
}

impl Demonstrator {
    /// The demonstrator with its default ranges.
    pub fn new(seed: u64) -> Demonstrator {
        Demonstrator { cfg: crate::DemoConfig::default(), seed, episode: 0, strategy: None, observed: 0 }
    }
}

impl Policy for Demonstrator {
    fn name(&self) -> String {
        "demonstrator".into()
    }
    fn reset(&mut self, env: &GraspEnv) -> Result<()> {
        let c = env.config();
        if c.action_type != synergrasp_env::ActionType::Raw || c.action_mode != synergrasp_env::ActionMode::Absolute {
            return Err(PolicyError::InvalidValue {
                field: "demonstrator".into(),
                message: format!("acts on raw forces: it needs action_type raw and action_mode absolute, not {} {}", c.action_type, c.action_mode),
            });
        }
        let g = env.grasp_type();
        let mut p = crate::DemoParams::draw(g.name, self.seed.wrapping_add(self.episode), &self.cfg)?;
        self.episode += 1;
        (p.mass_scale, p.friction_scale, p.size_scale) = (1.0, 1.0, 1.0);
        let w = env.world();
        let mass = w.model().body_mass()[w.ids.object_body];
        let friction = w.object.friction * env.info().object_scales[2];
        let protocol = synergrasp_env::episode::Protocol { frame_skip: env.frame_skip(), ..Default::default() };
        self.strategy = Some(crate::demonstrator::DemoStrategy::new(w, p, &self.cfg, &protocol, mass, friction));
        self.observed = 0;
        Ok(())
    }
    fn act(&mut self, env: &GraspEnv, _obs: &[f32], action: &mut [f32]) -> Result<()> {
        let s = self.strategy.as_mut().ok_or_else(|| PolicyError::InvalidValue { field: "demonstrator".into(), message: "act called before reset".into() })?;
        let i = env.step_index();
        while self.observed < i {
            s.observe(self.observed, env.world());
            self.observed += 1;
        }
        let t = s.targets(i);
        let f_max = env.action_map().max_force_n();
        for (a, f) in action.iter_mut().zip(t) {
            *a = (2.0 * f / f_max - 1.0).clamp(-1.0, 1.0) as f32;
        }
        Ok(())
    }
}
