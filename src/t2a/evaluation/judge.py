"""A geometric judge of function: do a design's panels let the object do its job?

The judge looks at what would be built, never at part names: the structural
cubes (`t2a.VoxelGrid`) and the faces the plan's panels cover. Each object
category needs some surfaces covered:

- ``top`` (tables, desks, stools): the upward faces open to the sky in the
  upper half of the object, most of them by area.
- ``boards`` (shelves, bookcases, cabinets): every board that can hold
  things, i.e. each connected patch of upward faces with cubes somewhere above
  it (boards split by dividers and small boards count, one level each), and
  the ``top``.
- ``walls`` (containers): the vertical faces around a cavity open inside the
  object (outer or inner side of the walls, whichever is covered more), most
  of them by area; ``bottom``: the upward faces at the lowest floor of the
  cavity (the higher steps of a sloped inside belong to its walls).
- ``seat`` and ``backrest`` (seating with a back): the largest patch of
  upward faces open to the sky at 25–70 % of the height, and the faces of the
  rising back that look at it.

Lamps are not judged: their function is light, which no surface shows.
All heights are measured in the build frame (metres, z up) from the lowest
cube's bottom; a face's height is the height of the cube face it lies on.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from t2a.errors import T2AError
from t2a.models import AssemblyPlan, VoxelGrid
from t2a.models.directions import DIRECTIONS, NORMALS

__all__ = ["CATEGORY_NEEDS", "UNJUDGED", "Need", "Verdict", "judge", "judge_design"]

#: What each category needs covered (see the module docstring for each surface).
CATEGORY_NEEDS: dict[str, tuple[str, ...]] = {
    **dict.fromkeys(("table", "desk", "coffee table", "stool", "bench", "ottoman"), ("top",)),
    **dict.fromkeys(("shelf", "bookcase", "cabinet", "cubby", "rack"), ("boards", "top")),
    **dict.fromkeys(("bin", "basket", "trash can", "hamper"), ("walls",)),
    **dict.fromkeys(
        ("bowl", "box", "tray", "crate", "cup", "mug", "caddy", "planter"), ("walls", "bottom")
    ),
    **dict.fromkeys(("chair", "sofa", "armchair"), ("seat", "backrest")),
}

#: Categories the judge does not decide, with the reason it gives.
UNJUDGED: dict[str, str] = {
    "lamp": "lamps are not judged: a lamp's function is its light, not a surface of cubes",
}

#: Share of a surface's faces that panels must cover.
REQUIRED = {"top": 0.6, "board": 0.5, "walls": 0.6, "bottom": 0.5, "seat": 0.6, "backrest": 0.5}
#: Boards smaller than this many faces are voxel nooks, not boards.
MIN_BOARD_FACES = 2
#: The seat lies at this fraction of the object's height (its faces' heights).
SEAT_BAND = (0.25, 0.7)
#: More than this share of panels on no needed surface: panels everywhere, not a choice.
MAX_IDLE_SHARE = 0.5

_UP, _DOWN = DIRECTIONS.index("+z"), DIRECTIONS.index("-z")
#: 4-connectivity within a layer.
_PLANE4 = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], dtype=bool)


@dataclass(frozen=True)
class Need:
    """One surface the category needs, and how much of it panels cover.

    Attributes:
        name: ``top``, ``board``, ``walls``, ``bottom``, ``seat`` or ``backrest``.
        height: the surface's height (m, build frame, from the lowest cube's
            bottom; the mean for surfaces spanning several heights).
        faces: voxel faces in the surface.
        covered: of them, faces under a panel.
        required: the share of ``faces`` that must be covered.
    """

    name: str
    height: float
    faces: int
    covered: int
    required: float

    @property
    def share(self) -> float:
        """Covered share of the surface (0..1)."""
        return self.covered / self.faces if self.faces else 0.0

    @property
    def ok(self) -> bool:
        """True when panels cover at least the required share."""
        return self.faces > 0 and self.share >= self.required

    def describe(self) -> str:
        """One line: the surface, where it is and how much of it is covered."""
        return (
            f"{self.name} at {self.height:.2f} m: {self.covered}/{self.faces} faces covered "
            f"({100 * self.share:.0f} %, needs {100 * self.required:.0f} %)"
        )


@dataclass(frozen=True)
class Verdict:
    """The judge's decision on one design.

    Attributes:
        category: the object category judged.
        functional: True or False; None when the category is not judged.
        reason: one sentence a person can read: what is missing, or what is covered.
        needs: every needed surface with its coverage.
        panels: panels in the plan.
        idle: of them, panels on no needed surface.
    """

    category: str
    functional: bool | None
    reason: str
    needs: tuple[Need, ...] = ()
    panels: int = 0
    idle: int = 0

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return asdict(self)


def judge_design(design: Any, category: str) -> Verdict:
    """Judge a finished `t2a.Design` (its grid and its plan's panels) as ``category``."""
    if design.grid is None or design.plan is None:
        raise T2AError("the design has no cubes or no plan yet; judge a finished design")
    return judge(design.grid, design.plan, category)


def judge(grid: VoxelGrid, plan: AssemblyPlan, category: str) -> Verdict:
    """Judge whether ``plan``'s panels on ``grid``'s cubes make a functional ``category``.

    Args:
        grid: the structural cubes (build frame, z up).
        plan: the plan; its panel components name the cube and face they cover.
        category: an object category, a key of `CATEGORY_NEEDS` or `UNJUDGED`.

    Raises:
        T2AError: an unknown category (the message lists the known ones).
    """
    key = category.strip().lower()
    if key in UNJUDGED:
        return Verdict(key, None, UNJUDGED[key])
    if key not in CATEGORY_NEEDS:
        known = ", ".join(sorted([*CATEGORY_NEEDS, *UNJUDGED]))
        raise T2AError(f"the judge knows no category {category!r}; use one of: {known}")
    faces = _Faces(grid, plan)
    needs: list[Need] = []
    needed: set[_Key] = set()
    missing: list[str] = []
    for surface in CATEGORY_NEEDS[key]:
        found, why = _FINDERS[surface](faces)
        for need, keys in found:
            needs.append(need)
            needed |= keys
        if why:
            missing.append(why)
    panels = len(faces.panels)
    idle = len(faces.panels - needed)
    failed = [n for n in needs if not n.ok]
    if missing:
        reason = "; ".join(missing)
    elif failed:
        reason = "not enough panels on the " + "; the ".join(n.describe() for n in failed)
    elif panels and idle / panels > MAX_IDLE_SHARE:
        reason = f"{idle} of {panels} panels are on no surface a {key} needs"
    else:
        counts = Counter(n.name for n in needs)
        names = [name if c == 1 else f"{c} {name}s" for name, c in counts.items()]
        reason = f"panels cover the {', '.join(names)}"
        if "boards" in CATEGORY_NEEDS[key] and "board" not in counts:
            reason += " (the cubes show no board under the top)"
        return Verdict(key, True, reason, tuple(needs), panels, idle)
    return Verdict(key, False, reason, tuple(needs), panels, idle)


# --- geometry -------------------------------------------------------------------------

#: One voxel face: cube index i, j, k and the index of its direction in `DIRECTIONS`.
_Key = tuple[int, int, int, int]
_Found = tuple[list[tuple[Need, set[_Key]]], str | None]


def _shifted(mask: np.ndarray, direction: int) -> np.ndarray:
    """``mask`` at each cell's neighbour along ``DIRECTIONS[direction]`` (False off the grid)."""
    n = NORMALS[direction].astype(int)
    padded = np.pad(mask, 1)
    return np.roll(padded, shift=tuple(-n), axis=(0, 1, 2))[(slice(1, -1),) * 3]


class _Faces:
    """The exterior faces of a grid and the faces under panels.

    ``ext[d]`` is True at cube ``(i, j, k)`` when its face pointing
    ``DIRECTIONS[d]`` is exterior (the neighbour cell is empty); ``capped`` is
    True where a cube lies somewhere above the cell in its column; ``base`` is
    the lowest occupied layer and ``layers`` the object's height in cubes.
    """

    def __init__(self, grid: VoxelGrid, plan: AssemblyPlan) -> None:
        occ = np.asarray(grid.occupancy, dtype=bool)
        self.occ = occ
        self.pitch = float(grid.pitch)
        self.ext = np.stack([occ & ~_shifted(occ, d) for d in range(6)])
        used = np.flatnonzero(occ.any(axis=(0, 1)))
        self.base = int(used[0]) if len(used) else 0
        self.layers = int(used[-1]) - self.base + 1 if len(used) else 0
        above = np.flip(np.cumsum(np.flip(occ, axis=2), axis=2), axis=2)
        self.capped = np.zeros_like(occ)
        self.capped[:, :, :-1] = above[:, :, 1:] > 0
        k = np.arange(occ.shape[2]) - self.base + 1
        #: height (m) of each cell's upward face
        self.up_height = np.broadcast_to(k * self.pitch, occ.shape)
        self.panels: set[_Key] = {
            (*c.voxel, DIRECTIONS.index(c.face))
            for c in plan.components
            if c.kind == "panel" and c.face is not None
        }

    def at(self, fraction: float) -> float:
        """The height (m) at ``fraction`` of the object's height."""
        return fraction * self.layers * self.pitch - 1e-9

    def need(self, name: str, masks: dict[int, np.ndarray]) -> tuple[Need, set[_Key]]:
        """The `Need` of the faces in ``masks`` (direction index -> cells) and their keys."""
        keys: set[_Key] = set()
        heights: list[float] = []
        for d, mask in masks.items():
            idx = np.argwhere(mask)
            keys |= {(int(i), int(j), int(k), d) for i, j, k in idx}
            lift = {_UP: 1.0, _DOWN: 0.0}.get(d, 0.5)
            heights.extend(((idx[:, 2] - self.base + lift) * self.pitch).tolist())
        need = Need(
            name=name,
            height=float(np.mean(heights)) if heights else 0.0,
            faces=len(keys),
            covered=len(keys & self.panels),
            required=REQUIRED[name],
        )
        return need, keys


def _top(f: _Faces) -> _Found:
    sky = f.ext[_UP] & ~f.capped & (f.up_height >= f.at(0.5))
    if not sky.any():
        return [], "no top: no upward surface open above in the upper half of the object"
    return [f.need("top", {_UP: sky})], None


def _boards(f: _Faces) -> _Found:
    from scipy import ndimage

    boards = f.ext[_UP] & f.capped
    found = []
    for k in range(boards.shape[2]):
        labels, count = ndimage.label(boards[:, :, k], structure=_PLANE4)
        for n in range(1, count + 1):
            patch = np.zeros_like(boards)
            patch[:, :, k] = labels == n
            if patch.sum() >= MIN_BOARD_FACES:
                found.append(f.need("board", {_UP: patch}))
    return found, None


def _cavity(f: _Faces) -> np.ndarray:
    """Empty cells walled in on all four sides within their layer (inside a container)."""
    from scipy import ndimage

    cavity = np.zeros_like(f.occ)
    for k in range(f.occ.shape[2]):
        empty = np.pad(~f.occ[:, :, k], 1, constant_values=True)
        labels, _ = ndimage.label(empty, structure=_PLANE4)
        cavity[:, :, k] = (empty & (labels != labels[0, 0]))[1:-1, 1:-1]
    return cavity


def _walls(f: _Faces) -> _Found:
    cavity = _cavity(f)
    if not cavity.any():
        return [], "no walls: the cubes enclose no hollow at any layer"
    levels = np.asarray(cavity.any(axis=(0, 1)))[None, None, :]
    inner = {d: f.ext[d] & _shifted(cavity, d) for d in range(4)}
    outer = {d: f.ext[d] & ~_shifted(cavity, d) & levels for d in range(4)}
    sides = [f.need("walls", outer), f.need("walls", inner)]
    best, _ = max(sides, key=lambda s: (s[0].share, s[0].faces))
    return [(best, sides[0][1] | sides[1][1])], None


def _bottom(f: _Faces) -> _Found:
    floor = f.ext[_UP] & _shifted(_cavity(f), _UP)
    if not floor.any():
        return [], "no bottom: no upward face lies under a hollow"
    lowest = int(np.argwhere(floor)[:, 2].min())
    floor[:, :, lowest + 1 :] = False  # higher steps of a sloped inside are its walls
    return [f.need("bottom", {_UP: floor})], None


def _seating(f: _Faces) -> tuple[np.ndarray, np.ndarray] | None:
    """The seat's faces and the cubes of the back rising above the seat band, or None."""
    from scipy import ndimage

    band = f.ext[_UP] & ~f.capped
    band &= (f.up_height >= f.at(SEAT_BAND[0])) & (f.up_height <= f.at(SEAT_BAND[1]) + 2e-9)
    labels, count = ndimage.label(band, structure=ndimage.generate_binary_structure(3, 1))
    if count == 0:
        return None
    sizes = ndimage.sum(band, labels, index=range(1, count + 1))
    seat = labels == 1 + int(np.argmax(sizes))
    back = f.occ & (f.up_height > f.at(SEAT_BAND[1]) + 2e-9)
    return seat, back


def _seat(f: _Faces) -> _Found:
    found = _seating(f)
    if found is None:
        low, high = (100 * x for x in SEAT_BAND)
        return [], f"no seat: no upward surface open above at {low:.0f}–{high:.0f} % of the height"
    return [f.need("seat", {_UP: found[0]})], None


def _backrest(f: _Faces) -> _Found:
    found = _seating(f)
    if found is None or not found[1].any():
        return [], "no backrest: nothing rises above the seat"
    seat, back = found
    seat_idx = np.argwhere(seat)
    offset = (np.argwhere(back).mean(axis=0) - seat_idx.mean(axis=0))[:2]
    axis = int(np.argmax(np.abs(offset)))
    facing = 2 * axis + (1 if offset[axis] > 0 else 0)  # the back's faces that look at the seat
    across = 1 - axis
    span = np.zeros_like(f.occ)
    window: list[slice] = [slice(None)] * 3
    window[across] = slice(int(seat_idx[:, across].min()), int(seat_idx[:, across].max()) + 1)
    span[tuple(window)] = True
    front = f.ext[facing] & back & span
    if not front.any():
        return [], "no backrest: the back shows no face towards the seat"
    return [f.need("backrest", {facing: front})], None


_FINDERS = {
    "top": _top,
    "boards": _boards,
    "walls": _walls,
    "bottom": _bottom,
    "seat": _seat,
    "backrest": _backrest,
}
