"""python -m synergrasp.experiments.rllib: PPO on Ray RLlib's env runners, on a local Ray instance.

One short run through the command line (2 env runners, 2 iterations of 184 steps, 92 per runner:
at least two episodes each, an episode being at most 46 steps) is shared by the tests: its files,
that episodes came from both runners with finite returns, that its export runs in `synergrasp
rollout --policy mlp:FILE` with the Python reading's actions and outcome distribution, and that the local Ray
instance is gone when the command has ended. A second run with the same seed collects the same
episodes and learns the same policy.
"""
import csv
import json
import math
import os
import subprocess
import sys
import time

import numpy as np
import pytest

pytest.importorskip("ray.rllib", reason="ray[rllib] is in scripts/requirements.txt; run scripts/setup")

from synergrasp._mlp_format import MlpActor  # noqa: E402
from paired_outcomes import assert_same_outcome_distribution  # noqa: E402

PY = sys.executable
EVAL_EPISODES = 6
EVAL_SEED = 700
TIMEOUT = 600
#: The processes of a Ray instance (its raylet, its global control store, its workers).
RAY_PROCESSES = ("raylet", "gcs_server", "ray::")


ARGS = ["--iterations", 2, "--env-runners", 2, "--train-batch", 184, "--minibatch-size", 92, "--num-epochs", 2,
        "--action-type", "static", "--synergies", 4, "--grasp-type", "tripod", "--seed", 5,
        "--eval-episodes", EVAL_EPISODES, "--eval-seed", EVAL_SEED, "--eval-batch", 3]


def run(cmd, **kw):
    return subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=TIMEOUT, **kw)


def ray_pids():
    """Pids of the Ray processes on this machine (read from /proc, so no Ray import is needed)."""
    pids = set()
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/cmdline", "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if any(name in cmd.split(" ")[0] or cmd.startswith(name) for name in RAY_PROCESSES):
            pids.add(int(entry))
    return pids


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """Two PPO iterations on 2 env runners (static synergies, k = 4, tripod), then the Ray processes left."""
    out = tmp_path_factory.mktemp("rllib")
    before = ray_pids()
    r = run([PY, "-m", "synergrasp.experiments.rllib", *ARGS, "--out", out])
    assert r.returncode == 0, r.stderr[-6000:]
    # ray.shutdown() stops the local instance; its processes may take a moment to exit
    deadline = time.monotonic() + 20
    while (left := ray_pids() - before) and time.monotonic() < deadline:
        time.sleep(0.5)
    return out, r.stderr, left


def test_episodes_come_from_both_runners_with_finite_returns(trained):
    out, stderr, _ = trained
    lines = [json.loads(line) for line in (out / "progress.jsonl").read_text().splitlines()]
    assert [p["iteration"] for p in lines] == [1, 2]
    for p in lines:
        # 184 steps split over 2 runners: 92 each, so each finishes an episode (46 steps at most)
        assert p["env_steps"] == 184
        assert set(p["episodes_per_runner"]) == {"1", "2"} and min(p["episodes_per_runner"].values()) >= 1, p
        assert all(math.isfinite(p[k]) for k in ("return_mean", "return_min", "return_max"))
    with open(out / "episodes.csv") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["iteration", "runner", "return", "length", "is_success"]
    assert {(r["iteration"], r["runner"]) for r in rows} == {(i, w) for i in ("1", "2") for w in ("1", "2")}
    assert all(math.isfinite(float(r["return"])) and 1 <= int(r["length"]) <= 46 and r["is_success"] in ("0", "1") for r in rows)
    assert "iteration 2/2" in stderr and "steps/s" in stderr  # the progress lines


def test_writes_config_checkpoint_run_and_evaluation(trained):
    out, _, _ = trained
    config = json.loads((out / "env_config.json").read_text())
    assert config["action_type"] == "static" and config["synergies"] == 4 and config["grasp_type"] == "tripod"
    assert (out / "checkpoints" / "iter_0002").is_dir() and any((out / "checkpoints" / "iter_0002").iterdir())
    info = json.loads((out / "run.json").read_text())
    assert info["env_steps"] == 2 * 184 and info["env_steps_per_s"] > 0
    assert info["versions"]["gymnasium"] == "1.2.2"
    ev = json.loads((out / "eval.json").read_text())
    assert ev["seeds"] == list(range(EVAL_SEED, EVAL_SEED + EVAL_EPISODES)) and math.isfinite(ev["mean_return"])


def test_export_runs_in_the_rust_rollout_with_the_python_outcome(trained, synergrasp_bin, tmp_path):
    out, _, _ = trained
    actor = MlpActor.load(out / "policy.safetensors")
    # static, k = 4: 116 + 4 observations, 4 actions; the --net-arch default 64,64, tanh
    assert actor.obs_dim == 120 and actor.action_dim == 4 and [w.shape[0] for w, _ in actor.layers] == [64, 64]
    assert actor.activation == "tanh"
    r = run([synergrasp_bin, "rollout", "--policy", f"mlp:{out / 'policy.safetensors'}", "--config", out / "env_config.json",
             "--episodes", EVAL_EPISODES, "--seed", EVAL_SEED, "--json", "--save-trajectory", tmp_path / "traj.json"])
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    episodes = json.loads((tmp_path / "traj.json").read_text())
    ev = json.loads((out / "eval.json").read_text())
    assert [e["seed"] for e in episodes] == ev["seeds"]
    # the same file, read by Rust and by Python: the actions agree to 1e-5 on Rust's trajectory
    for e in episodes:
        # the action of step k was chosen from the observation before it
        obs = np.array([e["reset_observation"]] + [s["observation"] for s in e["steps"][:-1]], np.float32)
        rust = np.array([s["action"] for s in e["steps"]], np.float32)
        assert np.abs(actor.predict(obs) - rust).max() <= 1e-5
    rust_ok = [e["steps"][-1]["is_success"] for e in episodes]
    assert report["success_rate"] == np.mean(rust_ok)
    # the Python evaluation's numpy products round otherwise than the Rust Mlp's
    rust = [sum(s["reward"] for s in e["steps"]) for e in episodes]
    assert_same_outcome_distribution(rust_ok, rust, ev["successes"], ev["returns"])


def test_the_local_ray_instance_is_gone_after_the_command(trained):
    _, _, left = trained
    assert not left, f"Ray processes left running: {sorted(left)}"


def test_the_same_seed_collects_the_same_episodes_and_policy(trained, tmp_path):
    out, _, _ = trained
    r = run([PY, "-m", "synergrasp.experiments.rllib", *ARGS, "--eval-episodes", 0, "--out", tmp_path])
    assert r.returncode == 0, r.stderr[-6000:]
    assert (tmp_path / "episodes.csv").read_text() == (out / "episodes.csv").read_text()
    assert (tmp_path / "policy.safetensors").read_bytes() == (out / "policy.safetensors").read_bytes()


def test_bad_env_config_is_refused_before_ray_starts(tmp_path):
    r = run([PY, "-m", "synergrasp.experiments.rllib", "--iterations", 1, "--env-config", '{"no_such_field": 1}', "--out", tmp_path / "x"])
    assert r.returncode == 2 and "no_such_field" in r.stderr and "Traceback" not in r.stderr


def test_a_non_empty_out_folder_needs_force(tmp_path):
    (tmp_path / "keep.txt").write_text("x")
    r = run([PY, "-m", "synergrasp.experiments.rllib", "--out", tmp_path])
    assert r.returncode == 2 and "--force" in r.stderr
    assert (tmp_path / "keep.txt").read_text() == "x"


def test_help_documents_every_option():
    r = run([PY, "-m", "synergrasp.experiments.rllib", "--help"])
    assert r.returncode == 0
    for option in ("--iterations", "--env-runners", "--envs-per-runner", "--address", "--seed", "--env-config", "--restore", "--checkpoint-every", "--net-arch"):
        assert option in r.stdout
