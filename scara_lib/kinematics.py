"""Numeric SCARA kinematics, lambdified from :mod:`scara_lib.symbolic`.

All angles are **radians** (degrees appear only in data files and on screen).
Every function broadcasts over arrays of joint values or points of any shape.

The numeric functions are generated from the sympy model the first time they
are needed and cached (:func:`numeric`); no formula is typed here by hand.

Examples
--------
>>> import numpy as np
>>> from scara_lib import load_robot
>>> robot = load_robot("cobra600")
>>> p = robot.fk(0.3, 1.0, 0.05)
>>> q, valid, reason = robot.ik(*p)
>>> bool(valid[0]), np.allclose(q[0], [0.3, 1.0, 0.05])
(True, True)
"""
from __future__ import annotations

import enum
from dataclasses import dataclass, field
from functools import lru_cache
from types import MappingProxyType
from typing import Callable, Mapping

import numpy as np
import sympy as sp

from . import _checks
from ._checks import FrozenMap
from . import symbolic as S

__all__ = ["Elbow", "IKReason", "Capsule", "Scara", "FrozenMap", "as_robot", "MAX_LENGTH", "numeric", "lambdify_matrix", "solution_of"]

#: tolerance (radians / metres) for joint limits and reach, so FK(IK(p)) of a
#: point on a limit is still accepted
TOL = 1e-9
#: the largest length a robot parameter may have, metres (no SCARA is a kilometre
#: long; far larger values would overflow the reach's square root)
MAX_LENGTH = 1000.0


class Elbow(enum.IntEnum):
    """Which elbow: the paper's *arrival solution* 1 or 2 (the ``T`` of Step 7).

    ``Elbow.ONE`` (1) is θ2 in [0°, 180°], ``Elbow.TWO`` (2) is θ2 in
    (180°, 360°), i.e. θ2 < 0 with angles wrapped to (-π, π].  At θ2 = 0 or
    180° both coincide (and count as ``ONE``).  It is an ``int``, so
    ``Elbow.TWO == 2``; the one encoding of the elbow in every API, result and
    exercise of this library.

    Examples
    --------
    >>> Elbow.TWO.index, Elbow.TWO.sigma, Elbow.TWO.other
    (1, -1, <Elbow.ONE: 1>)
    >>> Elbow.of(-0.5)
    <Elbow.TWO: 2>
    """

    ONE = 1
    TWO = 2

    # printed as the paper writes it ("solution 2"), the same on every Python
    def __str__(self) -> str:
        return str(int(self))

    __format__ = int.__format__

    @property
    def index(self) -> int:
        """0 or 1: this elbow's matrix in arrays of shape (2, ...)."""
        return int(self) - 1

    @property
    def sigma(self) -> int:
        """+1 or -1: the elbow sign of :func:`scara_lib.symbolic.ik_solution` (θ2 = σ·acos D)."""
        return 1 if self is Elbow.ONE else -1

    @property
    def other(self) -> "Elbow":
        """The opposite elbow (the matrix Step 7 switches to)."""
        return Elbow.TWO if self is Elbow.ONE else Elbow.ONE

    @classmethod
    def from_index(cls, k: int) -> "Elbow":
        """The elbow of matrix index ``k`` (0 or 1)."""
        if k not in (0, 1):
            raise ValueError(f"an elbow's matrix index is 0 or 1, got {k!r}")
        return cls(int(k) + 1)

    @classmethod
    def of(cls, theta2: float) -> "Elbow":
        """The elbow of one configuration, from θ2 in radians."""
        return cls(int(solution_of(theta2)))

    @classmethod
    def coerce(cls, value, what: str = "elbow") -> "Elbow":
        """``value`` (an Elbow, or the int 1 or 2) as an Elbow; a clear error otherwise."""
        if isinstance(value, cls):
            return value
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or int(value) not in (1, 2):
            raise ValueError(f"{what} must be Elbow.ONE / Elbow.TWO (or 1 / 2), got {value!r}")
        return cls(int(value))


class IKReason(enum.IntEnum):
    """Why an IK solution is invalid (the paper's ``err1`` / ``err2`` of eq. 23)."""

    OK = 0
    OUT_OF_REACH = 1
    THETA1_LIMIT = 2
    THETA2_LIMIT = 3
    D_LIMIT = 4

    @property
    def label(self) -> str:
        """Readable name, e.g. ``"θ2 limit"``."""
        return {0: "ok", 1: "out of reach", 2: "θ1 limit", 3: "θ2 limit", 4: "d limit"}[int(self)]


# ---------------------------------------------------------------- lambdify helpers
def lambdify_matrix(M: sp.Matrix, args) -> Callable[..., np.ndarray]:
    """Lambdify a sympy matrix entry by entry and stack, so arrays broadcast.

    Parameters
    ----------
    M : sympy.Matrix, shape (m, n)
    args : sequence of sympy symbols, the argument order of the result

    Returns
    -------
    callable
        ``f(*values) -> ndarray (..., m, n)`` where ``...`` is the broadcast
        shape of the arguments.  Constant entries are broadcast too.
    """
    entries = [[sp.lambdify(args, M[i, j], "numpy") for j in range(M.shape[1])]
               for i in range(M.shape[0])]

    def f(*values):
        vals = np.broadcast_arrays(*[np.asarray(v, dtype=float) for v in values])
        shape = vals[0].shape if vals else ()
        rows = [np.stack([np.broadcast_to(np.asarray(fn(*vals), dtype=float), shape)
                          for fn in row], axis=-1) for row in entries]
        return np.stack(rows, axis=-2)

    f.__doc__ = f"Lambdified {M.shape[0]}x{M.shape[1]} matrix; arguments {tuple(map(str, args))}."
    f.entries = entries  # so a notebook can show the generated source of one entry
    return f


@lru_cache(maxsize=None)
def numeric() -> Mapping[str, Callable]:
    """The numeric functions, built once from :mod:`scara_lib.symbolic`.

    Returns
    -------
    mapping
        ``"T1"(theta1)``; ``"T2"(theta1, theta2, a, b)``;
        ``"T3"(theta1, theta2, d, a, b, c, e)`` → (..., 4, 4) (eqs. 5-7);
        ``"fk"(theta1, theta2, d, a, b, c, e)`` → (..., 4, 1) (eq. 8);
        ``"T0"(c1, c2, c3)`` and ``"T0_inverse"(c1, c2, c3)`` → (..., 4, 4) (eq. 10, 22);
        ``"cos_theta2"(x, y, a, c)``, ``"theta2"(D, sigma)``,
        ``"theta1"(x, y, theta2, a, c)``, ``"d"(z, b, e)`` (eq. 23);
        ``"z"(d, b, e)`` the end effector's height (the z row of eq. 8) and
        ``"reach"(theta2, a, c)`` its distance from the z0 axis;
        ``"jacobian"(theta1, theta2, d, a, c)`` → (..., 3, 3) and
        ``"jacobian_det"(theta2, a, c)``, the Jacobian of eq. (8) and its determinant.
    """
    ik = S.ik_solution()
    D = sp.Symbol("D", real=True)
    fns = {
        "T1": lambdify_matrix(S.T1(), (S.theta1,)),
        "T2": lambdify_matrix(S.T2(), (S.theta1, S.theta2, S.a, S.b)),
        "T3": lambdify_matrix(S.T3(), (S.theta1, S.theta2, S.d, S.a, S.b, S.c, S.e)),
        "fk": lambdify_matrix(S.end_effector(), (S.theta1, S.theta2, S.d, S.a, S.b, S.c, S.e)),
        "T0": lambdify_matrix(S.T0(), (S.c1, S.c2, S.c3)),
        "T0_inverse": lambdify_matrix(S.T0_inverse(), (S.c1, S.c2, S.c3)),
        "cos_theta2": sp.lambdify((S.x, S.y, S.a, S.c), ik["cos_theta2"], "numpy"),
        "theta2": sp.lambdify((D, S.sigma), ik["theta2"], "numpy"),
        "theta1": sp.lambdify((S.x, S.y, S.theta2, S.a, S.c), ik["theta1"], "numpy"),
        "d": sp.lambdify((S.z, S.b, S.e), ik["d"], "numpy"),
        "z": sp.lambdify((S.d, S.b, S.e), S.fk_xyz()[2], "numpy"),
        "reach": sp.lambdify((S.theta2, S.a, S.c), S.horizontal_reach(), "numpy"),
        "jacobian": lambdify_matrix(S.jacobian(), (S.theta1, S.theta2, S.d, S.a, S.c)),
        "jacobian_det": sp.lambdify((S.theta2, S.a, S.c), S.jacobian_det(), "numpy"),
    }
    return MappingProxyType(fns)


def solution_of(theta2) -> np.ndarray:
    """Arrival solution (1 or 2) of a configuration, from θ2 in radians.

    Solution 1 for θ2 in [0°, 180°], solution 2 for θ2 in (180°, 360°) (the
    paper writes both ranges closed; θ2 = 0° and 180°, where the two coincide,
    are solution 1 here).  With θ2 wrapped to (-π, π] solution 2 is ``θ2 < 0``.

    Examples
    --------
    >>> import numpy as np
    >>> solution_of(np.radians([0, 90, 180, 270, -90])).tolist()
    [1, 1, 1, 2, 2]
    """
    t = _wrap(_checks.float_array(theta2, "theta2"))
    if np.any(np.isnan(t)):
        raise _checks.InputError(f"theta2 must be a number (radians), got {_checks.show(theta2)}: "
                                 "a NaN angle has no elbow")
    return np.where(t < 0, 2, 1).astype(np.int8)


def _joints(**values) -> tuple[np.ndarray, ...]:
    """The arguments as float arrays that broadcast, or an error naming the argument."""
    arrays = tuple(_checks.float_array(v, k) for k, v in values.items())
    try:
        np.broadcast_shapes(*(a.shape for a in arrays))
    except ValueError:
        shapes = ", ".join(f"{k} {a.shape}" for k, a in zip(values, arrays))
        raise ValueError(f"the arguments' shapes do not broadcast together: {shapes}") from None
    return arrays


def _wrap(angle: np.ndarray) -> np.ndarray:
    """Wrap radians to (-π, π]."""
    w = np.mod(angle + np.pi, 2 * np.pi) - np.pi          # [-π, π)
    return np.where(np.isclose(w, -np.pi, atol=1e-12, rtol=0), np.pi, w)


# ---------------------------------------------------------------- link shapes
@dataclass(frozen=True)
class Capsule:
    """A link's shape: the points within ``radius`` of the segment ``p0``–``p1``.

    ``p0``, ``p1`` are in the link's own frame ``frame`` (0: fixed base,
    1: link 1 (T1), 2: link 2 (T2), 3: the quill (T3)), metres.
    """

    p0: tuple[float, float, float]
    p1: tuple[float, float, float]
    radius: float
    frame: int

    def __post_init__(self):
        object.__setattr__(self, "p0", _checks.vector(self.p0, "Capsule.p0", 3))
        object.__setattr__(self, "p1", _checks.vector(self.p1, "Capsule.p1", 3))
        object.__setattr__(self, "radius", _checks.real(self.radius, "Capsule.radius", positive=True,
                                                        unit="metres"))
        frame = _checks.integer(self.frame, "Capsule.frame")
        if frame not in (0, 1, 2, 3):
            raise ValueError(f"Capsule.frame must be 0, 1, 2 or 3, got {self.frame!r}")
        object.__setattr__(self, "frame", frame)

    def local_points(self, spacing: float) -> np.ndarray:
        """Points filling the capsule in its own frame, at most ``spacing`` apart.

        Returns
        -------
        ndarray, shape (n, 3)
            The segment's axis points and every point of a cubic lattice of
            pitch ``spacing`` (centred on the axis) inside the capsule.
        """
        return _capsule_points(self.p0, self.p1, self.radius, float(spacing))


@lru_cache(maxsize=64)
def _capsule_points(p0, p1, radius, spacing) -> np.ndarray:
    if not spacing > 0:
        raise ValueError(f"spacing must be positive, got {spacing}")
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    axis = p1 - p0
    length = float(np.linalg.norm(axis))
    n_axis = max(2, int(np.ceil(length / spacing)) + 1)
    t = np.linspace(0.0, 1.0, n_axis)
    pts = [p0 + t[:, None] * axis]
    k = int(np.floor(radius / spacing))
    if k > 0:
        lo, hi = np.minimum(p0, p1) - radius, np.maximum(p0, p1) + radius
        grids = [np.arange(np.floor((l - p0[i]) / spacing), np.ceil((h - p0[i]) / spacing) + 1) * spacing + p0[i]
                 for i, (l, h) in enumerate(zip(lo, hi))]
        lat = np.stack(np.meshgrid(*grids, indexing="ij"), axis=-1).reshape(-1, 3)
        u = np.clip(((lat - p0) @ axis) / max(length**2, 1e-300), 0.0, 1.0)
        dist = np.linalg.norm(lat - (p0 + u[:, None] * axis), axis=1)
        pts.append(lat[dist <= radius + 1e-12])
    out = np.concatenate(pts)
    out.setflags(write=False)
    return out


# ---------------------------------------------------------------- the robot
def _limits(value, name: str, *, angle: bool) -> tuple[float, float]:
    lo, hi = _checks.vector(value, name, 2, what="numbers (lower, upper)")
    if lo > hi:
        raise ValueError(f"{name} is reversed: lower {lo} > upper {hi}")
    if angle and (lo < -np.pi - TOL or hi > np.pi + TOL):
        raise ValueError(f"{name} must lie within [-π, π] radians, got ({lo}, {hi})")
    if not angle and lo < 0:
        raise ValueError(f"{name} must not be negative (d moves the quill down), got ({lo}, {hi})")
    if not angle and hi > MAX_LENGTH:
        raise ValueError(f"{name} = ({lo}, {hi}) m is not the stroke of a robot (at most {MAX_LENGTH:g} m)")
    return lo, hi


def as_robot(value, name: str = "robot") -> "Scara":
    """``value`` if it is a :class:`Scara`, else an error naming ``name``."""
    if not isinstance(value, Scara):
        raise _checks.InputError(f"{name} must be a Scara (e.g. load_robot('cobra600')), got {_checks.show(value)}")
    return value


@dataclass(frozen=True)
class Scara:
    """A SCARA robot with the paper's parameters (eqs. 5-8).

    Parameters
    ----------
    a : float
        Length of link 1 (joint 1 axis to joint 2 axis), metres.
    b : float
        Height of joint 2 (and of links 1 and 2) above frame 0, metres.
    c : float
        Length of link 2 (joint 2 axis to the quill axis), metres.
    e : float
        Drop from joint 2 to the end effector at ``d = 0``: ``z = b - e - d``.
    theta1_limits, theta2_limits : (float, float)
        Joint limits, radians, inside [-π, π].
    d_limits : (float, float)
        Stroke of the quill, metres (``d`` moves the end effector down).
    links : mapping name -> Capsule
        Link shapes; ``base`` (frame 0), ``link1`` (frame 1), ``link2``
        (frame 2), ``link3`` (the quill, frame 3).
    name, source : str
        Label and where the numbers come from.
    velocity_limits, acceleration_limits : (float, float, float) or None
        The joints' largest speeds (θ1, θ2 in rad/s, d in m/s) and
        accelerations (rad/s², m/s²), used by :func:`scara_lib.timing.time_parameterize`;
        None when the robot file gives none.
    """

    a: float
    b: float
    c: float
    e: float
    theta1_limits: tuple[float, float]
    theta2_limits: tuple[float, float]
    d_limits: tuple[float, float]
    links: Mapping[str, Capsule] = field(default_factory=dict)
    name: str = "scara"
    source: str = ""
    velocity_limits: tuple[float, float, float] | None = None
    acceleration_limits: tuple[float, float, float] | None = None

    def __post_init__(self):
        # a robot is immutable and valid from birth: the loader caches one object
        # for every caller, so nothing may change it later (see FrozenMap)
        for k in ("a", "b", "c"):
            object.__setattr__(self, k, _checks.real(getattr(self, k), f"Scara.{k}", positive=True,
                                                     unit="metres"))
        object.__setattr__(self, "e", _checks.real(self.e, "Scara.e", nonneg=True, unit="metres"))
        for k in ("a", "b", "c", "e"):
            if getattr(self, k) > MAX_LENGTH:
                raise ValueError(f"Scara.{k} = {getattr(self, k):g} m is not the size of a robot "
                                 f"(at most {MAX_LENGTH:g} m)")
        object.__setattr__(self, "theta1_limits", _limits(self.theta1_limits, "Scara.theta1_limits", angle=True))
        object.__setattr__(self, "theta2_limits", _limits(self.theta2_limits, "Scara.theta2_limits", angle=True))
        object.__setattr__(self, "d_limits", _limits(self.d_limits, "Scara.d_limits", angle=False))
        if not isinstance(self.links, Mapping):
            raise _checks.InputError(f"Scara.links must be a mapping name -> Capsule, got {_checks.show(self.links)}")
        for name, cap in self.links.items():
            if not isinstance(name, str) or not isinstance(cap, Capsule):
                raise _checks.InputError(f"Scara.links must map names to Capsule objects, got {name!r}: "
                                f"{_checks.show(cap)}")
        object.__setattr__(self, "links", FrozenMap(self.links))
        for k, unit in (("velocity_limits", "rad/s, rad/s, m/s"), ("acceleration_limits", "rad/s², rad/s², m/s²")):
            v = getattr(self, k)
            if v is not None:
                v = _checks.vector(v, f"Scara.{k}", 3, what=f"positive numbers ({unit})")
                if min(v) <= 0:
                    raise _checks.InputError(f"Scara.{k} must be positive ({unit}), got {v}")
                object.__setattr__(self, k, v)
        for k in ("name", "source"):
            if not isinstance(getattr(self, k), str):
                raise _checks.InputError(f"Scara.{k} must be a string, got {_checks.show(getattr(self, k))}")

    # -- transforms (eqs. 5-7) ---------------------------------------------
    def T1(self, theta1) -> np.ndarray:
        """Eq. (5), shape (..., 4, 4)."""
        return numeric()["T1"](_checks.float_array(theta1, "theta1"))

    def T2(self, theta1, theta2) -> np.ndarray:
        """Eq. (6), shape (..., 4, 4)."""
        theta1, theta2 = _joints(theta1=theta1, theta2=theta2)
        return numeric()["T2"](theta1, theta2, self.a, self.b)

    def T3(self, theta1, theta2, d) -> np.ndarray:
        """Eq. (7), shape (..., 4, 4)."""
        theta1, theta2, d = _joints(theta1=theta1, theta2=theta2, d=d)
        return numeric()["T3"](theta1, theta2, d, self.a, self.b, self.c, self.e)

    def frame(self, k: int, theta1, theta2, d) -> np.ndarray:
        """The transform of frame ``k`` (0: identity, 1: T1, 2: T2, 3: T3), (..., 4, 4)."""
        theta1, theta2, d = _joints(theta1=theta1, theta2=theta2, d=d)
        shape = np.broadcast_shapes(theta1.shape, theta2.shape, d.shape)
        if k == 0:
            return np.broadcast_to(np.eye(4), shape + (4, 4))
        if k == 1:
            return np.broadcast_to(self.T1(theta1), shape + (4, 4))
        if k == 2:
            return np.broadcast_to(self.T2(theta1, theta2), shape + (4, 4))
        if k == 3:
            return self.T3(theta1, theta2, d)
        raise ValueError(f"frame must be 0, 1, 2 or 3, got {k!r}")

    # -- forward kinematics (eq. 8) --------------------------------------------
    def fk(self, theta1, theta2, d) -> np.ndarray:
        """End-effector point in frame 0 (eq. 8).

        Parameters
        ----------
        theta1, theta2 : array_like, radians
        d : array_like, metres

        Returns
        -------
        ndarray, shape (..., 3)
            ``x = a cos θ1 + c cos(θ1 + θ2)``, ``y = a sin θ1 + c sin(θ1 + θ2)``,
            ``z = b - e - d``.
        """
        theta1, theta2, d = _joints(theta1=theta1, theta2=theta2, d=d)
        return numeric()["fk"](theta1, theta2, d, self.a, self.b, self.c, self.e)[..., :3, 0]

    # -- velocities: the Jacobian of eq. (8) ---------------------------------------
    def jacobian(self, theta1, theta2, d) -> np.ndarray:
        """The Jacobian ``J = ∂(x, y, z) / ∂(θ1, θ2, d)`` of eq. (8) (:func:`scara_lib.symbolic.jacobian`).

        Parameters
        ----------
        theta1, theta2 : array_like, radians
        d : array_like, metres

        Returns
        -------
        ndarray, shape (..., 3, 3)
            Row i, column k: ``∂p_i / ∂q_k``; the end effector's velocity is ``J @ q̇``
            (metres per second for q̇ in rad/s, rad/s and m/s).

        Examples
        --------
        >>> from scara_lib import load_robot
        >>> cobra = load_robot("cobra600")                 # a = 0.325 m, c = 0.275 m
        >>> J = cobra.jacobian(0.0, 0.0, 0.1)               # the stretched arm, along x0
        >>> J.round(3) + 0.0                                # (+ 0.0: no negative zeros)
        array([[ 0.   ,  0.   ,  0.   ],
               [ 0.6  ,  0.275,  0.   ],
               [ 0.   ,  0.   , -1.   ]])

        No joint speed moves the stretched arm's end effector along x0 (the first row is
        zero): the configuration is singular, ``det J = 0``.
        """
        theta1, theta2, d = _joints(theta1=theta1, theta2=theta2, d=d)
        return numeric()["jacobian"](theta1, theta2, d, self.a, self.c)

    def manipulability(self, theta1, theta2, d) -> np.ndarray:
        """Yoshikawa's manipulability ``sqrt(det(J Jᵀ)) = |det J| = a·c·|sin θ2|``, m².

        The volume of the end effector's velocities that unit joint speeds reach; zero at the
        singular configurations θ2 = 0 and ±π (:func:`scara_lib.symbolic.jacobian_det`).

        Returns
        -------
        ndarray, shape (...)
            The broadcast shape of the three arguments.
        """
        theta1, theta2, d = _joints(theta1=theta1, theta2=theta2, d=d)
        shape = np.broadcast_shapes(theta1.shape, theta2.shape, d.shape)
        det = numeric()["jacobian_det"](theta2, self.a, self.c)
        return np.broadcast_to(np.abs(np.asarray(det, dtype=float)), shape).copy()

    # -- inverse kinematics (eq. 23) -------------------------------------------
    def ik(self, x, y, z):
        """Both inverse-kinematics solutions of a point, with error flags (eq. 23).

        The paper's ``[θ1, θ2, d, err1, θ12, θ22, err2] = invk(x, y, z)``.

        Parameters
        ----------
        x, y, z : array_like
            Points in frame 0, metres; broadcast together to shape ``...``.

        Returns
        -------
        q : ndarray, shape (2, ..., 3)
            ``q[0]`` solution 1 (θ2 in [0, π]), ``q[1]`` solution 2 (θ2 < 0),
            as (θ1, θ2, d) with angles in (-π, π].  Where the point is out of
            reach the entries are NaN.
        valid : ndarray of bool, shape (2, ...)
        reason : ndarray of int8, shape (2, ...)
            :class:`IKReason` codes (``IKReason(r).label`` reads them).

        Notes
        -----
        At θ2 = 0 or π the two solutions coincide (and are both solution 1).
        """
        f = numeric()
        x, y, z = _joints(x=x, y=y, z=z)
        x, y, z = np.broadcast_arrays(x, y, z)
        D = f["cos_theta2"](x, y, self.a, self.c)
        reach = (D >= -1 - TOL) & (D <= 1 + TOL) & np.isfinite(D)
        Dc = np.where(reach, np.clip(D, -1.0, 1.0), np.nan)
        d = np.broadcast_to(f["d"](z, self.b, self.e), x.shape)
        q = np.empty((2,) + x.shape + (3,))
        for k, sigma in enumerate((1.0, -1.0)):
            t2 = _wrap(f["theta2"](Dc, sigma))
            t2 = np.where(np.isnan(Dc), np.nan, t2)
            q[k, ..., 0] = f["theta1"](x, y, t2, self.a, self.c)
            q[k, ..., 1] = t2
            q[k, ..., 2] = d
        reason = np.zeros((2,) + x.shape, dtype=np.int8)
        # the first failing check wins: reach, then θ1, θ2, d
        checks = [(~self.within(q[..., 2], self.d_limits), IKReason.D_LIMIT),
                  (~self.within(q[..., 1], self.theta2_limits), IKReason.THETA2_LIMIT),
                  (~self.within(q[..., 0], self.theta1_limits), IKReason.THETA1_LIMIT),
                  (~np.broadcast_to(reach, reason.shape), IKReason.OUT_OF_REACH)]
        for bad, code in checks:
            reason = np.where(bad, np.int8(code), reason)
        return q, reason == IKReason.OK, reason

    @staticmethod
    def within(v, limits) -> np.ndarray:
        """``lo - TOL <= v <= hi + TOL`` elementwise (False for NaN)."""
        v = np.asarray(v, dtype=float)
        return (v >= limits[0] - TOL) & (v <= limits[1] + TOL)

    def joints_within_limits(self, theta1, theta2, d) -> np.ndarray:
        """True where a configuration respects all three joint limits."""
        return (self.within(theta1, self.theta1_limits) & self.within(theta2, self.theta2_limits)
                & self.within(d, self.d_limits))

    # -- link shapes (eqs. 2-4) ------------------------------------------------
    def link_segments(self, theta1, theta2, d) -> dict[str, tuple[np.ndarray, np.ndarray, float]]:
        """Each capsule's axis end points in frame 0 (eqs. 2-4).

        Returns
        -------
        dict name -> (p0, p1, radius)
            ``p0``, ``p1`` of shape (..., 3).
        """
        out = {}
        for name, cap in self.links.items():
            T = self.frame(cap.frame, theta1, theta2, d)
            ends = [T[..., :3, :3] @ np.asarray(p, float) + T[..., :3, 3] for p in (cap.p0, cap.p1)]
            out[name] = (ends[0], ends[1], cap.radius)
        return out

    def link_points(self, theta1, theta2, d, *, spacing: float = 0.01) -> dict[str, np.ndarray]:
        """Points of each link's shape in frame 0: ``P_link_0 = T_k · P_link`` (eqs. 2-4).

        Parameters
        ----------
        theta1, theta2, d : array_like
            One configuration or arrays of them (shape ``...``).
        spacing : float
            Pitch of the points filling each capsule, metres.

        Returns
        -------
        dict name -> ndarray, shape (..., n_link, 3)
        """
        out = {}
        for name, cap in self.links.items():
            T = self.frame(cap.frame, theta1, theta2, d)
            P = cap.local_points(spacing)
            out[name] = np.einsum("...ij,nj->...ni", T[..., :3, :3], P) + T[..., None, :3, 3]
        return out

    def reach(self) -> tuple[float, float]:
        """Inner and outer radius of the end effector's horizontal reach, metres.

        The distance from the z0 axis of eq. (8) at θ2 = π and θ2 = 0
        (``|a - c|`` and ``a + c``), evaluated from the sympy model.
        """
        r = numeric()["reach"]
        return float(r(np.pi, self.a, self.c)), float(r(0.0, self.a, self.c))

    def z_of_d(self, d) -> np.ndarray:
        """Height of the end effector in frame 0 for a quill stroke ``d`` (eq. 8: ``z = b - e - d``), metres."""
        return np.asarray(numeric()["z"](_checks.float_array(d, "d"), self.b, self.e), dtype=float)

    def d_of_z(self, z) -> np.ndarray:
        """The quill stroke that puts the end effector at height ``z`` (eq. 23: ``d = b - e - z``), metres."""
        return np.asarray(numeric()["d"](_checks.float_array(z, "z"), self.b, self.e), dtype=float)

    def joint2_origin(self) -> np.ndarray:
        """Frame 2's origin (the joint-2 axis at link height) with θ1 = 0, (3,), metres: ``(a, 0, b)`` of eq. (6)."""
        return self.T2(0.0, 0.0)[:3, 3].copy()
