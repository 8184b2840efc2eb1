"""Argument checks of the public API: a wrong type raises TypeError, a value out of range
ValueError, each naming the parameter, the value given and what is valid (the extension
would otherwise report pybind11's "incompatible function arguments" or truncate a float)."""

from __future__ import annotations

import math
import numbers

import numpy as np

UINT64_MAX = 2**64 - 1
INT32_MAX = 2**31 - 1

_BOUND_TEXT = {UINT64_MAX: "2**64 - 1", INT32_MAX: "2**31 - 1"}


def _bound(value: int) -> str:
    return _BOUND_TEXT.get(value, str(value))


def integer(name: str, value, low: int = 0, high: int = UINT64_MAX) -> int:
    """value as a Python int in [low, high]: TypeError for a non-integer (a float, even an
    integral one, a bool, a string), ValueError outside the range."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral, np.integer)):
        raise TypeError(f"{name} must be an integer in [{_bound(low)}, {_bound(high)}], got "
                        f"{value!r} ({type(value).__name__})")
    v = int(value)
    if not low <= v <= high:
        raise ValueError(f"{name} must be an integer in [{_bound(low)}, {_bound(high)}], got {v}")
    return v


def real(name: str, value, low: float = -math.inf, finite: bool = True) -> float:
    """value as a float: TypeError for a non-number, ValueError if not finite (finite=True)
    or below low."""
    if isinstance(value, (bool, np.bool_)) or \
            not isinstance(value, (numbers.Real, np.floating, np.integer)):
        raise TypeError(f"{name} must be a number, got {value!r} ({type(value).__name__})")
    v = float(value)
    if (finite and not math.isfinite(v)) or v < low:
        what = "a finite number" if finite else "a number"
        if low > -math.inf:
            what += f" >= {low:g}"
        raise ValueError(f"{name} must be {what}, got {v!r}")
    return v


def hidden_layers(value, name: str = "hidden") -> list:
    """Hidden layer sizes: a non-empty sequence of integers >= 1."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
        raise TypeError(f"{name} must be a sequence of layer sizes such as (64, 64), got "
                        f"{value!r} ({type(value).__name__})")
    sizes = list(value)
    if not sizes:
        raise ValueError(f"{name} must list at least one hidden layer size, e.g. (64, 64)")
    return [integer(f"{name}[{i}]", h, 1, INT32_MAX) for i, h in enumerate(sizes)]


def string(param: str, value) -> str:
    """A name given as str."""
    if not isinstance(value, str):
        raise TypeError(f"{param} must be a name (str), got {value!r} ({type(value).__name__})")
    return value
