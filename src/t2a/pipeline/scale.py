"""Scaling a normalized mesh to the cube size a run asks for, or to the size that fits the cell.

`fit_mesh` scales to an asked size. `fit_cell` is the ``voxelize`` stage of a
`t2a.Design`: it scales the normalized mesh, voxelizes it, and checks the
cubes against the cell's `t2a.robot.envelope.CellEnvelope`; with no scale asked
for it takes the largest whole number of cubes across (at most
`DEFAULT_CUBES`) that fits, and records the choice as a `ScaleChoice`.
"""

from __future__ import annotations

import math
import warnings
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from pydantic import ConfigDict, Field

from t2a.discretize.normalize import normalize
from t2a.discretize.voxelize import MAX_GRID_CELLS, voxelize
from t2a.errors import DiscretizationError, FeasibilityError, T2AWarning
from t2a.models import Mesh, VoxelGrid
from t2a.models.base import T2AModel
from t2a.pipeline.options import DEFAULT_CUBES, DesignOptions

if TYPE_CHECKING:
    from t2a.robot.envelope import CellEnvelope

__all__ = [
    "DEFAULT_CUBES",
    "MIN_CUBES_ACROSS",
    "SPAN_LIMITS",
    "Fitted",
    "ScaleChoice",
    "fit_cell",
    "fit_mesh",
]

#: Under this many cubes across its largest extent, an object loses its shape.
MIN_CUBES_ACROSS = 5


def fit_mesh(
    mesh: Mesh,
    *,
    pitch: float,
    cubes: int = DEFAULT_CUBES,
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
    factor = _factor(real, pitch, cubes, height)
    across = _check_span(factor * float(real.extents.max()), pitch)
    if across < MIN_CUBES_ACROSS:
        _warn_few(across, pitch)
    return _scaled(real, factor)


def _factor(real: Mesh, pitch: float, cubes: int, height: float | None) -> float:
    """The uniform scale that makes the normalized ``real`` mesh ``cubes`` across, or
    ``height`` m tall; a flat mesh asked for a height raises `t2a.MeshError`."""
    widest, tall = float(real.extents.max()), float(real.extents[2])
    if height is not None:
        if tall <= 0:
            normalize(real, height=height)  # raises: flat along up
        return height / tall
    try:
        return float(cubes) * pitch / widest
    except OverflowError:
        return math.inf


def _scaled(real: Mesh, factor: float) -> Mesh:
    return real.model_copy(update={"vertices": _frozen(real.vertices * factor)})


def _warn_few(across: float, pitch: float) -> None:
    warnings.warn(
        f"the object spans only {across:.1f} cubes across at a {pitch * 100:g} cm cube; "
        f"its shape will be lost. Ask for more cubes (--cubes 10), a larger --height, "
        f"or a smaller --pitch.",
        T2AWarning,
        stacklevel=3,
    )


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


class ScaleChoice(T2AModel):
    """The build size of a run and why it is that size (``Design.scale``).

    Attributes:
        cubes: cubes across the object's largest extent (cells of the grid along it).
        pitch: the cube edge (m).
        size: the object's extents at build size, x, y, z (m, build frame).
        factor: build size over the object's real size (the normalized mesh's metres).
        chosen: True when t2a chose the size to fit the cell; False when it was asked
            for (``cubes`` or ``height``).
        reason: why, in words: what fits the cell or what did not.
    """

    model_config = ConfigDict(allow_inf_nan=False)

    cubes: int = Field(ge=1)
    pitch: float = Field(gt=0)
    size: tuple[float, float, float]
    factor: float = Field(gt=0)
    chosen: bool
    reason: str

    def line(self) -> str:
        """One line for people: ``8 cubes across at 10 cm (0.80 x 0.80 x 0.60 m): <reason>``."""
        x, y, z = self.size
        return (
            f"{self.cubes} cubes across at {self.pitch * 100:g} cm "
            f"({x:.2f} x {y:.2f} x {z:.2f} m): {self.reason}"
        )


class Fitted(NamedTuple):
    """What `fit_cell` returns: the mesh at build size, its cubes, and the choice."""

    mesh: Mesh
    grid: VoxelGrid
    scale: ScaleChoice


def fit_cell(real: Mesh, options: DesignOptions) -> Fitted:
    """Scale and voxelize the normalized mesh ``real`` at a size that fits the cell.

    "Fits" is `t2a.robot.envelope.CellEnvelope`'s: every cube corner seen from
    above within the plate (the turntable's top less a margin), and the top of
    the structure (``layers x pitch``) no higher than the arm can place a cube.
    The footprint is judged on the voxelized cubes, not the mesh's box: a round
    table fits at a size a square one of the same width does not.

    - No ``cubes`` and no ``height`` in ``options``: the largest whole number of
      cubes across the largest extent, from `DEFAULT_CUBES` down to 1, that fits
      (one uniform scale: proportions kept). Sizes whose mesh alone already
      reaches past a limit are skipped without voxelizing.
    - ``cubes`` or ``height`` given: that size. When it does not fit and
      ``options.check_robot`` is on, it is refused before any robot check;
      with the check off a `t2a.T2AWarning` says so and the size is kept (the
      design may be meant for another cell).

    Args:
        real: the mesh from `t2a.normalize` (build frame at real size, metres).
        options: the run's options (pitch, cubes, height, cell, library, budget, islands).

    Raises:
        FeasibilityError: the asked size does not fit (the message names the limit
            and the largest size that fits).
        DiscretizationError: from `t2a.voxelize`, or an absurd size.

    Warns:
        T2AWarning: the voxelizer's warnings for the size kept; an asked size that
            does not fit while the check is off; no size fitting at all (the cell's
            arm does not reach its plate: `DEFAULT_CUBES` across is kept, and the
            robot check reports the plan infeasible); fewer than `MIN_CUBES_ACROSS` cubes.
    """
    from t2a.robot.envelope import cell_envelope

    pitch = _length("pitch", options.cube_edge)
    trials = _Trials(real, options, cell_envelope(options.cell, options.library))
    asked = options.cubes is not None or options.height is not None
    factor, across, trial, reason = _asked(trials) if asked else _chosen(trials)
    for w in trial.caught:
        warnings.warn(w.message, w.category, stacklevel=2)
    if across < MIN_CUBES_ACROSS:
        _warn_few(across, pitch)
    x, y, z = (float(v) for v in trial.mesh.extents)
    choice = ScaleChoice(
        cubes=across, pitch=pitch, size=(x, y, z), factor=factor, chosen=not asked, reason=reason
    )
    return Fitted(trial.mesh, trial.grid, choice)


def _chosen(trials: _Trials) -> tuple[float, int, _Trial, str]:
    """The largest size up to `DEFAULT_CUBES` across that fits: factor, cubes, trial, reason."""
    n = DEFAULT_CUBES
    factor = _factor(trials.real, trials.pitch, n, None)
    _across(trials.real, factor, trials.pitch)  # refuses an absurd size
    trial = first = trials.at(factor)
    while trial.problem is not None and n > 1:
        n -= 1
        factor = _factor(trials.real, trials.pitch, n, None)
        trial = trials.quick(factor) or trial
    if first.problem is None:
        return factor, n, trial, f"{n} cubes across (the default) fits the cell"
    if trial.problem is None:
        why = f"{DEFAULT_CUBES} cubes across would not fit: {first.problem}"
        return factor, n, trial, f"{why}; {n} cubes across fits"
    warnings.warn(
        f"not even one cube across fits the cell: {first.problem}; the object is kept "
        f"{DEFAULT_CUBES} cubes across and the robot check will say what fails. Use a cell "
        f"whose arm reaches the plate (--cell) or a smaller --pitch",
        T2AWarning,
        stacklevel=4,
    )
    factor = _factor(trials.real, trials.pitch, DEFAULT_CUBES, None)
    why = f"nothing fits the cell ({first.problem}); kept {DEFAULT_CUBES} cubes across"
    return factor, DEFAULT_CUBES, first, why


def _asked(trials: _Trials) -> tuple[float, int, _Trial, str]:
    """The size ``options`` asks for (cubes or height): factor, cubes, trial, reason.

    Refused (or, with the robot check off, warned about) when it does not fit.
    """
    opts = trials.options
    cubes = opts.cubes if opts.cubes is not None else DEFAULT_CUBES
    factor = _factor(trials.real, trials.pitch, cubes, opts.height)
    across = _across(trials.real, factor, trials.pitch)
    trial = trials.at(factor)
    what = f"a height of {opts.height:g} m" if opts.height is not None else f"{cubes} cubes across"
    if trial.problem is None:
        return factor, across, trial, f"{what} (asked for) fits the cell"
    fits = trials.largest(across if opts.height is not None else across - 1)
    _refuse_or_warn(f"{what} does not fit the cell: {trial.problem}; {fits}", opts)
    return factor, across, trial, f"{what} (asked for) does not fit the cell: {trial.problem}"


def _across(real: Mesh, factor: float, pitch: float) -> int:
    """Cubes along the largest extent at ``factor`` (the grid's cells along it)."""
    span = _check_span(factor * float(real.extents.max()), pitch)
    return max(1, math.ceil(span - 1e-6))


def _refuse_or_warn(message: str, options: DesignOptions) -> None:
    if options.check_robot:
        raise FeasibilityError(message)
    warnings.warn(
        f"{message} (the robot check is off, so the design goes on at this size)",
        T2AWarning,
        stacklevel=3,
    )


class _Trial(NamedTuple):
    """One voxelization: the scaled mesh, its cubes, the warnings it gave, what does not fit."""

    mesh: Mesh
    grid: VoxelGrid
    caught: list[warnings.WarningMessage]
    problem: str | None


class _Trials:
    """Voxelizations of one mesh at several scales, judged against a cell's envelope."""

    def __init__(self, real: Mesh, options: DesignOptions, envelope: CellEnvelope) -> None:
        self.real = real
        self.options = options
        self.envelope = envelope
        self.pitch = options.cube_edge
        faces = real.faces.reshape(-1)
        used = real.vertices[np.unique(faces)] if len(faces) else real.vertices
        self.xy = used[:, :2]
        self.tall = float(real.extents[2])

    def problem(self, grid: VoxelGrid) -> str | None:
        """What of ``grid`` does not fit the cell (its first limit), or None."""
        env = self.envelope
        top = grid.shape[2] * grid.pitch
        high = env.height_problem(top)
        if high is not None:
            return high
        cols = np.unique(grid.indices[:, :2], axis=0)
        centres = grid.origin[:2] + grid.pitch * cols
        half = grid.pitch / 2
        signs = np.array([[-1, -1], [-1, 1], [1, -1], [1, 1]], dtype=float)
        corners = (centres[:, None, :] + half * signs[None, :, :]).reshape(-1, 2)
        off = env.footprint_problem(corners)
        return None if off is None else f"{env.plate}, and it would put cube corners {off}"

    def hopeless(self, factor: float) -> bool:
        """True when the mesh at ``factor`` already reaches past a limit (no voxelizing).

        Every mesh point lies in an occupied cell, so the cubes reach at least as far
        out; the top layer's top is at least the mesh's top.
        """
        env = self.envelope
        if env.height_problem(self.tall * factor * (1 - 1e-9)) is not None:
            return True
        return env.footprint_problem(self.xy * factor * (1 - 1e-9)) is not None

    def quick(self, factor: float) -> _Trial | None:
        """The trial at ``factor``, or None without voxelizing when it is `hopeless`."""
        return None if self.hopeless(factor) else self.at(factor)

    def at(self, factor: float) -> _Trial:
        """The mesh scaled by ``factor``, voxelized and judged."""
        mesh = _scaled(self.real, factor)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            grid = voxelize(
                mesh, self.pitch, max_cubes=self.options.max_cubes, islands=self.options.islands
            )
        return _Trial(mesh, grid, caught, self.problem(grid))

    def largest(self, start: int) -> str:
        """Advice naming the largest size, from ``start`` cubes across down, that fits."""
        for n in range(max(start, 0), 0, -1):
            factor = _factor(self.real, self.pitch, n, None)
            if not self._fits(factor):
                continue
            width = n * self.pitch
            text = f"use at most {n} cubes across (--cubes {n}, {width:.2f} m)"
            height = self._height_that_fits(factor)
            if height is not None:
                text += f" or --height {height:g}"
            return text + ", or leave the scale out and t2a chooses one that fits"
        return "not even one cube across fits: use a larger cell (--cell) or a smaller --pitch"

    def _fits(self, factor: float) -> bool:
        """Whether the mesh at ``factor`` fits the cell."""
        found = self.quick(factor)
        return found is not None and found.problem is None

    def _height_that_fits(self, factor: float) -> float | None:
        """A round height (m) at most ``tall x factor`` at which the mesh fits, or None."""
        if self.tall <= 0:
            return None
        exact = self.tall * factor
        for digits in (2, 3, 4):
            height = math.floor(exact * 10**digits + 1e-6) / 10**digits
            if height > 0 and self._fits(height / self.tall):
                return height
        return None
