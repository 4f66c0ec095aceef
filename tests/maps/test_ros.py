import numpy as np
import pytest
from PIL import Image

from rbfnav import MapError, load_map

HEADER = """image: {image}
resolution: 0.1
origin: [-1.0, -0.5, 0.0]
negate: {negate}
occupied_thresh: 0.65
free_thresh: 0.196
"""


def make_map(tmp_path, *, negate=0, fmt="pgm", extra="target: [1.5, 1.0]\n", pixels=None):
    """A 40 x 30 px map: free (254), a wall of black (0) and a patch of unknown (205)."""
    if pixels is None:
        pixels = np.full((30, 40), 254, dtype=np.uint8)
        pixels[:, 20:22] = 0  # a wall 2 px wide, at x = 1.0 .. 1.2 m
        pixels[0:5, 0:5] = 205  # unknown, top-left corner of the image
    if negate:
        pixels = 255 - pixels
    img = tmp_path / f"m.{fmt}"
    Image.fromarray(pixels).save(img)
    y = tmp_path / "m.yaml"
    y.write_text(HEADER.format(image=img.name, negate=negate) + extra)
    return y


@pytest.mark.parametrize("negate", [0, 1])
@pytest.mark.parametrize("fmt", ["pgm", "png"])
def test_trinary_interpretation(tmp_path, negate, fmt):
    w = load_map(make_map(tmp_path, negate=negate, fmt=fmt))
    assert w.bounds == pytest.approx((-1.0, -0.5, 3.0, 2.5))
    # the wall: columns 20-21 -> x in [1.0, 1.2)
    assert w.occupied(np.array([1.05]), np.array([1.0]))[0]
    assert not w.occupied(np.array([0.5]), np.array([1.0]))[0]
    # unknown pixels in the image's top-left are obstacles at the map's top-left (row 0 = top)
    assert w.occupied(np.array([-0.95]), np.array([2.45]))[0]
    assert not w.occupied(np.array([-0.95]), np.array([-0.45]))[0]


def test_target_from_command_line(tmp_path):
    w = load_map(make_map(tmp_path, extra=""), target=(2.5, 2.0))
    assert w.target == (2.5, 2.0)


def test_colour_image_channels_are_averaged(tmp_path):
    rgb = np.full((30, 40, 3), 254, dtype=np.uint8)
    rgb[:, 20:22] = (0, 0, 0)
    img = tmp_path / "c.png"
    Image.fromarray(rgb).save(img)
    y = tmp_path / "c.yaml"
    y.write_text(HEADER.format(image="c.png", negate=0) + "target: [1.5, 1.0]\n")
    w = load_map(y)
    assert w.occupied(np.array([1.05]), np.array([1.0]))[0]


def _edit(path, old, new):
    path.write_text(path.read_text().replace(old, new))
    return path


BAD = {
    "no target": (lambda p: _edit(p, "target: [1.5, 1.0]\n", ""), "no target"),
    "target in wall": (lambda p: _edit(p, "[1.5, 1.0]", "[1.1, 1.0]"), "inside an obstacle"),
    "target outside": (lambda p: _edit(p, "[1.5, 1.0]", "[9.0, 1.0]"), "outside the world"),
    "thresholds out of order": (
        lambda p: _edit(p, "free_thresh: 0.196", "free_thresh: 0.7"),
        "0 <= free_thresh",
    ),
    "threshold above one": (
        lambda p: _edit(p, "occupied_thresh: 0.65", "occupied_thresh: 1.5"),
        "0 <= free_thresh",
    ),
    "negative threshold": (
        lambda p: _edit(p, "free_thresh: 0.196", "free_thresh: -0.1"),
        "0 <= free_thresh",
    ),
    "zero resolution": (lambda p: _edit(p, "resolution: 0.1", "resolution: 0"), "> 0"),
    "nan resolution": (lambda p: _edit(p, "resolution: 0.1", "resolution: .nan"), "finite"),
    "short origin": (lambda p: _edit(p, "[-1.0, -0.5, 0.0]", "[-1.0, -0.5]"), "x, y, yaw"),
    "rotated": (lambda p: _edit(p, "[-1.0, -0.5, 0.0]", "[-1.0, -0.5, 0.3]"), "rotated"),
    "missing image": (lambda p: _edit(p, "image: m.pgm", "image: gone.pgm"), "not found"),
    "missing key": (lambda p: _edit(p, "resolution: 0.1\n", ""), "resolution"),
    "unknown key": (lambda p: _edit(p, "negate: 0", "negate: 0\ncolour: 1"), "unknown key"),
    "bad negate": (lambda p: _edit(p, "negate: 0", "negate: 2"), "0 or 1"),
    "bad mode": (lambda p: _edit(p, "negate: 0", "negate: 0\nmode: scale"), "trinary"),
    "corrupt image": (
        lambda p: ((p.parent / "m.pgm").write_bytes(b"P5\n40 30\n255\n\x00\x01"), p)[1],
        "corrupt or unreadable",
    ),
    "not an image": (
        lambda p: ((p.parent / "m.pgm").write_text("hello"), p)[1],
        "corrupt or unreadable",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_ros_maps(tmp_path, case):
    edit, match = BAD[case]
    p = edit(make_map(tmp_path))
    with pytest.raises(MapError, match=match) as exc:
        load_map(p)
    assert str(p) in str(exc.value)
