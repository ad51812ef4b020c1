"""synergrasp.evaluation.evaluate against `synergrasp evaluate --out` on a small recording.

The two run the same Rust implementation, so the dictionaries must be equal: the tolerance is
zero (every float bit for bit, as both are parsed from the same JSON text by json.loads).
"""
import json
import subprocess

import pytest

import synergrasp
from synergrasp.evaluation import EvaluationError, evaluate

TIMEOUT = 900


def run(cmd):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=TIMEOUT)
    assert r.returncode == 0, r.stderr
    return r


@pytest.fixture(scope="module")
def recording(synergrasp_bin, tmp_path_factory):
    """24 demonstrations (one pilot grasp per pair) and a dynamic model trained on them for 2 + 2
    epochs, with its per-type models."""
    d = tmp_path_factory.mktemp("evaluation")
    run([synergrasp_bin, "demos", "--out", d / "demos.npz", "--grasps", "24", "--pilot", "1", "--seed", "3"])
    run([synergrasp_bin, "train-dynamic", "--data", d / "demos.npz", "--out", d / "dynamic.safetensors",
         "--save-temporal", d / "temporal.safetensors", "--epochs-pretrain", "2", "--epochs-full", "2"])
    return d


def cli_evaluate(synergrasp_bin, d, name, *extra):
    out = d / f"{name}.json"
    run([synergrasp_bin, "evaluate", "--data", d / "demos.npz", "--out", out, "--force", *extra])
    return json.loads(out.read_text())


def test_the_python_evaluation_is_the_clis_json(recording, synergrasp_bin):
    d = recording
    cli = cli_evaluate(synergrasp_bin, d, "static", "--k", "6", "--seed", "2")
    py = evaluate(d / "demos.npz", k=6, seed=2)
    assert py == cli
    assert set(py) == {"static", "recording", "pair_means", "grasp_quality", "contacts"}
    assert py["static"]["k"] == 6 and py["static"]["num_grasps"] == 24


def test_with_the_dynamic_model_too(recording, synergrasp_bin):
    d = recording
    model, temporal = d / "dynamic.safetensors", d / "temporal.safetensors"
    cli = cli_evaluate(synergrasp_bin, d, "dynamic", "--dynamic", model, "--dynamic-temporal", temporal)
    py = synergrasp.evaluation.evaluate(str(d / "demos.npz"), dynamic=model, dynamic_temporal=str(temporal))
    assert py == cli
    assert py["dynamic"]["num_grasps"] == 24 and "dynamic" in py["grasp_quality"]["variants"]


def test_errors_are_python_exceptions_that_name_the_problem(recording, tmp_path):
    d = recording
    with pytest.raises(FileNotFoundError, match="missing.npz"):
        evaluate(tmp_path / "missing.npz")
    with pytest.raises(ValueError, match="dynamic_temporal needs dynamic"):
        evaluate(d / "demos.npz", dynamic_temporal=d / "temporal.safetensors")
    with pytest.raises(EvaluationError, match="k must be"):
        evaluate(d / "demos.npz", k=0)
    # the shipped dynamic model was trained on another data set: its hash is named
    shipped = f"{synergrasp._native.SHIPPED_ASSETS_DIR}/models/dynamic.safetensors"
    with pytest.raises(EvaluationError, match="hash") as e:
        evaluate(d / "demos.npz", dynamic=shipped)
    assert isinstance(e.value, synergrasp.SynergraspError) and isinstance(e.value, ValueError)
    # a file that is not a data set
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip file")
    with pytest.raises(EvaluationError):
        evaluate(bad)
    # more synergies than channels: the library's refusal, as a Python exception
    with pytest.raises(EvaluationError):
        evaluate(d / "demos.npz", k=19)
