"""Speed of the Python bindings, side by side in one run (a benchmark, not a test).

Each comparison is interleaved (control step by control step, or in chunks of 10 batch steps),
so that both sides see the same load of a shared machine; the ratios are the figures to read.

1. ``env.step`` from Python (``synergrasp.GraspEnv``, the GIL released inside) against raw
   ``mj_step`` of the same scenes in the ``mujoco`` Python package: each episode's scene is loaded
   from ``env.scene_xml()``; right after each env step, its physics is stepped again from the
   state the environment had before it (qpos, qvel, the solver's warm start, mount pose) with the
   controls the environment applied, held over the control step, and the mount moved along the
   same segment (``mj_step(m, d, nstep=frame_skip)``, or step by step while it lifts), so it does
   the same contact work without drifting to other states. efficiency = env_steps_per_s * frame_skip /
   physics_steps_per_s (ratio of the totals), and ``efficiency_median_of_pairs``, the median over
   control steps of physics time / env.step time, which the scheduler's pauses on a loaded
   machine do not sway: the share of the time spent in physics; what is missing from 1 is the
   environment's own work (decoder, force controller, epsilon at every step, observation, info
   dict) and the Python call.
2. The batched ``synergrasp.make_vec(n)`` (one call into Rust per batch, rayon) against
   stable-baselines3's ``DummyVecEnv`` over ``n`` ``synergrasp.GraspEnv`` (a Python loop).
3. With ``--ppo``: SB3 PPO timesteps per second on ``make_vec(n)`` (torch on 1 thread).

The randomisation of mass and friction is off (scales 1), so that the scene of ``scene_xml()`` is
the model the environment steps; the policy is the zero action (the centre of the human-like
region of the space), the same in every measurement.

    .venv/bin/python bench/speed.py [--action-type static] [--episodes 20] [--num-envs 8] [--ppo] [--rust] [--json]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time

import numpy as np

# no rendering here; and under MUJOCO_GL=osmesa, importing mujoco before torch imports triton
# (as PPO does) crashes the process (two LLVMs; google-deepmind/mujoco issue 644)
os.environ["MUJOCO_GL"] = "disable"


def env_kwargs(action_type: str) -> dict:
    return dict(action_type=action_type, mass_scale_range=[1.0, 1.0], size_scale_range=[1.0, 1.0], friction_scale_range=[1.0, 1.0])


def measure_env(action_type: str, episodes: int) -> dict:
    import mujoco

    import synergrasp

    env = synergrasp.GraspEnv(**env_kwargs(action_type))
    zero = np.zeros(env.action_space.shape, np.float32)
    fs = env.frame_skip

    # control step by control step, paired so that both see the same machine load: (a) one
    # env.step from Python, timed alone; (b) at once, the same physics in the mujoco Python
    # package, from the state the environment had before that step (so the copy cannot drift to
    # other contacts), with the controls it applied held and the mount moved along the same
    # segment (mj_step(m, d, nstep=frame_skip), or step by step while it lifts)
    models: dict[str, tuple] = {}
    env_times, physics_times = [], []
    native = env._native
    for e in range(episodes):
        env.reset(seed=e)
        xml = env.scene_xml()
        if xml not in models:
            m = mujoco.MjModel.from_xml_string(xml)
            models[xml] = (m, mujoco.MjData(m))
        m, d = models[xml]
        while True:
            qpos, qvel, warm, mquat, mpos0 = native.qpos(), native.qvel(), native.qacc_warmstart(), native.mocap_quat(), native.mocap_pos()
            t0 = time.perf_counter()
            _, _, term, trunc, _ = env.step(zero)
            env_times.append(time.perf_counter() - t0)
            ctrl, mpos1 = native.ctrl(), native.mocap_pos()
            d.qpos[:], d.qvel[:], d.qacc_warmstart[:], d.mocap_quat[:], d.ctrl[:] = qpos, qvel, warm, mquat, ctrl
            moving = not np.array_equal(mpos0, mpos1)
            path = [mpos0 + (mpos1 - mpos0) * (k + 1) / fs for k in range(fs)] if moving else None
            d.mocap_pos[:] = mpos1
            t0 = time.perf_counter()
            if path is None:
                mujoco.mj_step(m, d, nstep=fs)
            else:
                for p in path:
                    d.mocap_pos[:] = p
                    mujoco.mj_step(m, d)
            physics_times.append(time.perf_counter() - t0)
            if term or trunc:
                break
    te, tp = np.array(env_times), np.array(physics_times)
    steps, elapsed = len(te), float(te.sum())
    physics_steps, physics_elapsed = fs * len(tp), float(tp.sum())
    env_steps_per_s = steps / elapsed
    physics_steps_per_s = physics_steps / physics_elapsed
    return {
        "action_type": action_type,
        "episodes": episodes,
        "env_steps": steps,
        "frame_skip": fs,
        "env_steps_per_s": env_steps_per_s,
        "physics_steps_per_s": physics_steps_per_s,
        "efficiency": env_steps_per_s * fs / physics_steps_per_s,
        "efficiency_median_of_pairs": float(np.median(tp / te)),
    }


def measure_vec(action_type: str, num_envs: int, batch_steps: int) -> dict:
    from stable_baselines3.common.vec_env import DummyVecEnv

    import synergrasp

    kw = env_kwargs(action_type)
    venvs = [synergrasp.make_vec(num_envs, **kw), DummyVecEnv([lambda: synergrasp.GraspEnv(**kw) for _ in range(num_envs)])]
    elapsed = [0.0, 0.0]
    zeros = np.zeros((num_envs,) + venvs[0].action_space.shape, np.float32)
    for v in venvs:
        v.seed(0)
        v.reset()
    # alternating chunks of 10 batch steps, so that both see the same machine load
    for _ in range(max(1, batch_steps // 10)):
        for k, v in enumerate(venvs):
            t0 = time.perf_counter()
            for _ in range(10):
                v.step(zeros)
            elapsed[k] += time.perf_counter() - t0
    done = num_envs * 10 * max(1, batch_steps // 10)
    ours, dummy = done / elapsed[0], done / elapsed[1]
    return {"num_envs": num_envs, "batch_steps": batch_steps, "vec_env_steps_per_s": ours, "dummy_vec_env_steps_per_s": dummy, "speedup": ours / dummy}


def measure_ppo(action_type: str, num_envs: int, timesteps: int) -> dict:
    import torch
    from stable_baselines3 import PPO

    import synergrasp

    torch.set_num_threads(1)
    venv = synergrasp.make_vec(num_envs, seed=0, **env_kwargs(action_type))
    model = PPO("MlpPolicy", venv, n_steps=256, batch_size=256, n_epochs=10, device="cpu", seed=0, verbose=0)
    t0 = time.perf_counter()
    model.learn(total_timesteps=timesteps)
    return {"ppo_timesteps": model.num_timesteps, "ppo_timesteps_per_s": model.num_timesteps / (time.perf_counter() - t0), "ppo_num_envs": num_envs}


def measure_rust(action_type: str) -> dict:
    """`synergrasp bench --json` of the same action type (the Rust env without Python), for the
    cost of the Python layer; run after the rest, so not interleaved."""
    import pathlib
    import subprocess

    root = pathlib.Path(__file__).resolve().parents[1]
    out = subprocess.run([root / "target" / "release" / "synergrasp", "bench", "--json", "--action-type", action_type], check=True, capture_output=True, text=True).stdout
    r = json.loads(out)
    return {"rust_env_steps_per_s": r["env_steps_per_s"], "rust_physics_steps_per_s": r["physics_steps_per_s"], "rust_efficiency": r["efficiency"], "rust_vec_env_steps_per_s": r["vec_env_steps_per_s"]}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--action-type", default="dynamic", choices=["dynamic", "static", "raw"])
    p.add_argument("--episodes", type=int, default=20, help="episodes of the env.step vs mj_step measurement")
    p.add_argument("--num-envs", type=int, default=8)
    p.add_argument("--batch-steps", type=int, default=100, help="batch steps of the VecEnv measurements")
    p.add_argument("--ppo", action="store_true", help="also PPO timesteps/s")
    p.add_argument("--ppo-timesteps", type=int, default=8192)
    p.add_argument("--rust", action="store_true", help="also `synergrasp bench` (target/release/synergrasp) for the Rust figures")
    p.add_argument("--json", action="store_true")
    a = p.parse_args()
    report = {"machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores", "load_average_before": os.getloadavg()[0]}
    report.update(measure_env(a.action_type, a.episodes))
    report.update(measure_vec(a.action_type, a.num_envs, a.batch_steps))
    if a.ppo:
        report.update(measure_ppo(a.action_type, a.num_envs, a.ppo_timesteps))
    if a.rust:
        report.update(measure_rust(a.action_type))
    report["load_average_after"] = os.getloadavg()[0]
    if a.json:
        print(json.dumps(report, indent=2))
        return
    r = report
    print(f"action type {r['action_type']}, {r['episodes']} episodes ({r['env_steps']} env steps), frame_skip {r['frame_skip']}; {r['machine']}, load {r['load_average_before']:.1f} -> {r['load_average_after']:.1f}")
    print(f"  mj_step (mujoco Python, same scenes)  {r['physics_steps_per_s']:>10.0f} physics steps/s")
    print(f"  env.step from Python                  {r['env_steps_per_s']:>10.1f} steps/s -> efficiency {r['efficiency']:.3f} (median of pairs {r['efficiency_median_of_pairs']:.3f})")
    print(f"  make_vec({r['num_envs']})                          {r['vec_env_steps_per_s']:>10.1f} env steps/s")
    print(f"  DummyVecEnv({r['num_envs']})                       {r['dummy_vec_env_steps_per_s']:>10.1f} env steps/s -> x{r['speedup']:.2f}")
    if "rust_env_steps_per_s" in r:
        print(f"  Rust (synergrasp bench): env {r['rust_env_steps_per_s']:.1f} steps/s, efficiency {r['rust_efficiency']:.3f}, vec env {r['rust_vec_env_steps_per_s']:.1f} steps/s")
    if "ppo_timesteps_per_s" in r:
        print(f"  PPO on make_vec({r['ppo_num_envs']})                  {r['ppo_timesteps_per_s']:>10.1f} timesteps/s")


if __name__ == "__main__":
    main()
