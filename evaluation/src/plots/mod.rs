//! The PNG plots of the evaluation (plotters, bitmap backend) and of the ablation. Text needs a
//! TrueType font: plotters' `ab_glyph` feature is given the first of `$SYNERGRASP_FONT` and the
//! usual DejaVu Sans paths that exists ([`plot_font`]); without one the plots are drawn without
//! any text.
//!
//! - [`static_plots`]: Figs. 2 (trajectories in the synergies, `trajectories`), 3 (GMR means,
//!   `gmr`), 8 (error per type, `bars`) and 9a (generated patterns, `patterns`);
//! - [`dynamic_plots`]: Figs. 6, 7, 8b and 9b, the same for the dynamic space;
//! - [`fig11`]: the paper's Fig. 11 (`bars`);
//! - [`ablation_success`], [`ablation_human_likeness`]: the ablation's plots (`ablation`).
use std::path::Path;

use plotters::prelude::*;
use synergrasp_synergies::Gmr;
use synergrasp_synergies::dataset::step_time;
use synergrasp_synergies::dynamic::{DynamicModel, DynamicTemporal};
use synergrasp_synergies::{Dataset, NUM_CHANNELS, NUM_STEPS, Pattern, StaticModel};

use crate::figures::{DynamicReport, StaticReport};

mod ablation;
mod bars;
mod font;
mod gmr;
mod patterns;
mod trajectories;

pub use ablation::{human as ablation_human_likeness, success as ablation_success};
pub use bars::fig11;
pub use font::plot_font;

type Res = Result<(), String>;

fn err<E: std::fmt::Display>(e: E) -> String {
    format!("plot: {e}")
}

/// Whether text can be drawn (a font is registered once, see [`plot_font`]).
fn font() -> bool {
    plot_font()
}

const COLORS: [RGBColor; 3] = [RGBColor(214, 39, 40), RGBColor(44, 160, 44), RGBColor(31, 119, 180)];
const STATIC_COLOR: RGBColor = RGBColor(31, 119, 180);
const DYNAMIC_COLOR: RGBColor = RGBColor(214, 39, 40);

/// Writes the static model's plots into `dir`: Figs. 2, 3, 8 and 9a.
pub fn static_plots(dir: &Path, ds: &Dataset, model: &StaticModel, report: &StaticReport, seed: u64) -> Res {
    let text = font();
    trajectories::fig2(&dir.join("fig2_synergy_trajectories.png"), ds, model, text)?;
    gmr::fig3(&dir.join("fig3_gmr_means.png"), model, text)?;
    bars::fig8(&dir.join("fig8_reproduction_error.png"), report, text)?;
    patterns::fig9a(&dir.join("fig9a_palmar_pinch.png"), ds, model, seed, text)?;
    Ok(())
}

/// Writes the dynamic model's plots into `dir`: Figs. 6, 7, 8b (per-type error, static vs
/// dynamic) and 9b.
pub fn dynamic_plots(dir: &Path, ds: &Dataset, model: &DynamicModel, temporal: &DynamicTemporal, st: &StaticReport, dy: &DynamicReport, seed: u64) -> Res {
    let text = font();
    trajectories::fig6(&dir.join("fig6_dynamic_trajectories.png"), ds, model, temporal, text)?;
    gmr::fig7(&dir.join("fig7_dynamic_gmr_means.png"), temporal, text)?;
    bars::fig8b(&dir.join("fig8b_reproduction_error_static_vs_dynamic.png"), st, dy, text)?;
    patterns::fig9b(&dir.join("fig9b_palmar_pinch_dynamic.png"), ds, model, temporal, seed, text)?;
    Ok(())
}

fn grid(n: usize) -> (usize, usize) {
    let cols = (n as f64).sqrt().ceil().max(1.0) as usize;
    (n.div_ceil(cols).max(1), cols)
}

type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>;

/// A chart in `area` over t in 0..1 and y in `y`, with a caption when text is available.
fn chart<'a, DB: DrawingBackend + 'a>(
    area: &'a DrawingArea<DB, plotters::coord::Shift>,
    caption: &str,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    text: bool,
    x_desc: &str,
    y_desc: &str,
) -> Result<Chart<'a, DB>, String> {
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

/// A GMR evaluated at the 46 steps: mean `[46][dim]` and the standard deviation of each
/// output dimension.
struct Band {
    mean: Vec<Vec<f64>>,
    sd: Vec<Vec<f64>>,
}

impl Band {
    fn of(gmr: &Gmr) -> Band {
        let times: Vec<f64> = (0..NUM_STEPS).map(step_time).collect();
        let (m, c) = gmr.evaluate(&times);
        let k = gmr.out_dim();
        Band {
            mean: (0..NUM_STEPS).map(|i| m[i * k..(i + 1) * k].to_vec()).collect(),
            sd: (0..NUM_STEPS).map(|i| (0..k).map(|a| c[i * k * k + a * k + a].max(0.0).sqrt()).collect()).collect(),
        }
    }
    /// mean + s sd of dimension a at step i.
    fn at(&self, i: usize, a: usize, s: f64) -> f64 {
        self.mean[i][a] + s * self.sd[i][a]
    }
    /// The values of the band edges of dimensions `0..n` at `sds` standard deviations.
    fn edges(&self, n: usize, sds: f64) -> impl Iterator<Item = f64> + '_ {
        (0..NUM_STEPS).flat_map(move |i| (0..n).flat_map(move |a| [self.at(i, a, -sds), self.at(i, a, sds)]))
    }
}

/// Draws the mean of dimension `a` with a filled band of +-`sds` standard deviations.
fn draw_band<DB: DrawingBackend>(c: &mut Chart<'_, DB>, b: &Band, a: usize, sds: f64, color: RGBColor) -> Res {
    let upper = (0..NUM_STEPS).map(|i| (step_time(i), b.at(i, a, sds)));
    let lower = (0..NUM_STEPS).rev().map(|i| (step_time(i), b.at(i, a, -sds)));
    let poly: Vec<(f64, f64)> = upper.chain(lower).collect();
    c.draw_series(std::iter::once(Polygon::new(poly, color.mix(0.15).filled()))).map_err(err)?;
    c.draw_series(LineSeries::new((0..NUM_STEPS).map(|i| (step_time(i), b.mean[i][a])), color.stroke_width(2))).map_err(err)?;
    Ok(())
}

/// A pattern in N.
fn pattern_n(p: &Pattern, max_force_n: f64) -> [[f64; NUM_CHANNELS]; NUM_STEPS] {
std::array::from_fn(|i| std::array::from_fn(|c| p[i][c] as f64 * max_force_n))
}
