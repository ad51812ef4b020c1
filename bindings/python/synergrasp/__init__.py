"""synergrasp: grasping with a human-like hand in a force-synergy action space (MuJoCo, Rust core).

- :class:`GraspEnv`: the Gymnasium environment, registered as ``synergrasp/Grasp-v1`` on import
  (``gymnasium.make("synergrasp/Grasp-v1", action_type="static", object="mug")``);
  ``synergrasp/Grasp-v0`` is the same environment with the first release's reward
  (``reward="v0"``), registered so that results made with it can be reproduced.
- :func:`make_vec`: a stable-baselines3 ``VecEnv`` (:class:`SynergraspVecEnv`) that steps all its
  environments in one call into Rust. Importing it imports stable-baselines3 (and torch), so it
  is loaded on first use; ``import synergrasp`` alone needs neither.
- :class:`GraspVectorEnv`: the same batch as a Gymnasium ``VectorEnv`` (SAME_STEP autoreset);
  ``gymnasium.make_vec("synergrasp/Grasp-v1", n)`` builds it.
- The exceptions of :mod:`synergrasp.errors`, all subclasses of :class:`SynergraspError`.
- :mod:`synergrasp.quality`: grasp quality of contact sets given as arrays (Ferrari-Canny
  epsilon, exact cones, force closure, Simox's epsilon), the Rust library the environment uses.
- :mod:`synergrasp.evaluation`: the evaluation of a demonstration data set (the paper's figures),
  as ``synergrasp evaluate`` computes it.
- :func:`import_glove` (:mod:`synergrasp.glove`): real glove recordings (CSV files and their
  manifest) to a data set, as ``synergrasp import`` does.
- :func:`mujoco_warnings`: MuJoCo's warnings, which importing synergrasp collects instead of
  letting MuJoCo print each one and append it to ``MUJOCO_LOG.TXT`` in the working directory.

The native module ``synergrasp._native`` loads ``libmujoco.so.3.17.0`` from the ``mujoco==3.17.0``
wheel beside this package (rpath ``$ORIGIN/../mujoco``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import gymnasium

try:
    from . import _native
except ImportError as e:
    # the loader found no libmujoco.so.3.17.0 at the rpath: the mujoco wheel is not beside us
    if "libmujoco" not in str(e):
        raise
    raise ImportError(
        "synergrasp's native module needs MuJoCo 3.17.0's shared library, which it loads from the "
        "mujoco==3.17.0 wheel installed beside this package (the rpath $ORIGIN/../mujoco). Run "
        "scripts/setup, or `pip install mujoco==3.17.0` into this Python environment. The loader "
        f"said: {e}"
    ) from e
from . import quality
from ._config import CONFIG_KEYWORDS, DEFAULTS
from .env import GraspEnv
from .errors import (
    CompileError,
    InvalidActionError,
    InvalidValueError,
    ModelError,
    NeedsResetError,
    NotAffordedError,
    PanicException,
    RenderError,
    SynergraspError,
    UnknownGraspError,
    UnknownObjectError,
)
from .vector import GraspVectorEnv
from . import evaluation
from .glove import import_glove

if TYPE_CHECKING:
    from .sb3 import SynergraspVecEnv

__version__: str = _native.__version__


def mujoco_warnings() -> list[tuple[str, int]]:
    """MuJoCo's warnings since ``import synergrasp``, as ``(kind, count)`` pairs, most frequent first.

    A kind is the warning's text without its simulation time. MuJoCo warns when the physics goes
    unstable (it then resets the state; the episode ends with ``info["sim_unstable"]``). Importing
    synergrasp installs the collecting handler for the whole process, MuJoCo having one: the
    warnings of models that the ``mujoco`` package runs in the same process are collected too,
    and are neither printed nor written to ``MUJOCO_LOG.TXT``.
    """
    return [(k, int(n)) for k, n in _native.mujoco_warnings()]


#: The Gymnasium id of :class:`GraspEnv` (reward v1, the default).
ENV_ID = "synergrasp/Grasp-v1"
#: The id of the first release's reward (``reward="v0"``), kept to reproduce its results.
ENV_ID_V0 = "synergrasp/Grasp-v0"

__all__ = [
    "ENV_ID",
    "ENV_ID_V0",
    "CONFIG_KEYWORDS",
    "DEFAULTS",
    "GraspEnv",
    "GraspVectorEnv",
    "SynergraspVecEnv",
    "make_vec",
    "import_glove",
    "SynergraspError",
    "UnknownObjectError",
    "UnknownGraspError",
    "NotAffordedError",
    "CompileError",
    "RenderError",
    "InvalidValueError",
    "ModelError",
    "InvalidActionError",
    "NeedsResetError",
    "PanicException",
    "mujoco_warnings",
    "quality",
    "evaluation",
]


def make_vec(num_envs: int, seed: int | None = None, **kwargs: Any) -> SynergraspVecEnv:
    """A stable-baselines3 ``VecEnv`` of ``num_envs`` environments, stepped in one call into Rust.

    Args:
        num_envs: number of environments (>= 1).
        seed: seed of the first ``reset()``: environment i is seeded ``seed + i``; None: unseeded.
        **kwargs: the ``EnvConfig`` fields and ``render_mode``, ``width``, ``height``,
            ``camera``, as for :class:`GraspEnv`.

    Returns:
        A :class:`synergrasp.sb3.SynergraspVecEnv`.
    """
    from .sb3 import make_vec as _make_vec

    return _make_vec(num_envs, seed=seed, **kwargs)


def __getattr__(name: str) -> Any:
    if name == "SynergraspVecEnv":
        from .sb3 import SynergraspVecEnv

        return SynergraspVecEnv
    raise AttributeError(f"module 'synergrasp' has no attribute {name!r}")


def _register() -> None:
    # no max_episode_steps: the environment truncates itself after its 46 control steps. v0 is
    # v1 with the first release's reward: the reward is all that changed between the versions.
    for env_id, kwargs in ((ENV_ID, {}), (ENV_ID_V0, {"reward": "v0"})):
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point="synergrasp.env:GraspEnv", vector_entry_point="synergrasp.vector:GraspVectorEnv", kwargs=kwargs)


_register()
