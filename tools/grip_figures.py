"""The grip figures of recorded data sets (.npz of `synergrasp demos`), to compare recordings.

Usage: .venv/bin/python tools/grip_figures.py DEMOS.npz [DEMOS.npz ...]
Needs target/release/synergrasp (cargo build --release -p synergrasp-cli) for the objects' masses.

Per data set: Spearman's correlation across (object, grasp type) pairs between the mean plateau
grip force (the readings' sum over steps 21-30, before the lift) and the object's weight; that
force over the weight per grasp (10th, 50th, 90th percentile, least, largest); the share of grasps
with a reading above 0.3 N at step 0; the median step at which the readings' sum first reaches
90 % of its last value; the 99.9th percentile of the readings and `max_force_n` (N). The same
definitions as the recording summary's `grip` (policies/src/record.rs), which adds the safety
margins over the grasp-force optimum at the final contacts.
"""
import json
import subprocess
import sys

import numpy as np

PLATEAU = slice(21, 31)
CONTACT_N = 0.3
G = 9.81


def ranks(v):
    """Ranks 0..n-1, ties in order (the pair means here have none)."""
    order = np.argsort(v, kind="stable")
    r = np.empty(len(v))
    r[order] = np.arange(len(v))
    return r


def main(paths):
    listing = subprocess.run(["target/release/synergrasp", "list", "objects", "--json"], capture_output=True, text=True, check=True).stdout
    mass = {o["index"]: o["mass_kg"] for o in json.loads(listing)}
    for path in paths:
        d = np.load(path)
        forces = d["forces"].astype(np.float64) * float(d["max_force_n"])
        total = forces.sum(axis=2)
        weight = np.array([mass[int(o)] * s[0] * G for o, s in zip(d["object_id"], d["object_scales"])])
        plateau = total[:, PLATEAU].mean(axis=1)
        pairs = {}
        for i, key in enumerate(zip(d["grasp_type"].tolist(), d["object_id"].tolist())):
            pairs.setdefault(key, []).append(i)
        grip = np.array([plateau[ix].mean() for ix in pairs.values()])
        load = np.array([weight[ix].mean() for ix in pairs.values()])
        rho = np.corrcoef(ranks(grip), ranks(load))[0, 1]
        ratio = plateau / weight
        step0 = (forces[:, 0, :] > CONTACT_N).any(axis=1).mean()
        rise90 = np.median([int(np.argmax(t >= 0.9 * t[-1])) for t in total])
        p10, p50, p90 = np.percentile(ratio, [10, 50, 90])
        print(f"{path}: {len(forces)} grasps, {len(pairs)} pairs; Spearman(grip, weight) {rho:.3f}; "
              f"grip / weight {p10:.1f} / {p50:.1f} / {p90:.1f} (10/50/90 %; {ratio.min():.1f}..{ratio.max():.1f}); "
              f"touching at step 0 {100 * step0:.1f} %; 90 % of the last total at step {rise90:.0f}; "
              f"readings' 99.9th percentile {np.percentile(forces, 99.9):.2f} N; max_force_n {float(d['max_force_n']):.2f} N")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
