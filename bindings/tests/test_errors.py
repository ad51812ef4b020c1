"""Bad input: each a documented exception (synergrasp/errors.py), and the environment still works.

| input                                   | exception                                        |
|-----------------------------------------|--------------------------------------------------|
| action of the wrong shape               | InvalidActionError (ValueError)                  |
| NaN or inf in an action                 | InvalidActionError (ValueError)                  |
| unknown keyword                         | TypeError                                        |
| unknown object / grasp type name        | UnknownObjectError / UnknownGraspError (ValueError) |
| value out of range or of the wrong type | InvalidValueError (ValueError)                   |
| missing model file                      | ModelError (RuntimeError)                        |
| step before reset / after the end       | NeedsResetError (gymnasium.error.ResetNeeded)    |
| a Rust panic                            | PanicException (BaseException), then NeedsResetError until reset |
"""
import gymnasium
import numpy as np
import pytest

import synergrasp
from synergrasp import (
    InvalidActionError,
    InvalidValueError,
    ModelError,
    NeedsResetError,
    SynergraspError,
    UnknownGraspError,
    UnknownObjectError,
)
from synergrasp.sb3 import SynergraspVecEnv


@pytest.fixture(scope="module")
def env():
    return synergrasp.GraspEnv(action_type="static")


def fresh_episode(env, seed=0):
    obs, _ = env.reset(seed=seed)
    return obs


def test_exception_hierarchy():
    for cls in (InvalidActionError, InvalidValueError, UnknownObjectError, UnknownGraspError, synergrasp.NotAffordedError):
        assert issubclass(cls, SynergraspError) and issubclass(cls, ValueError)
    assert issubclass(NeedsResetError, gymnasium.error.ResetNeeded)
    assert issubclass(ModelError, RuntimeError) and issubclass(synergrasp.CompileError, RuntimeError)


@pytest.mark.parametrize("bad", [np.zeros(7), np.zeros(9), np.zeros((2, 4)), np.zeros((1, 8)), np.float32(0.0), []])
def test_wrong_shape_is_invalid_action_and_changes_nothing(env, bad):
    fresh_episode(env, seed=1)
    good = np.full(8, 0.3, np.float32)
    expected = env.step(good)[0]
    fresh_episode(env, seed=1)
    with pytest.raises(InvalidActionError, match=r"shape \[8\] is needed"):
        env.step(bad)
    assert env.step_index == 0
    assert np.array_equal(env.step(good)[0], expected)  # the episode goes on as if nothing happened


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_action_is_invalid_action_and_changes_nothing(env, value):
    fresh_episode(env, seed=2)
    good = np.zeros(8, np.float32)
    expected = env.step(good)[0]
    fresh_episode(env, seed=2)
    bad = good.copy()
    bad[3] = value
    with pytest.raises(InvalidActionError, match=r"action\[3\] is"):
        env.step(bad)
    assert np.array_equal(env.step(good)[0], expected)


def test_finite_out_of_range_actions_are_clipped(env):
    fresh_episode(env, seed=3)
    a = env.step(np.full(8, 1.0))[0]
    fresh_episode(env, seed=3)
    b = env.step(np.full(8, 5.0))[0]
    assert np.array_equal(a, b)


def test_other_dtypes_and_lists_are_converted(env):
    fresh_episode(env, seed=4)
    a = env.step(np.full(8, 0.25, np.float32))[0]
    fresh_episode(env, seed=4)
    b = env.step([0.25] * 8)[0]
    fresh_episode(env, seed=4)
    c = env.step(np.full(16, 0.25)[::2])[0]  # float64, not contiguous
    assert np.array_equal(a, b) and np.array_equal(a, c)


def test_unknown_keyword_is_type_error_naming_the_valid_ones():
    with pytest.raises(TypeError, match=r"unexpected keyword argument 'frameskip'.*frame_skip"):
        synergrasp.GraspEnv(frameskip=10)
    with pytest.raises(TypeError, match="unexpected keyword argument 'frameskip'"):
        gymnasium.make("synergrasp/Grasp-v1", frameskip=10)
    with pytest.raises(TypeError, match="make_vec"):
        synergrasp.make_vec(2, frameskip=10)


def test_unknown_names_and_bad_values():
    with pytest.raises(UnknownObjectError, match="unknown object 'spoon'; valid objects: .*mug"):
        synergrasp.GraspEnv(object="spoon")
    with pytest.raises(UnknownGraspError, match="unknown grasp type 'fist'"):
        synergrasp.GraspEnv(grasp_type="fist")
    with pytest.raises(InvalidValueError, match=r"frame_skip: 0 is not in 1..=1000"):
        synergrasp.GraspEnv(frame_skip=0)
    with pytest.raises(InvalidValueError, match="action_type"):
        synergrasp.GraspEnv(action_type="torque")
    with pytest.raises(InvalidValueError, match="invalid type"):
        synergrasp.GraspEnv(frame_skip="twenty")
    with pytest.raises(InvalidValueError, match="synergies"):
        synergrasp.GraspEnv(action_type="static", synergies=19)
    with pytest.raises(ModelError, match="no_such_file"):
        synergrasp.GraspEnv(static_model="/no_such_file.safetensors")
    with pytest.raises(ValueError, match="render_mode"):
        synergrasp.GraspEnv(render_mode="human")


def test_bad_seed_and_options(env):
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=-1)
    with pytest.raises(ValueError, match="options"):
        env.reset(seed=0, options={"x": 1})
    env.reset(seed=0, options={})


def test_step_before_reset_and_after_the_end():
    env = synergrasp.GraspEnv(action_type="static", object="can", grasp_type="prismatic_3_finger")
    with pytest.raises(NeedsResetError, match="before reset"):
        env.step(np.zeros(8))
    env.reset(seed=0)
    while True:
        _, _, term, trunc, _ = env.step(np.zeros(8))
        if term or trunc:
            break
    with pytest.raises(NeedsResetError, match="after the episode ended"):
        env.step(np.zeros(8))
    env.reset()
    env.step(np.zeros(8))
    # through gymnasium.make, Gymnasium's OrderEnforcing answers the first case itself
    wrapped = gymnasium.make("synergrasp/Grasp-v1", action_type="static")
    with pytest.raises(gymnasium.error.ResetNeeded):
        wrapped.step(np.zeros(8))


def test_a_rust_panic_does_not_kill_python_and_the_env_recovers():
    from synergrasp import PanicException

    assert not issubclass(PanicException, Exception) and issubclass(PanicException, BaseException)
    env = synergrasp.GraspEnv(action_type="static")
    env.reset(seed=0)
    with pytest.raises(PanicException, match="internal error in synergrasp"):
        env._native._panic_for_test()
    with pytest.raises(NeedsResetError, match="internal error"):
        env.step(np.zeros(8))
    env.reset(seed=0)
    env.step(np.zeros(8))


def test_vec_env_bad_actions_change_nothing():
    venv = SynergraspVecEnv(2, seed=0, action_type="static")
    ref = SynergraspVecEnv(2, seed=0, action_type="static")
    venv.reset()
    ref.reset()
    good = np.full((2, 8), 0.5, np.float32)
    with pytest.raises(InvalidActionError, match=r"shape \[2, 8\] is needed"):
        venv.step(np.zeros((3, 8)))
    with pytest.raises(InvalidActionError, match=r"shape \[2, 8\] is needed"):
        venv.step(np.zeros(16))
    bad = good.copy()
    bad[1, 2] = np.nan
    with pytest.raises(InvalidActionError, match=r"actions\[1\]"):
        venv.step(bad)  # checked before any environment steps: env 0 did not step either
    for _ in range(3):
        a, b = venv.step(good), ref.step(good)
        assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_vec_env_step_before_reset_and_bad_sizes():
    venv = SynergraspVecEnv(2, action_type="static")
    with pytest.raises(NeedsResetError):
        venv.step(np.zeros((2, 8)))
    venv.reset()
    venv.step(np.zeros((2, 8)))
    with pytest.raises(ValueError, match="num_envs"):
        SynergraspVecEnv(0, action_type="static")
    with pytest.raises(ValueError, match="seeds for 3 environments"):
        synergrasp.GraspVectorEnv(3, action_type="static").reset(seed=[1, 2])


def test_mujoco_warnings_are_collected_not_printed_or_logged(tmp_path, monkeypatch, capfd):
    # MuJoCo's default handler prints each warning and appends it to MUJOCO_LOG.TXT in the
    # working directory; importing synergrasp installs a handler that counts them by kind.
    # The warnings are raised through the very library synergrasp links (the mujoco wheel's,
    # loaded once per process), as MuJoCo raises them when the physics goes unstable.
    import ctypes
    import importlib.util
    import os

    monkeypatch.chdir(tmp_path)
    lib_dir = importlib.util.find_spec("mujoco").submodule_search_locations[0]
    lib = ctypes.CDLL(os.path.join(lib_dir, "libmujoco.so.3.17.0"))
    kind = "synergrasp test: Nan, Inf or huge value in QACC at DOF 3. The simulation is unstable."
    before = dict(synergrasp.mujoco_warnings())
    for t in ("0.5000", "1.2500"):
        lib.mju_warning(f"{kind} Time = {t}.".encode())
    after = dict(synergrasp.mujoco_warnings())
    assert after.get(kind, 0) - before.get(kind, 0) == 2, after
    assert all(isinstance(k, str) and isinstance(n, int) for k, n in synergrasp.mujoco_warnings())
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()
    assert "synergrasp test" not in capfd.readouterr().out
