"""Renders the README figure: grasp pre-shapes of the synergrasp world.

Usage: .venv/bin/python scripts/render_figure.py OUT.png
Needs target/release/synergrasp (cargo build --release -p synergrasp-cli) and offscreen
rendering (MUJOCO_GL=osmesa with Debian's libosmesa6, which scripts/setup installs).
Each panel: the scene written by `synergrasp scene`, at the grasp's pre-shape (keyframe 0).
"""
import os
import pathlib
import subprocess
import sys
import tempfile

os.environ.setdefault("MUJOCO_GL", "osmesa")
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
PANELS = [("marker", "small_diameter"), ("tennis_ball", "tripod"), ("box", "parallel_extension"), ("card", "lateral")]


def render(obj, grasp, tmp):
    path = pathlib.Path(tmp) / f"{obj}.xml"
    subprocess.run([ROOT / "target/release/synergrasp", "scene", "--object", obj, "--grasp", grasp, "--out", path], check=True)
    m = mujoco.MjModel.from_xml_path(str(path))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    mujoco.mj_forward(m, d)
    r = mujoco.Renderer(m, 360, 480)
    cam = mujoco.MjvCamera()
    cam.lookat[:] = d.xipos[m.body("object").id]
    cam.distance, cam.azimuth, cam.elevation = 0.32, 150, -25
    r.update_scene(d, cam)
    return r.render()


def main(out):
    with tempfile.TemporaryDirectory() as tmp:
        imgs = [render(o, g, tmp) for o, g in PANELS]
    Image.fromarray(np.concatenate(imgs, axis=1)).save(out)


if __name__ == "__main__":
    main(sys.argv[1])
