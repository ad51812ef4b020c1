"""A Gymnasium ``VectorEnv`` over the Rust ``VecEnv``: :class:`GraspVectorEnv`."""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ._batch import EnvView, check_render_mode, native_batch, normalise_seeds, reduce_batch, single_spaces

__all__ = ["GraspVectorEnv"]


class GraspVectorEnv(VectorEnv):
    """``num_envs`` synergrasp environments stepped by one call into Rust, for Gymnasium-native
    code; ``gymnasium.make_vec("synergrasp/Grasp-v1", num_envs)`` builds one (its
    ``vector_entry_point``; ``vectorization_mode="sync"`` gives Gymnasium's ``SyncVectorEnv``
    over :class:`synergrasp.GraspEnv` instead).

    Autoreset mode: ``AutoresetMode.SAME_STEP`` (``metadata["autoreset_mode"]``). An environment
    whose episode ends in a step is reset within that step: the returned observation is the new
    episode's first, ``infos["final_obs"][i]`` the episode's last observation and
    ``infos["final_info"]`` (with its ``"_final_info"`` mask) the last step's info; the other
    ``infos`` entries of that environment are the new episode's reset info. The rewards,
    terminations and truncations are those of the step that ended the episode. (This is what
    the Rust ``VecEnv`` does; NEXT_STEP would need an extra step call per episode.)

    ``reset(seed=s)`` seeds environment i with s + i (a list seeds each one); environment i then
    follows exactly a single :class:`synergrasp.GraspEnv` reset with ``seed=s + i`` and reset
    without a seed after each episode. Rewards are float64, observations float32. Infos are in
    Gymnasium's vector form: ``infos[key]`` an array over the environments, ``infos["_" + key]``
    its mask.

    Args:
        num_envs: number of environments (>= 1).
        render_mode: None or ``"rgb_array"`` (``render()`` returns one frame per environment).
        width, height, camera: of each frame, as for :class:`synergrasp.GraspEnv`.
        **config: the ``EnvConfig`` fields, as for :class:`synergrasp.GraspEnv`.
    """

    def __init__(
        self,
        num_envs: int,
        render_mode: str | None = None,
        width: int = 480,
        height: int = 480,
        camera: str | int | None = None,
        **config: Any,
    ) -> None:
        check_render_mode(render_mode)
        self._native = native_batch(num_envs, config, type(self).__name__)
        self._render_args = (render_mode, width, height, camera)
        self.num_envs = int(num_envs)
        self.single_observation_space, self.single_action_space = single_spaces(self._native)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = render_mode
        self._views = [EnvView(self._native, i, render_mode, (width, height, camera)) for i in range(self.num_envs)]
        self.metadata = dict(self._views[0].metadata, autoreset_mode=AutoresetMode.SAME_STEP)

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickling re-creates the environments from their configuration (see
        :meth:`synergrasp.GraspEnv.__reduce__`): new environments that need ``reset()``; the
        episodes in progress and the generators' states are not carried over."""
        return reduce_batch(self)

    def reset(self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Resets every environment (seed: None, an int s for s + i, or one per environment)."""
        if options:
            raise ValueError(f"GraspVectorEnv.reset takes no options (no reset_mask: the environments reset themselves); got {sorted(options)}")
        seeds = normalise_seeds(seed, self.num_envs)
        if isinstance(seeds, int):
            super().reset(seed=seeds)  # self.np_random
        obs = self._native.reset(seeds)
        infos: dict[str, Any] = {}
        for i, info in enumerate(self._native.current_infos()):
            infos = self._add_info(infos, info, i)
        return obs, infos

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Steps every environment (actions of shape ``(num_envs, dim)``)."""
        obs, rewards, terminated, truncated = self._native.step(np.asarray(actions, dtype=np.float32))
        dones = terminated | truncated
        infos: dict[str, Any] = {}
        if dones.any():
            last = self._native.infos()
            finals = self._native.terminal_observations()
            for i in np.flatnonzero(dones):
                infos = self._add_info(infos, {"final_obs": finals[i], "final_info": last[i]}, int(i))
            current = self._native.current_infos()
        else:
            current = self._native.infos()
        for i, info in enumerate(current):
            infos = self._add_info(infos, info, i)
        return obs, rewards, terminated, truncated, infos

    def render(self) -> tuple[np.ndarray | None, ...] | None:
        """One RGB frame per environment (``render_mode="rgb_array"``), else None."""
        if self.render_mode is None:
            return None
        return tuple(v.render() for v in self._views)

    def get_attr(self, name: str) -> tuple[Any, ...]:
        """An attribute of each environment's view (see :class:`synergrasp._batch.EnvView`)."""
        return tuple(getattr(v, name) for v in self._views)

    def call(self, name: str, *args: Any, **kwargs: Any) -> tuple[Any, ...]:
        """Calls a method of each environment's view (or reads an attribute)."""
        out = []
        for v in self._views:
            f = getattr(v, name)
            out.append(f(*args, **kwargs) if callable(f) else f)
        return tuple(out)

    def close_extras(self, **kwargs: Any) -> None:
        """Frees the renderers."""
        for v in self._views:
            v.close()
