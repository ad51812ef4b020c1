"""Where the command-line tools may write (the rule of ``synergrasp``'s Rust commands too).

A mistyped input path must not destroy the input: an existing file is not overwritten, nor a
non-empty folder written into, without ``--force``; and nothing is written into the shipped
assets (``env/assets/`` of the checkout the native module was built from, embedded by its next
build). Each check runs before any work starts, so a refusal costs nothing.
"""

from __future__ import annotations

from pathlib import Path

from . import _native


class OutputError(ValueError):
    """An output path that the rule above refuses; the message says why and what to do."""


def _check_place(option: str, path: Path) -> None:
    assets = Path(_native.SHIPPED_ASSETS_DIR)
    if assets.is_dir() and path.resolve().is_relative_to(assets.resolve()):
        raise OutputError(f"{option} {path}: that is inside the shipped assets ({assets.resolve()}), which no Python command writes; choose another path")


def check_file(option: str, path: Path, force: bool) -> None:
    """A file that will be written."""
    _check_place(option, path)
    if path.is_dir():
        raise OutputError(f"{option} {path}: is a folder; it names a file to write")
    if path.exists() and not force:
        raise OutputError(f"{option} {path}: the file exists; pass --force to overwrite it")


def check_folder(option: str, path: Path, force: bool) -> None:
    """A folder that files will be written into (created if missing)."""
    _check_place(option, path)
    if path.exists() and not path.is_dir():
        raise OutputError(f"{option} {path}: is a file; it names a folder to write into")
    if path.is_dir() and any(path.iterdir()) and not force:
        raise OutputError(f"{option} {path}: the folder is not empty; pass --force to write into it (files of the same names are replaced)")
