"""What the two batched classes share: the native batch, its spaces and per-environment views."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
from gymnasium import spaces

from . import _native
from ._config import config_json
from .env import GraspEnv, observation_slices


def native_batch(num_envs: int, config: dict[str, Any], caller: str) -> _native.VecEnv:
    """The Rust ``VecEnv`` of ``num_envs`` environments of one configuration."""
    if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
        raise ValueError(f"num_envs must be an int >= 1, not {num_envs!r}")
    return _native.VecEnv(config_json(config, caller), int(num_envs))


def single_spaces(native: _native.VecEnv) -> tuple[spaces.Box, spaces.Box]:
    """(observation space, action space) of one environment of the batch."""
    return (
        spaces.Box(-np.inf, np.inf, (native.observation_dim,), np.float32),
        spaces.Box(-1.0, 1.0, (native.action_dim,), np.float32),
    )


def normalise_seeds(seed: int | list[int | None] | tuple[int | None, ...] | None, num_envs: int) -> int | list[int | None] | None:
    """Gymnasium's seed forms (None, an int s meaning s + i, a list) checked for the native reset."""
    def one(s: Any) -> int | None:
        if s is None:
            return None
        if isinstance(s, bool) or not isinstance(s, (int, np.integer)) or not 0 <= int(s) < 2**64:
            raise ValueError(f"a seed must be an int in [0, 2**64) or None, not {s!r}")
        return int(s)

    if seed is None or isinstance(seed, (int, np.integer)):
        return one(seed)
    seeds = [one(s) for s in seed]
    if len(seeds) != num_envs:
        raise ValueError(f"{len(seeds)} seeds for {num_envs} environments")
    return seeds


class EnvView:
    """Environment ``index`` of a batch, as ``get_attr``, ``set_attr`` and ``env_method`` (SB3)
    or ``get_attr``/``call`` (Gymnasium) see it: the read-only attributes and the methods of
    :class:`synergrasp.GraspEnv` that make sense without stepping it alone (``scene_xml``,
    ``qpos``, ``mocap_pos``, ``mocap_quat``, ``render``). Attributes set with ``set_attr`` are
    kept on this view only; the configuration cannot be changed after construction."""

    def __init__(self, native: _native.VecEnv, index: int, render_mode: str | None, render_args: tuple[Any, ...]) -> None:
        self._native = native
        self.index = index
        self.render_mode = render_mode
        self._render_args = render_args
        self._renderer: Any = None
        self.observation_space, self.action_space = single_spaces(native)
        self.metadata = dict(GraspEnv.metadata, render_fps=int(round(1.0 / (native.frame_skip * native.timestep))))

    @property
    def frame_skip(self) -> int:
        """Physics steps per control step."""
        return self._native.frame_skip

    @property
    def dt(self) -> float:
        """Seconds per control step."""
        return self._native.frame_skip * self._native.timestep

    @property
    def max_episode_steps(self) -> int:
        """Control steps per episode."""
        return self._native.max_episode_steps

    @property
    def observation_structure(self) -> dict[str, slice]:
        """``{name: slice}`` of the observation."""
        return observation_slices(self._native.observation_structure)

    @property
    def scenarios(self) -> list[tuple[str, str]]:
        """The (object, grasp type) pairs reset draws from."""
        return list(self._native.scenarios)

    @property
    def config(self) -> dict[str, Any]:
        """Every ``EnvConfig`` field."""
        return json.loads(self._native.config_json)

    @property
    def step_index(self) -> int:
        """Control steps done in this environment's episode."""
        return self._native.step_index(self.index)

    def scene_xml(self) -> str:
        """The compiled MJCF of this environment's current scene, its pre-shape as keyframe 0."""
        return self._native.scene_xml(self.index)

    def qpos(self) -> np.ndarray:
        """This environment's ``qpos`` (a copy)."""
        return self._native.qpos(self.index)

    def mocap_pos(self) -> np.ndarray:
        """This environment's mocap positions, shape (nmocap, 3)."""
        return self._native.mocap_pos(self.index)

    def mocap_quat(self) -> np.ndarray:
        """This environment's mocap orientations, shape (nmocap, 4)."""
        return self._native.mocap_quat(self.index)

    def render(self) -> np.ndarray | None:
        """An RGB frame of this environment for ``render_mode="rgb_array"``, else None."""
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            from ._render import SceneRenderer

            self._renderer = SceneRenderer(*self._render_args)
        info = self._native.current_infos()[self.index]
        return self._renderer.render((info["object"], info["grasp_type"]), self.scene_xml, self.qpos(), self.mocap_pos(), self.mocap_quat(), float(info["object_scales"][1]))

    def close(self) -> None:
        """Frees the renderer."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


def check_render_mode(render_mode: str | None) -> None:
    """None or "rgb_array", else a ValueError."""
    if render_mode is not None and render_mode != "rgb_array":
        raise ValueError(f"render_mode {render_mode!r} is not supported; valid: None, 'rgb_array'")


def reduce_batch(venv: Any) -> tuple[Any, ...]:
    """``__reduce__`` of the vectorised environments: rebuilt from their number, configuration
    and render arguments (``venv._render_args`` = render_mode, width, height, camera)."""
    render_mode, width, height, camera = venv._render_args
    kwargs = dict(json.loads(venv._native.config_json), render_mode=render_mode, width=width, height=height, camera=camera)
    return (_rebuild_batch, (type(venv), venv.num_envs, kwargs))


def _rebuild_batch(cls: type, num_envs: int, kwargs: dict[str, Any]) -> Any:
    """Unpickles a vectorised environment: a new one built with the pickled arguments."""
    return cls(num_envs, **kwargs)
