"""Use loads by function: what rests on an object in use, found from its parts.

`use_loads` turns the parts of an `t2a.Assignment` into `t2a.LoadCase` s that
`t2a.check_stability` checks on top of gravity:

- ``seat``: a sitter, `UseLoads.seat` N down spread over the seat's panels and
  `UseLoads.backrest` N horizontal at the top of the backrest (when the object
  has one), pushing it backwards, away from the seat.
- ``top``: a table top, two cases: `UseLoads.table` N at the centre of the
  top, and the same force spread over the top's panels.
- ``shelf``: `UseLoads.board` N on every board level, spread over its panels,
  all boards loaded at once (one case).
- ``wall`` / ``bottom`` (a vessel): its contents, the inner volume (the
  empty cells walled in on every side, filled up to the lowest open top) of
  density `UseLoads.density`, pressing on the floor and the walls around it
  (`t2a.pipeline.contents`).

Which labels are a part's is found the way the heuristic assigner finds the
part (the geometric finders of `t2a.reason.heuristic.locate`, never the mesh's
part names): a part name is read as a part word of the object the prompt
names (`t2a.reason.heuristic.objects`), so a model's ``"tabletop"`` is the
``top``. A part with no known use, or one not found, gets no load and a note.
Spread loads go on the part's labels that carry panels (a board without one
gets none, and a note). Forces are newtons, points metres, both in the build
frame (z up), where the plan stands (after a ``place`` repair, moved with it).

`t2a.Design` checks the loads ``DesignOptions.loads`` names (`design_loads`,
`check_design`): ``"use"`` (these, the default), ``"none"`` or given load
cases; `read_loads` reads them from a JSON file (``t2a run --loads FILE``).
"""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field, ValidationError

from t2a.errors import PlanError
from t2a.models import AssemblyPlan, Assignment, LabeledFaces, VoxelGrid
from t2a.models.base import T2AModel
from t2a.models.loads import Load, LoadCase

if TYPE_CHECKING:
    from t2a.models.stability import StabilityReport
    from t2a.pipeline.design import Design
    from t2a.reason.heuristic.descriptors import Descriptors
    from t2a.reason.heuristic.objects import ObjectFunction, PartFunction

__all__ = ["UseLoads", "as_load_cases", "check_design", "design_loads", "read_loads", "use_loads"]

#: The use of each part of the object table that carries a load (part name -> use).
USES = {
    "seat": "sitter",
    "top": "table",
    "shelf": "boards",
    "wall": "contents",
    "bottom": "contents",
    "inner wall": "contents",
}
#: Parts that take part in another part's use (the sitter leans on the backrest).
_HELPERS = {"backrest": "seat", "rim": "wall"}


class UseLoads(T2AModel):
    """The loads of an object in use, by function (forces in N, density in kg/m³)."""

    seat: float = Field(default=1000.0, ge=0, description="sitter's weight on the seat, N down")
    backrest: float = Field(
        default=250.0, ge=0, description="sitter's push at the backrest's top, N, backwards"
    )
    table: float = Field(
        default=500.0, ge=0, description="on a table top: at its centre, then spread, N down"
    )
    board: float = Field(default=200.0, ge=0, description="on each shelf board, spread, N down")
    density: float = Field(
        default=1000.0,
        ge=0,
        description="a vessel's contents, kg/m³ (water, 1,000: denser than most things kept "
        "in a bin or a bowl)",
    )
    wall_pressure: bool = Field(
        default=True, description="a vessel's contents press on its walls too, not only its floor"
    )


def use_loads(
    plan: AssemblyPlan,
    assignment: Assignment,
    faces: LabeledFaces,
    grid: VoxelGrid,
    *,
    settings: UseLoads | None = None,
    placement: tuple[float, float, float] = (0.0, 0.0, 0.0),
) -> tuple[tuple[LoadCase, ...], tuple[str, ...]]:
    """The load cases of the object in use, and notes on how they were chosen.

    Args:
        plan: the plan the loads act on (its panels carry the spread loads).
        assignment: the parts (``assignment.parts``) whose uses give the loads.
        faces: the labeled faces the plan was made from (build frame before placement).
        grid: the structural cubes the plan was made from.
        settings: the forces and the density; the defaults of `UseLoads` when None.
        placement: ``(x m, y m, yaw rad)`` the plan was moved by on the plate
            (`t2a.Design.placement`); points and forces move with it.

    Returns:
        ``(cases, notes)``: the `t2a.LoadCase` s (none when no part has a known
        use) and one sentence per part without a load, or per load left out.
    """
    from t2a.reason.heuristic.recognize import object_for

    settings = settings or UseLoads()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the assigner already warned of an unknown object
        obj, _ = object_for(assignment.prompt)
    finder = _Finder(obj, faces, grid, plan)
    cases: list[LoadCase] = []
    notes: list[str] = []
    uses: dict[str, str] = {}  # use -> the part name that asked for it first
    named = {name: _part(obj, name) for name in assignment.parts}
    known = {part.name for part in named.values() if part is not None}
    for name, part in named.items():
        use = USES.get(part.name) if part is not None else None
        if use is not None:
            uses.setdefault(use, name)
        elif part is None or _HELPERS.get(part.name) not in known:
            notes.append(f"part {name!r} of this {obj.name} has no known use load: no load on it")
    build = {"sitter": _sitter, "table": _table, "boards": _boards, "contents": _contents}
    for use, name in uses.items():
        made, said = build[use](finder, name, settings)
        cases += made
        notes += said
    if not assignment.parts:
        notes.append("the assignment names no part, so no use load is known: gravity only")
    moved = tuple(_place(case, placement) for case in cases)
    return moved, tuple(notes)


def design_loads(design: Design) -> tuple[tuple[LoadCase, ...], tuple[str, ...]]:
    """The load cases a `t2a.Design` checks by its ``options.loads``, and the notes on them."""
    loads = design.options.loads
    if loads == "none":
        return (), ("loads 'none': the structure is checked under its own weight only",)
    if loads != "use":
        return tuple(loads), ()
    assert design.plan is not None and design.faces is not None and design.grid is not None
    return use_loads(
        design.plan,
        design.assignment,
        design.faces,
        design.grid,
        settings=design.options.use_loads,
        placement=design.placement,
    )


def check_design(design: Design, progress: Callable[[str], None] | None = None) -> StabilityReport:
    """`t2a.check_stability` of the design's plan under gravity and `design_loads`, with
    the notes on the loads in ``load_notes``.

    ``progress`` gets ``"k/n"`` as build states are checked, and first, when
    the check will be long, ``"long: <why>"``.
    """
    from t2a.assembly.stability import check_stability
    from t2a.assembly.stability_states import long_check

    cases, notes = design_loads(design)
    assert design.plan is not None
    if progress is not None:
        why = long_check(design.plan)
        if why:
            progress(f"long: {why}")
    report = check_stability(
        design.plan,
        loads=cases,
        progress=None if progress is None else lambda k, n: progress(f"{k}/{n}"),
    )
    return report.model_copy(update={"load_notes": notes})


def read_loads(path: str | Path) -> tuple[LoadCase, ...]:
    """The load cases of a JSON file: a list of loads (one case), or ``{"cases": [...]}``.

    Each load is `t2a.Load` as JSON (``{"force": [0, 0, -500], "at": [0, 0, 0.5]}``
    or ``{"force": [...], "labels": [2]}``, N and m in the build frame); each
    case ``{"name": "...", "loads": [...]}``.

    Raises:
        PlanError: the file cannot be read, is not JSON, or holds no valid loads;
            the message names the file and what is wrong.
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise PlanError(f"cannot read the loads file {path}: {exc.strerror or exc}") from None
    except (UnicodeDecodeError, ValueError) as exc:
        raise PlanError(f"the loads file {path} is not JSON: {exc}") from None
    try:
        return as_load_cases(data)
    except (PlanError, ValueError) as exc:
        raise PlanError(f"the loads file {path} holds no valid loads: {_short(exc)}") from None


def as_load_cases(data: Any) -> tuple[LoadCase, ...]:
    """Loads given as values or JSON data: a list of loads and cases, or ``{"cases": [...]}``.

    Loose loads form one case named ``"loads"`` (as in `t2a.check_stability`).

    Raises:
        ValueError: not a list of loads or cases, or an invalid one (says which).
    """
    from t2a.assembly.loads import as_cases

    if isinstance(data, dict) and set(data) == {"cases"}:
        data = data["cases"]
    if not isinstance(data, (list, tuple)):
        raise ValueError(
            'give a list of loads, e.g. [{"force": [0, 0, -500], "at": [0, 0, 0.5]}], or '
            '{"cases": [{"name": "sitter", "loads": [...]}]}, not ' + type(data).__name__
        )
    items: list[Load | LoadCase] = []
    for i, item in enumerate(data):
        if isinstance(item, (Load, LoadCase)):
            items.append(item)
            continue
        kind = LoadCase if isinstance(item, dict) and "loads" in item else Load
        try:
            items.append(kind.model_validate(item))
        except ValidationError as exc:
            raise ValueError(f"item {i} is not a {kind.__name__}: {_short(exc)}") from None
    try:
        return as_cases(items)
    except PlanError as exc:
        raise ValueError(str(exc)) from None


def _short(exc: Exception) -> str:
    if isinstance(exc, ValidationError):
        return "; ".join(
            ": ".join(
                [".".join(map(str, e["loc"]))] * bool(e["loc"])
                + [e["msg"].removeprefix("Value error, ")]
            )
            for e in exc.errors()
        )
    return str(exc)


# --- parts -------------------------------------------------------------------------------
def _part(obj: ObjectFunction, name: str) -> PartFunction | None:
    """The table's part a part name stands for: on this object, else on the first that has it."""
    from t2a._text import tokens
    from t2a.reason.heuristic.objects import OBJECTS, PART_WORDS

    phrase = " ".join(tokens(name))
    words = [phrase, *(w for w, said in PART_WORDS.items() if phrase in said)]
    for candidate in (obj, *OBJECTS):
        for word in words:
            part = candidate.part(word)
            if part is not None:
                return part
    return None


class _Finder:
    """One object's parts on its labeled faces, and the plan's panel labels."""

    def __init__(
        self, obj: ObjectFunction, faces: LabeledFaces, grid: VoxelGrid, plan: AssemblyPlan
    ) -> None:
        from t2a.reason.heuristic.descriptors import describe
        from t2a.reason.heuristic.locate import Locator

        self.obj, self.faces, self.grid = obj, faces, grid
        self.loc = Locator(describe(faces, grid))
        self.d: Descriptors = self.loc.d
        self.panelled = {c.label for c in plan.components if c.t == 1 and c.label is not None}
        self.panel_size = plan.library.panel_size

    def regions(self, name: str) -> tuple[int, ...]:
        """Labeled regions (indices into ``faces.regions``) of the part called ``name``."""
        part = _part(self.obj, name)
        return self.loc.find(part.finder).regions if part is not None else ()

    def panelled_labels(self, regions: Iterable[int]) -> tuple[int, ...]:
        """The labels of ``regions`` that carry panels in the plan."""
        return tuple(sorted({int(self.d.label[i]) for i in regions} & self.panelled))

    def face_centres(self, regions: Iterable[int]) -> np.ndarray:
        """(n, 3) centres of the voxel faces of ``regions``, m (grid frame)."""
        from t2a.models.directions import DIRECTIONS, NORMALS

        out = [np.zeros((0, 3))]
        for i in regions:
            r = self.faces.regions[i]
            normal = NORMALS[DIRECTIONS.index(r.direction)]
            out.append(self.faces.origin + self.faces.pitch * (r.faces + 0.5 * normal))
        return np.concatenate(out)


# --- the uses ----------------------------------------------------------------------------
Made = tuple[list[LoadCase], list[str]]


def _sitter(f: _Finder, name: str, s: UseLoads) -> Made:
    seat = f.panelled_labels(f.regions(name))
    if not seat:
        return [], [f"the {name} carries no panel: no sitter load"]
    loads = [Load(force=(0.0, 0.0, -s.seat), labels=seat, name="sitter on the seat")]
    back = f.regions("backrest") if s.backrest > 0 else ()
    if not back:
        note = f"no backrest found on this {f.obj.name}: the sitter sits and leans on nothing"
        return [LoadCase(name="sitter", loads=tuple(loads))], [note]
    from t2a.models.directions import NORMALS

    d = f.d
    main = max(back, key=lambda i: d.area[i])
    facing = [i for i in back if d.direction[i] == d.direction[main]]
    points = f.face_centres(facing)
    top = points[points[:, 2] >= points[:, 2].max() - 1e-9]
    at = top[np.argmin(np.linalg.norm(top[:, :2] - top[:, :2].mean(axis=0), axis=1))]
    # the backrest's faces face the seat: the sitter pushes them the other way
    push = -s.backrest * NORMALS[int(d.direction[main])]
    loads.append(
        Load(
            force=_triple(push),
            at=_triple(at),
            name="sitter leaning on the backrest's top",
        )
    )
    return [LoadCase(name="sitter", loads=tuple(loads))], []


def _table(f: _Finder, name: str, s: UseLoads) -> Made:
    regions = f.regions(name)
    labels = f.panelled_labels(regions)
    if not labels:
        return [], [f"the {name} carries no panel: no table load"]
    panelled = [i for i in regions if int(f.d.label[i]) in labels]
    points = f.face_centres(panelled)
    centre = np.average(f.d.centroid[panelled, :2], axis=0, weights=f.d.area[panelled])
    nearest = points[np.argmin(np.linalg.norm(points[:, :2] - centre, axis=1))]
    # the centre itself when a panel covers it, else the middle of the nearest face
    on_panel = np.all(np.abs(centre - nearest[:2]) <= 0.5 * np.asarray(f.panel_size))
    at = np.array([*centre, nearest[2]]) if on_panel else nearest
    force = (0.0, 0.0, -s.table)
    return [
        LoadCase(
            name="table top, at the centre",
            loads=(Load(force=force, at=_triple(at), name="load at the centre of the top"),),
        ),
        LoadCase(
            name="table top, spread",
            loads=(Load(force=force, labels=labels, name="load spread over the top"),),
        ),
    ], []


def _boards(f: _Finder, name: str, s: UseLoads) -> Made:
    from t2a.reason.heuristic.found import tiers

    loads, notes = [], []
    for level in tiers(f.d, f.regions(name)):
        z = float(f.face_centres(level[:1])[0, 2])
        labels = f.panelled_labels(level)
        if labels:
            loads.append(
                Load(force=(0.0, 0.0, -s.board), labels=labels, name=f"board at {z:.2f} m")
            )
        else:
            notes.append(f"the board at {z:.2f} m carries no panel: no load on it")
    if not loads:
        return [], [*notes, f"no board of the {name} carries a panel: no board load"]
    return [LoadCase(name="shelf boards, every board loaded", loads=tuple(loads))], notes


def _contents(f: _Finder, name: str, s: UseLoads) -> Made:
    from t2a.pipeline.contents import contents_loads, inner_volume

    cells = int(inner_volume(f.grid.occupancy)[0].sum())
    if cells == 0:
        return [], [f"this {f.obj.name} walls in no inner volume that could hold contents"]
    if s.density == 0:
        return [], ["the contents weigh nothing (density 0): no contents load"]
    loads = contents_loads(f.grid, s.density, wall_pressure=s.wall_pressure)
    litres = cells * f.grid.pitch**3 * 1000
    weight = -sum(load.force[2] for load in loads)
    case = LoadCase(name=f"contents, {s.density:g} kg/m³", loads=loads)
    note = (
        f"this {f.obj.name} holds {litres:.1f} litres of contents at {s.density:g} kg/m³ "
        f"({cells} cells filled up to the lowest open top): {weight:.0f} N"
    )
    return [case], [note]


def _place(case: LoadCase, placement: tuple[float, float, float]) -> LoadCase:
    """``case`` with its points and forces turned by ``placement[2]`` about z, then moved."""
    x, y, yaw = placement
    if placement == (0.0, 0.0, 0.0):
        return case
    c, s = math.cos(yaw), math.sin(yaw)
    turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    loads = []
    for load in case.loads:
        update: dict[str, Any] = {"force": _triple(turn @ np.asarray(load.force))}
        if load.at is not None:
            update["at"] = _triple(turn @ np.asarray(load.at) + np.array([x, y, 0.0]))
        loads.append(load.model_copy(update=update))
    return case.model_copy(update={"loads": tuple(loads)})


def _triple(v: Iterable[float]) -> tuple[float, float, float]:
    x, y, z = (float(c) for c in v)
    return (x, y, z)
