"""python -m synergrasp.train and python -m synergrasp.export, against the Rust `Mlp` policy.

One PPO run of 20k steps through the command line (all analysed grasp types) is shared by the
tests: its files, its export run by `synergrasp rollout --policy mlp:FILE` (the same actions as SB3's
`predict(deterministic=True)` on the trajectory's observations, and the same successes as the
Python evaluation over the same seeds), and corrupt or mismatched files that the Rust side must
refuse with a clear error.
"""
import csv
import json
import subprocess
import sys

import numpy as np
import pytest
import torch
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.vec_env import VecNormalize

import synergrasp
from synergrasp import export as export_mod
from synergrasp import train as train_mod
from synergrasp._mlp_format import FORMAT, MlpActor, read_safetensors, write_safetensors
from paired_outcomes import assert_same_outcome_distribution

PY = sys.executable
EVAL_EPISODES = 12
EVAL_SEED = 500
TIMEOUT = 900


def run(cmd, **kw):
    return subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=TIMEOUT, **kw)


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    """PPO, 20k steps on 4 environments (small rollouts: n_steps 128, 2 epochs), then exported."""
    out = tmp_path_factory.mktemp("train")
    r = run([PY, "-m", "synergrasp.train", "--algo", "PPO", "--action-type", "dynamic", "--timesteps", "20000",
             "--seed", "3", "--num-envs", "4", "--n-steps", "128", "--batch-size", "256", "--n-epochs", "2",
             "--eval-episodes", EVAL_EPISODES, "--eval-seed", EVAL_SEED, "--eval-batch", 6, "--out", out])
    assert r.returncode == 0, r.stderr
    return out, r.stderr


@pytest.fixture(scope="module")
def rust_rollout(trained, synergrasp_bin, tmp_path_factory):
    """`synergrasp rollout --policy mlp:` of the export over the evaluation's seeds, with its trajectory."""
    out, _ = trained
    tmp = tmp_path_factory.mktemp("rollout")
    policy = tmp / "policy.safetensors"
    r = run([PY, "-m", "synergrasp.export", out / "model.zip", policy, "--json"])
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    r = run([synergrasp_bin, "rollout", "--policy", f"mlp:{policy}", "--config", out / "env_config.json",
             "--episodes", EVAL_EPISODES, "--seed", EVAL_SEED, "--json", "--save-trajectory", tmp / "traj.json"])
    assert r.returncode == 0, r.stderr
    return policy, summary, json.loads(r.stdout), json.loads((tmp / "traj.json").read_text())


def test_train_writes_model_logs_episodes_and_evaluation(trained):
    out, stderr = trained
    for name in ("model.zip", "policy.safetensors", "env_config.json", "episodes.csv", "eval.json", "run.json", "logs/progress.csv"):
        assert (out / name).is_file(), name
    assert not (out / "vecnormalize.pkl").exists()
    assert "100%" in stderr and "timesteps/s" in stderr  # the progress bar and the speed
    run_info = json.loads((out / "run.json").read_text())
    assert run_info["timesteps"] >= 20000 and run_info["timesteps_per_s"] > 0
    assert run_info["args"]["threads"] == 1
    # one row per finished episode, in time order, the raw returns of the Monitor
    with open(out / "episodes.csv") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["timestep", "env", "return", "length", "is_success"]
    assert len(rows) >= 20000 // 46
    steps = [int(r["timestep"]) for r in rows]
    assert steps == sorted(steps) and steps[-1] <= run_info["timesteps"]
    assert all(1 <= int(r["length"]) <= 46 and r["is_success"] in ("0", "1") for r in rows)
    assert {int(r["env"]) for r in rows} == {0, 1, 2, 3}
    # SB3's CSV log and TensorBoard's event file
    with open(out / "logs" / "progress.csv") as f:
        progress = list(csv.DictReader(f))
    assert "rollout/ep_rew_mean" in progress[0] and "rollout/success_rate" in progress[0]
    events = list((out / "logs").glob("events.out.tfevents.*"))
    assert len(events) == 1
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(out / "logs"))
    acc.Reload()
    assert "rollout/ep_rew_mean" in acc.Tags()["scalars"] and "train/loss" in acc.Tags()["scalars"]
    ev = json.loads((out / "eval.json").read_text())
    assert ev["episodes"] == EVAL_EPISODES and ev["seeds"] == list(range(EVAL_SEED, EVAL_SEED + EVAL_EPISODES))
    assert 0.0 <= ev["success_rate"] <= 1.0 and ev["success_rate"] == np.mean(ev["successes"])
    assert np.isclose(ev["mean_return"], np.mean(ev["returns"]))
    assert ev["rollout_command"].startswith("synergrasp rollout --policy mlp:")
    config = json.loads((out / "env_config.json").read_text())
    assert config["action_type"] == "dynamic" and config["grasp_type"] is None


def test_export_gives_the_actions_of_sb3_predict_on_the_rust_trajectory(trained, rust_rollout):
    out, _ = trained
    policy, summary, _, episodes = rust_rollout
    assert summary["obs_dim"] == 124 and summary["action_dim"] == 8 and summary["hidden"] == [64, 64]
    assert summary["activation"] == "tanh" and not summary["obs_rms"] and summary["max_abs_diff"] <= 1e-5
    torch.set_num_threads(1)
    model = PPO.load(out / "model.zip", device="cpu")
    actor = MlpActor.load(policy)
    assert len(episodes) == EVAL_EPISODES and len({e["grasp_type"] for e in episodes}) > 1
    worst = 0.0
    for e in episodes:
        # the action of step k was chosen from the observation before it
        obs = np.array([e["reset_observation"]] + [s["observation"] for s in e["steps"][:-1]], np.float32)
        rust = np.array([s["action"] for s in e["steps"]], np.float32)
        sb3, _ = model.predict(obs, deterministic=True)
        worst = max(worst, float(np.abs(sb3 - rust).max()))
        assert np.abs(actor.predict(obs) - rust).max() <= 1e-5
    assert worst <= 1e-5, worst



def test_rust_rollout_replays_bitwise_in_python_and_agrees_in_outcome(trained, rust_rollout):
    out, _ = trained
    _, _, report, episodes = rust_rollout
    ev = json.loads((out / "eval.json").read_text())
    assert [e["seed"] for e in episodes] == ev["seeds"]
    # Rust against Rust, bitwise: the Rust rollout's actions, replayed in the Python VecEnv from
    # the same seeds, give its observations, rewards (float32 there), ends and successes.
    config = json.loads((out / "env_config.json").read_text())
    venv = synergrasp.make_vec(len(episodes), seed=ev["seeds"][0], **config)
    obs = venv.reset()
    assert all(np.array_equal(np.float32(e["reset_observation"]), obs[i]) for i, e in enumerate(episodes))
    ended = np.zeros(len(episodes), dtype=bool)
    for k in range(max(len(e["steps"]) for e in episodes)):
        actions = np.array([e["steps"][min(k, len(e["steps"]) - 1)]["action"] for e in episodes], np.float32)
        obs, rewards, dones, infos = venv.step(actions)
        for i, e in enumerate(episodes):
            if not ended[i]:
                s = e["steps"][k]
                assert rewards[i] == np.float32(s["reward"]), (e["seed"], k, rewards[i], s["reward"])
                assert dones[i] == (s["terminated"] or s["truncated"]) and infos[i]["is_success"] == s["is_success"], (e["seed"], k)
                seen = infos[i]["terminal_observation"] if dones[i] else obs[i]
                assert np.array_equal(seen, np.float32(s["observation"])), (e["seed"], k)
        ended |= dones
    venv.close()
    rust_ok = [e["steps"][-1]["is_success"] for e in episodes]
    assert report["success_rate"] == np.mean(rust_ok)
    # the Python evaluation ran the same policy through torch, whose products round otherwise
    rust = [sum(s["reward"] for s in e["steps"]) for e in episodes]
    assert_same_outcome_distribution(rust_ok, rust, ev["successes"], ev["returns"])


def test_normalised_policy_exports_its_observation_statistics(synergrasp_bin, tmp_path):
    torch.set_num_threads(1)
    kwargs = dict(action_type="static", grasp_type="tripod")
    venv = VecNormalize(synergrasp.make_vec(2, seed=9, **kwargs), norm_reward=False, clip_obs=5.0)
    model = PPO("MlpPolicy", venv, n_steps=64, batch_size=64, seed=9, device="cpu",
                policy_kwargs=dict(net_arch=[32, 16], activation_fn=torch.nn.ReLU))
    venv.reset()
    rng = np.random.default_rng(0)
    for _ in range(150):  # observation statistics of some steps of random actions
        venv.step(rng.uniform(-1, 1, (2, 8)).astype(np.float32))
    model.save(tmp_path / "model.zip")
    venv.save(str(tmp_path / "vecnormalize.pkl"))
    out = tmp_path / "p.safetensors"
    # found beside the model without --vecnormalize
    r = run([PY, "-m", "synergrasp.export", tmp_path / "model.zip", out])
    assert r.returncode == 0, r.stderr
    assert "observation normalisation" in r.stdout
    tensors, meta = read_safetensors(out)
    assert meta["format"] == FORMAT and meta["activation"] == "relu" and float(meta["obs_clip"]) == 5.0
    assert np.allclose(tensors["obs_rms.mean"], venv.obs_rms.mean) and np.allclose(tensors["obs_rms.var"], venv.obs_rms.var)
    assert [k for k in tensors if k.startswith("mlp.")] == ["mlp.0.weight", "mlp.0.bias", "mlp.1.weight", "mlp.1.bias"]
    r = run([synergrasp_bin, "rollout", "--policy", f"mlp:{out}", "--action-type", "static", "--grasp-type", "tripod",
             "--episodes", 2, "--seed", 30, "--json", "--save-trajectory", tmp_path / "t.json"])
    assert r.returncode == 0, r.stderr
    venv.training = False
    for e in json.loads((tmp_path / "t.json").read_text()):
        obs = np.array([e["reset_observation"]] + [s["observation"] for s in e["steps"][:-1]], np.float32)
        sb3, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
        assert np.abs(sb3 - np.array([s["action"] for s in e["steps"]])).max() <= 1e-5
    # --no-vecnormalize: the raw network
    r = run([PY, "-m", "synergrasp.export", tmp_path / "model.zip", out, "--no-vecnormalize"])
    assert r.returncode == 2 and "--force" in r.stderr  # it exists: kept
    r = run([PY, "-m", "synergrasp.export", tmp_path / "model.zip", out, "--no-vecnormalize", "--force"])
    assert r.returncode == 0, r.stderr
    assert "obs_rms.mean" not in read_safetensors(out)[0]


def _rust_error(synergrasp_bin, policy, *extra):
    r = run([synergrasp_bin, "rollout", "--policy", f"mlp:{policy}", "--episodes", 1, *extra])
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert "panicked" not in r.stderr and r.stderr.startswith("synergrasp rollout: ")
    return r.stderr


def test_rust_refuses_corrupt_and_mismatched_exports(trained, rust_rollout, synergrasp_bin, tmp_path):
    policy, _, _, _ = rust_rollout
    good = policy.read_bytes()
    tensors, meta = read_safetensors(policy)

    def variant(name, t=None, m=None):
        path = tmp_path / name
        write_safetensors(path, tensors if t is None else t, meta if m is None else m)
        return path

    cases = []
    (tmp_path / "truncated.safetensors").write_bytes(good[: len(good) // 2])
    cases.append((tmp_path / "truncated.safetensors", "not a safetensors file"))
    (tmp_path / "garbage.safetensors").write_bytes(b"\x10\x00\x00\x00\x00\x00\x00\x00{not json at all")
    cases.append((tmp_path / "garbage.safetensors", "not a safetensors file"))
    cases.append((tmp_path / "missing.safetensors", "cannot read it"))
    cases.append((variant("format.safetensors", m={**meta, "format": "synergrasp-mlp-v0"}), "metadata `format`"))
    cases.append((variant("activation.safetensors", m={**meta, "activation": "gelu"}), "metadata `activation`"))
    cases.append((variant("no_head.safetensors", t={k: v for k, v in tensors.items() if not k.startswith("action.")}), "`action.weight` is missing"))
    cases.append((variant("layers.safetensors", t={**tensors, "mlp.1.weight": tensors["mlp.1.weight"][:, :32]}), "layer mlp.0 has 64 outputs"))
    cases.append((variant("bias.safetensors", t={**tensors, "action.bias": tensors["action.bias"][:5]}), "`action.bias` has 5 values"))
    rms = {**tensors, "obs_rms.mean": np.zeros(100, np.float32), "obs_rms.var": np.ones(100, np.float32)}
    cases.append((variant("rms.safetensors", t=rms, m={**meta, "obs_clip": "10.0", "obs_epsilon": "1e-8"}), "obs_rms has 100 / 100 values"))
    cases.append((variant("rms_meta.safetensors", t={**rms, "obs_rms.mean": np.zeros(124, np.float32), "obs_rms.var": np.ones(124, np.float32)}), "metadata `obs_clip`"))
    nan = bytearray(variant("nan.safetensors").read_bytes())
    nan[-4:] = np.array([np.nan], "<f4").tobytes()  # the last value of the last tensor
    (tmp_path / "nan.safetensors").write_bytes(bytes(nan))
    cases.append((tmp_path / "nan.safetensors", "non-finite values"))
    for path, message in cases:
        err = _rust_error(synergrasp_bin, path)
        assert message in err, (path.name, err)
        assert str(path) in err  # the error names the file
    # a valid file for another action space: the network's sizes against the environment's
    err = _rust_error(synergrasp_bin, policy, "--action-type", "raw")
    assert "124 -> 8" in err and "another action_type" in err


def test_export_refuses_what_the_format_cannot_express(tmp_path):
    venv = synergrasp.make_vec(1, seed=0, action_type="dynamic")
    SAC("MlpPolicy", venv, buffer_size=100, device="cpu").save(tmp_path / "sac.zip")
    r = run([PY, "-m", "synergrasp.export", tmp_path / "sac.zip", tmp_path / "x.safetensors"])
    assert r.returncode == 2 and "only actor-critic policies (PPO, A2C)" in r.stderr and "Traceback" not in r.stderr
    (tmp_path / "bad.zip").write_bytes(b"not a zip")
    with pytest.raises(export_mod.ExportError, match="not a stable-baselines3 model archive"):
        export_mod.export(tmp_path / "bad.zip", tmp_path / "x.safetensors")
    with pytest.raises(export_mod.ExportError, match="no such file"):
        export_mod.export(tmp_path / "none.zip", tmp_path / "x.safetensors")
    PPO("MlpPolicy", venv, n_steps=64, batch_size=64, device="cpu").save(tmp_path / "ppo.zip")
    with pytest.raises(export_mod.ExportError, match="not a pickled VecNormalize"):
        export_mod.export(tmp_path / "ppo.zip", tmp_path / "x.safetensors", vecnormalize=tmp_path / "bad.zip")
    assert not (tmp_path / "x.safetensors").exists()


@pytest.mark.parametrize("module", [train_mod, export_mod])
def test_help_explains_every_option(module, capsys):
    with pytest.raises(SystemExit) as e:
        module.main(["--help"])
    assert e.value.code == 0
    text = capsys.readouterr().out
    parser = module.build_parser() if module is train_mod else module._parser()
    for action in parser._actions:
        assert action.help, action.dest
        for flag in action.option_strings:
            assert flag in text
