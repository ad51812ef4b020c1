"""Train PPO on the synergrasp environment with Ray RLlib's env runners (one machine or a cluster).

Usage::

    python -m synergrasp.experiments.rllib --iterations 20 --env-runners 2 --action-type static \\
        --synergies 4 --grasp-type tripod --seed 0 --out results/rllib_tripod
    python -m synergrasp.experiments.rllib --address auto ...   # on a running Ray cluster

Each of ``--env-runners`` env runners (a Ray actor, one CPU each) steps
``--envs-per-runner`` ``synergrasp.GraspEnv`` of the given ``EnvConfig``; PPO learns in the driver
(RLlib's new API stack: an ``RLModule`` and a local ``Learner``). Without ``--address`` the
command starts a local Ray instance and shuts it down when it ends; with one it joins that cluster
and leaves it running. With ``--seed S`` RLlib seeds torch/numpy and env runner i seeds its first
resets with S + i (the driver's local runner is i = 0), so a run with the same arguments and the
same number of runners collects the same episodes.

The model is the network that the Rust ``Mlp`` policy runs: separate actor and critic MLPs of
``--net-arch`` with ``--activation`` (no shared layers, no layer norm), the actor followed by one
linear layer to the Gaussian's mean and log standard deviation; its deterministic action is the
mean, clipped to [-1, 1] (RLlib unsquashes [-1, 1] to the Box bounds, which are [-1, 1]).

What it writes into ``--out``:

- ``env_config.json``: the environment's full ``EnvConfig`` (``synergrasp rollout --config``);
- ``progress.jsonl``: one JSON object per training iteration (env steps, episodes per runner,
  return mean/min/max, hold rate, the iteration's wall time and env steps/s);
- ``episodes.csv``: one row per finished training episode: ``iteration, runner, return, length,
  is_success`` (runner: the env runner's index, 1 .. --env-runners; 0 is the driver's own);
- ``checkpoints/iter_NNNN/``: RLlib checkpoints (``Algorithm.from_checkpoint``; every
  ``--checkpoint-every`` iterations and after the last); ``--restore DIR`` continues from one
  (the iterations then count on from the checkpoint's);
- ``policy.safetensors``: the deterministic actor in the ``synergrasp-mlp-v1`` format, for
  ``synergrasp rollout --policy mlp:FILE`` (checked against the RLModule's own mean action);
- ``eval.json``: the deterministic evaluation of that file after training (the episodes of
  ``synergrasp rollout --seed --eval-seed --episodes --eval-episodes``, as ``synergrasp.train``);
- ``run.json``: the arguments, the versions, the training time and env steps/s.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from .. import train as train_mod
from .._mlp_format import MlpActor
from .._outputs import OutputError, check_folder

__all__ = ["actor_from_rl_module", "build_config", "build_parser", "main", "make_env", "run"]

#: The name under which the env is registered with RLlib (gymnasium's id of the same env).
ENV_NAME = "synergrasp/Grasp-v1"
#: Largest difference between the exported file's actions and the RLModule's that is accepted.
TOLERANCE = 1e-5


def make_env(env_config: Any) -> Any:
    """The env creator RLlib calls inside each env runner: ``GraspEnv(**env_config)``.

    ``env_config`` is RLlib's ``EnvContext`` (a dict of the ``EnvConfig`` keywords, with the
    runner's index as attributes); ``synergrasp`` is imported here, in the runner's process.
    """
    import synergrasp

    return synergrasp.GraspEnv(**dict(env_config))


def _positive(text: str) -> int:
    v = train_mod._int(text)
    if v <= 0:
        raise argparse.ArgumentTypeError(f"must be positive; got {text!r}")
    return v


def _non_negative(text: str) -> int:
    v = train_mod._int(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more; got {text!r}")
    return v


def build_parser() -> argparse.ArgumentParser:
    """The command line of ``python -m synergrasp.experiments.rllib``."""
    p = argparse.ArgumentParser(
        prog="python -m synergrasp.experiments.rllib",
        description=(
            "Train PPO with Ray RLlib's env runners on synergrasp environments (a local Ray instance, or a cluster "
            "with --address), checkpoint it, export the actor for `synergrasp rollout --policy mlp:FILE` and "
            "evaluate it deterministically. See the module docstring "
            "(python -c 'import synergrasp.experiments.rllib as m; help(m)') for the files written into --out."
        ),
        formatter_class=train_mod._HelpFormatter,
    )
    run = p.add_argument_group("run")
    run.add_argument("--iterations", type=_positive, default=10, help="PPO training iterations (each samples --train-batch env steps)")
    run.add_argument("--seed", type=int, default=0, help="seed of torch/numpy and of the env runners (runner i resets first with seed + i)")
    run.add_argument("--out", type=Path, required=True, help="output folder (created; a non-empty one only with --force)")
    run.add_argument("--force", action="store_true", help="write into a non-empty --out (its files of the same names are replaced)")
    run.add_argument("--env-runners", type=_non_negative, default=2, help="RLlib env runners (Ray actors, one CPU each); 0 samples in the driver")
    run.add_argument("--envs-per-runner", type=_positive, default=1, help="environments each env runner steps (a gymnasium vector env)")
    run.add_argument(
        "--address",
        default=None,
        help="a running Ray cluster to join (`auto`, or HOST:6379 of `ray start --head`); unset: start a local Ray instance and shut it down at the end",
    )
    run.add_argument("--num-cpus", type=_positive, default=None, help="local Ray instance only: logical CPUs it offers (unset: enough for the driver and the runners, at least the machine's cores)")
    run.add_argument("--checkpoint-every", type=_non_negative, default=0, help="also checkpoint every N iterations (0: only after the last)")
    run.add_argument("--restore", type=Path, default=None, metavar="DIR", help="continue from this RLlib checkpoint (OUT/checkpoints/iter_NNNN of an earlier run with the same model and env)")
    run.add_argument("--no-export", action="store_true", help="do not write OUT/policy.safetensors (nor evaluate)")
    run.add_argument("--no-progress", action="store_true", help="no per-iteration progress line on stderr")

    train_mod.add_env_arguments(p)

    hp = p.add_argument_group("PPO hyperparameters (RLlib's names)")
    hp.add_argument("--train-batch", type=_positive, default=2048, help="env steps sampled per iteration (train_batch_size_per_learner), split evenly over the runners' environments")
    hp.add_argument("--minibatch-size", type=_positive, default=256, help="minibatch size of the SGD passes")
    hp.add_argument("--num-epochs", type=_positive, default=10, help="passes over each iteration's batch")
    hp.add_argument("--lr", type=float, default=3e-4, help="Adam learning rate")
    hp.add_argument("--gamma", type=float, default=0.99, help="discount factor (an episode is 46 steps)")
    hp.add_argument("--lambda", dest="lambda_", type=float, default=0.95, help="GAE lambda")
    hp.add_argument("--clip-param", type=float, default=0.2, help="PPO clip range")
    hp.add_argument("--entropy-coeff", type=float, default=0.0, help="entropy coefficient")
    hp.add_argument("--net-arch", type=train_mod._net_arch, default=[64, 64], help="hidden layer widths of the actor (and of the separate critic), comma-separated")
    hp.add_argument("--activation", choices=("tanh", "relu"), default="tanh", help="activation of the hidden layers")

    ev = p.add_argument_group("evaluation (of the exported policy.safetensors; deterministic actions)")
    ev.add_argument("--eval-episodes", type=_non_negative, default=100, help="episodes; 0: no evaluation")
    ev.add_argument("--eval-seed", type=int, default=1_000_000, help="episode e is reset with seed eval-seed + e (as `synergrasp rollout --seed S --episodes N`)")
    ev.add_argument("--eval-batch", type=_positive, default=16, help="evaluation episodes run side by side in one make_vec")
    return p


def build_config(args: argparse.Namespace, env_kwargs: dict[str, Any]) -> Any:
    """The ``PPOConfig`` of the command line (RLlib's new API stack)."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig

    from ._rllib_callbacks import EpisodeLog

    return (
        PPOConfig()
        .environment(ENV_NAME, env_config=env_kwargs)
        .env_runners(num_env_runners=args.env_runners, num_envs_per_env_runner=args.envs_per_runner, rollout_fragment_length="auto")
        .learners(num_learners=0)
        .training(
            train_batch_size_per_learner=args.train_batch,
            minibatch_size=min(args.minibatch_size, args.train_batch),
            num_epochs=args.num_epochs,
            lr=args.lr,
            gamma=args.gamma,
            lambda_=args.lambda_,
            clip_param=args.clip_param,
            entropy_coeff=args.entropy_coeff,
        )
        .rl_module(
            model_config=DefaultModelConfig(
                fcnet_hiddens=list(args.net_arch),
                fcnet_activation=args.activation,
                head_fcnet_hiddens=[],
                vf_share_layers=False,
            )
        )
        .callbacks(EpisodeLog)
        .debugging(seed=args.seed)
    )


# ---------------------------------------------------------------------------------------------
# export


def _mlp_layers(module: Any, where: str) -> list[Any]:
    """The leaf modules of ``module`` in order, refusing anything but Linear, Tanh and ReLU."""
    from torch import nn

    leaves = [m for m in module.modules() if not list(m.children())]
    for m in leaves:
        if not isinstance(m, (nn.Linear, nn.Tanh, nn.ReLU)):
            raise ValueError(f"{where} has a {type(m).__name__} layer; the synergrasp-mlp-v1 format has only Linear layers with Tanh or ReLU")
    return leaves


def actor_from_rl_module(module: Any, action_dim: int) -> MlpActor:
    """The deterministic actor (the Gaussian's mean) of RLlib's default PPO ``RLModule``.

    The actor encoder's hidden layers (Linear + activation each) become ``mlp.{i}``; the first
    ``action_dim`` rows of the pi head's linear layer (the mean; the other rows are the log
    standard deviation) become ``action``.

    Raises:
        ValueError: the module is not such an MLP (the message says what differs).
    """
    from torch import nn

    encoder = module.encoder
    actor_encoder = getattr(encoder, "actor_encoder", None) or getattr(encoder, "encoder", None)
    if actor_encoder is None:
        raise ValueError(f"the RLModule's encoder {type(encoder).__name__} has no actor encoder")
    leaves = _mlp_layers(actor_encoder, "the actor encoder") + _mlp_layers(module.pi, "the pi head")
    layers: list[tuple[np.ndarray, np.ndarray]] = []
    activations: set[str] = set()
    i = 0
    while i < len(leaves):
        m = leaves[i]
        if not isinstance(m, nn.Linear) or m.bias is None:
            raise ValueError(f"layer {i} is {type(m).__name__} (bias {getattr(m, 'bias', None) is not None}); expected a Linear layer with bias")
        w = m.weight.detach().cpu().numpy().astype(np.float32)
        b = m.bias.detach().cpu().numpy().astype(np.float32)
        nxt = leaves[i + 1] if i + 1 < len(leaves) else None
        if nxt is None:
            if w.shape[0] not in (action_dim, 2 * action_dim):
                raise ValueError(f"the pi head has {w.shape[0]} outputs; expected {action_dim} (mean) or {2 * action_dim} (mean, log std)")
            action = (w[:action_dim].copy(), b[:action_dim].copy())
            break
        if not isinstance(nxt, (nn.Tanh, nn.ReLU)):
            raise ValueError(f"layer {i} (Linear) is followed by {type(nxt).__name__}; the format needs Tanh or ReLU after every hidden layer")
        activations.add("tanh" if isinstance(nxt, nn.Tanh) else "relu")
        layers.append((w, b))
        i += 2
    else:
        raise ValueError("the pi head ends with an activation; the format's output layer is linear")
    if len(activations) > 1:
        raise ValueError("the hidden layers mix Tanh and ReLU; the format has one activation")
    return MlpActor(layers=layers, action=action, activation=activations.pop() if activations else "tanh")


def _module_actions(module: Any, obs: np.ndarray, action_dim: int) -> np.ndarray:
    """The RLModule's deterministic actions: the mean of its Gaussian, clipped to [-1, 1]."""
    import torch
    from ray.rllib.core.columns import Columns

    with torch.no_grad():
        out = module.forward_inference({Columns.OBS: torch.as_tensor(obs, dtype=torch.float32)})
    mean = out[Columns.ACTION_DIST_INPUTS][:, :action_dim].cpu().numpy()
    return np.clip(mean, -1.0, 1.0)


def export_module(module: Any, obs_dim: int, action_dim: int, out_path: Path, env_config: dict[str, Any]) -> dict[str, Any]:
    """Writes the RLModule's actor to ``out_path`` and checks the file against the module."""
    actor = actor_from_rl_module(module, action_dim)
    if actor.obs_dim != obs_dim:
        raise ValueError(f"the actor takes {actor.obs_dim} inputs; the environment's observation has {obs_dim}")
    actor.extra_metadata.update(
        {"source": "ray.rllib PPO", "policy_class": type(module).__name__, "obs_dim": str(obs_dim), "action_dim": str(action_dim), "env_config": json.dumps(env_config)}
    )
    actor.save(out_path)
    back = MlpActor.load(out_path)
    obs = np.random.default_rng(0).uniform(-1.0, 1.0, (256, obs_dim)).astype(np.float32)
    diff = float(np.max(np.abs(back.predict(obs) - _module_actions(module, obs, action_dim))))
    if not diff <= TOLERANCE:
        raise ValueError(f"export self-check failed: the file's actions differ from the RLModule's by {diff:.3g} (> {TOLERANCE})")
    return {"out": str(out_path), "obs_dim": obs_dim, "action_dim": action_dim, "hidden": [int(w.shape[0]) for w, _ in back.layers], "activation": back.activation, "max_abs_diff": diff}


class _FileModel:
    """``predict(obs, deterministic=True)`` of an exported file, for :func:`synergrasp.train.evaluate`."""

    def __init__(self, path: Path) -> None:
        self.actor = MlpActor.load(path)

    def predict(self, obs: np.ndarray, deterministic: bool = True) -> tuple[np.ndarray, None]:
        return self.actor.predict(obs), None


# ---------------------------------------------------------------------------------------------
# training


def _init_ray(args: argparse.Namespace) -> bool:
    """Connects to ``--address`` or starts a local instance; returns whether it is local."""
    import ray

    if args.address:
        ray.init(address=args.address, log_to_driver=False)
        return False
    # RLlib reserves one CPU for the driver (its local learner) and one per env runner: a local
    # instance offers at least that many logical CPUs, so the runners start on a 2-core machine.
    cpus = args.num_cpus or max(os.cpu_count() or 1, args.env_runners + 1)
    ray.init(num_cpus=cpus, include_dashboard=False, log_to_driver=False)
    return True


def _summary(iteration: int, result: dict[str, Any], rows: list[tuple[int, float, int, bool]], seconds: float) -> dict[str, Any]:
    runners = result.get("env_runners", {})
    per_runner: dict[str, int] = {}
    for r, *_ in rows:
        per_runner[str(r)] = per_runner.get(str(r), 0) + 1
    returns = [ret for _, ret, _, _ in rows]
    steps = int(runners.get("num_env_steps_sampled", 0))
    return {
        "iteration": iteration,
        "env_steps": steps,
        "env_steps_lifetime": int(runners.get("num_env_steps_sampled_lifetime", 0)),
        "episodes": len(rows),
        "episodes_per_runner": dict(sorted(per_runner.items(), key=lambda kv: int(kv[0]))),
        "return_mean": float(np.mean(returns)) if returns else None,
        "return_min": float(np.min(returns)) if returns else None,
        "return_max": float(np.max(returns)) if returns else None,
        "hold_rate": float(np.mean([ok for *_, ok in rows])) if rows else None,
        "iteration_seconds": seconds,
        "env_steps_per_s": steps / seconds if seconds > 0 else None,
    }


def run(args: argparse.Namespace) -> dict[str, Any]:
    """Runs the command (parsed ``args``); returns ``run.json``'s content."""
    import synergrasp

    out: Path = args.out
    kwargs = train_mod.env_kwargs(args)
    probe = synergrasp.GraspEnv(**kwargs)  # a bad EnvConfig fails here, before Ray is imported
    config_full = probe.config
    obs_dim, action_dim = int(probe.observation_space.shape[0]), int(probe.action_space.shape[0])
    probe.close()
    if args.restore is not None and not args.restore.is_dir():
        raise SystemExit(f"--restore {args.restore}: no such checkpoint folder")
    try:
        import ray
        import ray.rllib  # noqa: F401
        from ray import tune
    except ImportError as e:
        raise SystemExit(f"python -m synergrasp.experiments.rllib: Ray RLlib is not installed ({e}); pip install 'ray[rllib]' (scripts/requirements.txt pins it)") from None
    import torch

    from ._rllib_callbacks import EPISODES_KEY

    out.mkdir(parents=True, exist_ok=True)
    (out / "env_config.json").write_text(json.dumps(config_full, indent=2) + "\n")
    torch.set_num_threads(1)

    local = _init_ray(args)
    tune.register_env(ENV_NAME, make_env)
    try:
        algo = build_config(args, kwargs).build_algo()
        if args.restore is not None:
            algo.restore_from_path(str(args.restore.resolve()))
        print(
            f"[rllib] PPO on {args.env_runners} env runner(s) x {args.envs_per_runner} synergrasp env(s) "
            f"({', '.join(f'{k}={v}' for k, v in kwargs.items())}), {args.iterations} iterations of {args.train_batch} steps, "
            f"seed {args.seed}, Ray {'local' if local else 'at ' + args.address}; writing {out}",
            file=sys.stderr,
        )
        progress = open(out / "progress.jsonl", "w")
        episodes = open(out / "episodes.csv", "w", newline="")
        writer = csv.writer(episodes)
        writer.writerow(["iteration", "runner", "return", "length", "is_success"])
        total_steps = 0
        t0 = time.perf_counter()
        checkpoint = None
        # after --restore the iterations (and checkpoint names) continue the checkpoint's count
        first = int(algo.iteration)
        for it in range(first + 1, first + args.iterations + 1):
            t = time.perf_counter()
            result = algo.train()
            rows = [tuple(r) for r in result.get("env_runners", {}).get(EPISODES_KEY, [])]
            summary = _summary(it, result, rows, time.perf_counter() - t)
            total_steps += summary["env_steps"]
            for runner, ret, length, ok in rows:
                writer.writerow([it, runner, f"{ret:.6g}", length, int(ok)])
            episodes.flush()
            progress.write(json.dumps(summary) + "\n")
            progress.flush()
            if not args.no_progress:
                ret = "-" if summary["return_mean"] is None else f"{summary['return_mean']:.2f}"
                hold = "-" if summary["hold_rate"] is None else f"{100 * summary['hold_rate']:.0f}%"
                print(
                    f"[rllib] iteration {it}/{first + args.iterations}: {summary['env_steps']:,} steps ({summary['env_steps_per_s']:.0f} steps/s), "
                    f"{summary['episodes']} episodes (per runner {summary['episodes_per_runner']}), return {ret}, hold {hold}",
                    file=sys.stderr,
                    flush=True,
                )
            if it == first + args.iterations or (args.checkpoint_every and it % args.checkpoint_every == 0):
                checkpoint = out / "checkpoints" / f"iter_{it:04d}"
                algo.save_to_path(str(checkpoint.resolve()))
        seconds = time.perf_counter() - t0
        progress.close()
        episodes.close()
        module = algo.get_module()
        exported = None
        if not args.no_export:
            summary_export = export_module(module, obs_dim, action_dim, out / "policy.safetensors", config_full)
            exported = out / "policy.safetensors"
            print(f"[rllib] exported the actor to {exported} (self-check max |diff| {summary_export['max_abs_diff']:.1e})", file=sys.stderr)
        algo.stop()
    finally:
        if local:
            ray.shutdown()

    import gymnasium
    import ray.rllib

    info = {
        "command": [Path(sys.executable).name, "-m", "synergrasp.experiments.rllib", *sys.argv[1:]] if __name__ == "__main__" else None,
        "args": {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()},
        "env_kwargs": kwargs,
        "iterations": args.iterations,
        "env_steps": total_steps,
        "train_seconds": seconds,
        "env_steps_per_s": total_steps / seconds if seconds > 0 else None,
        "checkpoint": str(checkpoint),
        "policy": str(exported) if exported else None,
        "versions": {
            "synergrasp": synergrasp.__version__,
            "ray": ray.__version__,
            "gymnasium": gymnasium.__version__,
            "torch": torch.__version__,
            "numpy": np.__version__,
            "python": platform.python_version(),
        },
    }
    (out / "run.json").write_text(json.dumps(info, indent=2) + "\n")
    print(f"[rllib] {total_steps:,} env steps in {seconds:.1f} s ({info['env_steps_per_s']:.0f} steps/s); checkpoint {checkpoint}", file=sys.stderr)

    if exported is not None and args.eval_episodes > 0:
        result = train_mod.evaluate(_FileModel(exported), kwargs, args.eval_episodes, args.eval_seed, None, args.eval_batch)
        result["rollout_command"] = (
            f"synergrasp rollout --policy mlp:{exported} --config {out / 'env_config.json'} --episodes {args.eval_episodes} --seed {args.eval_seed} --json"
        )
        (out / "eval.json").write_text(json.dumps(result, indent=2) + "\n")
        print(
            f"[rllib] evaluation of {exported} ({args.eval_episodes} episodes from seed {args.eval_seed}, deterministic): "
            f"hold rate {100 * result['success_rate']:.1f}%, mean return {result['mean_return']:.3f}",
            file=sys.stderr,
        )
        info["eval"] = {k: result[k] for k in ("success_rate", "mean_return", "mean_length")}
    return info


def main(argv: list[str] | None = None) -> int:
    """The command line (see ``--help``); returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        check_folder("--out", args.out, args.force)
    except OutputError as e:
        print(f"python -m synergrasp.experiments.rllib: {e}", file=sys.stderr)
        return 2
    try:
        run(args)
    except (TypeError, ValueError) as e:  # a bad EnvConfig keyword or value, an unexportable model
        print(f"python -m synergrasp.experiments.rllib: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
