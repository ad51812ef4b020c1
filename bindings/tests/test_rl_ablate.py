"""python -m synergrasp.experiments.ablate: a tiny ablation (two spaces, two action modes, one seed,
512 timesteps), with the human prior and the Rust cross-check.

Checks the files it writes (the figure, summary.json, summary.md, curves.csv, each run's folder,
the priors), the table's rows, the figure link relative to OUT's parent (as `synergrasp reproduce`
includes results/rl/summary.md in results/REPORT.md), that a second call reuses the finished runs,
that a bad space or mode is refused, and what the findings claim for given figures.
"""
import json
import subprocess
import sys

import pytest

from synergrasp.experiments import ablate

PY = sys.executable
SPACES = ["raw", "static-2"]
MODES = ["absolute", "residual"]


@pytest.fixture(scope="module")
def ablation(tmp_path_factory, synergrasp_bin):
    out = tmp_path_factory.mktemp("ablate") / "rl"
    cmd = [PY, "-m", "synergrasp.experiments.ablate", "--timesteps", "512", "--seeds", "1", "--spaces", ",".join(SPACES),
           "--action-modes", ",".join(MODES), "--prior", "--rust-bin", str(synergrasp_bin),
           "--num-envs", "2", "--n-steps", "128", "--n-epochs", "2", "--eval-episodes", "4", "--bins", "4", "--no-progress",
           "--out", str(out)]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-3000:]
    return out, cmd, r


def test_files_and_table(ablation):
    out, _, r = ablation
    assert "[ablate] run 1/4: absolute raw, seed 0" in r.stderr and "[ablate] run 4/4: residual static-2, seed 0" in r.stderr
    png = (out / "curves.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000
    for mode in MODES:
        for space in SPACES:
            run = out / "runs" / mode / space / "seed0"
            for name in ("episodes.csv", "eval.json", "run.json", "model.zip", "policy.safetensors", "rust.json"):
                assert (run / name).is_file(), run / name
            assert json.loads((run / "run.json").read_text())["args"]["action_mode"] == mode
    summary = json.loads((out / "summary.json").read_text())
    assert list(summary["cells"]) == [f"{m}/{s}" for m in MODES for s in SPACES] and summary["seeds"] == 1 and summary["timesteps"] == 512
    assert summary["cells"]["absolute/raw"]["action_type"] == "raw"
    assert summary["cells"]["residual/static-2"]["action_type"] == "static" and summary["cells"]["residual/static-2"]["synergies"] == 2
    for c in summary["cells"].values():
        assert 0.0 <= c["hold_rate_mean"] <= 1.0 and c["hold_rate_ci"] is None and c["timesteps_per_s_mean"] > 0
        assert len(c["curves"]["timestep"]) == 4 and len(c["curves"]["per_seed"]) == 1 and c["timesteps"] >= 512
        # the Rust rollout of the export on the same 4 episodes
        (rust,) = c["rust"]
        assert 0.0 <= rust["success_rate"] <= 1.0 and rust["rust_only"] + rust["python_only"] <= 4 and isinstance(rust["agree"], bool)
    # the prior: the zero action in residual mode, on the same evaluation episodes
    assert list(summary["prior"]) == SPACES
    for space, p in summary["prior"].items():
        saved = json.loads((out / "prior" / f"{space}.json").read_text())
        assert saved["seeds"] == list(range(1_000_000, 1_000_004)) and saved["env_kwargs"]["action_mode"] == "residual"
        assert p["success_rate"] == saved["success_rate"] and p["hold_rate_interval"][0] <= p["success_rate"] <= p["hold_rate_interval"][1]
    md = (out / "summary.md").read_text()
    rows = [line for line in md.splitlines() if line.startswith("| ") and not line.startswith("| mode") and not line.startswith("| ---")]
    assert [tuple(c.strip() for c in row.split("|")[1:3]) for row in rows] == [(m, s) for m in MODES for s in SPACES] + [("human prior", s) for s in SPACES]
    for row in rows[:4]:
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert cells[2] == "1" and cells[3] == "512" and cells[4].endswith("% (1 seed)") and "agree" in cells[8]
    assert "| mode | space | seeds | timesteps | final eval hold rate | final eval return | learning speed |" in md
    assert "![learning curves](rl/curves.png)" in md
    assert "fewer than 3 seeds: no claim" in md  # one seed: the findings claim nothing beyond the spread
    csv_lines = (out / "curves.csv").read_text().splitlines()
    assert csv_lines[0] == "mode,space,seed,timestep,return,hold_rate,episodes" and len(csv_lines) == 1 + 4 * 4


def test_rerun_reuses_finished_runs(ablation):
    out, cmd, _ = ablation
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-3000:]
    assert r.stderr.count("already done") == 4 and "[train]" not in r.stderr


def test_bad_space_mode_and_help():
    for bad in (["--spaces", "raw,static-x"], ["--action-modes", "absolute,relative"], ["--action-modes", "residual,residual"]):
        with pytest.raises(SystemExit):
            ablate.build_parser().parse_args(["--timesteps", "10", "--seeds", "1", "--out", "x", *bad])
    h = subprocess.run([PY, "-m", "synergrasp.experiments.ablate", "--help"], capture_output=True, text=True, timeout=60)
    assert h.returncode == 0 and all(o in h.stdout for o in ("--spaces", "--grasp-type", "--action-modes", "--prior", "--rust-bin", "--env-config"))


def _cell(space, mode, holds, speeds, episodes=50):
    hm, hc = ablate.mean_ci(holds)
    sm, sc = ablate.mean_ci(speeds)
    return {"space": space, "action_mode": mode, "seeds": list(range(len(holds))), "eval_episodes": episodes,
            "hold_rate_mean": hm, "hold_rate_ci": hc, "learning_speed_mean": sm, "learning_speed_ci": sc}


def test_findings_claim_only_what_the_spread_carries():
    cells = {
        "absolute/raw": _cell("raw", "absolute", [0.50, 0.52, 0.48], [0.30, 0.31, 0.29]),
        "absolute/dynamic": _cell("dynamic", "absolute", [0.80, 0.82, 0.78], [0.60, 0.61, 0.59]),
        "residual/raw": _cell("raw", "residual", [0.90, 0.90, 0.90], [0.88, 0.70, 0.95]),
        "residual/dynamic": _cell("dynamic", "residual", [0.86, 0.86, 0.86], [0.80, 0.85, 0.90]),
    }
    text = "\n".join(ablate.findings(cells, {"raw": {"success_rate": 0.90}, "dynamic": {"success_rate": 0.70}}))
    assert "In absolute mode, dynamic ends highest (80.0 % final hold rate); above raw by more than the seeds' spread." in text
    assert "In absolute mode, dynamic ends above the raw forces beyond the seeds' spread: there a synergy space helps." in text
    # identical seeds (sd 0) still carry the evaluation's binomial spread: 90 % vs 86 % of 150 episodes is within it
    assert "In residual mode, raw ends highest (90.0 % final hold rate); but not beyond the spread against dynamic." in text
    assert "In residual mode, no synergy space ends above the raw forces beyond the seeds' spread: at this budget a synergy space does not help." in text
    assert "residual raw space ends at 90.0 % against its human prior's 90.0 %: no improvement beyond the seeds' spread." in text
    assert "residual dynamic space ends at 86.0 % against its human prior's 70.0 %: above it beyond the seeds' spread." in text
    two = {k: {**c, "seeds": c["seeds"][:2]} for k, c in cells.items()}
    assert all("no claim" in f for f in ablate.findings(two, {}))


def test_band_and_ci():
    import numpy as np

    mean, ci = ablate.mean_ci([0.2, 0.4, 0.6])
    assert mean == pytest.approx(0.4) and ci == pytest.approx(1.96 * 0.2 / 3 ** 0.5)
    m, lo, hi = ablate.band(np.array([[1.0, 2.0], [3.0, 4.0]]))
    assert m.tolist() == [2.0, 3.0] and lo.tolist() == [1.0, 2.0] and hi.tolist() == [3.0, 4.0]
    lo, hi = ablate.wilson(45, 50)
    assert lo == pytest.approx(0.7864, abs=1e-3) and hi == pytest.approx(0.9565, abs=1e-3)
