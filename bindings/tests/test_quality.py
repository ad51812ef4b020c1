"""synergrasp.quality against the `synergrasp quality` CLI, and its errors.

Python and the CLI run the same Rust code (synergrasp-quality) on the same float64 inputs, and
the CLI prints each figure as the shortest decimal that reads back as the same double, so the
figures must agree bit for bit (compared with ==, not a tolerance). The Simox mode has no CLI: it
is checked against the reference table that quality/tests/quality_simox.rs checks the Rust
crate against, to that table's 3 decimals.
"""

from __future__ import annotations

import json
import math
import subprocess

import numpy as np
import pytest

import synergrasp
from synergrasp import quality
from synergrasp.errors import InvalidValueError


def _cylinder_grasp(rng: np.random.Generator, n: int, r: float, hh: float) -> dict:
    a = rng.uniform(0.0, 2 * np.pi, n)
    z = rng.uniform(-hh, hh, n)
    positions = np.stack([r * np.cos(a), r * np.sin(a), z], axis=1)
    normals = np.stack([-np.cos(a), -np.sin(a), np.zeros(n)], axis=1)
    return {"positions": positions, "normals": normals, "forces": rng.uniform(0.5, 10.0, n)}


def _sphere_grasp(rng: np.random.Generator, n: int, r: float, center: np.ndarray) -> dict:
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    tilt = 0.2 * rng.normal(size=(n, 3))
    return {"positions": center + r * u, "normals": -u + tilt, "forces": rng.uniform(0.2, 10.0, n)}


def _grasps() -> list[dict]:
    """A few grasps with their parameters: wraps, fingertip sets, a pinch, zero forces."""
    rng = np.random.default_rng(28)
    out = []
    for k in range(4):
        g = _cylinder_grasp(rng, 18, 0.03, 0.06)
        g.update(center=np.zeros(3), friction=0.5, cone_edges=8, torque_scale=1 / math.hypot(0.03, 0.06))
        out.append(g)
        c = rng.uniform(-0.5, 0.5, 3)
        g = _sphere_grasp(rng, 3 + 4 * k, 0.04, c)
        g.update(center=c, friction=0.3 + 0.2 * k, cone_edges=4 + 2 * k, torque_scale=25.0)
        out.append(g)
    # two antipodal contacts: not full-dimensional, every figure 0
    out.append(
        {
            "positions": np.array([[0.03, 0, 0], [-0.03, 0, 0]]),
            "normals": np.array([[-1.0, 0, 0], [1.0, 0, 0]]),
            "forces": np.array([1.0, 2.0]),
            "center": np.zeros(3),
            "friction": 0.5,
            "cone_edges": 8,
            "torque_scale": 1 / 0.03,
        }
    )
    # some contacts without force (left out), unnormalised normals
    g = _cylinder_grasp(rng, 10, 0.03, 0.06)
    g["forces"][[1, 4]] = 0.0
    g["normals"] *= 3.5
    g.update(center=np.array([0.0, 0.0, 0.01]), friction=0.8, cone_edges=6, torque_scale=15.0)
    out.append(g)
    return out


def _problem_json(g: dict) -> dict:
    return {
        "contacts": [
            {"position": p.tolist(), "normal": n.tolist(), "force": float(f)}
            for p, n, f in zip(g["positions"], g["normals"], g["forces"])
        ],
        "friction": g["friction"],
        "cone_edges": g["cone_edges"],
        "center": g["center"].tolist(),
        "torque_scale": g["torque_scale"],
    }


def _kwargs(g: dict) -> dict:
    return {k: g[k] for k in ("friction", "cone_edges", "torque_scale")}


def test_figures_equal_the_cli_bit_for_bit(tmp_path, synergrasp_bin):
    grasps = _grasps()
    problems = tmp_path / "problems.json"
    # json writes floats as repr, which reads back as the same double
    problems.write_text(json.dumps([_problem_json(g) for g in grasps]))
    run = subprocess.run([str(synergrasp_bin), "quality", "--input", str(problems)], capture_output=True, text=True, check=True)
    cli = json.loads(run.stdout)
    assert len(cli) == len(grasps)
    closures = 0
    for i, (g, want) in enumerate(zip(grasps, cli)):
        args = (g["positions"], g["normals"], g["forces"], g["center"])
        got = quality.evaluate(*args, **_kwargs(g))
        assert got == want, f"grasp {i}: {got} vs the CLI's {want}"
        assert quality.epsilon(*args, **_kwargs(g)) == want["epsilon"]
        assert quality.epsilon_unit(*args, **_kwargs(g)) == want["epsilon_unit"]
        assert quality.epsilon_cone(*args, **_kwargs(g)) == want["epsilon_cone"]
        assert quality.force_closure(*args, **_kwargs(g)) is want["force_closure"]
        closures += want["force_closure"]
        assert want["epsilon_cone"] >= want["epsilon"]
    # both answers are tested
    assert 0 < closures < len(grasps)
    assert cli[-2] == {"epsilon": 0.0, "epsilon_unit": 0.0, "epsilon_cone": 0.0, "force_closure": False}


def test_array_likes_and_defaults():
    g = _grasps()[0]
    # lists and int arrays are converted; the defaults are the Rust QualityParams' (and the CLI's
    # problem files must give every field)
    assert (quality.DEFAULT_FRICTION, quality.DEFAULT_CONE_EDGES, quality.DEFAULT_TORQUE_SCALE) == (0.5, 8, 1.0)
    a = quality.epsilon(g["positions"].tolist(), g["normals"].tolist(), g["forces"].tolist(), [0, 0, 0])
    b = quality.epsilon(g["positions"], g["normals"], g["forces"], np.zeros(3), friction=0.5, cone_edges=8, torque_scale=1.0)
    assert a == b > 0
    # a strided (non-contiguous) view reads the same numbers
    wide = np.zeros((18, 6))
    wide[:, ::2] = g["positions"]
    assert quality.epsilon(wide[:, ::2], g["normals"], g["forces"], np.zeros(3)) == b
    # reachable from the package
    assert synergrasp.quality.epsilon is quality.epsilon


def _ok():
    g = _grasps()[0]
    return [g["positions"], g["normals"], g["forces"], g["center"]]


@pytest.mark.parametrize(
    "index, value, message",
    [
        (0, np.zeros((18, 2)), r"positions: must have shape \(n, 3\), got \[18, 2\]"),
        (0, np.zeros(3), r"positions: must have shape \(n, 3\)"),
        (1, np.ones((17, 3)), r"normals: must have shape \(18, 3\), got \[17, 3\]"),
        (2, np.ones(17), r"forces: must have shape \(18,\)"),
        (2, np.ones((18, 1)), r"forces: must have shape \(18,\)"),
        (3, np.zeros(2), r"center: must have shape \(3,\), got \[2\]"),
    ],
)
def test_wrong_shapes_are_value_errors_naming_the_array(index, value, message):
    args = _ok()
    args[index] = value
    for f in (quality.epsilon, quality.epsilon_unit, quality.epsilon_cone, quality.force_closure, quality.evaluate):
        with pytest.raises(InvalidValueError, match=message) as e:
            f(*args)
        assert isinstance(e.value, ValueError)


def _with(index: int, row: int, value) -> list:
    """The valid arguments with entry `row` of argument `index` (a whole row for the arrays of
    contacts, a coordinate for the center) set to `value`."""
    args = [np.array(a, dtype=float) for a in _ok()]
    args[index][row] = value
    return args


@pytest.mark.parametrize(
    "args, message",
    [
        (_with(0, 3, np.nan), r"positions\[3\]: must be three finite numbers"),
        (_with(1, 5, np.inf), r"normals\[5\]: must be three finite numbers"),
        (_with(1, 2, 0.0), r"normals\[2\]: must not be the zero vector"),
        (_with(2, 4, -1.0), r"forces\[4\]: must be a finite number >= 0, got -1"),
        (_with(2, 0, np.nan), r"forces\[0\]: must be a finite number >= 0, got NaN"),
        (_with(3, 1, np.nan), r"center: must be three finite numbers"),
        (_with(0, 0, 1e200), r"positions\[0\]: its distance from center must be at most 1e150"),
    ],
)
def test_bad_values_are_value_errors_naming_array_and_index(args, message):
    for f in (quality.epsilon, quality.epsilon_cone, quality.evaluate):
        with pytest.raises(InvalidValueError, match=message):
            f(*args)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"friction": -0.1}, r"friction: must be a number in \[0, 100\]"),
        ({"friction": math.nan}, r"friction: must be a number in \[0, 100\]"),
        ({"friction": 1e3}, r"friction: must be a number in \[0, 100\]"),
        ({"cone_edges": 2}, r"cone_edges: must be at least 3"),
        ({"cone_edges": -5}, r"cone_edges: must be at least 3, got -5"),
        ({"cone_edges": 10**9}, r"cone_edges: .* exceed"),
        ({"torque_scale": 0.0}, r"torque_scale: must be a finite number > 0"),
        ({"torque_scale": math.inf}, r"torque_scale: must be a finite number > 0"),
    ],
)
def test_bad_parameters_are_value_errors(kwargs, message):
    with pytest.raises(InvalidValueError, match=message):
        quality.evaluate(*_ok(), **kwargs)


def test_not_numbers_are_errors_not_aborts():
    with pytest.raises(ValueError):
        quality.epsilon([["a", "b", "c"]], [[1, 0, 0]], [1.0], [0, 0, 0])
    with pytest.raises(TypeError):
        quality.epsilon(*_ok(), cone_edges=8.5)
    # no contacts at all: a valid problem, epsilon 0
    assert quality.evaluate(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros(0), np.zeros(3))["force_closure"] is False


R, H, SIDES = 0.03, 0.12, 32


def _cylinder_mesh():
    """The 32-sided cylinder of quality/tests/quality_simox.rs: vertices and one sample per triangle."""
    ang = [2 * math.pi * k / SIDES for k in range(SIDES + 1)]

    def rim(k, z):
        return [R * math.cos(ang[k]), R * math.sin(ang[k]), z]

    v = [[0.0, 0.0, -H / 2], [0.0, 0.0, H / 2]]
    for k in range(SIDES):
        v += [rim(k, -H / 2), rim(k, H / 2)]
    pts, nrm = [], []

    def centroid(a, b, c):
        return [(a[i] + b[i] + c[i]) / 3 for i in range(3)]

    for k in range(SIDES):
        mid = (ang[k] + ang[k + 1]) / 2
        n = [math.cos(mid), math.sin(mid), 0.0]
        a, b, c, d = rim(k, -H / 2), rim(k + 1, -H / 2), rim(k + 1, H / 2), rim(k, H / 2)
        pts += [centroid(a, b, c), centroid(a, c, d), centroid([0, 0, H / 2], d, c), centroid([0, 0, -H / 2], b, a)]
        nrm += [n, n, [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]
    return v, pts, nrm


def _side_contacts(deg):
    a = np.radians(deg)
    positions = np.stack([R * np.cos(a), R * np.sin(a), np.zeros_like(a)], axis=1)
    return positions, -positions / R, np.ones(len(deg))


@pytest.mark.parametrize("quirk, ows, eps3, classic3", [(True, 0.362, 0.600, 0.217), (False, 0.179, 0.507, 0.091)])
def test_simox_mode_reproduces_the_reference_table(quirk, ows, eps3, classic3):
    obj = quality.SimoxObject(*_cylinder_mesh(), quirk=quirk)
    assert abs(obj.torque_factor - 2 / H) < 1e-12
    assert abs(obj.ows - ows) <= 0.0005
    q = obj.quality(*_side_contacts([0.0, 120.0, 240.0]))
    assert abs(q["epsilon"] - eps3) <= 0.0005 and abs(q["classic"] - classic3) <= 0.0005
    assert q["force_closure"] is True
    assert obj.quality(*_side_contacts([0.0, 180.0])) == {"epsilon": 0.0, "gws": 0.0, "classic": 0.0, "force_closure": False}


def test_simox_errors_name_the_array():
    v, pts, nrm = _cylinder_mesh()
    bad = [list(n) for n in nrm]
    bad[7] = [0.0, 0.0, 0.0]
    with pytest.raises(InvalidValueError, match=r"sample_normals\[7\]: must be a finite non-zero vector"):
        quality.SimoxObject(v, pts, bad)
    with pytest.raises(InvalidValueError, match=r"sample_normals: must have shape \(128, 3\)"):
        quality.SimoxObject(v, pts, nrm[:-1])
    obj = quality.SimoxObject(v, pts, nrm)
    positions, normals, forces = _side_contacts([0.0, 120.0, 240.0])
    forces[1] = -2.0
    with pytest.raises(InvalidValueError, match=r"forces\[1\]: must be a finite number >= 0"):
        obj.quality(positions, normals, forces)
