"""Argument checks of the Python-side layers (builder, paths, results, built-in models),
with the messages of the compiled module: the argument's name, what it must be, what it
got. ``TypeError`` for a value of the wrong kind (str, bool, complex, object, None),
``ValueError`` for a wrong shape or a non-finite number."""

from __future__ import annotations

import math
from typing import Any, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt


def real_array(value: Any, name: str, shape: Optional[Tuple[int, ...]] = None,
               finite: bool = True) -> npt.NDArray[np.float64]:
    """``value`` as a new float64 array of real numbers (ints and floats only)."""
    if value is None or isinstance(value, (str, bytes, dict, complex)):
        raise TypeError(f"{name}: expected real numbers, got {type(value).__name__}")
    try:
        a = np.asarray(value)
    except (ValueError, TypeError) as e:
        raise type(e)(f"{name}: cannot be read as an array ({e})") from None
    if a.dtype.kind not in "iuf":
        kind = "booleans" if a.dtype.kind == "b" else f"an array of dtype {a.dtype}"
        raise TypeError(f"{name}: expected real numbers, got {kind}")
    a = a.astype(np.float64)
    if shape is not None and a.shape != shape:
        raise ValueError(f"{name}: expected shape {shape}, got {a.shape}")
    if finite and not np.isfinite(a).all():
        raise ValueError(f"{name}: NaN or inf")
    return a


def real_number(value: Any, name: str, finite: bool = True) -> float:
    """``value`` as a float: an int or a float (numpy scalars too), not a bool or a str."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name}: expected a real number, got {type(value).__name__}")
    x = float(value)
    if finite and not math.isfinite(x):
        raise ValueError(f"{name}: expected a finite number, got {x}")
    return x


def choice(value: Any, name: str, choices: Sequence[str]) -> str:
    """One of the option strings ``choices`` (exact)."""
    expected = " or ".join(repr(c) for c in choices)
    if not isinstance(value, str):
        raise TypeError(f"{name}: expected {expected}, got {type(value).__name__}")
    if value not in choices:
        raise ValueError(f"{name}: expected {expected}, got {value!r}")
    return value
