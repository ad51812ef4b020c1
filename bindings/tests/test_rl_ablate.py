"""python -m synergrasp.experiments.ablate: a tiny ablation (two spaces, one seed, 1024 timesteps).

Checks the files it writes (the figure, summary.json, summary.md, curves.csv, each run's folder),
the table's rows, the figure link relative to OUT's parent (as `synergrasp reproduce` includes
results/rl/summary.md in results/REPORT.md), that a second call reuses the finished runs, and
that a bad space is refused.
"""
import json
import subprocess
import sys

import pytest

from synergrasp.experiments import ablate

PY = sys.executable
SPACES = ["raw", "static-2"]


@pytest.fixture(scope="module")
def ablation(tmp_path_factory):
    out = tmp_path_factory.mktemp("ablate") / "rl"
    cmd = [PY, "-m", "synergrasp.experiments.ablate", "--timesteps", "1024", "--seeds", "1", "--spaces", ",".join(SPACES),
           "--num-envs", "2", "--n-steps", "256", "--n-epochs", "2", "--eval-episodes", "4", "--bins", "4", "--no-progress",
           "--out", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    return out, cmd, r


def test_files_and_table(ablation):
    out, _, r = ablation
    assert "[ablate] run 1/2: raw, seed 0" in r.stderr and "[ablate] run 2/2: static-2, seed 0" in r.stderr
    png = (out / "curves.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000
    for space in SPACES:
        run = out / "runs" / space / "seed0"
        for name in ("episodes.csv", "eval.json", "run.json", "model.zip"):
            assert (run / name).is_file(), run / name
    summary = json.loads((out / "summary.json").read_text())
    assert list(summary["spaces"]) == SPACES and summary["seeds"] == 1 and summary["timesteps"] == 1024
    assert summary["spaces"]["raw"]["action_type"] == "raw"
    assert summary["spaces"]["static-2"]["action_type"] == "static" and summary["spaces"]["static-2"]["synergies"] == 2
    for s in summary["spaces"].values():
        assert 0.0 <= s["hold_rate_mean"] <= 1.0 and s["hold_rate_ci"] is None
        assert len(s["curves"]["timestep"]) == 4 and len(s["curves"]["per_seed"]) == 1
        assert s["timesteps"] >= 1024
    md = (out / "summary.md").read_text()
    rows = [line for line in md.splitlines() if line.startswith("| ") and not line.startswith("| space") and not line.startswith("| ---")]
    assert [row.split("|")[1].strip() for row in rows] == SPACES
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert cells[1] == "1" and cells[2] == "1,024" and cells[3].endswith("% (1 seed)")
    assert "| space | seeds | timesteps | final eval hold rate | final eval return |" in md
    assert "![learning curves](rl/curves.png)" in md
    csv_lines = (out / "curves.csv").read_text().splitlines()
    assert csv_lines[0] == "space,seed,timestep,return,hold_rate,episodes" and len(csv_lines) == 1 + 2 * 4


def test_rerun_reuses_finished_runs(ablation):
    out, cmd, _ = ablation
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-3000:]
    assert r.stderr.count("already done") == 2 and "[train]" not in r.stderr


def test_bad_space_and_help():
    with pytest.raises(SystemExit):
        ablate.build_parser().parse_args(["--timesteps", "10", "--seeds", "1", "--out", "x", "--spaces", "raw,static-x"])
    h = subprocess.run([PY, "-m", "synergrasp.experiments.ablate", "--help"], capture_output=True, text=True, timeout=60)
    assert h.returncode == 0 and "--spaces" in h.stdout and "--grasp-type" in h.stdout and "--action-mode" in h.stdout


def test_band_and_ci():
    import numpy as np

    mean, ci = ablate.mean_ci([0.2, 0.4, 0.6])
    assert mean == pytest.approx(0.4) and ci == pytest.approx(1.96 * 0.2 / 3 ** 0.5)
    m, lo, hi = ablate.band(np.array([[1.0, 2.0], [3.0, 4.0]]))
    assert m.tolist() == [2.0, 3.0] and lo.tolist() == [1.0, 2.0] and hi.tolist() == [3.0, 4.0]
