//! `synergrasp ablate --config FILE.toml --out DIR`: the synergy-space ablation.
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use indicatif::{ProgressBar, ProgressStyle};
use synergrasp_policies::ablation::{AblationConfig, Cell, run, summary, to_csv, to_markdown};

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

/// Runs the ablation and writes its files; returns the cells.
pub fn ablate(cfg: &AblationConfig, out: &Path) -> Result<Vec<Cell>, String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let types = cfg.grasp_types.len().max(if cfg.grasp_types.is_empty() { 6 } else { 0 });
    let bar = ProgressBar::new((cfg.spaces.len() * cfg.modes.len() * types) as u64);
    bar.set_style(ProgressStyle::with_template("ablation {bar:30} {pos}/{len} cells {elapsed_precise} eta {eta}").expect("valid template"));
    let cells = run(cfg, |n| bar.set_position(n as u64)).map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    let write = |name: &str, text: String| std::fs::write(out.join(name), text).map_err(|e| format!("cannot write {}: {e}", out.join(name).display()));
    write("ablation.csv", to_csv(&cells))?;
    write("ablation.json", serde_json::to_string_pretty(&cells).expect("plain values"))?;
    let mut md = format!("# Ablation\n\n{} episodes per cell, seeds {}.. ; pooled over grasp types (mean of the per-type figures).\n\n", cfg.episodes, cfg.seed);
    md += &to_markdown(&cells);
    write("ablation.md", md)?;
    plots::success(&out.join("ablation_success.png"), &cells)?;
    plots::human(&out.join("ablation_human_likeness.png"), &cells)?;
    Ok(cells)
}

/// Runs the subcommand.
pub fn run_cmd(args: &AblateArgs) -> ExitCode {
    let mut cfg = match load_config(args.config.as_deref()) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("synergrasp ablate: {e}");
            return ExitCode::from(2);
        }
    };
    if let Some(n) = args.episodes {
        cfg.episodes = n;
    }
    if let Some(d) = &args.data {
        cfg.data = d.clone();
    }
    if let Err(e) = crate::output::Policy::new(args.force).folder("--out", &args.out) {
        eprintln!("synergrasp ablate: {e}");
        return ExitCode::from(2);
    }
    match ablate(&cfg, &args.out) {
        Ok(cells) => {
            println!("{}", to_markdown(&cells));
            println!("written to {}", args.out.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("synergrasp ablate: {e}");
            ExitCode::from(2)
        }
    }
}

mod plots {
    use plotters::prelude::*;

    use super::*;

    fn err<E: std::fmt::Display>(e: E) -> String {
        format!("plot: {e}")
    }

    const COLORS: [RGBColor; 5] = [RGBColor(127, 127, 127), RGBColor(31, 119, 180), RGBColor(44, 160, 44), RGBColor(214, 39, 40), RGBColor(148, 103, 189)];

    /// Success rate per space (x) and policy (bars), one panel per mode, with 95 % intervals
    /// pooled as the mean of the per-type interval ends.
    pub fn success(path: &Path, cells: &[Cell]) -> Result<(), String> {
        crate::plot_font();
        let sum = summary(cells);
        let modes: Vec<String> = dedup(sum.iter().map(|r| r.1.clone()));
        let spaces: Vec<String> = dedup(sum.iter().map(|r| r.0.clone()));
        let policies: Vec<String> = dedup(sum.iter().map(|r| r.2.clone()));
        let root = BitMapBackend::new(path, (560 * modes.len().max(1) as u32, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        for (panel, mode) in root.split_evenly((1, modes.len().max(1))).iter().zip(&modes) {
            let mut c = ChartBuilder::on(panel)
                .margin(12)
                .caption(format!("success rate, {mode}"), ("sans-serif", 18))
                .x_label_area_size(35)
                .y_label_area_size(45)
                // headroom above 1 for the legend
                .build_cartesian_2d(0.0..spaces.len() as f64, 0.0..1.35)
                .map_err(err)?;
            let sp = spaces.clone();
            c.configure_mesh()
                .disable_x_mesh()
                .y_max_light_lines(1)
                .x_labels(spaces.len() * 2 + 1)
                .x_label_formatter(&move |x| {
                    let i = x.floor() as usize;
                    if (x - i as f64 - 0.5).abs() < 0.01 { sp.get(i).cloned().unwrap_or_default() } else { String::new() }
                })
                .y_desc("success")
                .draw()
                .map_err(err)?;
            let w = 0.8 / policies.len().max(1) as f64;
            for (pi, p) in policies.iter().enumerate() {
                let color = COLORS[pi % COLORS.len()];
                let mut bars = Vec::new();
                let mut whiskers = Vec::new();
                for (si, s) in spaces.iter().enumerate() {
                    let sel: Vec<&Cell> = cells.iter().filter(|c| &c.space == s && &c.mode == mode && &c.policy == p).collect();
                    if sel.is_empty() {
                        continue;
                    }
                    let n = sel.len() as f64;
                    let (m, lo, hi) = sel.iter().fold((0.0, 0.0, 0.0), |a, c| (a.0 + c.success.mean / n, a.1 + c.success.lo / n, a.2 + c.success.hi / n));
                    let x0 = si as f64 + 0.1 + pi as f64 * w;
                    bars.push(Rectangle::new([(x0, 0.0), (x0 + w * 0.9, m)], color.filled()));
                    let xm = x0 + w * 0.45;
                    whiskers.push(PathElement::new(vec![(xm, lo), (xm, hi)], BLACK.stroke_width(1)));
                }
                c.draw_series(bars).map_err(err)?.label(p.clone()).legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled()));
                c.draw_series(whiskers).map_err(err)?;
            }
            c.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).label_font(("sans-serif", 12)).position(SeriesLabelPosition::UpperMiddle).draw().map_err(err)?;
        }
        root.present().map_err(err)
    }

    /// Success against human-likeness (RMSE to the nearest demonstration), one point per cell.
    pub fn human(path: &Path, cells: &[Cell]) -> Result<(), String> {
        crate::plot_font();
        let root = BitMapBackend::new(path, (640, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let xmax = cells.iter().map(|c| c.human_rmse_n.mean).filter(|v| v.is_finite()).fold(0.1, f64::max) * 1.1;
        let mut c = ChartBuilder::on(&root)
            .margin(12)
            .caption("success vs. force pattern RMSE to the nearest demonstration", ("sans-serif", 16))
            .x_label_area_size(40)
            .y_label_area_size(45)
            .build_cartesian_2d(0.0..xmax, 0.0..1.05)
            .map_err(err)?;
        c.configure_mesh().x_desc("RMSE to nearest demonstration (N)").y_desc("success").draw().map_err(err)?;
        let spaces: Vec<String> = dedup(cells.iter().map(|c| c.space.clone()));
        for (si, s) in spaces.iter().enumerate() {
            let color = COLORS[si % COLORS.len()];
            let pts: Vec<(f64, f64)> = cells.iter().filter(|c| &c.space == s && c.human_rmse_n.mean.is_finite()).map(|c| (c.human_rmse_n.mean, c.success.mean)).collect();
            c.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, color.filled()))).map_err(err)?.label(s.clone()).legend(move |(x, y)| Circle::new((x + 6, y), 4, color.filled()));
        }
        c.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).label_font(("sans-serif", 12)).draw().map_err(err)?;
        root.present().map_err(err)
    }

    fn dedup(it: impl Iterator<Item = String>) -> Vec<String> {
        let mut v: Vec<String> = Vec::new();
        for s in it {
            if !v.contains(&s) {
                v.push(s);
            }
        }
        v
    }
}
