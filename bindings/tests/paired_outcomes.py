"""The outcome check shared by the tests that run one exported policy in Rust and in Python."""
from __future__ import annotations

from collections.abc import Sequence


def assert_same_outcome_distribution(rust_successes: Sequence[bool], rust_returns: Sequence[float], python_successes: Sequence[bool], python_returns: Sequence[float]) -> None:
    """Asserts that paired episodes of one policy, run in Rust and in Python, share their outcomes.

    The two implementations' matrix products round differently (on each CPU too), and contact
    physics carries such differences on, so single episodes may end otherwise. What the two must
    share is the outcome distribution: the paired episodes that differ in success (McNemar's
    exact test) or in return (a sign test) may not lean to one side beyond chance (two-sided
    p >= 0.01). A Rust Mlp that acted otherwise would lean.
    """
    from scipy.stats import binomtest

    rust_only = sum(r and not p for r, p in zip(rust_successes, python_successes, strict=True))
    python_only = sum(p and not r for r, p in zip(rust_successes, python_successes, strict=True))
    if rust_only + python_only:
        assert binomtest(rust_only, rust_only + python_only).pvalue >= 0.01, (rust_only, python_only)
    diff = [r - p for r, p in zip(rust_returns, python_returns, strict=True)]
    higher, lower = sum(d > 1e-6 for d in diff), sum(d < -1e-6 for d in diff)
    if higher + lower:
        assert binomtest(higher, higher + lower).pvalue >= 0.01, (higher, lower, diff)
