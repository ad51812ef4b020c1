//! Data sets from Python: the evaluation (`synergrasp.evaluation.evaluate`), the same call as
//! `synergrasp evaluate` ([`synergrasp_evaluation::evaluate`]), returned as the JSON that
//! `evaluate --out` writes, and the import of recordings (`synergrasp.glove.import_glove`, as
//! `synergrasp import`), each run with the GIL released. An error is a `ValueError` with the
//! library's message (`synergrasp.evaluation` raises it as its `EvaluationError`); a panic is
//! pyo3's `PanicException`.

use std::path::PathBuf;

use pyo3::exceptions::PyValueError;
use pyo3::panic::PanicException;
use pyo3::prelude::*;
use synergrasp_evaluation::{EvaluateConfig, evaluate};
use synergrasp_synergies::Dataset;

/// The evaluation of the data set `data_path` (.npz) as JSON: see `synergrasp.evaluation.evaluate`.
#[pyfunction]
#[pyo3(signature = (data_path, k, seed, dynamic=None, dynamic_temporal=None))]
pub fn evaluate_json(py: Python<'_>, data_path: PathBuf, k: usize, seed: u64, dynamic: Option<PathBuf>, dynamic_temporal: Option<PathBuf>) -> PyResult<String> {
    let cfg = EvaluateConfig { k, seed, dynamic, dynamic_temporal };
    let run = || -> Result<String, String> {
        let ds = Dataset::load(&data_path).map_err(|e| e.to_string())?;
        Ok(evaluate(&ds, &data_path, &cfg)?.to_json())
    };
    match py.detach(|| crate::convert::guarded(run)) {
        Ok(Ok(json)) => Ok(json),
        Ok(Err(message)) => Err(PyValueError::new_err(message)),
        Err(panic) => Err(PanicException::new_err(format!("internal error in synergrasp during the evaluation (a bug, please report it): {panic}"))),
    }
}

/// Imports a recording folder (`synergrasp import --csv DIR --out FILE`) into `out`; returns
/// the data set's summary as JSON (`grasps`, `max_force_n`, `grasp_type`, `object_id`,
/// `duration_s`). See `synergrasp.glove.import_glove`.
#[pyfunction]
#[pyo3(signature = (csv_dir, out, max_force_n, contact_threshold_n, stable_tolerance, stable_window_s, plateau_window_s))]
#[allow(clippy::too_many_arguments, reason = "the importer's rules, one keyword each, as on the command line")]
pub fn import_glove_json(
    py: Python<'_>,
    csv_dir: PathBuf,
    out: PathBuf,
    max_force_n: Option<f64>,
    contact_threshold_n: f64,
    stable_tolerance: f64,
    stable_window_s: f64,
    plateau_window_s: f64,
) -> PyResult<String> {
    use synergrasp_synergies::import::{ImportConfig, import_folder};
    let cfg = ImportConfig { contact_threshold_n, stable_tolerance, stable_window_s, plateau_window_s };
    let run = || -> Result<String, String> {
        let index = |name: &str| synergrasp_env::objects::objects().iter().position(|o| o.name == name);
        let ds = import_folder(&csv_dir, &cfg, max_force_n, &index).map_err(|e| e.to_string())?;
        ds.save(&out).map_err(|e| e.to_string())?;
        let summary = serde_json::json!({
            "grasps": ds.len(),
            "max_force_n": ds.max_force_n,
            "grasp_type": ds.grasp_type,
            "object_id": ds.object_id,
            "duration_s": ds.duration_s,
        });
        Ok(summary.to_string())
    };
    match py.detach(|| crate::convert::guarded(run)) {
        Ok(Ok(json)) => Ok(json),
        Ok(Err(message)) => Err(PyValueError::new_err(message)),
        Err(panic) => Err(PanicException::new_err(format!("internal error in synergrasp during the import (a bug, please report it): {panic}"))),
    }
}
