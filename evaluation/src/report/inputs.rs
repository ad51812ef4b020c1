//! What `REPORT.md` is written from: the stages' JSON files of a `synergrasp reproduce` folder,
//! read into their typed results. A file that is missing, is not JSON or lacks a field is an
//! error that names the file (and serde the field).
use std::path::Path;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use synergrasp_policies::ablation::Cell;
use synergrasp_policies::record::Summary as RecordSummary;

use crate::bench::BenchReport;
use crate::figures::EvaluationReport;

/// The part of a `synergrasp check --save-json` row (`synergrasp_env::trials::HoldTrial`) that
/// the report reads; the row's other fields are ignored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorldCheckPair {
    /// Object name.
    pub object: String,
    /// Grasp type name.
    pub grasp: String,
    /// Whether the grasp held the object.
    pub held: bool,
}

/// The results `REPORT.md` is written from, each from its file in the folder.
#[derive(Clone, Debug)]
pub struct ReportInputs {
    /// `evaluate.json` (`synergrasp evaluate --out`).
    pub evaluation: EvaluationReport,
    /// `world_check.json` (`synergrasp check --save-json`).
    pub world: Vec<WorldCheckPair>,
    /// `ablation/ablation.json` (`synergrasp ablate --out`).
    pub cells: Vec<Cell>,
    /// `bench.json` (`synergrasp bench --json`).
    pub bench: BenchReport,
    /// `demos_summary.json` (`synergrasp demos --save-summary`).
    pub demos: RecordSummary,
    /// `ablation/ablation.md`, empty when missing.
    pub ablation_md: String,
    /// `rl/summary.md` of the Python RL experiment, when it was run.
    pub rl_summary: Option<String>,
}

/// Reads the JSON file `path` as a `T`; the error names the file.
pub fn load_json<T: DeserializeOwned>(path: &Path) -> Result<T, String> {
    let t = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    serde_json::from_str(&t).map_err(|e| format!("{}: {e}", path.display()))
}

impl ReportInputs {
    /// Reads the results of the folder `out`.
    pub fn load(out: &Path) -> Result<ReportInputs, String> {
        Ok(ReportInputs {
            evaluation: load_json(&out.join("evaluate.json"))?,
            world: load_json(&out.join("world_check.json"))?,
            cells: load_json(&out.join("ablation/ablation.json"))?,
            bench: load_json(&out.join("bench.json"))?,
            demos: load_json(&out.join("demos_summary.json"))?,
            ablation_md: std::fs::read_to_string(out.join("ablation/ablation.md")).unwrap_or_default(),
            rl_summary: std::fs::read_to_string(out.join("rl/summary.md")).ok(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_field_is_an_error_that_names_the_file_and_the_field() {
        let dir = std::env::temp_dir().join(format!("synergrasp-report-inputs-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("bench.json");
        // a bench.json whose random workload's `efficiency` was renamed
        let stages = r#""stages_us": {"decode": 1.0, "control": 1.0, "physics": 1.0, "contacts": 1.0, "epsilon": 1.0, "observation": 1.0, "other": 1.0}"#;
        let workload = |eff: &str| format!(r#"{{"physics_steps_per_s": 1.0, "env_steps_per_s": 1.0, "{eff}": 1.0, "sim_seconds_per_s": 1.0, "contacts_per_step": 1.0, "env_steps": 1, {stages}}}"#);
        let text = format!(
            r#"{{"workloads": {{"human_prior": {}, "random": {}}}, "frame_skip": 20, "timestep_s": 0.002,
            "reset_us": 1.0, "decoder_step_us": 1.0, "epsilon_us": null, "epsilon_contacts": 0,
            "vec_env_steps_per_s": 1.0, "num_envs": 8, "threads": 2, "action_type": "dynamic"}}"#,
            workload("efficiency"),
            workload("eff")
        );
        std::fs::write(&path, &text).unwrap();
        let e = load_json::<BenchReport>(&path).unwrap_err();
        assert!(e.contains("bench.json") && e.contains("missing field `efficiency`"), "{e}");
        // with the field, it reads, and the null (a NaN written) is NaN again
        std::fs::write(&path, text.replace("\"eff\"", "\"efficiency\"")).unwrap();
        let b = load_json::<BenchReport>(&path).unwrap();
        assert!(b.epsilon_us.is_nan() && b.frame_skip == 20);
        // a missing file is named too
        let e = ReportInputs::load(&dir).unwrap_err();
        assert!(e.contains("evaluate.json"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn a_world_check_row_reads_as_its_pair() {
        let row = r#"[{"object": "mug", "grasp": "medium_wrap", "held": true, "displacement": 0.001, "lift": 0.1, "warnings": 0, "quality": null}]"#;
        let pairs: Vec<WorldCheckPair> = serde_json::from_str(row).unwrap();
        assert_eq!(pairs, [WorldCheckPair { object: "mug".into(), grasp: "medium_wrap".into(), held: true }]);
    }
}
