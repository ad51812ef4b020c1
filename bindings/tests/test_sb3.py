"""The stable-baselines3 VecEnv: its API as SB3 expects it, and PPO on it."""
import numpy as np
import pytest
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.vec_env import VecEnv, VecMonitor

import synergrasp
from synergrasp.sb3 import SynergraspVecEnv


@pytest.fixture(scope="module")
def venv():
    return synergrasp.make_vec(3, seed=4, action_type="static", object="hammer", grasp_type="small_diameter")


def test_make_vec_is_an_sb3_vec_env(venv):
    assert isinstance(venv, VecEnv) and isinstance(venv, SynergraspVecEnv)
    assert synergrasp.SynergraspVecEnv is SynergraspVecEnv
    assert venv.num_envs == 3
    assert venv.observation_space.shape == (124,) and venv.action_space.shape == (8,)
    assert venv.render_mode is None


def test_step_returns_sb3_types(venv):
    obs = venv.reset()
    assert obs.shape == (3, 124) and obs.dtype == np.float32
    assert all(info["step"] == 0 for info in venv.reset_infos)
    obs, rewards, dones, infos = venv.step(np.zeros((3, 8), np.float32))
    assert obs.shape == (3, 124) and obs.dtype == np.float32
    assert rewards.shape == (3,) and rewards.dtype == np.float32
    assert dones.shape == (3,) and dones.dtype == bool
    assert isinstance(infos, list) and len(infos) == 3
    assert all(info["TimeLimit.truncated"] is False and info["step"] == 1 for info in infos)


def test_auto_reset_with_terminal_observation_and_time_limit_flag(venv):
    venv.seed(20)
    venv.reset()
    for t in range(46):
        obs, rewards, dones, infos = venv.step(np.zeros((3, 8), np.float32))
        if dones.any():
            break
    assert dones.all() and t == 45  # the zero action holds the hammer: every episode runs its 46 steps
    for i in range(3):
        assert infos[i]["step"] == 46
        assert infos[i]["TimeLimit.truncated"] is True
        final = infos[i]["terminal_observation"]
        assert final.shape == (124,) and final[99] == np.float32(1.0)  # phase t/T of the last step
        assert obs[i][99] == 0.0  # the new episode's first observation
        assert venv.reset_infos[i]["step"] == 0
    obs, _, dones, infos = venv.step(np.zeros((3, 8), np.float32))
    assert not dones.any() and all("terminal_observation" not in i for i in infos)


def test_seed_and_reset(venv):
    assert venv.seed(100) == [100, 101, 102]
    a = venv.reset()
    venv.seed(100)
    b = venv.reset()
    c = venv.reset()  # unseeded: the generators go on
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    single = synergrasp.GraspEnv(action_type="static", object="hammer", grasp_type="small_diameter")
    assert np.array_equal(a[2], single.reset(seed=102)[0])


def test_get_attr_set_attr_env_method(venv):
    venv.reset()
    assert venv.get_attr("frame_skip") == [20, 20, 20]
    assert venv.get_attr("render_mode", indices=[1]) == [None]
    assert venv.get_attr("observation_structure")[0]["phase"] == slice(99, 100)
    assert venv.get_attr("config", indices=0)[0]["object"] == "hammer"
    assert venv.has_attr("max_episode_steps") and not venv.has_attr("no_such_attribute")
    venv.set_attr("note", "x", indices=[0, 2])
    assert venv.get_attr("note", indices=[0, 2]) == ["x", "x"]
    with pytest.raises(AttributeError):
        venv.set_attr("frame_skip", 5)  # the configuration is fixed at construction
    xml = venv.env_method("scene_xml", indices=[1])
    assert len(xml) == 1 and "<mujoco" in xml[0] and "<key" in xml[0]
    qpos = venv.env_method("qpos")
    assert len(qpos) == 3 and qpos[0].dtype == np.float64
    assert venv.env_is_wrapped(Monitor) == [False, False, False]
    assert venv.env_is_wrapped(Monitor, indices=[2]) == [False]


def test_render_tiles_the_frames():
    # SB3 tiles 2 frames in ceil(sqrt(2)) = 2 rows of 1
    venv = synergrasp.make_vec(2, seed=0, action_type="static", object="can", render_mode="rgb_array", width=64, height=48)
    venv.reset()
    assert venv.render_mode == "rgb_array"
    image = venv.render()
    assert image.dtype == np.uint8 and image.shape == (96, 64, 3) and image.std() > 5
    venv.close()


def test_ppo_learns_2048_steps_without_error(tmp_path):
    torch.set_num_threads(1)
    venv = VecMonitor(synergrasp.make_vec(2, seed=0, action_type="dynamic"))
    model = PPO("MlpPolicy", venv, n_steps=512, batch_size=128, n_epochs=2, seed=0, device="cpu", verbose=0)
    model.learn(total_timesteps=2048)
    assert model.num_timesteps == 2048
    assert len(model.ep_info_buffer) > 0  # episodes ended and were reset inside the batch
    obs = venv.reset()
    action, _ = model.predict(obs, deterministic=True)
    assert action.shape == (2, 8)
    model.save(tmp_path / "ppo")
