"""The hand environments of MyoSuite and Gymnasium-Robotics timed beside synergrasp's, in one run.

A benchmark, not a test; run it with ``bench/peers/run`` (which makes bench/peers/.venv first).
Every environment is made with ``gymnasium.make`` (the wrappers a user gets: TimeLimit, order
and passive checkers) and driven with uniform random actions (a seeded generator), resets
included, for ``--seconds`` of stepping per round; the rounds are interleaved (round r runs every
environment once, so all see the same load of a shared machine) and the table shows the medians
over the rounds. Per environment:

- ``env steps/s``: control steps per second of wall time, the resets' time included;
- ``raw mj_step/s``: MuJoCo's ``mj_step`` on the environment's own model, replaying each control
  step: from the state before the step (qpos, qvel, act, the solver's warm start, mocap pose,
  applied forces), with the controls the environment set, held over the step (the mocap moved
  along the same segment), on an ``MjData`` of its own, timed alone: the same contact work,
  without the environment's own computations;
- ``frame skip`` (mj_steps per control step, counted from the simulation time) and ``timestep``;
- ``physics efficiency`` = env steps/s (steps only, resets excluded) x frame skip / raw mj_step/s:
  the share of a control step spent in physics;
- ``sim s / wall s`` = env steps/s x frame skip x timestep: simulated time per second;
- ``reset (ms)``: the mean time of ``env.reset``.

synergrasp's env runs with the randomisation of mass and friction off, so that its
``scene_xml()`` is the model it steps (the ``mujoco`` package loads it for the raw figure).

Shim: Gymnasium-Robotics 1.4.2's Shadow hand (``HandManipulate*``) compares ``model.jnt_type``
entries (numpy integers) with ``mujoco.mjtJoint`` members, which MuJoCo 3.17's enums (no longer
``int`` subclasses) never equal, so every joint fails an assertion; :func:`shadow_hand_shim`
gives that module's ``mujoco`` the joint types as plain ints. Nothing else is changed.

    bench/peers/run [--rounds 4] [--seconds 2] [--out bench/peers]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
import types
from importlib.metadata import version

import numpy as np

# bench/machine.py, shared with the other benchmarks
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from machine import cpu_model  # noqa: E402

#: (suite, gymnasium id, make keywords): the environments timed, in table order.
ENVS = [
    ("synergrasp", "synergrasp/Grasp-v1", {"mass_scale_range": [1.0, 1.0], "size_scale_range": [1.0, 1.0], "friction_scale_range": [1.0, 1.0]}),
    ("MyoSuite", "myoHandObjHoldRandom-v0", {}),
    ("MyoSuite", "myoHandReorient8-v0", {}),
    ("Gymnasium-Robotics (Adroit)", "AdroitHandRelocate-v1", {}),
    ("Gymnasium-Robotics (Adroit)", "AdroitHandDoor-v1", {}),
    ("Gymnasium-Robotics (Shadow)", "HandManipulateBlock-v1", {}),
]


def shadow_hand_shim() -> None:
    """The shim stated in the module docstring (joint types as ints for gymnasium_robotics' utils)."""
    import mujoco
    from gymnasium_robotics.utils import mujoco_utils

    class MujocoIntJointTypes(types.ModuleType):
        def __getattr__(self, name: str):
            return getattr(mujoco, name)

    shim = MujocoIntJointTypes("mujoco")
    shim.mjtJoint = types.SimpleNamespace(**{n: int(getattr(mujoco.mjtJoint, n)) for n in ("mjJNT_FREE", "mjJNT_BALL", "mjJNT_SLIDE", "mjJNT_HINGE")})
    mujoco_utils.mujoco = shim


class Physics:
    """Reads an environment's MuJoCo state and replays one control step on a copy of its model."""

    def __init__(self, env) -> None:
        import mujoco

        self.mujoco = mujoco
        self.u = env.unwrapped
        self.native = getattr(self.u, "_native", None)  # synergrasp: the state lives in Rust
        self.models: dict[str, tuple] = {}
        if self.native is None:
            self.m = self.u.model
            self.d = self.u.data
            self.replay = mujoco.MjData(self.m)

    def on_reset(self) -> None:
        if self.native is not None:  # the episode's scene (its object and grasp type)
            xml = self.u.scene_xml()
            if xml not in self.models:
                m = self.mujoco.MjModel.from_xml_string(xml)
                self.models[xml] = (m, self.mujoco.MjData(m))
            self.m, self.replay = self.models[xml]

    @property
    def timestep(self) -> float:
        return float(self.native.timestep if self.native is not None else self.m.opt.timestep)

    def state(self) -> dict:
        """The state before a step (copies)."""
        if self.native is not None:
            n = self.native
            return {"qpos": n.qpos(), "qvel": n.qvel(), "qacc_warmstart": n.qacc_warmstart(), "mocap_pos": n.mocap_pos(), "mocap_quat": n.mocap_quat(), "time": None}
        d = self.d
        names = ("qpos", "qvel", "act", "qacc_warmstart", "mocap_pos", "mocap_quat", "qfrc_applied", "xfrc_applied")
        s = {k: getattr(d, k).copy() for k in names}
        s["time"] = float(d.time)
        return s

    def after(self) -> dict:
        """What the step set: the controls, the mocap pose it ended with, the simulated time."""
        if self.native is not None:
            return {"ctrl": self.native.ctrl(), "mocap_pos": self.native.mocap_pos(), "time": None}
        return {"ctrl": self.d.ctrl.copy(), "mocap_pos": self.d.mocap_pos.copy(), "time": float(self.d.time)}

    def replay_seconds(self, before: dict, after: dict, frame_skip: int) -> float:
        """Wall time of ``frame_skip`` mj_steps from ``before`` with ``after``'s controls."""
        mj, m, d = self.mujoco, self.m, self.replay
        for k, v in before.items():
            if k != "time" and v is not None and getattr(d, k).size:
                getattr(d, k)[...] = np.reshape(v, getattr(d, k).shape)
        d.ctrl[:] = after["ctrl"]
        p0, p1 = np.reshape(before["mocap_pos"], d.mocap_pos.shape), np.reshape(after["mocap_pos"], d.mocap_pos.shape)
        moving = d.mocap_pos.size and not np.array_equal(p0, p1)
        path = [p0 + (p1 - p0) * (k + 1) / frame_skip for k in range(frame_skip)] if moving else None
        d.mocap_pos[...] = p1
        t0 = time.perf_counter()
        if path is None:
            mj.mj_step(m, d, nstep=frame_skip)
        else:
            for p in path:
                d.mocap_pos[...] = p
                mj.mj_step(m, d)
        return time.perf_counter() - t0


class Timed:
    """One environment, its random actions and its frame skip."""

    def __init__(self, suite: str, env_id: str, kwargs: dict, seed: int) -> None:
        import gymnasium as gym

        self.suite, self.env_id = suite, env_id
        self.env = gym.make(env_id, **kwargs)
        self.physics = Physics(self.env)
        self.rng = np.random.default_rng(seed)
        self.seed = seed
        self.episodes = 0
        self.needs_reset = True
        space = self.env.action_space
        self.low, self.high = np.asarray(space.low, np.float64), np.asarray(space.high, np.float64)
        self.dtype = space.dtype
        self.frame_skip = self._frame_skip()

    def _frame_skip(self) -> int:
        """mj_steps per control step, from the simulation time of the first step."""
        if self.physics.native is not None:
            return int(self.env.unwrapped.frame_skip)
        self.env.reset(seed=self.seed)
        t0 = float(self.physics.d.time)
        self.env.step(self.action())
        self.needs_reset = True
        return int(round((float(self.physics.d.time) - t0) / self.physics.timestep))

    def action(self) -> np.ndarray:
        return self.rng.uniform(self.low, self.high).astype(self.dtype)

    def round(self, seconds: float) -> dict:
        """Steps for ``seconds`` of env time; returns the round's figures."""
        steps = resets = 0
        step_s = reset_s = physics_s = 0.0
        while step_s + reset_s < seconds:
            if self.needs_reset:
                t = time.perf_counter()
                self.env.reset(seed=self.seed + 1 + self.episodes)
                reset_s += time.perf_counter() - t
                self.episodes += 1
                resets += 1
                self.physics.on_reset()
                self.needs_reset = False
            a = self.action()
            before = self.physics.state()
            t = time.perf_counter()
            _, _, terminated, truncated, _ = self.env.step(a)
            step_s += time.perf_counter() - t
            after = self.physics.after()
            if before["time"] is not None and round((after["time"] - before["time"]) / self.physics.timestep) != self.frame_skip:
                raise RuntimeError(f"{self.env_id}: a step of {after['time'] - before['time']} s is not {self.frame_skip} timesteps")
            physics_s += self.physics.replay_seconds(before, after, self.frame_skip)
            steps += 1
            self.needs_reset = bool(terminated or truncated)
        env_rate = steps / (step_s + reset_s)
        physics_rate = steps * self.frame_skip / physics_s
        return {
            "env_steps_per_s": env_rate,
            "raw_mj_step_per_s": physics_rate,
            "physics_efficiency": (steps / step_s) * self.frame_skip / physics_rate,
            "sim_s_per_wall_s": env_rate * self.frame_skip * self.physics.timestep,
            "reset_ms": 1e3 * reset_s / resets if resets else float("nan"),
            "steps": steps,
            "resets": resets,
        }


def markdown(result: dict) -> str:
    lines = [
        f"Peers benchmark, {result['date']}, {result['machine']} ({result['cores']} cores, load average {result['load_average_1min']:.1f} at the end); median of {result['rounds']} interleaved rounds "
        f"of {result['seconds']} s per environment; random actions, resets included. Command: `{result['command']}`.",
        "",
        "| suite | environment | env steps/s | raw mj_step/s | frame skip | timestep (s) | physics efficiency | sim s / wall s | reset (ms) |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for e in result["envs"]:
        m = e["median"]
        lines.append(
            f"| {e['suite']} | `{e['id']}` | {m['env_steps_per_s']:.0f} | {m['raw_mj_step_per_s']:.0f} | {e['frame_skip']} | {e['timestep']:g} | "
            f"{m['physics_efficiency']:.2f} | {m['sim_s_per_wall_s']:.2f} | {m['reset_ms']:.2f} |"
        )
    v = result["versions"]
    lines += ["", "Versions: " + ", ".join(f"{k} {val}" for k, val in v.items()) + ". Shim: " + result["shim"]]
    return "\n".join(lines) + "\n"


def main() -> int:
    p = argparse.ArgumentParser(prog="bench/peers/bench.py", description="Time the peers' hand environments beside synergrasp's (see the module docstring).",
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--rounds", type=int, default=4, help="interleaved rounds; the table shows the medians")
    p.add_argument("--seconds", type=float, default=2.0, help="env time (steps and resets) per environment and round")
    p.add_argument("--seed", type=int, default=0, help="seed of the actions and resets")
    p.add_argument("--out", default=os.path.dirname(os.path.abspath(__file__)), help="folder of results.md and results.json (both are replaced)")
    args = p.parse_args()
    if args.rounds < 1 or args.seconds <= 0:
        p.error("--rounds must be >= 1 and --seconds > 0")

    import gymnasium as gym
    import gymnasium_robotics
    import myosuite  # noqa: F401  (registers the myo* environments)

    import synergrasp  # noqa: F401  (registers synergrasp/Grasp-v1)

    gym.register_envs(gymnasium_robotics)
    shadow_hand_shim()
    timed = [Timed(suite, env_id, kwargs, args.seed) for suite, env_id, kwargs in ENVS]
    rounds: dict[str, list[dict]] = {t.env_id: [] for t in timed}
    for r in range(args.rounds):
        for t in timed:
            f = t.round(args.seconds)
            rounds[t.env_id].append(f)
            print(f"[peers] round {r + 1}/{args.rounds} {t.env_id}: {f['env_steps_per_s']:.0f} env steps/s, {f['raw_mj_step_per_s']:.0f} mj_step/s, "
                  f"efficiency {f['physics_efficiency']:.2f}, reset {f['reset_ms']:.2f} ms", file=sys.stderr, flush=True)
    keys = ("env_steps_per_s", "raw_mj_step_per_s", "physics_efficiency", "sim_s_per_wall_s", "reset_ms")
    result = {
        "date": time.strftime("%Y-%m-%d"),
        "machine": cpu_model(),
        "cores": os.cpu_count(),
        # the 1-minute load average when the run ended: a busy machine slows every figure alike
        "load_average_1min": os.getloadavg()[0],
        "command": " ".join(["bench/peers/run", *sys.argv[1:]]),
        "rounds": args.rounds,
        "seconds": args.seconds,
        "versions": {name: version(name) for name in ("synergrasp", "mujoco", "gymnasium", "myosuite", "gymnasium-robotics", "numpy")} | {"python": platform.python_version()},
        "shim": "Gymnasium-Robotics' Shadow hand gets MuJoCo's joint types as ints (bench/peers/bench.py, shadow_hand_shim).",
        "envs": [
            {
                "suite": t.suite,
                "id": t.env_id,
                "frame_skip": t.frame_skip,
                "timestep": t.physics.timestep,
                "median": {k: statistics.median(f[k] for f in rounds[t.env_id]) for k in keys},
                "rounds": rounds[t.env_id],
            }
            for t in timed
        ],
    }
    for t in timed:
        t.env.close()
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")
    text = markdown(result)
    with open(os.path.join(args.out, "results.md"), "w") as f:
        f.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
