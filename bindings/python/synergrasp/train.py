"""Train a stable-baselines3 agent on the synergrasp environment.

Usage::

    python -m synergrasp.train --algo PPO --action-type dynamic --grasp-type tripod \\
        --timesteps 150000 --seed 0 --out results/train_tripod

What it writes into ``--out``:

- ``model.zip``: the SB3 model (``PPO.load``); ``vecnormalize.pkl`` with ``--normalize``;
- ``policy.safetensors``: the deterministic actor for ``synergrasp rollout --policy mlp:FILE``
  (PPO and A2C; ``python -m synergrasp.export`` writes the same file);
- ``env_config.json``: the environment's full ``EnvConfig`` (``synergrasp rollout --config``);
- ``episodes.csv``: one row per finished training episode: ``timestep, env, return, length,
  is_success`` (the raw reward, before any ``VecNormalize``);
- ``logs/``: SB3's logger: ``progress.csv`` and TensorBoard event files (``tensorboard --logdir
  DIR/logs``; the ``tensorboard`` package is needed for those, else only the CSV is written);
- ``eval.json``: the deterministic evaluation after training: ``--eval-episodes`` episodes, episode
  e reset with seed ``--eval-seed`` + e (the episodes of ``synergrasp rollout --seed S
  --episodes N``), ``success_rate`` (held to the end), ``mean_return``, ``mean_length``, per
  episode figures, and the training speed;
- ``run.json``: the command's arguments, the versions, the training time and timesteps/s.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import platform
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from ._outputs import OutputError, check_folder

__all__ = ["build_parser", "env_kwargs", "evaluate", "main", "train"]

ALGOS = ("PPO", "A2C", "SAC", "TD3")
#: Algorithms whose policy ``python -m synergrasp.export`` can write (an ``ActorCriticPolicy``).
EXPORTABLE = ("PPO", "A2C")


def _int(text: str) -> int:
    """An integer that may be written 100_000, 100k or 1e5."""
    t = text.strip().lower().replace("_", "").replace(",", "")
    scale = 1
    if t.endswith("k"):
        t, scale = t[:-1], 1000
    elif t.endswith("m"):
        t, scale = t[:-1], 1_000_000
    try:
        v = float(t) * scale
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if v != int(v):
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}")
    return int(v)


def _net_arch(text: str) -> list[int]:
    try:
        sizes = [int(s) for s in text.split(",") if s.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"--net-arch takes comma-separated layer widths such as 64,64; got {text!r}") from None
    if any(s <= 0 for s in sizes):
        raise argparse.ArgumentTypeError(f"layer widths must be positive; got {text!r}")
    return sizes


class _HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Shows the default of options that have a meaningful one (not None, not a flag's False)."""

    def _get_help_string(self, action: argparse.Action) -> str:
        if action.default in (None, False) or action.default is argparse.SUPPRESS:
            return action.help or ""
        return super()._get_help_string(action)


def add_env_arguments(p: argparse.ArgumentParser) -> argparse._ArgumentGroup:
    """Adds the environment's options (the EnvConfig fields that :func:`env_kwargs` reads) to
    ``p`` as a group, and returns the group for further options."""
    env = p.add_argument_group("environment (EnvConfig fields; unset: the environment's defaults)")
    env.add_argument("--action-type", choices=("dynamic", "static", "raw"), default="dynamic", help="the action space: dynamic synergies (LSTM decoder), static synergies (PCA), or the 18 raw forces")
    env.add_argument("--action-mode", choices=("absolute", "residual"), default=None, help="absolute synergy coordinates, or offsets around the grasp type's human-like mean E_g(t) (unset: the environment's default, absolute)")
    env.add_argument("--synergies", type=int, default=None, help="number of static synergies k (action_type static; unset: 8)")
    env.add_argument("--reward", choices=("v1", "v0"), default=None, help="the reward: v1, the scale-free grasp quality with a success bonus, or v0, the first release's (unset: the environment's default, v1)")
    env.add_argument("--grasp-type", default=None, help="train on this grasp type only (e.g. tripod, palmar_pinch; unset: all analysed types)")
    env.add_argument("--object", default=None, help="train on this object only (unset: the objects of the grasp types)")
    env.add_argument(
        "--env-config",
        default=None,
        metavar="JSON",
        help="further EnvConfig fields as a JSON object, inline or a file name (e.g. '{\"frame_skip\": 10}'); the options above override it",
    )
    return env


def build_parser() -> argparse.ArgumentParser:
    """The command line of ``python -m synergrasp.train``."""
    p = argparse.ArgumentParser(
        prog="python -m synergrasp.train",
        description=(
            "Train a stable-baselines3 agent (MlpPolicy) on synergrasp environments stepped in one batch from Rust "
            "(synergrasp.make_vec), then evaluate it deterministically and save it. See the module docstring "
            "(python -c 'import synergrasp.train; help(synergrasp.train)') for the files written into --out."
        ),
        formatter_class=_HelpFormatter,
    )
    run = p.add_argument_group("run")
    run.add_argument("--algo", choices=ALGOS, default="PPO", type=str.upper, help="the SB3 algorithm; PPO and A2C can be exported to the Rust Mlp policy")
    run.add_argument("--timesteps", type=_int, default=100_000, help="environment steps to train for (all environments together; 100k and 1e5 work)")
    run.add_argument("--seed", type=int, default=0, help="seed of the model (torch, numpy) and of the training environments (env i gets seed + i)")
    run.add_argument("--out", type=Path, required=True, help="output folder (created; a non-empty one only with --force)")
    run.add_argument("--force", action="store_true", help="write into a non-empty --out (its files of the same names are replaced)")
    run.add_argument("--num-envs", type=int, default=4, help="environments stepped together in one call into Rust (rayon in parallel)")
    run.add_argument("--threads", type=int, default=1, help="torch threads (torch.set_num_threads); 1 is fastest for these small networks")
    run.add_argument("--device", default="cpu", help="torch device of the networks")
    run.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    run.add_argument("--verbose", action="store_true", help="also print SB3's log tables to stdout")
    run.add_argument(
        "--log-formats",
        default="csv,tensorboard",
        help="SB3 logger formats into OUT/logs (comma-separated: csv, tensorboard, log, json, stdout); tensorboard is skipped with a warning when the tensorboard package is missing",
    )
    run.add_argument("--no-export", action="store_true", help="do not write OUT/policy.safetensors after training")

    env = add_env_arguments(p)
    env.add_argument(
        "--normalize",
        action="store_true",
        help="wrap the training environments in SB3's VecNormalize (observations, and rewards unless --no-normalize-reward); saved as OUT/vecnormalize.pkl and exported with the policy",
    )
    env.add_argument("--normalize-reward", action=argparse.BooleanOptionalAction, default=True, help="with --normalize: also normalise the rewards (training only)")

    hp = p.add_argument_group("hyperparameters (SB3's names; PPO/A2C: n-steps, batch-size, n-epochs, gae-lambda, ent-coef, clip-range, log-std-init; SAC/TD3: buffer-size, learning-starts)")
    hp.add_argument("--learning-rate", type=float, default=3e-4, help="Adam learning rate")
    hp.add_argument("--gamma", type=float, default=0.99, help="discount factor (an episode is 46 steps)")
    hp.add_argument("--n-steps", type=int, default=256, help="PPO/A2C: steps per environment per update (the rollout is n-steps x num-envs)")
    hp.add_argument("--batch-size", type=int, default=256, help="minibatch size (PPO, SAC, TD3)")
    hp.add_argument("--n-epochs", type=int, default=10, help="PPO: passes over each rollout")
    hp.add_argument("--gae-lambda", type=float, default=0.95, help="PPO/A2C: GAE lambda")
    hp.add_argument("--ent-coef", type=float, default=0.0, help="PPO/A2C: entropy coefficient")
    hp.add_argument("--clip-range", type=float, default=0.2, help="PPO: clip range")
    hp.add_argument("--log-std-init", type=float, default=0.0, help="PPO/A2C: initial log standard deviation of the Gaussian policy")
    hp.add_argument("--net-arch", type=_net_arch, default=[64, 64], help="hidden layer widths of the actor (and of the critic), comma-separated")
    hp.add_argument("--activation", choices=("tanh", "relu"), default="tanh", help="activation of the hidden layers")
    hp.add_argument("--buffer-size", type=_int, default=200_000, help="SAC/TD3: replay buffer size")
    hp.add_argument("--learning-starts", type=_int, default=1000, help="SAC/TD3: steps of random actions before learning")

    ev = p.add_argument_group("evaluation (after training; deterministic actions)")
    ev.add_argument("--eval-episodes", type=int, default=100, help="episodes; 0: no evaluation")
    ev.add_argument("--eval-seed", type=int, default=1_000_000, help="episode e is reset with seed eval-seed + e (as `synergrasp rollout --seed S --episodes N`)")
    ev.add_argument("--eval-batch", type=int, default=16, help="evaluation episodes run side by side in one VecEnv")
    return p


def env_kwargs(args: argparse.Namespace) -> dict[str, Any]:
    """The ``EnvConfig`` keywords of the command line (``--env-config`` overridden by the flags)."""
    kwargs: dict[str, Any] = {}
    if args.env_config:
        text = args.env_config
        if not text.lstrip().startswith("{"):
            text = Path(text).read_text()
        extra = json.loads(text)
        if not isinstance(extra, dict):
            raise SystemExit(f"--env-config must be a JSON object; got {type(extra).__name__}")
        kwargs.update(extra)
    kwargs["action_type"] = args.action_type
    for key in ("action_mode", "synergies", "reward", "grasp_type", "object"):
        value = getattr(args, key)
        if value is not None:
            kwargs[key] = value
    if "grasp_type" in kwargs:
        kwargs.pop("grasp_types", None)
    if "object" in kwargs:
        kwargs.pop("objects", None)
    return kwargs


# ---------------------------------------------------------------------------------------------
# callbacks


def _callbacks(total: int, csv_path: Path, progress: bool) -> list[Any]:
    from stable_baselines3.common.callbacks import BaseCallback

    class EpisodeCsv(BaseCallback):
        """Writes one CSV row per finished episode (VecMonitor's raw return and length)."""

        def __init__(self) -> None:
            super().__init__()
            self.recent: list[tuple[float, bool]] = []

        def _on_training_start(self) -> None:
            self.file = open(csv_path, "w", newline="")
            self.writer = csv.writer(self.file)
            self.writer.writerow(["timestep", "env", "return", "length", "is_success"])

        def _on_step(self) -> bool:
            dones = self.locals.get("dones")
            infos = self.locals.get("infos")
            if dones is None or infos is None:
                return True
            for i in np.flatnonzero(dones):
                ep = infos[i].get("episode")
                if ep is None:
                    continue
                ok = bool(infos[i].get("is_success", False))
                self.writer.writerow([self.num_timesteps, int(i), f"{float(ep['r']):.6g}", int(ep["l"]), int(ok)])
                self.recent.append((float(ep["r"]), ok))
            del self.recent[:-100]
            return True

        def _on_rollout_end(self) -> None:
            self.file.flush()  # (SB3 logs rollout/success_rate from the infos' is_success itself)

        def _on_training_end(self) -> None:
            self.file.close()

    class Progress(BaseCallback):
        """A one-line progress bar on stderr (redrawn in a terminal, a line every 10 % otherwise)."""

        def __init__(self, episodes: EpisodeCsv) -> None:
            super().__init__()
            self.episodes = episodes
            self.tty = sys.stderr.isatty()

        def _on_training_start(self) -> None:
            self.start = time.perf_counter()
            self.first = self.model.num_timesteps
            self.last_draw = 0.0
            self.last_decile = -1

        def _line(self) -> str:
            done = self.model.num_timesteps - self.first
            frac = min(1.0, done / max(1, total))
            elapsed = time.perf_counter() - self.start
            rate = done / elapsed if elapsed > 0 else 0.0
            eta = (total - done) / rate if rate > 0 else math.inf
            bar = "#" * int(30 * frac) + "-" * (30 - int(30 * frac))
            eta_s = "?" if math.isinf(eta) else f"{int(eta) // 60}m{int(eta) % 60:02d}s"
            line = f"[{bar}] {done:,}/{total:,} ({100 * frac:.0f}%) {rate:.0f} steps/s eta {eta_s}"
            if self.episodes.recent:
                r = self.episodes.recent[-20:]
                line += f" | last {len(r)} episodes: return {np.mean([x for x, _ in r]):.2f}, hold {100 * np.mean([ok for _, ok in r]):.0f}%"
            return line

        def _on_step(self) -> bool:
            now = time.perf_counter()
            if self.tty:
                if now - self.last_draw > 0.5:
                    self.last_draw = now
                    sys.stderr.write("\r" + self._line() + "\033[K")
                    sys.stderr.flush()
            else:
                decile = int(10 * (self.model.num_timesteps - self.first) / max(1, total))
                if decile != self.last_decile:
                    self.last_decile = decile
                    print(self._line(), file=sys.stderr, flush=True)
            return True

        def _on_training_end(self) -> None:
            if self.tty:
                sys.stderr.write("\r" + self._line() + "\033[K\n")
            elif self.last_decile < 10:
                print(self._line(), file=sys.stderr)
            sys.stderr.flush()

    episodes = EpisodeCsv()
    return [episodes, Progress(episodes)] if progress else [episodes]


# ---------------------------------------------------------------------------------------------
# evaluation


def evaluate(model: Any, kwargs: dict[str, Any], episodes: int, seed: int, vecnormalize: Any = None, batch: int = 16) -> dict[str, Any]:
    """Deterministic evaluation: ``episodes`` episodes, episode e reset with seed ``seed + e``.

    The episodes are those of ``synergrasp rollout --seed seed --episodes episodes`` (a
    ``make_vec(n, seed=s)`` environment i starts with the reset of seed s + i), run ``batch`` at a
    time; each environment's first episode counts.

    Args:
        model: an SB3 model (``model.predict(obs, deterministic=True)``).
        kwargs: the ``EnvConfig`` keywords.
        episodes: number of episodes.
        seed: seed of the first episode.
        vecnormalize: the training ``VecNormalize`` (its ``normalize_obs`` is applied to the
            observations before ``predict``), or None.
        batch: environments stepped together.

    Returns:
        ``success_rate``, ``mean_return``, ``mean_length``, ``mean_final_epsilon``, and the
        per-episode lists ``returns``, ``lengths``, ``successes``, ``final_displacements`` (m, the
        object's distance from its place in the palm at the lift's start, at the last step: a
        hold stays within the protocol's 1 cm), ``seeds``.
    """
    import synergrasp

    returns: list[float] = []
    lengths: list[int] = []
    successes: list[bool] = []
    final_eps: list[float] = []
    final_disp: list[float] = []
    start = time.perf_counter()
    for first in range(0, episodes, batch):
        n = min(batch, episodes - first)
        venv = synergrasp.make_vec(n, seed=seed + first, **kwargs)
        obs = venv.reset()
        ret = np.zeros(n)
        length = np.zeros(n, dtype=int)
        ended = np.zeros(n, dtype=bool)
        ok = np.zeros(n, dtype=bool)
        eps = np.zeros(n)
        disp = np.zeros(n)
        while not ended.all():
            x = vecnormalize.normalize_obs(obs) if vecnormalize is not None else obs
            action, _ = model.predict(x, deterministic=True)
            obs, rewards, dones, infos = venv.step(action)
            live = ~ended
            ret[live] += rewards[live]
            length[live] += 1
            for i in np.flatnonzero(dones & live):
                ok[i] = bool(infos[i]["is_success"])
                eps[i] = float(infos[i]["epsilon"])
                disp[i] = float(infos[i]["displacement_m"])
            ended |= dones
        venv.close()
        returns += ret.tolist()
        lengths += length.tolist()
        successes += ok.tolist()
        final_eps += eps.tolist()
        final_disp += disp.tolist()
    seconds = time.perf_counter() - start
    return {
        "episodes": episodes,
        "seed": seed,
        "deterministic": True,
        "success_rate": float(np.mean(successes)) if successes else float("nan"),
        "mean_return": float(np.mean(returns)) if returns else float("nan"),
        "mean_length": float(np.mean(lengths)) if lengths else float("nan"),
        "mean_final_epsilon": float(np.mean(final_eps)) if final_eps else float("nan"),
        "seconds": seconds,
        "seeds": [seed + e for e in range(episodes)],
        "returns": returns,
        "lengths": lengths,
        "successes": successes,
        "final_displacements": final_disp,
    }


# ---------------------------------------------------------------------------------------------
# training


def _logger(folder: Path, formats: str) -> tuple[Any, list[str]]:
    from stable_baselines3.common.logger import configure

    wanted = [f.strip() for f in formats.split(",") if f.strip()]
    if "tensorboard" in wanted:
        try:
            import tensorboard  # noqa: F401
            from torch.utils.tensorboard import SummaryWriter  # noqa: F401
        except ImportError:
            print("[train] the tensorboard package is not installed: no TensorBoard event files (only the other log formats)", file=sys.stderr)
            wanted.remove("tensorboard")
    return configure(str(folder), wanted), wanted


def _make_model(args: argparse.Namespace, venv: Any) -> Any:
    import stable_baselines3 as sb3
    from torch import nn

    act = nn.Tanh if args.activation == "tanh" else nn.ReLU
    common = dict(learning_rate=args.learning_rate, gamma=args.gamma, seed=args.seed, device=args.device, verbose=0)
    if args.algo == "PPO":
        return sb3.PPO(
            "MlpPolicy",
            venv,
            n_steps=args.n_steps,
            batch_size=args.batch_size,
            n_epochs=args.n_epochs,
            gae_lambda=args.gae_lambda,
            ent_coef=args.ent_coef,
            clip_range=args.clip_range,
            policy_kwargs=dict(net_arch=dict(pi=args.net_arch, vf=args.net_arch), activation_fn=act, log_std_init=args.log_std_init),
            **common,
        )
    if args.algo == "A2C":
        return sb3.A2C(
            "MlpPolicy",
            venv,
            n_steps=args.n_steps,
            gae_lambda=args.gae_lambda,
            ent_coef=args.ent_coef,
            policy_kwargs=dict(net_arch=dict(pi=args.net_arch, vf=args.net_arch), activation_fn=act, log_std_init=args.log_std_init),
            **common,
        )
    cls = sb3.SAC if args.algo == "SAC" else sb3.TD3
    return cls(
        "MlpPolicy",
        venv,
        batch_size=args.batch_size,
        buffer_size=args.buffer_size,
        learning_starts=args.learning_starts,
        policy_kwargs=dict(net_arch=args.net_arch, activation_fn=act),
        **common,
    )


def train(args: argparse.Namespace) -> dict[str, Any]:
    """Runs the command (parsed ``args``); returns ``eval.json``'s content (or the run summary)."""
    import stable_baselines3 as sb3
    import torch
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    import synergrasp

    if args.timesteps <= 0 or args.num_envs <= 0 or args.threads <= 0:
        raise SystemExit("--timesteps, --num-envs and --threads must be positive")
    torch.set_num_threads(args.threads)
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    kwargs = env_kwargs(args)

    base = synergrasp.make_vec(args.num_envs, seed=args.seed, **kwargs)
    config = base.get_attr("config", indices=0)[0]
    (out / "env_config.json").write_text(json.dumps(config, indent=2) + "\n")
    venv: Any = VecMonitor(base)
    vecnorm = None
    if args.normalize:
        vecnorm = VecNormalize(venv, norm_obs=True, norm_reward=args.normalize_reward, gamma=args.gamma)
        venv = vecnorm

    model = _make_model(args, venv)
    logger, formats = _logger(out / "logs", args.log_formats + (",stdout" if args.verbose else ""))
    model.set_logger(logger)
    callbacks = _callbacks(args.timesteps, out / "episodes.csv", not args.no_progress)
    print(
        f"[train] {args.algo} on {args.num_envs} x synergrasp ({', '.join(f'{k}={v}' for k, v in kwargs.items())}) for {args.timesteps:,} steps, "
        f"seed {args.seed}, torch threads {args.threads}; writing {out}",
        file=sys.stderr,
    )
    t0 = time.perf_counter()
    model.learn(total_timesteps=args.timesteps, callback=callbacks, progress_bar=False)
    seconds = time.perf_counter() - t0
    model.save(out / "model.zip")
    if vecnorm is not None:
        vecnorm.save(str(out / "vecnormalize.pkl"))
    logger.close()

    run = {
        "command": [Path(sys.executable).name, "-m", "synergrasp.train", *sys.argv[1:]] if __name__ == "__main__" else None,
        "args": {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()},
        "env_kwargs": kwargs,
        "timesteps": int(model.num_timesteps),
        "train_seconds": seconds,
        "timesteps_per_s": model.num_timesteps / seconds,
        "log_formats": formats,
        "versions": {
            "synergrasp": synergrasp.__version__,
            "stable_baselines3": sb3.__version__,
            "torch": torch.__version__,
            "numpy": np.__version__,
            "python": platform.python_version(),
        },
    }
    (out / "run.json").write_text(json.dumps(run, indent=2) + "\n")
    print(f"[train] {model.num_timesteps:,} steps in {seconds:.1f} s ({run['timesteps_per_s']:.0f} timesteps/s); saved {out / 'model.zip'}", file=sys.stderr)

    exported = None
    if not args.no_export and args.algo in EXPORTABLE:
        from .export import export

        summary = export(out / "model.zip", out / "policy.safetensors", out / "vecnormalize.pkl" if vecnorm is not None else None)
        exported = summary["out"]
        print(f"[train] exported the actor to {exported} (self-check max |diff| {summary['max_abs_diff']:.1e})", file=sys.stderr)

    if args.eval_episodes <= 0:
        return run
    if vecnorm is not None:
        vecnorm.training = False
    result = evaluate(model, kwargs, args.eval_episodes, args.eval_seed, vecnorm, args.eval_batch)
    result.update(
        {
            "algo": args.algo,
            "timesteps": int(model.num_timesteps),
            "train_seconds": seconds,
            "timesteps_per_s": run["timesteps_per_s"],
            "env_config": str(out / "env_config.json"),
            "rollout_command": (
                f"synergrasp rollout --policy mlp:{exported} --config {out / 'env_config.json'} --episodes {args.eval_episodes} --seed {args.eval_seed} --json"
                if exported
                else None
            ),
        }
    )
    (out / "eval.json").write_text(json.dumps(result, indent=2) + "\n")
    print(
        f"[train] evaluation ({args.eval_episodes} episodes from seed {args.eval_seed}, deterministic): "
        f"hold rate {100 * result['success_rate']:.1f}%, mean return {result['mean_return']:.3f}, mean length {result['mean_length']:.1f}",
        file=sys.stderr,
    )
    return result


def main(argv: list[str] | None = None) -> int:
    """The command line (see ``--help``); returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        check_folder("--out", args.out, args.force)
    except OutputError as e:
        print(f"python -m synergrasp.train: {e}", file=sys.stderr)
        return 2
    train(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
