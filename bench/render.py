"""Frames per second of ``render()`` on this machine, per offscreen backend (a benchmark, not a test).

For each backend (``MUJOCO_GL`` = ``egl`` and ``osmesa``, each in a fresh process without a
display), an environment with ``render_mode="rgb_array"`` renders ``--frames`` frames at each size,
interleaved with control steps of the zero action so that each frame is of a new state, against
``mujoco.Renderer`` drawing the same scene with the same settings (Mesa's shadow map size) in
that process directly (no renderer process, no frame sent through a pipe). ``fps`` is synergrasp's, ``direct_fps`` the direct renderer's, and
their ratio what the renderer's own process costs. The start (the renderer process and its
OpenGL context) is timed apart.

    .venv/bin/python bench/render.py [--frames 100] [--sizes 480x480,128x128] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import textwrap

CASE = """
import json, sys, time
import numpy as np
import synergrasp
frames, sizes = int(sys.argv[1]), [tuple(map(int, s.split("x"))) for s in sys.argv[2].split(",")]
out = {}
for w, h in sizes:
    env = synergrasp.GraspEnv(action_type="static", object="can", grasp_type="large_diameter", render_mode="rgb_array", width=w, height=h,
                              mass_scale_range=[1, 1], size_scale_range=[1, 1], friction_scale_range=[1, 1], reset_noise_scale=0.0)
    env.reset(seed=0)
    t = time.perf_counter(); env.render(); start = time.perf_counter() - t
    import mujoco  # after synergrasp's renderer started: the direct renderer of the same scene
    from synergrasp._render_worker import SOFTWARE_SHADOW_SIZE
    model = mujoco.MjModel.from_xml_string(env.scene_xml())
    model.vis.quality.shadowsize = min(model.vis.quality.shadowsize, SOFTWARE_SHADOW_SIZE)  # as the renderer on Mesa
    model.vis.global_.offwidth, model.vis.global_.offheight = max(w, model.vis.global_.offwidth), max(h, model.vis.global_.offheight)
    data, direct = mujoco.MjData(model), mujoco.Renderer(model, height=h, width=w)
    ours = theirs = 0.0
    zero = np.zeros(env.action_space.shape, np.float32)
    for i in range(frames):
        if i % 46 == 45:
            env.reset(seed=i)
        env.step(zero)
        t = time.perf_counter(); env.render(); ours += time.perf_counter() - t
        t = time.perf_counter()
        data.qpos[:], data.mocap_pos[:], data.mocap_quat[:] = env.qpos(), env.mocap_pos(), env.mocap_quat()
        mujoco.mj_forward(model, data); direct.update_scene(data, camera="front"); direct.render()
        theirs += time.perf_counter() - t
    direct.close(); env.close()
    out[f"{w}x{h}"] = {"fps": frames / ours, "direct_fps": frames / theirs, "ratio": theirs / ours, "start_s": start}
print(json.dumps(out))
"""


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--frames", type=int, default=100, help="frames per size and backend")
    p.add_argument("--sizes", default="480x480,128x128", help="comma-separated WIDTHxHEIGHT")
    p.add_argument("--json", action="store_true", help="print the figures as JSON instead of a table")
    args = p.parse_args()
    results = {}
    for backend in ("egl", "osmesa"):
        env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "PYOPENGL_PLATFORM")}
        env["MUJOCO_GL"] = backend
        r = subprocess.run([sys.executable, "-c", textwrap.dedent(CASE), str(args.frames), args.sizes], capture_output=True, text=True, env=env)
        results[backend] = json.loads(r.stdout.strip().splitlines()[-1]) if r.returncode == 0 else {"error": r.stderr.strip().splitlines()[-1:]}
    if args.json:
        print(json.dumps(results, indent=2))
        return 0
    print(f"{'backend':<8} {'size':>9} {'fps':>8} {'direct fps':>11} {'ratio':>6} {'start s':>8}")
    for backend, sizes in results.items():
        if "error" in sizes:
            print(f"{backend:<8} does not render here: {sizes['error']}")
            continue
        for size, f in sizes.items():
            print(f"{backend:<8} {size:>9} {f['fps']:8.1f} {f['direct_fps']:11.1f} {f['ratio']:6.2f} {f['start_s']:8.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
