"""Offscreen rendering of a synergrasp scene through the ``mujoco`` Python package.

The Rust environment owns the simulation; for a frame, the scene's compiled MJCF
(``scene_xml()``) is loaded once per scenario into a ``mujoco.MjModel``, the Rust world's
``qpos`` and mocap pose are copied into a ``mujoco.MjData``, ``mj_forward`` places the bodies and
``mujoco.Renderer`` draws them. Which OpenGL the ``mujoco`` package uses is chosen by the
``MUJOCO_GL`` environment variable *before* ``mujoco`` is first imported: ``egl`` (a GPU without a
display), ``osmesa`` (CPU only, Mesa's libOSMesa; installed by ``scripts/setup``) or ``glfw``
(a desktop with a display, the default).

Mesa's OSMesa and triton (which torch imports lazily, e.g. when stable-baselines3 builds its
optimiser) each carry an LLVM; importing triton after libOSMesa is loaded crashes the process
(segmentation fault; seen with Debian's libosmesa6 and triton 3.9). So with ``MUJOCO_GL=osmesa``
the first renderer imports triton, when it is installed, before it imports ``mujoco``; the reverse
order is safe. Code that imports ``mujoco`` itself under ``MUJOCO_GL=osmesa`` and trains with
torch afterwards should ``import triton`` (or ``import torch._dynamo``) first.

Object randomisation of size (``size_scale_range``, off by default) changes the Rust model's
geoms; the frame shows the nominal size.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from typing import Any, Callable

import numpy as np


def _import_mujoco() -> Any:
    """``import mujoco``, with triton imported first under OSMesa (see the module docstring)."""
    if (
        os.environ.get("MUJOCO_GL", "").strip().lower() == "osmesa"
        and "mujoco" not in sys.modules  # once it is, libOSMesa is loaded: importing triton now would crash
        and "triton" not in sys.modules
        and importlib.util.find_spec("triton") is not None
    ):
        import triton  # noqa: F401
    import mujoco

    return mujoco


class SceneRenderer:
    """Draws frames of the scenes of one environment, one ``mujoco.MjModel`` per scenario."""

    def __init__(self, width: int, height: int, camera: str | int | None) -> None:
        self._mujoco = _import_mujoco()  # only when rendering: MUJOCO_GL is read at import
        self.width, self.height, self.camera = int(width), int(height), camera
        self._scenes: dict[Any, tuple[Any, Any]] = {}
        self._key: Any = None
        self._renderer: Any = None

    def render(self, key: Any, scene_xml: Callable[[], str], qpos: np.ndarray, mocap_pos: np.ndarray, mocap_quat: np.ndarray) -> np.ndarray:
        """An RGB frame, shape (height, width, 3), uint8, of the state given."""
        mj = self._mujoco
        if key not in self._scenes:
            model = mj.MjModel.from_xml_string(scene_xml())
            model.vis.global_.offwidth = max(model.vis.global_.offwidth, self.width)
            model.vis.global_.offheight = max(model.vis.global_.offheight, self.height)
            self._scenes[key] = (model, mj.MjData(model))
        model, data = self._scenes[key]
        if model.nq != qpos.shape[0] or model.nmocap != mocap_pos.shape[0]:
            raise RuntimeError(f"the scene's MJCF has nq={model.nq}, nmocap={model.nmocap}; the environment's world has nq={qpos.shape[0]}, nmocap={mocap_pos.shape[0]}")
        if self._key != key:
            if self._renderer is not None:
                self._renderer.close()
            self._renderer = mj.Renderer(model, height=self.height, width=self.width)
            self._key = key
        data.qpos[:] = qpos
        data.mocap_pos[:] = mocap_pos
        data.mocap_quat[:] = mocap_quat
        mj.mj_forward(model, data)
        camera = self.camera
        if camera is None:
            camera = "front" if mj.mj_name2id(model, mj.mjtObj.mjOBJ_CAMERA, "front") >= 0 else -1
        self._renderer.update_scene(data, camera=camera)
        return self._renderer.render()

    def close(self) -> None:
        """Frees the OpenGL context."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        self._scenes.clear()
        self._key = None
