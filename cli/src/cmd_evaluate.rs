//! `synergrasp evaluate`: fits the static synergy model (PCA + per-type GMM/GMR) to a data set
//! and reports its figures as JSON, with PNG plots of the paper's Figs. 2, 3, 8 and 9a.
//!
//! JSON: `{"static": {"k", "rmse_n", "rmse_pct", "explained_variance": [18 ratios],
//! "cumulative_explained_variance": [18], "components_95", "num_grasps", "max_force_n",
//! "per_type": {"<name>": {"n", "rmse_n", "rmse_pct"}}}}`. A grasp's RMSE is taken over its
//! 46 x 18 values in N (reproduction through the k synergies, not clipped); `rmse_n` is the mean
//! over grasps; pct = 100 rmse_n / max_force_n.
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use serde::Serialize;
use synergrasp_synergies::taxonomy::grasp_by_feix_id;
use synergrasp_synergies::{Dataset, NUM_CHANNELS, NUM_STEPS, Pattern, StaticConfig, StaticModel};

/// Arguments of `synergrasp evaluate`.
#[derive(clap::Args, Debug)]
pub struct EvaluateArgs {
    /// The data set (.npz).
    #[arg(long)]
    pub data: PathBuf,
    /// Write the figures as JSON here.
    #[arg(long)]
    pub json: PathBuf,
    /// Write PNG plots into this folder (created).
    #[arg(long)]
    pub plots: Option<PathBuf>,
    /// Save the fitted static model (safetensors) here.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// Number of static synergies.
    #[arg(long, default_value_t = 8)]
    pub k: usize,
    /// Seed of the GMM fits and of the generated patterns.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

/// Reproduction error of one grasp type.
#[derive(Clone, Debug, Serialize)]
pub struct TypeError {
    /// Grasps of the type.
    pub n: usize,
    /// Mean over its grasps of the grasp RMSE, N.
    pub rmse_n: f64,
    /// 100 rmse_n / max_force_n.
    pub rmse_pct: f64,
}

/// The static model's figures.
#[derive(Clone, Debug, Serialize)]
pub struct StaticReport {
    /// Number of synergies.
    pub k: usize,
    /// Mean grasp RMSE, N.
    pub rmse_n: f64,
    /// 100 rmse_n / max_force_n.
    pub rmse_pct: f64,
    /// Explained variance ratio of each of the 18 components.
    pub explained_variance: Vec<f64>,
    /// Cumulative explained variance.
    pub cumulative_explained_variance: Vec<f64>,
    /// Components needed for 95 % explained variance.
    pub components_95: usize,
    /// Grasps in the data set.
    pub num_grasps: usize,
    /// max_force_n of the data set.
    pub max_force_n: f64,
    /// Per grasp type, keyed by taxonomy name (sorted by name).
    pub per_type: BTreeMap<String, TypeError>,
}

#[derive(Serialize)]
struct Report {
    #[serde(rename = "static")]
    static_: StaticReport,
}

/// Runs the subcommand.
pub fn run(args: &EvaluateArgs) -> ExitCode {
    match evaluate(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("synergrasp evaluate: {e}");
            ExitCode::FAILURE
        }
    }
}

fn type_name(feix: u8) -> String {
    grasp_by_feix_id(feix).map_or_else(|| format!("feix_{feix}"), |g| g.name.to_string())
}

fn evaluate(args: &EvaluateArgs) -> Result<(), String> {
    let ds = Dataset::load(&args.data).map_err(|e| e.to_string())?;
    let mut cfg = StaticConfig { k: args.k, ..StaticConfig::default() };
    cfg.gmm.seed = args.seed;
    let (model, _) = StaticModel::fit(&ds, &cfg).map_err(|e| e.to_string())?;
    let rmse: Vec<f64> = ds.forces.iter().map(|p| model.reproduction_rmse_n(p)).collect();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
    let mut per_type = BTreeMap::new();
    for feix in ds.grasp_types_present() {
        let idx = ds.indices_of_type(feix);
        let r: Vec<f64> = idx.iter().map(|&i| rmse[i]).collect();
        let m = mean(&r);
        per_type.insert(type_name(feix), TypeError { n: idx.len(), rmse_n: m, rmse_pct: 100.0 * m / ds.max_force_n });
    }
    let rmse_n = mean(&rmse);
    let report = StaticReport {
        k: model.k(),
        rmse_n,
        rmse_pct: 100.0 * rmse_n / ds.max_force_n,
        explained_variance: model.pca.explained_variance_ratio().to_vec(),
        cumulative_explained_variance: model.pca.cumulative_explained_variance().to_vec(),
        components_95: model.pca.components_for(0.95),
        num_grasps: ds.len(),
        max_force_n: ds.max_force_n,
        per_type,
    };
    println!(
        "static k = {}: reproduction RMSE {:.4} N = {:.3} % of max force {:.2} N; {} components for 95 % explained variance",
        report.k, report.rmse_n, report.rmse_pct, report.max_force_n, report.components_95
    );
    let cum: Vec<String> = report.cumulative_explained_variance.iter().map(|v| format!("{v:.4}")).collect();
    println!("cumulative explained variance: {}", cum.join(" "));
    println!("{:<20} {:>4} {:>9} {:>8}", "grasp type", "n", "rmse_n", "rmse_%");
    for (name, t) in &report.per_type {
        println!("{:<20} {:>4} {:>9.4} {:>8.3}", name, t.n, t.rmse_n, t.rmse_pct);
    }
    let json = serde_json::to_string_pretty(&Report { static_: report.clone() }).expect("plain values");
    std::fs::write(&args.json, json).map_err(|e| format!("cannot write {}: {e}", args.json.display()))?;
    if let Some(p) = &args.model {
        model.save(p).map_err(|e| e.to_string())?;
    }
    if let Some(dir) = &args.plots {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        crate::cmd_evaluate::plots::all(dir, &ds, &model, &report, args.seed)?;
    }
    Ok(())
}

/// Pattern helpers shared by the plots.
fn pattern_n(p: &Pattern, max_force_n: f64) -> [[f64; NUM_CHANNELS]; NUM_STEPS] {
    std::array::from_fn(|i| std::array::from_fn(|c| p[i][c] as f64 * max_force_n))
}

mod plots {
    //! The PNG plots (plotters, bitmap backend). Text needs a TrueType font: plotters' `ab_glyph`
    //! feature is given the first of `$SYNERGRASP_FONT` and the usual DejaVu Sans paths that
    //! exists; without one the plots are drawn without any text.
    use plotters::prelude::*;
    use synergrasp_synergies::CHANNELS;
    use synergrasp_synergies::dataset::step_time;

    use super::*;

    type Res = Result<(), String>;

    fn err<E: std::fmt::Display>(e: E) -> String {
        format!("plot: {e}")
    }

    /// Registers a font once; whether text can be drawn.
    fn font() -> bool {
        static OK: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        *OK.get_or_init(|| {
            let mut paths: Vec<PathBuf> = std::env::var_os("SYNERGRASP_FONT").map(PathBuf::from).into_iter().collect();
            for p in [
                "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                "/usr/share/fonts/TTF/DejaVuSans.ttf",
                "/usr/share/fonts/dejavu/DejaVuSans.ttf",
                "/Library/Fonts/Arial.ttf",
                "C:\\Windows\\Fonts\\arial.ttf",
            ] {
                paths.push(p.into());
            }
            for p in paths {
                if let Ok(b) = std::fs::read(&p) {
                    let b: &'static [u8] = Box::leak(b.into_boxed_slice());
                    if plotters::style::register_font("sans-serif", FontStyle::Normal, b).is_ok() {
                        return true;
                    }
                }
            }
            false
        })
    }

    const COLORS: [RGBColor; 3] = [RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(31, 119, 180)];

    /// Writes every plot into `dir`.
    pub fn all(dir: &Path, ds: &Dataset, model: &StaticModel, report: &StaticReport, seed: u64) -> Res {
        let text = font();
        fig2(&dir.join("fig2_synergy_trajectories.png"), ds, model, text)?;
        fig3(&dir.join("fig3_gmr_means.png"), model, text)?;
        fig8(&dir.join("fig8_reproduction_error.png"), report, text)?;
        fig9a(&dir.join("fig9a_palmar_pinch.png"), ds, model, seed, text)?;
        Ok(())
    }

    fn grid(n: usize) -> (usize, usize) {
        let cols = (n as f64).sqrt().ceil().max(1.0) as usize;
        (n.div_ceil(cols).max(1), cols)
    }

    /// A chart in `area` over t in 0..1 and y in `y`, with a caption when text is available.
    fn chart<'a, DB: DrawingBackend + 'a>(
        area: &'a DrawingArea<DB, plotters::coord::Shift>,
        caption: &str,
        x: std::ops::Range<f64>,
        y: std::ops::Range<f64>,
        text: bool,
        x_desc: &str,
        y_desc: &str,
    ) -> Result<ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>, String> {
        let mut b = ChartBuilder::on(area);
        b.margin(8);
        if text {
            b.caption(caption, ("sans-serif", 16)).x_label_area_size(28).y_label_area_size(40);
        }
        let mut c = b.build_cartesian_2d(x, y).map_err(err)?;
        let mut m = c.configure_mesh();
        m.light_line_style(WHITE.mix(0.0));
        if text {
            m.x_desc(x_desc).y_desc(y_desc).x_labels(5).y_labels(5).label_style(("sans-serif", 11));
        } else {
            m.x_labels(0).y_labels(0);
        }
        m.draw().map_err(err)?;
        Ok(c)
    }

    fn range(vals: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
        let (lo, hi) = vals.fold((f64::MAX, f64::MIN), |(l, h), v| (l.min(v), h.max(v)));
        if lo > hi {
            return 0.0..1.0;
        }
        let pad = 0.05 * (hi - lo).max(1e-6);
        (lo - pad)..(hi + pad)
    }

    /// Fig. 2: each grasp's trajectory in the first three synergies over time, one panel per type.
    fn fig2(path: &Path, ds: &Dataset, model: &StaticModel, text: bool) -> Res {
        let types = ds.grasp_types_present();
        let (rows, cols) = grid(types.len());
        let root = BitMapBackend::new(path, (360 * cols as u32, 260 * rows as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let k = model.k();
        let n3 = k.min(3);
        let enc: Vec<Vec<f32>> = ds.forces.iter().map(|p| model.pca.encode_pattern(p)).collect();
        let y = range(enc.iter().flat_map(|s| (0..NUM_STEPS).flat_map(move |i| (0..n3).map(move |a| s[i * k + a] as f64))));
        for (area, &feix) in root.split_evenly((rows, cols)).iter().zip(&types) {
            let mut c = chart(area, &format!("{} (n={})", type_name(feix), ds.indices_of_type(feix).len()), 0.0..1.0, y.clone(), text, "t", "s1 s2 s3")?;
            for i in ds.indices_of_type(feix) {
                for a in 0..n3 {
                    let pts = (0..NUM_STEPS).map(|t| (step_time(t), enc[i][t * k + a] as f64));
                    c.draw_series(LineSeries::new(pts, COLORS[a].mix(0.35).stroke_width(1))).map_err(err)?;
                }
            }
        }
        root.present().map_err(err)
    }

    /// Fig. 3: GMR mean E_g(t) of the first three synergies with +-2 sd, one panel per type.
    fn fig3(path: &Path, model: &StaticModel, text: bool) -> Res {
        let (rows, cols) = grid(model.types.len());
        let root = BitMapBackend::new(path, (360 * cols as u32, 260 * rows as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let k = model.k();
        let n3 = k.min(3);
        let times: Vec<f64> = (0..NUM_STEPS).map(step_time).collect();
        let evals: Vec<(Vec<f64>, Vec<f64>)> = model.types.iter().map(|t| t.gmr.evaluate(&times)).collect();
        let band = |m: &[f64], c: &[f64], i: usize, a: usize, s: f64| m[i * k + a] + s * 2.0 * c[i * k * k + a * k + a].max(0.0).sqrt();
        let y = range(evals.iter().flat_map(|(m, c)| (0..NUM_STEPS).flat_map(move |i| (0..n3).flat_map(move |a| [band(m, c, i, a, -1.0), band(m, c, i, a, 1.0)]))));
        for ((area, t), (m, cv)) in root.split_evenly((rows, cols)).iter().zip(&model.types).zip(&evals) {
            let mut c = chart(area, &format!("{} GMR", type_name(t.feix_id)), 0.0..1.0, y.clone(), text, "t", "E(s1..s3)")?;
            for a in 0..n3 {
                let upper: Vec<(f64, f64)> = (0..NUM_STEPS).map(|i| (times[i], band(m, cv, i, a, 1.0))).collect();
                let lower: Vec<(f64, f64)> = (0..NUM_STEPS).rev().map(|i| (times[i], band(m, cv, i, a, -1.0))).collect();
                let poly: Vec<(f64, f64)> = upper.into_iter().chain(lower).collect();
                c.draw_series(std::iter::once(Polygon::new(poly, COLORS[a].mix(0.15).filled()))).map_err(err)?;
                c.draw_series(LineSeries::new((0..NUM_STEPS).map(|i| (times[i], m[i * k + a])), COLORS[a].stroke_width(2))).map_err(err)?;
            }
        }
        root.present().map_err(err)
    }

    /// Fig. 8: reproduction error per grasp type, % of the max force.
    fn fig8(path: &Path, report: &StaticReport, text: bool) -> Res {
        let root = BitMapBackend::new(path, (140 * report.per_type.len().max(8) as u32, 420)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let names: Vec<&String> = report.per_type.keys().collect();
        let ymax = report.per_type.values().map(|t| t.rmse_pct).fold(report.rmse_pct, f64::max).max(1e-6) * 1.15;
        let n = names.len().max(1);
        let mut b = ChartBuilder::on(&root);
        b.margin(10);
        if text {
            b.caption(format!("static k={} reproduction error: {:.3} % of {:.1} N (all grasps)", report.k, report.rmse_pct, report.max_force_n), ("sans-serif", 18))
                .x_label_area_size(40)
                .y_label_area_size(50);
        }
        // a segmented 0..m has m + 1 segments
        let mut c = b.build_cartesian_2d((0..n - 1).into_segmented(), 0.0..ymax).map_err(err)?;
        let mut m = c.configure_mesh();
        m.disable_x_mesh();
        let lbl = |x: &SegmentValue<usize>| match x {
            SegmentValue::CenterOf(i) => names.get(*i).map_or(String::new(), |s| s.to_string()),
            _ => String::new(),
        };
        if text {
            m.x_labels(n)
                .x_label_formatter(&lbl)
                .x_label_style(("sans-serif", 10))
                .y_desc("RMSE, % of max force")
                .label_style(("sans-serif", 11));
            m.draw().map_err(err)?;
        } else {
            m.x_labels(0).y_labels(0).draw().map_err(err)?;
        }
        c.draw_series(report.per_type.values().enumerate().map(|(i, t)| {
            let mut r = Rectangle::new([(SegmentValue::Exact(i), 0.0), (SegmentValue::Exact(i + 1), t.rmse_pct)], COLORS[2].filled());
            r.set_margin(0, 0, 8, 8);
            r
        }))
        .map_err(err)?;
        c.draw_series(std::iter::once(PathElement::new(vec![(SegmentValue::Exact(0), report.rmse_pct), (SegmentValue::Last, report.rmse_pct)], COLORS[0].stroke_width(2))))
            .map_err(err)?;
        root.present().map_err(err)
    }

    /// Fig. 9a: demonstrated and generated force patterns of a palmar pinch (or of the first type
    /// when the data has no palmar pinch), per loaded channel, in N.
    fn fig9a(path: &Path, ds: &Dataset, model: &StaticModel, seed: u64, text: bool) -> Res {
        let Some(t) = model.types.iter().find(|t| t.feix_id == 9).or(model.types.first()) else { return Ok(()) };
        let feix = t.feix_id;
        let name = type_name(feix);
        let g = grasp_by_feix_id(feix);
        let channels: Vec<usize> = (0..NUM_CHANNELS).filter(|&c| g.is_none_or(|g| g.channels.contains(c))).collect();
        let demo: Vec<_> = ds.indices_of_type(feix).iter().map(|&i| pattern_n(&ds.forces[i], ds.max_force_n)).collect();
        let generated: Vec<_> = model.generate(feix, demo.len().clamp(5, 30), seed).map_err(|e| e.to_string())?.iter().map(|p| pattern_n(p, ds.max_force_n)).collect();
        let mean = pattern_n(&model.mean_pattern(feix).map_err(|e| e.to_string())?, ds.max_force_n);
        let ymax = demo.iter().chain(&generated).flat_map(|p| p.iter().flat_map(|r| channels.iter().map(move |&c| r[c]))).fold(1e-6, f64::max) * 1.05;
        let root = BitMapBackend::new(path, (1000, 240 * channels.len().min(6) as u32)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let shown = &channels[..channels.len().min(6)];
        let areas = root.split_evenly((shown.len(), 2));
        for (r, &ch) in shown.iter().enumerate() {
            for (col, (label, pats)) in [("demonstrated", &demo), ("generated", &generated)].into_iter().enumerate() {
                let area = &areas[2 * r + col];
                let mut c = chart(area, &format!("{name} {label}: {}", CHANNELS[ch].name), 0.0..1.0, 0.0..ymax, text, "t", "N")?;
                for p in pats.iter() {
                    c.draw_series(LineSeries::new((0..NUM_STEPS).map(|i| (step_time(i), p[i][ch])), COLORS[2].mix(0.3))).map_err(err)?;
                }
                c.draw_series(LineSeries::new((0..NUM_STEPS).map(|i| (step_time(i), mean[i][ch])), BLACK.stroke_width(2))).map_err(err)?;
            }
        }
        root.present().map_err(err)
    }
}
