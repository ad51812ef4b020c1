"""synergrasp.import_glove: the shipped sample (docs/glove-sample, simulated grasps written by
`synergrasp export-csv`) imports to bitwise the data set that `synergrasp import` writes; bad
folders and outputs are errors that lose nothing."""
import subprocess
from pathlib import Path

import numpy as np
import pytest

import synergrasp
from synergrasp._outputs import OutputError
from synergrasp.glove import GloveImportError

SAMPLE = Path(__file__).resolve().parents[2] / "docs" / "glove-sample"


def test_the_sample_imports_as_the_command_line_does(tmp_path, synergrasp_bin):
    out = tmp_path / "py.npz"
    summary = synergrasp.import_glove(SAMPLE, out)
    rows = (SAMPLE / "manifest.csv").read_text().splitlines()[1:]
    assert summary["grasps"] == len(rows) == 16 and len(summary["duration_s"]) == 16
    names = [g for g, *_ in (r.split(",")[1:] for r in rows)]
    assert len(set(names)) == 16, "one grasp of each type"
    cli = tmp_path / "cli.npz"
    r = subprocess.run([synergrasp_bin, "import", "--csv", SAMPLE, "--out", cli], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    a, b = np.load(out), np.load(cli)
    assert sorted(a.files) == sorted(b.files)
    for k in a.files:
        assert np.array_equal(a[k], b[k]), k
    assert a["forces"].shape == (16, 46, 18) and a["forces"].max() == np.float32(1.0)
    assert summary["max_force_n"] == float(a["max_force_n"])
    # the importer's rules are keywords: a higher contact threshold starts the window later
    later = synergrasp.import_glove(SAMPLE, tmp_path / "later.npz", contact_threshold_n=1.0, max_force_n=summary["max_force_n"] * 2)
    assert all(d2 <= d1 + 1e-9 for d1, d2 in zip(summary["duration_s"], later["duration_s"]))
    assert later["max_force_n"] == summary["max_force_n"] * 2


def test_bad_folders_and_outputs_are_errors_that_write_nothing(tmp_path):
    with pytest.raises(FileNotFoundError):
        synergrasp.import_glove(tmp_path / "nowhere", tmp_path / "x.npz")
    existing = tmp_path / "exists.npz"
    existing.write_bytes(b"keep")
    with pytest.raises(OutputError, match="force"):
        synergrasp.import_glove(SAMPLE, existing)
    assert existing.read_bytes() == b"keep"
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / "manifest.csv").write_text("file,grasp_type,object\na.csv,tripodd,can\n")
    with pytest.raises(GloveImportError, match="unknown grasp type `tripodd`"):
        synergrasp.import_glove(bad, tmp_path / "y.npz")
    assert not (tmp_path / "y.npz").exists()
    with pytest.raises(GloveImportError, match="max_force_n"):
        synergrasp.import_glove(SAMPLE, tmp_path / "z.npz", max_force_n=0.5)
