//! Figs. 9a and 9b: demonstrated against generated force patterns of one grasp type.
use std::path::Path;

use plotters::prelude::*;
use synergrasp_synergies::dataset::step_time;
use synergrasp_synergies::dynamic::{DynamicModel, DynamicTemporal};
use synergrasp_synergies::taxonomy::grasp_by_feix_id;
use synergrasp_synergies::{CHANNELS, Dataset, NUM_CHANNELS, NUM_STEPS, Pattern, StaticModel};

use super::{COLORS, Res, chart, err, pattern_n};
use crate::static_figures::type_name;

/// The type of Fig. 9: palmar pinch (Feix 9), or the first type of `present` without one.
fn fig9_type(present: &[u8]) -> Option<u8> {
    present.iter().copied().find(|&f| f == 9).or(present.first().copied())
}

/// Demonstrated (left) and generated (right) force patterns of one grasp type, per loaded
/// channel (at most 6), in N, with the `mean` pattern in black.
fn patterns(path: &Path, ds: &Dataset, feix: u8, generated: &[Pattern], mean: &Pattern, space: &str, text: bool) -> Res {
    let name = type_name(feix);
    let g = grasp_by_feix_id(feix);
    let channels: Vec<usize> = (0..NUM_CHANNELS).filter(|&c| g.is_none_or(|g| g.channels.contains(c))).collect();
    let demo: Vec<_> = ds.indices_of_type(feix).iter().map(|&i| pattern_n(&ds.forces[i], ds.max_force_n)).collect();
    let generated: Vec<_> = generated.iter().map(|p| pattern_n(p, ds.max_force_n)).collect();
    let mean = pattern_n(mean, ds.max_force_n);
    let ymax = demo.iter().chain(&generated).flat_map(|p| p.iter().flat_map(|r| channels.iter().map(move |&c| r[c]))).fold(1e-6, f64::max) * 1.05;
    let root = BitMapBackend::new(path, (1000, 240 * channels.len().clamp(1, 6) as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let shown = &channels[..channels.len().min(6)];
    let areas = root.split_evenly((shown.len().max(1), 2));
    for (r, &ch) in shown.iter().enumerate() {
        for (col, (label, pats)) in [("demonstrated", &demo), (space, &generated)].into_iter().enumerate() {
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

/// Fig. 9a: demonstrated and generated (static space) force patterns of a palmar pinch (or of
/// the first type when the data has no palmar pinch); black: the decoded GMR mean.
pub(super) fn fig9a(path: &Path, ds: &Dataset, model: &StaticModel, seed: u64, text: bool) -> Res {
    let Some(feix) = fig9_type(&model.types.iter().map(|t| t.feix_id).collect::<Vec<_>>()) else { return Ok(()) };
    let n = ds.indices_of_type(feix).len().clamp(5, 30);
    let generated = model.generate(feix, n, seed).map_err(|e| e.to_string())?;
    let mean = model.mean_pattern(feix).map_err(|e| e.to_string())?;
    patterns(path, ds, feix, &generated, &mean, "generated", text)
}

/// Fig. 9b: the same for the dynamic space: patterns generated from the type's pooled mean and
/// variance through the step decoder; black: the decoded GMR mean E_g(t), clipped to 0..1.
pub(super) fn fig9b(path: &Path, ds: &Dataset, model: &DynamicModel, temporal: &DynamicTemporal, seed: u64, text: bool) -> Res {
    let Some(feix) = fig9_type(&temporal.types.iter().map(|t| t.feix_id).collect::<Vec<_>>()) else { return Ok(()) };
    let n = ds.indices_of_type(feix).len().clamp(5, 30);
    let generated = temporal.generate(model, feix, n, seed).map_err(|e| e.to_string())?;
    let frames = model.decode(&[temporal.mean_trajectory(feix).map_err(|e| e.to_string())?]).remove(0);
    let mut mean: Pattern = [[0.0; NUM_CHANNELS]; NUM_STEPS];
    for (m, f) in mean.iter_mut().zip(&frames) {
        for c in 0..NUM_CHANNELS {
            m[c] = f[c].clamp(0.0, 1.0);
        }
    }
    patterns(path, ds, feix, &generated, &mean, "generated (dynamic)", text)
}
