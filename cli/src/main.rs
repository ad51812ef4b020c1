//! The `synergrasp` command line: one subcommand per job.
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

mod cmd_ablate;
mod cmd_assets;
mod cmd_bench;
mod cmd_calibrate;
mod cmd_check;
mod cmd_demos;
mod cmd_evaluate;
mod cmd_import;
mod cmd_list;
mod cmd_quality;
mod cmd_reproduce;
mod cmd_rollout;
mod cmd_scene;
mod cmd_train_dynamic;
mod mujoco_warnings;
mod output;

/// synergrasp: a grasping RL environment with a human-like hand acting in force synergy spaces.
#[derive(Parser, Debug)]
#[command(name = "synergrasp", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

/// The values of `--coactivation` (`check`, `calibrate`), parsed by the library's
/// [`Coactivation`](synergrasp_env::control::Coactivation) (`FromStr`).
pub fn coactivation_values() -> impl clap::builder::TypedValueParser<Value = synergrasp_env::control::Coactivation> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(["pad-grasps", "always", "never"]).map(|s| s.parse().expect("one of the listed values"))
}

/// What `synergrasp list` lists.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum ListWhat {
    /// The 14 objects, in index order (`object_id` of the data set).
    Objects,
    /// The 16 grasp types of the GRASP taxonomy, with Feix ids and compatible objects.
    Grasps,
    /// The 18 force channels, in the order used everywhere.
    Channels,
}

#[derive(Subcommand, Debug)]
enum Cmd {
    /// List objects, grasp types or force channels (in their index order).
    List {
        /// What to list.
        what: ListWhat,
        /// Print JSON (an array of objects with at least `name`) instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Write the compiled scene of an object and grasp type as one self-contained MJCF file,
    /// with the grasp's pre-shape as keyframe 0.
    Scene(cmd_scene::SceneArgs),
    /// Grasp quality (epsilon, epsilon_unit, epsilon_cone, force closure) of contact sets read
    /// from JSON.
    Quality(cmd_quality::QualityArgs),
    /// Check the world: compile every scene, then close the hand from each pre-shape with a
    /// constant force pattern, lift 10 cm and hold 2 s; print the success and tracking table.
    Check(cmd_check::CheckArgs),
    /// Choose each pre-shape's palm offset by simulation (the hold trial from a grid of
    /// candidates) and write the table the library embeds.
    Calibrate(cmd_calibrate::CalibrateArgs),
    /// Write the hand, object and scene MJCF files (hand/, objects/, scenes/) into a folder.
    Assets(cmd_assets::AssetsArgs),
    /// Record the demonstration data set (.npz) with the scripted, human-like demonstrator.
    Demos(cmd_demos::DemosArgs),
    /// Fit the static synergy model to a data set; write the figures as JSON and PNG plots.
    Evaluate(cmd_evaluate::EvaluateArgs),
    /// Train the dynamic synergies (the paper's LSTM autoencoder) on a data set; progress bar,
    /// then the reconstruction RMSE per split and the grasp-type separation as JSON.
    TrainDynamic(cmd_train_dynamic::TrainDynamicArgs),
    /// Import real (glove) recordings: CSV files and their manifest, cut from first contact to
    /// stable grasp, resampled to 46 steps and normalised, into a data set (.npz).
    Import(cmd_import::ImportArgs),
    /// Write a data set's grasps as recordings in the format `synergrasp import` reads.
    ExportCsv(cmd_import::ExportCsvArgs),
    /// Run a policy on the environment for a number of episodes; success rate, return,
    /// epsilon, force, length and speed, as a table or JSON.
    Rollout(cmd_rollout::RolloutArgs),
    /// Measure the environment's speed against raw MuJoCo on the same states (efficiency) under
    /// the human prior and under random actions, with a per-stage breakdown of a control step,
    /// the reset, decoder-step and epsilon times, and the VecEnv's throughput.
    Bench(cmd_bench::BenchArgs),
    /// The synergy-space ablation: action spaces x modes x policies x grasp types, seeded
    /// episodes per cell; success, epsilon, return, force and human-likeness with 95 % intervals,
    /// as CSV, JSON, markdown and PNG plots.
    Ablate(cmd_ablate::AblateArgs),
    /// The main job: world check, demonstrations, static and dynamic synergies, their
    /// evaluation, the ablation and the speed figures, then REPORT.md (stages whose inputs have
    /// not changed are skipped).
    Reproduce(cmd_reproduce::ReproduceArgs),
}

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so `synergrasp rollout | head` would panic in println! once `head`
    // has closed the pipe; with the default action restored the command ends quietly, as Unix
    // tools do.
    // SAFETY: called first, before any other thread exists; SIG_DFL is a valid disposition.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    mujoco_warnings::install();
    let code = match cli.cmd {
        Cmd::List { what, json } => cmd_list::run(what, json),
        Cmd::Scene(args) => cmd_scene::run(&args),
        Cmd::Quality(args) => cmd_quality::run(&args),
        Cmd::Check(args) => cmd_check::run(&args),
        Cmd::Calibrate(args) => cmd_calibrate::run(&args),
        Cmd::Assets(args) => cmd_assets::run(&args),
        Cmd::Demos(args) => cmd_demos::run(&args),
        Cmd::Evaluate(args) => cmd_evaluate::run(&args),
        Cmd::TrainDynamic(args) => cmd_train_dynamic::run(&args),
        Cmd::Import(args) => cmd_import::run_import(&args),
        Cmd::ExportCsv(args) => cmd_import::run_export(&args),
        Cmd::Rollout(args) => cmd_rollout::run(&args),
        Cmd::Bench(args) => cmd_bench::run(&args),
        Cmd::Ablate(args) => cmd_ablate::run_cmd(&args),
        Cmd::Reproduce(args) => cmd_reproduce::run(&args),
    };
    mujoco_warnings::report();
    code
}
