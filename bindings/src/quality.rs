//! The grasp-quality functions of `synergrasp-quality` for Python (`synergrasp.quality`, whose
//! docstrings are the specification): contacts as numpy arrays, every figure computed by the
//! same Rust code as `synergrasp quality` and the environment.
//!
//! - The contacts come as three arrays, `positions` (n, 3), `normals` (n, 3) and `forces` (n,),
//!   float64 (the Python layer converts array-likes); the parameters are named as in the JSON
//!   problem of `synergrasp quality`: `center`, `friction`, `cone_edges`, `torque_scale`.
//! - Wrong shapes and values are `synergrasp.errors.InvalidValueError` (a `ValueError`) naming
//!   the array and the index (`forces[2]: must be a finite number >= 0, got -1`), never an abort.
//! - The computation runs with the GIL released, on a solver per thread (no allocation once
//!   warm).

use std::cell::RefCell;

use numpy::{PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use synergrasp_env::EnvError;
use synergrasp_quality::simox::{SimoxObject as RustSimoxObject, SimoxParams, SurfaceSample};
use synergrasp_quality::{Contact, GraspQuality, QualityError, QualityParams, QualitySolver};

use crate::convert::to_py_err;

/// The most wrench points (contacts x cone edges) a call may ask for: far beyond any grasp
/// (18 contacts x 8 edges are 144), and small enough (200 MB of points) that the allocation
/// cannot fail and abort the interpreter.
const MAX_WRENCH_POINTS: usize = 1 << 22;

thread_local! {
    static SOLVER: RefCell<QualitySolver> = RefCell::new(QualitySolver::new());
}

fn invalid(field: impl Into<String>, message: impl Into<String>) -> EnvError {
    EnvError::InvalidValue { field: field.into(), message: message.into() }
}

/// The Rust error, with the fields of the contacts (`contacts[2].force`) and surface samples
/// (`samples[2].point`) named as the Python arrays are (`forces[2]`, `sample_points[2]`).
fn quality_err(py: Python<'_>, e: QualityError) -> PyErr {
    match e {
        QualityError::InvalidInput { field, reason } => {
            let array = |list: &str, member: &str| {
                let i = field.strip_prefix(list)?.strip_prefix('[')?.strip_suffix(member)?.strip_suffix(']')?;
                i.parse::<usize>().ok()
            };
            let renamed = [
                ("contacts", ".position", "positions"),
                ("contacts", ".normal", "normals"),
                ("contacts", ".force", "forces"),
                ("samples", ".point", "sample_points"),
                ("samples", ".normal", "sample_normals"),
            ]
            .iter()
            .find_map(|(list, member, name)| array(list, member).map(|i| format!("{name}[{i}]")));
            to_py_err(py, invalid(renamed.unwrap_or(field), reason))
        }
        other => PyRuntimeError::new_err(other.to_string()),
    }
}

/// The rows of an (n, k) float64 array.
fn rows<const K: usize>(a: &PyReadonlyArrayDyn<'_, f64>, name: &str, n: Option<usize>) -> Result<Vec<[f64; K]>, EnvError> {
    let shape = a.shape();
    let ok = shape.len() == 2 && shape[1] == K && n.is_none_or(|n| shape[0] == n);
    if !ok {
        let want = match n {
            Some(n) => format!("({n}, {K})"),
            None => format!("(n, {K})"),
        };
        return Err(invalid(name, format!("must have shape {want}, got {shape:?}")));
    }
    let view = a.as_array();
    Ok(view.rows().into_iter().map(|r| std::array::from_fn(|k| r[k])).collect())
}

fn vector<const K: usize>(a: &PyReadonlyArrayDyn<'_, f64>, name: &str) -> Result<[f64; K], EnvError> {
    if a.shape() != [K] {
        return Err(invalid(name, format!("must have shape ({K},), got {:?}", a.shape())));
    }
    let view = a.as_array();
    Ok(std::array::from_fn(|k| view[[k]]))
}

/// Contacts and parameters from the arrays, shapes checked (values are checked by the solver).
fn problem(
    positions: &PyReadonlyArrayDyn<'_, f64>,
    normals: &PyReadonlyArrayDyn<'_, f64>,
    forces: &PyReadonlyArrayDyn<'_, f64>,
    center: &PyReadonlyArrayDyn<'_, f64>,
    friction: f64,
    cone_edges: i64,
    torque_scale: f64,
) -> Result<(Vec<Contact>, QualityParams), EnvError> {
    let p = rows::<3>(positions, "positions", None)?;
    let n = p.len();
    let nrm = rows::<3>(normals, "normals", Some(n))?;
    if forces.shape() != [n] {
        return Err(invalid("forces", format!("must have shape ({n},), one per contact, got {:?}", forces.shape())));
    }
    let f = forces.as_array();
    let contacts = (0..n).map(|i| Contact { position: p[i], normal: nrm[i], force: f[[i]] }).collect();
    let cone_edges = usize::try_from(cone_edges)
        .ok()
        .filter(|&m| m >= 3)
        .ok_or_else(|| invalid("cone_edges", format!("must be at least 3, got {cone_edges}")))?;
    if n.saturating_mul(cone_edges) > MAX_WRENCH_POINTS {
        return Err(invalid(
            "cone_edges",
            format!("{n} contacts x {cone_edges} edges exceed {MAX_WRENCH_POINTS} wrench points"),
        ));
    }
    let params = QualityParams { friction, cone_edges, center: vector::<3>(center, "center")?, torque_scale };
    Ok((contacts, params))
}

/// Runs `f` on this thread's solver with the GIL released.
fn solve<T: Send>(
    py: Python<'_>,
    (contacts, params): (Vec<Contact>, QualityParams),
    f: impl FnOnce(&mut QualitySolver, &[Contact], &QualityParams) -> Result<T, QualityError> + Send,
) -> PyResult<T> {
    py.detach(|| SOLVER.with(|s| f(&mut s.borrow_mut(), &contacts, &params))).map_err(|e| quality_err(py, e))
}

macro_rules! metric {
    ($(#[$doc:meta])* $name:ident, $ty:ty, $call:expr) => {
        $(#[$doc])*
        #[pyfunction]
        #[allow(clippy::too_many_arguments)]
        fn $name(
            py: Python<'_>,
            positions: PyReadonlyArrayDyn<'_, f64>,
            normals: PyReadonlyArrayDyn<'_, f64>,
            forces: PyReadonlyArrayDyn<'_, f64>,
            center: PyReadonlyArrayDyn<'_, f64>,
            friction: f64,
            cone_edges: i64,
            torque_scale: f64,
        ) -> PyResult<$ty> {
            let p = problem(&positions, &normals, &forces, &center, friction, cone_edges, torque_scale)
                .map_err(|e| to_py_err(py, e))?;
            solve(py, p, $call)
        }
    };
}

metric!(
    /// Ferrari-Canny epsilon of the linearised cones with the contact forces.
    quality_epsilon, f64, |s, c, p| s.epsilon(c, p)
);
metric!(
    /// The same with every positive force set to 1.
    quality_epsilon_unit, f64, |s, c, p| s.epsilon_unit(c, p)
);
metric!(
    /// Epsilon of the exact Coulomb cones (certified relative 1e-8).
    quality_epsilon_cone, f64, |s, c, p| s.epsilon_cone(c, p)
);
metric!(
    /// `epsilon_unit > 0`.
    quality_force_closure, bool, |s, c, p| synergrasp_quality::gfo::force_closure(s, c, p)
);
metric!(
    /// All four figures: (epsilon, epsilon_unit, epsilon_cone, force_closure).
    quality_evaluate, (f64, f64, f64, bool), |s, c, p| s
        .evaluate(c, p)
        .map(|q: GraspQuality| (q.epsilon, q.epsilon_unit, q.epsilon_cone, q.force_closure))
);

/// The default parameters of the Rust `QualityParams` (friction, cone_edges, torque_scale) and
/// of `SimoxParams` (simox_friction, simox_cone_edges, simox_quirk): the Python defaults.
#[pyfunction]
fn quality_defaults(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let (q, s) = (QualityParams::default(), SimoxParams::default());
    let d = PyDict::new(py);
    d.set_item("friction", q.friction)?;
    d.set_item("cone_edges", q.cone_edges)?;
    d.set_item("torque_scale", q.torque_scale)?;
    d.set_item("simox_friction", s.friction)?;
    d.set_item("simox_cone_edges", s.cone_edges)?;
    d.set_item("simox_quirk", s.quirk)?;
    Ok(d)
}

/// An object as Simox sees it (centre, torque factor, the cached object-wrench-space value).
#[pyclass(module = "synergrasp._native", frozen)]
pub struct SimoxObject {
    inner: RustSimoxObject,
}

#[pymethods]
impl SimoxObject {
    #[new]
    fn new(
        py: Python<'_>,
        vertices: PyReadonlyArrayDyn<'_, f64>,
        sample_points: PyReadonlyArrayDyn<'_, f64>,
        sample_normals: PyReadonlyArrayDyn<'_, f64>,
        friction: f64,
        cone_edges: i64,
        quirk: bool,
    ) -> PyResult<Self> {
        let read = || -> Result<_, EnvError> {
            let v = rows::<3>(&vertices, "vertices", None)?;
            let pts = rows::<3>(&sample_points, "sample_points", None)?;
            let nrm = rows::<3>(&sample_normals, "sample_normals", Some(pts.len()))?;
            let cone_edges = usize::try_from(cone_edges)
                .ok()
                .filter(|&m| m >= 3)
                .ok_or_else(|| invalid("cone_edges", format!("must be at least 3, got {cone_edges}")))?;
            if pts.len().saturating_mul(cone_edges) > MAX_WRENCH_POINTS {
                return Err(invalid(
                    "cone_edges",
                    format!("{} samples x {cone_edges} edges exceed {MAX_WRENCH_POINTS} wrench points", pts.len()),
                ));
            }
            let samples: Vec<SurfaceSample> = pts.iter().zip(&nrm).map(|(&point, &normal)| SurfaceSample { point, normal }).collect();
            Ok((v, samples, SimoxParams { friction, cone_edges, quirk }))
        };
        let (v, samples, params) = read().map_err(|e| to_py_err(py, e))?;
        let inner = py
            .detach(|| SOLVER.with(|s| RustSimoxObject::new(&mut s.borrow_mut(), &v, &samples, params)))
            .map_err(|e| quality_err(py, e))?;
        Ok(Self { inner })
    }

    /// Simox's figures of a contact set: (epsilon, gws, classic, force_closure).
    fn quality(
        &self,
        py: Python<'_>,
        positions: PyReadonlyArrayDyn<'_, f64>,
        normals: PyReadonlyArrayDyn<'_, f64>,
        forces: PyReadonlyArrayDyn<'_, f64>,
    ) -> PyResult<(f64, f64, f64, bool)> {
        let p = rows::<3>(&positions, "positions", None).map_err(|e| to_py_err(py, e))?;
        let n = p.len();
        let nrm = rows::<3>(&normals, "normals", Some(n)).map_err(|e| to_py_err(py, e))?;
        if forces.shape() != [n] {
            let e = invalid("forces", format!("must have shape ({n},), one per contact, got {:?}", forces.shape()));
            return Err(to_py_err(py, e));
        }
        let f = forces.as_array();
        let contacts: Vec<Contact> = (0..n).map(|i| Contact { position: p[i], normal: nrm[i], force: f[[i]] }).collect();
        let obj = self.inner;
        let q = py
            .detach(|| SOLVER.with(|s| obj.quality(&mut s.borrow_mut(), &contacts)))
            .map_err(|e| quality_err(py, e))?;
        Ok((q.epsilon, q.gws, q.classic, q.force_closure))
    }

    /// Mean of the mesh vertices (m).
    #[getter]
    fn center(&self) -> [f64; 3] {
        self.inner.center
    }

    /// 2 / the largest side of the mesh's bounding box (1/m).
    #[getter]
    fn torque_factor(&self) -> f64 {
        self.inner.torque_factor
    }

    /// The object wrench space's value (the denominator of Simox's epsilon).
    #[getter]
    fn ows(&self) -> f64 {
        self.inner.ows
    }
}

/// Adds the grasp-quality functions and classes to the native module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(quality_epsilon, m)?)?;
    m.add_function(wrap_pyfunction!(quality_epsilon_unit, m)?)?;
    m.add_function(wrap_pyfunction!(quality_epsilon_cone, m)?)?;
    m.add_function(wrap_pyfunction!(quality_force_closure, m)?)?;
    m.add_function(wrap_pyfunction!(quality_evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(quality_defaults, m)?)?;
    m.add_class::<SimoxObject>()?;
    Ok(())
}
