//! `synergrasp demos`: records the demonstration data set with the scripted demonstrator.
//!
//! The recording itself (pilot, per-type quotas, parallel deterministic recording, drops counted,
//! normalisation) is [`synergrasp_policies::record::record_dataset`]; its module docs describe
//! it. This command reads the options, shows the progress bars, writes the data set (.npz) and
//! the summary, and prints the per-type table.
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Mutex;

use indicatif::{ProgressBar, ProgressStyle};
use synergrasp_policies::DemoConfig;
use synergrasp_policies::record::{RecordConfig, RecordProgress, record_dataset};

/// Arguments of `synergrasp demos`.
#[derive(clap::Args, Debug)]
pub struct DemosArgs {
    /// Output data set (.npz).
    #[arg(long)]
    pub out: PathBuf,
    /// Seed of the whole data set.
    #[arg(long, default_value_t = RecordConfig::default().seed)]
    pub seed: u64,
    /// Total number of grasps (default 466, the study's); the per-type quotas are scaled.
    #[arg(long, default_value_t = RecordConfig::default().grasps)]
    pub grasps: usize,
    /// Pilot grasps per (object, grasp type) pair: a pair whose pilot grasps never hold is not recorded.
    #[arg(long, default_value_t = RecordConfig::default().pilot)]
    pub pilot: usize,
    /// Attempts per type at most this times its quota (plus 8).
    #[arg(long, default_value_t = RecordConfig::default().max_attempts_factor)]
    pub max_attempts_factor: usize,
    /// Fix max_force_n (N) instead of the 99th percentile of the grasps' peak readings (it must be
    /// at least the largest reading).
    #[arg(long)]
    pub max_force_n: Option<f64>,
    /// Demonstrator settings as a JSON file (fields of DemoConfig; missing ones default).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Also write the recording summary (per type and pair counts) as JSON to this file.
    #[arg(long)]
    pub save_summary: Option<PathBuf>,
    /// Overwrite the output files if they exist.
    #[arg(long)]
    pub force: bool,
    /// Threads (default: all cores). The data set does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
}

/// The progress bars of the two phases.
struct Bars(Mutex<Option<ProgressBar>>);

impl RecordProgress for Bars {
    fn begin(&self, phase: &str, len: usize) {
        let b = ProgressBar::new(len as u64);
        b.set_style(ProgressStyle::with_template("{prefix:>9} [{bar:40}] {pos}/{len} {msg} ({elapsed})").expect("valid template").progress_chars("=> "));
        b.set_prefix(phase.to_string());
        *self.0.lock().unwrap_or_else(|e| e.into_inner()) = Some(b);
    }
    fn set_len(&self, len: usize) {
        if let Some(b) = &*self.0.lock().unwrap_or_else(|e| e.into_inner()) {
            b.set_length(len as u64);
        }
    }
    fn inc(&self) {
        if let Some(b) = &*self.0.lock().unwrap_or_else(|e| e.into_inner()) {
            b.inc(1);
        }
    }
    fn kept(&self, n: usize) {
        if let Some(b) = &*self.0.lock().unwrap_or_else(|e| e.into_inner()) {
            b.set_message(format!("{n} kept"));
        }
    }
    fn end(&self) {
        if let Some(b) = self.0.lock().unwrap_or_else(|e| e.into_inner()).take() {
            b.finish_and_clear();
        }
    }
}

/// Runs the subcommand.
pub fn run(args: &DemosArgs) -> ExitCode {
    match execute(args, &mut std::io::stdout()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("synergrasp demos: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Records the data set of `args` and writes it; the table goes to `w`.
pub fn execute(args: &DemosArgs, w: &mut dyn Write) -> Result<(), String> {
    let io = |e: std::io::Error| format!("cannot print: {e}");
    if args.grasps == 0 {
        return Err("--grasps must be at least 1".into());
    }
    let demo: DemoConfig = match &args.config {
        Some(p) => serde_json::from_str(&std::fs::read_to_string(p).map_err(|e| format!("cannot read {}: {e}", p.display()))?)
            .map_err(|e| format!("{}: {e}", p.display()))?,
        None => DemoConfig::default(),
    };
    let outputs = crate::output::Policy::new(args.force);
    outputs.file("--out", &args.out)?;
    outputs.maybe_file("--save-summary", args.save_summary.as_ref())?;
    let cfg = RecordConfig {
        seed: args.seed,
        grasps: args.grasps,
        pilot: args.pilot,
        max_attempts_factor: args.max_attempts_factor,
        max_force_n: args.max_force_n,
        demo,
        threads: args.threads,
    };
    let rec = record_dataset(&cfg, &Bars(Mutex::new(None))).map_err(|e| match e {
        synergrasp_policies::PolicyError::InvalidValue { field, message } if field == "max_force_n" => format!("--max-force-n {message}"),
        e => e.to_string(),
    })?;
    let ds = &rec.dataset;
    ds.save(&args.out).map_err(|e| e.to_string())?;
    let s = &rec.summary;
    writeln!(w, "{:<20} {:>5} {:>8} {:>8} {:>7} {:>8}  objects", "grasp type", "quota", "recorded", "attempts", "dropped", "unstable").map_err(io)?;
    for t in &s.types {
        let nh = if t.not_holding.is_empty() { String::new() } else { format!("  (not holding: {})", t.not_holding.join(", ")) };
        writeln!(w, "{:<20} {:>5} {:>8} {:>8} {:>7} {:>8}  {}{nh}", t.grasp, t.quota, t.recorded, t.attempts, t.dropped, t.unstable, t.objects.join(", ")).map_err(io)?;
    }
    writeln!(
        w,
        "{} grasps recorded, {} dropped (object not held; in {} of them the physics went unstable too); max_force_n {:.3} N; {} in {:.1} s",
        ds.len(),
        s.dropped,
        s.unstable,
        s.max_force_n,
        args.out.display(),
        s.wall_s
    )
    .map_err(io)?;
    if !rec.not_recordable.is_empty() {
        writeln!(w, "not recordable (no afforded object holds in the pilot): {}", rec.not_recordable.join(", ")).map_err(io)?;
    }
    if let Some(p) = &args.save_summary {
        std::fs::write(p, serde_json::to_string_pretty(s).expect("plain values")).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
    }
    Ok(())
}
