//! `synergrasp ablate --config FILE.toml --out DIR`: the synergy-space ablation.
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use indicatif::{ProgressBar, ProgressStyle};
use synergrasp_policies::ablation::{AblationConfig, Cell, run, to_markdown};

/// Arguments of `synergrasp ablate`.
#[derive(clap::Args, Debug)]
pub struct AblateArgs {
    /// The ablation's configuration (TOML: spaces, modes, policies, grasp_types, episodes, seed,
    /// data, [env]); default: the built-in one, which `configs/ablation.toml` spells out.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Output folder: ablation.csv, ablation.json, ablation.md, ablation_success.png,
    /// ablation_human_likeness.png.
    #[arg(long)]
    pub out: PathBuf,
    /// Episodes per cell (overrides the configuration).
    #[arg(long)]
    pub episodes: Option<usize>,
    /// The demonstrations (overrides the configuration's `data`).
    #[arg(long)]
    pub data: Option<PathBuf>,
    /// Write into --out even when it is not empty (its files of the same names are replaced).
    #[arg(long)]
    pub force: bool,
}

/// Loads a configuration file.
pub fn load_config(path: Option<&Path>) -> Result<AblationConfig, String> {
    match path {
        None => Ok(AblationConfig::default()),
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
            toml::from_str(&text).map_err(|e| format!("{}: {e}", p.display()))
        }
    }
}

/// Runs the ablation with a progress bar and writes its files ([`synergrasp_evaluation::write_ablation`]); returns the cells.
pub fn ablate(cfg: &AblationConfig, out: &Path) -> Result<Vec<Cell>, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let types = cfg.grasp_types.len().max(if cfg.grasp_types.is_empty() { 6 } else { 0 });
    let bar = ProgressBar::new((cfg.spaces.len() * cfg.modes.len() * types) as u64);
    bar.set_style(ProgressStyle::with_template("ablation {bar:30} {pos}/{len} cells {elapsed_precise} eta {eta}").expect("valid template"));
    let cells = run(cfg, |n| bar.set_position(n as u64)).map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    synergrasp_evaluation::write_ablation(cfg, &cells, out)?;
    Ok(cells)
}

/// Runs the subcommand.
pub fn run_cmd(args: &AblateArgs) -> ExitCode {
    match execute(args, &mut std::io::stdout()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("synergrasp ablate: {e}");
            ExitCode::from(2)
        }
    }
}

/// Runs the ablation of `args`; the table goes to `w`.
pub fn execute(args: &AblateArgs, w: &mut dyn Write) -> Result<(), String> {
    let mut cfg = load_config(args.config.as_deref())?;
    if let Some(n) = args.episodes {
        cfg.episodes = n;
    }
    if let Some(d) = &args.data {
        cfg.data = d.clone();
    }
    crate::output::Policy::new(args.force).folder("--out", &args.out)?;
    let cells = ablate(&cfg, &args.out)?;
    writeln!(w, "{}\nwritten to {}", to_markdown(&cells), args.out.display()).map_err(|e| format!("cannot print: {e}"))
}
