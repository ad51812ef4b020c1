"""The ``synergrasp-mlp-v1`` file: an MLP actor in safetensors, written and read with numpy alone.

The format (documented with the Rust loader, ``policies/src/mlp.rs``) is a safetensors file with
f32 tensors

- ``mlp.{i}.weight`` ``[out, in]`` and ``mlp.{i}.bias`` ``[out]`` for the hidden layers
  i = 0, 1, .. (stable-baselines3's ``mlp_extractor.policy_net``),
- ``action.weight`` ``[action_dim, last]`` and ``action.bias`` ``[action_dim]`` (``action_net``),
- optionally ``obs_rms.mean`` and ``obs_rms.var`` ``[obs_dim]`` (a ``VecNormalize``'s statistics),

and the metadata ``format`` = ``synergrasp-mlp-v1``, ``activation`` = ``tanh`` | ``relu`` and, with
``obs_rms``, ``obs_clip`` and ``obs_epsilon`` (decimal numbers). The action is
``clip(W_a h_L + b_a, -1, 1)`` with ``h_0 = x``, ``h_(i+1) = act(W_i h_i + b_i)``, x the observation,
normalised as ``clip((obs - mean) / sqrt(var + eps), -clip, clip)`` when ``obs_rms`` is there.

A safetensors file is: an 8-byte little-endian header length N, N bytes of JSON (``{"__metadata__":
{str: str}, name: {"dtype", "shape", "data_offsets": [begin, end]}}``, padded with spaces to a
multiple of 8), then the tensors' bytes, contiguous, little-endian, row-major. Writing it here
keeps ``python -m synergrasp.export`` free of dependencies beyond numpy.
"""

from __future__ import annotations

import json
import math
import os
import struct
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["FORMAT", "MlpActor", "write_safetensors", "read_safetensors"]

#: The value of the metadata key ``format``.
FORMAT = "synergrasp-mlp-v1"

_DTYPES = {"F32": np.dtype("<f4"), "F64": np.dtype("<f8"), "I64": np.dtype("<i8"), "I32": np.dtype("<i4")}
_ACTIVATIONS = ("tanh", "relu")


def write_safetensors(path: str | os.PathLike[str], tensors: Mapping[str, np.ndarray], metadata: Mapping[str, str]) -> None:
    """Writes ``tensors`` (f32, in the order given) and ``metadata`` (str -> str) as a safetensors
    file, atomically (a temporary file beside ``path``, then renamed)."""
    header: dict[str, object] = {"__metadata__": {str(k): str(v) for k, v in metadata.items()}}
    blobs = []
    offset = 0
    for name, value in tensors.items():
        a = np.ascontiguousarray(value, dtype="<f4")
        if not np.isfinite(a).all():
            raise ValueError(f"tensor {name!r} has non-finite values")
        raw = a.tobytes(order="C")
        header[name] = {"dtype": "F32", "shape": list(a.shape), "data_offsets": [offset, offset + len(raw)]}
        offset += len(raw)
        blobs.append(raw)
    text = json.dumps(header, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 8)
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        f.write(struct.pack("<Q", len(text)))
        f.write(text)
        for raw in blobs:
            f.write(raw)
    os.replace(tmp, path)


def read_safetensors(path: str | os.PathLike[str]) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """Reads a safetensors file: its tensors (numpy arrays) and its metadata.

    Raises:
        ValueError: the file is not a well-formed safetensors file.
    """
    data = Path(path).read_bytes()
    if len(data) < 8:
        raise ValueError(f"{path}: not a safetensors file ({len(data)} bytes)")
    (n,) = struct.unpack("<Q", data[:8])
    if 8 + n > len(data):
        raise ValueError(f"{path}: not a safetensors file (header of {n} bytes in a file of {len(data)})")
    try:
        header = json.loads(data[8 : 8 + n])
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ValueError(f"{path}: not a safetensors file (header: {e})") from None
    body = memoryview(data)[8 + n :]
    metadata = header.pop("__metadata__", None) or {}
    tensors = {}
    for name, spec in header.items():
        dtype = _DTYPES.get(spec.get("dtype"))
        if dtype is None:
            raise ValueError(f"{path}: tensor {name!r} has the unsupported dtype {spec.get('dtype')!r}")
        begin, end = spec["data_offsets"]
        shape = tuple(int(s) for s in spec["shape"])
        if not 0 <= begin <= end <= len(body) or end - begin != math.prod(shape) * dtype.itemsize:
            raise ValueError(f"{path}: tensor {name!r} has the data offsets {begin}..{end} for shape {shape}")
        tensors[name] = np.frombuffer(body[begin:end], dtype=dtype).reshape(shape).copy()
    return tensors, dict(metadata)


@dataclass
class MlpActor:
    """A deterministic MLP actor in the ``synergrasp-mlp-v1`` layout, with a numpy forward pass.

    Attributes:
        layers: ``(weight [out, in], bias [out])`` of the hidden layers, in order.
        action: ``(weight [action_dim, last], bias [action_dim])`` of the output layer.
        activation: ``"tanh"`` or ``"relu"``, of every hidden layer.
        obs_rms: ``(mean, var)`` of a ``VecNormalize``, or None.
        obs_clip, obs_epsilon: the ``VecNormalize``'s ``clip_obs`` and ``epsilon`` (with obs_rms).
        extra_metadata: further metadata entries written into the file (str -> str).
    """

    layers: list[tuple[np.ndarray, np.ndarray]]
    action: tuple[np.ndarray, np.ndarray]
    activation: str
    obs_rms: tuple[np.ndarray, np.ndarray] | None = None
    obs_clip: float = 10.0
    obs_epsilon: float = 1e-8
    extra_metadata: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.activation not in _ACTIVATIONS:
            raise ValueError(f"activation {self.activation!r}; valid: {', '.join(_ACTIVATIONS)}")
        width = self.action[0].shape[1]
        for i, (w, b) in reversed(list(enumerate(self.layers))):
            if w.ndim != 2 or b.shape != (w.shape[0],) or w.shape[0] != width:
                raise ValueError(f"layer mlp.{i}: weight {w.shape}, bias {b.shape}, the next layer takes {width}")
            width = w.shape[1]
        if self.action[1].shape != (self.action[0].shape[0],):
            raise ValueError(f"action layer: weight {self.action[0].shape}, bias {self.action[1].shape}")
        if self.obs_rms is not None and (self.obs_rms[0].shape != (width,) or self.obs_rms[1].shape != (width,)):
            raise ValueError(f"obs_rms: mean {self.obs_rms[0].shape}, var {self.obs_rms[1].shape} for {width} inputs")

    @property
    def obs_dim(self) -> int:
        """Length of the observation the actor takes."""
        return int(self.layers[0][0].shape[1] if self.layers else self.action[0].shape[1])

    @property
    def action_dim(self) -> int:
        """Length of the action it returns."""
        return int(self.action[0].shape[0])

    def tensors(self) -> dict[str, np.ndarray]:
        """The file's tensors by name (f32)."""
        out: dict[str, np.ndarray] = {}
        for i, (w, b) in enumerate(self.layers):
            out[f"mlp.{i}.weight"] = np.asarray(w, np.float32)
            out[f"mlp.{i}.bias"] = np.asarray(b, np.float32)
        out["action.weight"] = np.asarray(self.action[0], np.float32)
        out["action.bias"] = np.asarray(self.action[1], np.float32)
        if self.obs_rms is not None:
            out["obs_rms.mean"] = np.asarray(self.obs_rms[0], np.float32)
            out["obs_rms.var"] = np.asarray(self.obs_rms[1], np.float32)
        return out

    def metadata(self) -> dict[str, str]:
        """The file's metadata (the format's keys after the extra ones, so they win)."""
        meta = dict(self.extra_metadata)
        meta["format"] = FORMAT
        meta["activation"] = self.activation
        if self.obs_rms is not None:
            meta["obs_clip"] = repr(float(self.obs_clip))
            meta["obs_epsilon"] = repr(float(self.obs_epsilon))
        return meta

    def save(self, path: str | os.PathLike[str]) -> None:
        """Writes the ``synergrasp-mlp-v1`` file."""
        write_safetensors(path, self.tensors(), self.metadata())

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> MlpActor:
        """Reads a ``synergrasp-mlp-v1`` file (the checks of the Rust loader, in Python).

        Raises:
            ValueError: not such a file, or its tensors do not fit together.
        """
        tensors, meta = read_safetensors(path)
        if meta.get("format") != FORMAT:
            raise ValueError(f"{path}: metadata `format` is {meta.get('format')!r}, expected {FORMAT!r}")
        missing = [k for k in ("action.weight", "action.bias") if k not in tensors]
        if missing:
            raise ValueError(f"{path}: tensor(s) {missing} missing")
        layers = []
        while f"mlp.{len(layers)}.weight" in tensors:
            i = len(layers)
            layers.append((tensors[f"mlp.{i}.weight"].astype(np.float32), tensors[f"mlp.{i}.bias"].astype(np.float32)))
        obs_rms = None
        clip, eps = 10.0, 1e-8
        if "obs_rms.mean" in tensors:
            obs_rms = (tensors["obs_rms.mean"].astype(np.float32), tensors["obs_rms.var"].astype(np.float32))
            clip, eps = float(meta["obs_clip"]), float(meta["obs_epsilon"])
        extra = {k: v for k, v in meta.items() if k not in ("format", "activation", "obs_clip", "obs_epsilon")}
        return cls(
            layers=layers,
            action=(tensors["action.weight"].astype(np.float32), tensors["action.bias"].astype(np.float32)),
            activation=meta.get("activation", ""),
            obs_rms=obs_rms,
            obs_clip=clip,
            obs_epsilon=eps,
            extra_metadata=extra,
        )

    def predict(self, obs: np.ndarray) -> np.ndarray:
        """The deterministic action(s) for observation(s) ``obs`` (``[obs_dim]`` or ``[n, obs_dim]``),
        computed in f32 as the Rust ``Mlp`` does."""
        x = np.asarray(obs, np.float32)
        if x.shape[-1] != self.obs_dim:
            raise ValueError(f"the actor takes observations of {self.obs_dim} values, got shape {x.shape}")
        if self.obs_rms is not None:
            mean, var = self.obs_rms
            scale = (np.float32(1.0) / np.sqrt(var + np.float32(self.obs_epsilon))).astype(np.float32)
            x = np.clip((x - mean) * scale, -np.float32(self.obs_clip), np.float32(self.obs_clip))
        act = np.tanh if self.activation == "tanh" else (lambda v: np.maximum(v, np.float32(0)))
        h = x
        for w, b in self.layers:
            h = act(h @ w.T + b)
        return np.clip(h @ self.action[0].T + self.action[1], -1.0, 1.0).astype(np.float32)
