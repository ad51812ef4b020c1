//! Figs. 2 and 6: every grasp's trajectory in the first three synergies over time, one panel
//! per grasp type.
use std::path::Path;

use plotters::prelude::*;
use synergrasp_synergies::dataset::step_time;
use synergrasp_synergies::dynamic::{DynamicModel, DynamicTemporal, LATENT};
use synergrasp_synergies::{Dataset, NUM_STEPS, StaticModel};

use super::{Band, COLORS, Res, chart, draw_band, err, grid, range};
use crate::static_figures::type_name;

/// What [`trajectory_panels`] draws: every grasp's trajectory in the first `n3` coordinates
/// over time (`traj[g][i][a]`), optionally each type's GMR mean +-1 sd (`bands`, in the order
/// of the data set's types) and a red circle at the type's mean start point s(0) (`start`).
struct Trajectories<'a> {
    traj: &'a [Vec<Vec<f64>>],
    n3: usize,
    bands: Option<&'a [Band]>,
    start: bool,
    y_desc: &'a str,
}

/// One panel per grasp type of [`Trajectories`].
fn trajectory_panels(path: &Path, ds: &Dataset, p: &Trajectories<'_>, text: bool) -> Res {
    let types = ds.grasp_types_present();
    let (rows, cols) = grid(types.len());
    let root = BitMapBackend::new(path, (360 * cols as u32, 260 * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let colors = &COLORS[..p.n3.min(COLORS.len())];
    let mut y = range(p.traj.iter().flat_map(|s| s.iter().flat_map(|f| f[..colors.len()].iter().copied())));
    if let Some(bands) = p.bands {
        let b = range(bands.iter().flat_map(|b| b.edges(colors.len(), 1.0)));
        y = y.start.min(b.start)..y.end.max(b.end);
    }
    for (ti, (area, &feix)) in root.split_evenly((rows, cols)).iter().zip(&types).enumerate() {
        let idx = ds.indices_of_type(feix);
        let mut c = chart(area, &format!("{} (n={})", type_name(feix), idx.len()), 0.0..1.0, y.clone(), text, "t", p.y_desc)?;
        for &i in &idx {
            for (a, color) in colors.iter().enumerate() {
                let pts = p.traj[i].iter().enumerate().map(|(t, s)| (step_time(t), s[a]));
                c.draw_series(LineSeries::new(pts, color.mix(0.35).stroke_width(1))).map_err(err)?;
            }
        }
        if let Some(b) = p.bands.and_then(|b| b.get(ti)) {
            for (a, color) in colors.iter().enumerate() {
                draw_band(&mut c, b, a, 1.0, *color)?;
            }
        }
        if p.start {
            for a in 0..colors.len() {
                let s0 = idx.iter().map(|&i| p.traj[i][0][a]).sum::<f64>() / idx.len().max(1) as f64;
                c.draw_series(std::iter::once(Circle::new((0.0, s0), 5, COLORS[0].stroke_width(2)))).map_err(err)?;
            }
        }
    }
    root.present().map_err(err)
}

/// Fig. 2: each grasp's trajectory in the first three synergies over time, one panel per type.
pub(super) fn fig2(path: &Path, ds: &Dataset, model: &StaticModel, text: bool) -> Res {
    let k = model.k();
    let traj: Vec<Vec<Vec<f64>>> = ds
        .forces
        .iter()
        .map(|p| {
            let s = model.pca.encode_pattern(p);
            (0..NUM_STEPS).map(|i| s[i * k..(i + 1) * k].iter().map(|&v| v as f64).collect()).collect()
        })
        .collect();
    trajectory_panels(path, ds, &Trajectories { traj: &traj, n3: k.min(3), bands: None, start: false, y_desc: "s1 s2 s3" }, text)
}

/// Fig. 6: each grasp's trajectory in the first three dynamic synergies (latent means) over
/// time, with its type's GMR mean +-1 sd and a red circle at the mean start s(0), one panel
/// per type.
pub(super) fn fig6(path: &Path, ds: &Dataset, model: &DynamicModel, temporal: &DynamicTemporal, text: bool) -> Res {
    let traj: Vec<Vec<Vec<f64>>> =
        model.encode_means(&ds.forces).iter().map(|seq| seq.iter().map(|s| s.iter().map(|&v| v as f64).collect()).collect()).collect();
    // the bands in the order of the data set's types (the temporal model's order, checked)
    let bands: Vec<Band> = ds.grasp_types_present().iter().map(|&f| temporal.type_model(f).map(|t| Band::of(&t.gmr))).collect::<Result<_, _>>().map_err(err)?;
    trajectory_panels(path, ds, &Trajectories { traj: &traj, n3: LATENT.min(3), bands: Some(&bands), start: true, y_desc: "dynamic s1 s2 s3" }, text)
}
