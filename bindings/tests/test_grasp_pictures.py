"""python -m synergrasp.grasp_pictures and the required-contacts rule it captions with."""
import numpy as np
import pytest
from PIL import Image

import synergrasp
from synergrasp import _native
from synergrasp.grasp_pictures import main, pair_frames


def test_a_pairs_picture_has_four_panels_and_refuses_to_overwrite(tmp_path, capsys):
    out = tmp_path / "marker-tripod.png"
    assert main(["--object", "marker", "--grasp", "tripod", "--out", str(out), "--size", "96"]) == 0
    img = np.asarray(Image.open(out))
    assert img.shape[1] == 4 * 96 and img.shape[0] > 96
    # the pre-shape and the end of the episode differ (the hand lifted the marker)
    panels = img[-96:]
    assert np.abs(panels[:, :96].astype(int) - panels[:, 192:288]).mean() > 1
    assert main(["--object", "marker", "--grasp", "tripod", "--out", str(out)]) == 2
    assert "pass --force" in capsys.readouterr().err


def test_an_unknown_pair_is_an_error_naming_it():
    with pytest.raises(synergrasp.SynergraspError, match="nope"):
        pair_frames("nope", "tripod", size=32)


def test_missing_contacts_follow_the_taxonomy():
    f = [0.0] * 18
    f[0] = f[2] = 1.0  # thumb and index tips: the middle tip of a tripod is missing
    assert _native.missing_contacts("tripod", f) == ["middle tip"]
    f[5] = 0.5
    assert _native.missing_contacts("tripod", f) == []
    with pytest.raises(ValueError, match="unknown grasp type"):
        _native.missing_contacts("nope", f)
    with pytest.raises(ValueError, match="17 values"):
        _native.missing_contacts("tripod", f[:17])
    pairs = _native.afforded_pairs()
    assert ("card", "lateral") in pairs and len(pairs) == len(set(pairs)) == 45
