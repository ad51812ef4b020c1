//! `synergrasp rollout`: a policy on the environment for a number of episodes.
use std::process::ExitCode;

use indicatif::{ProgressBar, ProgressStyle};
use synergrasp_env::{ActionMode, ActionType, EnvConfig, GraspEnv, RewardVersion};
use synergrasp_policies::rollout::record_episodes;
use synergrasp_policies::{Demonstrator, HumanPrior, Mlp, Policy, Random, Replay};
use synergrasp_synergies::Dataset;

/// Arguments of `synergrasp rollout`.
#[derive(clap::Args, Debug)]
pub struct RolloutArgs {
    /// The policy: `random`, `human-prior` (the grasp type's GMR mean E_g(t)), `replay` (a
    /// demonstration of `--data` encoded into the space), `demonstrator` (the scripted
    /// demonstrator; needs --action-type raw), or `mlp:FILE` (a stable-baselines3 actor exported
    /// by `python -m synergrasp.export`).
    #[arg(long)]
    pub policy: String,
    /// The action space: dynamic, static or raw (overrides `--config`).
    #[arg(long)]
    pub action_type: Option<ActionType>,
    /// Action mode: absolute or residual (overrides `--config`).
    #[arg(long)]
    pub action_mode: Option<ActionMode>,
    /// Number of static synergies k (overrides `--config`).
    #[arg(long)]
    pub synergies: Option<usize>,
    /// The reward: v1 (the default: the scale-free grasp quality, a success bonus at the last
    /// step, effort and drop) or v0 (the first release's, for reproducing its results; overrides
    /// `--config`).
    #[arg(long)]
    pub reward: Option<RewardVersion>,
    /// Only this object (overrides `--config`).
    #[arg(long)]
    pub object: Option<String>,
    /// Only this grasp type (overrides `--config`).
    #[arg(long)]
    pub grasp_type: Option<String>,
    /// The environment's configuration as JSON (the `EnvConfig` fields; default: the defaults).
    #[arg(long)]
    pub config: Option<std::path::PathBuf>,
    /// Episodes; episode e is reset with seed + e.
    #[arg(long, default_value_t = 100)]
    pub episodes: usize,
    /// Seed of the first episode (and of the random and replay policies).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// The demonstrations for `--policy replay`.
    #[arg(long, default_value = "results/demos.npz")]
    pub data: std::path::PathBuf,
    /// Print the report as JSON (keys success_rate, mean_return, mean_final_epsilon,
    /// mean_force_n, mean_length, steps_per_s, per_grasp_type, per_scenario) instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Also write every step (observation, action, reward, terminated, truncated, the info's
    /// epsilon, is_success and displacement_m) of every episode as JSON to this file, to compare trajectories.
    #[arg(long)]
    pub save_trajectory: Option<std::path::PathBuf>,
    /// Overwrite the --save-trajectory file if it exists.
    #[arg(long)]
    pub force: bool,
}

/// Builds a policy from its command-line name.
pub fn make_policy(name: &str, seed: u64, data: &std::path::Path) -> Result<Box<dyn Policy>, String> {
    Ok(match name {
        "random" => Box::new(Random::new(seed)),
        "human-prior" => Box::new(HumanPrior),
        "demonstrator" => Box::new(Demonstrator::new(seed)),
        "replay" => {
            let ds = Dataset::load(data).map_err(|e| format!("--policy replay needs demonstrations (run `synergrasp demos` or pass --data): {e}"))?;
            Box::new(Replay::new(ds, seed))
        }
        _ => match name.strip_prefix("mlp:") {
            Some(path) => Box::new(Mlp::load(path).map_err(|e| e.to_string())?),
            None => return Err(format!("unknown policy '{name}'; valid: random, human-prior, replay, demonstrator, mlp:FILE")),
        },
    })
}

/// The configuration from `--config` and the overrides.
pub fn env_config(file: Option<&std::path::Path>, at: Option<ActionType>, mode: Option<ActionMode>, k: Option<usize>, object: &Option<String>, grasp: &Option<String>) -> Result<EnvConfig, String> {
    let mut cfg = match file {
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
            EnvConfig::from_json(&text).map_err(|e| format!("{}: {e}", p.display()))?
        }
        None => EnvConfig::default(),
    };
    if let Some(a) = at {
        cfg.action_type = a;
    }
    if let Some(m) = mode {
        cfg.action_mode = m;
    }
    if let Some(k) = k {
        cfg.synergies = k;
    }
    if object.is_some() {
        cfg.object = object.clone();
        cfg.objects.clear();
    }
    if grasp.is_some() {
        cfg.grasp_type = grasp.clone();
        cfg.grasp_types.clear();
    }
    Ok(cfg)
}

/// Runs the subcommand.
pub fn run(args: &RolloutArgs) -> ExitCode {
    match execute(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("synergrasp rollout: {e}");
            ExitCode::from(2)
        }
    }
}

fn execute(args: &RolloutArgs) -> Result<(), String> {
    let mut cfg = env_config(args.config.as_deref(), args.action_type, args.action_mode, args.synergies, &args.object, &args.grasp_type)?;
    if let Some(r) = args.reward {
        cfg.reward = r;
    }
    let mut env = GraspEnv::new(cfg).map_err(|e| e.to_string())?;
    let mut policy = make_policy(&args.policy, args.seed, &args.data)?;
    crate::output::Policy::new(args.force).maybe_file("--save-trajectory", args.save_trajectory.as_ref())?;
    let bar = ProgressBar::new(args.episodes as u64);
    bar.set_style(ProgressStyle::with_template("{bar:30} {pos}/{len} episodes {elapsed_precise} eta {eta}").expect("valid template"));
    let report = if let Some(path) = &args.save_trajectory {
        // the same episodes as `rollout`, recorded
        let episodes = record_episodes(&mut env, policy.as_mut(), args.episodes, args.seed, |n| bar.set_position(n as u64)).map_err(|e| e.to_string())?;
        std::fs::write(path, serde_json::to_string(&episodes).expect("plain values")).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        // the report from the same episodes: a fresh policy, as the recorded one started
        let mut policy = make_policy(&args.policy, args.seed, &args.data)?;
        synergrasp_policies::rollout(&mut env, policy.as_mut(), args.episodes, args.seed, |_| {})
    } else {
        synergrasp_policies::rollout(&mut env, policy.as_mut(), args.episodes, args.seed, |n| bar.set_position(n as u64))
    };
    bar.finish_and_clear();
    let report = report.map_err(|e| e.to_string())?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report).expect("plain values"));
    } else {
        println!("policy {} on {} ({} episodes, seed {})", report.policy, report.action_type, report.episodes, report.seed);
        println!("{:<24} {:>9} {:>9} {:>11}", "grasp type", "episodes", "success", "mean return");
        for (g, t) in &report.per_grasp_type {
            println!("{g:<24} {:>9} {:>8.1}% {:>11.3}", t.episodes, 100.0 * t.success_rate, t.mean_return);
        }
        println!(
            "success {:.1}%  mean return {:.3}  final epsilon {:.4}  force {:.2} N  length {:.1}  {:.0} steps/s",
            100.0 * report.success_rate,
            report.mean_return,
            report.mean_final_epsilon,
            report.mean_force_n,
            report.mean_length,
            report.steps_per_s
        );
    }
    Ok(())
}
