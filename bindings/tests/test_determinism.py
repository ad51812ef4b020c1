"""Same seed, same trajectory: Python against Rust, and the batches against single environments.

Bitwise throughout: observations as float32 arrays compared with ``np.array_equal``, rewards and
epsilons as float64 with ``==`` (the JSON of the Rust rollout prints shortest round-trip decimals,
so parsing them gives back exactly the Rust values).
"""
import json

import numpy as np
import pytest

import synergrasp
from synergrasp.sb3 import SynergraspVecEnv


def f32(values):
    return np.asarray(values, dtype=np.float32)


@pytest.mark.parametrize("action_type", ["static", "dynamic"])
def test_python_replays_the_rust_rollout_bitwise(tmp_path, synergrasp_bin, action_type):
    import subprocess

    path = tmp_path / "trajectory.json"
    subprocess.run(
        [synergrasp_bin, "rollout", "--policy", "random", "--action-type", action_type, "--episodes", "2", "--seed", "3", "--save-trajectory", path, "--json"],
        check=True, capture_output=True,
    )
    episodes = json.loads(path.read_text())
    assert [e["seed"] for e in episodes] == [3, 4]
    env = synergrasp.GraspEnv(action_type=action_type)
    for ep in episodes:
        obs, info = env.reset(seed=ep["seed"])
        assert (info["object"], info["grasp_type"]) == (ep["object"], ep["grasp_type"])
        assert np.array_equal(obs, f32(ep["reset_observation"]))
        assert len(ep["steps"]) >= 1
        for k, s in enumerate(ep["steps"]):
            obs, reward, terminated, truncated, info = env.step(f32(s["action"]))
            where = f"seed {ep['seed']} step {k}"
            assert np.array_equal(obs, f32(s["observation"])), where
            assert reward == s["reward"], where
            assert (terminated, truncated) == (s["terminated"], s["truncated"]), where
            assert info["epsilon"] == s["epsilon"], where
            assert info["is_success"] == s["is_success"], where
        assert terminated or truncated


def run_single(seed, actions_per_step, action_type):
    """A single env reset with `seed`, then reset without a seed after each episode; returns
    per step (obs after the step or after the auto-reset, reward, terminated, truncated, final obs)."""
    env = synergrasp.GraspEnv(action_type=action_type)
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions_per_step:
        obs, reward, term, trunc, info = env.step(a)
        final = None
        if term or trunc:
            final = obs
            obs, _ = env.reset()
        out.append((obs, reward, term, trunc, final, info["epsilon"]))
    return out


def batch_actions(steps, n, dim, seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(-1, 1, size=(steps, n, dim)).astype(np.float32)


# 100 steps cover at least two episodes per environment (46 steps at most each)
STEPS = 100


def test_sb3_vec_env_i_equals_a_single_env_seeded_seed_plus_i_across_auto_resets():
    n, seed = 3, 11
    venv = SynergraspVecEnv(n, seed=seed, action_type="static")
    actions = batch_actions(STEPS, n, 8, 0)
    first = venv.reset()
    steps = []
    for t in range(STEPS):
        steps.append(venv.step(actions[t]))
    done_count = np.zeros(n, int)
    for i in range(n):
        single = run_single(seed + i, actions[:, i], "static")
        assert np.array_equal(first[i], single[0])
        for t in range(STEPS):
            obs, rewards, dones, infos = steps[t]
            s_obs, s_reward, s_term, s_trunc, s_final, s_eps = single[t + 1]
            assert np.array_equal(obs[i], s_obs), (i, t)
            assert rewards[i] == np.float32(s_reward), (i, t)
            assert dones[i] == (s_term or s_trunc), (i, t)
            assert infos[i]["epsilon"] == s_eps
            assert infos[i]["TimeLimit.truncated"] == (s_trunc and not s_term)
            if dones[i]:
                done_count[i] += 1
                assert np.array_equal(infos[i]["terminal_observation"], s_final), (i, t)
            else:
                assert "terminal_observation" not in infos[i]
    assert (done_count >= 2).all(), done_count


def test_gymnasium_vector_env_i_equals_a_single_env_seeded_seed_plus_i_across_auto_resets():
    n, seed = 2, 5
    venv = synergrasp.GraspVectorEnv(n, action_type="dynamic")
    actions = batch_actions(STEPS, n, 8, 1)
    first, _ = venv.reset(seed=seed)
    steps = [venv.step(actions[t]) for t in range(STEPS)]
    for i in range(n):
        single = run_single(seed + i, actions[:, i], "dynamic")
        assert np.array_equal(first[i], single[0])
        ends = 0
        for t in range(STEPS):
            obs, rewards, term, trunc, infos = steps[t]
            s_obs, s_reward, s_term, s_trunc, s_final, s_eps = single[t + 1]
            assert np.array_equal(obs[i], s_obs), (i, t)
            assert rewards[i] == s_reward and rewards.dtype == np.float64
            assert (term[i], trunc[i]) == (s_term, s_trunc)
            if s_final is not None:
                ends += 1
                assert infos["_final_obs"][i] and np.array_equal(infos["final_obs"][i], s_final)
                assert infos["final_info"]["_epsilon"][i] and infos["final_info"]["epsilon"][i] == s_eps
                # the other entries are the new episode's reset info
                assert infos["step"][i] == 0
            else:
                assert "_final_obs" not in infos or not infos["_final_obs"][i]
                assert infos["epsilon"][i] == s_eps
        assert ends >= 2


def test_vector_env_seed_lists_seed_each_environment():
    venv = synergrasp.GraspVectorEnv(3, action_type="static")
    obs, infos = venv.reset(seed=[7, None, 2])
    env = synergrasp.GraspEnv(action_type="static")
    for i, s in ((0, 7), (2, 2)):
        single, info = env.reset(seed=s)
        assert np.array_equal(obs[i], single)
        assert infos["object_scales"][i].tolist() == info["object_scales"].tolist()
        assert (infos["object"][i], infos["grasp_type"][i]) == (info["object"], info["grasp_type"])
    obs2, _ = venv.reset(seed=[7, 8, 9])  # s, s+1, s+2: one seeded call in Rust
    assert np.array_equal(obs2[0], obs[0])
    assert np.array_equal(obs2[1], env.reset(seed=8)[0])


def test_same_seed_same_episode_twice_and_other_seed_differs():
    env = synergrasp.GraspEnv(action_type="raw")
    actions = np.random.default_rng(2).uniform(-1, 1, (46, 18)).astype(np.float32)

    def episode(seed):
        obs, _ = env.reset(seed=seed)
        trace = [obs]
        for a in actions:
            obs, r, term, trunc, info = env.step(a)
            trace.append(np.concatenate([obs, [r, info["epsilon"]]]))
            if term or trunc:
                break
        return trace

    a, b, c = episode(9), episode(9), episode(10)
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not np.array_equal(a[0], c[0])
