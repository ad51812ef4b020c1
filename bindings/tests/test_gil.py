"""The native step runs with the GIL released (pyo3's Python::detach).

Deterministic: the switch interval is raised to 100 s, so the main thread keeps the GIL unless it
gives it up itself; a second thread can then record a time stamp between the main thread's
`t0` and `t1` around a step only if the step released the GIL. (Held, the second thread runs
only after `stop` is set and records nothing.)
"""
import sys
import threading
import time

import numpy as np

import synergrasp
from synergrasp.sb3 import SynergraspVecEnv


def stamps_during(call):
    go, stop, stamps = threading.Event(), threading.Event(), []

    def other():
        go.wait()
        while not stop.is_set():
            stamps.append(time.perf_counter())
            time.sleep(0)

    thread = threading.Thread(target=other)
    thread.start()
    old = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    try:
        go.set()
        t0 = time.perf_counter()
        call()
        t1 = time.perf_counter()
        stop.set()
    finally:
        sys.setswitchinterval(old)
    thread.join()
    return [s for s in stamps if t0 < s < t1]


def test_env_step_releases_the_gil():
    env = synergrasp.GraspEnv(action_type="static", frame_skip=200)
    env.reset(seed=0)
    assert len(stamps_during(lambda: env.step(np.zeros(8, np.float32)))) > 0


def test_vec_env_step_releases_the_gil():
    venv = SynergraspVecEnv(2, seed=0, action_type="static", frame_skip=200)
    venv.reset()
    assert len(stamps_during(lambda: venv.step(np.zeros((2, 8), np.float32)))) > 0


def test_the_check_can_fail():
    # a pure-Python busy loop of the same length holds the GIL: no stamps in between
    def busy():
        end = time.perf_counter() + 0.05
        while time.perf_counter() < end:
            pass

    assert stamps_during(busy) == []
