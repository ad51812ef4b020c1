"""Shared set-up of the Python tests (run by scripts/test after scripts/setup installed the package)."""
import os
import pathlib
import subprocess

# mujoco reads MUJOCO_GL when it is first imported: offscreen Mesa unless the caller chose
os.environ.setdefault("MUJOCO_GL", "osmesa")
if os.environ["MUJOCO_GL"] == "osmesa":
    # before any test module imports mujoco (and so libOSMesa): triton imported after libOSMesa
    # crashes the process (two LLVMs), and torch imports triton when SB3 builds its optimiser
    try:
        import triton  # noqa: F401
    except ImportError:
        pass

import pytest  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def synergrasp_bin():
    """The `synergrasp` CLI binary, built (incrementally) from the same sources as the wheel."""
    subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "synergrasp-cli"], check=True, cwd=ROOT)
    return ROOT / "target" / "release" / "synergrasp"
