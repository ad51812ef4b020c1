"""The reward versions through Python: ``synergrasp/Grasp-v1`` is reward v1 (the default), and
``synergrasp/Grasp-v0`` the first release's reward on the same environment; the keyword
``reward`` is checked, and so are the weights of the version not chosen."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

import synergrasp
from synergrasp import InvalidValueError

# a pair that holds under the raw space's zero action (half of F_max on every loaded channel)
BOTTLE = dict(action_type="raw", object="bottle", grasp_type="large_diameter")
TERMS = ("reward_quality", "reward_epsilon", "reward_hold", "reward_effort", "reward_drop")


def _episode(env: gymnasium.Env, seed: int) -> tuple[list[float], list[dict], list[np.ndarray]]:
    obs, _ = env.reset(seed=seed)
    rewards, infos, observations = [], [], [obs]
    while True:
        obs, reward, terminated, truncated, info = env.step(np.zeros(env.action_space.shape, np.float32))
        rewards.append(reward)
        infos.append(info)
        observations.append(obs)
        if terminated or truncated:
            return rewards, infos, observations


def test_the_ids_and_their_reward_versions():
    assert synergrasp.ENV_ID == "synergrasp/Grasp-v1" and synergrasp.ENV_ID_V0 == "synergrasp/Grasp-v0"
    assert synergrasp.DEFAULTS["reward"] == "v1"
    assert gymnasium.make("synergrasp/Grasp-v1").unwrapped.config["reward"] == "v1"
    assert gymnasium.make("synergrasp/Grasp-v0").unwrapped.config["reward"] == "v0"
    venv = gymnasium.make_vec("synergrasp/Grasp-v0", num_envs=2, action_type="static")
    import json

    assert json.loads(venv._native.config_json)["reward"] == "v0"
    venv.close()


def test_v0_and_v1_differ_only_in_the_reward_and_their_terms_sum():
    v1 = gymnasium.make("synergrasp/Grasp-v1", **BOTTLE)
    v0 = gymnasium.make("synergrasp/Grasp-v0", **BOTTLE)
    r1, i1, o1 = _episode(v1, 0)
    r0, i0, o0 = _episode(v0, 0)
    assert len(o1) == len(o0) and all(np.array_equal(a, b) for a, b in zip(o1, o0))
    for rewards, infos, other in ((r1, i1, "reward_epsilon"), (r0, i0, "reward_quality")):
        for reward, info in zip(rewards, infos):
            total = 0.0
            for t in TERMS:
                total += info[t]
            assert reward == total
            assert info[other] == 0.0
    # v1: the scale-free quality term and one success bonus; v0: the hold paid every lifting step
    assert sum(i["reward_quality"] for i in i1) > 0.0 and i1[-1]["is_success"]
    assert [i["reward_hold"] for i in i1].count(0.0) == len(i1) - 1 and i1[-1]["reward_hold"] == 5.0
    assert sum(1 for i in i0 if i["reward_hold"] > 0.0) > 10
    assert all(0.0 <= i["quality"] <= i["epsilon_unit"] * (1 + 1e-9) for i in i1)


def test_unknown_reward_and_the_other_version_s_weights_are_errors():
    with pytest.raises(InvalidValueError, match=r"reward.*v0.*v1"):
        synergrasp.GraspEnv(reward="v2")
    with pytest.raises(InvalidValueError, match=r"epsilon_weight.*reward v0"):
        synergrasp.GraspEnv(epsilon_weight=5.0)
    with pytest.raises(InvalidValueError, match=r"quality_weight.*reward v1"):
        gymnasium.make("synergrasp/Grasp-v0", quality_weight=1.0)
    # a version's own weights are accepted
    assert synergrasp.GraspEnv(reward="v0", epsilon_weight=5.0).config["epsilon_weight"] == 5.0
    assert synergrasp.GraspEnv(success_weight=2.0).config["success_weight"] == 2.0


def test_the_training_command_line_passes_the_reward():
    from synergrasp.train import build_parser, env_kwargs

    args = build_parser().parse_args(["--out", "x", "--reward", "v0"])
    assert env_kwargs(args)["reward"] == "v0"
    assert "reward" not in env_kwargs(build_parser().parse_args(["--out", "x"]))


def test_epsilon_relative_does_not_grow_with_squeeze():
    from synergrasp import quality

    rng = np.random.default_rng(0)
    d = rng.normal(size=(8, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    positions, normals, forces = 0.04 * d, -d, rng.uniform(0.5, 5.0, 8)
    kw = dict(friction=0.5, torque_scale=25.0)
    q = quality.epsilon_relative(positions, normals, forces, np.zeros(3), **kw)
    assert q > 0.0
    for factor in (0.1, 3.0, 100.0):
        # relative 1e-9: the exact search agrees with itself to some 1e-11 on scaled points
        assert abs(quality.epsilon_relative(positions, normals, factor * forces, np.zeros(3), **kw) - q) <= 1e-9 * q
        assert abs(quality.epsilon(positions, normals, factor * forces, np.zeros(3), **kw) - factor * q * forces.max()) <= 1e-9 * factor * q * forces.max()
    assert q <= quality.epsilon_unit(positions, normals, forces, np.zeros(3), **kw) * (1 + 1e-9)
    assert quality.epsilon_relative(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0), np.zeros(3)) == 0.0
