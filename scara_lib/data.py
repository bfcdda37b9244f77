"""Robots and scenes: frozen dataclasses and their JSON loaders.

Files live in the repository's ``data/`` folder, which the wheel ships as
``scara_lib/_data`` (:func:`scara_lib.resources.data_dir` finds either; see
``data/README.md`` for the format); a bare name such as ``"cobra600"`` is
looked up there, any other path is read as given.  Files
give angles in degrees, the objects hold radians.  A malformed file raises a
``ValueError`` that names the file and the field; files are only read.

Examples
--------
>>> import dataclasses
>>> from scara_lib import load_scene, Box
>>> scene = load_scene("fig08_environment")
>>> moved = dataclasses.replace(scene, obstacles=[Box((0.3, -0.1, 0.0), (0.4, 0.1, 0.2))])
>>> len(moved.obstacles)
1
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from .kinematics import Capsule, Scara, numeric
from .resources import data_dir

__all__ = ["DATA_DIR", "Box", "Scene", "load_robot", "load_scene", "data_path", "robot_from_dict",
           "scene_from_dict"]

#: the data folder: the checkout's ``data/``, or ``scara_lib/_data`` in a wheel install
#: (located by :func:`scara_lib.resources.data_dir`)
DATA_DIR = data_dir()

LINK_NAMES = ("base", "link1", "link2", "link3")
LINK_FRAMES = {"base": 0, "link1": 1, "link2": 2, "link3": 3}


# ---------------------------------------------------------------- scene objects
def _vec3(v, what: str) -> tuple[float, float, float]:
    try:
        t = tuple(float(x) for x in v)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be three numbers, got {v!r}") from None
    if len(t) != 3 or not all(math.isfinite(x) for x in t):
        raise ValueError(f"{what} must be three finite numbers, got {v!r}")
    return t


@dataclass(frozen=True)
class Box:
    """An axis-aligned box obstacle in frame 0, corners ``lo`` and ``hi`` (metres)."""

    lo: tuple[float, float, float]
    hi: tuple[float, float, float]
    name: str = ""

    def __post_init__(self):
        lo, hi = _vec3(self.lo, "Box.lo"), _vec3(self.hi, "Box.hi")
        if any(l > h for l, h in zip(lo, hi)):
            raise ValueError(f"Box {self.name!r}: lo {lo} must not exceed hi {hi} on any axis")
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)

    def contains(self, p) -> bool:
        """True if the point ``p`` (3,) lies in the closed box."""
        return all(l <= v <= h for l, v, h in zip(self.lo, p, self.hi))


@dataclass(frozen=True)
class Scene:
    """An operating environment (Fig. 8): obstacles, start, goal and discretisation.

    Parameters
    ----------
    robot : str
        Name (or path) of the robot file the scene is made for.
    obstacles : sequence of Box
        Frame-0 boxes (eq. 9: obstacles are given in frame 0).
    cell_size : float
        The paper's "relation" of eqs. (11)-(13): metres per cell.
    start : (θ1, θ2, d)
        Start configuration, radians and metres.
    goal : (x, y, z)
        Point to reach, frame 0, metres.
    c1, c2 : float or None
        Offsets of the workspace frame "e" (eq. 10); ``None``: chosen by the
        grid so that it holds every cell the links can occupy.
    name, description : str
    """

    robot: str
    obstacles: tuple[Box, ...]
    cell_size: float
    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    c1: float | None = None
    c2: float | None = None
    name: str = "scene"
    description: str = ""

    def __post_init__(self):
        obstacles = tuple(self.obstacles)
        for i, o in enumerate(obstacles):
            if not isinstance(o, Box):
                raise ValueError(f"Scene.obstacles[{i}] must be a Box, got {type(o).__name__}")
        object.__setattr__(self, "obstacles", obstacles)
        object.__setattr__(self, "start", _vec3(self.start, "Scene.start"))
        object.__setattr__(self, "goal", _vec3(self.goal, "Scene.goal"))
        try:
            cs = float(self.cell_size)
        except (TypeError, ValueError):
            raise ValueError(f"Scene.cell_size must be a number, got {self.cell_size!r}") from None
        if not (cs > 0 and math.isfinite(cs)):
            raise ValueError(f"Scene.cell_size must be positive, got {self.cell_size!r}")
        object.__setattr__(self, "cell_size", cs)
        for k in ("c1", "c2"):
            v = getattr(self, k)
            if v is not None:
                if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                    raise ValueError(f"Scene.{k} must be a positive number or None, got {v!r}")
                object.__setattr__(self, k, float(v))

    def load_robot(self) -> Scara:
        """The robot this scene names."""
        return load_robot(self.robot)


# ---------------------------------------------------------------- loading
def data_path(name_or_path, kind: str) -> Path:
    """Resolve a bare name (``"cobra600"``) to ``data/<kind>/<name>.json``; paths pass through."""
    p = Path(name_or_path)
    if p.suffix == "" and len(p.parts) == 1:
        p = DATA_DIR / kind / f"{p.name}.json"
    if not p.is_file():
        avail = sorted(q.stem for q in (DATA_DIR / kind).glob("*.json"))
        raise ValueError(f"no {kind[:-1]} file {str(p)!r}; available in data/{kind}: {avail}")
    return p


def _read_json(path: Path) -> dict:
    try:
        obj = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON ({exc})") from None
    if not isinstance(obj, dict):
        raise ValueError(f"{path}: top level must be a JSON object")
    return obj


class _Fields:
    """Reads typed fields from a dict and names the file and field on error."""

    def __init__(self, obj: dict, where: str, prefix: str = ""):
        self.obj, self.where, self.prefix = obj, where, prefix

    def err(self, field_name: str, msg: str) -> ValueError:
        return ValueError(f"{self.where}: field '{self.prefix}{field_name}' {msg}")

    def get(self, key: str, default: Any = ...):
        if key not in self.obj:
            if default is ...:
                raise self.err(key, "is missing")
            return default
        return self.obj[key]

    def number(self, key: str, *, positive=False, nonneg=False, default: Any = ...):
        v = self.get(key, default)
        if v is None and default is None:
            return None
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise self.err(key, f"must be a number, got {v!r}")
        if positive and not v > 0:
            raise self.err(key, f"must be positive, got {v!r}")
        if nonneg and v < 0:
            raise self.err(key, f"must not be negative, got {v!r}")
        return float(v)

    def vector(self, key: str, n: int):
        v = self.get(key)
        if (not isinstance(v, list) or len(v) != n
                or any(isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x)
                       for x in v)):
            raise self.err(key, f"must be a list of {n} numbers, got {v!r}")
        return tuple(float(x) for x in v)

    def interval(self, key: str, *, bound=None):
        lo, hi = self.vector(key, 2)
        if lo > hi:
            raise self.err(key, f"is reversed: lower {lo} > upper {hi}")
        if bound is not None and (lo < -bound or hi > bound):
            raise self.err(key, f"must lie within [-{bound}, {bound}], got {[lo, hi]}")
        return lo, hi

    def sub(self, key: str) -> "_Fields":
        v = self.get(key)
        if not isinstance(v, dict):
            raise self.err(key, f"must be an object, got {type(v).__name__}")
        return _Fields(v, self.where, f"{self.prefix}{key}.")


def robot_from_dict(obj: dict, where: str = "robot") -> Scara:
    """Build a :class:`Scara` from the JSON object of a robot file (see ``data/README.md``)."""
    F = _Fields(obj, where)
    a, b, c = (F.number(k, positive=True) for k in ("a", "b", "c"))
    e = F.number("e", nonneg=True)
    lim = F.sub("limits")
    t1 = tuple(math.radians(v) for v in lim.interval("theta1_deg", bound=180))
    t2 = tuple(math.radians(v) for v in lim.interval("theta2_deg", bound=180))
    dl = lim.interval("d")
    if dl[0] < 0:
        raise lim.err("d", f"must not be negative (d moves the quill down), got {list(dl)}")
    z_bottom = float(numeric()["z"](dl[1], b, e))          # eq. 8's z at full stroke
    if z_bottom < 0:
        raise lim.err("d", f"lets the end effector go below the floor: b - e - d_max = {z_bottom:.4f} m")
    links_f = F.sub("links")
    links = {}
    for name in LINK_NAMES:
        L = links_f.sub(name)
        links[name] = Capsule(p0=L.vector("p0", 3), p1=L.vector("p1", 3),
                              radius=L.number("radius", positive=True),
                              frame=LINK_FRAMES[name])
    # the planner's vectorised collision test relies on the SCARA's structure
    for name in ("link1", "link2"):
        if abs(links[name].p0[2] - links[name].p1[2]) > 1e-12:
            raise links_f.err(f"{name}.p1", "must be at the same height as p0 (links 1 and 2 are horizontal)")
    q = links["link3"]
    if any(abs(v) > 1e-12 for v in (*q.p0[:2], *q.p1[:2])):
        raise links_f.err("link3", "must lie on the quill's axis (x = y = 0 in frame 3)")
    extra = sorted(set(links_f.obj) - set(LINK_NAMES))
    if extra:
        raise F.err("links", f"has unknown links {extra}; expected {list(LINK_NAMES)}")
    name = F.get("name", "scara")
    if not isinstance(name, str):
        raise F.err("name", "must be a string")
    return Scara(a=a, b=b, c=c, e=e, theta1_limits=t1, theta2_limits=t2, d_limits=dl,
                 links=links, name=name, source=str(F.get("source", "")))


@lru_cache(maxsize=32)
def _load_robot_cached(path: str, mtime: float) -> Scara:
    p = Path(path)
    return robot_from_dict(_read_json(p), where=str(p))


def load_robot(name_or_path) -> Scara:
    """Load a robot file: ``load_robot("cobra600")`` or ``load_robot("path/to.json")``.

    Raises
    ------
    ValueError
        If the file is missing or malformed; the message names the file and field.
    """
    p = data_path(name_or_path, "robots")
    return _load_robot_cached(str(p.resolve()), p.stat().st_mtime)


def scene_from_dict(obj: dict, where: str = "scene", robot: Scara | None = None) -> Scene:
    """Build a :class:`Scene` from the JSON object of a scene file; checks the
    start configuration against ``robot``'s joint limits when given."""
    F = _Fields(obj, where)
    robot_name = F.get("robot")
    if not isinstance(robot_name, str):
        raise F.err("robot", f"must be a robot file name, got {robot_name!r}")
    obstacles = []
    obs = F.get("obstacles")
    if not isinstance(obs, list):
        raise F.err("obstacles", "must be a list of boxes")
    for i, o in enumerate(obs):
        if not isinstance(o, dict):
            raise F.err(f"obstacles[{i}]", "must be an object with 'lo' and 'hi'")
        O = _Fields(o, where, f"obstacles[{i}].")
        lo, hi = O.vector("lo", 3), O.vector("hi", 3)
        for k in range(3):
            if lo[k] > hi[k]:
                raise O.err("lo", f"exceeds hi on axis {'xyz'[k]}: {lo[k]} > {hi[k]}")
        obstacles.append(Box(lo, hi, name=str(o.get("name", f"box{i}"))))
    cell = F.number("cell_size", positive=True)
    st = F.sub("start")
    start = (math.radians(st.number("theta1_deg")),
             math.radians(st.number("theta2_deg")),
             st.number("d"))
    goal = F.vector("goal", 3)
    ws = F.get("workspace", None)
    c1 = c2 = None
    if ws is not None:
        if not isinstance(ws, dict):
            raise F.err("workspace", "must be an object with c1 and c2")
        W = F.sub("workspace")
        c1, c2 = W.number("c1", positive=True), W.number("c2", positive=True)
    if robot is not None:
        names = ("theta1_deg", "theta2_deg", "d")
        lims = (robot.theta1_limits, robot.theta2_limits, robot.d_limits)
        for k, (v, lim) in enumerate(zip(start, lims)):
            if not bool(robot.within(v, lim)):
                shown = [math.degrees(x) for x in lim] if k < 2 else list(lim)
                val = math.degrees(v) if k < 2 else v
                raise st.err(names[k], f"= {val:g} is outside the joint limits {shown} of robot {robot.name!r}")
    return Scene(robot=robot_name, obstacles=tuple(obstacles), cell_size=cell, start=start, goal=goal,
                 c1=c1, c2=c2, name=str(F.get("name", Path(where).stem)),
                 description=str(F.get("description", "")))


def load_scene(name_or_path) -> Scene:
    """Load a scene file: ``load_scene("fig08_environment")`` or a path.

    The robot it names is loaded too, to check the start configuration.

    Raises
    ------
    ValueError
        If the file or its robot file is missing or malformed; the message
        names the file and the field.
    """
    p = data_path(name_or_path, "scenes")
    obj = _read_json(p)
    robot_name = obj.get("robot")
    robot = None
    if isinstance(robot_name, str):
        try:
            robot = load_robot(robot_name)
        except ValueError as exc:
            raise ValueError(f"{p}: field 'robot' ({robot_name!r}) cannot be loaded: {exc}") from None
    return scene_from_dict(obj, where=str(p), robot=robot)
