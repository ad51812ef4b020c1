//! The ablation's plots: success per action space and policy, success against human-likeness.
use std::path::Path;

use plotters::prelude::*;
use synergrasp_policies::ablation::{Cell, summary};

use super::err;

const COLORS: [RGBColor; 5] = [RGBColor(127, 127, 127), RGBColor(31, 119, 180), RGBColor(44, 160, 44), RGBColor(214, 39, 40), RGBColor(148, 103, 189)];

/// Success rate per space (x) and policy (bars), one panel per mode, with 95 % intervals
/// pooled as the mean of the per-type interval ends.
pub fn success(path: &Path, cells: &[Cell]) -> Result<(), String> {
    super::plot_font();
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
    super::plot_font();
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
