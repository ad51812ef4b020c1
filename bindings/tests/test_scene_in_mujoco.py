"""The scenes written by `synergrasp scene` load and step in the `mujoco` Python package."""
import pathlib
import subprocess

import mujoco
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = ROOT / "target" / "release" / "synergrasp"


def test_exported_scene_loads_and_steps_in_python_mujoco(tmp_path):
    out = tmp_path / "scene.xml"
    subprocess.run([BIN, "scene", "--object", "mug", "--grasp", "medium_wrap", "--out", out], check=True)
    model = mujoco.MjModel.from_xml_path(str(out))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    assert model.key(0).name == "medium_wrap"
    assert [model.sensor(i).name for i in range(3)] == ["rh_thumb_dp_touch", "rh_thumb_pp_touch", "rh_index_dp_touch"]
    for _ in range(500):
        mujoco.mj_step(model, data)
    assert np.all(np.isfinite(data.qpos))
    assert all(w.number == 0 for w in data.warning)
