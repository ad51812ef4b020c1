"""Rendering on a machine without a display, each case in a fresh Python process.

A fresh process because what is tested is what happens to a process: the OpenGL backend is
chosen once per process, a failed backend could abort it on the second try, and Mesa's LLVM
clashes with torch's (triton's) depending on the order of imports. Each case runs with no
``DISPLAY``, ``MUJOCO_GL`` as given, and must exit 0 having printed what it checked.
"""
import json
import os
import subprocess
import sys
import textwrap

import pytest

TIMEOUT = 600


def run_py(code: str, mujoco_gl: str | None) -> dict:
    """Runs ``code`` in a fresh interpreter without a display; returns its last stdout line as JSON."""
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "MUJOCO_GL", "PYOPENGL_PLATFORM")}
    if mujoco_gl is not None:
        env["MUJOCO_GL"] = mujoco_gl
    r = subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, env=env, timeout=TIMEOUT)
    assert r.returncode == 0, f"exit status {r.returncode} (MUJOCO_GL={mujoco_gl})\nstdout: {r.stdout[-2000:]}\nstderr: {r.stderr[-4000:]}"
    return json.loads(r.stdout.strip().splitlines()[-1])


FRAME = """
import gymnasium as gym, numpy as np, synergrasp
env = gym.make("synergrasp/Grasp-v1", action_type="static", object="can", render_mode="rgb_array", width=64, height=48)
env.reset(seed=0)
frame = env.render()
backend = env.unwrapped._renderer.backend
env.step(np.zeros(8, np.float32))
again = env.render()
env.close()
"""


def _available(backend: str) -> bool:
    """Whether ``MUJOCO_GL=backend`` draws a frame on this machine."""
    try:
        run_py(FRAME + "import json; print(json.dumps({}))", backend)
    except AssertionError:
        return False
    return True


@pytest.fixture(scope="module")
def backends():
    """The backends that work here: osmesa must (scripts/setup installs Mesa); egl where available."""
    return {b: _available(b) for b in ("egl", "osmesa")}


def test_without_mujoco_gl_a_headless_machine_gets_frames(backends):
    out = run_py(FRAME + "import json; print(json.dumps({'shape': frame.shape, 'std': float(frame.std()), 'backend': backend, 'same': bool((frame == again).all())}))", None)
    assert out["shape"] == [48, 64, 3] and out["std"] > 5, out
    assert out["backend"] in ("egl", "osmesa") and backends[out["backend"]], out
    assert backends["osmesa"], "scripts/setup installs libosmesa6: MUJOCO_GL=osmesa must render here"


# the import orders of torch and mujoco before synergrasp renders, and torch's use of triton
# (the second LLVM) after the renderer started
ORDERS = {
    "torch-then-mujoco": "import torch, torch._dynamo\nimport mujoco\n",
    "mujoco-then-torch": "import mujoco\nimport torch, torch._dynamo\n",
    "neither": "",
}
AFTER = """
import torch, torch._dynamo  # triton's LLVM, loaded after the renderer's process started
torch.set_num_threads(1)
x = torch.nn.Linear(4, 4)(torch.ones(1, 4)).sum().item()
"""


@pytest.mark.parametrize("mujoco_gl", [None, "osmesa", "egl"])
@pytest.mark.parametrize("order", list(ORDERS))
def test_frames_in_every_import_order_and_backend(order, mujoco_gl, backends):
    if mujoco_gl is not None and not backends[mujoco_gl]:
        pytest.skip(f"MUJOCO_GL={mujoco_gl} does not render on this machine")
    if order == "mujoco-then-torch" and mujoco_gl == "osmesa":
        # the caller's own `import mujoco` under MUJOCO_GL=osmesa loads libOSMesa into the
        # caller's process before triton: that segfaults without synergrasp imported at all
        # (mujoco#644); synergrasp imports neither mujoco nor OpenGL in the caller's process
        pytest.skip("`import mujoco` under MUJOCO_GL=osmesa, then triton, crashes without synergrasp too (mujoco#644)")
    out = run_py(ORDERS[order] + FRAME + AFTER + "import json; print(json.dumps({'std': float(frame.std()), 'backend': backend}))", mujoco_gl)
    assert out["std"] > 5 and out["backend"] == (mujoco_gl or out["backend"]), out


def test_a_backend_that_fails_raises_render_error_every_time():
    # the reproduction: two attempts in one process; the second used to abort Python
    code = """
    import json, gymnasium as gym, synergrasp
    errors = []
    for i in range(3):
        env = gym.make("synergrasp/Grasp-v1", render_mode="rgb_array"); env.reset(seed=0)
        try:
            env.render()
        except synergrasp.RenderError as e:
            errors.append(str(e))
        env.step(env.action_space.sample())  # the environment is unaffected
        env.close()
    print(json.dumps(errors))
    """
    errors = run_py(code, "no-such-backend")
    assert len(errors) == 3, errors
    assert all("MUJOCO_GL=no-such-backend" in e and "libosmesa6" in e for e in errors), errors[0]


def test_check_env_on_the_registered_id_for_each_action_type():
    code = """
    import json, gymnasium as gym, synergrasp
    from gymnasium.utils.env_checker import check_env
    checked = []
    for action_type in ("dynamic", "static", "raw"):
        env = gym.make("synergrasp/Grasp-v1", action_type=action_type, render_mode="rgb_array", width=48, height=48)
        check_env(env.unwrapped)
        checked.append(action_type)
        env.close()
    print(json.dumps(checked))
    """
    assert run_py(code, None) == ["dynamic", "static", "raw"]
