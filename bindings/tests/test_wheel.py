"""The installed native module finds the mujoco wheel's libmujoco through its rpath alone."""
import os
import pathlib
import shutil
import subprocess
import sys

import mujoco

import synergrasp
from synergrasp import _native

NATIVE = pathlib.Path(_native.__file__)
MUJOCO_LIB = pathlib.Path(mujoco.__file__).parent / "libmujoco.so.3.17.0"


def clean_env():
    env = {k: v for k, v in os.environ.items() if k not in ("LD_LIBRARY_PATH", "LD_PRELOAD")}
    return env


def test_rpath_points_at_the_mujoco_wheel():
    dynamic = subprocess.run(["readelf", "-d", NATIVE], check=True, capture_output=True, text=True).stdout
    assert "[libmujoco.so.3.17.0]" in dynamic  # NEEDED
    assert "$ORIGIN/../mujoco" in dynamic  # RUNPATH
    ldd = subprocess.run(["ldd", NATIVE], check=True, capture_output=True, text=True, env=clean_env()).stdout
    line = next(l for l in ldd.splitlines() if "libmujoco" in l)
    assert pathlib.Path(line.split("=>")[1].split("(")[0].strip()).resolve() == MUJOCO_LIB.resolve()


def test_import_without_ld_library_path_loads_one_libmujoco():
    code = (
        "import synergrasp, mujoco\n"
        "maps = open('/proc/self/maps').read().splitlines()\n"
        "libs = sorted({l.split()[-1] for l in maps if 'libmujoco' in l})\n"
        "print('\\n'.join(libs))\n"
        "env = synergrasp.GraspEnv(action_type='static'); env.reset(seed=0)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True, env=clean_env(), cwd="/").stdout
    libs = out.split()
    assert len(libs) == 1 and pathlib.Path(libs[0]).resolve() == MUJOCO_LIB.resolve()


def test_import_synergrasp_is_light():
    code = "import sys, synergrasp; print(' '.join(m for m in ('torch', 'stable_baselines3', 'mujoco') if m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True, env=clean_env(), cwd="/").stdout
    assert out.strip() == ""


def test_package_files():
    pkg = pathlib.Path(synergrasp.__file__).parent
    assert (pkg / "py.typed").exists() and (pkg / "_native.pyi").exists()
    assert NATIVE.name.endswith(".abi3.so")


def test_import_without_the_mujoco_wheel_beside_it_says_to_run_setup(tmp_path):
    # the package copied where no mujoco wheel lies beside it: its rpath finds no libmujoco
    shutil.copytree(pathlib.Path(synergrasp.__file__).parent, tmp_path / "synergrasp")
    code = "import sys; sys.path.insert(0, sys.argv[1]); import synergrasp"
    r = subprocess.run([sys.executable, "-c", code, str(tmp_path)], capture_output=True, text=True, env=clean_env(), cwd="/")
    assert r.returncode != 0
    assert "Run scripts/setup" in r.stderr, r.stderr
    assert "libmujoco.so.3.17.0" in r.stderr, r.stderr
