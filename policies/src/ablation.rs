//! The synergy-space ablation: action spaces x action modes x policies x grasp types, each cell
//! a number of seeded episodes, with success, epsilon, return, force and human-likeness and
//! their 95 % confidence intervals.
//!
//! **Human-likeness** of an episode: the RMSE (N) between the force pattern it produced (the
//! measured touch readings of its control steps) and the nearest demonstration of the same grasp
//! type in the data set, over the steps the episode ran; smaller is more human-like.
//!
//! **Intervals**: Wilson's score interval for the success rate; mean +- 1.96 standard errors for
//! the others.

use std::path::PathBuf;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use synergrasp_env::{ActionMode, ActionType, EnvConfig, GraspEnv, SynergyModels};
use synergrasp_synergies::{Dataset, NUM_CHANNELS, NUM_STEPS, taxonomy};

use crate::error::{PolicyError, Result};
use crate::policy::{HumanPrior, Policy, Random, Replay};

/// One action space of the ablation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Space {
    /// `dynamic`, `static` or `raw`.
    pub action_type: ActionType,
    /// k for `static` (default 8).
    #[serde(default)]
    pub synergies: Option<usize>,
}

impl Space {
    /// A short label: `raw-18`, `static-4`, `dynamic-8`.
    pub fn label(&self) -> String {
        match self.action_type {
            ActionType::Raw => "raw-18".into(),
            ActionType::Static => format!("static-{}", self.synergies.unwrap_or(8)),
            ActionType::Dynamic => "dynamic-8".into(),
        }
    }
}

/// The ablation's configuration (`synergrasp ablate --config FILE.toml`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AblationConfig {
    /// Action spaces (default raw-18, static-2, static-4, static-8, dynamic-8).
    pub spaces: Vec<Space>,
    /// Action modes (default absolute and residual).
    pub modes: Vec<ActionMode>,
    /// Policies: `random`, `human-prior`, `replay`, `mlp:FILE` (default the first three). An MLP
    /// runs only in the spaces whose dimensions it fits.
    pub policies: Vec<String>,
    /// Grasp types (default: the environment's default types).
    pub grasp_types: Vec<String>,
    /// Episodes per cell (default 30).
    pub episodes: usize,
    /// Seed of the first episode of every cell (default 0).
    pub seed: u64,
    /// The demonstrations, for `replay` and the human-likeness (default results/demos.npz).
    pub data: PathBuf,
    /// The environment's other settings (default: the defaults).
    pub env: EnvConfig,
}

impl Default for AblationConfig {
    fn default() -> Self {
        AblationConfig {
            spaces: vec![
                Space { action_type: ActionType::Raw, synergies: None },
                Space { action_type: ActionType::Static, synergies: Some(2) },
                Space { action_type: ActionType::Static, synergies: Some(4) },
                Space { action_type: ActionType::Static, synergies: Some(8) },
                Space { action_type: ActionType::Dynamic, synergies: None },
            ],
            modes: vec![ActionMode::Absolute, ActionMode::Residual],
            policies: vec!["random".into(), "human-prior".into(), "replay".into()],
            grasp_types: Vec::new(),
            episodes: 30,
            seed: 0,
            data: PathBuf::from("results/demos.npz"),
            env: EnvConfig::default(),
        }
    }
}

/// Reads an `f64` that JSON may hold as `null`: serde_json writes NaN and the infinities as
/// `null`, so a NaN written (e.g. an [`Estimate`] of no values) reads back as NaN. A missing
/// field is still an error.
pub fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// A mean with its 95 % interval (NaN for no values; see [`nan_if_null`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// The mean (or rate).
    #[serde(deserialize_with = "nan_if_null")]
    pub mean: f64,
    /// Lower end of the 95 % interval.
    #[serde(deserialize_with = "nan_if_null")]
    pub lo: f64,
    /// Upper end.
    #[serde(deserialize_with = "nan_if_null")]
    pub hi: f64,
}

impl Estimate {
    /// The mean of `v` with mean +- 1.96 standard errors (NaN for no values).
    pub fn of(v: &[f64]) -> Estimate {
        let n = v.len() as f64;
        if v.is_empty() {
            return Estimate { mean: f64::NAN, lo: f64::NAN, hi: f64::NAN };
        }
        let m = v.iter().sum::<f64>() / n;
        let var = if v.len() > 1 { v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0) } else { 0.0 };
        let h = 1.96 * (var / n).sqrt();
        Estimate { mean: m, lo: m - h, hi: m + h }
    }

    /// Wilson's score interval of k successes in n.
    fn wilson(k: usize, n: usize) -> Estimate {
        if n == 0 {
            return Estimate { mean: f64::NAN, lo: f64::NAN, hi: f64::NAN };
        }
        let (k, n, z) = (k as f64, n as f64, 1.96f64);
        let p = k / n;
        let d = 1.0 + z * z / n;
        let c = (p + z * z / (2.0 * n)) / d;
        let h = z * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt() / d;
        Estimate { mean: p, lo: (c - h).max(0.0), hi: (c + h).min(1.0) }
    }
}

/// One cell's results.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cell {
    /// Space label.
    pub space: String,
    /// Action mode.
    pub mode: String,
    /// Policy.
    pub policy: String,
    /// Grasp type.
    pub grasp_type: String,
    /// Episodes.
    pub episodes: usize,
    /// Success rate (Wilson interval).
    pub success: Estimate,
    /// Epsilon at the last step.
    pub epsilon: Estimate,
    /// Return.
    pub return_: Estimate,
    /// Mean over steps of the summed measured force (N).
    pub force_n: Estimate,
    /// RMSE (N) to the nearest demonstration of the type.
    pub human_rmse_n: Estimate,
}

struct Job {
    space: Space,
    mode: ActionMode,
    grasp: &'static str,
}

/// Runs the ablation; `progress` is called with the number of cells done (from worker threads).
pub fn run(cfg: &AblationConfig, progress: impl Fn(usize) + Sync) -> Result<Vec<Cell>> {
    if cfg.episodes == 0 {
        return Err(PolicyError::InvalidValue { field: "episodes".into(), message: "must be at least 1".into() });
    }
    let data = Dataset::load(&cfg.data).map_err(|e| PolicyError::InvalidValue {
        field: "data".into(),
        message: format!("the ablation needs demonstrations (replay, human-likeness); run `synergrasp demos` or set `data`: {e}"),
    })?;
    let models = SynergyModels::load(cfg.env.static_model.as_deref(), cfg.env.dynamic_model.as_deref(), cfg.env.dynamic_temporal.as_deref())?;
    let types: Vec<&'static str> = if cfg.grasp_types.is_empty() {
        let env = GraspEnv::with_models(cfg.env.clone(), models.clone())?;
        let mut t: Vec<&'static str> = env.scenarios().into_iter().map(|(_, g)| g).collect();
        t.sort_by_key(|g| taxonomy::grasp_by_name(g).map_or(usize::MAX, |x| x.index));
        t.dedup();
        t
    } else {
        cfg.grasp_types.iter().map(|g| synergrasp_env::world::find_grasp(g).map(|x| x.name)).collect::<std::result::Result<_, _>>()?
    };
    let mut jobs = Vec::new();
    for space in &cfg.spaces {
        for &mode in &cfg.modes {
            for &grasp in &types {
                jobs.push(Job { space: space.clone(), mode, grasp });
            }
        }
    }
    let done = std::sync::atomic::AtomicUsize::new(0);
    let cells: Vec<Vec<Cell>> = jobs
        .par_iter()
        .map(|job| {
            let env_cfg = EnvConfig {
                action_type: job.space.action_type,
                synergies: job.space.synergies.unwrap_or(cfg.env.synergies),
                action_mode: job.mode,
                grasp_type: Some(job.grasp.into()),
                grasp_types: Vec::new(),
                ..cfg.env.clone()
            };
            let mut env = GraspEnv::with_models(env_cfg, models.clone())?;
            let mut out = Vec::new();
            for name in &cfg.policies {
                let mut policy: Box<dyn Policy> = match name.as_str() {
                    "random" => Box::new(Random::new(cfg.seed)),
                    "human-prior" => Box::new(HumanPrior),
                    "replay" => Box::new(Replay::new(data.clone(), cfg.seed)),
                    other => match other.strip_prefix("mlp:") {
                        Some(path) => {
                            let m = crate::Mlp::load(path)?;
                            if m.dims() != (env.observation_dim(), env.action_dim()) {
                                continue;
                            }
                            Box::new(m)
                        }
                        None => return Err(PolicyError::InvalidValue { field: "policies".into(), message: format!("unknown policy '{other}'; valid: random, human-prior, replay, mlp:FILE") }),
                    },
                };
                out.push(cell(&mut env, policy.as_mut(), &job.space, job.mode, job.grasp, cfg, &data)?);
            }
            progress(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1);
            Ok(out)
        })
        .collect::<Result<_>>()?;
    Ok(cells.into_iter().flatten().collect())
}

/// Number of cells (space x mode x grasp type jobs) `run` will report progress for.
pub fn num_jobs(cfg: &AblationConfig, num_types: usize) -> usize {
    cfg.spaces.len() * cfg.modes.len() * num_types
}

fn cell(env: &mut GraspEnv, policy: &mut dyn Policy, space: &Space, mode: ActionMode, grasp: &str, cfg: &AblationConfig, data: &Dataset) -> Result<Cell> {
    let feix = taxonomy::grasp_by_name(grasp).expect("checked").feix_id;
    let demos: Vec<usize> = data.indices_of_type(feix);
    let f_max = data.max_force_n;
    let mut action = vec![0.0f32; env.action_dim()];
    let mut obs = vec![0.0f32; env.observation_dim()];
    let (mut succ, mut eps, mut ret, mut force, mut human) = (0usize, Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut pattern: Vec<[f64; NUM_CHANNELS]> = Vec::with_capacity(NUM_STEPS);
    for e in 0..cfg.episodes {
        obs.copy_from_slice(env.reset(Some(cfg.seed.wrapping_add(e as u64)))?);
        policy.reset(env)?;
        pattern.clear();
        let (mut r, mut fsum) = (0.0, 0.0);
        loop {
            policy.act(env, &obs, &mut action)?;
            let s = env.step(&action)?;
            obs.copy_from_slice(env.observation());
            r += s.reward;
            let m = env.info().measured_forces;
            fsum += m.iter().sum::<f64>();
            pattern.push(m);
            if s.terminated || s.truncated {
                break;
            }
        }
        let info = env.info();
        succ += info.is_success as usize;
        eps.push(info.epsilon);
        ret.push(r);
        force.push(fsum / pattern.len() as f64);
        if !demos.is_empty() {
            let best = demos
                .iter()
                .map(|&d| {
                    let p = &data.forces[d];
                    let se: f64 = pattern.iter().enumerate().map(|(i, m)| (0..NUM_CHANNELS).map(|c| (m[c] - p[i][c] as f64 * f_max).powi(2)).sum::<f64>()).sum();
                    (se / (pattern.len() * NUM_CHANNELS) as f64).sqrt()
                })
                .fold(f64::INFINITY, f64::min);
            human.push(best);
        }
    }
    Ok(Cell {
        space: space.label(),
        mode: mode.to_string(),
        policy: policy.name(),
        grasp_type: grasp.into(),
        episodes: cfg.episodes,
        success: Estimate::wilson(succ, cfg.episodes),
        epsilon: Estimate::of(&eps),
        return_: Estimate::of(&ret),
        force_n: Estimate::of(&force),
        human_rmse_n: Estimate::of(&human),
    })
}

/// The cells as CSV (one row per cell, every estimate as mean, lo, hi).
pub fn to_csv(cells: &[Cell]) -> String {
    let mut s = String::from("space,mode,policy,grasp_type,episodes");
    for m in ["success", "epsilon", "return", "force_n", "human_rmse_n"] {
        s += &format!(",{m},{m}_lo,{m}_hi");
    }
    s.push('\n');
    for c in cells {
        s += &format!("{},{},{},{},{}", c.space, c.mode, c.policy, c.grasp_type, c.episodes);
        for e in [c.success, c.epsilon, c.return_, c.force_n, c.human_rmse_n] {
            s += &format!(",{},{},{}", e.mean, e.lo, e.hi);
        }
        s.push('\n');
    }
    s
}

/// Pooled over grasp types: per (space, mode, policy), the mean of the per-type figures.
pub fn summary(cells: &[Cell]) -> Vec<(String, String, String, f64, f64, f64, f64)> {
    let mut keys: Vec<(String, String, String)> = Vec::new();
    for c in cells {
        let k = (c.space.clone(), c.mode.clone(), c.policy.clone());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(s, m, p)| {
            let sel: Vec<&Cell> = cells.iter().filter(|c| c.space == s && c.mode == m && c.policy == p).collect();
            let avg = |f: &dyn Fn(&Cell) -> f64| sel.iter().map(|c| f(c)).sum::<f64>() / sel.len() as f64;
            let (succ, eps, ret, human) = (avg(&|c| c.success.mean), avg(&|c| c.epsilon.mean), avg(&|c| c.return_.mean), avg(&|c| c.human_rmse_n.mean));
            (s, m, p, succ, eps, ret, human)
        })
        .collect()
}

/// The pooled table as markdown.
pub fn to_markdown(cells: &[Cell]) -> String {
    let mut s = String::from("| space | mode | policy | success | final epsilon | return | RMSE to nearest demo (N) |\n|---|---|---|---|---|---|---|\n");
    for (sp, m, p, succ, eps, ret, human) in summary(cells) {
        s += &format!("| {sp} | {m} | {p} | {:.0} % | {eps:.4} | {ret:.2} | {human:.2} |\n", 100.0 * succ);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_the_closed_form_and_stays_in_range() {
        // 8 of 10: the textbook interval 0.490 .. 0.943
        let e = Estimate::wilson(8, 10);
        assert!((e.lo - 0.4902).abs() < 1e-3 && (e.hi - 0.9433).abs() < 1e-3, "{e:?}");
        let e = Estimate::wilson(0, 5);
        assert_eq!(e.lo, 0.0);
        assert!(e.hi > 0.4 && e.hi < 0.5);
        let e = Estimate::of(&[1.0, 2.0, 3.0]);
        assert!((e.mean - 2.0).abs() < 1e-12 && (e.hi - 2.0 - 1.96 / 3f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn the_default_config_round_trips_through_toml() {
        let c = AblationConfig::default();
        let text = toml::to_string(&c).unwrap();
        let back: AblationConfig = toml::from_str(&text).unwrap();
        assert_eq!(back, c);
        let e = toml::from_str::<AblationConfig>("episodez = 3").unwrap_err().to_string();
        assert!(e.contains("episodez"), "{e}");
    }
}
