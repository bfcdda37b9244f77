"""Argument checks shared by the public functions.

Every public function validates what it is given and raises a ``ValueError``
(or ``TypeError`` for the wrong kind of object) whose message **names the
argument** and shows the value, so that a student never meets an error from
deep inside numpy.  The rules are the same everywhere:

* numbers may be Python or numpy scalars (``np.int64(10)``, ``np.float32(0.5)``);
* booleans are never numbers (``True`` is not 1 m), strings are never numbers
  (``"0.05"`` is refused, not parsed) and ``None`` is never a number;
* non-finite values (``nan``, ``inf``) are refused unless asked for;
* an index is an integer (``1.5`` is not a cell; ``2.0`` is accepted as 2).
"""
from __future__ import annotations

import dataclasses
import math
import numbers
import operator
from collections.abc import Iterator, Mapping

import numpy as np

__all__ = ["FrozenMap", "FrozenArray", "frozen_array", "InputError", "cell", "mask", "real", "integer", "flag", "vector",
           "float_array", "index_array", "holds_bool", "memory_limit", "joints", "is_real", "show", "equal", "ArrayEq"]


class InputError(ValueError, TypeError):
    """A bad argument or field: both a ``ValueError`` and a ``TypeError``, so that
    ``except ValueError`` catches every input error of the library, whether the
    value had the wrong kind (``"0.05"`` for a number) or the wrong value (-1)."""


def show(value, limit: int = 80) -> str:
    """``repr(value)``, shortened, and safe for objects whose ``repr`` raises."""
    try:
        text = repr(value)
    except BaseException:  # noqa: BLE001 - a hostile __repr__ must not hide the real error
        text = f"<a {type(value).__name__} that cannot be shown>"
    if len(text) > limit:
        text = text[: limit - 5] + " ...)"
    return text


def is_real(value) -> bool:
    """True for a real number (Python or numpy scalar, or a 0-d numeric array); False
    for booleans, strings, None and everything else."""
    if isinstance(value, (bool, np.bool_)):
        return False
    if isinstance(value, np.ndarray):
        return value.ndim == 0 and value.dtype.kind in "iuf"
    return isinstance(value, numbers.Real)


def real(value, name: str, *, positive: bool = False, nonneg: bool = False, finite: bool = True,
         lo: float | None = None, hi: float | None = None, unit: str = "") -> float:
    """``value`` as a float, or an error that names ``name``.

    Examples
    --------
    >>> real(np.int64(10), "crossover_deg")
    10.0
    >>> real(True, "cell_size")
    Traceback (most recent call last):
    ...
    scara_lib._checks.InputError: cell_size must be a number, got True (a bool)
    """
    if not is_real(value):
        raise InputError(f"{name} must be a number{unit_text(unit)}, got {show(value)} (a {type(value).__name__})")
    try:
        v = float(value)
    except OverflowError:                      # an int of 400 digits
        raise InputError(f"{name} is too large to be a number{unit_text(unit)}: {show(value)}") from None
    if finite and not math.isfinite(v):
        raise ValueError(f"{name} must be a finite number{unit_text(unit)}, got {show(value)}")
    if math.isnan(v):
        raise ValueError(f"{name} must be a number{unit_text(unit)}, got nan")
    if positive and not v > 0:
        raise ValueError(f"{name} must be positive{unit_text(unit)}, got {show(value)}")
    if nonneg and not v >= 0:
        raise ValueError(f"{name} must not be negative{unit_text(unit)}, got {show(value)}")
    if lo is not None and v < lo or hi is not None and v > hi:
        raise ValueError(f"{name} must lie in [{lo}, {hi}]{unit_text(unit)}, got {show(value)}")
    return v


def unit_text(unit: str) -> str:
    return f" ({unit})" if unit else ""


def integer(value, name: str, *, nonneg: bool = False, positive: bool = False) -> int:
    """``value`` as an int (integral floats such as ``2.0`` accepted), or an error naming ``name``."""
    if not is_real(value):
        raise InputError(f"{name} must be an integer, got {show(value)} (a {type(value).__name__})")
    try:
        v = float(value)
    except OverflowError:
        raise InputError(f"{name} is too large: {show(value)}") from None
    if not math.isfinite(v) or v != math.floor(v):
        raise ValueError(f"{name} must be an integer, got {show(value)}")
    i = int(value)
    if positive and i <= 0:
        raise ValueError(f"{name} must be a positive integer, got {show(value)}")
    if nonneg and i < 0:
        raise ValueError(f"{name} must not be negative, got {show(value)}")
    return i


def flag(value, name: str) -> bool:
    """``value`` as a bool: only ``True`` / ``False`` (or numpy's) are accepted."""
    if not isinstance(value, (bool, np.bool_)):
        raise InputError(f"{name} must be True or False, got {show(value)}")
    return bool(value)


def vector(value, name: str, n: int = 3, *, what: str = "numbers") -> tuple[float, ...]:
    """A sequence of ``n`` finite real numbers as a tuple of floats.

    Strings, mappings, sets, booleans, generators and ``None`` are refused with
    the argument's name (a string of three characters is not a point).

    Examples
    --------
    >>> vector([1, np.float32(2), 3], "goal")
    (1.0, 2.0, 3.0)
    >>> vector("abc", "goal")
    Traceback (most recent call last):
    ...
    scara_lib._checks.InputError: goal must be three finite numbers, got 'abc' (a str)
    """
    count = {1: "one", 2: "two", 3: "three", 4: "four"}.get(n, str(n))
    head = f"{name} must be {count} finite {what}"
    if isinstance(value, (str, bytes, dict, set, frozenset, Iterator)) or value is None \
            or is_real(value) or isinstance(value, (bool, np.bool_)):
        raise InputError(f"{head}, got {show(value)} (a {type(value).__name__})")
    if isinstance(value, np.ndarray):
        items = list(value) if value.ndim == 1 else None
    else:
        try:
            items = list(value)
        except Exception:  # noqa: BLE001 - not iterable, or a hostile __iter__
            items = None
    if items is None or len(items) != n:
        raise InputError(f"{head}, got {show(value)}")
    out = []
    for i, v in enumerate(items):
        if not is_real(v):
            raise InputError(f"{head}, got {show(value)}: {name}[{i}] is {show(v)}")
        try:
            f = float(v)
        except OverflowError:
            f = math.inf
        if not math.isfinite(f):
            raise InputError(f"{head}, got {show(value)}: {name}[{i}] is {show(v, 40)}")
        out.append(f)
    return tuple(out)


def float_array(value, name: str, *, finite: bool = False) -> np.ndarray:
    """``value`` (a number or an array of numbers) as a float array.

    ``None``, strings, booleans and objects are refused (numpy would turn
    ``None`` into NaN silently).  NaN is allowed unless ``finite``.
    """
    if value is None or isinstance(value, (str, bytes, bool, np.bool_)):
        raise InputError(f"{name} must be a number or an array of numbers, got {show(value)}")
    try:
        arr = np.asarray(value)
    except Exception:  # noqa: BLE001 - ragged lists and the like
        raise InputError(f"{name} must be a number or an array of numbers, got {show(value)}") from None
    if arr.dtype.kind not in "iuf":
        raise InputError(f"{name} must hold numbers, got {show(value)} (dtype {arr.dtype})")
    arr = arr.astype(float, copy=False)
    if finite and not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {show(value)}")
    return arr


def index_array(value, name: str) -> np.ndarray:
    """An integer index (or an array of them) as an int64 array; ``1.5`` is refused."""
    if value is None or isinstance(value, (str, bytes, bool, np.bool_)):
        raise InputError(f"{name} must be an integer index, got {show(value)}")
    try:
        arr = np.asarray(value)
    except Exception:  # noqa: BLE001
        raise InputError(f"{name} must be an integer index, got {show(value)}") from None
    if arr.dtype.kind in "iu":
        return arr.astype(np.int64, copy=False)
    if arr.dtype.kind == "f" and np.all(np.isfinite(arr)) and np.all(arr == np.floor(arr)):
        return arr.astype(np.int64)
    raise ValueError(f"{name} must be an integer index (a cell has whole-number indices), got {show(value)}")


def joints(value, name: str = "joints", *, min_rows: int = 1) -> np.ndarray:
    """An (N, 3) array of finite joint values (θ1, θ2, d), N >= ``min_rows``, as float64.

    Strings, booleans, ``None`` and objects are refused (numpy would read ``"1"``
    as a number and ``True`` as 1); a single configuration (3,) is not a path.

    Examples
    --------
    >>> joints([[0, 0.5, 0.1], [0.1, 0.5, 0.1]]).shape
    (2, 3)
    >>> joints([["0", 0, 0]])
    Traceback (most recent call last):
    ...
    scara_lib._checks.InputError: joints must be an (N, 3) array of numbers (θ1, θ2 in radians, d in metres), got [['0', 0, 0]] (dtype <U21)
    """
    what = "an (N, 3) array of numbers (θ1, θ2 in radians, d in metres)"
    if value is None or isinstance(value, (str, bytes, bool, np.bool_, dict, set)):
        raise InputError(f"{name} must be {what}, got {show(value)}")
    try:
        arr = np.asarray(value)
    except Exception:  # noqa: BLE001 - ragged lists and the like
        raise InputError(f"{name} must be {what}, got {show(value)}") from None
    if arr.dtype.kind not in "iuf":
        raise InputError(f"{name} must be {what}, got {show(value)} (dtype {arr.dtype})")
    if arr.ndim != 2 or arr.shape[1] != 3 or arr.shape[0] < min_rows:
        raise InputError(f"{name} must have shape (N, 3) with N >= {min_rows}, got {arr.shape}")
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(arr), axis=1))[0])
        raise InputError(f"{name} must be finite; row {bad} is {arr[bad].tolist()}")
    return arr


def holds_bool(value) -> bool:
    """Whether ``value`` is a bool or holds one at any depth: numpy reads ``[[True, 0]]``
    as the integers ``[[1, 0]]``, so a check of the array's dtype alone lets it through.

    Examples
    --------
    >>> holds_bool([[True, 0]]), holds_bool([[1, 0]]), holds_bool(np.array([[0, 1]]))
    (True, False, False)
    """
    if isinstance(value, (bool, np.bool_)):
        return True
    if isinstance(value, np.ndarray):
        return value.dtype == bool or value.dtype.hasobject and any(holds_bool(v) for v in value.flat)
    if isinstance(value, (list, tuple)):
        return any(holds_bool(v) for v in value)
    return False


def memory_limit(value, name: str = "memory_limit") -> int | None:
    """A byte count (> 0) or ``None`` (no limit)."""
    if value is None:
        return None
    v = real(value, name, positive=True, unit="bytes, or None for no limit")
    return int(v)


def cell(value, name: str = "cell", n: int = 3) -> tuple[int, ...]:
    """``n`` whole-number indices, e.g. a cell (f, c, h); ``(1.5, 2, 3)`` is refused.

    Examples
    --------
    >>> cell(np.array([1, 2, 3]))
    (1, 2, 3)
    """
    if isinstance(value, (str, bytes, dict, set, Iterator)) or value is None or is_real(value):
        raise InputError(f"{name} must be {n} integer indices, got {show(value)}")
    try:
        items = list(value)
    except Exception:  # noqa: BLE001 - not iterable, or a hostile __iter__
        raise InputError(f"{name} must be {n} integer indices, got {show(value)}") from None
    if len(items) != n:
        raise InputError(f"{name} must be {n} integer indices, got {show(value)}")
    return tuple(integer(v, f"{name}[{i}]") for i, v in enumerate(items))


def mask(value, name: str, shape: tuple) -> np.ndarray:
    """A boolean array of exactly ``shape`` (e.g. the obstacle cells of a grid)."""
    if not isinstance(value, np.ndarray) or value.dtype != bool:
        raise InputError(f"{name} must be a boolean array of shape {tuple(shape)} (e.g. grid.voxelize(boxes)), "
                         f"got {show(value)}")
    if value.shape != tuple(shape):
        raise InputError(f"{name} has shape {value.shape}, the grid has shape {tuple(shape)}")
    return value


class FrozenMap(Mapping):
    """A read-only mapping (``robot.links``, the bundled footprints): a robot is shared by every caller of
    :func:`~scara_lib.load_robot` (it is cached), so no caller may change it.

    Unlike ``types.MappingProxyType`` it can be copied and pickled.

    Examples
    --------
    >>> m = FrozenMap({"a": 1})
    >>> m["a"], dict(m)
    (1, {'a': 1})
    >>> m.clear()
    Traceback (most recent call last):
    ...
    AttributeError: 'FrozenMap' object has no attribute 'clear'
    """

    __slots__ = ("_items",)

    def __init__(self, items=()):
        object.__setattr__(self, "_items", dict(items))

    def __getitem__(self, key):
        return self._items[key]

    def __iter__(self):
        return iter(self._items)

    def __len__(self):
        return len(self._items)

    def __setattr__(self, name, value):
        raise AttributeError(f"a {type(self).__name__} cannot be changed")

    def __repr__(self):
        return f"{type(self).__name__}({self._items!r})"

    def __eq__(self, other):
        return isinstance(other, Mapping) and dict(self.items()) == dict(other.items())

    def __hash__(self):
        return hash(tuple(sorted(self._items.items(), key=lambda kv: str(kv[0]))))

    def __reduce__(self):
        return (type(self), (self._items,))


def freeze_result(result, arrays) -> None:
    """Make a frozen result's arrays read-only and its ``timings`` a read-only mapping.

    Called from ``__post_init__`` (and after unpickling) of the result dataclasses
    (smoothing, timing): a plot or a student cannot change what was found.
    ``arrays`` names the fields; a field that is None is skipped.
    """
    for name in arrays:
        a = getattr(result, name)
        if a is not None:
            a.setflags(write=False)
    if hasattr(result, "timings") and not isinstance(result.timings, FrozenMap):
        object.__setattr__(result, "timings", FrozenMap(result.timings))


class FrozenArray(np.ndarray):
    """The array type of :func:`frozen_array`: a read-only constant (:data:`~scara_lib.grid.MOVES`, a footprint)
    that is shared by every caller, so no caller may change it in place.

    numpy refuses writes into a read-only array but still lets ``a.shape = ...``,
    ``a.dtype = ...``, ``a.strides = ...`` and ``a.resize(...)`` reinterpret it for every
    other user; a constant refuses them with an ``AttributeError`` that names it.
    Assigning the value it already has is allowed (nothing changes).  Views and copies
    behave as ordinary arrays again (``np.reshape(MOVES, -1)`` is a reshaped view,
    ``MOVES.astype(np.int32)`` a converted copy), what a ufunc computes from a constant
    is a plain ``ndarray``, and a constant prints like the array it holds and unpickles
    as a constant.
    """

    #: the constant's name for the messages ("" if it has none); None for views and copies (they may be changed)
    _constant: str | None = None

    def _refuse(self, what: str, hint: str) -> AttributeError:
        name = self._constant or "arr"
        subject = f"{self._constant} is a read-only constant" if self._constant else \
            "this array is a read-only constant of scara_lib"
        return AttributeError(f"{subject}: {what} ({hint.format(name)})")

    def __setattr__(self, attr, value):
        if self._constant is not None:
            if attr in ("shape", "dtype", "strides") and _same(getattr(self, attr), value, attr):
                return                              # e.g. putting back the shape it has
            hint = {"shape": "np.reshape({}, new_shape) gives a reshaped view",
                    "dtype": "{}.astype(dtype) gives a converted copy"}.get(attr, "np.array({}) gives a copy to change")
            raise self._refuse(f"its {attr} cannot be changed in place", hint)
        super().__setattr__(attr, value)

    def __delattr__(self, attr):
        if self._constant is not None:
            raise self._refuse(f"its {attr} cannot be deleted", "np.array({}) gives a copy to change")
        super().__delattr__(attr)

    def resize(self, *new_shape, refcheck: bool = True):
        if self._constant is not None:
            raise self._refuse("it cannot be resized in place", "np.resize({}, new_shape) gives a resized copy")
        return super().resize(*new_shape, refcheck=refcheck)

    def __array_wrap__(self, array, context=None, return_scalar=False):
        # what a ufunc computes from a constant (MOVES + 1, MOVES == m, MOVES.sum()) is an ordinary array
        return np.ndarray.__array_wrap__(self.view(np.ndarray), array, context, return_scalar)

    def __repr__(self):
        return repr(self.view(np.ndarray))

    def __reduce__(self):
        plain = self.view(np.ndarray)
        if self._constant is None:                  # a view or a copy: an ordinary array
            return plain.__reduce__()
        return (frozen_array, (plain, self._constant or None))


def _same(current, value, attr: str) -> bool:
    """Whether assigning ``value`` to ``attr`` (shape, dtype, strides) would leave it as ``current``."""
    try:
        if attr == "dtype":
            return np.dtype(value) == current
        items = value if isinstance(value, (tuple, list)) else (value,)
        return tuple(operator.index(v) for v in items) == tuple(current)
    except (TypeError, ValueError, OverflowError):
        return False


def frozen_array(a, name: str | None = None) -> FrozenArray:
    """A read-only copy of ``a`` (module constants a caller must not change), named ``name`` in the messages.

    Neither its values (``a[0, 0] = 5``, ``a.flags.writeable = True``) nor its shape,
    dtype or strides can be changed in place: see :class:`FrozenArray`.

    Examples
    --------
    >>> moves = frozen_array([[1, 0], [-1, 0]], "MOVES")
    >>> moves
    array([[ 1,  0],
           [-1,  0]])
    >>> moves.shape = (4,)
    Traceback (most recent call last):
    ...
    AttributeError: MOVES is a read-only constant: its shape cannot be changed in place (np.reshape(MOVES, new_shape) gives a reshaped view)
    >>> moves[0, 0] = 5
    Traceback (most recent call last):
    ...
    ValueError: assignment destination is read-only
    >>> type(moves + 1).__name__, np.reshape(moves, -1).tolist()
    ('ndarray', [1, 0, -1, 0])
    """
    arr = np.array(a)
    if arr.dtype.hasobject:
        raise InputError(f"a frozen array holds numbers or booleans, got {show(a)} (dtype {arr.dtype})")
    # backed by an immutable bytes object, so that not even a.flags.writeable = True makes it writable
    out = np.frombuffer(arr.tobytes(), dtype=arr.dtype).reshape(arr.shape).view(FrozenArray)
    object.__setattr__(out, "_constant", "" if name is None else str(name))
    return out


def equal(a, b) -> bool:
    """``a == b`` as one bool for the library's values: arrays compared with
    ``np.array_equal`` (NaN equal to NaN), tuples, mappings and dataclasses field by field."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        if not (isinstance(a, np.ndarray) and isinstance(b, np.ndarray)) or a.shape != b.shape:
            return False
        return bool(np.array_equal(a, b, equal_nan=a.dtype.kind in "fc" and b.dtype.kind in "fc"))
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        return type(a) is type(b) and all(equal(getattr(a, f.name), getattr(b, f.name))
                                          for f in dataclasses.fields(a))
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(equal(x, y) for x, y in zip(a, b))
    if isinstance(a, Mapping) and isinstance(b, Mapping):
        return a.keys() == b.keys() and all(equal(a[k], b[k]) for k in a)
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return bool(a == b)


class ArrayEq:
    """For frozen dataclasses that hold arrays: ``==`` compares field by field with
    :func:`equal` and returns a bool (a dataclass's own ``==`` would compare tuples of
    arrays and raise numpy's "truth value is ambiguous")."""

    def __eq__(self, other):
        if type(other) is not type(self):
            return NotImplemented
        return equal(self, other)

    __hash__ = None
