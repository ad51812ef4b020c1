//! `synergrasp reproduce --out DIR [--quick]`: the whole pipeline, stage by stage, into one
//! folder with a report: the world check, the demonstrations, the static and the dynamic
//! synergies, their evaluation (the paper's figures), the ablation over the action spaces, the
//! speed figures, and `REPORT.md`.
//!
//! Each stage calls its subcommand's function, as `synergrasp <command line> --force` would (the
//! outputs are this folder's), its printout on stderr (stdout stays the report's path); a stage
//! whose command line and input files have not changed since its last run and whose outputs
//! exist is skipped ([`synergrasp_evaluation::stages`]).
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use synergrasp_env::trials::TRIAL_FORCE_N;
use synergrasp_evaluation::bench::{BenchConfig, measure};
use synergrasp_evaluation::report;
use synergrasp_evaluation::stages::{Stage, run_stages};
use synergrasp_synergies::DEFAULT_K;
use synergrasp_synergies::dynamic::DynamicConfig;

use crate::{cmd_ablate, cmd_check, cmd_demos, cmd_evaluate, cmd_train_dynamic};

/// Arguments of `synergrasp reproduce`.
#[derive(clap::Args, Debug)]
pub struct ReproduceArgs {
    /// Output folder (created): the stages' JSON, models, plots and REPORT.md.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Try it in a few minutes: 100 + 100 training epochs instead of the paper's 1500 + 1500, 5
    /// episodes per ablation cell instead of 20, a shorter benchmark.
    #[arg(long)]
    pub quick: bool,
    /// Run every stage even when its inputs have not changed.
    #[arg(long)]
    pub force: bool,
    /// Also replace the results section of this README (between its results markers; the
    /// project's README.md: `synergrasp reproduce --update-readme README.md`) with the report's
    /// tables, so that its figures are the run's and none is copied by hand. The rest of the
    /// file is kept; a file without the markers is refused.
    #[arg(long)]
    pub update_readme: Option<PathBuf>,
}

/// Runs the subcommand.
pub fn run(args: &ReproduceArgs) -> ExitCode {
    match reproduce(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("synergrasp reproduce: {e}");
            ExitCode::from(2)
        }
    }
}

fn stage<'a>(name: &'static str, command: &[&dyn AsRef<std::ffi::OsStr>], inputs: Vec<PathBuf>, outputs: Vec<PathBuf>, run: impl FnMut() -> Result<(), String> + 'a) -> Stage<'a> {
    let command = command.iter().map(|a| a.as_ref().to_string_lossy().into_owned()).collect();
    Stage { name, command, inputs, outputs, run: Box::new(run) }
}

fn reproduce(args: &ReproduceArgs) -> Result<(), String> {
    let out = &args.out;
    // the folder is reproduce's own (its stages.json says so): it replaces its stages' outputs
    // there; any other non-empty folder is refused
    crate::output::Policy::new(out.join("stages.json").is_file()).folder("--out", out).map_err(|e| {
        if e.contains("not empty") { format!("--out {}: the folder is not empty and is not a reproduce folder (no stages.json); choose a new or empty folder", out.display()) } else { e }
    })?;
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let p = |name: &str| out.join(name);
    let (epochs, episodes, bench_episodes) = if args.quick { (100, 5, 5) } else { (1500, 20, 30) };
    // the ablation runs on the models just made
    let mut abl = cmd_ablate::load_config(None)?;
    abl.episodes = episodes;
    abl.data = p("demos.npz");
    abl.env.static_model = Some(p("static.safetensors"));
    abl.env.dynamic_model = Some(p("dynamic.safetensors"));
    abl.env.dynamic_temporal = Some(p("dynamic_temporal.safetensors"));
    let text = format!("# written by `synergrasp reproduce`{}\n{}", if args.quick { " --quick" } else { "" }, toml::to_string(&abl).map_err(|e| e.to_string())?);
    if std::fs::read_to_string(p("ablation.toml")).ok().as_deref() != Some(text.as_str()) {
        std::fs::write(p("ablation.toml"), &text).map_err(|e| format!("cannot write ablation.toml: {e}"))?;
    }
    let (demos, dynamic, temporal, stat) = (p("demos.npz"), p("dynamic.safetensors"), p("dynamic_temporal.safetensors"), p("static.safetensors"));
    let err = &mut std::io::stderr();
    let check = cmd_check::CheckArgs { target_force: TRIAL_FORCE_N, extensors: false, coactivation: Default::default(), object: None, save_json: Some(p("world_check.json")), force: true, tracking: false };
    let d = synergrasp_policies::record::RecordConfig::default();
    let demos_args = cmd_demos::DemosArgs { out: demos.clone(), seed: d.seed, grasps: d.grasps, pilot: d.pilot, max_attempts_factor: d.max_attempts_factor, max_force_n: None, config: None, save_summary: Some(p("demos_summary.json")), force: true, threads: None };
    let c = DynamicConfig::default();
    let train = cmd_train_dynamic::TrainDynamicArgs { data: demos.clone(), out: dynamic.clone(), epochs_pretrain: epochs, epochs_full: epochs, seed: c.seed, split_seed: c.split_seed, batch_size: c.batch_size, learning_rate: c.learning_rate, early_stopping: None, save_temporal: Some(temporal.clone()), save_json: Some(p("dynamic.json")), force: true };
    let evaluate = cmd_evaluate::EvaluateArgs { data: demos.clone(), out: p("evaluate.json"), save_plots: Some(p("plots")), save_static_model: Some(stat.clone()), force: true, k: DEFAULT_K, seed: 0, dynamic: Some(dynamic.clone()), dynamic_temporal: Some(temporal.clone()) };
    let ablate = cmd_ablate::AblateArgs { config: Some(p("ablation.toml")), out: p("ablation"), episodes: None, data: None, force: true };
    let bench = BenchConfig { episodes: bench_episodes, ..BenchConfig::default() };
    let e = epochs.to_string();
    let mut stages = vec![
        stage("world check", &[&"check", &"--save-json", &p("world_check.json")], vec![], vec![p("world_check.json")], || cmd_check::execute(&check, &mut std::io::stderr())),
        stage("demonstrations", &[&"demos", &"--out", &demos, &"--save-summary", &p("demos_summary.json")], vec![], vec![demos.clone(), p("demos_summary.json")], || {
            cmd_demos::execute(&demos_args, &mut std::io::stderr())
        }),
        stage(
            "dynamic synergies",
            &[&"train-dynamic", &"--data", &demos, &"--out", &dynamic, &"--save-temporal", &temporal, &"--epochs-pretrain", &e, &"--epochs-full", &e, &"--save-json", &p("dynamic.json")],
            vec![demos.clone()],
            vec![dynamic.clone(), temporal.clone(), p("dynamic.json")],
            || cmd_train_dynamic::execute(&train, &mut std::io::stderr()),
        ),
        stage(
            "evaluation",
            &[&"evaluate", &"--data", &demos, &"--out", &p("evaluate.json"), &"--save-plots", &p("plots"), &"--save-static-model", &stat, &"--dynamic", &dynamic, &"--dynamic-temporal", &temporal],
            vec![demos.clone(), dynamic.clone(), temporal.clone()],
            vec![p("evaluate.json"), stat.clone()],
            || cmd_evaluate::execute(&evaluate, &mut std::io::stderr()),
        ),
        stage(
            "ablation",
            &[&"ablate", &"--config", &p("ablation.toml"), &"--out", &p("ablation")],
            vec![p("ablation.toml"), demos.clone(), stat.clone(), dynamic.clone(), temporal.clone()],
            vec![p("ablation/ablation.json")],
            || cmd_ablate::execute(&ablate, &mut std::io::stderr()),
        ),
        stage("speed", &[&"bench", &"--json", &"--episodes", &bench_episodes.to_string()], vec![], vec![p("bench.json")], || {
            let r = measure(&bench).map_err(|e| e.to_string())?;
            let path = p("bench.json");
            std::fs::write(&path, serde_json::to_string_pretty(&r).expect("plain values") + "\n").map_err(|e| format!("cannot write {}: {e}", path.display()))
        }),
    ];
    let total = Instant::now();
    let exe = std::env::current_exe().ok();
    let timings = run_stages(out, &mut stages, args.force, env!("CARGO_PKG_VERSION"), exe.as_deref(), err)?;
    drop(stages);
    let report = report::write(out, args.quick, &timings, total.elapsed().as_secs_f64())?;
    if let Some(readme) = &args.update_readme {
        report::update_readme(readme, &report)?;
        eprintln!("results written into {}", readme.display());
    }
    println!("{}", report.display());
    Ok(())
}
