"""Fuzzed map files: whatever the input, a map loads as a valid world or raises MapError."""

import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

from rbfnav import MapError, World, load_map

KEYS = [
    "name",
    "size",
    "target",
    "target_radius",
    "obstacles",
    "type",
    "min",
    "max",
    "center",
    "radius",
    "points",
    "image",
    "resolution",
    "origin",
    "negate",
    "occupied_thresh",
    "free_thresh",
    "mode",
    "extra",
]
OBSTACLE_TYPES = ["rectangle", "circle", "polygon", "star"]

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-5, 20),
    st.floats(allow_nan=True, allow_infinity=True, width=32),
    st.sampled_from([*OBSTACLE_TYPES, "trinary", "scale", "", "m.pgm"]),
)
values = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=5), st.dictionaries(st.sampled_from(KEYS), inner, max_size=5)
    ),
    max_leaves=25,
)
documents = st.dictionaries(st.sampled_from(KEYS), values, max_size=7)

FUZZ = settings(
    max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


def _load_or_map_error(path):
    try:
        world = load_map(path)
    except MapError as exc:
        assert str(exc)  # a message, naming the problem
        return None
    assert isinstance(world, World)
    return world


@pytest.mark.slow
@FUZZ
@given(doc=documents)
def test_random_yaml_structures(tmp_path, doc):
    p = tmp_path / "m.yaml"
    p.write_text(yaml.safe_dump(doc))
    _load_or_map_error(p)


@FUZZ
@given(text=st.text(max_size=200))
def test_random_text(tmp_path, text):
    p = tmp_path / "t.yaml"
    p.write_text(text)
    _load_or_map_error(p)


ROS_KEYS = [
    "image",
    "resolution",
    "origin",
    "negate",
    "occupied_thresh",
    "free_thresh",
    "mode",
    "target",
    "target_radius",
    "name",
]
ros_values = st.one_of(
    scalars,
    st.lists(st.one_of(st.floats(-3, 3), st.just(float("nan"))), max_size=4),
    st.sampled_from(["m.pgm", "missing.pgm", "trinary"]),
)


@pytest.mark.slow
@FUZZ
@given(header=st.dictionaries(st.sampled_from(ROS_KEYS), ros_values, min_size=1, max_size=10))
def test_random_ros_headers(tmp_path, header):
    pixels = np.full((20, 30), 254, dtype=np.uint8)
    pixels[:, 12] = 0
    Image.fromarray(pixels).save(tmp_path / "m.pgm")
    header = {"image": "m.pgm", **header}
    p = tmp_path / "ros.yaml"
    p.write_text(yaml.safe_dump(header))
    _load_or_map_error(p)


@settings(max_examples=60, deadline=None)
@given(data=st.binary(max_size=300))
def test_random_image_bytes(tmp_path_factory, data):
    d = tmp_path_factory.mktemp("img")
    (d / "m.pgm").write_bytes(data)
    (d / "m.yaml").write_text(
        "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.2\ntarget: [0.5, 0.5]\n"
    )
    _load_or_map_error(d / "m.yaml")


def test_input_size_limits(tmp_path):
    """Sizes that would exhaust memory are refused with a message, before any allocation."""
    import pytest

    from rbfnav import Config, ConfigError, TDLearner

    huge = tmp_path / "huge.yaml"
    huge.write_text("size: [1.0e+9, 1.0e+9]\ntarget: [5, 5]\n")
    with pytest.raises(MapError, match="too large"):
        load_map(huge)
    # a 100,000 x 100,000 image: the header alone says so, and it is refused undecoded
    big = tmp_path / "big.pgm"
    big.write_bytes(b"P5\n100000 100000\n255\n" + b"\x00" * 64)
    (tmp_path / "big.yaml").write_text(
        "image: big.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.2\n"
        "target: [1, 1]\n"
    )
    with pytest.raises(MapError, match="too large"):
        load_map(tmp_path / "big.yaml")
    text = tmp_path / "text.yaml"
    text.write_text("size: [1.0e9, 10]\ntarget: [5, 5]\n")
    with pytest.raises(MapError, match=r"write 1\.0e"):
        load_map(text)
    with pytest.raises(ConfigError, match="neurons"):  # beyond even a lazy network's limit
        TDLearner(load_map("paper-fig3"), Config(grid_spacing=0.0005, sigma=0.0005))
    with pytest.raises(ConfigError, match="init 'random'"):  # lazy: drawn tile by tile, refused
        TDLearner(load_map("paper-fig3"), Config(grid_spacing=0.005, sigma=0.005, init="random"))
