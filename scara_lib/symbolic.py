"""Symbolic SCARA kinematics with sympy: the single source of every formula.

Everything numeric in :mod:`scara_lib.kinematics` is lambdified from the
expressions built here, so no kinematic formula is typed twice by hand.

Symbols (the paper's names)
---------------------------
``theta1, theta2, d``
    The generalised coordinates ``q = [θ1, θ2, d]`` (two revolute joints and
    the prismatic quill).
``a, b, c, e``
    Link length 1, height of joint 2 above frame 0, link length 2 and the
    offset from joint 2 down to the end effector at ``d = 0`` (eqs. 6-7).
``c1, c2, c3``
    Offsets of the workspace frame "e" (eq. 10).  The paper has ``c3 = 0``;
    :mod:`scara_lib.grid` uses ``c3`` to put the height layers on the stroke.
``x, y, z``
    A point in frame 0.

Every builder is cached: the model is built once per process, and the slow ones
(``simplify``, ``solve``: about 2 s in all) also on disk, so that the next process,
a notebook's kernel for one, reads sympy's own result back instead of deriving it
again (:func:`_on_disk`; ``SCARA_LIB_CACHE_DIR`` says where, empty turns it off).

Examples
--------
>>> from scara_lib import symbolic as S
>>> S.end_effector().T
Matrix([[a*cos(theta1) + c*cos(theta1 + theta2), a*sin(theta1) + c*sin(theta1 + theta2), b - d - e, 1]])
"""
from __future__ import annotations

import functools
import hashlib
import os
import sys
import tempfile
from functools import lru_cache
from pathlib import Path

import sympy as sp

theta1, theta2, d = sp.symbols("theta1 theta2 d", real=True)
a, b, c, e = sp.symbols("a b c e", positive=True)
c1, c2, c3 = sp.symbols("c1 c2 c3", real=True)
x, y, z = sp.symbols("x y z", real=True)
#: elbow sign: +1 for arrival solution 1 (θ2 in [0, π]), -1 for solution 2
sigma = sp.Symbol("sigma", real=True)

__all__ = [
    "theta1", "theta2", "d", "a", "b", "c", "e", "c1", "c2", "c3", "x", "y", "z", "sigma",
    "rot_x", "rot_z", "trans", "T1", "T2", "T3", "end_effector", "T0", "T0_inverse",
    "T0_transpose_error", "to_e", "fk_xyz", "horizontal_reach", "jacobian", "jacobian_det",
    "ik_solution", "fk_ik_residual",
]


# ---------------------------------------------------------------- the derivations, kept on disk
def cache_dir() -> Path | None:
    """Where derived expressions are kept between processes, or None (not kept).

    ``SCARA_LIB_CACHE_DIR`` if set (empty: nothing is kept), else the user's cache
    directory: ``$XDG_CACHE_HOME/scara_lib`` (``~/.cache/scara_lib``), on Windows
    ``%LOCALAPPDATA%\\scara_lib``.
    """
    env = os.environ.get("SCARA_LIB_CACHE_DIR")
    if env is not None:
        return Path(env) if env.strip() else None
    if sys.platform == "win32" and os.environ.get("LOCALAPPDATA"):
        return Path(os.environ["LOCALAPPDATA"]) / "scara_lib"
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "scara_lib"


@lru_cache(maxsize=None)
def _source_key() -> str:
    """This module's source and sympy's version: a change of either derives anew."""
    h = hashlib.sha256(Path(__file__).read_bytes())
    h.update(sp.__version__.encode())
    return h.hexdigest()[:16]


def _is_derived(value) -> bool:
    """What a builder returns: a sympy expression or matrix, or a tuple or dict of them."""
    if isinstance(value, dict):
        return all(isinstance(k, str) for k in value) and all(map(_is_derived, value.values()))
    if isinstance(value, tuple):
        return all(map(_is_derived, value))
    return isinstance(value, (sp.Basic, sp.MatrixBase))


def _on_disk(builder):
    """Keep what ``builder(*args)`` derives in :func:`cache_dir`, as ``sympy.srepr`` text.

    Deriving is sympy's work every time the cache has no entry; an entry is that
    result written out exactly (``srepr``: every symbol with its assumptions) and
    read back by evaluating it with sympy's names, which gives the same expression
    (the tests check ``srepr`` round trips and equality with a fresh derivation).
    Any problem with the cache (unwritable, a damaged entry) only means deriving
    again: the cache can make a process faster, never wrong or failing.
    """
    @functools.wraps(builder)
    def wrapper(*args):
        where = cache_dir()
        name = "-".join([builder.__name__, *map(str, args)])
        path = None
        if where is not None and name.replace("-", "").replace("_", "").isalnum():
            try:
                path = where / f"symbolic-{_source_key()}" / f"{name}.srepr"
                text = path.read_text(encoding="utf-8")
                value = eval(text, vars(sp).copy())   # noqa: S307 (sympy's srepr, our own cache)
                if _is_derived(value):
                    return value
            except Exception:   # no entry yet, or a damaged one: derive
                pass
        value = builder(*args)
        if path is not None:
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
                fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
                with os.fdopen(fd, "w", encoding="utf-8") as f:
                    f.write(sp.srepr(value))
                os.replace(tmp, path)   # atomic: a process reading at the same time sees all or nothing
            except OSError:
                pass
        return value
    return wrapper


# ---------------------------------------------------------------- elementary transforms
def rot_z(q) -> sp.Matrix:
    """Homogeneous rotation by ``q`` about z (the first factor of eqs. 5, 6 and 10)."""
    return sp.Matrix([[sp.cos(q), -sp.sin(q), 0, 0],
                      [sp.sin(q), sp.cos(q), 0, 0],
                      [0, 0, 1, 0],
                      [0, 0, 0, 1]])


def rot_x(q) -> sp.Matrix:
    """Homogeneous rotation by ``q`` about x (the last factor of eq. 7, with ``q = π``)."""
    return sp.Matrix([[1, 0, 0, 0],
                      [0, sp.cos(q), -sp.sin(q), 0],
                      [0, sp.sin(q), sp.cos(q), 0],
                      [0, 0, 0, 1]])


def trans(tx, ty, tz) -> sp.Matrix:
    """Homogeneous translation by ``(tx, ty, tz)``."""
    return sp.Matrix([[1, 0, 0, tx],
                      [0, 1, 0, ty],
                      [0, 0, 1, tz],
                      [0, 0, 0, 1]])


# ---------------------------------------------------------------- forward kinematics
@lru_cache(maxsize=None)
def T1() -> sp.Matrix:
    """Eq. (5): link 1 rotates about z0 by θ1."""
    return rot_z(theta1)


@lru_cache(maxsize=None)
@_on_disk
def T2() -> sp.Matrix:
    """Eq. (6): ``T2 = T1 · Trans(a, 0, b) · Rz(θ2)``."""
    return sp.simplify(T1() * trans(a, 0, b) * rot_z(theta2))


@lru_cache(maxsize=None)
@_on_disk
def T3() -> sp.Matrix:
    """Eq. (7): ``T3 = T2 · Trans(c, 0, -e - d) · Rx(π)``.

    ``d`` moves positively along -z1 (the quill goes down); ``Rx(π)`` turns the
    tool frame so that its z axis points down.
    """
    return sp.simplify(T2() * trans(c, 0, -e - d) * rot_x(sp.pi))


@lru_cache(maxsize=None)
@_on_disk
def end_effector() -> sp.Matrix:
    """Eq. (8): the end-effector point in frame 0, ``T3 · [0, 0, 0, 1]ᵀ`` (4 × 1)."""
    return sp.simplify(T3() * sp.Matrix([0, 0, 0, 1]))


def fk_xyz() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """The three forward-kinematics expressions ``(x, y, z)`` of eq. (8)."""
    p = end_effector()
    return p[0], p[1], p[2]


@lru_cache(maxsize=None)
@_on_disk
def horizontal_reach() -> sp.Expr:
    """Distance of the end effector from the z0 axis, ``sqrt(x² + y²)`` of eq. (8).

    sympy simplifies it to ``sqrt(a² + c² + 2ac·cos θ2)``: the outer reach is
    its value at θ2 = 0 (the stretched arm, ``a + c``), the inner one at
    θ2 = π (``|a - c|``).
    """
    X, Y, _ = fk_xyz()
    return sp.sqrt(sp.trigsimp(sp.expand(X**2 + Y**2)))


# ---------------------------------------------------------------- velocities: the Jacobian
@lru_cache(maxsize=None)
@_on_disk
def jacobian() -> sp.Matrix:
    """The Jacobian of eq. (8), ``J = ∂(x, y, z) / ∂(θ1, θ2, d)`` (3 × 3).

    Column k is the end effector's velocity per unit speed of joint k: ``ṗ = J(q)·q̇``.
    sympy differentiates the forward equations (:func:`fk_xyz`); nothing is typed:

    >>> jacobian()
    Matrix([
    [-a*sin(theta1) - c*sin(theta1 + theta2), -c*sin(theta1 + theta2),  0],
    [ a*cos(theta1) + c*cos(theta1 + theta2),  c*cos(theta1 + theta2),  0],
    [                                      0,                       0, -1]])
    """
    return sp.simplify(sp.Matrix(fk_xyz()).jacobian(sp.Matrix([theta1, theta2, d])))


@lru_cache(maxsize=None)
@_on_disk
def jacobian_det() -> sp.Expr:
    """``det J`` of :func:`jacobian`: ``-a·c·sin θ2``.

    The planar block (x, y by θ1, θ2) has the determinant ``a·c·sin θ2``; the quill adds
    the factor ``∂z/∂d = -1``.  It vanishes at θ2 = 0 (the stretched arm) and θ2 = ±π
    (the folded one): there the arm cannot move its end effector along the line of its
    links, and near there a small step of the end effector needs a large step of θ1, θ2.
    Where the elbow changes (θ2 crosses 0), the arm passes through this singularity.

    >>> jacobian_det()
    -a*c*sin(theta2)
    """
    return sp.simplify(jacobian().det())


# ---------------------------------------------------------------- workspace frame "e"
@lru_cache(maxsize=None)
def T0() -> sp.Matrix:
    """Eq. (10): frame 0 → frame "e", ``T0 = Rz(π/2) · Trans(c1, -c2, c3)``.

    The paper's eq. (10) is this with ``c3 = 0``; a point seen from 0 is seen
    from "e" as ``p_e = T0 · p_0`` (eq. 14).
    """
    return rot_z(sp.pi / 2) * trans(c1, -c2, c3)


@lru_cache(maxsize=None)
@_on_disk
def T0_inverse() -> sp.Matrix:
    """The true inverse of T0: frame "e" → frame 0 (the correct eq. 22).

    For a rigid transform ``[R t; 0 1]`` the inverse is ``[Rᵀ -Rᵀt; 0 1]``;
    sympy's general inverse gives the same matrix.
    """
    return sp.simplify(T0().inv())


@lru_cache(maxsize=None)
@_on_disk
def T0_transpose_error() -> sp.Matrix:
    """``T0ᵀ - T0⁻¹``: what the paper's eq. (22) gets wrong.

    The rotation block agrees (a rotation's transpose is its inverse) but the
    translation of T0 ends up in the bottom *row* of ``T0ᵀ``, so ``T0ᵀ · p_e``
    has a wrong homogeneous coordinate and no translation back to frame 0.
    """
    return sp.simplify(T0().T - T0_inverse())


@lru_cache(maxsize=None)
@_on_disk
def to_e(name: str) -> sp.Matrix:
    """Eqs. (15)-(18): ``T0·T1``, ``T0·T2``, ``T0·T3`` and the end effector in "e".

    Parameters
    ----------
    name : {"T1", "T2", "T3", "end_effector"}
    """
    builders = {"T1": T1, "T2": T2, "T3": T3, "end_effector": end_effector}
    if name not in builders:
        raise ValueError(f"to_e: unknown name {name!r}; use one of {sorted(builders)}")
    return sp.simplify(T0() * builders[name]())


# ---------------------------------------------------------------- inverse kinematics (eq. 23)
@lru_cache(maxsize=None)
@_on_disk
def ik_solution() -> dict[str, sp.Expr]:
    """Inverse kinematics derived from the forward equations (eq. 23).

    Derivation (each step is done by sympy, not typed):

    1. ``x² + y²`` of eq. (8) simplifies to ``a² + c² + 2ac·cos θ2``; solving
       for ``cos θ2`` gives ``D(x, y)``.
    2. ``θ2 = σ·acos(D)`` with ``σ = +1`` (solution 1, θ2 in [0, π]) or
       ``σ = -1`` (solution 2).
    3. With ``k1 = a + c·cos θ2`` and ``k2 = c·sin θ2``, eq. (8) reads
       ``x = k1·cos θ1 - k2·sin θ1``, ``y = k1·sin θ1 + k2·cos θ1``: a linear
       system in ``(cos θ1, sin θ1)``; its solution, up to the positive factor
       ``k1² + k2²``, gives ``θ1 = atan2(k1·y - k2·x, k1·x + k2·y)``.
    4. ``z = b - e - d`` solved for ``d``.

    Returns
    -------
    dict
        ``"cos_theta2"``: D(x, y); ``"theta2"``: θ2(D, σ) = σ·acos(D);
        ``"theta1"``: θ1(x, y, θ2); ``"d"``: d(z).
    """
    X, Y, Z = fk_xyz()
    Dsym, C, S = sp.symbols("D C S", real=True)
    r2 = sp.trigsimp(sp.expand(X**2 + Y**2))                    # a² + 2ac·cos θ2 + c²
    cos_t2 = sp.solve(sp.Eq(x**2 + y**2, r2.subs(sp.cos(theta2), Dsym)), Dsym)[0]
    t2 = sigma * sp.acos(Dsym)
    # step 3: rewrite X, Y as linear in cos θ1, sin θ1
    Xe = sp.expand(sp.expand_trig(X)).subs({sp.cos(theta1): C, sp.sin(theta1): S})
    Ye = sp.expand(sp.expand_trig(Y)).subs({sp.cos(theta1): C, sp.sin(theta1): S})
    sol = sp.solve([sp.Eq(x, Xe), sp.Eq(y, Ye)], [C, S], dict=True)[0]
    denom = sp.factor(sp.denom(sp.together(sol[C])))            # k1² + k2² > 0
    t1 = sp.atan2(sp.simplify(sol[S] * denom), sp.simplify(sol[C] * denom))
    d_sol = sp.solve(sp.Eq(z, Z), d)[0]
    return {"cos_theta2": sp.simplify(cos_t2), "theta2": t2, "theta1": t1, "d": d_sol}


@lru_cache(maxsize=None)
@_on_disk
def fk_ik_residual() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """``FK(IK(x, y, z)) - (x, y, z)`` simplified, for either elbow (``σ² = 1``).

    The three entries simplify to zero: the symbolic proof that the inverse
    kinematics inverts eq. (8) for both solutions.  Used by the tests and
    shown in notebook 03.
    """
    ik = ik_solution()
    X, Y, Z = fk_xyz()
    D = ik["cos_theta2"]
    # θ2 = σ·acos(D): cos θ2 = D, sin θ2 = σ·sqrt(1 - D²)
    s2 = sigma * sp.sqrt(1 - D**2)
    k1, k2 = a + c * D, c * s2
    # θ1 = atan2(Sn, Cn): cos θ1 = Cn/N, sin θ1 = Sn/N with N = sqrt(Cn² + Sn²)
    Sn = (k1 * y - k2 * x)
    Cn = (k1 * x + k2 * y)
    # the radicand factors to (x² + y²)², so N = x² + y² (positive off the axis)
    N = sp.sqrt(sp.factor(sp.expand(Cn**2 + Sn**2).subs(sigma**2, 1)))
    subs = {sp.cos(theta1): Cn / N, sp.sin(theta1): Sn / N,
            sp.cos(theta2): D, sp.sin(theta2): s2, d: ik["d"]}
    out = []
    for expr, target in ((X, x), (Y, y), (Z, z)):
        r = sp.expand(sp.expand_trig(expr)).subs(subs) - target
        r = sp.simplify(sp.expand(sp.simplify(r)).subs(sigma**2, 1))
        out.append(r)
    return tuple(out)
