//! The speed figures (`synergrasp bench`): the environment against raw MuJoCo on the same scenes.
//!
//! Raw physics is `mj_step` itself, timed call by call inside the same episodes (the same scenes,
//! the same states, the same contacts); the environment's own cost (decoder, force controller,
//! epsilon at every step, observation, the lift) is what `efficiency` = env_steps_per_s *
//! frame_skip / physics_steps_per_s leaves out of 1. (Replaying the episode's controls on a copy
//! instead drifts to other states: the controller changes its controls at every physics step.)
use std::time::Instant;

use serde::{Deserialize, Serialize};
use synergrasp_quality::QualitySolver;
use synergrasp_env::contacts::contacts;
use synergrasp_env::{ActionMode, ActionType, EnvConfig, GraspEnv, VecEnv};
use synergrasp_policies::ablation::nan_if_null;
use synergrasp_policies::{HumanPrior, Policy};

/// What to measure (the options of `synergrasp bench`).
#[derive(Clone, Debug)]
pub struct BenchConfig {
    /// The action space (default dynamic).
    pub action_type: ActionType,
    /// The action mode (default absolute).
    pub action_mode: ActionMode,
    /// Episodes of the single-environment measurement (the human-prior policy, seeds 0..; default 30).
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

/// The figures (non-finite ones are written as `null` in JSON and read back as NaN).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BenchReport {
    /// Raw `mj_step` calls per second: the calls of the measured episodes, timed one by one.
    #[serde(deserialize_with = "nan_if_null")]
    pub physics_steps_per_s: f64,
    /// `GraspEnv::step` per second (the policy's time excluded).
    #[serde(deserialize_with = "nan_if_null")]
    pub env_steps_per_s: f64,
    /// Physics steps per env step.
    pub frame_skip: usize,
    /// env_steps_per_s * frame_skip / physics_steps_per_s.
    #[serde(deserialize_with = "nan_if_null")]
    pub efficiency: f64,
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

/// Measures the figures of [`BenchReport`].
pub fn measure(args: &BenchConfig) -> Result<BenchReport, Box<dyn std::error::Error>> {
    let cfg = EnvConfig { action_type: args.action_type, action_mode: args.action_mode, ..EnvConfig::default() };
    let mut env = GraspEnv::new(cfg.clone())?;
    let fs = env.frame_skip();
    let mut policy = HumanPrior;
    let mut action = vec![0.0f32; env.action_dim()];
    let (mut env_time, mut reset_time) = (0.0, 0.0);
    let mut env_steps = 0usize;
    let mut held_contacts = None;
    env.set_physics_timing(true);
    for e in 0..args.episodes {
        let t = Instant::now();
        env.reset(Some(e as u64))?;
        reset_time += t.elapsed().as_secs_f64();
        policy.reset(&env)?;
        loop {
            let obs = env.observation().to_vec();
            policy.act(&env, &obs, &mut action)?;
            let t = Instant::now();
            let s = env.step(&action)?;
            env_time += t.elapsed().as_secs_f64();
            env_steps += 1;
            if s.terminated || s.truncated {
                if env.info().is_success && held_contacts.is_none() {
                    let w = env.world();
                    held_contacts = Some((contacts(&w.data, w.ids.object_body, &w.ids.hand_bodies), w.quality_params()));
                }
                break;
            }
        }
    }
    let (raw_time, raw_steps) = env.physics_timing();
    let (raw_time, raw_steps) = (raw_time.as_secs_f64(), raw_steps as usize);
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
    let physics_steps_per_s = raw_steps as f64 / raw_time;
    let env_steps_per_s = env_steps as f64 / env_time;
    Ok(BenchReport {
        physics_steps_per_s,
        env_steps_per_s,
        frame_skip: fs,
        efficiency: env_steps_per_s * fs as f64 / physics_steps_per_s,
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
