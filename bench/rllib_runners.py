"""Env steps per second of RLlib's env runners (1 and 2) beside SB3 on ``synergrasp.make_vec``, in one run.

A benchmark, not a test. Three trainers with the same PPO (batch ``--batch`` steps per iteration,
minibatch 256, 10 epochs, separate 64-64 tanh actor and critic, torch on 1 thread in each
process) are built once, then timed in ``--rounds`` interleaved rounds (each round runs every
trainer once, so they see the same load of a shared machine); the figures are the medians over
the rounds:

- ``sample``: collecting ``--batch`` env steps with the current policy (stochastic actions,
  resets included). SB3: the rollout phase of ``model.learn`` on ``make_vec(--num-envs)`` (one
  call into Rust per batch step, rayon); RLlib: ``SingleAgentEnvRunner.sample`` on every remote
  runner at once (``--batch / runners`` steps each; a runner steps ``--envs-per-runner``
  ``GraspEnv`` in a gymnasium vector env, one Ray actor each).
- ``train``: one whole PPO iteration (sampling, then the 10 epochs of updates): SB3
  ``model.learn(--batch)``, RLlib ``algo.train()``.

    .venv/bin/python bench/rllib_runners.py [--rounds 4] [--batch 2048] [--action-type dynamic] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time

import numpy as np

from machine import cpu_model  # bench/, the folder of this script


class Sb3Trainer:
    """SB3 PPO on ``make_vec(num_envs)``; times its rollout phase with a callback."""

    def __init__(self, kwargs: dict, num_envs: int, batch: int, seed: int) -> None:
        import stable_baselines3 as sb3
        from stable_baselines3.common.callbacks import BaseCallback
        from stable_baselines3.common.vec_env import VecMonitor
        from torch import nn

        import synergrasp

        if batch % num_envs:
            raise SystemExit(f"--batch {batch} must be a multiple of --num-envs {num_envs}")
        self.name = f"SB3 PPO, make_vec({num_envs})"
        self.batch = batch
        venv = VecMonitor(synergrasp.make_vec(num_envs, seed=seed, **kwargs))
        self.model = sb3.PPO(
            "MlpPolicy", venv, n_steps=batch // num_envs, batch_size=256, n_epochs=10, seed=seed, device="cpu", verbose=0,
            policy_kwargs=dict(net_arch=dict(pi=[64, 64], vf=[64, 64]), activation_fn=nn.Tanh),
        )
        timer = self

        class RolloutTimer(BaseCallback):
            def _on_rollout_start(self) -> None:
                timer._t = time.perf_counter()

            def _on_rollout_end(self) -> None:
                timer.sample_s = time.perf_counter() - timer._t

            def _on_step(self) -> bool:
                return True

        self.callback = RolloutTimer()

    def round(self) -> tuple[float, float]:
        """(sample steps/s, train steps/s) of one PPO iteration."""
        t = time.perf_counter()
        self.model.learn(self.batch, callback=self.callback, reset_num_timesteps=False)
        return self.batch / self.sample_s, self.batch / (time.perf_counter() - t)


class RllibTrainer:
    """RLlib PPO with ``runners`` remote env runners (the config of synergrasp.experiments.rllib)."""

    def __init__(self, kwargs: dict, runners: int, envs_per_runner: int, batch: int, seed: int) -> None:
        from synergrasp.experiments import rllib

        args = rllib.build_parser().parse_args(
            ["--out", "-", "--env-runners", str(runners), "--envs-per-runner", str(envs_per_runner), "--train-batch", str(batch),
             "--minibatch-size", "256", "--num-epochs", "10", "--seed", str(seed)]
        )
        self.name = f"RLlib PPO, {runners} env runner{'s' if runners > 1 else ''} x {envs_per_runner} env"
        self.batch = batch
        self.per_runner = batch // runners
        self.algo = rllib.build_config(args, kwargs).build_algo()

    def round(self) -> tuple[float, float]:
        n = self.per_runner
        t = time.perf_counter()
        episodes = self.algo.env_runner_group.foreach_env_runner(lambda r: r.sample(num_timesteps=n), local_env_runner=False)
        sample_s = time.perf_counter() - t
        steps = sum(len(e) for eps in episodes for e in eps)
        t = time.perf_counter()
        self.algo.train()
        return steps / sample_s, self.batch / (time.perf_counter() - t)


def main() -> int:
    p = argparse.ArgumentParser(prog="bench/rllib_runners.py", description=__doc__.split("\n\n")[0], formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--rounds", type=int, default=4, help="interleaved rounds (medians over them); a warm-up iteration of each trainer comes first")
    p.add_argument("--batch", type=int, default=2048, help="env steps per PPO iteration (and per sample measurement)")
    p.add_argument("--action-type", choices=("dynamic", "static", "raw"), default="dynamic", help="the env's action space (default grasp types and objects)")
    p.add_argument("--num-envs", type=int, default=4, help="SB3: environments of make_vec (synergrasp.train's default)")
    p.add_argument("--envs-per-runner", type=int, default=1, help="RLlib: environments per env runner")
    p.add_argument("--seed", type=int, default=0, help="seed of every trainer")
    p.add_argument("--json", default=None, metavar="FILE", help="also write the figures as JSON to FILE")
    args = p.parse_args()

    import ray
    import torch
    from ray import tune

    from synergrasp.experiments import rllib

    torch.set_num_threads(1)
    kwargs = {"action_type": args.action_type}
    ray.init(num_cpus=max(os.cpu_count() or 1, 3), include_dashboard=False, log_to_driver=False)
    tune.register_env(rllib.ENV_NAME, rllib.make_env)
    try:
        trainers = [Sb3Trainer(kwargs, args.num_envs, args.batch, args.seed)]
        trainers += [RllibTrainer(kwargs, n, args.envs_per_runner, args.batch, args.seed) for n in (1, 2)]
        for t in trainers:  # warm-up: first iterations pay for lazy imports and allocations
            t.round()
        figures: dict[str, dict[str, list[float]]] = {t.name: {"sample": [], "train": []} for t in trainers}
        for r in range(args.rounds):
            for t in trainers:
                sample, train = t.round()
                figures[t.name]["sample"].append(sample)
                figures[t.name]["train"].append(train)
                print(f"[bench] round {r + 1}/{args.rounds} {t.name}: sample {sample:.0f} steps/s, train {train:.0f} steps/s", file=sys.stderr, flush=True)
        for t in trainers[1:]:
            t.algo.stop()
    finally:
        ray.shutdown()

    result = {
        "date": time.strftime("%Y-%m-%d"),
        "machine": cpu_model(),
        "cores": os.cpu_count(),
        # the 1-minute load average when the run ended: a busy machine slows every figure alike
        "load_average_1min": os.getloadavg()[0],
        "command": " ".join([".venv/bin/python bench/rllib_runners.py", *sys.argv[1:]]),
        "rounds": args.rounds,
        "batch": args.batch,
        "action_type": args.action_type,
        "versions": {"ray": ray.__version__, "torch": torch.__version__, "numpy": np.__version__, "python": platform.python_version()},
        "medians": {name: {k: statistics.median(v) for k, v in f.items()} for name, f in figures.items()},
        "rounds_raw": figures,
    }
    print(f"\n{result['date']}, {result['machine']} ({result['cores']} cores, load average {result['load_average_1min']:.1f} at the end), {args.action_type} actions, PPO batch {args.batch}, median of {args.rounds} rounds:\n")
    print("| trainer | sampling steps/s | PPO iteration steps/s |\n|---|---:|---:|")
    for name, m in result["medians"].items():
        print(f"| {name} | {m['sample']:.0f} | {m['train']:.0f} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)
            f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
