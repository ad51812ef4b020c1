"""The outcome check shared by the tests that run one exported policy in Rust and in Python."""
from __future__ import annotations

from collections.abc import Sequence

from synergrasp.export import paired_outcomes


def assert_same_outcome_distribution(rust_successes: Sequence[bool], rust_returns: Sequence[float], python_successes: Sequence[bool], python_returns: Sequence[float]) -> None:
    """Asserts that paired episodes of one policy, run in Rust and in Python, share their outcome
    distribution (:func:`synergrasp.export.paired_outcomes`: neither the successes nor the returns
    that differ lean to one side, two-sided p >= 0.01)."""
    r = paired_outcomes(rust_successes, rust_returns, python_successes, python_returns)
    assert r["agree"], r
