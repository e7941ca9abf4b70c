"""Scaling a normalized mesh to the cube size a run asks for."""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from t2a.discretize.normalize import normalize
from t2a.discretize.voxelize import MAX_GRID_CELLS
from t2a.errors import DiscretizationError, T2AWarning
from t2a.models import Mesh

__all__ = ["MIN_CUBES_ACROSS", "SPAN_LIMITS", "fit_mesh"]

#: Under this many cubes across its largest extent, an object loses its shape.
MIN_CUBES_ACROSS = 5


def fit_mesh(
    mesh: Mesh,
    *,
    pitch: float,
    cubes: int = 10,
    height: float | None = None,
    up: str | None = None,
    units: str | None = None,
) -> Mesh:
    """Normalize ``mesh`` (z up, on the ground, centred) and scale it for the cubes.

    Args:
        mesh: the mesh as generated or loaded.
        pitch: the cube edge, metres.
        cubes: cubes across the largest extent (used when ``height`` is None).
        height: a real height in metres instead.
        up: up axis override for `t2a.normalize`.
        units: units override for `t2a.normalize`.

    Returns:
        The mesh in the build frame at its build size (metres).

    Raises:
        DiscretizationError: ``pitch`` or ``height`` is not a positive finite length,
            ``cubes`` not a whole number from 1 (a bool is neither), or the object
            would be outside `SPAN_LIMITS` or wider than any grid t2a makes.

    Warns:
        T2AWarning: the object spans fewer than `MIN_CUBES_ACROSS` cubes.
    """
    pitch = _length("pitch", pitch)
    height = None if height is None else _length("height", height)
    if isinstance(cubes, bool) or not isinstance(cubes, int) or cubes < 1:
        raise DiscretizationError(f"cubes must be a whole number from 1, got {cubes!r}")
    real = normalize(mesh, up=up, units=units)
    widest, tall = float(real.extents.max()), float(real.extents[2])
    if height is not None:
        if tall <= 0:
            normalize(mesh, up=up, units=units, height=height)  # raises: flat along up
        factor = height / tall
    else:
        try:
            factor = float(cubes) * pitch / widest
        except OverflowError:
            factor = math.inf
    across = _check_span(factor * widest, pitch)
    fitted = real.model_copy(update={"vertices": _frozen(real.vertices * factor)})
    if across < MIN_CUBES_ACROSS:
        warnings.warn(
            f"the object spans only {across:.1f} cubes across at a {pitch * 100:g} cm cube; "
            f"its shape will be lost. Ask for more cubes (--cubes 10), a larger --height, "
            f"or a smaller --pitch.",
            T2AWarning,
            stacklevel=2,
        )
    return fitted


#: The sizes (metres) t2a computes with: outside them rounding makes faces vanish.
SPAN_LIMITS = (1e-6, 1e6)


def _check_span(span: float, pitch: float) -> float:
    """The object's cubes across for a largest extent of ``span`` metres; refuses absurd sizes."""
    across = span / pitch
    low, high = SPAN_LIMITS
    if not math.isfinite(span) or span > high or across > MAX_GRID_CELLS:
        size = f"{span:.3g} m" if math.isfinite(span) else "too large to compute"
        raise DiscretizationError(
            f"the object would be {size} across ({across:.3g} cubes of {pitch:g} m), "
            f"more than any grid t2a makes ({MAX_GRID_CELLS} cells) or {high:g} m; ask for "
            f"fewer cubes across (--cubes) or a smaller --height"
        )
    if span < low:
        raise DiscretizationError(
            f"the object would be {span:.3g} m across, too small to compute with (at least "
            f"{low:g} m); sizes are in metres: a pitch of 0.1 m is a 10 cm cube"
        )
    return across


def _frozen(vertices: np.ndarray) -> np.ndarray:
    out = np.ascontiguousarray(vertices, dtype=np.float64)
    out.setflags(write=False)
    return out


def _length(name: str, value: Any) -> float:
    """``value`` as a positive finite length in metres, else a `DiscretizationError`."""
    try:
        out = float(value) if not isinstance(value, bool) else math.nan
    except (TypeError, ValueError, OverflowError):
        out = math.nan
    if not (math.isfinite(out) and out > 0):
        raise DiscretizationError(
            f"{name} must be a positive finite length in metres, got {value!r}"
        )
    return out
