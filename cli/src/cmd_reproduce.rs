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
    /// The RL ablation's budget: `default` fits the main job on a 2-core machine (18 PPO runs of
    /// 10,240 timesteps: raw, static-8 and dynamic, absolute and residual, 3 seeds; about 25
    /// minutes), `full` runs 100,000 timesteps in raw, static-4, static-8 and dynamic (24 runs,
    /// about 3 hours there), `none` skips the stage. With --quick the default is 2,048 timesteps.
    #[arg(long, value_enum, default_value_t = RlBudget::Default)]
    pub rl_budget: RlBudget,
    /// Run no stage: write REPORT.md (and --update-readme) again from the folder's results and
    /// the last run's timings (after a change to the report's text; the figures stay the run's).
    #[arg(long)]
    pub report_only: bool,
    /// The Python that runs the RL ablation (it needs the `synergrasp` package, stable-baselines3
    /// and torch, as `scripts/setup` installs them into .venv) [default: .venv/bin/python when it
    /// exists, else python3].
    #[arg(long)]
    pub python: Option<PathBuf>,
}

/// The last run's stage timings, kept in the folder for `--report-only`.
const TIMINGS: &str = "timings.json";

/// What `timings.json` holds: the last run's mode, wall time and stages.
#[derive(serde::Serialize, serde::Deserialize)]
struct RunTimings {
    quick: bool,
    wall_s: f64,
    stages: Vec<synergrasp_evaluation::report::StageTiming>,
}

/// The RL ablation's budget (`synergrasp reproduce --rl-budget`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum RlBudget {
    /// Fits the main job's time.
    Default,
    /// Long enough for the learning curves to be read (hours).
    Full,
    /// No RL stage.
    None,
}

/// The RL ablation's command line for `budget` (None for `RlBudget::None`): the arguments of
/// `python -m synergrasp.experiments.ablate` after the module, without `--out`.
pub fn rl_arguments(budget: RlBudget, quick: bool) -> Option<Vec<String>> {
    let (timesteps, seeds, spaces, episodes) = match (budget, quick) {
        (RlBudget::None, _) => return None,
        (RlBudget::Default, true) => (2_048, 3, "raw,static-8,dynamic", 20),
        (RlBudget::Default, false) => (10_240, 3, "raw,static-8,dynamic", 50),
        (RlBudget::Full, _) => (100_000, 3, "raw,static-4,static-8,dynamic", 50),
    };
    let args = [
        "--timesteps", &timesteps.to_string(), "--seeds", &seeds.to_string(), "--spaces", spaces,
        "--action-modes", "absolute,residual", "--prior", "--eval-episodes", &episodes.to_string(), "--no-progress",
    ];
    Some(args.iter().map(|a| a.to_string()).collect())
}

/// `--python`, or .venv/bin/python when it exists, else python3.
fn python(args: &ReproduceArgs) -> PathBuf {
    args.python.clone().unwrap_or_else(|| {
        let venv = PathBuf::from(".venv/bin/python");
        if venv.is_file() { venv } else { PathBuf::from("python3") }
    })
}

/// Runs `python -m synergrasp.experiments.ablate` with `args`, its progress on stderr; an error
/// says how to get the package or skip the stage.
fn run_rl(python: &std::path::Path, args: &[std::ffi::OsString]) -> Result<(), String> {
    let probe = std::process::Command::new(python).args(["-c", "import synergrasp.experiments.ablate, stable_baselines3"]).output();
    match probe {
        Ok(o) if o.status.success() => {}
        Ok(o) => return Err(format!("the RL stage needs the synergrasp package and stable-baselines3 in {} ({}): run scripts/setup, pass --python, or --rl-budget none", python.display(), String::from_utf8_lossy(&o.stderr).trim().lines().last().unwrap_or(""))),
        Err(e) => return Err(format!("the RL stage cannot start {}: {e}; run scripts/setup, pass --python, or --rl-budget none", python.display())),
    }
    let status = std::process::Command::new(python).arg("-m").arg("synergrasp.experiments.ablate").args(args).status().map_err(|e| format!("cannot start {}: {e}", python.display()))?;
    if status.success() { Ok(()) } else { Err(format!("python -m synergrasp.experiments.ablate failed ({status})")) }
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

/// A stage of a `synergrasp` subcommand (`command` without the program's name).
fn synergrasp_stage<'a>(name: &'static str, command: &[&dyn AsRef<std::ffi::OsStr>], inputs: Vec<PathBuf>, outputs: Vec<PathBuf>, run: impl FnMut() -> Result<(), String> + 'a) -> Stage<'a> {
    let mut full: Vec<&dyn AsRef<std::ffi::OsStr>> = vec![&"synergrasp"];
    full.extend_from_slice(command);
    stage(name, &full, inputs, outputs, run)
}

/// A stage of any program (`command` starts with it).
fn stage<'a>(name: &'static str, command: &[&dyn AsRef<std::ffi::OsStr>], inputs: Vec<PathBuf>, outputs: Vec<PathBuf>, run: impl FnMut() -> Result<(), String> + 'a) -> Stage<'a> {
    let command = command.iter().map(|a| a.as_ref().to_string_lossy().into_owned()).collect();
    Stage { name, command, inputs, outputs, run: Box::new(run) }
}

fn reproduce(args: &ReproduceArgs) -> Result<(), String> {
    if args.report_only {
        return report_only(args);
    }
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
    let check = cmd_check::CheckArgs { target_force: TRIAL_FORCE_N, extensors: false, coactivation: Default::default(), object: None, save_json: Some(p("world_check.json")), force: true, tracking: false, starts: 1, start_noise: 0.0 };
    let d = synergrasp_policies::record::RecordConfig::default();
    let demos_args = cmd_demos::DemosArgs { out: demos.clone(), seed: d.seed, grasps: d.grasps, pilot: d.pilot, max_attempts_factor: d.max_attempts_factor, max_force_n: None, config: None, save_summary: Some(p("demos_summary.json")), force: true, threads: None };
    let c = DynamicConfig::default();
    let train = cmd_train_dynamic::TrainDynamicArgs { data: demos.clone(), out: dynamic.clone(), epochs_pretrain: epochs, epochs_full: epochs, seed: c.seed, split_seed: c.split_seed, batch_size: c.batch_size, learning_rate: c.learning_rate, early_stopping: None, save_temporal: Some(temporal.clone()), save_json: Some(p("dynamic.json")), force: true };
    let evaluate = cmd_evaluate::EvaluateArgs { data: demos.clone(), out: p("evaluate.json"), save_plots: Some(p("plots")), save_static_model: Some(stat.clone()), force: true, k: DEFAULT_K, seed: 0, dynamic: Some(dynamic.clone()), dynamic_temporal: Some(temporal.clone()) };
    let ablate = cmd_ablate::AblateArgs { config: Some(p("ablation.toml")), out: p("ablation"), episodes: None, data: None, force: true };
    let bench = BenchConfig { episodes: bench_episodes, ..BenchConfig::default() };
    // the RL ablation trains on the models just made, cross-checking its exports with this program
    let rl_env = p("rl_env.json");
    let rl_config = serde_json::json!({ "static_model": stat, "dynamic_model": dynamic, "dynamic_temporal": temporal });
    let rl_text = serde_json::to_string_pretty(&rl_config).expect("plain values") + "\n";
    if std::fs::read_to_string(&rl_env).ok().as_deref() != Some(rl_text.as_str()) {
        std::fs::write(&rl_env, &rl_text).map_err(|e| format!("cannot write {}: {e}", rl_env.display()))?;
    }
    let exe = std::env::current_exe().map_err(|e| format!("cannot find this program's path: {e}"))?;
    // relative to the working folder where it lies in it: the report's command lines stay portable
    let exe = std::env::current_dir().ok().and_then(|d| exe.strip_prefix(&d).ok().map(PathBuf::from)).unwrap_or(exe);
    let rl_args: Option<Vec<std::ffi::OsString>> = rl_arguments(args.rl_budget, args.quick).map(|a| {
        let mut v: Vec<std::ffi::OsString> = a.into_iter().map(Into::into).collect();
        v.extend(["--env-config".into(), rl_env.clone().into(), "--rust-bin".into(), exe.clone().into(), "--out".into(), p("rl").into()]);
        v
    });
    let py = python(args);
    let e = epochs.to_string();
    let mut stages = vec![
        synergrasp_stage("world check", &[&"check", &"--save-json", &p("world_check.json")], vec![], vec![p("world_check.json")], || cmd_check::execute(&check, &mut std::io::stderr())),
        synergrasp_stage("demonstrations", &[&"demos", &"--out", &demos, &"--save-summary", &p("demos_summary.json")], vec![], vec![demos.clone(), p("demos_summary.json")], || {
            cmd_demos::execute(&demos_args, &mut std::io::stderr())
        }),
        synergrasp_stage(
            "dynamic synergies",
            &[&"train-dynamic", &"--data", &demos, &"--out", &dynamic, &"--save-temporal", &temporal, &"--epochs-pretrain", &e, &"--epochs-full", &e, &"--save-json", &p("dynamic.json")],
            vec![demos.clone()],
            vec![dynamic.clone(), temporal.clone(), p("dynamic.json")],
            || cmd_train_dynamic::execute(&train, &mut std::io::stderr()),
        ),
        synergrasp_stage(
            "evaluation",
            &[&"evaluate", &"--data", &demos, &"--out", &p("evaluate.json"), &"--save-plots", &p("plots"), &"--save-static-model", &stat, &"--dynamic", &dynamic, &"--dynamic-temporal", &temporal],
            vec![demos.clone(), dynamic.clone(), temporal.clone()],
            vec![p("evaluate.json"), stat.clone()],
            || cmd_evaluate::execute(&evaluate, &mut std::io::stderr()),
        ),
        synergrasp_stage(
            "ablation",
            &[&"ablate", &"--config", &p("ablation.toml"), &"--out", &p("ablation")],
            vec![p("ablation.toml"), demos.clone(), stat.clone(), dynamic.clone(), temporal.clone()],
            vec![p("ablation/ablation.json")],
            || cmd_ablate::execute(&ablate, &mut std::io::stderr()),
        ),
        synergrasp_stage("speed", &[&"bench", &"--json", &"--episodes", &bench_episodes.to_string()], vec![], vec![p("bench.json")], || {
            let r = measure(&bench).map_err(|e| e.to_string())?;
            let path = p("bench.json");
            std::fs::write(&path, serde_json::to_string_pretty(&r).expect("plain values") + "\n").map_err(|e| format!("cannot write {}: {e}", path.display()))
        }),
    ];
    if let Some(rl) = &rl_args {
        let mut command: Vec<&dyn AsRef<std::ffi::OsStr>> = vec![&py, &"-m", &"synergrasp.experiments.ablate"];
        command.extend(rl.iter().map(|a| a as &dyn AsRef<std::ffi::OsStr>));
        stages.push(stage(
            "reinforcement learning",
            &command,
            vec![rl_env.clone(), stat.clone(), dynamic.clone(), temporal.clone()],
            vec![p("rl/summary.md"), p("rl/summary.json")],
            || run_rl(&py, rl),
        ));
    }
    let total = Instant::now();
    let stages = run_stages(out, &mut stages, args.force, env!("CARGO_PKG_VERSION"), Some(exe.as_path()), err)?;
    let run = RunTimings { quick: args.quick, wall_s: total.elapsed().as_secs_f64(), stages };
    let path = p(TIMINGS);
    std::fs::write(&path, serde_json::to_string_pretty(&run).expect("plain values") + "\n").map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    write_report(args, &run)
}

/// REPORT.md (and `--update-readme`) from the folder's results and `run`'s timings.
fn write_report(args: &ReproduceArgs, run: &RunTimings) -> Result<(), String> {
    let report = report::write(&args.out, run.quick, &run.stages, run.wall_s)?;
    if let Some(readme) = &args.update_readme {
        report::update_readme(readme, &report)?;
        eprintln!("results written into {}", readme.display());
    }
    println!("{}", report.display());
    Ok(())
}

/// `--report-only`: the report from the last run's timings; nothing else is read or written.
fn report_only(args: &ReproduceArgs) -> Result<(), String> {
    let path = args.out.join(TIMINGS);
    let text = std::fs::read_to_string(&path).map_err(|e| format!("--report-only: cannot read {} ({e}); run `synergrasp reproduce --out {}` first", path.display(), args.out.display()))?;
    let run = serde_json::from_str::<RunTimings>(&text).map_err(|e| format!("--report-only: {}: {e}", path.display()))?;
    write_report(args, &run)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rl_budgets_train_every_space_in_both_modes_with_three_seeds_against_the_prior() {
        assert_eq!(rl_arguments(RlBudget::None, false), None);
        let value = |a: &[String], key: &str| a.iter().position(|x| x == key).map(|i| a[i + 1].clone());
        for (budget, quick, timesteps, spaces) in [
            (RlBudget::Default, false, "10240", "raw,static-8,dynamic"),
            (RlBudget::Default, true, "2048", "raw,static-8,dynamic"),
            (RlBudget::Full, false, "100000", "raw,static-4,static-8,dynamic"),
        ] {
            let a = rl_arguments(budget, quick).unwrap();
            assert_eq!(value(&a, "--timesteps").as_deref(), Some(timesteps), "{a:?}");
            assert_eq!(value(&a, "--spaces").as_deref(), Some(spaces));
            assert_eq!(value(&a, "--seeds").as_deref(), Some("3"));
            assert_eq!(value(&a, "--action-modes").as_deref(), Some("absolute,residual"));
            assert!(a.contains(&"--prior".to_string()));
        }
    }

    #[test]
    fn report_only_without_a_run_is_an_error_that_writes_nothing() {
        let out = std::env::temp_dir().join(format!("synergrasp-report-only-{}", std::process::id()));
        std::fs::create_dir_all(&out).unwrap();
        let args = ReproduceArgs { out: out.clone(), quick: false, force: false, update_readme: None, rl_budget: RlBudget::None, report_only: true, python: None };
        let e = reproduce(&args).unwrap_err();
        assert!(e.contains("timings.json") && e.contains("first"), "{e}");
        assert_eq!(std::fs::read_dir(&out).unwrap().count(), 0, "nothing written");
    }

    #[test]
    fn a_python_without_the_package_is_an_error_that_says_what_to_do() {
        let e = run_rl(std::path::Path::new("/nonexistent/python"), &[]).unwrap_err();
        assert!(e.contains("--rl-budget none") && e.contains("scripts/setup"), "{e}");
    }
}
