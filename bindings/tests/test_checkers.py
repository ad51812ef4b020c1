"""Gymnasium's and stable-baselines3's environment checkers pass for every action type.

The only warnings left are Gymnasium's two about the observation space's infinite bounds
("A Box observation space minimum value is -infinity", "... maximum value is infinity"): the
observation holds joint and object velocities and contact forces, which have no finite bound,
and is declared Box(-inf, inf) as Gymnasium's own MuJoCo environments (Ant-v5, Humanoid-v5)
declare theirs; they get the same two warnings. Any other warning fails the test.
"""
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import synergrasp

EXPLAINED = (
    "A Box observation space minimum value is -infinity",
    "A Box observation space maximum value is infinity",
)

DIMS = {"dynamic": 8, "static": 8, "raw": 18}


def unexplained(record):
    return [str(w.message) for w in record if not any(e in str(w.message) for e in EXPLAINED)]


@pytest.mark.parametrize("action_type", ["dynamic", "static", "raw"])
def test_gymnasium_check_env(action_type):
    env = gymnasium.make("synergrasp/Grasp-v1", action_type=action_type)
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        gym_check_env(env.unwrapped)
    assert unexplained(record) == []
    # the two explained ones are really the ones raised (so the filter above is not vacuous)
    assert len(record) == 2
    assert env.action_space == gymnasium.spaces.Box(-1, 1, (DIMS[action_type],), np.float32)
    assert env.observation_space.shape == (116 + DIMS[action_type],)
    assert env.observation_space.dtype == np.float32


@pytest.mark.parametrize("action_type", ["dynamic", "static", "raw"])
def test_sb3_check_env(action_type):
    env = gymnasium.make("synergrasp/Grasp-v1", action_type=action_type)
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        sb3_check_env(env, warn=True)
    assert unexplained(record) == []


def test_gymnasium_check_env_with_rendering():
    env = gymnasium.make("synergrasp/Grasp-v1", action_type="static", render_mode="rgb_array", width=96, height=64)
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        gym_check_env(env.unwrapped)
    assert unexplained(record) == []
    env.close()


def test_make_registers_the_class_and_its_attributes():
    env = gymnasium.make("synergrasp/Grasp-v1", action_type="static", synergies=5, frame_skip=10)
    u = env.unwrapped
    assert isinstance(u, synergrasp.GraspEnv)
    assert env.spec.id == "synergrasp/Grasp-v1"
    assert env.spec.max_episode_steps is None  # the environment truncates itself
    assert u.frame_skip == 10
    assert u.dt == pytest.approx(0.02)
    assert u.metadata["render_fps"] == 50
    assert u.action_space.shape == (5,)
    assert u.config["synergies"] == 5 and u.config["frame_skip"] == 10
    assert u.max_episode_steps == 46
    slices = u.observation_structure
    assert list(slices) == ["hand_qpos", "hand_qvel", "measured_forces", "target_forces", "object_pos", "object_quat",
                            "object_linvel", "object_angvel", "phase", "grasp_type", "previous_action"]
    assert slices["previous_action"] == slice(116, 121)
    assert slices["previous_action"].stop == u.observation_space.shape[0]


def test_episode_types_and_truncation_at_46_steps():
    env = gymnasium.make("synergrasp/Grasp-v1", action_type="static", object="can", grasp_type="prismatic_3_finger")
    obs, info = env.reset(seed=0)
    assert obs.dtype == np.float32 and obs.shape == env.observation_space.shape
    assert info["step"] == 0 and info["object"] == "can"
    steps = 0
    while True:
        obs, reward, terminated, truncated, info = env.step(np.zeros(8, np.float32))
        steps += 1
        assert type(reward) is float
        assert type(terminated) is bool and type(truncated) is bool
        assert obs.dtype == np.float32 and np.all(np.isfinite(obs))
        assert info["measured_forces"].dtype == np.float64 and info["measured_forces"].shape == (18,)
        assert info["object_scales"].shape == (3,)
        # the reward terms sum to the reward, in their documented order
        assert reward == info["reward_quality"] + info["reward_epsilon"] + info["reward_hold"] + info["reward_effort"] + info["reward_drop"]
        assert obs[env.unwrapped.observation_structure["phase"]][0] == np.float32(steps / 46)
        if terminated or truncated:
            break
    if not terminated:
        assert steps == 46 and truncated


def test_make_vec_via_gymnasium_is_the_native_vector_env():
    venv = gymnasium.make_vec("synergrasp/Grasp-v1", num_envs=3, action_type="static")
    assert isinstance(venv, synergrasp.GraspVectorEnv)
    assert venv.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.SAME_STEP
    obs, infos = venv.reset(seed=1)
    assert obs.shape == (3, 124) and obs.dtype == np.float32
    assert infos["_epsilon"].all() and infos["object"].shape == (3,)
    venv.close()
