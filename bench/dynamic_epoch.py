"""One training epoch of the dynamic model: Rust against the PyTorch reference, side by side.

    .venv/bin/python bench/dynamic_epoch.py [DATA.npz] [--epochs N]

Without DATA.npz, a synthetic data set of the paper's size (469 grasps, 7 types) is written to a
temporary file by the Rust example. Both sides run full-loss epochs (reconstruction + both latent
terms) over the same training grasps (the Rust split's), the Rust default batch size, with Adam (lr 1e-3) and global
gradient-norm clipping 0.5; PyTorch with torch.set_num_threads(1) and (2). The figure is the median
seconds per epoch after one warm-up epoch.
"""
import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np
import torch

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bindings" / "tests"))
from dynamic_torch_reference import PARAM_NAMES, forward, init_params, loss  # noqa: E402


def torch_epoch(p, opt, forces, types, train, batch_size, rng):
    order = rng.permutation(train)
    for k in range(0, len(order), batch_size):
        idx = order[k:k + batch_size]
        b = len(idx)
        x = torch.from_numpy(np.ascontiguousarray(forces[idx].transpose(1, 0, 2)))  # [T, B, 18]
        eps = torch.randn(x.shape[0], b, 8)
        same = np.full(b, -1)
        other = np.full(b, -1)
        for i in range(b):
            s = [j for j in range(b) if j != i and types[idx[j]] == types[idx[i]]]
            o = [j for j in range(b) if types[idx[j]] != types[idx[i]]]
            if s:
                same[i] = s[rng.integers(len(s))]
            if o:
                other[i] = o[rng.integers(len(o))]
        opt.zero_grad()
        _, _, s_lat, y = forward(p, x, eps, "sigmoid")
        r, ls, lo = loss(x, s_lat, y, same, other, 1.0, 0.05, 0.005, 0.15)
        (r + ls + lo).backward()
        torch.nn.utils.clip_grad_norm_(list(p.values()), 0.5)
        opt.step()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("data", nargs="?")
    ap.add_argument("--epochs", type=int, default=5)
    a = ap.parse_args()
    tmp = tempfile.TemporaryDirectory()
    data = a.data or str(pathlib.Path(tmp.name) / "synthetic.npz")
    cmd = ["cargo", "run", "--release", "--quiet", "-p", "synergrasp-synergies", "--example", "dynamic_epoch", "--", data, str(a.epochs)]
    if not a.data:
        cmd.append("--synthetic")
    rust = json.loads(subprocess.run(cmd, check=True, cwd=ROOT, capture_output=True, text=True).stdout)
    z = np.load(data)
    forces = z["forces"].astype(np.float32)
    types = z["grasp_type"]
    train = np.array(rust["train"])
    out = {"grasps": int(len(forces)), "train": int(len(train)), "batch_size": rust["batch_size"], "rust": rust["rust"], "torch": []}
    for threads in (1, 2):
        torch.set_num_threads(threads)
        torch.manual_seed(0)
        rng = np.random.default_rng(0)
        p = init_params(0)
        opt = torch.optim.Adam(list(p.values()), lr=1e-3)
        torch_epoch(p, opt, forces, types, train, rust["batch_size"], rng)
        times = []
        for _ in range(a.epochs):
            t0 = time.perf_counter()
            torch_epoch(p, opt, forces, types, train, rust["batch_size"], rng)
            times.append(time.perf_counter() - t0)
        times.sort()
        out["torch"].append({"threads": threads, "epoch_s": times[len(times) // 2], "epoch_s_min": times[0]})
        print(f"torch {torch.__version__}: threads {threads}: {times[len(times) // 2]:.4f} s per epoch (min {times[0]:.4f})", file=sys.stderr)
    best_rust = min(r["epoch_s"] for r in out["rust"])
    best_torch = min(t["epoch_s"] for t in out["torch"])
    out["speedup_best_rust_vs_best_torch"] = best_torch / best_rust
    for r in out["rust"]:
        print(f"rust: batch pieces {r['batch_chunks']}, threads {r['threads']}: {r['epoch_s']:.4f} s per epoch", file=sys.stderr)
    print(f"speed-up, fastest Rust against fastest PyTorch: {out['speedup_best_rust_vs_best_torch']:.2f}x", file=sys.stderr)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
