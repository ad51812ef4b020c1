//! The ablation's files: what `synergrasp ablate --out DIR` writes from the cells of
//! [`synergrasp_policies::ablation::run`].
use std::path::Path;

use synergrasp_policies::ablation::{AblationConfig, Cell, to_csv, to_markdown};

/// Writes `ablation.csv`, `ablation.json` (the cells), `ablation.md` (the pooled table) and the
/// plots `ablation_success.png` and `ablation_human_likeness.png` into the folder `out`.
pub fn write_ablation(cfg: &AblationConfig, cells: &[Cell], out: &Path) -> Result<(), String> {
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let write = |name: &str, text: String| std::fs::write(out.join(name), text).map_err(|e| format!("cannot write {}: {e}", out.join(name).display()));
    write("ablation.csv", to_csv(cells))?;
    write("ablation.json", serde_json::to_string_pretty(cells).expect("plain values"))?;
    let mut md = format!("# Ablation\n\n{} episodes per cell, seeds {}.. ; pooled over grasp types (mean of the per-type figures).\n\n", cfg.episodes, cfg.seed);
    md += &to_markdown(cells);
    write("ablation.md", md)?;
    crate::plots::ablation_success(&out.join("ablation_success.png"), cells)?;
    crate::plots::ablation_human_likeness(&out.join("ablation_human_likeness.png"), cells)?;
    Ok(())
}
