"""The RL ablation over action spaces: PPO with the same budget and the same seeds in each.

Usage::

    python -m synergrasp.experiments.ablate --timesteps 20000 --seeds 3 \\
        --spaces raw,static-8,dynamic --action-modes absolute,residual --prior --out results/rl

Each (action mode, space, seed) run is one :func:`synergrasp.train.train` (PPO, torch threads 1)
into ``OUT/runs/<mode>/<space>/seed<s>/`` (its ``episodes.csv``, ``eval.json``, ``model.zip``,
``policy.safetensors`` ...). A run whose ``run.json`` and ``eval.json`` already hold the same
arguments and is newer than the model files it used is not trained again (``--force``
retrains). With ``--prior``, the human prior of each
space (the zero action in residual mode: the grasp type's GMR mean) is evaluated on the same
evaluation episodes into ``OUT/prior/<space>.json``. With ``--rust-bin BIN``, each run's exported
policy is run by ``BIN rollout --policy mlp:...`` on the same episodes, and its outcomes are
compared with Python's (:func:`synergrasp.export.paired_outcomes`) into the run's ``rust.json``.
Then it writes:

- ``OUT/curves.png``: training episode return and hold rate vs timesteps (episodes.csv binned on
  a common grid of timesteps), the mean over seeds with a band (mean +- 1.96 standard errors
  with 3 seeds or more, min-max with fewer), one line per space, one row of panels per action
  mode; the prior's final evaluation as a dashed line of the space's colour;
- ``OUT/curves.csv``: the binned curves (mode, space, seed, timestep, return, hold rate, episodes);
- ``OUT/summary.json``: per (mode, space) cell the seeds' final deterministic evaluations, their
  mean and 95 % half-width (1.96 standard errors; null with one seed), the learning speed (the
  mean of the training hold-rate curve, the area under it over the budget), the training
  timesteps per second, the Rust cross-check and the curves; the priors; the findings;
- ``OUT/summary.md``: the table, the findings in words and the figure. The figure's link is
  relative to OUT's parent (``rl/curves.png`` for ``--out results/rl``), because
  ``synergrasp reproduce`` includes ``results/rl/summary.md`` in ``results/REPORT.md``.

A difference between two cells is called larger than the seeds' spread when it exceeds the 95 %
half-width of the difference, sqrt(ci_a^2 + ci_b^2); with one seed no such claim is made.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import shlex
import subprocess
import tempfile
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from .. import train as train_mod
from .._outputs import check_folder

__all__ = ["build_parser", "curves", "findings", "main", "parse_space", "run_ablation", "space_args"]

DEFAULT_SPACES = "raw,static-2,static-4,static-8,dynamic"
MODES = ("absolute", "residual")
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


def _names(text: str, what: str, check: Any) -> list[str]:
    names = [s.strip().lower() for s in text.split(",") if s.strip()]
    if not names:
        raise argparse.ArgumentTypeError(f"{what} needs at least one name")
    for n in names:
        check(n)
    if len(set(names)) != len(names):
        raise argparse.ArgumentTypeError(f"{what} lists a name twice: {text!r}")
    return names


def _spaces(text: str) -> list[str]:
    return _names(text, "--spaces", parse_space)


def _mode(name: str) -> None:
    if name not in MODES:
        raise argparse.ArgumentTypeError(f"unknown action mode {name!r}: use absolute or residual")


def _modes(text: str) -> list[str]:
    return _names(text, "--action-modes", _mode)


def build_parser() -> argparse.ArgumentParser:
    """The command line of ``python -m synergrasp.experiments.ablate``."""
    p = argparse.ArgumentParser(
        prog="python -m synergrasp.experiments.ablate",
        description=(
            "Train PPO (synergrasp.train, torch threads 1) in each action space and action mode with the same budget and the "
            "same seeds, then plot the learning curves (mean over seeds with a confidence band), tabulate the final deterministic "
            "evaluations against the human prior and say what the figures show. Writes OUT/curves.png, OUT/curves.csv, "
            "OUT/summary.json, OUT/summary.md, OUT/runs/<mode>/<space>/seed<s>/ and OUT/prior/. With --out results/rl, "
            "`synergrasp reproduce --out results` includes the table in results/REPORT.md. Progress goes to stderr."
        ),
        formatter_class=train_mod._HelpFormatter,
    )
    p.add_argument("--timesteps", type=train_mod._int, required=True, help="environment steps per run (all environments together; 20k and 2e4 work)")
    p.add_argument("--seeds", type=int, required=True, help="runs per cell: seeds first-seed .. first-seed + seeds - 1, the same in every cell")
    p.add_argument("--first-seed", type=int, default=0, help="the first seed")
    p.add_argument("--spaces", type=_spaces, default=DEFAULT_SPACES, help="comma-separated action spaces: raw (18 forces), static-K (K static synergies), dynamic (8 dynamic synergies)")
    p.add_argument("--action-modes", type=_modes, default="absolute", help="comma-separated action modes: absolute (synergy coordinates) and/or residual (offsets around the grasp type's human-like mean)")
    p.add_argument("--prior", action="store_true", help="also evaluate each space's human prior (the zero action in residual mode) on the evaluation episodes")
    p.add_argument("--rust-bin", type=Path, default=None, metavar="BIN", help="the synergrasp executable: run each exported policy in Rust (BIN rollout --policy mlp:...) on the evaluation episodes and compare the outcomes")
    p.add_argument("--reward", choices=("v1", "v0"), default=None, help="the environment's reward: v1 (scale-free grasp quality, success bonus) or v0, the first release's, to reproduce its runs (unset: the default, v1)")
    p.add_argument("--grasp-type", default=None, help="train and evaluate on this grasp type only (e.g. tripod; unset: all analysed types)")
    p.add_argument("--env-config", default=None, metavar="JSON", help="further EnvConfig fields for every run, as synergrasp.train's --env-config (e.g. the model files of a reproduce folder)")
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


def space_args(args: argparse.Namespace, space: str, seed: int, mode: str | None = None) -> argparse.Namespace:
    """The parsed ``synergrasp.train`` arguments of one (mode, space, seed) run (``mode`` None:
    the environment's default)."""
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
        "--out", str(run_dir(args.out, mode or "default", space, seed)),
    ]
    if sp["synergies"] is not None:
        argv += ["--synergies", str(sp["synergies"])]
    if mode is not None:
        argv += ["--action-mode", mode]
    if args.grasp_type is not None:
        argv += ["--grasp-type", args.grasp_type]
    if getattr(args, "reward", None) is not None:
        argv += ["--reward", args.reward]
    if getattr(args, "env_config", None) is not None:
        argv += ["--env-config", args.env_config]
    if args.no_progress:
        argv.append("--no-progress")
    targs = train_mod.build_parser().parse_args(argv)
    if targs.algo != "PPO":
        raise SystemExit("--train-args: the ablation trains PPO only (drop --algo)")
    return targs


def run_dir(out: Path, mode: str, space: str, seed: int) -> Path:
    return out / "runs" / mode / space / f"seed{seed}"


def _comparable(a: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in a.items() if k not in _IGNORED_ARGS}


def _plain_args(targs: argparse.Namespace) -> dict[str, Any]:
    return json.loads(json.dumps({k: (str(v) if isinstance(v, Path) else v) for k, v in vars(targs).items()}))


#: The EnvConfig fields that name model files: a run is stale once one of them is newer.
_MODEL_FIELDS = ("static_model", "dynamic_model", "dynamic_temporal")


def _newer_than_models(path: Path, kwargs: dict[str, Any]) -> bool:
    """Whether ``path`` was written after every model file that ``kwargs`` names (a model made
    again, e.g. by ``synergrasp reproduce``, under the same name makes the results stale)."""
    written = path.stat().st_mtime
    for key in _MODEL_FIELDS:
        model = kwargs.get(key)
        if model and Path(model).is_file() and Path(model).stat().st_mtime > written:
            return False
    return True


def _done(folder: Path, targs: argparse.Namespace) -> dict[str, Any] | None:
    """The run's ``eval.json`` when the folder holds a finished run with the same arguments,
    written after the model files it used."""
    try:
        run = json.loads((folder / "run.json").read_text())
        result = json.loads((folder / "eval.json").read_text())
    except (OSError, ValueError):
        return None
    if not (folder / "episodes.csv").is_file():
        return None
    if _comparable(run.get("args", {})) != _comparable(_plain_args(targs)):
        return None
    if not _newer_than_models(folder / "eval.json", train_mod.env_kwargs(targs)):
        return None
    return result


# ---------------------------------------------------------------------------------------------
# the human prior and the Rust cross-check


class _ZeroAction:
    """A policy that always takes the zero action (in residual mode: the human prior)."""

    def __init__(self, dim: int) -> None:
        self.dim = dim

    def predict(self, obs: np.ndarray, deterministic: bool = True) -> tuple[np.ndarray, None]:
        return np.zeros((obs.shape[0], self.dim), dtype=np.float32), None


def evaluate_prior(args: argparse.Namespace, space: str) -> dict[str, Any]:
    """The human prior of ``space`` (the zero action in residual mode) on the evaluation episodes,
    as :func:`synergrasp.train.evaluate` reports an agent; cached in ``OUT/prior/<space>.json``."""
    import synergrasp

    kwargs = train_mod.env_kwargs(space_args(args, space, 0, "residual"))
    path = args.out / "prior" / f"{space}.json"
    try:
        cached = json.loads(path.read_text())
        same = cached.get("env_kwargs") == json.loads(json.dumps(kwargs)) and cached.get("episodes") == args.eval_episodes and cached.get("seed") == args.eval_seed
        if same and not args.force and _newer_than_models(path, kwargs):
            return cached
    except (OSError, ValueError):
        pass
    probe = synergrasp.make_vec(1, seed=0, **kwargs)
    dim = int(probe.action_space.shape[0])
    probe.close()
    result = train_mod.evaluate(_ZeroAction(dim), kwargs, args.eval_episodes, args.eval_seed)
    result["env_kwargs"] = kwargs
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(result, indent=2) + "\n")
    return result


def rust_check(rust_bin: Path, folder: Path, result: dict[str, Any]) -> dict[str, Any]:
    """Runs the run's exported policy in Rust on its evaluation episodes and compares the
    outcomes with Python's (``rust.json`` in the run's folder; reused while it is newer than
    ``eval.json``)."""
    from ..export import paired_outcomes

    path = folder / "rust.json"
    if path.is_file() and path.stat().st_mtime >= (folder / "eval.json").stat().st_mtime:
        try:
            return json.loads(path.read_text())
        except ValueError:
            pass
    with tempfile.TemporaryDirectory() as tmp:
        traj = Path(tmp) / "trajectory.json"
        cmd = [str(rust_bin), "rollout", "--policy", f"mlp:{folder / 'policy.safetensors'}", "--config", str(folder / "env_config.json"),
               "--episodes", str(result["episodes"]), "--seed", str(result["seed"]), "--json", "--save-trajectory", str(traj)]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise SystemExit(f"--rust-bin: `{shlex.join(cmd)}` failed: {r.stderr.strip()[-2000:]}")
        episodes = json.loads(traj.read_text())
    successes = [bool(e["steps"][-1]["is_success"]) for e in episodes]
    returns = [float(sum(s["reward"] for s in e["steps"])) for e in episodes]
    check = {"success_rate": float(np.mean(successes)), "mean_return": float(np.mean(returns)), **paired_outcomes(successes, returns, result["successes"], result["returns"])}
    path.write_text(json.dumps(check, indent=2) + "\n")
    return check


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


def wilson(successes: int, n: int) -> tuple[float, float]:
    """The 95 % Wilson score interval of a rate of ``successes`` in ``n`` trials (scipy's)."""
    from scipy.stats import binomtest

    ci = binomtest(successes, n).proportion_ci(confidence_level=0.95, method="wilson")
    return float(ci.low), float(ci.high)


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


#: Fewest seeds per cell for a claim that a difference is larger than the seeds' spread.
MIN_SEEDS_FOR_CLAIMS = 3


def _half(c: dict[str, Any], key: str) -> float | None:
    """A cell's 95 % half-width of ``key``; None below :data:`MIN_SEEDS_FOR_CLAIMS` seeds. For the
    hold rate at least the binomial half-width of all its evaluation episodes, because seeds that
    happen to agree (sd 0) do not make a 50-episode rate exact."""
    if len(c["seeds"]) < MIN_SEEDS_FOR_CLAIMS:
        return None
    half = c[f"{key}_ci"] or 0.0
    if key == "hold_rate":
        p, n = c["hold_rate_mean"], c["eval_episodes"] * len(c["seeds"])
        half = max(half, 1.96 * math.sqrt(p * (1 - p) / n))
    return half


def _compare(a: dict[str, Any], key: str, b: dict[str, Any] | float) -> str:
    """'higher', 'lower' or 'within' (the difference inside the 95 % half-width of the
    difference, sqrt(ci_a^2 + ci_b^2)): cell ``a``'s ``key`` against cell ``b``'s or a fixed value
    (the prior's); 'unknown' with fewer than :data:`MIN_SEEDS_FOR_CLAIMS` seeds."""
    ha = _half(a, key)
    hb = 0.0 if not isinstance(b, dict) else _half(b, key)
    if ha is None or hb is None:
        return "unknown"
    vb = b if not isinstance(b, dict) else b[f"{key}_mean"]
    half = math.sqrt(ha**2 + hb**2)
    if a[f"{key}_mean"] - vb > half:
        return "higher"
    if vb - a[f"{key}_mean"] > half:
        return "lower"
    return "within"


def findings(cells: dict[str, dict[str, Any]], priors: dict[str, dict[str, Any]]) -> list[str]:
    """What the table shows, in sentences: per action mode, which space ends highest and which
    learns fastest, and whether the differences are larger than the seeds' spread; whether a
    synergy space beats the raw forces; whether PPO improves on its space's human prior. With
    fewer than :data:`MIN_SEEDS_FOR_CLAIMS` seeds the sentences say that no claim is made."""
    out: list[str] = []
    pct = lambda x: f"{100 * x:.1f} %"  # noqa: E731
    few = f"fewer than {MIN_SEEDS_FOR_CLAIMS} seeds: no claim beyond the seeds' spread"
    for mode in MODES:
        group = [c for c in cells.values() if c["action_mode"] == mode]
        if len(group) < 2:
            continue
        best = max(group, key=lambda c: c["hold_rate_mean"])
        verdicts = {c["space"]: _compare(best, "hold_rate", c) for c in group if c is not best}
        text = f"In {mode} mode, {best['space']} ends highest ({pct(best['hold_rate_mean'])} final hold rate)"
        if "unknown" in verdicts.values():
            text += f" ({few})"
        else:
            beyond = [s for s, v in verdicts.items() if v == "higher"]
            inside = [s for s, v in verdicts.items() if v == "within"]
            if beyond:
                text += f"; above {', '.join(beyond)} by more than the seeds' spread"
            if inside:
                text += f"; {'not' if beyond else 'but not'} beyond the spread against {', '.join(inside)}"
        out.append(text + ".")
        fastest = max(group, key=lambda c: c["learning_speed_mean"])
        v = [_compare(fastest, "learning_speed", c) for c in group if c is not fastest]
        spread = few if "unknown" in v else ("more than the seeds' spread above every other space" if all(x == "higher" for x in v) else "within the seeds' spread of another space")
        out.append(f"In {mode} mode, {fastest['space']} learns fastest (mean training hold rate over the budget {pct(fastest['learning_speed_mean'])}; {spread}).")
        raw = next((c for c in group if c["space"] == "raw"), None)
        if raw is not None:
            synergy = {c["space"]: _compare(c, "hold_rate", raw) for c in group if c is not raw}
            better = [s for s, v in synergy.items() if v == "higher"]
            worse = [s for s, v in synergy.items() if v == "lower"]
            if "unknown" in synergy.values():
                out.append(f"In {mode} mode, whether a synergy space helps cannot be told ({few}).")
            elif better:
                out.append(f"In {mode} mode, {', '.join(better)} end{'s' if len(better) == 1 else ''} above the raw forces beyond the seeds' spread: there a synergy space helps.")
            else:
                tail = f" ({', '.join(worse)} end{'s' if len(worse) == 1 else ''} below raw)" if worse else ""
                out.append(f"In {mode} mode, no synergy space ends above the raw forces beyond the seeds' spread: at this budget a synergy space does not help{tail}.")
    for c in cells.values():
        p = priors.get(c["space"])
        if p is None or c["action_mode"] != "residual":
            continue
        v = _compare(c, "hold_rate", p["success_rate"])
        words = {"higher": "above it beyond the seeds' spread", "lower": "below it beyond the seeds' spread", "within": "no improvement beyond the seeds' spread", "unknown": few}[v]
        out.append(f"PPO in the residual {c['space']} space ends at {pct(c['hold_rate_mean'])} against its human prior's {pct(p['success_rate'])}: {words}.")
    return out


# ---------------------------------------------------------------------------------------------
# outputs


def plot(summary: dict[str, Any], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    modes = [m for m in MODES if any(c["action_mode"] == m for c in summary["cells"].values())]
    fig, axes = plt.subplots(len(modes), 2, figsize=(11, 3.9 * len(modes)), squeeze=False)
    k = summary["seeds"]
    colours = {space: f"C{i}" for i, space in enumerate(summary["spaces"])}
    for row, mode in zip(axes, modes):
        for c in summary["cells"].values():
            if c["action_mode"] != mode:
                continue
            t = np.asarray(c["curves"]["timestep"])
            prior = summary["prior"].get(c["space"])
            for ax, key, final in zip(row, ("return", "hold_rate"), ("mean_return", "success_rate")):
                rows = np.asarray([s[key] for s in c["curves"]["per_seed"]], dtype=float)
                scale = 100.0 if key == "hold_rate" else 1.0
                mean, lo, hi = band(rows * scale)
                ax.plot(t, mean, label=c["space"], lw=1.8, color=colours[c["space"]])
                ax.fill_between(t, lo, hi, color=colours[c["space"]], alpha=0.2, lw=0)
                if prior is not None:
                    ax.axhline(scale * prior[final], color=colours[c["space"]], ls="--", lw=1.0)
        row[0].set_ylabel(f"{mode}: training episode return")
        row[1].set_ylabel(f"{mode}: training hold rate (%)")
        for ax in row:
            ax.set_xlabel("timesteps")
            ax.grid(alpha=0.3)
        row[0].legend(title="action space", fontsize=8)
    what = "mean ± 1.96 se" if k >= 3 else ("min-max" if k == 2 else "1 seed")
    title = f"PPO learning curves, {k} seed{'s' if k != 1 else ''} per space (band: {what}; dashed: the human prior's final evaluation)"
    if summary.get("grasp_type"):
        title += f", grasp type {summary['grasp_type']}"
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _rust_cell(c: dict[str, Any]) -> str:
    r = c.get("rust")
    if not r:
        return "-"
    agree = sum(x["agree"] for x in r)
    return f"{agree}/{len(r)} agree ({100 * np.mean([x['success_rate'] for x in r]):.1f} %)"


def markdown(summary: dict[str, Any], figure_link: str) -> str:
    k = summary["seeds"]
    lines = [
        "### PPO in each action space (python -m synergrasp.experiments.ablate)",
        "",
        f"Command: `{summary['command']}`. PPO (stable-baselines3, MlpPolicy 64x64, torch threads 1), "
        f"{summary['timesteps']:,} timesteps per run on {summary['num_envs']} environments, seeds {summary['seed_list']} in every cell; "
        f"grasp type: {summary['grasp_type'] or 'all analysed types'}; reward: {summary.get('reward') or 'v1 (default)'}. "
        f"Final evaluation: {summary['eval_episodes']} deterministic episodes (seeds {summary['eval_seed']} + e, the same in every run); "
        f"± is the 95 % half-width over seeds (1.96 standard errors{', only indicative with 2 seeds' if k == 2 else ''}). "
        "Learning speed: the mean training hold rate over the budget (the area under the curve). "
        "The human prior is the zero action in residual mode (the grasp type's GMR mean), on the same episodes; its interval is "
        "Wilson's over the episodes. Rust: the exported policies run by `synergrasp rollout --policy mlp:` on the same episodes, "
        "the runs whose paired outcomes agree with Python's (sign tests, p >= 0.01), and their mean hold rate.",
        "",
        "| mode | space | seeds | timesteps | final eval hold rate | final eval return | learning speed | training timesteps/s | Rust |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for c in summary["cells"].values():
        lines.append(
            f"| {c['action_mode']} | {c['space']} | {len(c['seeds'])} | {c['timesteps']:,} | {_pm(c['hold_rate_mean'], c['hold_rate_ci'], 100, 1, ' %')} | "
            f"{_pm(c['return_mean'], c['return_ci'], 1, 2)} | {_pm(c['learning_speed_mean'], c['learning_speed_ci'], 100, 1, ' %')} | "
            f"{c['timesteps_per_s_mean']:.0f} | {_rust_cell(c)} |"
        )
    for space, p in summary["prior"].items():
        lo, hi = p["hold_rate_interval"]
        lines.append(f"| human prior | {space} | - | - | {100 * p['success_rate']:.1f} % ({100 * lo:.1f}-{100 * hi:.1f}) | {p['mean_return']:.2f} | - | - | - |")
    if summary["findings"]:
        lines += ["", *[f"- {f}" for f in summary["findings"]]]
    lines += ["", f"![learning curves]({figure_link})", ""]
    return "\n".join(lines)


def run_ablation(args: argparse.Namespace) -> dict[str, Any]:
    """Runs the command (parsed ``args``); returns ``summary.json``'s content."""
    if args.seeds <= 0 or args.timesteps <= 0 or args.num_envs <= 0 or args.bins <= 0:
        raise SystemExit("--seeds, --timesteps, --num-envs and --bins must be positive")
    if args.eval_episodes <= 0:
        raise SystemExit("--eval-episodes must be positive (the table reports the final evaluation)")
    if args.rust_bin is not None and not args.rust_bin.is_file():
        raise SystemExit(f"--rust-bin {args.rust_bin}: no such file (the synergrasp executable, e.g. target/release/synergrasp)")
    out: Path = args.out
    # the folder is the ablation's own once it has runs/ (a rerun reuses the finished runs);
    # any other non-empty folder is refused
    check_folder("--out", out, force=(out / "runs").is_dir())
    out.mkdir(parents=True, exist_ok=True)
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    plan = [(mode, space, seed) for mode in args.action_modes for space in args.spaces for seed in seeds]
    # parse every run's arguments first: a bad --train-args fails before any training
    targs_of = {(m, sp, sd): space_args(args, sp, sd, m) for m, sp, sd in plan}
    t_start = time.perf_counter()
    priors: dict[str, dict[str, Any]] = {}
    if args.prior:
        for space in args.spaces:
            print(f"[ablate] the human prior of {space} on {args.eval_episodes} episodes", file=sys.stderr, flush=True)
            p = evaluate_prior(args, space)
            lo, hi = wilson(int(round(p["success_rate"] * p["episodes"])), p["episodes"])
            priors[space] = {"success_rate": p["success_rate"], "mean_return": p["mean_return"], "hold_rate_interval": [lo, hi], "episodes": p["episodes"]}
    results: dict[tuple[str, str, int], dict[str, Any]] = {}
    checks: dict[tuple[str, str, int], dict[str, Any]] = {}
    for i, key in enumerate(plan, 1):
        mode, space, seed = key
        targs = targs_of[key]
        folder = targs.out
        prior = None if args.force else _done(folder, targs)
        elapsed = time.perf_counter() - t_start
        if prior is not None:
            print(f"[ablate] run {i}/{len(plan)}: {mode} {space}, seed {seed}: already done in {folder} (--force retrains)", file=sys.stderr, flush=True)
            results[key] = prior
        else:
            print(f"[ablate] run {i}/{len(plan)}: {mode} {space}, seed {seed}, {args.timesteps:,} timesteps -> {folder} ({elapsed:.0f} s so far)", file=sys.stderr, flush=True)
            results[key] = train_mod.train(targs)
        if args.rust_bin is not None:
            checks[key] = rust_check(args.rust_bin, folder, results[key])

    cells: dict[str, Any] = {}
    curve_rows = []
    for mode in args.action_modes:
        for space in args.spaces:
            per_seed = []
            holds, rets, secs, rates, speeds, steps = [], [], [], [], [], []
            for seed in seeds:
                r = results[(mode, space, seed)]
                c = curves(run_dir(out, mode, space, seed) / "episodes.csv", args.timesteps, args.bins)
                per_seed.append({"seed": seed, **{k: c[k] for k in ("return", "hold_rate", "episodes")}})
                for j, t in enumerate(c["timestep"]):
                    curve_rows.append([mode, space, seed, int(round(t)), c["return"][j], c["hold_rate"][j], c["episodes"][j]])
                holds.append(r["success_rate"])
                rets.append(r["mean_return"])
                secs.append(r["train_seconds"])
                rates.append(r["timesteps_per_s"])
                steps.append(r["timesteps"])
                finite = [h for h in c["hold_rate"] if math.isfinite(h)]
                speeds.append(float(np.mean(finite)) if finite else 0.0)
            hm, hc = mean_ci(holds)
            rm, rc = mean_ci(rets)
            sm, sc = mean_ci(speeds)
            cells[f"{mode}/{space}"] = {
                **parse_space(space),
                "space": space,
                "action_mode": mode,
                "seeds": seeds,
                "eval_episodes": args.eval_episodes,
                "timesteps": int(max(steps)),
                "hold_rate_mean": hm,
                "hold_rate_ci": hc,
                "return_mean": rm,
                "return_ci": rc,
                "learning_speed_mean": sm,
                "learning_speed_ci": sc,
                "hold_rates": holds,
                "returns": rets,
                "train_seconds_mean": float(np.mean(secs)),
                "timesteps_per_s_mean": float(np.mean(rates)),
                "rust": [checks[(mode, space, s)] for s in seeds] if checks else None,
                "curves": {"timestep": c["timestep"], "per_seed": per_seed},
            }

    command = "python -m synergrasp.experiments.ablate " + " ".join(shlex.quote(a) for a in (getattr(args, "argv", None) or sys.argv[1:]))
    summary = {
        "command": command,
        "algo": "PPO",
        "timesteps": args.timesteps,
        "seeds": len(seeds),
        "seed_list": seeds,
        "spaces": args.spaces,
        "action_modes": args.action_modes,
        "num_envs": args.num_envs,
        "grasp_type": args.grasp_type,
        "reward": getattr(args, "reward", None),
        "eval_episodes": args.eval_episodes,
        "eval_seed": args.eval_seed,
        "n_steps": args.n_steps,
        "n_epochs": args.n_epochs,
        "train_args": args.train_args or "",
        "ci": "1.96 * sd / sqrt(seeds) over seeds (null with one seed); curve bands: that with >= 3 seeds, min-max with fewer; the prior's: Wilson over episodes",
        "wall_seconds": time.perf_counter() - t_start,
        "cells": cells,
        "prior": priors,
        "findings": findings(cells, priors),
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    with open(out / "curves.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["mode", "space", "seed", "timestep", "return", "hold_rate", "episodes"])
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
