//! Rollouts: a policy on an environment for a number of episodes, with the figures of
//! `synergrasp rollout`.

use std::collections::BTreeMap;
use std::time::Instant;

use serde::Serialize;
use synergrasp_env::GraspEnv;

use crate::error::Result;
use crate::policy::Policy;

/// Per (object, grasp type) or per grasp type: episodes and successes.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Tally {
    /// Episodes.
    pub episodes: usize,
    /// Episodes whose grasp held at the end.
    pub successes: usize,
    /// successes / episodes.
    pub success_rate: f64,
    /// Mean return.
    pub mean_return: f64,
}

/// The figures of a rollout. Everything but `steps_per_s` and `seconds` depends only on the
/// environment's configuration, the policy and the seed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RolloutReport {
    /// Policy name.
    pub policy: String,
    /// The environment's action type.
    pub action_type: String,
    /// Episodes run; episode e is reset with seed + e.
    pub episodes: usize,
    /// The first episode's seed.
    pub seed: u64,
    /// Fraction of episodes whose grasp held to the end (`info.is_success` at the last step).
    pub success_rate: f64,
    /// Mean undiscounted return.
    pub mean_return: f64,
    /// Mean epsilon at the episodes' last step.
    pub mean_final_epsilon: f64,
    /// Mean over all steps of the sum of the 18 measured forces (N).
    pub mean_force_n: f64,
    /// Mean episode length (control steps).
    pub mean_length: f64,
    /// Environment steps per second of wall time (policy included).
    pub steps_per_s: f64,
    /// Wall time (s).
    pub seconds: f64,
    /// Per grasp type.
    pub per_grasp_type: BTreeMap<String, Tally>,
    /// Per "object/grasp type".
    pub per_scenario: BTreeMap<String, Tally>,
}

/// Runs `episodes` episodes (episode e reset with `seed + e`); `progress` is called after each.
pub fn rollout(env: &mut GraspEnv, policy: &mut dyn Policy, episodes: usize, seed: u64, mut progress: impl FnMut(usize)) -> Result<RolloutReport> {
    let mut action = vec![0.0f32; env.action_dim()];
    let obs_len = env.observation_dim();
    let mut obs = vec![0.0f32; obs_len];
    let (mut ret_sum, mut eps_sum, mut force_sum, mut len_sum, mut succ) = (0.0, 0.0, 0.0, 0usize, 0usize);
    let mut per_type: BTreeMap<String, Tally> = BTreeMap::new();
    let mut per_scen: BTreeMap<String, Tally> = BTreeMap::new();
    let start = Instant::now();
    for e in 0..episodes {
        obs.copy_from_slice(env.reset(Some(seed.wrapping_add(e as u64)))?);
        policy.reset(env)?;
        let mut ret = 0.0;
        loop {
            policy.act(env, &obs, &mut action)?;
            let s = env.step(&action)?;
            obs.copy_from_slice(env.observation());
            ret += s.reward;
            len_sum += 1;
            force_sum += env.info().measured_forces.iter().sum::<f64>();
            if s.terminated || s.truncated {
                break;
            }
        }
        let info = env.info();
        let ok = info.is_success;
        succ += ok as usize;
        ret_sum += ret;
        eps_sum += info.epsilon;
        for (map, key) in [(&mut per_type, info.grasp_type.to_string()), (&mut per_scen, format!("{}/{}", info.object, info.grasp_type))] {
            let t = map.entry(key).or_default();
            t.episodes += 1;
            t.successes += ok as usize;
            t.mean_return += ret;
        }
        progress(e + 1);
    }
    let seconds = start.elapsed().as_secs_f64();
    for t in per_type.values_mut().chain(per_scen.values_mut()) {
        t.success_rate = t.successes as f64 / t.episodes as f64;
        t.mean_return /= t.episodes as f64;
    }
    let n = episodes.max(1) as f64;
    Ok(RolloutReport {
        policy: policy.name(),
        action_type: env.config().action_type.to_string(),
        episodes,
        seed,
        success_rate: succ as f64 / n,
        mean_return: ret_sum / n,
        mean_final_epsilon: eps_sum / n,
        mean_force_n: force_sum / len_sum.max(1) as f64,
        mean_length: len_sum as f64 / n,
        steps_per_s: len_sum as f64 / seconds.max(1e-9),
        seconds,
        per_grasp_type: per_type,
        per_scenario: per_scen,
    })
}

/// One step of a recorded episode ([`record_episodes`]).
#[derive(Clone, Debug, Serialize)]
pub struct StepRecord {
    /// The observation after the step.
    pub observation: Vec<f32>,
    /// The action.
    pub action: Vec<f32>,
    /// The reward.
    pub reward: f64,
    /// Whether the episode ended (dropped).
    pub terminated: bool,
    /// Whether it reached its last step.
    pub truncated: bool,
    /// The info's epsilon.
    pub epsilon: f64,
    /// The info's is_success.
    pub is_success: bool,
    /// The object's distance from its place in the palm at the lift's start (m; a hold stays
    /// within the protocol's tolerance).
    pub displacement_m: f64,
}

/// A recorded episode: its seed, scenario, reset observation and every step.
#[derive(Clone, Debug, Serialize)]
pub struct EpisodeRecord {
    /// The reset seed.
    pub seed: u64,
    /// Object name.
    pub object: String,
    /// Grasp type name.
    pub grasp_type: String,
    /// The observation after the reset.
    pub reset_observation: Vec<f32>,
    /// The steps.
    pub steps: Vec<StepRecord>,
}

/// Runs `episodes` episodes of `policy` (episode e reset with `seed` + e, as [`rollout`] does)
/// and records every step; `progress` is called with the episodes done.
pub fn record_episodes(env: &mut GraspEnv, policy: &mut dyn Policy, episodes: usize, seed: u64, mut progress: impl FnMut(usize)) -> Result<Vec<EpisodeRecord>> {
    let mut out = Vec::new();
    let mut action = vec![0.0f32; env.action_dim()];
    for e in 0..episodes {
        let seed = seed.wrapping_add(e as u64);
        let obs0 = env.reset(Some(seed))?.to_vec();
        policy.reset(env)?;
        let mut rec = EpisodeRecord { seed, object: env.info().object.into(), grasp_type: env.info().grasp_type.into(), reset_observation: obs0, steps: Vec::new() };
        loop {
            let obs = env.observation().to_vec();
            policy.act(env, &obs, &mut action)?;
            let s = env.step(&action)?;
            let i = env.info();
            rec.steps.push(StepRecord {
                observation: env.observation().to_vec(),
                action: action.clone(),
                reward: s.reward,
                terminated: s.terminated,
                truncated: s.truncated,
                epsilon: i.epsilon,
                is_success: i.is_success,
                displacement_m: i.displacement_m,
            });
            if s.terminated || s.truncated {
                break;
            }
        }
        out.push(rec);
        progress(e + 1);
    }
    Ok(out)
}
