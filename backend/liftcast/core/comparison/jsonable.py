"""Strict JSON of the report: non-finite floats become ``None``, numpy scalars Python ones."""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def _num(x: float) -> float | None:
    """``x`` as a Python float, ``None`` if it is not finite."""
    x = float(x)
    return x if math.isfinite(x) else None


def _clean(x: Any) -> Any:
    """Replace non-finite floats by None (strict JSON)."""
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_clean(v) for v in x]
    if isinstance(x, float | np.floating):
        return float(x) if math.isfinite(x) else None
    if isinstance(x, np.integer):
        return int(x)
    if isinstance(x, np.bool_):
        return bool(x)
    return x
