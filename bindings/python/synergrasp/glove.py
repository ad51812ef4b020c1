"""Real recordings in: CSV files of a force-sensing glove to a data set, as ``synergrasp import``.

A recording folder holds one CSV file per grasp and ``manifest.csv``:

- each CSV: one row per sample, the time in seconds, then the 18 forces in newtons; commas
  separate fields, blank lines and lines starting with ``#`` are skipped; an optional header row
  names the columns (``time_s`` and the channel names of ``synergrasp list channels``, in any
  order; without names the columns are by position); times increase strictly;
- ``manifest.csv``: the header ``file,grasp_type,object``, then one row per grasp: the CSV's name
  relative to the folder, the grasp type (a name of ``synergrasp list grasps`` or its Feix id)
  and the object (a name of ``synergrasp list objects`` or its index).

Each recording is cut from first contact (the total force first above ``contact_threshold_n``)
to the stable grasp (the first time from which the total force stays within the plateau times
1 +- ``stable_tolerance`` for ``stable_window_s``; the plateau is its mean over the last
``plateau_window_s``), resampled to 46 steps and divided by ``max_force_n``. The result is a data
set in the format of ``synergrasp demos`` that ``synergrasp train-dynamic``, ``evaluate`` and the
environment's model options take. ``docs/glove-sample/`` is a folder in this format, written from
simulated grasps by ``synergrasp export-csv``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from . import _native
from ._outputs import check_file
from .errors import SynergraspError

__all__ = ["GloveImportError", "import_glove"]

PathLike = str | os.PathLike[str]


class GloveImportError(SynergraspError, ValueError):
    """The importer refused a recording folder: a missing or malformed manifest or CSV file, an
    unknown grasp type or object, a recording without first contact, a force above
    ``max_force_n``; the message names the file and line."""


def import_glove(
    csv_dir: PathLike,
    out: PathLike,
    *,
    max_force_n: float | None = None,
    contact_threshold_n: float = 0.2,
    stable_tolerance: float = 0.05,
    stable_window_s: float = 0.2,
    plateau_window_s: float = 0.2,
    force: bool = False,
) -> dict[str, Any]:
    """Imports a recording folder into a data set file (``synergrasp import --csv DIR --out FILE``).

    Args:
        csv_dir: The recording folder (its ``manifest.csv`` and CSV files, see the module docs).
        out: The data set to write (``.npz``).
        max_force_n: The force (N) that 1.0 stands for; None: the largest resampled force.
        contact_threshold_n: First contact: the total force first above this (N).
        stable_tolerance: Half-width of the stability band, a fraction of the plateau.
        stable_window_s: How long the total force must stay in the band (s).
        plateau_window_s: The plateau is the mean total force over this last part (s).
        force: Overwrite ``out`` if it exists.

    Returns:
        ``grasps`` (count), ``max_force_n``, and per grasp ``grasp_type`` (Feix ids),
        ``object_id`` and ``duration_s`` (first contact to stable grasp, s).

    Raises:
        FileNotFoundError: ``csv_dir`` is not a folder.
        synergrasp._outputs.OutputError: ``out`` exists (without ``force``), is a folder, or lies
            in the shipped assets.
        GloveImportError: The importer refused the folder (the message says which file and why).
    """
    folder = Path(csv_dir)
    if not folder.is_dir():
        raise FileNotFoundError(f"csv_dir {os.fspath(csv_dir)!r}: no such folder")
    target = Path(out)
    check_file("out", target, force)
    try:
        text = _native.import_glove_json(
            str(folder), str(target), max_force_n, contact_threshold_n, stable_tolerance, stable_window_s, plateau_window_s
        )
    except ValueError as e:
        raise GloveImportError(str(e)) from None
    return json.loads(text)
