# SPDX-License-Identifier: MIT
"""Argument checks shared by the public API: numbers are numbers, flags are bools."""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np

MAX_SEED = 2**64 - 1


def scalar(value: Any) -> Any:
    """A 0-d array as its NumPy scalar; anything else as it is."""
    if isinstance(value, np.ndarray) and value.ndim == 0:
        return value[()]
    return value


def real(value: Any, name: str) -> float:
    """A real number (not a bool, not a string); a 0-d numeric array counts."""
    value = scalar(value)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__}")
    return float(value)


def flag(value: Any, name: str) -> bool:
    """A bool (Python's or NumPy's, a 0-d bool array too); truthy stand-ins such as "no"
    or nan are refused."""
    value = scalar(value)
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be a bool, got {type(value).__name__}")
    return bool(value)


def integer(value: Any, name: str) -> int:
    """An integer (not a bool); a 0-d integer array counts."""
    value = scalar(value)
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral)):
        raise TypeError(f"{name} must be an integer, got {type(value).__name__}")
    return int(value)


def seed(value: Any) -> int:
    """A seed in [0, 2^64)."""
    s = integer(value, "seed")
    if not 0 <= s <= MAX_SEED:
        raise ValueError(f"seed must be in [0, 2**64), got {s}")
    return s


def numeric_array(value: Any, name: str) -> np.ndarray:
    """A float64 array of the values, refusing strings, objects and bools."""
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name} must be a numeric array") from exc
    if raw.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be a numeric array, got dtype {raw.dtype}")
    return raw.astype(np.float64, copy=False)
