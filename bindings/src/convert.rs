//! The conversions every class of the module shares: `EnvError` into its Python exception, a
//! panic into `PanicException`, numpy arrays in and out, a step's info as a dict.

use std::panic::{AssertUnwindSafe, catch_unwind};

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyRuntimeError;
use pyo3::panic::PanicException;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyString, PyType};
use pyo3::intern;
use synergrasp_env::{EnvConfig, EnvError, StepInfo};

/// The Python exception class of each `EnvError` variant (attribute names in `synergrasp.errors`).
pub(crate) fn error_class_name(e: &EnvError) -> &'static str {
    match e {
        EnvError::UnknownObject { .. } => "UnknownObjectError",
        EnvError::UnknownGrasp { .. } => "UnknownGraspError",
        EnvError::NotAfforded { .. } => "NotAffordedError",
        EnvError::Compile { .. } => "CompileError",
        EnvError::InvalidValue { .. } => "InvalidValueError",
        EnvError::Model { .. } => "ModelError",
        EnvError::InvalidAction { .. } => "InvalidActionError",
        EnvError::NeedsReset { .. } => "NeedsResetError",
    }
}

static ERRORS_MODULE: PyOnceLock<Py<PyModule>> = PyOnceLock::new();

/// The one conversion of an `EnvError` into a Python exception: the class of its variant from
/// `synergrasp.errors` (all subclasses of `synergrasp.SynergraspError`), the message of its
/// `Display`. If that module cannot be imported (the native module used outside its package),
/// a `RuntimeError` with the same message.
pub fn to_py_err(py: Python<'_>, e: EnvError) -> PyErr {
    let class = ERRORS_MODULE
        .get_or_try_init(py, || py.import("synergrasp.errors").map(Bound::unbind))
        .and_then(|m| m.bind(py).getattr(error_class_name(&e)))
        .and_then(|c| c.cast_into::<PyType>().map_err(PyErr::from));
    match class {
        Ok(c) => PyErr::from_type(c, e.to_string()),
        Err(_) => PyRuntimeError::new_err(e.to_string()),
    }
}

/// Runs `f`, turning a panic into its message.
pub(crate) fn guarded<T>(f: impl FnOnce() -> T) -> std::result::Result<T, String> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|payload| {
        payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".to_owned())
    })
}

pub(crate) fn panic_err(what: &str, message: &str) -> PyErr {
    PanicException::new_err(format!(
        "internal error in synergrasp during {what} (a bug, please report it): {message}; the environment must be reset before it steps again"
    ))
}

pub(crate) fn poisoned_err() -> EnvError {
    EnvError::NeedsReset { message: "a previous call failed with an internal error (PanicException); call reset".into() }
}

pub(crate) fn parse_config(config_json: &str) -> Result<EnvConfig, EnvError> {
    EnvConfig::from_json(config_json)
}

/// The info of a step as a dict: the `StepInfo` fields by name, arrays as numpy float64.
pub(crate) fn info_dict<'py>(py: Python<'py>, i: &StepInfo) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(intern!(py, "object"), PyString::intern(py, i.object))?;
    d.set_item(intern!(py, "grasp_type"), PyString::intern(py, i.grasp_type))?;
    d.set_item(intern!(py, "step"), i.step)?;
    d.set_item(intern!(py, "epsilon"), i.epsilon)?;
    d.set_item(intern!(py, "epsilon_unit"), i.epsilon_unit)?;
    d.set_item(intern!(py, "quality"), i.quality)?;
    d.set_item(intern!(py, "force_closure"), i.force_closure)?;
    d.set_item(intern!(py, "is_success"), i.is_success)?;
    d.set_item(intern!(py, "dropped"), i.dropped)?;
    d.set_item(intern!(py, "sim_unstable"), i.sim_unstable)?;
    d.set_item(intern!(py, "num_contacts"), i.num_contacts)?;
    d.set_item(intern!(py, "displacement_m"), i.displacement_m)?;
    d.set_item(intern!(py, "measured_forces"), PyArray1::from_slice(py, &i.measured_forces))?;
    d.set_item(intern!(py, "target_forces"), PyArray1::from_slice(py, &i.target_forces))?;
    d.set_item(intern!(py, "reward_quality"), i.reward_quality)?;
    d.set_item(intern!(py, "reward_epsilon"), i.reward_epsilon)?;
    d.set_item(intern!(py, "reward_hold"), i.reward_hold)?;
    d.set_item(intern!(py, "reward_effort"), i.reward_effort)?;
    d.set_item(intern!(py, "reward_drop"), i.reward_drop)?;
    d.set_item(intern!(py, "object_scales"), PyArray1::from_slice(py, &i.object_scales))?;
    Ok(d)
}

/// Copies a numpy float32 array of exactly `shape` into `out`; anything else is an
/// `InvalidAction` error that names the shape expected.
pub(crate) fn read_actions(array: &PyReadonlyArrayDyn<'_, f32>, shape: &[usize], out: &mut [f32]) -> Result<(), EnvError> {
    if array.shape() != shape {
        let name = if shape.len() == 1 { "action" } else { "actions" };
        return Err(EnvError::InvalidAction { message: format!("the {name} has shape {:?}; shape {shape:?} is needed", array.shape()) });
    }
    match array.as_slice() {
        Ok(s) => out.copy_from_slice(s),
        // not contiguous: element by element, in C order
        Err(_) => {
            for (o, v) in out.iter_mut().zip(array.as_array().iter()) {
                *o = *v;
            }
        }
    }
    Ok(())
}

pub(crate) fn structure(env: &synergrasp_env::GraspEnv) -> Vec<(&'static str, usize, usize)> {
    env.observation_structure().iter().map(|s| (s.name, s.start, s.len)).collect()
}

pub(crate) fn mocap_pos<'py>(py: Python<'py>, w: &synergrasp_env::World) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let v: Vec<f64> = w.data.mocap_pos().iter().flatten().copied().collect();
    PyArray1::from_vec(py, v).reshape([w.data.mocap_pos().len(), 3])
}

pub(crate) fn mocap_quat<'py>(py: Python<'py>, w: &synergrasp_env::World) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let v: Vec<f64> = w.data.mocap_quat().iter().flatten().copied().collect();
    PyArray1::from_vec(py, v).reshape([w.data.mocap_quat().len(), 4])
}
