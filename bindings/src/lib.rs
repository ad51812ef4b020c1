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

use std::panic::{AssertUnwindSafe, catch_unwind};

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyRuntimeError;
use pyo3::panic::PanicException;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyList, PyString, PyType};
use pyo3::intern;
use synergrasp_env::{EnvConfig, EnvError, StepInfo};

mod quality;
mod evaluation;

/// The Python exception class of each `EnvError` variant (attribute names in `synergrasp.errors`).
fn error_class_name(e: &EnvError) -> &'static str {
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
fn guarded<T>(f: impl FnOnce() -> T) -> std::result::Result<T, String> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|payload| {
        payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".to_owned())
    })
}

fn panic_err(what: &str, message: &str) -> PyErr {
    PanicException::new_err(format!(
        "internal error in synergrasp during {what} (a bug, please report it): {message}; the environment must be reset before it steps again"
    ))
}

fn poisoned_err() -> EnvError {
    EnvError::NeedsReset { message: "a previous call failed with an internal error (PanicException); call reset".into() }
}

fn parse_config(config_json: &str) -> Result<EnvConfig, EnvError> {
    EnvConfig::from_json(config_json)
}

/// The info of a step as a dict: the `StepInfo` fields by name, arrays as numpy float64.
fn info_dict<'py>(py: Python<'py>, i: &StepInfo) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(intern!(py, "object"), PyString::intern(py, i.object))?;
    d.set_item(intern!(py, "grasp_type"), PyString::intern(py, i.grasp_type))?;
    d.set_item(intern!(py, "step"), i.step)?;
    d.set_item(intern!(py, "epsilon"), i.epsilon)?;
    d.set_item(intern!(py, "epsilon_unit"), i.epsilon_unit)?;
    d.set_item(intern!(py, "force_closure"), i.force_closure)?;
    d.set_item(intern!(py, "is_success"), i.is_success)?;
    d.set_item(intern!(py, "dropped"), i.dropped)?;
    d.set_item(intern!(py, "sim_unstable"), i.sim_unstable)?;
    d.set_item(intern!(py, "num_contacts"), i.num_contacts)?;
    d.set_item(intern!(py, "displacement_m"), i.displacement_m)?;
    d.set_item(intern!(py, "measured_forces"), PyArray1::from_slice(py, &i.measured_forces))?;
    d.set_item(intern!(py, "target_forces"), PyArray1::from_slice(py, &i.target_forces))?;
    d.set_item(intern!(py, "reward_epsilon"), i.reward_epsilon)?;
    d.set_item(intern!(py, "reward_hold"), i.reward_hold)?;
    d.set_item(intern!(py, "reward_effort"), i.reward_effort)?;
    d.set_item(intern!(py, "reward_drop"), i.reward_drop)?;
    d.set_item(intern!(py, "object_scales"), PyArray1::from_slice(py, &i.object_scales))?;
    Ok(d)
}

/// Copies a numpy float32 array of exactly `shape` into `out`; anything else is an
/// `InvalidAction` error that names the shape expected.
fn read_actions(array: &PyReadonlyArrayDyn<'_, f32>, shape: &[usize], out: &mut [f32]) -> Result<(), EnvError> {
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

fn structure(env: &synergrasp_env::GraspEnv) -> Vec<(&'static str, usize, usize)> {
    env.observation_structure().iter().map(|s| (s.name, s.start, s.len)).collect()
}

fn mocap_pos<'py>(py: Python<'py>, w: &synergrasp_env::World) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let v: Vec<f64> = w.data.mocap_pos().iter().flatten().copied().collect();
    PyArray1::from_vec(py, v).reshape([w.data.mocap_pos().len(), 3])
}

fn mocap_quat<'py>(py: Python<'py>, w: &synergrasp_env::World) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let v: Vec<f64> = w.data.mocap_quat().iter().flatten().copied().collect();
    PyArray1::from_vec(py, v).reshape([w.data.mocap_quat().len(), 4])
}

/// One `GraspEnv` (the Python class `synergrasp.GraspEnv` wraps it; see its docstring).
///
/// pyo3's borrow flag refuses a second call on the same object while one runs with the GIL
/// released (`RuntimeError: Already borrowed`): one environment is not shared between threads.
#[pyclass(module = "synergrasp._native", name = "Env")]
pub struct Env {
    inner: synergrasp_env::GraspEnv,
    action: Vec<f32>,
    poisoned: bool,
}

#[pymethods]
impl Env {
    /// An environment from the JSON of an `EnvConfig` (unknown fields are an error).
    #[new]
    fn new(py: Python<'_>, config_json: &str) -> PyResult<Self> {
        let cfg = parse_config(config_json).map_err(|e| to_py_err(py, e))?;
        let built = py.detach(|| guarded(|| synergrasp_env::GraspEnv::new(cfg))).map_err(|m| panic_err("construction", &m))?;
        let env = built.map_err(|e| to_py_err(py, e))?;
        let dim = env.action_dim();
        Ok(Env { inner: env, action: vec![0.0; dim], poisoned: false })
    }

    /// Starts an episode (seed: re-seed the generator; None: continue it). Returns the observation.
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<u64>) -> PyResult<Bound<'py, PyArray1<f32>>> {
        let env = &mut self.inner;
        let r = py.detach(|| guarded(|| env.reset(seed).map(|_| ())));
        match r {
            Err(m) => {
                self.poisoned = true;
                Err(panic_err("reset", &m))
            }
            Ok(Err(e)) => Err(to_py_err(py, e)),
            Ok(Ok(())) => {
                self.poisoned = false;
                Ok(PyArray1::from_slice(py, self.inner.observation()))
            }
        }
    }

    /// One control step with a float32 action of shape (action_dim,). Returns
    /// (observation, reward, terminated, truncated); the info is `info()`.
    fn step<'py>(&mut self, py: Python<'py>, action: PyReadonlyArrayDyn<'py, f32>) -> PyResult<(Bound<'py, PyArray1<f32>>, f64, bool, bool)> {
        if self.poisoned {
            return Err(to_py_err(py, poisoned_err()));
        }
        let dim = self.action.len();
        read_actions(&action, &[dim], &mut self.action).map_err(|e| to_py_err(py, e))?;
        drop(action);
        let env = &mut self.inner;
        let act = &self.action;
        let r = py.detach(|| guarded(|| env.step(act)));
        match r {
            Err(m) => {
                self.poisoned = true;
                Err(panic_err("step", &m))
            }
            Ok(Err(e)) => Err(to_py_err(py, e)),
            Ok(Ok(s)) => Ok((PyArray1::from_slice(py, self.inner.observation()), s.reward, s.terminated, s.truncated)),
        }
    }

    /// The current observation (a copy).
    fn observation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        PyArray1::from_slice(py, self.inner.observation())
    }

    /// The info of the last reset or step, as a dict.
    fn info<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let info = *self.inner.info();
        info_dict(py, &info)
    }

    /// Length of the action.
    #[getter]
    fn action_dim(&self) -> usize {
        self.action.len()
    }

    /// Length of the observation.
    #[getter]
    fn observation_dim(&self) -> usize {
        self.inner.observation_dim()
    }

    /// Physics steps per control step.
    #[getter]
    fn frame_skip(&self) -> usize {
        self.inner.frame_skip()
    }

    /// Control steps per episode.
    #[getter]
    fn max_episode_steps(&self) -> usize {
        self.inner.max_episode_steps()
    }

    /// Control steps done in this episode.
    #[getter]
    fn step_index(&self) -> usize {
        self.inner.step_index()
    }

    /// The physics time step of the model (s).
    #[getter]
    fn timestep(&self) -> f64 {
        self.inner.world().model().opt().timestep
    }

    /// The observation's named slices: a list of (name, start, length).
    #[getter]
    fn observation_structure(&self) -> Vec<(&'static str, usize, usize)> {
        structure(&self.inner)
    }

    /// The (object, grasp type) pairs reset draws from.
    #[getter]
    fn scenarios(&self) -> Vec<(&'static str, &'static str)> {
        self.inner.scenarios()
    }

    /// The configuration, as JSON with every field.
    #[getter]
    fn config_json(&self) -> String {
        serde_json::to_string(self.inner.config()).expect("EnvConfig serialises")
    }

    /// The compiled MJCF of the current scenario's scene, its pre-shape as keyframe 0.
    fn scene_xml(&self, py: Python<'_>) -> PyResult<String> {
        self.inner.scene_xml().map_err(|e| to_py_err(py, e))
    }

    /// The current scenario world's `qpos` (a copy).
    fn qpos<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.world().data.qpos())
    }

    /// The current scenario world's `qvel` (a copy).
    fn qvel<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.world().data.qvel())
    }

    /// The current scenario world's `qacc_warmstart` (a copy; the solver's warm start).
    fn qacc_warmstart<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.world().data.qacc_warmstart())
    }

    /// The current scenario world's actuator controls as last applied (a copy).
    fn ctrl<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.world().data.ctrl())
    }

    /// The current scenario world's mocap body positions, shape (nmocap, 3).
    fn mocap_pos<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        mocap_pos(py, self.inner.world())
    }

    /// The current scenario world's mocap body orientations (w, x, y, z), shape (nmocap, 4).
    fn mocap_quat<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        mocap_quat(py, self.inner.world())
    }

    /// Test hook: panics inside the native module (as a bug would), to check that Python
    /// survives it and that the environment then needs a reset.
    fn _panic_for_test(&mut self, py: Python<'_>) -> PyResult<()> {
        let r = py.detach(|| guarded(|| panic!("deliberate panic of _panic_for_test")));
        self.poisoned = true;
        r.map_err(|m| panic_err("_panic_for_test", &m))
    }
}

/// A batch of environments stepped together (the Python classes `synergrasp.SynergraspVecEnv`
/// and `synergrasp.GraspVectorEnv` wrap it).
#[pyclass(module = "synergrasp._native", name = "VecEnv")]
pub struct VecEnv {
    inner: synergrasp_env::VecEnv,
    actions: Vec<f32>,
    poisoned: bool,
}

impl VecEnv {
    fn check_index(&self, i: usize) -> PyResult<()> {
        let n = self.inner.num_envs();
        if i >= n {
            return Err(pyo3::exceptions::PyIndexError::new_err(format!("environment index {i} is out of range for {n} environments")));
        }
        Ok(())
    }
    fn observations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let v = &self.inner;
        let (n, d) = (v.num_envs(), v.envs()[0].observation_dim());
        PyArray1::from_slice(py, v.observations()).reshape([n, d])
    }
}

/// Environments re-seeded alone after a batch reset: (index, first observation).
type Reseeded = Vec<(usize, Vec<f32>)>;

#[pymethods]
impl VecEnv {
    /// `num_envs` environments of one configuration (JSON of an `EnvConfig`).
    #[new]
    fn new(py: Python<'_>, config_json: &str, num_envs: usize) -> PyResult<Self> {
        let cfg = parse_config(config_json).map_err(|e| to_py_err(py, e))?;
        let built = py.detach(|| guarded(|| synergrasp_env::VecEnv::new(cfg, num_envs))).map_err(|m| panic_err("construction", &m))?;
        let v = built.map_err(|e| to_py_err(py, e))?;
        let a = v.envs()[0].action_dim();
        Ok(VecEnv { inner: v, actions: vec![0.0; num_envs * a], poisoned: false })
    }

    /// Resets every environment. `seeds`: None (continue every generator), an int s
    /// (environment i seeded s + i), or a list with one int-or-None per environment.
    /// Returns the observations, shape (num_envs, observation_dim); the reset infos are
    /// `current_infos()` (with a list of seeds that is not s, s + 1, ..., `infos()` is not).
    #[pyo3(signature = (seeds=None))]
    fn reset<'py>(&mut self, py: Python<'py>, seeds: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let n = self.inner.num_envs();
        let per_env: Vec<Option<u64>> = match &seeds {
            None => vec![None; n],
            Some(s) if s.is_instance_of::<PyList>() || s.is_instance_of::<pyo3::types::PyTuple>() => s.extract()?,
            Some(s) => {
                let s: u64 = s.extract()?;
                (0..n as u64).map(|i| Some(s.wrapping_add(i))).collect()
            }
        };
        if per_env.len() != n {
            return Err(to_py_err(py, EnvError::InvalidValue { field: "seeds".into(), message: format!("{} seeds for {n} environments", per_env.len()) }));
        }
        // one seed s for the batch when the seeds are s, s+1, ...; otherwise reset the batch
        // without seeds and then re-seed the environments that have one
        let base = match per_env[0] {
            Some(s) if per_env.iter().enumerate().all(|(i, p)| *p == Some(s.wrapping_add(i as u64))) => Some(s),
            _ => None,
        };
        let v = &mut self.inner;
        let r = py.detach(|| {
            guarded(|| -> Result<Option<Reseeded>, EnvError> {
                v.reset(base)?;
                if base.is_some() || per_env.iter().all(Option::is_none) {
                    return Ok(None);
                }
                let mut patched = Vec::new();
                for (i, s) in per_env.iter().enumerate() {
                    if let Some(s) = s {
                        patched.push((i, v.env_mut(i).reset(Some(*s))?.to_vec()));
                    }
                }
                Ok(Some(patched))
            })
        });
        let patched = match r {
            Err(m) => {
                self.poisoned = true;
                return Err(panic_err("reset", &m));
            }
            Ok(Err(e)) => return Err(to_py_err(py, e)),
            Ok(Ok(p)) => p,
        };
        self.poisoned = false;
        let obs = self.observations(py)?;
        if let Some(patched) = patched {
            let mut rw = obs.readwrite();
            let mut a = rw.as_array_mut();
            for (i, o) in patched {
                for (j, x) in o.into_iter().enumerate() {
                    a[[i, j]] = x;
                }
            }
        }
        Ok(obs)
    }

    /// Steps every environment with float32 actions of shape (num_envs, action_dim); finished
    /// episodes are reset at once. Returns (observations, rewards (float64), terminated,
    /// truncated); the infos are `infos()`, the terminal observations `terminal_observations()`.
    #[allow(clippy::type_complexity)]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: PyReadonlyArrayDyn<'py, f32>,
    ) -> PyResult<(Bound<'py, PyArray2<f32>>, Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<bool>>, Bound<'py, PyArray1<bool>>)> {
        if self.poisoned {
            return Err(to_py_err(py, poisoned_err()));
        }
        let (n, a) = {
            let v = &self.inner;
            (v.num_envs(), v.envs()[0].action_dim())
        };
        read_actions(&actions, &[n, a], &mut self.actions).map_err(|e| to_py_err(py, e))?;
        drop(actions);
        let v = &mut self.inner;
        let act = &self.actions;
        let r = py.detach(|| guarded(|| v.step(act)));
        match r {
            Err(m) => {
                self.poisoned = true;
                return Err(panic_err("step", &m));
            }
            Ok(Err(e)) => return Err(to_py_err(py, e)),
            Ok(Ok(())) => {}
        }
        let obs = self.observations(py)?;
        let slots = self.inner.slots();
        let rewards: Vec<f64> = slots.iter().map(|s| s.reward).collect();
        let term: Vec<bool> = slots.iter().map(|s| s.terminated).collect();
        let trunc: Vec<bool> = slots.iter().map(|s| s.truncated).collect();
        Ok((obs, PyArray1::from_vec(py, rewards), PyArray1::from_vec(py, term), PyArray1::from_vec(py, trunc)))
    }

    /// The info of each environment's last step as dicts (for a finished episode, of its last
    /// step, before the automatic reset; after `reset`, the reset's).
    fn infos<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let infos: Vec<StepInfo> = self.inner.slots().iter().map(|s| s.info).collect();
        infos.iter().map(|i| info_dict(py, i)).collect()
    }

    /// The info each environment has now: for one whose episode just ended and was reset, the
    /// new episode's reset info; otherwise the same as `infos()`.
    fn current_infos<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let infos: Vec<StepInfo> = self.inner.envs().iter().map(|e| *e.info()).collect();
        infos.iter().map(|i| info_dict(py, i)).collect()
    }

    /// For each environment, the last observation of the episode that ended in the last step,
    /// or None.
    fn terminal_observations<'py>(&self, py: Python<'py>) -> Vec<Option<Bound<'py, PyArray1<f32>>>> {
        self.inner
            .slots()
            .iter()
            .map(|s| if s.terminal_observation.is_empty() { None } else { Some(PyArray1::from_slice(py, &s.terminal_observation)) })
            .collect()
    }

    /// Number of environments.
    #[getter]
    fn num_envs(&self) -> usize {
        self.inner.num_envs()
    }

    /// Length of one environment's action.
    #[getter]
    fn action_dim(&self) -> usize {
        self.inner.envs()[0].action_dim()
    }

    /// Length of one environment's observation.
    #[getter]
    fn observation_dim(&self) -> usize {
        self.inner.envs()[0].observation_dim()
    }

    /// Physics steps per control step.
    #[getter]
    fn frame_skip(&self) -> usize {
        self.inner.envs()[0].frame_skip()
    }

    /// Control steps per episode.
    #[getter]
    fn max_episode_steps(&self) -> usize {
        self.inner.envs()[0].max_episode_steps()
    }

    /// The physics time step of the model (s).
    #[getter]
    fn timestep(&self) -> f64 {
        self.inner.envs()[0].world().model().opt().timestep
    }

    /// The observation's named slices: a list of (name, start, length).
    #[getter]
    fn observation_structure(&self) -> Vec<(&'static str, usize, usize)> {
        structure(&self.inner.envs()[0])
    }

    /// The (object, grasp type) pairs reset draws from.
    #[getter]
    fn scenarios(&self) -> Vec<(&'static str, &'static str)> {
        self.inner.envs()[0].scenarios()
    }

    /// The configuration, as JSON with every field.
    #[getter]
    fn config_json(&self) -> String {
        serde_json::to_string(self.inner.envs()[0].config()).expect("EnvConfig serialises")
    }

    /// Control steps done in environment i's episode.
    fn step_index(&self, i: usize) -> PyResult<usize> {
        self.check_index(i)?;
        Ok(self.inner.envs()[i].step_index())
    }

    /// The compiled MJCF of environment i's current scene, its pre-shape as keyframe 0.
    fn scene_xml(&self, py: Python<'_>, i: usize) -> PyResult<String> {
        self.check_index(i)?;
        self.inner.envs()[i].scene_xml().map_err(|e| to_py_err(py, e))
    }

    /// Environment i's `qpos` (a copy).
    fn qpos<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.check_index(i)?;
        Ok(PyArray1::from_slice(py, self.inner.envs()[i].world().data.qpos()))
    }

    /// Environment i's mocap body positions, shape (nmocap, 3).
    fn mocap_pos<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.check_index(i)?;
        mocap_pos(py, self.inner.envs()[i].world())
    }

    /// Environment i's mocap body orientations (w, x, y, z), shape (nmocap, 4).
    fn mocap_quat<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.check_index(i)?;
        mocap_quat(py, self.inner.envs()[i].world())
    }
}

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
    quality::register(m)?;
    m.add_function(wrap_pyfunction!(evaluation::evaluate_json, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // the shipped assets this module embeds, in the checkout it was built from: no command writes there
    m.add("SHIPPED_ASSETS_DIR", concat!(env!("CARGO_MANIFEST_DIR"), "/../env/assets"))?;
    // pyo3's exception for a Rust panic (a BaseException), so that Python code can name it
    m.add("PanicException", m.py().get_type::<PanicException>())?;
    Ok(())
}
