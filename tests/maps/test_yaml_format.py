import pytest

from rbfnav import Circle, MapError, Polygon, Rectangle, load_map

GOOD = """
name: office
size: [12.0, 8.0]
target: [10.5, 6.5]
target_radius: 0.25
obstacles:
  - {type: rectangle, min: [4.5, 2.0], max: [5.5, 8.0]}
  - {type: circle, center: [2.0, 3.0], radius: 0.5}
  - {type: polygon, points: [[1.0, 1.0], [2.5, 1.0], [1.8, 2.4]]}
"""


def write(tmp_path, text, name="map.yaml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_the_documented_example_loads(tmp_path):
    w = load_map(write(tmp_path, GOOD))
    assert w.name == "office"
    assert w.bounds == (0.0, 0.0, 12.0, 8.0)
    assert w.target == (10.5, 6.5) and w.target_radius == 0.25
    assert [type(o) for o in w.obstacles] == [Rectangle, Circle, Polygon]


def test_defaults_and_target_override(tmp_path):
    w = load_map(write(tmp_path, "size: [4, 3]\ntarget: [1, 1]\n"), target=(3.0, 2.0))
    assert w.target == (3.0, 2.0) and w.target_radius == 0.3 and w.obstacles == ()
    assert w.name == "map"


BAD = {
    "malformed YAML": ("size: [4, 3\ntarget: [1, 1]\n", "malformed YAML"),
    "not a mapping": ("- 1\n- 2\n", "expected a mapping"),
    "unknown key": ("size: [4, 3]\ntarget: [1, 1]\ncolour: red\n", "unknown key.*colour"),
    "unknown obstacle key": (
        "size: [4, 3]\ntarget: [1, 1]\nobstacles:\n  - {type: circle, center: [2, 2], radius: 0.3, z: 1}\n",
        "unknown key.*z",
    ),
    "missing size": ("target: [1, 1]\n", "size"),
    "missing target": ("size: [4, 3]\n", "target"),
    "target outside": ("size: [4, 3]\ntarget: [5, 1]\n", "outside the world"),
    "target in obstacle": (
        "size: [4, 3]\ntarget: [2, 2]\nobstacles:\n  - {type: circle, center: [2, 2], radius: 0.3}\n",
        "inside an obstacle",
    ),
    "zero size": ("size: [0, 3]\ntarget: [1, 1]\n", "> 0"),
    "negative size": ("size: [-4, 3]\ntarget: [1, 1]\n", "> 0"),
    "nan size": ("size: [.nan, 3]\ntarget: [1, 1]\n", "finite"),
    "inf target": ("size: [4, 3]\ntarget: [.inf, 1]\n", "finite"),
    "negative target radius": ("size: [4, 3]\ntarget: [1, 1]\ntarget_radius: -0.3\n", "> 0"),
    "zero circle radius": (
        "size: [4, 3]\ntarget: [1, 1]\nobstacles:\n  - {type: circle, center: [2, 2], radius: 0}\n",
        "> 0",
    ),
    "inverted rectangle": (
        "size: [4, 3]\ntarget: [1, 1]\nobstacles:\n  - {type: rectangle, min: [3, 2], max: [2, 2.5]}\n",
        "must exceed",
    ),
    "degenerate polygon": (
        "size: [4, 3]\ntarget: [1, 1]\nobstacles:\n  - {type: polygon, points: [[2, 1], [3, 1], [3.5, 1]]}\n",
        "degenerate",
    ),
    "self-intersecting polygon": (
        "size: [4, 3]\ntarget: [1, 1]\nobstacles:\n"
        "  - {type: polygon, points: [[2, 1], [3, 2], [3, 1], [2, 2]]}\n",
        "self-intersecting",
    ),
    "two-point polygon": (
        "size: [4, 3]\ntarget: [1, 1]\nobstacles:\n  - {type: polygon, points: [[2, 1], [3, 2]]}\n",
        "at least 3",
    ),
    "unknown obstacle type": (
        "size: [4, 3]\ntarget: [1, 1]\nobstacles:\n  - {type: star, center: [2, 2]}\n",
        "type must be",
    ),
    "string number": ("size: ['4', 3]\ntarget: [1, 1]\n", "expected a number"),
    "bool number": ("size: [true, 3]\ntarget: [1, 1]\n", "expected a number"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_maps_raise_map_errors_naming_the_file(tmp_path, case):
    text, match = BAD[case]
    p = write(tmp_path, text)
    with pytest.raises(MapError, match=match) as exc:
        load_map(p)
    assert str(p) in str(exc.value)


def test_missing_file_is_a_map_error(tmp_path):
    with pytest.raises(MapError, match="no such map"):
        load_map(tmp_path / "nope.yaml")


def test_the_c_loader_reads_every_built_in_map_as_the_python_one_does():
    from importlib import resources

    import yaml

    from rbfnav.maps.yaml_format import SAFE_LOADER

    for path in (resources.files("rbfnav.maps") / "builtin").iterdir():
        if path.name.endswith(".yaml"):
            text = path.read_text()
            assert yaml.load(text, Loader=SAFE_LOADER) == yaml.safe_load(text), path.name
