"""The RL ablation over action spaces: PPO with the same budget and the same seeds in each.

Usage::

    python -m synergrasp.experiments.ablate --timesteps 20000 --seeds 2 \\
        --spaces raw,static-4,dynamic --grasp-type tripod --out results/rl

Each (space, seed) run is one :func:`synergrasp.train.train` (PPO, torch threads 1) into
``OUT/runs/<space>/seed<s>/`` (its ``episodes.csv``, ``eval.json``, ``model.zip``, ...). A run whose
``run.json`` and ``eval.json`` already hold the same arguments is not trained again (``--force``
retrains). Then it writes:

- ``OUT/curves.png``: episode return and hold rate vs timesteps (episodes.csv binned on a common
  grid of timesteps), the mean over seeds with a band (mean +- 1.96 standard errors with 3 seeds
  or more, min-max with fewer), one line per space;
- ``OUT/curves.csv``: the binned curves (space, seed, timestep, return, hold rate, episodes);
- ``OUT/summary.json``: per space, the seeds' final deterministic evaluations, their mean and
  95 % half-width (1.96 standard errors; null with one seed) and the curves;
- ``OUT/summary.md``: a markdown table (space, seeds, timesteps, final eval hold rate mean +- ci,
  final eval return mean +- ci) and the figure. The figure's link is relative to OUT's parent
  (``rl/curves.png`` for ``--out results/rl``), because ``synergrasp reproduce`` includes
  ``results/rl/summary.md`` in ``results/REPORT.md``.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import shlex
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from .. import train as train_mod
from .._outputs import check_folder

__all__ = ["build_parser", "curves", "main", "parse_space", "run_ablation", "space_args"]

DEFAULT_SPACES = "raw,static-2,static-4,static-8,dynamic"
#: Keys of ``run.json``'s ``args`` that do not change a run's result (compared to decide a skip).
_IGNORED_ARGS = ("out", "force", "no_progress", "verbose", "log_formats")


def parse_space(name: str) -> dict[str, Any]:
    """The ``synergrasp.train`` options of an action-space name.

    ``raw`` (the 18 forces), ``static-K`` (K static synergies, e.g. ``static-4``), ``dynamic`` or
    ``dynamic-8`` (the LSTM decoder of the 8 dynamic synergies).
    """
    n = name.strip().lower()
    if n in ("raw", "raw-18"):
        return {"action_type": "raw", "synergies": None}
    if n in ("dynamic", "dynamic-8"):
        return {"action_type": "dynamic", "synergies": None}
    if n.startswith("static-"):
        try:
            k = int(n.split("-", 1)[1])
        except ValueError:
            k = 0
        if k >= 1:
            return {"action_type": "static", "synergies": k}
    raise argparse.ArgumentTypeError(f"unknown action space {name!r}: use raw, static-K (e.g. static-4) or dynamic")


def _spaces(text: str) -> list[str]:
    names = [s.strip().lower() for s in text.split(",") if s.strip()]
    if not names:
        raise argparse.ArgumentTypeError("--spaces needs at least one space")
    for n in names:
        parse_space(n)
    if len(set(names)) != len(names):
        raise argparse.ArgumentTypeError(f"--spaces lists a space twice: {text!r}")
    return names


def build_parser() -> argparse.ArgumentParser:
    """The command line of ``python -m synergrasp.experiments.ablate``."""
    p = argparse.ArgumentParser(
        prog="python -m synergrasp.experiments.ablate",
        description=(
            "Train PPO (synergrasp.train, torch threads 1) in each action space with the same budget and the same seeds, "
            "then plot the learning curves (mean over seeds with a confidence band) and tabulate the final deterministic "
            "evaluations. Writes OUT/curves.png, OUT/curves.csv, OUT/summary.json, OUT/summary.md and OUT/runs/<space>/seed<s>/. "
            "With --out results/rl, `synergrasp reproduce --out results` includes the table in results/REPORT.md. "
            "Progress goes to stderr."
        ),
        formatter_class=train_mod._HelpFormatter,
    )
    p.add_argument("--timesteps", type=train_mod._int, required=True, help="environment steps per run (all environments together; 20k and 2e4 work)")
    p.add_argument("--seeds", type=int, required=True, help="runs per space: seeds first-seed .. first-seed + seeds - 1, the same in every space")
    p.add_argument("--first-seed", type=int, default=0, help="the first seed")
    p.add_argument("--spaces", type=_spaces, default=DEFAULT_SPACES, help="comma-separated action spaces: raw (18 forces), static-K (K static synergies), dynamic (8 dynamic synergies)")
    p.add_argument("--action-mode", choices=("absolute", "residual"), default=None, help="absolute synergy coordinates or offsets around the grasp type's human-like mean (unset: the environment's default, absolute)")
    p.add_argument("--reward", choices=("v1", "v0"), default=None, help="the environment's reward: v1 (scale-free grasp quality, success bonus) or v0, the first release's, to reproduce its runs (unset: the default, v1)")
    p.add_argument("--grasp-type", default=None, help="train and evaluate on this grasp type only (e.g. tripod; unset: all analysed types)")
    p.add_argument("--num-envs", type=int, default=4, help="environments per run, stepped together in one call into Rust")
    p.add_argument("--eval-episodes", type=int, default=50, help="deterministic evaluation episodes after each run (the same episodes, seeds eval-seed + e, in every run)")
    p.add_argument("--eval-seed", type=int, default=1_000_000, help="seed of the first evaluation episode")
    p.add_argument("--n-steps", type=int, default=256, help="PPO: steps per environment per update")
    p.add_argument("--n-epochs", type=int, default=10, help="PPO: passes over each rollout")
    p.add_argument(
        "--train-args",
        default=None,
        metavar="ARGS",
        help="further options of python -m synergrasp.train for every run, as one string (e.g. '--learning-rate 1e-3 --normalize'); the options above override them",
    )
    p.add_argument("--bins", type=int, default=20, help="points of the learning curves (episodes binned by the timestep at which they ended)")
    p.add_argument("--out", type=Path, required=True, help="output folder (created)")
    p.add_argument("--force", action="store_true", help="retrain runs whose results are already in OUT/runs")
    p.add_argument("--no-progress", action="store_true", help="no per-run progress bar on stderr (the [ablate] lines stay)")
    return p


def space_args(args: argparse.Namespace, space: str, seed: int) -> argparse.Namespace:
    """The parsed ``synergrasp.train`` arguments of one (space, seed) run."""
    sp = parse_space(space)
    argv = shlex.split(args.train_args) if args.train_args else []
    argv += [
        "--algo", "PPO",
        "--timesteps", str(args.timesteps),
        "--seed", str(seed),
        "--num-envs", str(args.num_envs),
        "--threads", "1",
        "--n-steps", str(args.n_steps),
        "--n-epochs", str(args.n_epochs),
        "--eval-episodes", str(args.eval_episodes),
        "--eval-seed", str(args.eval_seed),
        "--action-type", sp["action_type"],
        "--log-formats", "csv",
        "--out", str(run_dir(args.out, space, seed)),
    ]
    if sp["synergies"] is not None:
        argv += ["--synergies", str(sp["synergies"])]
    if args.action_mode is not None:
        argv += ["--action-mode", args.action_mode]
    if args.grasp_type is not None:
        argv += ["--grasp-type", args.grasp_type]
    if getattr(args, "reward", None) is not None:
        argv += ["--reward", args.reward]
    if args.no_progress:
        argv.append("--no-progress")
    targs = train_mod.build_parser().parse_args(argv)
    if targs.algo != "PPO":
        raise SystemExit("--train-args: the ablation trains PPO only (drop --algo)")
    return targs


def run_dir(out: Path, space: str, seed: int) -> Path:
    return out / "runs" / space / f"seed{seed}"


def _comparable(a: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in a.items() if k not in _IGNORED_ARGS}


def _plain_args(targs: argparse.Namespace) -> dict[str, Any]:
    return json.loads(json.dumps({k: (str(v) if isinstance(v, Path) else v) for k, v in vars(targs).items()}))


def _done(folder: Path, targs: argparse.Namespace) -> dict[str, Any] | None:
    """The run's ``eval.json`` when the folder holds a finished run with the same arguments."""
    try:
        run = json.loads((folder / "run.json").read_text())
        result = json.loads((folder / "eval.json").read_text())
    except (OSError, ValueError):
        return None
    if not (folder / "episodes.csv").is_file():
        return None
    if _comparable(run.get("args", {})) != _comparable(_plain_args(targs)):
        return None
    return result


# ---------------------------------------------------------------------------------------------
# curves and statistics


def read_episodes(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``episodes.csv`` of a run: (timestep, return, is_success) arrays."""
    t, r, s = [], [], []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            t.append(int(row["timestep"]))
            r.append(float(row["return"]))
            s.append(float(row["is_success"]))
    return np.asarray(t, dtype=float), np.asarray(r), np.asarray(s)


def curves(path: Path, timesteps: int, bins: int) -> dict[str, list[float]]:
    """A run's learning curve: mean return and hold rate of the episodes that ended in each bin.

    The grid is ``bins`` equal intervals of [0, timesteps]; a curve point is placed at the end of its
    interval. A bin without an episode takes the previous bin's value (NaN before the first).
    """
    t, r, s = read_episodes(path)
    edges = np.linspace(0, timesteps, bins + 1)
    ret = np.full(bins, np.nan)
    hold = np.full(bins, np.nan)
    count = np.zeros(bins, dtype=int)
    idx = np.clip(np.searchsorted(edges, t, side="left") - 1, 0, bins - 1)
    for b in range(bins):
        m = idx == b
        count[b] = int(m.sum())
        if count[b]:
            ret[b], hold[b] = r[m].mean(), s[m].mean()
        elif b:
            ret[b], hold[b] = ret[b - 1], hold[b - 1]
    return {"timestep": edges[1:].tolist(), "return": ret.tolist(), "hold_rate": hold.tolist(), "episodes": count.tolist()}


def mean_ci(values: list[float]) -> tuple[float, float | None]:
    """Mean and the 95 % half-width 1.96 * sd / sqrt(n) (None for fewer than 2 values)."""
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        return float("nan"), None
    if x.size < 2:
        return float(x.mean()), None
    return float(x.mean()), float(1.96 * x.std(ddof=1) / math.sqrt(x.size))


def band(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean over seeds (rows) and the band: +- 1.96 se with 3 seeds or more, else min-max."""
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns (no episode yet) stay NaN
        mean = np.nanmean(rows, axis=0)
        if rows.shape[0] >= 3:
            n = np.sum(~np.isnan(rows), axis=0)
            half = 1.96 * np.nanstd(rows, axis=0, ddof=1) / np.sqrt(n)
            return mean, mean - half, mean + half
        return mean, np.nanmin(rows, axis=0), np.nanmax(rows, axis=0)


def _pm(mean: float, ci: float | None, scale: float = 1.0, digits: int = 2, unit: str = "") -> str:
    if mean is None or not math.isfinite(mean):
        return "-"
    text = f"{scale * mean:.{digits}f}{unit}"
    return text + (f" ± {scale * ci:.{digits}f}{unit}" if ci is not None else " (1 seed)")


# ---------------------------------------------------------------------------------------------
# outputs


def plot(summary: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    k = summary["seeds"]
    for space, s in summary["spaces"].items():
        t = np.asarray(s["curves"]["timestep"])
        for ax, key in zip(axes, ("return", "hold_rate")):
            rows = np.asarray([c[key] for c in s["curves"]["per_seed"]], dtype=float)
            scale = 100.0 if key == "hold_rate" else 1.0
            mean, lo, hi = band(rows * scale)
            (line,) = ax.plot(t, mean, label=space, lw=1.8)
            ax.fill_between(t, lo, hi, color=line.get_color(), alpha=0.2, lw=0)
    what = "mean ± 1.96 se" if k >= 3 else ("min-max" if k == 2 else "1 seed")
    axes[0].set_ylabel("training episode return")
    axes[1].set_ylabel("training hold rate (%)")
    for ax in axes:
        ax.set_xlabel("timesteps")
        ax.grid(alpha=0.3)
    axes[0].legend(title="action space", fontsize=8)
    title = f"PPO learning curves, {k} seed{'s' if k != 1 else ''} per space (band: {what})"
    if summary.get("grasp_type"):
        title += f", grasp type {summary['grasp_type']}"
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def markdown(summary: dict[str, Any], figure_link: str) -> str:
    k = summary["seeds"]
    lines = [
        "### PPO in each action space (python -m synergrasp.experiments.ablate)",
        "",
        f"Command: `{summary['command']}`. PPO (stable-baselines3, MlpPolicy 64x64, torch threads 1), "
        f"{summary['timesteps']:,} timesteps per run on {summary['num_envs']} environments, seeds {summary['seed_list']} in every space; "
        f"grasp type: {summary['grasp_type'] or 'all analysed types'}; action mode: {summary['action_mode'] or 'absolute (default)'}; "
        f"reward: {summary.get('reward') or 'v1 (default)'}. "
        f"Final evaluation: {summary['eval_episodes']} deterministic episodes (seeds {summary['eval_seed']} + e, the same in every run); "
        f"± is the 95 % half-width over seeds (1.96 standard errors{', only indicative with 2 seeds' if k == 2 else ''}).",
        "",
        "| space | seeds | timesteps | final eval hold rate | final eval return | training s / run |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for space, s in summary["spaces"].items():
        lines.append(
            f"| {space} | {len(s['seeds'])} | {s['timesteps']:,} | {_pm(s['hold_rate_mean'], s['hold_rate_ci'], 100, 1, ' %')} | "
            f"{_pm(s['return_mean'], s['return_ci'], 1, 2)} | {s['train_seconds_mean']:.0f} |"
        )
    lines += ["", f"![learning curves]({figure_link})", ""]
    return "\n".join(lines)


def run_ablation(args: argparse.Namespace) -> dict[str, Any]:
    """Runs the command (parsed ``args``); returns ``summary.json``'s content."""
    if args.seeds <= 0 or args.timesteps <= 0 or args.num_envs <= 0 or args.bins <= 0:
        raise SystemExit("--seeds, --timesteps, --num-envs and --bins must be positive")
    if args.eval_episodes <= 0:
        raise SystemExit("--eval-episodes must be positive (the table reports the final evaluation)")
    out: Path = args.out
    # the folder is the ablation's own once it has runs/ (a rerun reuses the finished runs);
    # any other non-empty folder is refused
    check_folder("--out", out, force=(out / "runs").is_dir())
    out.mkdir(parents=True, exist_ok=True)
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    plan = [(space, seed) for space in args.spaces for seed in seeds]
    # parse every run's arguments first: a bad --train-args fails before any training
    targs_of = {(sp, sd): space_args(args, sp, sd) for sp, sd in plan}
    t_start = time.perf_counter()
    results: dict[tuple[str, int], dict[str, Any]] = {}
    for i, (space, seed) in enumerate(plan, 1):
        targs = targs_of[(space, seed)]
        folder = targs.out
        prior = None if args.force else _done(folder, targs)
        elapsed = time.perf_counter() - t_start
        if prior is not None:
            print(f"[ablate] run {i}/{len(plan)}: {space}, seed {seed}: already done in {folder} (--force retrains)", file=sys.stderr, flush=True)
            results[(space, seed)] = prior
            continue
        print(f"[ablate] run {i}/{len(plan)}: {space}, seed {seed}, {args.timesteps:,} timesteps -> {folder} ({elapsed:.0f} s so far)", file=sys.stderr, flush=True)
        results[(space, seed)] = train_mod.train(targs)

    spaces: dict[str, Any] = {}
    curve_rows = []
    for space in args.spaces:
        per_seed = []
        holds, rets, secs, steps = [], [], [], []
        for seed in seeds:
            r = results[(space, seed)]
            c = curves(run_dir(out, space, seed) / "episodes.csv", args.timesteps, args.bins)
            per_seed.append({"seed": seed, **{k: c[k] for k in ("return", "hold_rate", "episodes")}})
            for j, t in enumerate(c["timestep"]):
                curve_rows.append([space, seed, int(round(t)), c["return"][j], c["hold_rate"][j], c["episodes"][j]])
            holds.append(r["success_rate"])
            rets.append(r["mean_return"])
            secs.append(r["train_seconds"])
            steps.append(r["timesteps"])
        hm, hc = mean_ci(holds)
        rm, rc = mean_ci(rets)
        spaces[space] = {
            **{k: v for k, v in parse_space(space).items()},
            "seeds": seeds,
            "timesteps": int(max(steps)),
            "hold_rate_mean": hm,
            "hold_rate_ci": hc,
            "return_mean": rm,
            "return_ci": rc,
            "hold_rates": holds,
            "returns": rets,
            "train_seconds_mean": float(np.mean(secs)),
            "curves": {"timestep": c["timestep"], "per_seed": per_seed},
        }

    command = "python -m synergrasp.experiments.ablate " + " ".join(shlex.quote(a) for a in (getattr(args, "argv", None) or sys.argv[1:]))
    summary = {
        "command": command,
        "algo": "PPO",
        "timesteps": args.timesteps,
        "seeds": len(seeds),
        "seed_list": seeds,
        "num_envs": args.num_envs,
        "grasp_type": args.grasp_type,
        "action_mode": args.action_mode,
        "reward": getattr(args, "reward", None),
        "eval_episodes": args.eval_episodes,
        "eval_seed": args.eval_seed,
        "n_steps": args.n_steps,
        "n_epochs": args.n_epochs,
        "train_args": args.train_args or "",
        "ci": "1.96 * sd / sqrt(seeds) over seeds (null with one seed); curve bands: that with >= 3 seeds, min-max with fewer",
        "wall_seconds": time.perf_counter() - t_start,
        "spaces": spaces,
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    with open(out / "curves.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["space", "seed", "timestep", "return", "hold_rate", "episodes"])
        w.writerows(curve_rows)
    plot(summary, out / "curves.png")
    link = f"{out.resolve().name}/curves.png"
    (out / "summary.md").write_text(markdown(summary, link))
    print(f"[ablate] {len(plan)} runs in {summary['wall_seconds']:.0f} s; wrote {out / 'summary.md'}, {out / 'summary.json'}, {out / 'curves.png'}", file=sys.stderr)
    return summary


def main(argv: list[str] | None = None) -> int:
    """The command line (see ``--help``); returns the exit status."""
    args = build_parser().parse_args(argv)
    args.argv = argv
    run_ablation(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
