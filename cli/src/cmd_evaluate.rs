//! `synergrasp evaluate`: the evaluation of a data set ([`synergrasp_evaluation::evaluate`]: the
//! static synergies' figures, with `--dynamic` also the dynamic model's, and the paper's Fig. 11)
//! as JSON (`--out`, [`synergrasp_evaluation::EvaluationReport`] describes every field), with PNG
//! plots of the paper's figures (`--save-plots`) and the fitted static model
//! (`--save-static-model`); the summary is printed.
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use synergrasp_evaluation::{EvaluateConfig, evaluate, evaluation_text};
use synergrasp_synergies::Dataset;

/// Arguments of `synergrasp evaluate`.
#[derive(clap::Args, Debug)]
pub struct EvaluateArgs {
    /// The data set (.npz).
    #[arg(long)]
    pub data: PathBuf,
    /// Output: the figures as JSON, written to this file.
    #[arg(long)]
    pub out: PathBuf,
    /// Also write PNG plots into this folder (created).
    #[arg(long)]
    pub save_plots: Option<PathBuf>,
    /// Also write the fitted static model (safetensors) to this file.
    #[arg(long)]
    pub save_static_model: Option<PathBuf>,
    /// Overwrite existing output files (and write into a non-empty plots folder).
    #[arg(long)]
    pub force: bool,
    /// Number of static synergies.
    #[arg(long, default_value_t = synergrasp_synergies::DEFAULT_K)]
    pub k: usize,
    /// Seed of the GMM fits and of the generated patterns.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Also evaluate this dynamic model (`synergrasp train-dynamic --out`): adds the JSON section
    /// `dynamic` (reconstruction RMSE on its test split and on all grasps, per type, grasp-type
    /// separation) and the plots of Figs. 6, 7, 8b and 9b. It must have been trained on --data
    /// (the data set hashes are compared): its test split indexes that data set.
    #[arg(long)]
    pub dynamic: Option<PathBuf>,
    /// The dynamic model's per-type models (`synergrasp train-dynamic --save-temporal`); they must
    /// belong to --dynamic. Without it they are fitted here with the default settings, as
    /// train-dynamic does.
    #[arg(long, requires = "dynamic")]
    pub dynamic_temporal: Option<PathBuf>,
}

/// Runs the subcommand.
pub fn run(args: &EvaluateArgs) -> ExitCode {
    match execute(args, &mut std::io::stdout()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("synergrasp evaluate: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Evaluates and writes the outputs; the summary goes to `w`.
pub fn execute(args: &EvaluateArgs, w: &mut dyn Write) -> Result<(), String> {
    let ds = Dataset::load(&args.data).map_err(|e| e.to_string())?;
    let outputs = crate::output::Policy::new(args.force);
    outputs.file("--out", &args.out)?;
    outputs.maybe_file("--save-static-model", args.save_static_model.as_ref())?;
    if let Some(dir) = &args.save_plots {
        outputs.folder("--save-plots", dir)?;
    }
    let cfg = EvaluateConfig { k: args.k, seed: args.seed, dynamic: args.dynamic.clone(), dynamic_temporal: args.dynamic_temporal.clone() };
    let ev = evaluate(&ds, &args.data, &cfg)?;
    let io = |e: std::io::Error| format!("cannot print: {e}");
    if args.dynamic.is_some() && args.dynamic_temporal.is_none() {
        writeln!(w, "no --dynamic-temporal: fitting the dynamic space's per-type models here (default settings)").map_err(io)?;
    }
    write!(w, "{}", evaluation_text(&ev.report, &args.data)).map_err(io)?;
    std::fs::write(&args.out, ev.to_json()).map_err(|e| format!("cannot write {}: {e}", args.out.display()))?;
    if let Some(p) = &args.save_static_model {
        ev.static_model.save(p).map_err(|e| e.to_string())?;
    }
    if let Some(dir) = &args.save_plots {
        ev.save_plots(&ds, dir)?;
    }
    Ok(())
}
