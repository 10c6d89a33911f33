"""Refuse NaN and infinity at the motion level's public entry points.

NaN compares false with everything: a NaN configuration passes every
collision test, a NaN box is never hit, and a NaN distance ends in
``math.ceil``'s bare ``ValueError`` deep inside a planner. So every public
entry point calls ``require_finite`` first, and the error names the argument.

The same helpers refuse what is not real numbers at all (a string, None, a
dict, a complex number, an object array): numpy's conversion would raise a
bare ``ValueError``/``TypeError``, turn None into a NaN the caller never
wrote, or drop an imaginary part with only a warning.
"""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np

from tamp.errors import InputError

__all__ = ["MAX_ANGLE", "describe", "require_angles", "require_configuration", "require_configurations",
           "require_count", "require_finite", "require_finite_q", "require_numbers", "require_real", "require_scalar"]

_F64 = np.dtype(np.float64)

MAX_COUNT = 10**9  # a count (joints, samples, seeds, attempts) is at most this: numpy refuses larger arrays anyway
MAX_ANGLE = 1e6  # rad: a joint value (and a base's or a box's angle) is at most this in size. Past ~1e15 a motion's
# intermediate configurations a + t d round to a itself (the ulp of 1e16 is 2), so a motion would be checked
# and certified at its start only; at 1e6 the ulp is 1e-10 rad, far below any resolution.


def require_finite(where: str, **values: Any) -> None:
    """Raise InputError naming ``where`` and the argument unless each value is real, finite numbers.

    Not numbers at all (a string, None, a dict, complex numbers, an object) is refused first
    ("must be finite numbers, got str 'ab'"); shapes are left to the caller's own checks.
    An optional argument that was not given is not passed here.
    """
    for name, value in values.items():
        if isinstance(value, float):  # the common scalar case, without numpy
            if math.isfinite(value):
                continue
        elif type(value) is np.ndarray and value.dtype is _F64:  # the common array case, one sum (as _finite)
            if math.isfinite(sum(value.tolist()) if value.ndim == 1 and value.size <= 64 else float(value.sum())):
                continue
            if _finite(value):  # a sum that overflowed
                continue
        else:
            _refuse_type(where, name, value, "finite numbers")
            if _finite(value):
                continue
        raise InputError(f"{where}: {name} must be finite numbers, got {_show(value)}",
                         "NaN and infinity are not coordinates: check where the numbers come from")


def require_angles(where: str, **values: Any) -> None:
    """Raise InputError unless each value (real, finite: ``require_finite`` passed it) is within +-``MAX_ANGLE``."""
    for name, value in values.items():
        if isinstance(value, float):
            top = abs(value)
        elif type(value) is np.ndarray and value.ndim == 1 and value.size <= 64:
            top = max(map(abs, value.tolist()), default=0.0)
        else:
            top = float(np.max(np.abs(np.asarray(value, dtype=float)), initial=0.0))
        if not top <= MAX_ANGLE:
            raise InputError(f"{where}: {name} holds an angle of {top:.4g} rad; angles must be within "
                             f"+-{MAX_ANGLE:g} rad (far past it a motion's configurations round to its ends)",
                             "wrap continuous joints into [-pi, pi) first (tamp.motion.arm.wrap_angles): "
                             "the same pose, 2 pi round")


def require_real(where: str, expected: str = "finite numbers", hint: str = "", **values: Any) -> None:
    """Raise InputError unless each value is real numbers (any shape; NaN and infinity are the caller's)."""
    for name, value in values.items():
        _refuse_type(where, name, value, expected, hint)


def require_scalar(where: str, **values: Any) -> None:
    """Raise InputError unless each value is one real number (not a list, a string, None or a bool)."""
    for name, value in values.items():
        if isinstance(value, float) or (_real_scalar(value) and np.ndim(value) == 0):
            continue
        raise InputError(f"{where}: {name} must be a number, got {describe(value)}", "e.g. 1.0")


def describe(value: Any) -> str:
    """A value for an error message: its type and a short repr ("str 'ab'", "tuple (1, 2)", "None")."""
    if value is None:
        return "None"
    text = repr(value)
    if len(text) > 80:
        text = text[:77] + "..."
    return f"{type(value).__name__} {text}"


_REAL_KINDS = "iuf"  # numpy dtype kinds of real numbers: bool, complex, strings and objects are not


def _real_scalar(v: Any) -> bool:
    return isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_))


def _first_bad(value: Any) -> tuple | None:
    """``(leaf,)`` for the first entry of value that is not a real number, or None when all are."""
    if isinstance(value, np.ndarray):
        kind = value.dtype.kind
        if kind in _REAL_KINDS:
            return None
        if kind != "O":
            return (value.flat[0].item(),) if value.size else None
        value = value.ravel().tolist() if value.ndim else [value.item()]
    if isinstance(value, (list, tuple)):
        for v in value:
            bad = _first_bad(v)
            if bad is not None:
                return bad
        return None
    return None if _real_scalar(value) else (value,)


def _refuse_type(where: str, name: str, value: Any, expected: str, hint: str = "") -> None:
    """InputError unless value is real numbers (of any shape, rows of unequal length included)."""
    if type(value) is np.ndarray and value.dtype.kind in _REAL_KINDS:
        return
    if not isinstance(value, (str, bytes, dict)):
        try:
            a = np.asarray(value)
        except (TypeError, ValueError):  # rows of unequal length (a shape, the caller's), or worse
            a = None
        if a is not None and a.dtype.kind in _REAL_KINDS:
            return
    bad = _first_bad(value) if isinstance(value, (list, tuple, np.ndarray)) else (value,)
    if bad is None:
        return
    leaf = bad[0]
    if isinstance(leaf, np.generic):
        leaf = leaf.item()
    got = describe(leaf) + (" (not a real number)" if isinstance(leaf, complex) else
                            "" if isinstance(leaf, (bool, np.bool_)) else " (not a number)")
    if leaf is not value:
        text = repr(value)
        got += f" in {text if len(text) <= 80 else text[:77] + '...'}"
    raise InputError(f"{where}: {name} must be {expected}, got {got}",
                     hint or "write plain numbers (no quotes, no None), e.g. [0.0, 1.57]")


def require_finite_q(where: str, q: Any) -> None:
    """``require_finite(where, q=q)`` for one configuration, on the planners' hot path.

    A 1-D array's Python sum is finite unless an entry is NaN or infinite (or
    the sum overflows, which the full check then sorts out): 0.4 us instead of 2.
    """
    try:
        if math.isfinite(sum(q.tolist())):
            return
    except (AttributeError, TypeError, OverflowError):  # not an array, or not 1-D; an int beyond any float
        pass
    require_finite(where, q=q)


def require_configuration(where: str, q: Any, dof: int) -> None:
    """Raise InputError unless q is one configuration: ``dof`` finite numbers (hot path: one sum, one len)."""
    try:
        if math.isfinite(sum(q.tolist() if type(q) is np.ndarray else q)) and len(q) == dof:
            return
    except (TypeError, OverflowError):  # strings, None, a scalar, rows of rows, an int beyond any float: worded below
        pass
    expected = f"{dof} finite numbers (a configuration: one angle per joint)"
    _refuse_type(where, "q", q, expected, "e.g. [0.0, 1.57] for a two-joint arm")
    require_finite(where, q=q)
    _refuse_shape(where, "q", q, (dof,), expected)


def require_configurations(where: str, qs: Any, dof: int, name: str = "qs") -> np.ndarray:
    """``qs`` as a (rows, dof) float array of finite numbers, or InputError naming ``name``."""
    try:
        a = np.asarray(qs)
        a = a.astype(float, copy=False) if a.dtype.kind in _REAL_KINDS else None  # not complex: no cast, no warning
    except (TypeError, ValueError):
        a = None
    if a is not None and a.ndim == 2 and a.shape[1] == dof and math.isfinite(a.sum()):
        return a
    expected = f"rows of {dof} finite numbers, one configuration per row"
    _refuse_type(where, name, qs, expected, "e.g. [[0.0, 0.0], [0.1, 0.0]] for a two-joint arm")
    require_finite(where, **{name: qs})
    _refuse_shape(where, name, qs, (-1, dof), expected)
    return np.asarray(qs, dtype=float)  # pragma: no cover  (an overflowing sum of finite numbers)


def require_numbers(where: str, **values: Any) -> None:
    """Raise InputError unless each value is a sequence of real numbers: float() would take "1" and True."""
    for name, value in values.items():
        items = value if isinstance(value, (tuple, list, np.ndarray)) else None
        bad = "not a list of numbers" if items is None else next(
            (repr(v) for v in items if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.number))),
            None)
        if bad is not None:
            raise InputError(f"{where}: {name} must be numbers, got {bad} in {value!r}"
                             if items is not None else f"{where}: {name} must be a list of numbers, got {value!r}",
                             "write numbers without quotes, e.g. (1.0, 1.0)")


def require_count(where: str, **values: Any) -> None:
    """Raise InputError unless each value is a whole number >= 0 (a count: seeds, attempts, samples)."""
    for name, value in values.items():
        if isinstance(value, (int, np.integer)) and not isinstance(value, bool) and 0 <= value <= MAX_COUNT:
            continue
        if isinstance(value, (int, np.integer)) and not isinstance(value, bool) and value > MAX_COUNT:
            raise InputError(f"{where}: {name} must be at most {MAX_COUNT:,}, got {describe(value)}",
                             "a count of joints, samples or attempts beyond it is no arm's and no machine's")
        raise InputError(f"{where}: {name} must be a whole number >= 0, got {value!r}",
                         f"e.g. {name}=32")


def _refuse_shape(where: str, name: str, value: Any, shape: tuple[int, ...], expected: str) -> None:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        a = None
    if a is not None and a.ndim == len(shape) and all(s < 0 or s == n for s, n in zip(shape, a.shape)):
        return  # numbers, finite, of the right shape (a sum that overflowed): fine
    got = repr(value) if a is None or value is None else f"shape {a.shape}: {_show(value)}"
    if len(got) > 100:
        got = got[:97] + "..."
    raise InputError(f"{where}: {name} must be {expected}, got {got}",
                     "e.g. [0.0, 1.57] for a two-joint arm")


def _finite(value: Any) -> bool:
    """Whether real numbers (``_refuse_type`` passed them) are all finite."""
    if isinstance(value, float):  # the common scalar case, without numpy
        return math.isfinite(value)
    if type(value) is np.ndarray and value.dtype == _F64:  # one sum (an overflow falls through to the full test):
        # a Python sum of a short row's floats costs a fifth of numpy's
        if math.isfinite(sum(value.tolist()) if value.ndim == 1 and value.size <= 64 else float(value.sum())):
            return True
    try:
        a = np.asarray(value, dtype=float)
    except OverflowError:  # a Python int too large for a float
        return False
    except (TypeError, ValueError):
        return True  # rows of unequal length: the caller's shape check words that
    return bool(np.isfinite(a).all())


def _show(value: Any) -> str:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):  # an int beyond any float among them: not echoed whole
        text = repr(value)
        return text if len(text) <= 80 else text[:77] + "..."
    text = str(a.round(4).tolist())
    return text if len(text) <= 80 else text[:77] + "..."
