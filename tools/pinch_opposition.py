"""How well the thumb pad can oppose the index pad in a human-like pinch, per index pad twist.

Usage: .venv/bin/python tools/pinch_opposition.py [TWIST_DEG ...]   (default: 0 20 35 50)
Needs target/release/synergrasp (cargo build --release -p synergrasp-cli).

The figures behind `INDEX_PAD_TWIST` in env/src/hand.rs. It does this:
- takes the hand of the box's palmar pinch scene (`synergrasp scene`), with its base at the origin;
- turns the index's distal phalanx by each twist about its long axis (the DIP still flexes about
  the middle phalanx's axis);
- searches the thumb's four joints and the index's MCP flexion and spread, PIP and DIP (within a
  human pinch's range: MCP up to 60, PIP up to 70, DIP up to 40 degrees) for the posture that puts
  the thumb pad W in front of the index pad, along the index pad's normal, with the two pad
  normals opposed (L-BFGS-B from 40 seeded random starts).
It prints the angle between the pad normals (180 = face to face) and the position miss, for W =
1.8, 3.5 and 5 cm.
"""
import pathlib
import re
import subprocess
import sys
import tempfile

import mujoco
import numpy as np
from scipy.optimize import minimize

ROOT = pathlib.Path(__file__).resolve().parents[1]
THUMB = ["thumb_cmc_flex", "thumb_cmc_abd", "thumb_mcp", "thumb_ip"]
INDEX = ["index_mcp", "index_pip", "index_dip", "index_mcp_abd"]
HUMAN_MAX_DEG = {"index_mcp": 60, "index_pip": 70, "index_dip": 40}
WIDTHS = [0.018, 0.035, 0.05]


def scene():
    with tempfile.TemporaryDirectory() as tmp:
        path = pathlib.Path(tmp) / "pinch.xml"
        cmd = [ROOT / "target/release/synergrasp", "scene", "--object", "box", "--grasp", "palmar_pinch", "--out", path]
        subprocess.run(cmd, check=True)
        return path.read_text()


def with_twist(xml, deg):
    """The index's distal body turned by `deg` about x, its DIP axis the middle phalanx's y."""
    t = np.radians(deg)
    body = re.compile(r'(<body gravcomp="1" name="rh_index_dp" pos="[^"]*")( quat="[^"]*")?>')
    xml, n = body.subn(lambda m: m.group(1) + f' quat="{np.cos(t / 2):.6f} {np.sin(t / 2):.6f} 0 0">', xml)
    joint = re.compile(r'<joint name="rh_index_dip"( axis="[^"]*")? range=')
    xml, k = joint.subn(f'<joint name="rh_index_dip" axis="0 {np.cos(t):.6f} {-np.sin(t):.6f}" range=', xml)
    assert n == 1 and k == 1, "the index's distal body or DIP joint was not found in the scene"
    return xml


def opposition(xml):
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key("palmar_pinch").id)
    root = m.jnt_qposadr[m.body("rh_palm").jntadr[0]]
    d.qpos[root:root + 7] = [0, 0, 0, 1, 0, 0, 0]
    names = THUMB + INDEX
    adr = [m.jnt_qposadr[m.joint("rh_" + n).id] for n in names]
    bounds = np.array([m.jnt_range[m.joint("rh_" + n).id] for n in names])
    for i, n in enumerate(names):
        if n in HUMAN_MAX_DEG:
            bounds[i, 1] = min(bounds[i, 1], np.radians(HUMAN_MAX_DEG[n]))

    def pad(digit):
        # the skin point under the distal touch site, and the pad normal (-z of the distal body)
        b, s = m.body(f"rh_{digit}_dp").id, m.site(f"rh_{digit}_dp_site").id
        n = -d.xmat[b].reshape(3, 3)[:, 2]
        return d.site_xpos[s] + n * m.geom_size[m.geom(f"rh_{digit}_dp").id][0], n

    def pose(x):
        d.qpos[adr] = x
        mujoco.mj_kinematics(m, d)
        return pad("thumb"), pad("index")

    rows = []
    for w in WIDTHS:
        def cost(x):
            (pt, nt), (pi, ni) = pose(x)
            return np.sum((pt - (pi + ni * w)) ** 2) / 1e-4 + 3 * (1 + nt @ ni)

        rng = np.random.default_rng(2)
        best = min((minimize(cost, bounds[:, 0] + rng.random(len(names)) * (bounds[:, 1] - bounds[:, 0]),
                             method="L-BFGS-B", bounds=list(map(tuple, bounds))) for _ in range(40)),
                   key=lambda r: r.fun)
        (pt, nt), (pi, ni) = pose(best.x)
        rows.append((w, np.degrees(np.arccos(np.clip(nt @ ni, -1, 1))), 1e3 * np.linalg.norm(pt - (pi + ni * w))))
    return rows


def main():
    twists = [float(a) for a in sys.argv[1:]] or [0, 20, 35, 50]
    xml = scene()
    print("index pad twist (deg) | pads apart (cm) | angle between pad normals (deg) | miss (mm)")
    for t in twists:
        for w, angle, miss in opposition(with_twist(xml, t)):
            print(f"{t:21.0f} | {100 * w:15.1f} | {angle:31.0f} | {miss:9.1f}")


if __name__ == "__main__":
    main()
