//! The evaluation of a data set from Python (`synergrasp.evaluation.evaluate`): the same call as
//! `synergrasp evaluate` ([`synergrasp_evaluation::evaluate`]), returned as the JSON that
//! `evaluate --out` writes, run with the GIL released. An error is a `ValueError` with the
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
