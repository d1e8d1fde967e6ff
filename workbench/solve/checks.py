"""Input checks shared by the builder and the element types' ``add`` functions (ParameterError naming the input)."""

from __future__ import annotations

import numpy as np

from .. import params as _p

AXIS_NAMES = {"x": 0, "y": 1, "z": 2}
#: the name of the fixed ground in body references
GROUND = "ground"


def vector(name: str, value, n: int = 3, unit: str = "") -> np.ndarray:
    """n finite numbers as a float array."""
    arr = np.asarray(value, dtype=float).ravel() if value is not None else None
    if arr is None or arr.size != n or not np.all(np.isfinite(arr)):
        raise _p.ParameterError(name, value, f"{n} finite numbers", unit)
    return arr


def rotation(name: str, value) -> np.ndarray:
    """A 3x3 rotation matrix (None: identity): orthonormal to 1e-9 (typed-in matrices), det +1."""
    if value is None:
        return np.eye(3)
    a = np.asarray(value, dtype=float)
    if a.shape != (3, 3) or not np.allclose(a.T @ a, np.eye(3), atol=1e-9) or np.linalg.det(a) < 0.0:
        raise _p.ParameterError(name, value, "a 3x3 rotation matrix (orthonormal columns, det +1): "
                                "column k = element axis k in the reference frame")
    return a


def axis_index(name: str, value) -> int:
    """An element axis: 'x', 'y', 'z' or 0, 1, 2."""
    if isinstance(value, str) and value.lower() in AXIS_NAMES:
        return AXIS_NAMES[value.lower()]
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool) and 0 <= int(value) <= 2:
        return int(value)
    raise _p.ParameterError(name, value, "'x', 'y', 'z' or 0, 1, 2 (an element axis)")


def clearance(name: str, value) -> float:
    """A clearance or stroke [m], >= 0 (``math.inf``: no stop on that side)."""
    x = _p.real(name, value, "m")
    if not (x >= 0.0):
        raise _p.ParameterError(name, value, ">= 0 (math.inf: no stop on that side)", "m")
    return x


def three(name: str, value, unit: str, check=_p.non_negative) -> list:
    """One number for the three element axes, or three numbers, each passing ``check``."""
    vals = np.broadcast_to(np.asarray(value, dtype=float), (3,)) if np.ndim(value) == 0 else value
    if len(vals) != 3:
        raise _p.ParameterError(name, value, "a number or 3 numbers (element axes x, y, z)", unit)
    return [check(f"{name}[{k}]", float(v), unit) for k, v in enumerate(vals)]
