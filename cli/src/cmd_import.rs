//! `synergrasp import --csv DIR --out FILE.npz`: real (glove) recordings to a data set, and
//! `synergrasp export-csv --data FILE.npz --out DIR`: a data set's grasps as such recordings.
//! The format (CSV files and `manifest.csv`) and the cutting rules are
//! [`synergrasp_synergies::import`]'s.
use std::collections::BTreeMap;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use synergrasp_env::objects::objects;
use synergrasp_synergies::Dataset;
use synergrasp_synergies::import::{ImportConfig, import_folder, write_folder};
use synergrasp_synergies::taxonomy::grasp_by_feix_id;

/// Arguments of `synergrasp import`.
#[derive(clap::Args, Debug)]
pub struct ImportArgs {
    /// The recording folder: CSV files (time in s, then the 18 forces in N; a header may name the
    /// columns after the channels) and manifest.csv (`file,grasp_type,object`, one row per grasp;
    /// grasp types and objects by name or number).
    #[arg(long)]
    pub csv: PathBuf,
    /// Output data set (.npz, the format of `synergrasp demos`).
    #[arg(long)]
    pub out: PathBuf,
    /// The force that 1.0 stands for (N) [default: the largest resampled force of the files].
    #[arg(long)]
    pub max_force_n: Option<f64>,
    /// First contact: the first sample whose total force exceeds this (N).
    #[arg(long, default_value_t = ImportConfig::default().contact_threshold_n)]
    pub contact_threshold_n: f64,
    /// Stable grasp: the total force stays within the plateau times (1 +- this) ...
    #[arg(long, default_value_t = ImportConfig::default().stable_tolerance)]
    pub stable_tolerance: f64,
    /// ... for this long (s).
    #[arg(long, default_value_t = ImportConfig::default().stable_window_s)]
    pub stable_window_s: f64,
    /// The plateau: the mean total force over this last part of the recording (s).
    #[arg(long, default_value_t = ImportConfig::default().plateau_window_s)]
    pub plateau_window_s: f64,
    /// Overwrite --out if it exists.
    #[arg(long)]
    pub force: bool,
}

/// Arguments of `synergrasp export-csv`.
#[derive(clap::Args, Debug)]
pub struct ExportCsvArgs {
    /// The data set (.npz).
    #[arg(long)]
    pub data: PathBuf,
    /// Output recording folder (created): grasp_<i>.csv per grasp and manifest.csv.
    #[arg(long)]
    pub out: PathBuf,
    /// Only the first N grasps of each grasp type [default: every grasp].
    #[arg(long)]
    pub per_type: Option<usize>,
    /// Write into a non-empty --out (files of the same names are replaced).
    #[arg(long)]
    pub force: bool,
}

fn object_index(name: &str) -> Option<usize> {
    objects().iter().position(|o| o.name == name)
}

/// Runs `synergrasp import`.
pub fn run_import(args: &ImportArgs) -> ExitCode {
    report("import", import(args, &mut std::io::stdout()))
}

/// Runs `synergrasp export-csv`.
pub fn run_export(args: &ExportCsvArgs) -> ExitCode {
    report("export-csv", export(args, &mut std::io::stdout()))
}

fn report(command: &str, r: Result<(), String>) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("synergrasp {command}: {e}");
            ExitCode::from(2)
        }
    }
}

/// Imports `args.csv` into `args.out`; the summary goes to `w`.
pub fn import(args: &ImportArgs, w: &mut dyn Write) -> Result<(), String> {
    crate::output::Policy::new(args.force).file("--out", &args.out)?;
    let cfg = ImportConfig {
        contact_threshold_n: args.contact_threshold_n,
        stable_tolerance: args.stable_tolerance,
        stable_window_s: args.stable_window_s,
        plateau_window_s: args.plateau_window_s,
    };
    let ds = import_folder(&args.csv, &cfg, args.max_force_n, &object_index).map_err(|e| e.to_string())?;
    ds.save(&args.out).map_err(|e| e.to_string())?;
    let mut per_type: BTreeMap<&str, usize> = BTreeMap::new();
    for &g in &ds.grasp_type {
        *per_type.entry(grasp_by_feix_id(g).map_or("?", |t| t.name)).or_default() += 1;
    }
    let mut durations = ds.duration_s.clone().unwrap_or_default();
    durations.sort_by(f64::total_cmp);
    let median = durations.get(durations.len() / 2).copied().unwrap_or(f64::NAN);
    let types = per_type.iter().map(|(g, n)| format!("{g} {n}")).collect::<Vec<_>>().join(", ");
    writeln!(w, "imported {} grasps into {} (max_force_n {:.3} N; median first contact to stable grasp {median:.3} s): {types}", ds.len(), args.out.display(), ds.max_force_n)
        .map_err(|e| e.to_string())
}

/// Writes the grasps of `args.data` as a recording folder; the summary goes to `w`.
pub fn export(args: &ExportCsvArgs, w: &mut dyn Write) -> Result<(), String> {
    let ds = Dataset::load(&args.data).map_err(|e| e.to_string())?;
    crate::output::Policy::new(args.force).folder("--out", &args.out)?;
    let mut taken: BTreeMap<u8, usize> = BTreeMap::new();
    let indices: Vec<usize> = (0..ds.len())
        .filter(|&i| {
            let n = taken.entry(ds.grasp_type[i]).or_default();
            *n += 1;
            args.per_type.is_none_or(|k| *n <= k)
        })
        .collect();
    let names = objects();
    write_folder(&ds, &indices, &args.out, &|i| names.get(i).map_or_else(|| i.to_string(), |o| o.name.to_string())).map_err(|e| e.to_string())?;
    writeln!(w, "wrote {} grasps of {} into {} (manifest.csv and one CSV per grasp)", indices.len(), args.data.display(), args.out.display()).map_err(|e| e.to_string())
}
