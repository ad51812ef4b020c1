"""Python keywords -> the JSON of the Rust ``EnvConfig`` (same names, same defaults)."""

from __future__ import annotations

import json
import os
from typing import Any

import numpy as np

from . import _native

#: Every ``EnvConfig`` field with its default, read from the Rust ``EnvConfig::default()``.
DEFAULTS: dict[str, Any] = json.loads(_native.default_config_json())

#: The keywords an environment takes for its configuration, in the Rust struct's order.
CONFIG_KEYWORDS: tuple[str, ...] = tuple(DEFAULTS)


def _plain(value: Any) -> Any:
    """JSON-able form of numpy scalars and arrays, tuples and paths."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return value


def config_json(config: dict[str, Any], caller: str = "GraspEnv") -> str:
    """The JSON of an ``EnvConfig`` with the given fields (the others keep their defaults).

    Raises:
        TypeError: for a keyword that is not an ``EnvConfig`` field (the message lists them).
        synergrasp.errors.InvalidValueError: for a value the Rust side cannot read (e.g. a
            string where a number is needed), raised when the environment is built.
    """
    unknown = [k for k in config if k not in DEFAULTS]
    if unknown:
        raise TypeError(
            f"{caller}() got an unexpected keyword argument {unknown[0]!r}; "
            f"valid keywords: render_mode, width, height, camera and the EnvConfig fields {', '.join(CONFIG_KEYWORDS)}"
        )
    return json.dumps({k: _plain(v) for k, v in config.items()})
