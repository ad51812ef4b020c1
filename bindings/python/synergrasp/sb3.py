"""A stable-baselines3 ``VecEnv`` over the Rust ``VecEnv``: :class:`SynergraspVecEnv`, :func:`make_vec`.

Importing this module imports stable-baselines3 (and so torch); ``import synergrasp`` does not.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices, VecEnvObs, VecEnvStepReturn

from ._batch import EnvView, check_render_mode, native_batch, reduce_batch, single_spaces

__all__ = ["SynergraspVecEnv", "make_vec"]


class SynergraspVecEnv(VecEnv):
    """``num_envs`` synergrasp environments stepped by one call into Rust (rayon in parallel,
    the GIL released), with stable-baselines3's ``VecEnv`` semantics.

    - ``step_async(actions)`` stores the actions (shape ``(num_envs, dim)``, converted to
      float32); ``step_wait()`` steps every environment once and returns ``(obs, rewards,
      dones, infos)``: ``obs`` float32 ``(num_envs, n)``, ``rewards`` float32 ``(num_envs,)``,
      ``dones`` bool (terminated or truncated), ``infos`` a list of dicts with the fields of
      :class:`synergrasp.GraspEnv`'s info, plus ``"TimeLimit.truncated"`` (truncated and not
      terminated, on every step as SB3's ``DummyVecEnv`` does).
    - An environment whose episode ends is reset at once (without a seed: its generator goes
      on); its info is the last step's, with ``"terminal_observation"``, and ``obs`` holds the
      new episode's first observation; ``reset_infos[i]`` the new episode's reset info.
      ``reset()`` is needed once, before the first step, never after.
    - ``seed(s)`` makes the next ``reset()`` seed environment i with s + i, so environment i
      follows exactly a single :class:`synergrasp.GraspEnv` reset with ``seed=s + i`` (and reset
      without a seed after each episode). ``make_vec(n, seed=s)`` does the same.
    - ``get_attr``, ``set_attr`` and ``env_method`` act on per-environment views
      (:class:`synergrasp._batch.EnvView`): attributes ``frame_skip``, ``dt``,
      ``max_episode_steps``, ``observation_structure``, ``scenarios``, ``config``,
      ``render_mode``, ``observation_space``, ``action_space``, ``step_index``; methods
      ``scene_xml``, ``qpos``, ``mocap_pos``, ``mocap_quat``, ``render``. There are no Python
      environments underneath, so ``env_is_wrapped`` is False for every wrapper (wrap the batch
      in ``VecMonitor`` for episode statistics).
    - Errors: a wrong action shape or a non-finite action raises
      :class:`synergrasp.InvalidActionError` before any environment steps; ``step`` before
      ``reset`` raises :class:`synergrasp.NeedsResetError`.

    Args:
        num_envs: number of environments (>= 1).
        seed: seed of the first ``reset()`` (environment i gets seed + i); None: unseeded.
        render_mode: None or ``"rgb_array"`` (``render()`` tiles the environments' frames).
        width, height, camera: of each rendered frame, as for :class:`synergrasp.GraspEnv`.
        **config: the ``EnvConfig`` fields, as for :class:`synergrasp.GraspEnv`.
    """

    def __init__(
        self,
        num_envs: int,
        seed: int | None = None,
        render_mode: str | None = None,
        width: int = 480,
        height: int = 480,
        camera: str | int | None = None,
        **config: Any,
    ) -> None:
        check_render_mode(render_mode)
        self._native = native_batch(num_envs, config, "make_vec")
        self._render_args = (render_mode, width, height, camera)
        self._views = [EnvView(self._native, i, render_mode, (width, height, camera)) for i in range(int(num_envs))]
        observation_space, action_space = single_spaces(self._native)
        self._actions: np.ndarray | None = None
        super().__init__(int(num_envs), observation_space, action_space)
        if seed is not None:
            self.seed(seed)

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickling re-creates the environments from their configuration (see
        :meth:`synergrasp.GraspEnv.__reduce__`): new environments that need ``reset()``; the
        episodes in progress, the pending seeds and the generators' states are not carried over."""
        return reduce_batch(self)

    def reset(self) -> VecEnvObs:
        """Resets every environment with the seeds set by ``seed()`` (then forgotten)."""
        if any(self._options):
            raise ValueError(f"synergrasp environments take no reset options; got {self._options}")
        seeds = self._seeds
        obs = self._native.reset(None if all(s is None for s in seeds) else [None if s is None else int(s) for s in seeds])
        self.reset_infos = self._native.current_infos()
        self._reset_seeds()
        self._reset_options()
        self._actions = None
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        """Stores the actions of the next ``step_wait``."""
        self._actions = np.asarray(actions, dtype=np.float32)

    def step_wait(self) -> VecEnvStepReturn:
        """Steps every environment with the stored actions (one call into Rust)."""
        if self._actions is None:
            raise RuntimeError("step_wait() called without step_async(actions) before it")
        actions, self._actions = self._actions, None
        obs, rewards, terminated, truncated = self._native.step(actions)
        infos = self._native.infos()
        dones = terminated | truncated
        if dones.any():
            finals = self._native.terminal_observations()
            current = self._native.current_infos()
            for i in np.flatnonzero(dones):
                infos[i]["terminal_observation"] = finals[i]
                self.reset_infos[i] = current[i]
        for info, term, trunc in zip(infos, terminated.tolist(), truncated.tolist()):
            info["TimeLimit.truncated"] = trunc and not term
        return obs, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        """Frees the renderers (the Rust environments are freed with this object)."""
        for v in self._views:
            v.close()

    def get_images(self) -> Sequence[np.ndarray | None]:
        """Each environment's RGB frame (``render_mode="rgb_array"``), else Nones."""
        return [v.render() for v in self._views]

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        """An attribute of the environments' views (see the class docstring)."""
        return [getattr(self._views[i], attr_name) for i in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        """Sets an attribute on the environments' views; the configuration's attributes are
        read-only (``AttributeError``)."""
        for i in self._get_indices(indices):
            setattr(self._views[i], attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: VecEnvIndices = None, **method_kwargs: Any) -> list[Any]:
        """Calls a method of the environments' views (see the class docstring)."""
        return [getattr(self._views[i], method_name)(*method_args, **method_kwargs) for i in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class: type[gymnasium.Wrapper], indices: VecEnvIndices = None) -> list[bool]:
        """False for every environment: there are no Python environments to wrap."""
        return [False for _ in self._get_indices(indices)]


def make_vec(num_envs: int, seed: int | None = None, **kwargs: Any) -> SynergraspVecEnv:
    """A stable-baselines3 ``VecEnv`` of ``num_envs`` synergrasp environments.

    Args:
        num_envs: number of environments.
        seed: seed of the first ``reset()``: environment i is seeded ``seed + i``.
        **kwargs: the ``EnvConfig`` fields and ``render_mode``, as for
            :class:`synergrasp.GraspEnv`.

    Example:
        >>> from stable_baselines3 import PPO
        >>> venv = synergrasp.make_vec(8, seed=0, action_type="dynamic")
        >>> PPO("MlpPolicy", venv).learn(20_000)
    """
    return SynergraspVecEnv(num_envs, seed=seed, **kwargs)
