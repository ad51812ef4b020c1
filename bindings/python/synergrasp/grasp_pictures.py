"""Pictures of grasps to look at: the pre-shape and the held grasp of (object, grasp type) pairs.

    python -m synergrasp.grasp_pictures --object can --grasp large_diameter --out can.png
    python -m synergrasp.grasp_pictures --contact-sheet docs/grasps

A pair's picture has four panels: the pre-shape (the episode's start, seed 0) and the grasp at the
end of the episode under the human prior (residual mode, the zero action: the grasp type's mean
pattern), each from the scene's ``grasp_right`` and ``grasp_left`` cameras (close, turned to the hand), with the required contacts
of the type's taxonomy entry that the last step's touch readings do not carry (under 0.5 N) in
the caption. ``--contact-sheet DIR`` writes one such picture per afforded pair
(``DIR/<object>-<grasp>.png``) and ``DIR/contact_sheet.png``: every pair's held grasp from both
views, captioned. Rendering is offscreen (see :class:`synergrasp.GraspEnv`: ``MUJOCO_GL``, or
the first backend that draws).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from ._outputs import OutputError, check_file, check_folder
from .env import GraspEnv

VIEWS = ("grasp_right", "grasp_left")
CAPTION_PX = 22


def pair_frames(obj: str, grasp: str, size: int = 320, seed: int = 0) -> tuple[list[np.ndarray], list[str], bool]:
    """The four frames of a pair (pre-shape front, pre-shape front_left, held front, held
    front_left), the required contacts not carried at the end, and whether the object was held
    to the end (not dropped)."""
    from . import _native
    from ._render import SceneRenderer

    env = GraspEnv(object=obj, grasp_type=grasp, action_mode="residual", size_scale_range=[1.0, 1.0])
    renderers = [SceneRenderer(size, size, view) for view in VIEWS]
    try:

        def frames() -> list[np.ndarray]:
            info = env._native.info()
            state = (env._native.scene_xml, env._native.qpos(), env._native.mocap_pos(), env._native.mocap_quat())
            return [r.render((info["object"], info["grasp_type"]), *state) for r in renderers]

        env.reset(seed=seed)
        shots = frames()
        zero = np.zeros(env.action_space.shape, np.float32)
        done, info = False, {}
        while not done:
            _, _, terminated, truncated, info = env.step(zero)
            done = terminated or truncated
        shots += frames()
        missing = _native.missing_contacts(grasp, [float(v) for v in info["measured_forces"]])
        return shots, missing, not info["dropped"]
    finally:
        for r in renderers:
            r.close()
        env.close()


def _caption(img: Image.Image, text: str) -> Image.Image:
    out = Image.new("RGB", (img.width, img.height + CAPTION_PX), "white")
    out.paste(img, (0, CAPTION_PX))
    ImageDraw.Draw(out).text((4, 4), text, fill="black")
    return out


def _row(frames: list[np.ndarray]) -> Image.Image:
    return Image.fromarray(np.concatenate(frames, axis=1))


def pair_picture(obj: str, grasp: str, size: int = 320) -> tuple[Image.Image, Image.Image]:
    """The pair's four-panel picture (captioned) and its held grasp's two views (captioned)."""
    shots, missing, held = pair_frames(obj, grasp, size)
    status = "held" if held else "DROPPED"
    lacking = ", ".join(missing) if missing else "none"
    full = _caption(_row(shots), f"{obj} / {grasp}: pre-shape (left two), end of episode (right two), {status}; required, not carried: {lacking}")
    held_views = _caption(_row(shots[2:]), f"{obj} / {grasp} ({status}); missing: {lacking}")
    return full, held_views


def contact_sheet(folder: Path, size: int = 240, columns: int = 3) -> None:
    """Writes every afforded pair's picture and ``contact_sheet.png`` into ``folder``."""
    from . import _native

    pairs = _native.afforded_pairs()
    folder.mkdir(parents=True, exist_ok=True)
    tiles = []
    for k, (obj, grasp) in enumerate(pairs):
        print(f"[{k + 1}/{len(pairs)}] {obj} / {grasp}", file=sys.stderr, flush=True)
        full, held = pair_picture(obj, grasp, size)
        full.save(folder / f"{obj}-{grasp}.png")
        tiles.append(held)
    w, h = tiles[0].width, tiles[0].height
    rows = (len(tiles) + columns - 1) // columns
    sheet = Image.new("RGB", (columns * w, rows * h), "white")
    for k, t in enumerate(tiles):
        sheet.paste(t, ((k % columns) * w, (k // columns) * h))
    sheet.save(folder / "contact_sheet.png")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m synergrasp.grasp_pictures", description=__doc__.split("\n\n")[0])
    p.add_argument("--object", help="the object of one pair (with --grasp and --out)")
    p.add_argument("--grasp", help="the grasp type of one pair")
    p.add_argument("--out", type=Path, help="the PNG file of one pair's picture")
    p.add_argument("--contact-sheet", type=Path, metavar="DIR", help="write every afforded pair's picture and contact_sheet.png into DIR")
    p.add_argument("--size", type=int, default=320, help="pixels of one square panel (default 320; 240 on the contact sheet)")
    p.add_argument("--force", action="store_true", help="overwrite --out, or write into a non-empty --contact-sheet folder")
    a = p.parse_args(argv)
    try:
        if a.contact_sheet is not None:
            if a.object or a.grasp or a.out:
                p.error("--contact-sheet takes no --object, --grasp or --out")
            check_folder("--contact-sheet", a.contact_sheet, a.force)
            contact_sheet(a.contact_sheet, size=240 if a.size == 320 else a.size)
            print(f"wrote {a.contact_sheet}/contact_sheet.png and one picture per pair")
            return 0
        if not (a.object and a.grasp and a.out):
            p.error("give --object, --grasp and --out, or --contact-sheet DIR")
        if a.size < 64:
            p.error(f"--size {a.size}: at least 64")
        check_file("--out", a.out, a.force)
        full, _ = pair_picture(a.object, a.grasp, a.size)
        full.save(a.out)
        print(f"wrote {a.out}")
        return 0
    except OutputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
