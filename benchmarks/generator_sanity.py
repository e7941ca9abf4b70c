"""Geometric sanity of a generated object: is it what was asked, at a real size, one standing body?

Used by ``python benchmarks/bench_generators.py --coverage``. A mesh is in the
build frame: metres, z up, x width, y depth (the front faces -y), standing on
z = 0. `sanity` runs the checks below and returns one line per failed check,
each starting with the check's name:

- ``family``: the family the request was read as is the one expected.
- ``size``: width (x extent), depth (y extent) and height (z extent) lie in the
  family's `t2a.generators.parametric.sizing.LIMITS`, widened by `WIDEN`
  (a round object's depth may use the width's range); the sizes the request
  states are built (`STATED_TOLERANCE`); and the family's everyday rules
  (`EVERYDAY`: "a mug is under 0.3 m tall") hold for the extents the request
  does not state.
- ``one body``: the mesh voxelized (`t2a.voxelize`, cells of `PITCH` or
  coarser for large objects, see `pitch_for`) is one 26-connected set of
  filled cells: no part floats apart.
- ``ground``: its lowest point is on z = 0 (within `GROUND_TOLERANCE`).
- ``tipping``: the centre of mass of the filled cells lies, seen from above,
  over the convex hull of the points it rests on (within half a cell).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.spatial import ConvexHull, QhullError

import t2a
from t2a.generators.parametric.sizing import LIMITS
from t2a.models import Mesh

__all__ = [
    "EVERYDAY",
    "GROUND_TOLERANCE",
    "PITCH",
    "STATED_TOLERANCE",
    "WIDEN",
    "Rule",
    "check_family",
    "check_ground",
    "check_one_body",
    "check_size",
    "check_tipping",
    "family_names",
    "filled_cells",
    "pitch_for",
    "sanity",
]

#: Fraction by which each `LIMITS` range is widened on both ends (parts such as a
#: mug's handle or a roof's overhang may stand a little outside the drawn size).
WIDEN = 0.05

#: Cell edge of the voxel checks, metres.
PITCH = 0.02

#: Most cells along the longest extent; larger objects get coarser cells.
MAX_CELLS_ACROSS = 120

#: The lowest point may lie this far (metres) off z = 0.
GROUND_TOLERANCE = 1e-3

#: A stated size is built within this fraction (plus 5 mm).
STATED_TOLERANCE = 0.02

Extents = tuple[float, float, float]


@dataclass(frozen=True)
class Rule:
    """An everyday expectation of a family's overall size.

    Attributes:
        text: what it says, as a reader would ("a mug is under 0.3 m tall").
        holds: (width, depth, height) in metres -> whether the object obeys it.
        uses: the dimensions it reads ("width", "depth", "height"); the rule is
            skipped when the request states any of them.
    """

    text: str
    holds: Callable[[float, float, float], bool]
    uses: frozenset[str]


_PLAN = frozenset({"width", "depth"})
_ALL = frozenset({"width", "depth", "height"})

#: Family -> rules that hold for every everyday object of it, tighter than `LIMITS`.
EVERYDAY: dict[str, tuple[Rule, ...]] = {
    "mug": (
        Rule("a mug is under 0.3 m tall", lambda w, d, h: h < 0.3, frozenset({"height"})),
        Rule("a mug is under 0.3 m across", lambda w, d, h: max(w, d) < 0.3, _PLAN),
    ),
    "bed": (Rule("a bed is longer than it is tall", lambda w, d, h: max(w, d) > h, _ALL),),
    "bench": (Rule("a bench is wider than it is deep", lambda w, d, h: w > d, _PLAN),),
    "coffee table": (
        Rule(
            "a coffee table is at most 0.6 m tall", lambda w, d, h: h <= 0.6, frozenset({"height"})
        ),
    ),
    "ladder": (Rule("a ladder is taller than it is wide", lambda w, d, h: h > w, _ALL),),
    "tower": (Rule("a tower is taller than it is wide", lambda w, d, h: h > max(w, d), _ALL),),
    "letter": (
        Rule(
            "a block letter is thinner than it is wide and tall",
            lambda w, d, h: d < min(w, h),
            _ALL,
        ),
    ),
    "bowl": (Rule("a bowl is wider than it is tall", lambda w, d, h: max(w, d) > h, _ALL),),
    "pyramid": (
        Rule("a pyramid is at least as wide as it is tall", lambda w, d, h: max(w, d) >= h, _ALL),
    ),
    "tray": (
        Rule(
            "a tray is flat: under half as tall as it is wide",
            lambda w, d, h: h < 0.5 * max(w, d),
            _ALL,
        ),
    ),
    "fence": (
        Rule(
            "a fence is at least twice as long as it is deep",
            lambda w, d, h: max(w, d) >= 2 * min(w, d),
            _PLAN,
        ),
    ),
    "bridge": (Rule("a bridge is longer than it is tall", lambda w, d, h: max(w, d) > h, _ALL),),
    "snowman": (Rule("a snowman is taller than it is wide", lambda w, d, h: h > max(w, d), _ALL),),
    "rocket": (Rule("a rocket is taller than it is wide", lambda w, d, h: h > max(w, d), _ALL),),
    "vehicle": (Rule("a vehicle is longer than it is tall", lambda w, d, h: max(w, d) > h, _ALL),),
}


def family_names(expected: str | tuple[str, ...]) -> tuple[str, ...]:
    """The families an expectation accepts: one name, or any of several."""
    return (expected,) if isinstance(expected, str) else tuple(expected)


def check_family(read: str, expected: str | tuple[str, ...]) -> str | None:
    """Whether the family read is the one expected (``expected`` may list several)."""
    wanted = family_names(expected)
    if read in wanted:
        return None
    return f"family: read as {read!r}, expected {' or '.join(map(repr, wanted))}"


def _extents(mesh: Mesh) -> Extents:
    w, d, h = (float(v) for v in mesh.extents)
    return w, d, h


def check_size(mesh: Mesh, family: str, stated: Mapping[str, float]) -> list[str]:
    """The ``size`` failures of ``mesh`` built as ``family``.

    Args:
        mesh: the object, metres.
        family: the family it was built as.
        stated: the sizes the request states (`t2a.generators.ObjectRequest.sizes`:
            height, width, depth, length, diameter or a bare size, metres).

    Returns:
        One line per failure (empty when the size is plausible).
    """
    w, d, h = _extents(mesh)
    out: list[str] = []
    limits = LIMITS.get(family)
    if limits is not None:
        (w_lo, w_hi), (d_lo, d_hi), (h_lo, h_hi) = (
            (lo * (1 - WIDEN), hi * (1 + WIDEN)) for lo, hi in limits
        )
        round_ok = abs(w - d) <= 0.01 * max(w, d) and w_lo <= d <= w_hi
        for name, value, lo, hi, ok in (
            ("wide", w, w_lo, w_hi, w_lo <= w <= w_hi),
            ("deep", d, d_lo, d_hi, d_lo <= d <= d_hi or round_ok),
            ("tall", h, h_lo, h_hi, h_lo <= h <= h_hi),
        ):
            if not ok:
                out.append(
                    f"size: {value:.3g} m {name}, outside {lo:.3g} to {hi:.3g} m "
                    f"(the generator's LIMITS for a {family}, widened {WIDEN:.0%})"
                )
    out += _stated_failures((w, d, h), stated)
    given = _given_dimensions(stated)
    for rule in EVERYDAY.get(family, ()):
        if not rule.uses & given and not rule.holds(w, d, h):
            out.append(f"size: {rule.text}; this one is {w:.3g} × {d:.3g} × {h:.3g} m")
    return out


def _given_dimensions(stated: Mapping[str, float]) -> frozenset[str]:
    """The extents a request's stated sizes fix (a bare size may fix any of them)."""
    given: set[str] = set()
    for name in stated:
        if name in ("width", "depth", "height"):
            given.add(name)
        elif name in ("length", "diameter"):
            given |= _PLAN
        else:
            given |= _ALL
    return frozenset(given)


def _stated_failures(extents: Extents, stated: Mapping[str, float]) -> list[str]:
    """Stated sizes not built: height is z, width a plan extent (the shorter one next to a
    stated length: "1.8 m long and 90 cm wide"; across a bridge or a car it is y), depth
    y (or z for a bowl or bin), length and diameter the longer plan extent, a bare size
    any extent."""
    w, d, h = extents
    candidates = {
        "height": (h,),
        "width": (min(w, d),) if "length" in stated else (w, d),
        "depth": (d, h),
        "length": (max(w, d),),
        "diameter": (max(w, d),),
        "size": (w, d, h),
    }
    out = []
    for name, value in stated.items():
        built = candidates.get(name, (w, d, h))
        tolerance = STATED_TOLERANCE * value + 0.005
        if not any(abs(b - value) <= tolerance for b in built):
            out.append(
                f"size: asked {name} {value:.3g} m, built {' / '.join(f'{b:.3g}' for b in built)} m"
            )
    return out


def pitch_for(mesh: Mesh) -> float:
    """The cell edge of the voxel checks: `PITCH`, coarser when the object is over
    `MAX_CELLS_ACROSS` cells across (metres)."""
    return max(PITCH, float(mesh.extents.max()) / MAX_CELLS_ACROSS)


def filled_cells(mesh: Mesh, pitch: float) -> t2a.VoxelGrid:
    """Every cell the surface passes through, closed interiors filled, islands kept
    (no bridging: a loose part stays loose)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)  # the islands are what we look for
        return t2a.voxelize(mesh, pitch, max_cubes=None, islands="keep", bridge=False)


def check_one_body(grid: t2a.VoxelGrid) -> str | None:
    """Whether the filled cells are one 26-connected body; else which parts are apart
    from the largest piece standing on the ground (by their commonest part name)."""
    labels, count = ndimage.label(grid.occupancy, structure=np.ones((3, 3, 3), dtype=bool))
    if count <= 1:
        return None
    sizes = np.bincount(labels.ravel(), minlength=count + 1)
    grounded = np.unique(labels[:, :, 0])
    sizes[np.setdiff1d(np.arange(count + 1), grounded[grounded > 0])] = 0
    main = int(np.argmax(sizes))  # the largest piece on the ground (layer 0 has one)
    loose = []
    for index in range(1, count + 1):
        if index == main:
            continue
        cells = labels == index
        loose.append(_part_of(grid, cells) or f"{int(cells.sum())} cells")
    return (
        f"one body: {count} separate pieces at a {grid.pitch:.3g} m grid; apart from the "
        f"largest one on the ground: {', '.join(sorted(set(loose)))}"
    )


def _part_of(grid: t2a.VoxelGrid, cells: np.ndarray) -> str | None:
    """The commonest part name among ``cells``, or None when the grid has none."""
    if grid.voxel_part is None or not grid.part_names:
        return None
    parts = grid.voxel_part[cells]
    parts = parts[parts >= 0]
    if not len(parts):
        return None
    return grid.part_names[int(np.bincount(parts).argmax())]


def check_ground(mesh: Mesh) -> str | None:
    """Whether the lowest point is on z = 0."""
    z = float(mesh.bounds[0, 2])
    if abs(z) <= GROUND_TOLERANCE:
        return None
    where = "floats" if z > 0 else "sinks"
    return f"ground: its lowest point is at z = {z:.3g} m ({where}; it should stand on z = 0)"


def check_tipping(mesh: Mesh, grid: t2a.VoxelGrid) -> str | None:
    """Whether the centre of mass of the filled cells is over what the mesh rests on.

    The contact is every vertex within `GROUND_TOLERANCE` of the lowest point;
    the centre of mass is the mean of the filled cells' centres (uniform density).
    """
    vertices = mesh.vertices
    feet = vertices[vertices[:, 2] <= vertices[:, 2].min() + GROUND_TOLERANCE, :2]
    centres = np.argwhere(grid.occupancy)[:, :2] + 0.5
    com = grid.origin[:2] + grid.pitch * centres.mean(axis=0)
    off = _distance_outside(com, feet)
    if off <= grid.pitch / 2:
        return None
    return (
        f"tipping: the centre of mass, at x = {com[0]:.3g}, y = {com[1]:.3g} m, lies "
        f"{off:.3g} m outside what it stands on"
    )


def _distance_outside(point: np.ndarray, feet: np.ndarray) -> float:
    """Distance (metres) from ``point`` to the convex hull of ``feet`` (0 inside)."""
    try:
        hull = ConvexHull(feet)
    except QhullError:  # one point or a line of them: the distance to that segment
        return _distance_to_segments(point, feet, _ends(feet))
    outside = hull.equations[:, :2] @ point + hull.equations[:, 2]
    if (outside <= 0).all():
        return 0.0
    return _distance_to_segments(point, feet, hull.simplices)


def _ends(points: np.ndarray) -> np.ndarray:
    """The two points farthest apart along the points' main direction, as one segment."""
    centred = points - points.mean(axis=0)
    if not np.abs(centred).any():
        return np.array([[0, 0]])
    direction = np.linalg.svd(centred, full_matrices=False)[2][0]
    along = centred @ direction
    return np.array([[int(along.argmin()), int(along.argmax())]])


def _distance_to_segments(point: np.ndarray, points: np.ndarray, segments: np.ndarray) -> float:
    a, b = points[segments[:, 0]], points[segments[:, 1]]
    ab = b - a
    length2 = np.maximum((ab**2).sum(axis=1), 1e-18)
    t = np.clip(((point - a) * ab).sum(axis=1) / length2, 0.0, 1.0)
    nearest = a + t[:, None] * ab
    return float(np.sqrt(((nearest - point) ** 2).sum(axis=1)).min())


def sanity(
    mesh: Mesh, *, read: str, expected: str | tuple[str, ...], stated: Mapping[str, float]
) -> list[str]:
    """Every failed check of a built object (empty when it is sane).

    Args:
        mesh: the object as built (metres, z up, standing on z = 0).
        read: the family the request was read as (`ObjectRequest.category`).
        expected: the family (or families) the request should give.
        stated: the sizes the request states (`ObjectRequest.sizes`, metres).

    Returns:
        One line per failure, each starting with the check's name.
    """
    out = [f for f in (check_family(read, expected),) if f]
    out += check_size(mesh, read, stated)
    grid = filled_cells(mesh, pitch_for(mesh))
    out += [f for f in (check_one_body(grid), check_ground(mesh), check_tipping(mesh, grid)) if f]
    return out
