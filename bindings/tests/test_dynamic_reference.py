"""The Rust dynamic model (synergies/src/dynamic) against an independent PyTorch implementation.

A Rust example runs one forward and backward pass on a fixed batch and dumps weights, batch,
outputs and gradients; PyTorch (float64, autograd) recomputes them from the same weights and batch.
Forward outputs agree to 1e-5 (absolute; the values are O(1)), gradients to 1e-4 relative
(||g_rust - g_torch|| / ||g_torch|| per tensor).
"""
import json
import pathlib
import subprocess

import numpy as np
import pytest
import torch

from dynamic_torch_reference import PARAM_NAMES, forward, loss, read_safetensors

ROOT = pathlib.Path(__file__).resolve().parents[2]


def dump(tmp_path, activation):
    out = tmp_path / f"reference_{activation}.safetensors"
    subprocess.run(
        ["cargo", "run", "--release", "--quiet", "-p", "synergrasp-synergies", "--example", "dynamic_reference", "--", str(out), activation],
        check=True, cwd=ROOT,
    )
    return read_safetensors(out)


@pytest.mark.parametrize("activation", ["sigmoid", "tanh"])
def test_rust_forward_and_gradients_match_pytorch(tmp_path, activation):
    t, meta = dump(tmp_path, activation)
    meta = json.loads(meta["synergrasp"])
    assert meta["activation"] == activation
    p = {k: torch.tensor(t[k], dtype=torch.float64, requires_grad=True) for k in PARAM_NAMES}
    x = torch.tensor(t["x"], dtype=torch.float64)
    eps = torch.tensor(t["eps"], dtype=torch.float64)
    mu, lv, s, y = forward(p, x, eps, activation)
    parts = loss(x, s, y, t["same"], t["other"], meta["alpha"], meta["beta"], meta["gamma"], meta["margin"])
    total = parts[0] + parts[1] + parts[2]
    total.backward()

    for name, ref in [("out.mu", mu), ("out.logvar", lv), ("out.s", s), ("out.y", y)]:
        err = np.abs(t[name].astype(np.float64) - ref.detach().numpy()).max()
        print(f"{activation}: {name} max abs error {err:.3e}")
        assert err < 1e-5, f"{name}: max abs error {err:.3e}"
    ref_loss = np.array([float(v.detach()) for v in parts])
    assert ref_loss[1] > 0 and ref_loss[2] > 0, "both latent terms are active on this batch"
    np.testing.assert_allclose(t["out.loss"].astype(np.float64), ref_loss, rtol=1e-5, atol=1e-8)

    worst = 0.0
    for k in PARAM_NAMES:
        g_ref = p[k].grad.numpy()
        g = t[f"grad.{k}"].astype(np.float64)
        rel = np.linalg.norm(g - g_ref) / np.linalg.norm(g_ref)
        worst = max(worst, rel)
        assert rel < 1e-4, f"gradient of {k}: relative error {rel:.3e}"
    print(f"{activation}: worst relative gradient error {worst:.3e}")
