//! `synergrasp train-dynamic --data FILE.npz --out MODEL.safetensors [--save-temporal FILE]`: the
//! dynamic synergies, and with `--save-temporal` their per-type GMR and pooled statistics in the latent
//! space ([`DynamicTemporal`], default GMM and sampling settings) as a second file; the summary
//! is [`synergrasp_evaluation::training_summary`].
use std::io::Write;
use std::process::ExitCode;

use indicatif::{ProgressBar, ProgressStyle};
use synergrasp_synergies::Dataset;
use synergrasp_synergies::dynamic::{DynamicConfig, DynamicModel, DynamicTemporal};
use synergrasp_synergies::gmm::{GmmConfig, SampleConfig};

/// Arguments of `synergrasp train-dynamic`.
#[derive(clap::Args, Debug)]
pub struct TrainDynamicArgs {
    /// The data set (.npz, see `synergrasp demos`).
    #[arg(long)]
    pub data: std::path::PathBuf,
    /// Output model (safetensors with a JSON header: architecture, split, data set hash).
    #[arg(long)]
    pub out: std::path::PathBuf,
    /// Epochs with the reconstruction loss only (the paper: 1500).
    #[arg(long, default_value_t = DynamicConfig::default().epochs_pretrain)]
    pub epochs_pretrain: usize,
    /// Epochs with the full loss (the paper: 1500).
    #[arg(long, default_value_t = DynamicConfig::default().epochs_full)]
    pub epochs_full: usize,
    /// Seed of the initialisation, the batches and the latent noise.
    #[arg(long, default_value_t = DynamicConfig::default().seed)]
    pub seed: u64,
    /// Seed of the stratified 80/10/10 split.
    #[arg(long, default_value_t = DynamicConfig::default().split_seed)]
    pub split_seed: u64,
    /// Grasps per batch (the paper does not give it).
    #[arg(long, default_value_t = DynamicConfig::default().batch_size)]
    pub batch_size: usize,
    /// Adam's learning rate (the paper: 1e-3).
    #[arg(long, default_value_t = DynamicConfig::default().learning_rate)]
    pub learning_rate: f64,
    /// Stop when the validation RMSE has not improved for this many evaluations (off by
    /// default: the paper's schedule runs to the end).
    #[arg(long)]
    pub early_stopping: Option<usize>,
    /// Also fit the per-type models of the dynamic space (GMM/GMR over (t, s) with 5 Gaussians,
    /// pooled mean and variance for generation; default settings) and write them here
    /// (safetensors; the header records this model's checksum, so that a mismatched pair is
    /// refused on load). `synergrasp evaluate --dynamic-temporal` and the environment read it.
    #[arg(long)]
    pub save_temporal: Option<std::path::PathBuf>,
    /// Also write the summary (RMSE per split, separation accuracy) as JSON to this file.
    #[arg(long)]
    pub save_json: Option<std::path::PathBuf>,
    /// Overwrite the output files if they exist.
    #[arg(long)]
    pub force: bool,
}

/// Runs the subcommand.
pub fn run(args: &TrainDynamicArgs) -> ExitCode {
    match execute(args, &mut std::io::stdout()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("synergrasp train-dynamic: {e}");
            ExitCode::from(2)
        }
    }
}

/// Trains the model of `args` and writes it (and `--save-temporal`, `--save-json`); the summary
/// goes to `w`.
pub fn execute(args: &TrainDynamicArgs, w: &mut dyn Write) -> Result<(), String> {
    let ds = Dataset::load(&args.data).map_err(|e| e.to_string())?;
    let outputs = crate::output::Policy::new(args.force);
    outputs.file("--out", &args.out)?;
    outputs.maybe_file("--save-temporal", args.save_temporal.as_ref())?;
    outputs.maybe_file("--save-json", args.save_json.as_ref())?;
    let cfg = DynamicConfig {
        epochs_pretrain: args.epochs_pretrain,
        epochs_full: args.epochs_full,
        seed: args.seed,
        split_seed: args.split_seed,
        early_stopping_patience: args.early_stopping,
        batch_size: args.batch_size,
        learning_rate: args.learning_rate,
        ..DynamicConfig::default()
    };
    let bar = ProgressBar::new((cfg.epochs_pretrain + cfg.epochs_full) as u64);
    bar.set_style(ProgressStyle::with_template("{bar:30} {pos}/{len} epochs {elapsed_precise} eta {eta} {msg}").expect("valid template"));
    let mut last_val = None;
    let trained = DynamicModel::train(&ds, &cfg, |r| {
        if r.val_rmse.is_some() {
            last_val = r.val_rmse;
        }
        bar.set_position(r.epoch as u64);
        bar.set_message(format!(
            "{} recon {:.5} same {:.5} other {:.5} val RMSE {}",
            if r.full_loss { "full" } else { "recon" },
            r.loss.recon,
            r.loss.same,
            r.loss.other,
            last_val.map_or("-".into(), |v| format!("{:.2} %", 100.0 * v))
        ));
    });
    bar.finish();
    let model = trained.map_err(|e| e.to_string())?;
    model.save(&args.out).map_err(|e| e.to_string())?;
    let mut temporal_types = None;
    if let Some(path) = &args.save_temporal {
        let temporal = DynamicTemporal::fit(&model, &ds, &GmmConfig::default(), &SampleConfig::default()).map_err(|e| e.to_string())?;
        temporal.save(path).map_err(|e| e.to_string())?;
        temporal_types = Some(temporal.types.len());
    }
    let report = synergrasp_evaluation::training_summary(&model, &ds, temporal_types);
    let text = serde_json::to_string_pretty(&report).expect("plain values");
    writeln!(w, "{text}").map_err(|e| format!("cannot print: {e}"))?;
    if let Some(path) = &args.save_json {
        std::fs::write(path, text + "\n").map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    Ok(())
}
