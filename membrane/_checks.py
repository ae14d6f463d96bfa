"""Shared input validation of the membrane package (private).

Every helper raises ``TypeError`` for a value of the wrong type and
``ValueError`` for a value out of range, naming the owner (function or
class), the parameter, the value and the valid range, so that bad input never
turns into a silent NaN or a cryptic casadi/numpy error.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__: list[str] = []

#: Scalar types accepted as real numbers (bool is rejected separately).
REAL_TYPES = (int, float, np.integer, np.floating)


def _prefix(owner: str) -> str:
    return f"{owner}: " if owner else ""


def is_real(value: Any) -> bool:
    """Whether ``value`` is a real scalar (int, float or numpy scalar, not bool)."""
    return isinstance(value, REAL_TYPES) and not isinstance(value, (bool, np.bool_))


def real(owner: str, name: str, value: Any, *, positive: bool = False,
         nonnegative: bool = False, above: float | None = None,
         at_most: float | None = None) -> float:
    """``value`` as a finite float, checked against the requested range."""
    p = _prefix(owner)
    if not is_real(value):
        raise TypeError(f"{p}{name} must be a real number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{p}{name} must be finite, got {value!r}")
    if positive and value <= 0:
        raise ValueError(f"{p}{name} must be positive (> 0), got {value!r}")
    if nonnegative and value < 0:
        raise ValueError(f"{p}{name} must be non-negative (>= 0), got {value!r}")
    if above is not None and not value > above:
        raise ValueError(f"{p}{name} must be > {above:g}, got {value!r}")
    if at_most is not None and not value <= at_most:
        raise ValueError(f"{p}{name} must be <= {at_most:g}, got {value!r}")
    return value


def integer(owner: str, name: str, value: Any, *, minimum: int) -> int:
    """``value`` as an int ``>= minimum``."""
    p = _prefix(owner)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{p}{name} must be an int, got {value!r}")
    if value < minimum:
        raise ValueError(f"{p}{name} must be an int >= {minimum}, got {value!r}")
    return int(value)


def finite_array(owner: str, name: str, value: Any, *, ndim: int | None = None) -> np.ndarray:
    """``value`` as a float array without NaN or infinity (optionally of ``ndim`` dimensions)."""
    p = _prefix(owner)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(
            f"{p}{name} must be a real number or an array of real numbers, got {value!r}"
        ) from None
    if ndim is not None and arr.ndim != ndim:
        raise ValueError(f"{p}{name} must be {ndim}-dimensional, got shape {arr.shape}")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        index = tuple(int(i) for i in np.unravel_index(bad[0], arr.shape))
        where = "" if arr.ndim == 0 else f" at index {index[0] if arr.ndim == 1 else index}"
        raise ValueError(f"{p}{name} must be finite, got {float(arr.flat[bad[0]])!r}{where}")
    return arr


def optional_name(owner: str, name: str, value: Any) -> str | None:
    """``value`` if it is None or a str."""
    if value is not None and not isinstance(value, str):
        raise TypeError(f"{_prefix(owner)}{name} must be a str or None, got {value!r}")
    return value


def flag(owner: str, name: str, value: Any, *, optional: bool = False) -> bool | None:
    """``value`` if it is a bool (or None when ``optional``)."""
    if (value is None and optional) or isinstance(value, (bool, np.bool_)):
        return None if value is None else bool(value)
    allowed = "a bool or None" if optional else "a bool"
    raise TypeError(f"{_prefix(owner)}{name} must be {allowed}, got {value!r}")


def optional_callable(owner: str, name: str, value: Any) -> Any:
    """``value`` if it is None or callable."""
    if value is not None and not callable(value):
        raise TypeError(f"{_prefix(owner)}{name} must be callable or None, got {value!r}")
    return value


def instance(owner: str, name: str, value: Any, cls: type, what: str) -> Any:
    """``value`` if it is an instance of ``cls`` (``what`` names the expected type)."""
    if not isinstance(value, cls):
        raise TypeError(f"{_prefix(owner)}{name} must be {what}, got {value!r}")
    return value
