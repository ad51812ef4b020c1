"""Shared set-up of the Python tests (run by scripts/test after scripts/setup installed the package)."""
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def synergrasp_bin():
    """The `synergrasp` CLI binary, built (incrementally) from the same sources as the wheel."""
    subprocess.run(["cargo", "build", "--release", "--quiet", "-p", "synergrasp-cli"], check=True, cwd=ROOT)
    return ROOT / "target" / "release" / "synergrasp"
