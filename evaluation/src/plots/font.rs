//! The font of the PNG plots: plotters' `ab_glyph` backend draws text only with a registered font.

use std::path::PathBuf;

/// Registers a font for "sans-serif" once (`SYNERGRASP_FONT`, else DejaVu Sans or Arial where the
/// system has them); whether text can be drawn.
pub fn plot_font() -> bool {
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
                if plotters::style::register_font("sans-serif", plotters::style::FontStyle::Normal, b).is_ok() {
                    return true;
                }
            }
        }
        false
    })
}
