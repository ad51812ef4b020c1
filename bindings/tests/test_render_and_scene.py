"""Rendering (offscreen, through the mujoco Python package in a renderer process) and scene_xml()."""
import os
import signal

import mujoco
import numpy as np
import pytest

import synergrasp


def test_scene_xml_is_the_current_scene_with_its_preshape_as_keyframe_0():
    env = synergrasp.GraspEnv(action_type="static", object="mug", grasp_type="medium_wrap", reset_noise_scale=0.0)
    env.reset(seed=0)
    model = mujoco.MjModel.from_xml_string(env.scene_xml())
    qpos = env.qpos()
    assert model.nq == qpos.shape[0] and model.nmocap == env.mocap_pos().shape[0]
    assert model.nkey >= 1
    # without reset noise the episode starts exactly in the pre-shape (up to the MJCF's decimals)
    np.testing.assert_allclose(model.key_qpos[0], qpos, atol=1e-6)
    np.testing.assert_allclose(model.key_mpos[0].reshape(-1, 3), env.mocap_pos(), atol=1e-6)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, 0)
    for _ in range(env.frame_skip):
        mujoco.mj_step(model, data)
    assert np.all(np.isfinite(data.qpos))


def test_rgb_array_frames_show_the_lift():
    nominal = dict(mass_scale_range=[1, 1], size_scale_range=[1, 1], friction_scale_range=[1, 1])
    env = synergrasp.GraspEnv(action_type="static", object="hammer", grasp_type="small_diameter", render_mode="rgb_array", width=120, height=90, **nominal)
    env.reset(seed=0)
    first = env.render()
    assert first.shape == (90, 120, 3) and first.dtype == np.uint8
    assert first.std() > 10  # not a blank frame
    for _ in range(46):
        _, _, term, trunc, info = env.step(np.zeros(8, np.float32))
        if term or trunc:
            break
    # the zero action (the static space's centre, the shipped data set's mean pattern) holds the
    # nominal hammer in a small-diameter wrap (it depends on the shipped models: which pairs it holds is
    # printed by checking each with np.zeros(8) as here)
    assert info["is_success"]
    last = env.render()
    assert np.abs(first.astype(int) - last).mean() > 1  # hand and hammer rose 10 cm
    env.close()
    env.close()  # twice is fine


def test_a_frame_shows_the_episode_s_object_size():
    from synergrasp._render import SceneRenderer

    env = synergrasp.GraspEnv(object="can", grasp_type="large_diameter", size_scale_range=[1, 1])
    env.reset(seed=0)
    state = (env.qpos(), env.mocap_pos(), env.mocap_quat())
    renderer = SceneRenderer(120, 90, None)
    try:
        key = ("can", "large_diameter")
        nominal = renderer.render(key, env.scene_xml, *state)
        again = renderer.render(key, env.scene_xml, *state, size_scale=1.0)
        larger = renderer.render(key, env.scene_xml, *state, size_scale=1.3)
        back = renderer.render(key, env.scene_xml, *state)
    finally:
        renderer.close()
    assert np.array_equal(nominal, again) and np.array_equal(nominal, back)
    # the can's blue covers more of the frame when it is larger
    blue = lambda f: int(np.sum((f[..., 2].astype(int) - f[..., 0]) > 60))  # noqa: E731
    assert blue(larger) > 1.2 * blue(nominal), (blue(larger), blue(nominal))


def test_render_without_render_mode_returns_none():
    env = synergrasp.GraspEnv(action_type="static")
    env.reset(seed=0)
    with pytest.warns(UserWarning, match="without a render_mode"):
        assert env.render() is None


def test_vector_env_renders_one_frame_per_env():
    venv = synergrasp.GraspVectorEnv(2, action_type="static", render_mode="rgb_array", width=40, height=30)
    venv.reset(seed=0)
    frames = venv.render()
    assert len(frames) == 2 and all(f.shape == (30, 40, 3) for f in frames)
    venv.close()


def test_a_renderer_process_that_dies_is_an_error_and_the_next_render_starts_another():
    env = synergrasp.GraspEnv(action_type="static", object="can", render_mode="rgb_array", width=32, height=24)
    env.reset(seed=0)
    first = env.render()
    os.kill(env._renderer._proc._proc.pid, signal.SIGKILL)  # as an OpenGL abort would end it
    with pytest.raises(synergrasp.RenderError, match="killed by signal 9"):
        env.render()
    assert np.array_equal(env.render(), first)  # a new process, the same state, the same frame
    env.close()


def test_a_forked_copy_renders_with_a_renderer_process_of_its_own():
    env = synergrasp.GraspEnv(action_type="static", object="can", render_mode="rgb_array", width=32, height=24)
    env.reset(seed=0)
    first = env.render()
    parent_pid = env._renderer._proc._proc.pid
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: its frame must come from a new renderer process, the parent's untouched
        ok = np.array_equal(env.render(), first) and env._renderer._proc._proc.pid != parent_pid
        env.close()
        os.write(w, b"1" if ok else b"0")
        os._exit(0)
    import select

    ready = select.select([r], [], [], 120)[0]  # a hung child fails the test instead of hanging it
    if not ready:
        os.kill(pid, signal.SIGKILL)
    os.waitpid(pid, 0)
    assert ready and os.read(r, 1) == b"1"
    assert np.array_equal(env.render(), first) and env._renderer._proc._proc.pid == parent_pid
    env.close()
