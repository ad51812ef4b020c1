//! The speed figures (`synergrasp bench`): the environment against raw MuJoCo on the same states,
//! for two workloads, the human prior and random actions.
//!
//! Raw physics is `mj_step` itself, timed call by call inside the same episodes (the same scenes,
//! the same states, the same contacts); the environment's own cost (decoder, force controller,
//! contacts, epsilon at every step, observation, the lift) is what `efficiency` = env_steps_per_s *
//! frame_skip / physics_steps_per_s leaves out of 1, and `stages_us` says where it goes.
//! (Replaying the episode's controls on a copy instead drifts to other states: the controller
//! changes its controls at every physics step.)
use std::time::Instant;

use serde::{Deserialize, Serialize};
use synergrasp_env::contacts::contacts;
use synergrasp_env::{ActionMode, ActionType, EnvConfig, GraspEnv, VecEnv};
use synergrasp_policies::ablation::nan_if_null;
use synergrasp_policies::{HumanPrior, Policy, Random};
use synergrasp_quality::{Contact, QualityParams, QualitySolver};

/// The seed of the random workload's actions (episode e uses seed + e).
pub const RANDOM_SEED: u64 = 0;

/// What to measure (the options of `synergrasp bench`).
#[derive(Clone, Debug)]
pub struct BenchConfig {
    /// The action space (default dynamic).
    pub action_type: ActionType,
    /// The action mode (default absolute).
    pub action_mode: ActionMode,
    /// Episodes of each single-environment workload (the human prior, random actions; seeds 0..;
    /// default 30).
    pub episodes: usize,
    /// Environments of the VecEnv measurement (default 8).
    pub num_envs: usize,
    /// Batch steps of the VecEnv measurement (default 200).
    pub vec_steps: usize,
}

impl Default for BenchConfig {
    fn default() -> Self {
        BenchConfig { action_type: ActionType::Dynamic, action_mode: ActionMode::Absolute, episodes: 30, num_envs: 8, vec_steps: 200 }
    }
}

/// The stages of a control step, mean µs per control step (`other`: the rest of
/// `GraspEnv::step`: checks, the lift, the hold test, the reward).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StagesUs {
    /// The action map (synergy decoder or raw forces).
    pub decode: f64,
    /// The force controller, summed over the control step's physics steps.
    pub control: f64,
    /// `mj_step`, summed over the control step's physics steps.
    pub physics: f64,
    /// The hand's contacts on the object.
    pub contacts: f64,
    /// Epsilon (and the unit-force epsilon where the grasp is in force closure).
    pub epsilon: f64,
    /// The observation.
    pub observation: f64,
    /// The rest of the step.
    pub other: f64,
}

/// The figures of one workload: a policy's episodes (seeds 0..), resets included in none of them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Workload {
    /// Raw `mj_step` calls per second: the calls of these episodes, timed one by one.
    #[serde(deserialize_with = "nan_if_null")]
    pub physics_steps_per_s: f64,
    /// `GraspEnv::step` per second (the policy's time excluded).
    #[serde(deserialize_with = "nan_if_null")]
    pub env_steps_per_s: f64,
    /// env_steps_per_s * frame_skip / physics_steps_per_s: the share of a step's time in `mj_step`.
    #[serde(deserialize_with = "nan_if_null")]
    pub efficiency: f64,
    /// Simulated seconds per wall-clock second: env_steps_per_s * frame_skip * timestep.
    #[serde(deserialize_with = "nan_if_null")]
    pub sim_seconds_per_s: f64,
    /// Mean hand-object contacts after a control step.
    #[serde(deserialize_with = "nan_if_null")]
    pub contacts_per_step: f64,
    /// Control steps measured.
    pub env_steps: usize,
    /// Where a control step's time goes.
    pub stages_us: StagesUs,
}

/// The two workloads: the human prior (held grasps, few contacts) and uniform random actions
/// (what an agent does before it learns).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Workloads {
    /// The human-like mean pattern of the episode's grasp type.
    pub human_prior: Workload,
    /// Uniform actions in [-1, 1] (seeded).
    pub random: Workload,
}

/// The figures (non-finite ones are written as `null` in JSON and read back as NaN).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BenchReport {
    /// The single environment under each policy, episodes interleaved.
    pub workloads: Workloads,
    /// Physics steps per env step.
    pub frame_skip: usize,
    /// The physics timestep (s).
    pub timestep_s: f64,
    /// Mean `GraspEnv::reset` time (µs).
    #[serde(deserialize_with = "nan_if_null")]
    pub reset_us: f64,
    /// Mean time of one dynamic decoder step (µs).
    #[serde(deserialize_with = "nan_if_null")]
    pub decoder_step_us: f64,
    /// Mean time of one epsilon on the contacts of a held grasp (µs), and their number.
    #[serde(deserialize_with = "nan_if_null")]
    pub epsilon_us: f64,
    /// Contacts in the epsilon measurement.
    pub epsilon_contacts: usize,
    /// VecEnv steps (environment steps, all environments) per second.
    #[serde(deserialize_with = "nan_if_null")]
    pub vec_env_steps_per_s: f64,
    /// Environments in the VecEnv.
    pub num_envs: usize,
    /// rayon threads.
    pub threads: usize,
    /// The action type measured.
    pub action_type: String,
}

/// One workload's running sums.
struct Tally {
    env: GraspEnv,
    policy: Box<dyn Policy>,
    action: Vec<f32>,
    env_time: f64,
    contacts: usize,
}

impl Tally {
    fn new(cfg: &EnvConfig, policy: Box<dyn Policy>) -> Result<Tally, Box<dyn std::error::Error>> {
        let mut env = GraspEnv::new(cfg.clone())?;
        env.set_stage_timing(true);
        let action = vec![0.0f32; env.action_dim()];
        Ok(Tally { env, policy, action, env_time: 0.0, contacts: 0 })
    }

    /// Runs one episode; returns the reset time (s) and, for a held grasp, its final contacts.
    #[allow(clippy::type_complexity)]
    fn episode(&mut self, seed: u64) -> Result<(f64, Option<(Vec<Contact>, QualityParams)>), Box<dyn std::error::Error>> {
        let t = Instant::now();
        self.env.reset(Some(seed))?;
        let reset = t.elapsed().as_secs_f64();
        self.policy.reset(&self.env)?;
        loop {
            let obs = self.env.observation().to_vec();
            self.policy.act(&self.env, &obs, &mut self.action)?;
            let t = Instant::now();
            let s = self.env.step(&self.action)?;
            self.env_time += t.elapsed().as_secs_f64();
            self.contacts += self.env.info().num_contacts;
            if s.terminated || s.truncated {
                let w = self.env.world();
                let held = self.env.info().is_success.then(|| (contacts(&w.data, w.ids.object_body, &w.ids.hand_bodies), w.quality_params()));
                return Ok((reset, held));
            }
        }
    }

    fn workload(&self, frame_skip: usize, timestep: f64) -> Workload {
        let st = self.env.stage_times();
        let env_steps = st.control_steps as usize;
        let n = env_steps.max(1) as f64;
        let us = |d: std::time::Duration| d.as_secs_f64() * 1e6 / n;
        let staged = st.decode + st.control + st.physics + st.contacts + st.epsilon + st.observation;
        let env_steps_per_s = env_steps as f64 / self.env_time;
        let physics_steps_per_s = st.physics_steps as f64 / st.physics.as_secs_f64();
        Workload {
            physics_steps_per_s,
            env_steps_per_s,
            efficiency: env_steps_per_s * frame_skip as f64 / physics_steps_per_s,
            sim_seconds_per_s: env_steps_per_s * frame_skip as f64 * timestep,
            contacts_per_step: self.contacts as f64 / n,
            env_steps,
            stages_us: StagesUs {
                decode: us(st.decode),
                control: us(st.control),
                physics: us(st.physics),
                contacts: us(st.contacts),
                epsilon: us(st.epsilon),
                observation: us(st.observation),
                other: (self.env_time * 1e6 / n - us(staged)).max(0.0),
            },
        }
    }
}

/// Measures the figures of [`BenchReport`].
pub fn measure(args: &BenchConfig) -> Result<BenchReport, Box<dyn std::error::Error>> {
    let cfg = EnvConfig { action_type: args.action_type, action_mode: args.action_mode, ..EnvConfig::default() };
    let mut prior = Tally::new(&cfg, Box::new(HumanPrior))?;
    let mut random = Tally::new(&cfg, Box::new(Random::new(RANDOM_SEED)))?;
    let fs = prior.env.frame_skip();
    let timestep = prior.env.world().data.model().opt().timestep;
    let mut reset_time = 0.0;
    let mut held_contacts = None;
    // interleaved, so that both workloads see the same machine load
    for e in 0..args.episodes {
        let (reset, held) = prior.episode(e as u64)?;
        reset_time += reset;
        held_contacts = held_contacts.or(held);
        random.episode(e as u64)?;
    }
    // decoder step
    let models = synergrasp_env::models::shipped()?;
    let mut dec = models.dynamic.decoder();
    let mut out = [0.0f32; synergrasp_synergies::NUM_CHANNELS];
    let n_dec = 200_000;
    let t = Instant::now();
    for i in 0..n_dec {
        if i % 46 == 0 {
            dec.reset();
        }
        let s = [((i % 7) as f32 - 3.0) * 0.1; synergrasp_synergies::dynamic::LATENT];
        dec.step_into(std::hint::black_box(&s), &mut out);
    }
    let decoder_step_us = t.elapsed().as_secs_f64() * 1e6 / n_dec as f64;
    // epsilon on a held grasp's contacts
    let (epsilon_us, epsilon_contacts) = match held_contacts {
        Some((c, p)) => {
            let mut solver = QualitySolver::new();
            let n = 2000;
            let t = Instant::now();
            for _ in 0..n {
                std::hint::black_box(solver.epsilon(std::hint::black_box(&c), &p)?);
            }
            (t.elapsed().as_secs_f64() * 1e6 / n as f64, c.len())
        }
        None => (f64::NAN, 0),
    };
    // VecEnv
    let mut venv = VecEnv::new(cfg, args.num_envs)?;
    venv.reset(Some(0))?;
    let n = venv.num_envs();
    let actions = vec![0.0f32; n * venv.envs()[0].action_dim()];
    let t = Instant::now();
    for _ in 0..args.vec_steps {
        venv.step(&actions)?;
    }
    let vec_env_steps_per_s = (args.vec_steps * n) as f64 / t.elapsed().as_secs_f64();
    Ok(BenchReport {
        workloads: Workloads { human_prior: prior.workload(fs, timestep), random: random.workload(fs, timestep) },
        frame_skip: fs,
        timestep_s: timestep,
        reset_us: reset_time * 1e6 / args.episodes.max(1) as f64,
        decoder_step_us,
        epsilon_us,
        epsilon_contacts,
        vec_env_steps_per_s,
        num_envs: n,
        threads: rayon::current_num_threads(),
        action_type: args.action_type.to_string(),
    })
}
