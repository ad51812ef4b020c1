//! synergrasp-py: the pyo3 layer over `synergrasp-env`, built by maturin as the extension module
//! `synergrasp._native` of the Python package `synergrasp` (bindings/python/synergrasp).
//!
//! The layer is thin, in the manner of huggingface/tokenizers: the Rust core knows nothing of
//! Python; each core type is wrapped in one newtype ([`Env`] over `GraspEnv`, [`VecEnv`] over
//! `VecEnv`); errors are converted in one place ([`to_py_err`]); the Gymnasium and
//! stable-baselines3 classes are written in Python on top of these two.
//!
//! - Observations come back as new numpy float32 arrays (a copy of the Rust buffer, ~150 values:
//!   the Rust buffer is rewritten by the next step, so a view would change under the caller).
//! - `step` and `reset` run with the GIL released (`Python::detach`).
//! - A Rust panic becomes `pyo3_runtime.PanicException` (a `BaseException`, as pyo3 does) and
//!   marks the environment as needing a reset; Python survives it.
//! - An `EnvError` becomes the exception class of its variant, defined in `synergrasp.errors`.


use pyo3::panic::PanicException;
use pyo3::prelude::*;
use synergrasp_env::EnvConfig;

mod convert;
mod env;
mod evaluation;
mod quality;
mod vec_env;

pub use convert::to_py_err;
pub use env::Env;
pub use vec_env::VecEnv;
use convert::parse_config;

/// The default configuration as JSON, every field present: the valid keywords and their defaults.
#[pyfunction]
fn default_config_json() -> String {
    serde_json::to_string(&EnvConfig::default()).expect("EnvConfig serialises")
}

/// Checks a configuration (JSON of an `EnvConfig`) without building an environment; raises the
/// error an environment would.
#[pyfunction]
fn validate_config(py: Python<'_>, config_json: &str) -> PyResult<()> {
    let cfg = parse_config(config_json).map_err(|e| to_py_err(py, e))?;
    cfg.validate().map_err(|e| to_py_err(py, e))
}

/// MuJoCo's warnings since the module was imported, as (kind, count) pairs, most frequent first
/// (a kind is the message without its simulation time).
#[pyfunction]
fn mujoco_warnings() -> Vec<(String, usize)> {
    synergrasp_env::mujoco_warnings::collected()
}

/// The contacts that grasp type `grasp`'s taxonomy entry requires which `forces_n` (18 touch
/// readings, N) does not carry: their summed force is under 0.5 N (see
/// `synergrasp_synergies::taxonomy::GraspType::required_contacts`). Raises ValueError for an
/// unknown grasp type or a list of another length.
#[pyfunction]
fn missing_contacts(grasp: &str, forces_n: Vec<f64>) -> PyResult<Vec<&'static str>> {
    use synergrasp_synergies::{NUM_CHANNELS, taxonomy};
    let g = taxonomy::grasp_by_name(grasp)
        .ok_or_else(|| pyo3::exceptions::PyValueError::new_err(format!("unknown grasp type {grasp:?}; valid: {}", taxonomy::grasp_names().join(", "))))?;
    let f: [f64; NUM_CHANNELS] = forces_n
        .try_into()
        .map_err(|v: Vec<f64>| pyo3::exceptions::PyValueError::new_err(format!("forces_n has {} values; the glove has {NUM_CHANNELS} channels", v.len())))?;
    Ok(g.missing_contacts(&f))
}

/// Every (object, grasp type) pair of the object set, in `synergrasp list objects` order.
#[pyfunction]
fn afforded_pairs() -> Vec<(&'static str, &'static str)> {
    synergrasp_env::objects::objects().iter().flat_map(|o| o.affordances.iter().map(move |(g, _)| (o.name, *g))).collect()
}

/// The native module `synergrasp._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // MuJoCo's default handler would print every warning and append it to MUJOCO_LOG.TXT in the
    // user's working directory; an unstable episode already ends with info["sim_unstable"]
    synergrasp_env::mujoco_warnings::install();
    m.add_function(wrap_pyfunction!(mujoco_warnings, m)?)?;
    m.add_class::<Env>()?;
    m.add_class::<VecEnv>()?;
    m.add_function(wrap_pyfunction!(default_config_json, m)?)?;
    m.add_function(wrap_pyfunction!(validate_config, m)?)?;
    m.add_function(wrap_pyfunction!(missing_contacts, m)?)?;
    m.add_function(wrap_pyfunction!(afforded_pairs, m)?)?;
    quality::register(m)?;
    m.add_function(wrap_pyfunction!(evaluation::evaluate_json, m)?)?;
    m.add_function(wrap_pyfunction!(evaluation::import_glove_json, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // the shipped assets this module embeds, in the checkout it was built from: no command writes there
    m.add("SHIPPED_ASSETS_DIR", concat!(env!("CARGO_MANIFEST_DIR"), "/../env/assets"))?;
    // pyo3's exception for a Rust panic (a BaseException), so that Python code can name it
    m.add("PanicException", m.py().get_type::<PanicException>())?;
    Ok(())
}
