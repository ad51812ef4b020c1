"""The Gymnasium environment ``synergrasp/Grasp-v1``: :class:`GraspEnv`."""

from __future__ import annotations

from typing import Any, SupportsFloat

import gymnasium
import numpy as np
from gymnasium import spaces

from . import _native
from ._config import config_json

__all__ = ["GraspEnv"]


def observation_slices(structure: list[tuple[str, int, int]]) -> dict[str, slice]:
    """``[(name, start, len), ...]`` -> ``{name: slice(start, start + len)}``, in order."""
    return {name: slice(start, start + length) for name, start, length in structure}


class GraspEnv(gymnasium.Env[np.ndarray, np.ndarray]):
    r"""Grasp an everyday object with a human-like hand by acting in a force-synergy space.

    ## Description
    A human-like right hand (Master Motor Map proportions, 18 touch sensors, tendon-driven)
    stands in the pre-shape of a grasp type around an everyday object on a table. Over 46 control
    steps (the 46 time steps from first contact to a stable grasp of Starke et al., "Temporal
    Force Synergies in Human Grasping") the agent sets the 18 contact-force targets through a
    force-synergy space; in the last third the hand's mount lifts 10 cm (smoothstep), so the grasp
    must hold the object. The simulation, the decoders and the reward run in Rust
    (``synergrasp-env``'s ``GraspEnv``, which this class wraps one to one); ``step`` releases
    the GIL.

    ## Action Space
    ``Box(-1, 1, (dim,), float32)``: ``dim`` = 8 for ``action_type="dynamic"`` (the default: one
    step of the LSTM decoder per control step, its hidden state carried through the episode),
    k for ``"static"`` (``synergies``, default 8: f = mu + W_k^T s), 18 for ``"raw"`` (the force
    targets themselves, f = (a + 1) / 2 F_max). ``action_mode="absolute"`` spans the human-like
    region of the space; ``"residual"`` offsets the grasp type's human-like mean E_g(t) in GMR
    standard deviations (s = E_g(t) + residual_scale a sd_g(t); the zero action is the human
    prior). Finite values outside [-1, 1] are clipped; a wrong shape or a NaN/inf value raises
    :class:`synergrasp.InvalidActionError` (a ``ValueError``) and changes nothing.

    ## Observation Space
    ``Box(-inf, inf, (n,), float32)``, n = 118 + dim, in this order (``observation_structure``
    gives the slices as data):

    | part              | size | what                                                        |
    |-------------------|------|-------------------------------------------------------------|
    | `hand_qpos`       | 26   | the hand's joints: hinges in rad, palm pads in m            |
    | `hand_qvel`       | 26   | their velocities                                            |
    | `measured_forces` | 18   | touch readings / F_max, channels in the sensor-layout order |
    | `target_forces`   | 18   | force targets of the last action / F_max                    |
    | `object_pos`      | 3    | the object's centre of mass in the palm frame (m)           |
    | `object_quat`     | 4    | its orientation in the palm frame (w, x, y, z)              |
    | `object_linvel`   | 3    | its linear velocity, palm frame (m/s)                       |
    | `object_angvel`   | 3    | its angular velocity, palm frame (rad/s)                    |
    | `phase`           | 1    | t / T: control steps done / 46                              |
    | `grasp_type`      | 16   | one-hot over the 16 modelled grasp types, taxonomy order    |
    | `previous_action` | dim  | the last action, clipped to [-1, 1]                         |

    Never NaN: a non-finite state ends the episode and is reported as zeros.

    ## Rewards
    ``reward`` chooses the version (default ``"v1"``; ``synergrasp/Grasp-v0`` registers
    ``"v0"``). After control step i (t = i / 46), with epsilon the Ferrari-Canny epsilon of the
    measured contact forces (torques about the object's centre, scaled by 1 / its radius; 8-edge
    friction cones) and f_j the contacts' normal forces:

    **v1** (``synergrasp/Grasp-v1``):

    ``reward = w_q * t * q_i * counts_i + w_success * success_end - w_effort * mean(target) / F_max - w_drop * dropped``

    - ``q_i = epsilon / max_j f_j`` (``info["quality"]``): the epsilon of the contacts once their
      forces are scaled so that the most loaded carries 1. Scale-free: multiplying every contact
      force by one factor leaves it unchanged, so squeezing harder earns nothing, while contacts
      that surround the object and share the load earn more. ``counts_i`` is 1 before the lift
      and, while lifting, only while the object stays within 1 cm of its place in the palm: only
      a holding grasp's quality is paid. The factor t weights the formed grasp over the first
      touches.
    - ``success_end`` is 1 at the last step when the grasp held (``info["is_success"]``): holding
      is the success condition, paid once as a terminal bonus so that it does not outweigh the
      quality (v0's per-step hold made up most of a good grasp's return).
    - A drop (moving more than ``drop_distance_m`` in the palm while lifting) ends the episode
      with ``-w_drop``; the effort, the mean force target, is a cost at every step.

    Weights ``quality_weight`` = 20, ``success_weight`` = 5, ``effort_weight`` = 0.5,
    ``drop_weight`` = 10: the quality term is the larger part of the return of a grasp that holds
    well, and holding pays more than a whole episode's effort (the figures, and the commands that
    measure them, are in the repository's ``docs/decisions/reward.md``).

    **v0** (the first release, ``synergrasp/Grasp-v0``, kept to reproduce its results):

    ``reward = w_eps * t * epsilon' + w_hold * held_i - w_effort * mean(target) / F_max - w_drop * dropped``

    with epsilon' the epsilon of the contact forces / F_max (it grows with squeeze) and
    ``held_i`` = 1 while lifting and the object stays within 1 cm of its place in the palm;
    weights ``epsilon_weight`` = 10, ``hold_weight`` = 1, ``effort_weight`` = 0.5,
    ``drop_weight`` = 10.

    The terms are in ``info`` as ``reward_quality``, ``reward_epsilon``, ``reward_hold`` (v1: the
    success bonus; v0: the per-step hold), ``reward_effort``, ``reward_drop``, with their sign;
    they sum, in that order, to the reward, and the other version's term is 0. Setting a weight
    of the other version away from its default raises :class:`synergrasp.InvalidValueError`.
    The reward at ``reset`` is not given; every term of the reset's info is 0.

    ## Starting State
    A scenario (object, grasp type) is drawn uniformly from the configuration's; the object's
    mass, size and friction are scaled by factors drawn from ``mass_scale_range``,
    ``size_scale_range``, ``friction_scale_range``; the hand takes the grasp type's calibrated
    pre-shape plus uniform noise (``reset_noise_scale``); where an enlarged object would start
    more than 3 mm inside the hand, the hand's joints (and, for the palm, its position) open out
    of it along the contact normals; then one ``mj_forward``, no settling.
    ``reset(seed=s)`` re-seeds the environment's generator (ChaCha8 in Rust); ``reset()`` continues
    it; the first reset without a seed draws one from the operating system. The same seed gives
    bitwise the same episode as the Rust ``GraspEnv`` (and the ``synergrasp rollout`` command).

    ## Episode End
    - Termination: the object is dropped, i.e. after the lift's start it moved more than
      ``drop_distance_m`` (3 cm) from its place in the palm (``info["dropped"]``).
    - Truncation: after 46 control steps (the environment truncates itself: no ``TimeLimit``
      wrapper is needed or registered), or when the physics becomes unstable
      (``info["sim_unstable"]``).

    ``step`` after the end (or before the first reset) raises :class:`synergrasp.NeedsResetError`.

    ## Info
    ``object``, ``grasp_type`` (str), ``step`` (control steps done), ``epsilon``,
    ``epsilon_unit`` (the same with unit contact forces), ``quality`` (epsilon / the largest
    contact force, reward v1's quality), ``force_closure`` (epsilon > 0),
    ``is_success`` (held: after the lift's start within 1 cm of its place, risen at least half
    the lift so far, and the touch sensors reading at least the object's weight; at the last
    step: the grasp held), ``dropped``, ``sim_unstable``,
    ``num_contacts``, ``displacement_m``, ``measured_forces`` and ``target_forces`` (N, numpy
    float64, shape (18,)), ``reward_quality``, ``reward_epsilon``, ``reward_hold``, ``reward_effort``,
    ``reward_drop``, ``object_scales`` (mass, size, friction; numpy float64, shape (3,)).

    ## Arguments
    ``gymnasium.make("synergrasp/Grasp-v1", **kwargs)`` or ``synergrasp.GraspEnv(**kwargs)``; the
    configuration keywords are the fields of the Rust ``EnvConfig``, with the same names and
    defaults (an unknown keyword is a ``TypeError``; a bad value a
    :class:`synergrasp.InvalidValueError`, :class:`synergrasp.UnknownObjectError`, ...):

    | keyword                | default        | meaning                                              |
    |------------------------|----------------|------------------------------------------------------|
    | `action_type`          | `"dynamic"`    | `"dynamic"`, `"static"` or `"raw"`                   |
    | `synergies`            | 8              | k static synergies, 1..=18 (static only)             |
    | `action_mode`          | `"absolute"`   | `"absolute"` or `"residual"`                         |
    | `residual_scale`       | 1.0            | GMR standard deviations per unit of residual action  |
    | `objects`              | `[]` (all)     | objects to draw scenarios from                       |
    | `grasp_types`          | `[]`           | grasp types to draw from (default: the analysed types with demonstrations in the models) |
    | `object`               | None           | shorthand for `objects=[object]`                     |
    | `grasp_type`           | None           | shorthand for `grasp_types=[grasp_type]`             |
    | `frame_skip`           | 20             | physics steps (2 ms) per control step                |
    | `reward`               | `"v1"`         | the reward: `"v1"` or `"v0"` (the first release's)   |
    | `quality_weight`       | 20.0           | v1: w_q                                              |
    | `success_weight`       | 5.0            | v1: w_success                                        |
    | `epsilon_weight`       | 10.0           | v0: w_eps                                            |
    | `hold_weight`          | 1.0            | v0: w_hold                                           |
    | `effort_weight`        | 0.5            | w_effort                                             |
    | `drop_weight`          | 10.0           | w_drop                                               |
    | `drop_distance_m`      | 0.03           | displacement that counts as a drop (m)               |
    | `mass_scale_range`     | `[0.5, 2.0]`   | object mass scale, uniform per episode               |
    | `size_scale_range`     | `[0.9, 1.1]`   | object size scale (mass also x size^3)               |
    | `friction_scale_range` | `[0.5, 1.5]`   | object friction scale                                |
    | `reset_noise_scale`    | 0.01           | starting-pose noise half width (rad; pads and hand position x 0.1 m) |
    | `static_model`         | None           | static synergy model file (None: the shipped one)    |
    | `dynamic_model`        | None           | dynamic synergy model file (None: the shipped one)   |
    | `dynamic_temporal`     | None           | the dynamic model's per-type GMR file (None: shipped) |

    and, for rendering only: ``render_mode`` (None or ``"rgb_array"``), ``width`` and ``height``
    of the frame (480 x 480), ``camera`` (a camera name or id of the scene; None: the scene's
    ``front`` camera). Frames are drawn offscreen by the ``mujoco`` Python package in a renderer
    process of its own, with ``MUJOCO_GL`` where set, else the first backend that works of
    ``glfw`` (with a display), ``egl`` and ``osmesa``; whatever OpenGL does there, this process
    survives it, and a failure is a :class:`~synergrasp.errors.RenderError` that says what to
    install.

    Attributes besides Gymnasium's: ``frame_skip`` (physics steps per control step),
    ``dt`` (seconds per control step), ``max_episode_steps`` (46), ``observation_structure``
    (``{name: slice}``), ``scenarios`` (the (object, grasp type) pairs), ``config`` (every
    ``EnvConfig`` field), ``scene_xml()`` (the compiled MJCF of the current scene with its
    pre-shape as keyframe 0), ``qpos()``, ``qvel()``, ``mocap_pos()``, ``mocap_quat()`` (copies of
    the Rust world's state).

    ## Version History
    - v1: reward v1 (the scale-free quality, a success bonus instead of the per-step hold); the
      dynamics, spaces and observation are v0's.
    - v0: first release (``reward="v0"``).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(
        self,
        render_mode: str | None = None,
        width: int = 480,
        height: int = 480,
        camera: str | int | None = None,
        **config: Any,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r} is not supported; valid: None, 'rgb_array'")
        self._native = _native.Env(config_json(config, type(self).__name__))
        self.render_mode = render_mode
        self._render_args = (width, height, camera)
        self._renderer: Any = None
        dim, n = self._native.action_dim, self._native.observation_dim
        self.action_space = spaces.Box(-1.0, 1.0, (dim,), np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, (n,), np.float32)
        self.frame_skip: int = self._native.frame_skip
        self.dt: float = self.frame_skip * self._native.timestep
        self.max_episode_steps: int = self._native.max_episode_steps
        self.observation_structure: dict[str, slice] = observation_slices(self._native.observation_structure)
        self.scenarios: list[tuple[str, str]] = list(self._native.scenarios)
        self.metadata = dict(self.metadata, render_fps=int(round(1.0 / self.dt)))

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickling (``pickle``, ``copy.deepcopy``, multiprocessing) re-creates the environment
        from its configuration and render arguments, as Gymnasium's MuJoCo environments do
        (``EzPickle``): the copy is a new environment that needs ``reset()``; the episode in
        progress and the generator's state are not carried over."""
        width, height, camera = self._render_args
        kwargs = dict(self.config, render_mode=self.render_mode, width=width, height=height, camera=camera)
        return (_rebuild, (type(self), kwargs))

    @property
    def config(self) -> dict[str, Any]:
        """Every ``EnvConfig`` field of this environment (the defaults filled in)."""
        import json

        return json.loads(self._native.config_json)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[np.ndarray, dict[str, Any]]:
        """Starts an episode.

        Args:
            seed: re-seeds the generator of the scenario and randomisation draws (an int in
                [0, 2**64)); None continues it.
            options: not used; must be None or empty.

        Returns:
            The first observation (float32) and the reset's info.
        """
        if options:
            raise ValueError(f"GraspEnv.reset takes no options; got {sorted(options)}")
        if seed is not None and not (isinstance(seed, (int, np.integer)) and 0 <= int(seed) < 2**64):
            raise ValueError(f"seed must be an int in [0, 2**64) or None, not {seed!r}")
        super().reset(seed=None if seed is None else int(seed))  # self.np_random; the Rust generator is separate
        obs = self._native.reset(None if seed is None else int(seed))
        return obs, self._native.info()

    def step(self, action: np.ndarray) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        """One control step (``frame_skip`` physics steps), the GIL released while it runs.

        Args:
            action: shape ``(dim,)``, any real dtype (converted to float32), finite; values
                outside [-1, 1] are clipped.

        Returns:
            observation (float32), reward (float), terminated, truncated, info.

        Raises:
            InvalidActionError: wrong shape or a non-finite value (nothing changes).
            NeedsResetError: before the first reset or after the episode ended.
        """
        obs, reward, terminated, truncated = self._native.step(np.asarray(action, dtype=np.float32))
        return obs, reward, terminated, truncated, self._native.info()

    def render(self) -> np.ndarray | None:  # type: ignore[override]
        """An RGB frame (height, width, 3) of the current state for ``render_mode="rgb_array"``;
        None without a render mode."""
        if self.render_mode is None:
            gymnasium.logger.warn("render() called without a render_mode; pass render_mode='rgb_array' to the constructor")
            return None
        if self._renderer is None:
            from ._render import SceneRenderer

            self._renderer = SceneRenderer(*self._render_args)
        info = self._native.info()
        return self._renderer.render(
            (info["object"], info["grasp_type"]),
            self._native.scene_xml,
            self._native.qpos(),
            self._native.mocap_pos(),
            self._native.mocap_quat(),
            float(info["object_scales"][1]),
        )

    def close(self) -> None:
        """Frees the renderer, if any."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def scene_xml(self) -> str:
        """The compiled MJCF of the current scenario's scene, with its pre-shape as keyframe 0."""
        return self._native.scene_xml()

    def qpos(self) -> np.ndarray:
        """The Rust world's ``qpos`` now (a float64 copy)."""
        return self._native.qpos()

    def qvel(self) -> np.ndarray:
        """The Rust world's ``qvel`` now (a float64 copy)."""
        return self._native.qvel()

    def mocap_pos(self) -> np.ndarray:
        """The Rust world's mocap positions, shape (nmocap, 3)."""
        return self._native.mocap_pos()

    def mocap_quat(self) -> np.ndarray:
        """The Rust world's mocap orientations (w, x, y, z), shape (nmocap, 4)."""
        return self._native.mocap_quat()

    @property
    def step_index(self) -> int:
        """Control steps done in this episode."""
        return self._native.step_index


def _rebuild(cls: type, kwargs: dict[str, Any]) -> Any:
    """Unpickles an environment: a new one built with the pickled keyword arguments."""
    return cls(**kwargs)
