"""An independent PyTorch implementation of synergrasp's dynamic model (the LSTM autoencoder).

Written from the maths of `synergies/src/dynamic/mod.rs` only: the LSTM cell by hand (gates i, f,
g, o; one bias; `act` = sigmoid or tanh for the candidate and the cell output, as nn.LSTM cannot
do sigmoid), autograd for the gradients. Used by test_dynamic_reference.py and bench/dynamic_epoch.py.
"""
import json
import struct

import numpy as np
import torch

PARAM_NAMES = [
    "enc1.w_ih", "enc1.w_hh", "enc1.b",
    "enc2.w_ih", "enc2.w_hh", "enc2.b",
    "mu.w", "mu.b", "logvar.w", "logvar.b",
    "dec1.w_ih", "dec1.w_hh", "dec1.b",
    "dec2.w_ih", "dec2.w_hh", "dec2.b",
    "out.w", "out.b",
]

_DTYPES = {"F32": np.float32, "F64": np.float64, "I64": np.int64}


def read_safetensors(path):
    """(tensors as numpy arrays, metadata dict) of a safetensors file, with numpy alone."""
    raw = open(path, "rb").read()
    (n,) = struct.unpack("<Q", raw[:8])
    header = json.loads(raw[8:8 + n])
    meta = header.pop("__metadata__", {})
    base = 8 + n
    out = {}
    for name, info in header.items():
        a, b = info["data_offsets"]
        out[name] = np.frombuffer(raw[base + a:base + b], dtype=_DTYPES[info["dtype"]]).reshape(info["shape"]).copy()
    return out, meta


def _act(name):
    return torch.sigmoid if name == "sigmoid" else torch.tanh


def lstm(x, w_ih, w_hh, b, act):
    """x [T, B, I] -> h [T, B, H] from zero state."""
    steps, batch, _ = x.shape
    hidden = w_hh.shape[1]
    h = x.new_zeros(batch, hidden)
    c = x.new_zeros(batch, hidden)
    xp = x @ w_ih.T + b
    outs = []
    for t in range(steps):
        z = xp[t] + h @ w_hh.T
        i, f, g, o = z.split(hidden, dim=1)
        i, f, g, o = torch.sigmoid(i), torch.sigmoid(f), act(g), torch.sigmoid(o)
        c = f * c + i * g
        h = o * act(c)
        outs.append(h)
    return torch.stack(outs)


def forward(p, x, eps, activation):
    """Encoder, sample, decoder: (mu, logvar, s, y), all [T, B, .]."""
    act = _act(activation)
    h1 = lstm(x, p["enc1.w_ih"], p["enc1.w_hh"], p["enc1.b"], act)
    h2 = lstm(h1, p["enc2.w_ih"], p["enc2.w_hh"], p["enc2.b"], act)
    mu = h2 @ p["mu.w"].T + p["mu.b"]
    lv = h2 @ p["logvar.w"].T + p["logvar.b"]
    s = mu + eps * torch.exp(0.5 * lv)
    h3 = lstm(s, p["dec1.w_ih"], p["dec1.w_hh"], p["dec1.b"], act)
    h4 = lstm(h3, p["dec2.w_ih"], p["dec2.w_hh"], p["dec2.b"], act)
    y = h4 @ p["out.w"].T + p["out.b"]
    return mu, lv, s, y


def loss(x, s, y, same, other, alpha, beta, gamma, margin):
    """(recon, same, other): alpha MSE(f, f_hat) + beta t MSE(s, s_same) + gamma max(0, d - t MSE(s, s_other)),
    per step, averaged over the B x T steps; a partner index of -1 means none."""
    steps, batch, _ = x.shape
    n = steps * batch
    t = torch.arange(steps, dtype=x.dtype) / (steps - 1)
    recon = alpha * ((y - x) ** 2).mean()
    l_same = x.new_zeros(())
    l_other = x.new_zeros(())
    for b in range(batch):
        if same[b] >= 0 and beta != 0.0:
            m = ((s[:, b] - s[:, int(same[b])]) ** 2).mean(dim=1)
            l_same = l_same + beta * (t * m).sum() / n
        if other[b] >= 0 and gamma != 0.0:
            m = ((s[:, b] - s[:, int(other[b])]) ** 2).mean(dim=1)
            l_other = l_other + gamma * torch.clamp(margin - t * m, min=0.0).sum() / n
    return recon, l_same, l_other


def init_params(seed, dtype=torch.float32):
    """Parameters of the same shapes (for the speed comparison; values from torch's generator)."""
    g = torch.Generator().manual_seed(seed)
    shapes = {
        "enc1.w_ih": (72, 18), "enc1.w_hh": (72, 18), "enc1.b": (72,),
        "enc2.w_ih": (52, 18), "enc2.w_hh": (52, 13), "enc2.b": (52,),
        "mu.w": (8, 13), "mu.b": (8,), "logvar.w": (8, 13), "logvar.b": (8,),
        "dec1.w_ih": (52, 8), "dec1.w_hh": (52, 13), "dec1.b": (52,),
        "dec2.w_ih": (72, 13), "dec2.w_hh": (72, 18), "dec2.b": (72,),
        "out.w": (18, 18), "out.b": (18,),
    }
    return {k: ((torch.rand(v, generator=g, dtype=dtype) * 2 - 1) * 0.25).requires_grad_() for k, v in shapes.items()}
