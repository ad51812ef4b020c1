//! The bar charts: Figs. 8 and 8b (reproduction error per grasp type) and 11 (epsilon of the
//! demonstrated and decoded forces per grasp type).
use std::path::Path;

use plotters::prelude::*;

use super::{DYNAMIC_COLOR, Res, STATIC_COLOR, err, font};
use crate::figures::{DynamicReport, StaticReport};
use crate::grasp_quality::{GraspQualityReport, Group, PAPER_DEMONSTRATED, PAPER_SYNERGY};

/// A bar chart on a segmented axis: per name one bar per series (side by side), and a
/// horizontal line per series at its overall value.
fn bars(path: &Path, caption: &str, y_desc: &str, names: &[&String], series: &[(&str, RGBColor, Vec<f64>, f64)], text: bool) -> Res {
    let width = 140 * names.len().max(8) as u32;
    let root = BitMapBackend::new(path, (width, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    // headroom above the tallest bar for the legend (upper right), so that it covers no bar
    let headroom = if text && series.len() > 1 { 1.4 } else { 1.15 };
    let ymax = series.iter().flat_map(|s| s.2.iter().copied().chain([s.3])).fold(1e-6, f64::max) * headroom;
    let n = names.len().max(1);
    let mut b = ChartBuilder::on(&root);
    b.margin(10);
    if text {
        b.caption(caption, ("sans-serif", 18)).x_label_area_size(40).y_label_area_size(50);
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
            .y_desc(y_desc)
            .label_style(("sans-serif", 11));
        m.draw().map_err(err)?;
    } else {
        m.x_labels(0).y_labels(0).draw().map_err(err)?;
    }
    // each segment is cut into equal slots, one per series, 8 px apart at the segment's edges
    let plot_px = width.saturating_sub(20 + if text { 50 } else { 0 }) as f64;
    let seg = plot_px / n as f64;
    let ns = series.len().max(1);
    let slot = (seg - 16.0) / ns as f64;
    for (si, (label, color, values, overall)) in series.iter().enumerate() {
        let (left, right) = (8.0 + si as f64 * slot, 8.0 + (ns - 1 - si) as f64 * slot);
        let color = *color;
        let drawn = c
            .draw_series(values.iter().enumerate().map(|(i, &v)| {
                let mut r = Rectangle::new([(SegmentValue::Exact(i), 0.0), (SegmentValue::Exact(i + 1), v)], color.filled());
                r.set_margin(0, 0, left as u32, right as u32);
                r
            }))
            .map_err(err)?;
        if text && ns > 1 {
            drawn.label(*label).legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled()));
        }
        c.draw_series(std::iter::once(PathElement::new(vec![(SegmentValue::Exact(0), *overall), (SegmentValue::Last, *overall)], color.mix(0.8).stroke_width(2))))
            .map_err(err)?;
    }
    if text && ns > 1 {
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)
}

/// Fig. 8: reproduction error per grasp type, % of the max force.
pub(super) fn fig8(path: &Path, report: &StaticReport, text: bool) -> Res {
    let names: Vec<&String> = report.per_type.keys().collect();
    let caption = format!("static k={} reproduction error: {:.3} % of {:.1} N (all grasps)", report.k, report.rmse_pct, report.max_force_n);
    let values: Vec<f64> = report.per_type.values().map(|t| t.rmse_pct).collect();
    bars(path, &caption, "RMSE, % of max force", &names, &[("static", STATIC_COLOR, values, report.rmse_pct)], text)
}

/// Fig. 8b: reproduction error per grasp type, static and dynamic side by side (all grasps),
/// lines at the overall values.
pub(super) fn fig8b(path: &Path, st: &StaticReport, dy: &DynamicReport, text: bool) -> Res {
    let names: Vec<&String> = st.per_type.keys().filter(|n| dy.per_type.contains_key(*n)).collect();
    let caption = format!(
        "reproduction error, all grasps: static k={} {:.3} %, dynamic {:.3} % (test split {:.3} %) of {:.1} N",
        st.k, st.rmse_pct, dy.rmse_pct_all, dy.rmse_pct_test, st.max_force_n
    );
    let s: Vec<f64> = names.iter().map(|n| st.per_type[*n].rmse_pct).collect();
    let d: Vec<f64> = names.iter().map(|n| dy.per_type[*n].rmse_pct).collect();
    bars(path, &caption, "RMSE, % of max force", &names, &[("static", STATIC_COLOR, s, st.rmse_pct), ("dynamic", DYNAMIC_COLOR, d, dy.rmse_pct_all)], text)
}

/// Fig. 11: epsilon of the demonstrated, static- and dynamic-decoded forces on the same final
/// contacts per grasp type (bars) and over all grasps (lines), Simox mode
/// (`fig11_grasp_quality_simox.png`, with the paper's values in the caption) and exact mode
/// (`fig11b_grasp_quality_exact.png`).
pub fn fig11(dir: &Path, q: &GraspQualityReport) -> Res {
    let text = font();
    let names: Vec<&String> = q.per_type.keys().collect();
    let colors = [("demonstrated", RGBColor(90, 90, 90)), ("static", STATIC_COLOR), ("dynamic", DYNAMIC_COLOR)];
    for (file, simox) in [("fig11_grasp_quality_simox.png", true), ("fig11b_grasp_quality_exact.png", false)] {
        let pick = |g: &Group| if simox { g.simox.clone() } else { g.exact.clone() };
        let overall = pick(&q.overall);
        let series: Vec<(&str, RGBColor, Vec<f64>, f64)> = colors
            .iter()
            .filter(|(v, _)| overall.contains_key(*v))
            .map(|&(v, color)| (v, color, q.per_type.values().map(|g| pick(g)[v].mean).collect(), overall[v].mean))
            .collect();
        let means: Vec<String> = series.iter().map(|s| if simox { format!("{} {:.3}", s.0, s.3) } else { format!("{} {:.4}", s.0, s.3) }).collect();
        let caption = if simox {
            format!("Fig. 11, Simox epsilon ({} grasps): {} (paper: demonstrated {:.3}, synergy {:.3})", q.num_grasps, means.join(", "), PAPER_DEMONSTRATED, PAPER_SYNERGY)
        } else {
            format!("Fig. 11, exact force-weighted epsilon ({} grasps, forces / F_max): {}", q.num_grasps, means.join(", "))
        };
        bars(&dir.join(file), &caption, if simox { "epsilon (Simox)" } else { "epsilon (exact, forces / F_max)" }, &names, &series, text)?;
    }
    Ok(())
}
