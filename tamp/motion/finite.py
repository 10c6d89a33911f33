"""Refuse NaN and infinity at the motion level's public entry points.

NaN compares false with everything: a NaN configuration passes every
collision test, a NaN box is never hit, and a NaN distance ends in
``math.ceil``'s bare ``ValueError`` deep inside a planner. So every public
entry point calls ``require_finite`` first, and the error names the argument.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from tamp.errors import InputError

__all__ = ["require_finite", "require_finite_q", "require_configuration", "require_configurations", "require_count",
           "require_numbers"]

_F64 = np.dtype(np.float64)


def require_finite(where: str, **values: Any) -> None:
    """Raise InputError naming ``where`` and the argument when a value holds NaN or an infinity.

    ``None`` values are skipped (optional arguments); anything that is not
    numbers is left to the caller's own checks.
    """
    for name, value in values.items():
        if value is None or _finite(value):
            continue
        raise InputError(f"{where}: {name} must be finite numbers, got {_show(value)}",
                         "NaN and infinity are not coordinates: check where the numbers come from")


def require_finite_q(where: str, q: Any) -> None:
    """``require_finite(where, q=q)`` for one configuration, on the planners' hot path.

    A 1-D array's Python sum is finite unless an entry is NaN or infinite (or
    the sum overflows, which the full check then sorts out): 0.4 us instead of 2.
    """
    try:
        if math.isfinite(sum(q.tolist())):
            return
    except (AttributeError, TypeError):  # not an array, or not 1-D
        pass
    require_finite(where, q=q)


def require_configuration(where: str, q: Any, dof: int) -> None:
    """Raise InputError unless q is one configuration: ``dof`` finite numbers (hot path: one sum, one len)."""
    try:
        if math.isfinite(sum(q.tolist() if type(q) is np.ndarray else q)) and len(q) == dof:
            return
    except TypeError:  # strings, None, a scalar, rows of rows: worded below
        pass
    require_finite(where, q=q)
    _refuse_shape(where, "q", q, (dof,), f"{dof} finite numbers (a configuration: one angle per joint)")


def require_configurations(where: str, qs: Any, dof: int, name: str = "qs") -> np.ndarray:
    """``qs`` as a (rows, dof) float array of finite numbers, or InputError naming ``name``."""
    try:
        a = np.asarray(qs, dtype=float)
    except (TypeError, ValueError):
        a = None
    if a is not None and a.ndim == 2 and a.shape[1] == dof and math.isfinite(a.sum()):
        return a
    require_finite(where, **{name: qs})
    _refuse_shape(where, name, qs, (-1, dof), f"rows of {dof} finite numbers, one configuration per row")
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
        if isinstance(value, (int, np.integer)) and not isinstance(value, bool) and value >= 0:
            continue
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
    if isinstance(value, float):  # the common scalar case, without numpy
        return math.isfinite(value)
    if type(value) is np.ndarray and value.dtype == _F64:  # one sum (an overflow falls through to the full test):
        # a Python sum of a short row's floats costs a fifth of numpy's
        if math.isfinite(sum(value.tolist()) if value.ndim == 1 and value.size <= 64 else float(value.sum())):
            return True
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return True  # not numbers: the caller's own check words that
    return bool(np.isfinite(a).all())


def _show(value: Any) -> str:
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return repr(value)
    text = str(a.round(4).tolist())
    return text if len(text) <= 80 else text[:77] + "..."
