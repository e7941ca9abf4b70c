"""Scaling a normalized mesh to the cube size a run asks for."""

from __future__ import annotations

import warnings

from t2a.discretize.normalize import normalize
from t2a.errors import T2AWarning
from t2a.models import Mesh

__all__ = ["MIN_CUBES_ACROSS", "fit_mesh"]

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

    Warns:
        T2AWarning: the object spans fewer than `MIN_CUBES_ACROSS` cubes.
    """
    if height is not None:
        fitted = normalize(mesh, up=up, units=units, height=height)
    else:
        real = normalize(mesh, up=up, units=units)
        factor = cubes * pitch / float(real.extents.max())
        fitted = Mesh(**{**real.model_dump(), "vertices": real.vertices * factor})
    across = float(fitted.extents.max()) / pitch
    if across < MIN_CUBES_ACROSS:
        warnings.warn(
            f"the object spans only {across:.1f} cubes across at a {pitch * 100:g} cm cube; "
            f"its shape will be lost. Ask for more cubes (--cubes 10), a larger --height, "
            f"or a smaller --pitch.",
            T2AWarning,
            stacklevel=2,
        )
    return fitted
