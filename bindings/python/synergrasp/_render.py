"""Offscreen rendering of a synergrasp scene, in a process of its own.

The Rust environment owns the simulation; for a frame, the scene's compiled MJCF
(``scene_xml()``, sent once per scenario) and the Rust world's ``qpos`` and mocap pose go to a
renderer process (:mod:`synergrasp._render_worker`), where the ``mujoco`` package places the
bodies and ``mujoco.Renderer`` draws them. The renderer has a process of its own because OpenGL
can take a process down: a failed backend aborts it on the next try (libc++abi's "recursive
initialization"), and Mesa's LLVM (OSMesa, EGL's llvmpipe) crashes beside triton's, which torch
loads (mujoco#644). In its own process neither touches the caller, whatever it imported in which
order: a failure is a :class:`~synergrasp.errors.RenderError`, every time it is tried.

The OpenGL backend is ``MUJOCO_GL`` where the caller set it; otherwise the first that draws of
``glfw`` (only with a display: ``DISPLAY`` or ``WAYLAND_DISPLAY`` set), ``egl`` (a GPU, or Mesa's
llvmpipe without one) and ``osmesa`` (Mesa on the CPU; ``scripts/setup`` installs it). The one
found is kept for the rest of the process.

Object randomisation of size (``size_scale_range``) changes the Rust model's geoms: each frame
request carries the episode's size scale, and the renderer scales the object's geoms likewise.
"""

from __future__ import annotations

import os
import pickle
import select
import struct
import subprocess
import sys
import tempfile
from typing import Any, Callable

import numpy as np

from .errors import RenderError

_WORKER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "_render_worker.py")
# Seconds to wait for the renderer process: its start (Python, numpy, mujoco and an OpenGL
# context) takes about a second here; a frame, milliseconds.
START_TIMEOUT_S = 120.0
FRAME_TIMEOUT_S = 60.0
# How to get an offscreen backend, for the error that says none works.
_INSTALL_HINT = (
    "install Mesa's offscreen OpenGL (Debian/Ubuntu: `apt-get install libosmesa6` for MUJOCO_GL=osmesa, "
    "or `libegl1 libgl1-mesa-dri` for MUJOCO_GL=egl; scripts/setup installs libosmesa6), "
    "or set MUJOCO_GL to a backend that works here (egl with a GPU driver, glfw with a display)"
)

_backend: str | None = None  # the backend that drew a frame in this process


def backend_candidates() -> list[str]:
    """The ``MUJOCO_GL`` values to try, in order: the caller's choice alone, else the defaults."""
    chosen = os.environ.get("MUJOCO_GL", "").strip().lower()
    if chosen:
        return [chosen]
    display = bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    return (["glfw"] if display else []) + ["egl", "osmesa"]


class _Process:
    """One renderer process with one backend; raises RenderError when it fails or dies."""

    def __init__(self, backend: str, width: int, height: int) -> None:
        self.backend = backend
        env = dict(os.environ, MUJOCO_GL=backend)
        if backend in ("egl", "osmesa"):
            env["PYOPENGL_PLATFORM"] = backend  # PyOpenGL must agree with mujoco's context
        self._stderr = tempfile.TemporaryFile()
        self._proc = subprocess.Popen(
            [sys.executable, _WORKER], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self._stderr, env=env, close_fds=True, bufsize=0
        )
        self.request(("init", width, height), START_TIMEOUT_S)

    def request(self, msg: tuple[Any, ...], timeout_s: float) -> Any:
        try:
            b = pickle.dumps(msg, protocol=pickle.HIGHEST_PROTOCOL)
            assert self._proc.stdin is not None and self._proc.stdout is not None
            self._proc.stdin.write(struct.pack("<I", len(b)) + b)
            self._proc.stdin.flush()
            head = self._read(4, timeout_s)
            (n,) = struct.unpack("<I", head)
            status, value = pickle.loads(self._read(n, timeout_s))
        except (OSError, EOFError, TimeoutError, pickle.UnpicklingError, struct.error) as e:
            reason = self._death(e)
            self.close()
            raise RenderError(f"MUJOCO_GL={self.backend}: {reason}") from None
        if status != "ok":
            raise RenderError(f"MUJOCO_GL={self.backend}: {value}")
        return value

    def _read(self, n: int, timeout_s: float) -> bytes:
        out = self._proc.stdout
        assert out is not None
        parts, got = [], 0
        while got < n:
            if not select.select([out], [], [], timeout_s)[0]:
                raise TimeoutError(f"no answer in {timeout_s:.0f} s")
            chunk = out.read(n - got)
            if not chunk:
                raise EOFError("the renderer process ended")
            parts.append(chunk)
            got += len(chunk)
        return b"".join(parts)

    def _death(self, e: Exception) -> str:
        """What ended the process: its exit status and the last lines it wrote to stderr."""
        try:
            code = self._proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            return str(e)
        self._stderr.seek(0)
        tail = self._stderr.read().decode(errors="replace").strip().splitlines()[-3:]
        how = f"killed by signal {-code}" if code < 0 else f"exit status {code}"
        return f"the renderer process ended ({how}): " + (" | ".join(tail) or str(e))

    def close(self) -> None:
        if self._proc.poll() is None:
            try:
                b = pickle.dumps(("close",))
                assert self._proc.stdin is not None
                self._proc.stdin.write(struct.pack("<I", len(b)) + b)
                self._proc.stdin.close()
                self._proc.wait(timeout=5)
            except (OSError, subprocess.TimeoutExpired):
                self._proc.kill()
                self._proc.wait()
        for f in (self._proc.stdin, self._proc.stdout):
            if f is not None and not f.closed:
                try:
                    f.close()
                except OSError:
                    pass
        self._stderr.close()


def _start(width: int, height: int) -> _Process:
    """A renderer process with the kept backend, or the first of the candidates that draws."""
    global _backend
    candidates = [_backend] if _backend else backend_candidates()
    failures = []
    for backend in candidates:
        try:
            proc = _Process(backend, width, height)
        except RenderError as e:
            failures.append(str(e))
            continue
        _backend = backend
        return proc
    raise RenderError("no OpenGL backend could render offscreen (" + "; ".join(failures) + "): " + _INSTALL_HINT)


class SceneRenderer:
    """Draws frames of the scenes of one environment, in its own renderer process."""

    def __init__(self, width: int, height: int, camera: str | int | None) -> None:
        self.width, self.height, self.camera = int(width), int(height), camera
        self._proc: _Process | None = None
        self._owner = os.getpid()  # a forked copy must not talk to its parent's renderer process
        self._sent: set[Any] = set()  # the scenes the process has compiled

    @property
    def backend(self) -> str | None:
        """The ``MUJOCO_GL`` backend of the renderer process, once it has started."""
        return None if self._proc is None else self._proc.backend

    def render(self, key: Any, scene_xml: Callable[[], str], qpos: np.ndarray, mocap_pos: np.ndarray, mocap_quat: np.ndarray, size_scale: float = 1.0) -> np.ndarray:
        """An RGB frame, shape (height, width, 3), uint8, of the state given, the object's geoms
        scaled by ``size_scale`` about its origin (as the environment's size randomisation does).

        Raises:
            RenderError: no backend renders here, or the renderer process failed (a later call
                starts a new one).
        """
        if self._owner != os.getpid():  # forked: the renderer process is the parent's
            self._proc, self._owner = None, os.getpid()
        if self._proc is None:
            self._proc = _start(self.width, self.height)
            self._sent.clear()
        xml = None if key in self._sent else scene_xml()
        request = ("frame", key, xml, np.asarray(qpos, np.float64), np.asarray(mocap_pos, np.float64), np.asarray(mocap_quat, np.float64), self.camera, float(size_scale))
        try:
            pixels = self._proc.request(request, FRAME_TIMEOUT_S)
        except RenderError:
            if self._proc._proc.poll() is not None:  # the process is gone: the next call starts another
                self._proc = None
            raise
        self._sent.add(key)
        return np.frombuffer(pixels, np.uint8).reshape(self.height, self.width, 3).copy()

    def close(self) -> None:
        """Ends the renderer process."""
        if self._proc is not None and self._owner == os.getpid():
            self._proc.close()
        self._proc = None
        self._sent.clear()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:
            pass
