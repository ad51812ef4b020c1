//! [`VecEnv`]: a batch of `GraspEnv`s as the Python class `synergrasp._native.VecEnv`.


use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use synergrasp_env::{EnvError, StepInfo};

use crate::convert::{guarded, info_dict, mocap_pos, mocap_quat, panic_err, parse_config, poisoned_err, read_actions, structure, to_py_err};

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
