"""Export a stable-baselines3 MlpPolicy's deterministic actor for the Rust ``Mlp`` policy.

Usage::

    python -m synergrasp.export DIR/model.zip OUT.safetensors [--vecnormalize FILE]
    synergrasp rollout --policy mlp:OUT.safetensors --action-type dynamic ...

The file is in the ``synergrasp-mlp-v1`` format (see :mod:`synergrasp._mlp_format` and
``policies/src/mlp.rs``): the hidden layers of ``mlp_extractor.policy_net``, ``action_net``, and
the observation statistics of a ``VecNormalize`` when one was used, so that the Rust side computes
exactly SB3's ``model.predict(obs, deterministic=True)`` (for a normalised model:
``model.predict(vec_normalize.normalize_obs(obs), deterministic=True)``) from raw observations.

Supported: actor-critic policies (``ActorCriticPolicy``: PPO, A2C) with an ``MlpPolicy``, a Box
action space of [-1, 1], tanh or ReLU hidden layers, no gSDE and no output squashing. SAC and TD3
squash their actions with tanh, which the format does not have: they are refused.

Before it returns, the export reads its file back and checks that its numpy forward pass equals
the policy's own deterministic action on sample observations (to 1e-5).
"""

from __future__ import annotations

import argparse
import json
import pickle
import sys
from pathlib import Path
from typing import Any

import numpy as np

from ._mlp_format import FORMAT, MlpActor
from ._outputs import OutputError, check_file

__all__ = ["ExportError", "actor_from_policy", "export", "load_policy", "main", "paired_outcomes"]

#: Largest difference between the file's actions and the policy's that the self-check accepts.
TOLERANCE = 1e-5


class ExportError(Exception):
    """The model cannot be written in the ``synergrasp-mlp-v1`` format (the message says why)."""


#: Two-sided p-value below which :func:`paired_outcomes` says the two runs disagree.
AGREEMENT_P = 0.01


def paired_outcomes(rust_successes: Any, rust_returns: Any, python_successes: Any, python_returns: Any) -> dict[str, Any]:
    """Whether paired episodes of one policy, run in Rust and in Python, share their outcomes.

    The Rust ``Mlp`` and torch round their matrix products differently, and contact physics
    carries such differences on, so single episodes may end otherwise; what the two must share is
    the outcome distribution. The paired episodes that differ in success (McNemar's exact test)
    and those that differ in return by more than 1e-6 (a sign test) may not lean to one side
    beyond chance: ``agree`` is both two-sided p-values >= :data:`AGREEMENT_P`. A Rust policy
    that acted otherwise would lean.

    Returns:
        ``rust_only`` and ``python_only`` (episodes only one side held), ``rust_higher`` and
        ``python_higher`` (episodes whose return was higher on that side), ``p_success``,
        ``p_return`` (1.0 when no pair differs) and ``agree``.
    """
    from scipy.stats import binomtest

    pairs = list(zip(rust_successes, python_successes, strict=True))
    rust_only = sum(bool(r) and not p for r, p in pairs)
    python_only = sum(bool(p) and not r for r, p in pairs)
    diff = [r - p for r, p in zip(rust_returns, python_returns, strict=True)]
    higher, lower = sum(d > 1e-6 for d in diff), sum(d < -1e-6 for d in diff)
    p_success = binomtest(rust_only, rust_only + python_only).pvalue if rust_only + python_only else 1.0
    p_return = binomtest(higher, higher + lower).pvalue if higher + lower else 1.0
    return {
        "rust_only": rust_only,
        "python_only": python_only,
        "rust_higher": higher,
        "python_higher": lower,
        "p_success": float(p_success),
        "p_return": float(p_return),
        "agree": bool(p_success >= AGREEMENT_P and p_return >= AGREEMENT_P),
    }


def load_policy(model_path: str | Path) -> tuple[Any, dict[str, Any]]:
    """The SB3 policy of a saved model (``model.zip``), built on the CPU without its algorithm.

    Returns:
        ``(policy, data)``: the policy module in evaluation mode and the archive's data.

    Raises:
        ExportError: not a stable-baselines3 archive, or not an actor-critic policy.
    """
    import torch
    from stable_baselines3.common.policies import ActorCriticPolicy
    from stable_baselines3.common.save_util import load_from_zip_file

    path = Path(model_path)
    if not path.is_file():
        raise ExportError(f"{path}: no such file")
    try:
        data, params, _ = load_from_zip_file(path, device="cpu")
    except Exception as e:  # zipfile.BadZipFile, KeyError, pickle errors, ...
        raise ExportError(f"{path}: not a stable-baselines3 model archive ({type(e).__name__}: {e})") from None
    if data is None or "policy_class" not in data or "policy" not in params:
        raise ExportError(f"{path}: the archive has no policy (data or policy.pth missing)")
    cls = data["policy_class"]
    if not (isinstance(cls, type) and issubclass(cls, ActorCriticPolicy)):
        name = getattr(cls, "__qualname__", repr(cls))
        raise ExportError(
            f"{path}: the policy is {name}; only actor-critic policies (PPO, A2C) can be exported: "
            "SAC and TD3 squash their actions with tanh, which the synergrasp-mlp-v1 format does not have"
        )
    policy = cls(data["observation_space"], data["action_space"], lambda _: 0.0, **(data.get("policy_kwargs") or {}))
    policy.load_state_dict(params["policy"])
    policy.set_training_mode(False)
    policy.to(torch.device("cpu"))
    return policy, data


def _vecnormalize_stats(path: str | Path) -> tuple[np.ndarray, np.ndarray, float, float]:
    """``(mean, var, clip_obs, epsilon)`` of a pickled ``VecNormalize`` (``vecnormalize.pkl``)."""
    from stable_baselines3.common.running_mean_std import RunningMeanStd

    try:
        with open(path, "rb") as f:
            vn = pickle.load(f)
    except FileNotFoundError:
        raise ExportError(f"{path}: no such file") from None
    except Exception as e:
        raise ExportError(f"{path}: not a pickled VecNormalize ({type(e).__name__}: {e})") from None
    rms = getattr(vn, "obs_rms", None)
    if not getattr(vn, "norm_obs", False):
        raise ExportError(f"{path}: this VecNormalize does not normalise observations (norm_obs=False); export without --vecnormalize")
    if not isinstance(rms, RunningMeanStd):
        raise ExportError(f"{path}: the observation statistics are {type(rms).__name__}, expected one RunningMeanStd (a Box observation)")
    return np.asarray(rms.mean, np.float64), np.asarray(rms.var, np.float64), float(vn.clip_obs), float(vn.epsilon)


def actor_from_policy(policy: Any, obs_rms: tuple[np.ndarray, np.ndarray, float, float] | None = None) -> MlpActor:
    """The deterministic actor of an SB3 ``ActorCriticPolicy`` as an :class:`MlpActor`.

    Args:
        policy: the policy (``model.policy``).
        obs_rms: ``(mean, var, clip_obs, epsilon)`` of a ``VecNormalize``, or None.

    Raises:
        ExportError: the policy is not one the format can express (the message says what).
    """
    import gymnasium
    from stable_baselines3.common.torch_layers import FlattenExtractor
    from torch import nn

    space = policy.action_space
    if not isinstance(space, gymnasium.spaces.Box) or not (np.all(space.low == -1.0) and np.all(space.high == 1.0)):
        raise ExportError(f"the action space is {space}; the format clips to [-1, 1] (a synergrasp Box(-1, 1) space)")
    obs_space = policy.observation_space
    if not isinstance(obs_space, gymnasium.spaces.Box) or len(obs_space.shape) != 1:
        raise ExportError(f"the observation space is {obs_space}; the format takes a flat Box observation")
    if getattr(policy, "use_sde", False) or getattr(policy, "squash_output", False):
        raise ExportError("gSDE / squashed outputs are not part of the synergrasp-mlp-v1 format")
    extractor = policy.pi_features_extractor if hasattr(policy, "pi_features_extractor") else policy.features_extractor
    if not isinstance(extractor, FlattenExtractor):
        raise ExportError(f"the features extractor is {type(extractor).__name__}; only FlattenExtractor (MlpPolicy) is supported")
    layers: list[tuple[np.ndarray, np.ndarray]] = []
    activations: set[str] = set()
    modules = list(policy.mlp_extractor.policy_net)
    for i, m in enumerate(modules):
        if isinstance(m, nn.Linear):
            if m.bias is None:
                raise ExportError(f"policy_net[{i}] has no bias")
            nxt = modules[i + 1] if i + 1 < len(modules) else None
            if isinstance(nxt, nn.Tanh):
                activations.add("tanh")
            elif isinstance(nxt, nn.ReLU):
                activations.add("relu")
            else:
                raise ExportError(f"policy_net[{i}] (Linear) is followed by {type(nxt).__name__}; the format needs Tanh or ReLU after every hidden layer")
            layers.append((m.weight.detach().cpu().numpy().astype(np.float32), m.bias.detach().cpu().numpy().astype(np.float32)))
        elif not isinstance(m, (nn.Tanh, nn.ReLU)):
            raise ExportError(f"policy_net[{i}] is {type(m).__name__}; the format has only Linear layers with Tanh or ReLU")
    if len(activations) > 1:
        raise ExportError("the hidden layers mix Tanh and ReLU; the format has one activation")
    activation = activations.pop() if activations else ("relu" if policy.activation_fn is nn.ReLU else "tanh")
    head = policy.action_net
    if not isinstance(head, nn.Linear):
        raise ExportError(f"action_net is {type(head).__name__}, expected Linear")
    action = (head.weight.detach().cpu().numpy().astype(np.float32), head.bias.detach().cpu().numpy().astype(np.float32))
    rms = None
    clip, eps = 10.0, 1e-8
    if obs_rms is not None:
        mean, var, clip, eps = obs_rms
        if mean.shape != obs_space.shape:
            raise ExportError(f"the VecNormalize statistics have shape {mean.shape}, the policy takes observations of shape {obs_space.shape}")
        rms = (mean.astype(np.float32), var.astype(np.float32))
    try:
        return MlpActor(layers=layers, action=action, activation=activation, obs_rms=rms, obs_clip=clip, obs_epsilon=eps)
    except ValueError as e:
        raise ExportError(str(e)) from None


def _policy_actions(policy: Any, obs: np.ndarray, obs_rms: tuple[np.ndarray, np.ndarray, float, float] | None) -> np.ndarray:
    """The policy's deterministic actions, as SB3's ``predict`` computes them (after VecNormalize)."""
    import torch

    x = obs
    if obs_rms is not None:
        mean, var, clip, eps = obs_rms
        x = np.clip((obs - mean) / np.sqrt(var + eps), -clip, clip).astype(np.float32)
    with torch.no_grad():
        a = policy._predict(torch.as_tensor(x, dtype=torch.float32), deterministic=True).cpu().numpy()
    return np.clip(a, policy.action_space.low, policy.action_space.high)


def export(model_path: str | Path, out_path: str | Path, vecnormalize: str | Path | None = None, check_samples: int = 256) -> dict[str, Any]:
    """Writes the deterministic actor of ``model_path`` to ``out_path`` (``synergrasp-mlp-v1``).

    Args:
        model_path: an SB3 ``model.zip`` (PPO or A2C, ``MlpPolicy``).
        out_path: the safetensors file to write.
        vecnormalize: a pickled ``VecNormalize`` (``vecnormalize.pkl``) whose observation
            statistics are written into the file; None: none.
        check_samples: observations on which the file's actions are compared with the policy's.

    Returns:
        A summary: ``out``, ``obs_dim``, ``action_dim``, ``hidden`` (layer widths),
        ``activation``, ``obs_rms`` (bool), ``max_abs_diff`` of the self-check.

    Raises:
        ExportError: the model cannot be exported, or the self-check failed.
    """
    import torch

    policy, data = load_policy(model_path)
    stats = _vecnormalize_stats(vecnormalize) if vecnormalize is not None else None
    actor = actor_from_policy(policy, stats)
    actor.extra_metadata.update(
        {
            "source": Path(model_path).name,
            "policy_class": type(policy).__name__,
            "obs_dim": str(actor.obs_dim),
            "action_dim": str(actor.action_dim),
        }
    )
    config = Path(model_path).with_name("env_config.json")
    if config.is_file():
        actor.extra_metadata["env_config"] = config.read_text()
    actor.save(out_path)

    # self-check: read the file back and compare its forward pass with the policy's
    back = MlpActor.load(out_path)
    rng = np.random.default_rng(0)
    if stats is not None:
        obs = (stats[0] + np.sqrt(stats[1]) * rng.standard_normal((check_samples, actor.obs_dim))).astype(np.float32)
    else:
        obs = rng.uniform(-1.0, 1.0, (check_samples, actor.obs_dim)).astype(np.float32)
    torch_threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        want = _policy_actions(policy, obs, stats)
    finally:
        torch.set_num_threads(torch_threads)
    diff = float(np.max(np.abs(back.predict(obs) - want)))
    if not diff <= TOLERANCE:
        raise ExportError(f"self-check failed: the file's actions differ from the policy's by {diff:.3g} (> {TOLERANCE})")
    return {
        "out": str(out_path),
        "format": FORMAT,
        "obs_dim": actor.obs_dim,
        "action_dim": actor.action_dim,
        "hidden": [int(w.shape[0]) for w, _ in actor.layers],
        "activation": actor.activation,
        "obs_rms": stats is not None,
        "max_abs_diff": diff,
    }


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m synergrasp.export",
        description=(
            "Write a stable-baselines3 MlpPolicy's deterministic actor (PPO or A2C) in the synergrasp-mlp-v1 "
            "safetensors format that `synergrasp rollout --policy mlp:FILE` loads. The file is read back and "
            f"checked against the policy's own actions (to {TOLERANCE:g}) before the command succeeds."
        ),
        epilog="Exit status: 0 on success, 2 on an error (the message says what is wrong).",
    )
    p.add_argument("model", type=Path, help="the saved model (model.zip of `python -m synergrasp.train`)")
    p.add_argument("out", type=Path, help="the safetensors file to write (an existing one only with --force)")
    p.add_argument("--force", action="store_true", help="overwrite OUT if it exists")
    p.add_argument(
        "--vecnormalize",
        type=Path,
        default=None,
        metavar="FILE",
        help=(
            "a pickled VecNormalize (vecnormalize.pkl) whose observation mean/var and clip are written into the file. "
            "Default: the vecnormalize.pkl beside the model, if there is one"
        ),
    )
    p.add_argument("--no-vecnormalize", action="store_true", help="ignore a vecnormalize.pkl beside the model (export the raw network)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON instead of one line")
    return p


def main(argv: list[str] | None = None) -> int:
    """The command line (see ``--help``); returns the exit status."""
    args = _parser().parse_args(argv)
    vn = args.vecnormalize
    if vn is None and not args.no_vecnormalize:
        beside = args.model.with_name("vecnormalize.pkl")
        if beside.is_file():
            vn = beside
    if vn is not None and args.no_vecnormalize:
        print("python -m synergrasp.export: --vecnormalize and --no-vecnormalize exclude each other", file=sys.stderr)
        return 2
    try:
        check_file("OUT", args.out, args.force)
        summary = export(args.model, args.out, vn)
    except (ExportError, OutputError) as e:
        print(f"python -m synergrasp.export: {e}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        norm = f", observation normalisation from {vn}" if vn is not None else ""
        print(
            f"wrote {summary['out']}: {summary['obs_dim']} -> {' -> '.join(map(str, summary['hidden']))} -> {summary['action_dim']} "
            f"({summary['activation']}{norm}); self-check max |diff| {summary['max_abs_diff']:.2e}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
