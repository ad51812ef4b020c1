//! `synergrasp bench`: the environment's speed against raw MuJoCo on the same states, in one run
//! ([`synergrasp_evaluation::bench`] says what is measured, and how).
use std::process::ExitCode;

use synergrasp_env::{ActionMode, ActionType};
use synergrasp_evaluation::bench::{BenchConfig, measure};

/// Arguments of `synergrasp bench`.
#[derive(clap::Args, Debug)]
pub struct BenchArgs {
    /// The action space: dynamic, static or raw.
    #[arg(long, default_value = "dynamic")]
    pub action_type: ActionType,
    /// Action mode: absolute or residual.
    #[arg(long, default_value = "absolute")]
    pub action_mode: ActionMode,
    /// Episodes of each single-environment workload (the human prior and random actions, seeds 0..).
    #[arg(long, default_value_t = BenchConfig::default().episodes)]
    pub episodes: usize,
    /// Environments of the VecEnv measurement (stepped in parallel on all cores).
    #[arg(long, default_value_t = BenchConfig::default().num_envs)]
    pub num_envs: usize,
    /// Batch steps of the VecEnv measurement.
    #[arg(long, default_value_t = BenchConfig::default().vec_steps)]
    pub vec_steps: usize,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs the subcommand.
pub fn run(args: &BenchArgs) -> ExitCode {
    let cfg = BenchConfig { action_type: args.action_type, action_mode: args.action_mode, episodes: args.episodes, num_envs: args.num_envs, vec_steps: args.vec_steps };
    match measure(&cfg) {
        Ok(r) => {
            if args.json {
                println!("{}", serde_json::to_string_pretty(&r).expect("plain values"));
            } else {
                for (name, l) in [("human prior", &r.workloads.human_prior), ("random", &r.workloads.random)] {
                    let s = &l.stages_us;
                    println!("{name}: physics {:.0} steps/s (raw mj_step, same states), env {:.0} steps/s x frame_skip {} -> efficiency {:.3}, {:.1} simulated s per s, {:.1} contacts",
                        l.physics_steps_per_s, l.env_steps_per_s, r.frame_skip, l.efficiency, l.sim_seconds_per_s, l.contacts_per_step);
                    println!("  µs per step: decoder {:.1}, force control {:.1}, physics {:.1}, contacts {:.1}, epsilon {:.1}, observation {:.1}, rest {:.1}",
                        s.decode, s.control, s.physics, s.contacts, s.epsilon, s.observation, s.other);
                }
                println!("vec env   {:>10.0} steps/s ({} envs, {} threads)", r.vec_env_steps_per_s, r.num_envs, r.threads);
                println!("reset {:.1} µs, decoder step {:.2} µs, epsilon {:.1} µs ({} contacts)", r.reset_us, r.decoder_step_us, r.epsilon_us, r.epsilon_contacts);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("synergrasp bench: {e}");
            ExitCode::from(2)
        }
    }
}
