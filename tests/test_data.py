"""Robot and scene files: every file loads; malformed files name the file and the field."""
import dataclasses
import json
import math

import pytest

from scara_lib import Box, load_robot, load_scene
from scara_lib.data import DATA_DIR

ROBOT_FILES = sorted((DATA_DIR / "robots").glob("*.json"))
SCENE_FILES = sorted((DATA_DIR / "scenes").glob("*.json"))


@pytest.mark.parametrize("path", ROBOT_FILES, ids=lambda p: p.stem)
def test_every_robot_file_loads(path):
    r = load_robot(path)
    assert r.a > 0 and r.c > 0 and r.b > r.e
    assert set(r.links) == {"base", "link1", "link2", "link3"}
    assert r.source, "a robot file cites where its numbers come from"
    assert load_robot(path.stem) == r


@pytest.mark.parametrize("path", SCENE_FILES, ids=lambda p: p.stem)
def test_every_scene_file_loads(path):
    s = load_scene(path)
    robot = load_robot(s.robot)
    assert robot.joints_within_limits(*s.start)
    assert s.cell_size > 0 and all(isinstance(o, Box) for o in s.obstacles)


def test_cobra600_numbers(cobra):
    r = cobra
    assert (r.a, r.c) == (0.325, 0.275)
    assert math.isclose(r.b - r.e, 0.387)
    assert r.d_limits == (0.0, 0.210)
    assert [math.degrees(v) for v in r.theta1_limits] == pytest.approx([-105, 105])
    assert [math.degrees(v) for v in r.theta2_limits] == pytest.approx([-157.5, 157.5])


def test_unknown_name_lists_the_available_files():
    with pytest.raises(ValueError, match="available in data/robots: .*cobra600"):
        load_robot("no_such_robot")


# ---------------------------------------------------------------- malformed robot files
def _robot_obj():
    return json.loads((DATA_DIR / "robots" / "cobra600.json").read_text())


def _set(obj, dotted, value):
    keys = dotted.split(".")
    for k in keys[:-1]:
        obj = obj[k]
    if value is _DELETE:
        del obj[keys[-1]]
    else:
        obj[keys[-1]] = value


_DELETE = object()

ROBOT_CASES = [
    ("a", _DELETE, "'a' is missing"),
    ("a", "long", "'a' must be a number"),
    ("c", -0.2, "'c' must be positive"),
    ("e", -0.01, "'e' must not be negative"),
    ("limits.theta1_deg", [105, -105], "'limits.theta1_deg' is reversed"),
    ("limits.theta2_deg", [-200, 200], "'limits.theta2_deg' must lie within"),
    ("limits.d", [0.0], "'limits.d' must be a list of 2 numbers"),
    ("limits.d", [-0.1, 0.2], "'limits.d' must not be negative"),
    ("links.link2.radius", 0, "'links.link2.radius' must be positive"),
    ("links.link3", _DELETE, "'links.link3' is missing"),
    ("links.link1.p1", [1, 2], "'links.link1.p1' must be a list of 3 numbers"),
    ("links.link2.p1", [0.275, 0.0, 0.1], "'links.link2.p1' must be at the same height as p0"),
    ("links.link3.p1", [0.01, 0.0, -0.2], "'links.link3' must lie on the quill's axis"),
]


@pytest.mark.parametrize("field, value, message", ROBOT_CASES, ids=[c[0] + "-" + c[2][-12:] for c in ROBOT_CASES])
def test_malformed_robot_file_names_file_and_field(tmp_path, field, value, message):
    obj = _robot_obj()
    _set(obj, field, value)
    p = tmp_path / "bad_robot.json"
    p.write_text(json.dumps(obj))
    before = p.read_bytes()
    with pytest.raises(ValueError) as exc:
        load_robot(p)
    assert "bad_robot.json" in str(exc.value)
    assert message in str(exc.value)
    assert p.read_bytes() == before


def test_invalid_json_is_reported(tmp_path):
    p = tmp_path / "broken.json"
    p.write_text("{ not json")
    with pytest.raises(ValueError, match=r"broken\.json: not valid JSON"):
        load_robot(p)


# ---------------------------------------------------------------- malformed scene files
def _scene_obj():
    return json.loads((DATA_DIR / "scenes" / "fig08_environment.json").read_text())


SCENE_CASES = [
    ("cell_size", _DELETE, "'cell_size' is missing"),
    ("cell_size", -0.02, "'cell_size' must be positive"),
    ("goal", [0.1, 0.2], "'goal' must be a list of 3 numbers"),
    ("goal", "far", "'goal' must be a list of 3 numbers"),
    ("obstacles", {"lo": [0, 0, 0]}, "'obstacles' must be a list"),
    ("start.theta1_deg", 150.0, "'start.theta1_deg' = 150 is outside the joint limits"),
    ("start.d", 0.5, "'start.d' = 0.5 is outside the joint limits"),
    ("start.theta2_deg", _DELETE, "'start.theta2_deg' is missing"),
    ("robot", "nonexistent", "'robot' ('nonexistent') cannot be loaded"),
    ("workspace.c1", 0, "'workspace.c1' must be positive"),
]


@pytest.mark.parametrize("field, value, message", SCENE_CASES, ids=[c[0] + "-" + c[2][-12:] for c in SCENE_CASES])
def test_malformed_scene_file_names_file_and_field(tmp_path, field, value, message):
    obj = _scene_obj()
    _set(obj, field, value)
    p = tmp_path / "bad_scene.json"
    p.write_text(json.dumps(obj))
    before = p.read_bytes()
    with pytest.raises(ValueError) as exc:
        load_scene(p)
    assert "bad_scene.json" in str(exc.value)
    assert message in str(exc.value)
    assert p.read_bytes() == before


def test_box_lo_above_hi_in_a_file(tmp_path):
    obj = _scene_obj()
    obj["obstacles"][1]["lo"][2] = 0.9
    p = tmp_path / "bad_box.json"
    p.write_text(json.dumps(obj))
    with pytest.raises(ValueError, match=r"bad_box\.json: field 'obstacles\[1\]\.lo' exceeds hi on axis z"):
        load_scene(p)


# ---------------------------------------------------------------- frozen dataclasses
def test_scene_replace_gives_a_new_valid_scene():
    s = load_scene("fig08_environment")
    t = dataclasses.replace(s, obstacles=[Box((0, 0, 0), (0.1, 0.1, 0.1))], goal=(0.3, 0.1, 0.2), cell_size=0.01)
    assert isinstance(t.obstacles, tuple) and len(t.obstacles) == 1
    assert t.cell_size == 0.01 and s.cell_size == 0.02
    with pytest.raises(dataclasses.FrozenInstanceError):
        t.cell_size = 0.5
    with pytest.raises(ValueError, match="cell_size must be positive"):
        dataclasses.replace(s, cell_size=0)
    with pytest.raises(ValueError, match="obstacles\\[0\\] must be a Box"):
        dataclasses.replace(s, obstacles=[(0, 0, 0)])


def test_box_validation():
    with pytest.raises(ValueError, match="must not exceed hi"):
        Box((0, 0, 1), (1, 1, 0))
    with pytest.raises(ValueError, match="three finite numbers"):
        Box((0, 0), (1, 1, 1))
    b = Box([0, 0, 0], [1, 2, 3])
    assert b.lo == (0.0, 0.0, 0.0) and b.contains((0.5, 1.0, 3.0)) and not b.contains((1.1, 0, 0))
