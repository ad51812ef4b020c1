"""Type stubs of the native module ``synergrasp._native`` (bindings/src/lib.rs).

The Python classes of the package (``synergrasp.GraspEnv``, ``SynergraspVecEnv``,
``GraspVectorEnv``) are the public interface; these two are their engines. Likewise
``synergrasp.quality`` over the ``quality_*`` functions and ``SimoxObject``.
"""

from typing import Any

import numpy as np
import numpy.typing as npt

__version__: str
SHIPPED_ASSETS_DIR: str  # env/assets of the checkout the module was built from

class PanicException(BaseException):
    """pyo3's exception for a Rust panic."""

def default_config_json() -> str:
    """The default ``EnvConfig`` as JSON, every field present."""

def validate_config(config_json: str) -> None:
    """Checks a configuration; raises the error an environment would."""

def missing_contacts(grasp: str, forces_n: list[float]) -> list[str]:
    """The required contacts of the grasp type's taxonomy entry that the 18 touch readings (N)
    do not carry (under 0.5 N)."""

def afforded_pairs() -> list[tuple[str, str]]:
    """Every (object, grasp type) pair of the object set."""

def mujoco_warnings() -> list[tuple[str, int]]:
    """MuJoCo's warnings since import, (kind, count), most frequent first."""

# The grasp-quality functions (bindings/src/quality.rs); the public interface, with the
# defaults and the specification, is synergrasp.quality. Arrays are float64.
_F64 = npt.NDArray[np.float64]

def quality_epsilon(
    positions: _F64, normals: _F64, forces: _F64, center: _F64, friction: float, cone_edges: int, torque_scale: float
) -> float: ...
def quality_epsilon_unit(
    positions: _F64, normals: _F64, forces: _F64, center: _F64, friction: float, cone_edges: int, torque_scale: float
) -> float: ...
def quality_epsilon_cone(
    positions: _F64, normals: _F64, forces: _F64, center: _F64, friction: float, cone_edges: int, torque_scale: float
) -> float: ...
def quality_force_closure(
    positions: _F64, normals: _F64, forces: _F64, center: _F64, friction: float, cone_edges: int, torque_scale: float
) -> bool: ...
def quality_evaluate(
    positions: _F64, normals: _F64, forces: _F64, center: _F64, friction: float, cone_edges: int, torque_scale: float
) -> tuple[float, float, float, bool]:
    """(epsilon, epsilon_unit, epsilon_cone, force_closure)."""
def quality_defaults() -> dict[str, Any]:
    """The Rust defaults: friction, cone_edges, torque_scale, simox_friction, simox_cone_edges, simox_quirk."""

class SimoxObject:
    """A Rust ``simox::SimoxObject``."""

    def __init__(
        self, vertices: _F64, sample_points: _F64, sample_normals: _F64, friction: float, cone_edges: int, quirk: bool
    ) -> None: ...
    def quality(self, positions: _F64, normals: _F64, forces: _F64) -> tuple[float, float, float, bool]:
        """(epsilon, gws, classic, force_closure)."""
    @property
    def center(self) -> tuple[float, float, float]: ...
    @property
    def torque_factor(self) -> float: ...
    @property
    def ows(self) -> float: ...

def evaluate_json(
    data_path: str, k: int, seed: int, dynamic: str | None = None, dynamic_temporal: str | None = None
) -> str:
    """``synergrasp evaluate --out`` JSON of a data set, GIL released; ValueError on bad inputs
    (see ``synergrasp.evaluation.evaluate``)."""

def import_glove_json(
    csv_dir: str,
    out: str,
    max_force_n: float | None,
    contact_threshold_n: float,
    stable_tolerance: float,
    stable_window_s: float,
    plateau_window_s: float,
) -> str:
    """Imports a recording folder into ``out``; the summary as JSON, GIL released; ValueError on
    bad inputs (see ``synergrasp.glove.import_glove``)."""

class Env:
    """One Rust ``GraspEnv``."""

    def __init__(self, config_json: str) -> None: ...
    def reset(self, seed: int | None = None) -> npt.NDArray[np.float32]:
        """Starts an episode (seed re-seeds, None continues); the observation."""
    def step(self, action: npt.NDArray[np.float32]) -> tuple[npt.NDArray[np.float32], float, bool, bool]:
        """One control step, GIL released: (observation, reward, terminated, truncated)."""
    def observation(self) -> npt.NDArray[np.float32]: ...
    def info(self) -> dict[str, Any]: ...
    @property
    def action_dim(self) -> int: ...
    @property
    def observation_dim(self) -> int: ...
    @property
    def frame_skip(self) -> int: ...
    @property
    def max_episode_steps(self) -> int: ...
    @property
    def step_index(self) -> int: ...
    @property
    def timestep(self) -> float: ...
    @property
    def observation_structure(self) -> list[tuple[str, int, int]]: ...
    @property
    def scenarios(self) -> list[tuple[str, str]]: ...
    @property
    def config_json(self) -> str: ...
    def scene_xml(self) -> str: ...
    def qpos(self) -> npt.NDArray[np.float64]: ...
    def qvel(self) -> npt.NDArray[np.float64]: ...
    def ctrl(self) -> npt.NDArray[np.float64]: ...
    def qacc_warmstart(self) -> npt.NDArray[np.float64]: ...
    def mocap_pos(self) -> npt.NDArray[np.float64]: ...
    def mocap_quat(self) -> npt.NDArray[np.float64]: ...
    def _panic_for_test(self) -> None: ...

class VecEnv:
    """A Rust ``VecEnv`` of ``num_envs`` environments."""

    def __init__(self, config_json: str, num_envs: int) -> None: ...
    def reset(self, seeds: int | list[int | None] | None = None) -> npt.NDArray[np.float32]:
        """Resets every environment (an int s seeds environment i with s + i)."""
    def step(
        self, actions: npt.NDArray[np.float32]
    ) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float64], npt.NDArray[np.bool_], npt.NDArray[np.bool_]]:
        """Steps every environment, GIL released, finished ones reset: (obs, rewards, terminated, truncated)."""
    def infos(self) -> list[dict[str, Any]]:
        """Each environment's last step info (for a finished episode: its last step's)."""
    def current_infos(self) -> list[dict[str, Any]]:
        """Each environment's info now (the reset info after an automatic reset)."""
    def terminal_observations(self) -> list[npt.NDArray[np.float32] | None]: ...
    @property
    def num_envs(self) -> int: ...
    @property
    def action_dim(self) -> int: ...
    @property
    def observation_dim(self) -> int: ...
    @property
    def frame_skip(self) -> int: ...
    @property
    def max_episode_steps(self) -> int: ...
    @property
    def timestep(self) -> float: ...
    @property
    def observation_structure(self) -> list[tuple[str, int, int]]: ...
    @property
    def scenarios(self) -> list[tuple[str, str]]: ...
    @property
    def config_json(self) -> str: ...
    def step_index(self, i: int) -> int: ...
    def scene_xml(self, i: int) -> str: ...
    def qpos(self, i: int) -> npt.NDArray[np.float64]: ...
    def mocap_pos(self, i: int) -> npt.NDArray[np.float64]: ...
    def mocap_quat(self, i: int) -> npt.NDArray[np.float64]: ...
