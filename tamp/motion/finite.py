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

__all__ = ["require_finite", "require_finite_q", "require_configuration", "require_configurations"]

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
    if type(value) is np.ndarray and value.dtype == _F64 and value.ndim == 1 and math.isfinite(value.sum()):
        return True  # a configuration on the hot path: one sum (an overflow falls through)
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
