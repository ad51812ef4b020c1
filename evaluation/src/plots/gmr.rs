//! Figs. 3 and 7: the per-type GMR means E_g(t) with their standard-deviation bands.
use std::path::Path;

use plotters::prelude::*;
use synergrasp_synergies::StaticModel;
use synergrasp_synergies::dynamic::{DynamicTemporal, LATENT};

use super::{Band, COLORS, Res, chart, draw_band, err, grid, range};
use crate::static_figures::type_name;

/// Fig. 3: GMR mean E_g(t) of the first three synergies with +-2 sd, one panel per type.
pub(super) fn fig3(path: &Path, model: &StaticModel, text: bool) -> Res {
    let (rows, cols) = grid(model.types.len());
    let root = BitMapBackend::new(path, (360 * cols as u32, 260 * rows as u32)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let n3 = model.k().min(3);
    let bands: Vec<Band> = model.types.iter().map(|t| Band::of(&t.gmr)).collect();
    let y = range(bands.iter().flat_map(|b| b.edges(n3, 2.0)));
    for ((area, t), b) in root.split_evenly((rows, cols)).iter().zip(&model.types).zip(&bands) {
        let mut c = chart(area, &format!("{} GMR", type_name(t.feix_id)), 0.0..1.0, y.clone(), text, "t", "E(s1..s3)")?;
        for (a, color) in COLORS.iter().enumerate().take(n3) {
            draw_band(&mut c, b, a, 2.0, *color)?;
        }
    }
    root.present().map_err(err)
}

/// Fig. 7: the GMR means E_g(t) +-1 sd of all grasp types together, one panel per dynamic
/// synergy (the first three): how the types separate in the dynamic space.
pub(super) fn fig7(path: &Path, temporal: &DynamicTemporal, text: bool) -> Res {
    let n3 = LATENT.min(3);
    let root = BitMapBackend::new(path, (420 * n3 as u32, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let bands: Vec<Band> = temporal.types.iter().map(|t| Band::of(&t.gmr)).collect();
    let y = range(bands.iter().flat_map(|b| b.edges(n3, 1.0)));
    for (a, area) in root.split_evenly((1, n3)).iter().enumerate() {
        let mut c = chart(area, &format!("dynamic s{} GMR by grasp type", a + 1), 0.0..1.0, y.clone(), text, "t", &format!("E(s{})", a + 1))?;
        for (ti, (t, b)) in temporal.types.iter().zip(&bands).enumerate() {
            let color = Palette99::pick(ti).to_rgba();
            let rgb = RGBColor(color.0, color.1, color.2);
            draw_band(&mut c, b, a, 1.0, rgb)?;
            if text && a == 0 {
                // the legend entry: a line series of one point carries the label
                c.draw_series(LineSeries::new(std::iter::once((0.0, b.mean[0][a])), rgb.stroke_width(2)))
                    .map_err(err)?
                    .label(type_name(t.feix_id))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], rgb.stroke_width(2)));
            }
        }
        if text && a == 0 {
            c.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).label_font(("sans-serif", 10)).draw().map_err(err)?;
        }
    }
    root.present().map_err(err)
}
