"""Pickling (SB3, multiprocessing, copy.deepcopy): an environment pickles into a new one built
from the same configuration, as Gymnasium's MuJoCo environments do; the copy needs a reset and
then runs exactly the episodes the original runs."""
import copy
import pickle

import gymnasium as gym
import numpy as np
import pytest

import synergrasp
from synergrasp.errors import NeedsResetError
from synergrasp.vector import GraspVectorEnv

CONFIG = dict(action_type="static", synergies=4, object="tennis_ball", grasp_type="tripod")


def episode(env, seed, steps=12):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = [obs]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
        out += [obs, np.float64(reward), info["epsilon"]]
        if terminated or truncated:
            break
    return out


def same(a, b):
    return len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b))


@pytest.mark.parametrize("clone", [lambda e: pickle.loads(pickle.dumps(e)), copy.deepcopy], ids=["pickle", "deepcopy"])
def test_a_pickled_env_is_the_same_env_new(clone):
    env = synergrasp.GraspEnv(render_mode="rgb_array", width=64, height=48, **CONFIG)
    episode(env, 1, steps=3)  # mid-episode: the copy does not carry the episode
    twin = clone(env)
    assert type(twin) is synergrasp.GraspEnv and twin is not env
    assert twin.config == env.config and twin.render_mode == "rgb_array" and twin._render_args == (64, 48, None)
    with pytest.raises(NeedsResetError):
        twin.step(np.zeros(twin.action_space.shape, np.float32))
    assert same(episode(twin, 7), episode(env, 7))


def test_a_gymnasium_made_env_pickles_with_its_wrappers():
    env = gym.make("synergrasp/Grasp-v1", **CONFIG)
    twin = pickle.loads(pickle.dumps(env))
    assert twin.unwrapped.config == env.unwrapped.config
    assert same(episode(twin, 3), episode(env, 3))


def test_the_sb3_vec_env_pickles_into_new_environments_of_the_same_configuration():
    venv = synergrasp.make_vec(num_envs=3, **CONFIG)
    twin = pickle.loads(pickle.dumps(venv))
    assert twin.num_envs == 3 and twin.get_attr("config") == venv.get_attr("config")
    venv.seed(5)
    twin.seed(5)
    a, b = venv.reset(), twin.reset()
    assert np.array_equal(a, b)
    actions = np.random.default_rng(0).uniform(-1, 1, (3, venv.action_space.shape[0])).astype(np.float32)
    for x, y in zip(venv.step(actions)[:3], twin.step(actions)[:3]):
        assert np.array_equal(x, y)


def test_the_gymnasium_vector_env_pickles_into_new_environments_of_the_same_configuration():
    venv = GraspVectorEnv(2, **CONFIG)
    twin = pickle.loads(pickle.dumps(venv))
    assert twin.num_envs == 2 and twin._native.config_json == venv._native.config_json
    a, b = venv.reset(seed=9)[0], twin.reset(seed=9)[0]
    assert np.array_equal(a, b)
    actions = np.zeros((2, venv.single_action_space.shape[0]), np.float32)
    for x, y in zip(venv.step(actions)[:4], twin.step(actions)[:4]):
        assert np.array_equal(x, y)
