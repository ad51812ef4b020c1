//! [`Env`]: one `GraspEnv` as the Python class `synergrasp._native.Env`.


use numpy::{PyArray1, PyArray2, PyReadonlyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{guarded, info_dict, mocap_pos, mocap_quat, panic_err, parse_config, poisoned_err, read_actions, structure, to_py_err};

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
