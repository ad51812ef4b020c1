"""The evaluation of a demonstration data set: the paper's figures, as ``synergrasp evaluate`` computes them.

:func:`evaluate` runs the Rust evaluation (crate ``synergrasp-evaluation``) on a data set recorded
by ``synergrasp demos`` and returns what ``synergrasp evaluate --out FILE`` writes to ``FILE``, as
a ``dict`` (the same implementation: the same values, bit for bit). The plots and the fitted
static model stay with the command line (``--save-plots``, ``--save-static-model``).

Errors: a data set or model file that does not exist is a :class:`FileNotFoundError`; one that
cannot be read, does not fit the others, or a bad ``k`` is an :class:`EvaluationError` (a
:class:`synergrasp.SynergraspError` and a :class:`ValueError`) with the library's message.
"""

from __future__ import annotations

import json
import os
from typing import Any

from . import _native
from .errors import SynergraspError

__all__ = ["EvaluationError", "evaluate"]

PathLike = str | os.PathLike[str]


class EvaluationError(SynergraspError, ValueError):
    """The evaluation refused its inputs: a data set or model file that cannot be read, a dynamic
    model trained on another data set, per-type models of another dynamic model, or a bad ``k``."""


def _existing(path: PathLike, what: str) -> str:
    p = os.fspath(path)
    if not os.path.isfile(p):
        raise FileNotFoundError(f"{what} {p!r}: no such file")
    return p


def evaluate(
    data_path: PathLike,
    k: int = 8,
    seed: int = 0,
    dynamic: PathLike | None = None,
    dynamic_temporal: PathLike | None = None,
) -> dict[str, Any]:
    """Evaluates a data set: the content of ``synergrasp evaluate --out`` JSON.

    Fits the static synergy model (PCA with ``k`` synergies, per-type GMM/GMR) to the data set
    and reports its figures; given a dynamic model, also that model's figures; for a data set
    with final contacts, the paper's Fig. 11 (grasp quality of demonstrated vs decoded forces).
    The GIL is released while it runs.

    Args:
        data_path: The data set (``.npz``, ``synergrasp demos --out``).
        k: Number of static synergies (``--k``, default 8).
        seed: Seed of the GMM fits (``--seed``, default 0).
        dynamic: A dynamic model to evaluate too (``synergrasp train-dynamic --out``); it must have
            been trained on ``data_path`` (the data set hashes are compared).
        dynamic_temporal: The dynamic model's per-type models (``train-dynamic --save-temporal``);
            without them they are fitted with the default settings. Needs ``dynamic``.

    Returns:
        The evaluation as ``synergrasp evaluate --out`` writes it, parsed by :func:`json.loads`:
        the keys ``"static"`` (``k``, ``rmse_n``, ``rmse_pct``, ``explained_variance``,
        ``cumulative_explained_variance``, ``components_95``, ``num_grasps``, ``max_force_n``,
        ``separation_accuracy``, ``dataset_hash``, ``per_type``, ``per_pair``) and
        ``"pair_means"`` and ``"contacts"`` (whether each grasp type's grasps carry the contacts
        its taxonomy entry requires); ``"recording"`` for a data set with commanded targets, ``"dynamic"`` with
        ``dynamic``, ``"grasp_quality"`` for a data set with final contacts. A value that is not
        finite (NaN) is ``None``, as JSON writes it. The fields are documented on the Rust struct
        ``synergrasp_evaluation::EvaluationReport``.

    Raises:
        FileNotFoundError: ``data_path``, ``dynamic`` or ``dynamic_temporal`` does not exist.
        ValueError: ``dynamic_temporal`` without ``dynamic``.
        EvaluationError: The evaluation refused its inputs (see :class:`EvaluationError`).
    """
    if dynamic_temporal is not None and dynamic is None:
        raise ValueError("dynamic_temporal needs dynamic: they are the per-type models of that dynamic model")
    data = _existing(data_path, "data_path")
    dyn = None if dynamic is None else _existing(dynamic, "dynamic")
    temporal = None if dynamic_temporal is None else _existing(dynamic_temporal, "dynamic_temporal")
    if isinstance(k, bool) or not isinstance(k, int) or k < 1:
        raise EvaluationError(f"k must be a positive integer (the number of static synergies), got {k!r}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise EvaluationError(f"seed must be a non-negative integer, got {seed!r}")
    try:
        text = _native.evaluate_json(data, k, seed, dyn, temporal)
    except ValueError as e:
        raise EvaluationError(str(e)) from None
    return json.loads(text)
