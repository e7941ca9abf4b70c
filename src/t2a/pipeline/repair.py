"""Repairs: when the robot cannot build a plan, change the design until it can.

After the robot check (`t2a.check_plan`) some components may stay infeasible.
`propose_repairs` tries, cheapest first, the changes that can save the plan and
checks each one with the robot check:

``place``
    move and turn the whole structure on the plate
    (`t2a.robot.placement.search_placement`, IK-only, then one full check of the
    moved plan). Nothing about the object changes, so it comes first.
``move``
    move the panels of each label that has an infeasible panel to the other
    side of the same board or wall (the unassigned region facing the opposite
    way over the same cubes, e.g. the inside of a container's far wall). The
    panels keep their function on the same part; the cubes stay; one check.
``drop``
    leave the panels of those labels out; the function they served is named
    (`Repair.lost`). One check.
``scale``
    build the object smaller by whole cubes (one to `MAX_SCALE_STEPS` fewer
    across, never under `t2a.pipeline.scale.MIN_CUBES_ACROSS`): the whole
    pipeline runs again from the normalize stage on the design's source mesh,
    so it is the most expensive and comes last; it stops at the first size at
    which more components fail than at the size before.

A repair that only applies to panels (``move``, ``drop``) is not proposed when
a cube fails, and none is when every component fails: then the cell is the
problem (the robot too far from the plate, a source out of reach), not the
design, and the robot check's summary says so. A repair counts as working
when the robot check passes and the plan is no less stable than before.
Frames: every pose is in the build frame (m, rad).
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from typing import TYPE_CHECKING, Any, Literal

from pydantic import Field

from t2a.models import AssemblyPlan, Assignment
from t2a.models.base import T2AModel
from t2a.pipeline.repair_moves import (
    compose_placements,
    label_parts,
    other_side,
    place_plan,
    replan_placed,
)

if TYPE_CHECKING:
    from t2a.pipeline.design import Design

__all__ = [
    "KINDS",
    "MAX_SCALE_STEPS",
    "PLACE_STEP",
    "Repair",
    "apply_first_repair",
    "cubes_across",
    "propose_repairs",
]

#: At most this many whole cubes fewer across are tried by the ``scale`` repair.
MAX_SCALE_STEPS = 3

#: Grid spacing (m) of the positions the ``place`` repair searches: the search scores
#: every component at every position, so its time grows as 1 / step^2 (a 312-component
#: stool: 43 s at 0.1 m, 8 s at 0.3 m on one core).
PLACE_STEP = 0.2

RepairKind = Literal["place", "move", "drop", "scale"]

#: The kinds of repair, in the order they are tried.
KINDS: tuple[RepairKind, ...] = ("place", "move", "drop", "scale")


class Repair(T2AModel):
    """One proposed change to an infeasible design and what the robot check said of it.

    Attributes:
        kind: ``place``, ``move``, ``drop`` or ``scale`` (see the module).
        description: what the repair changes, in a sentence.
        placement: for ``place``: the structure's move on the plate in force after
            the repair, ``(x, y, yaw)`` in the build frame (m, m, rad).
        moved: for ``move``: ``(from label, to label)`` pairs.
        dropped: for ``drop``: the labels whose panels are left out.
        cubes: for ``scale``: cubes across the largest extent before and after.
        feasible: the robot check of the repaired plan passed (and it is no less
            stable than before).
        failing: components of the repaired plan that still fail the robot check.
        components: components of the repaired plan.
        lost: the functions (part names) that lose their panels.
        seconds: wall time of proposing and checking this repair (s).
        applied: the design now uses this repair.
    """

    kind: RepairKind
    description: str
    placement: tuple[float, float, float] | None = None
    moved: tuple[tuple[int, int], ...] = ()
    dropped: tuple[int, ...] = ()
    cubes: tuple[int, int] | None = None
    feasible: bool
    failing: int = Field(ge=0)
    components: int = Field(ge=0)
    lost: tuple[str, ...] = ()
    seconds: float = Field(ge=0)
    applied: bool = False

    def line(self) -> str:
        """The repair in one line, with its result."""
        if self.feasible:
            result = "the plan is feasible"
        else:
            result = f"{self.failing} of {self.components} components still fail"
        return f"repair: {self.description}; {result}"


@dataclass
class Outcome:
    """A checked repair and how to put it into the design it was made for.

    Attributes:
        repair: the checked `Repair`.
        base: the plan the repair was made from (applying it to a design whose
            plan is another one is refused).
        apply: puts the repaired state into the design.
    """

    repair: Repair
    base: AssemblyPlan
    apply: Callable[[Design], None]


# --- checking a candidate -----------------------------------------------------------------
def _checked(design: Design, plan: AssemblyPlan, *, stability: Any = None) -> tuple[Any, Any]:
    """The stability (reused when given) and the robot check of ``plan`` in the design's cell."""
    import t2a

    if stability is None:
        stability = t2a.check_stability(plan)
    return stability, t2a.check_plan(plan, design.options.cell)


def _works(design: Design, stability: Any, feasibility: Any) -> bool:
    """Feasible, and stable unless the design was not stable to begin with."""
    was_stable = design.stability is None or bool(design.stability.stable)
    return bool(feasibility.ok) and (bool(stability.stable) or not was_stable)


def _failing(feasibility: Any) -> int:
    """How many components fail the robot check (the way home counts as one)."""
    return sum(not c.ok for c in feasibility.components) + bool(feasibility.final_reason)


def _revision(design: Design, labels: set[int], parts: tuple[str, ...], text: str) -> Assignment:
    """The next assignment revision: ``labels`` with ``parts``, made by a repair."""
    a = design.assignment
    return a.model_copy(
        update={
            "labels": tuple(sorted(labels)),
            "parts": parts,
            "exchanges": (),
            "revision": a.revision + 1,
            "feedback": f"repair: {text}",
            "notes": (*a.notes, f"repair: {text}"),
        }
    )


def _set_revision(design: Design, revision: Assignment, result: tuple[Any, Any, Any]) -> None:
    from t2a.pipeline.use_loads import check_design

    design.history.push(revision)
    design.plan, _, design.feasibility = result
    design.stability = check_design(design)  # the search weighed gravity only; now the loads
    design.simulation = None
    design.remember_checks()


# --- the repairs --------------------------------------------------------------------------
def _place(design: Design) -> Outcome | None:
    """Move and turn the structure to where the IK search reaches the most components."""
    from t2a.robot.placement import search_placement

    start = time.perf_counter()
    plan = design.plan
    assert plan is not None
    found = search_placement(plan, design.options.cell, step=PLACE_STEP)
    if math.hypot(found.x, found.y) < 1e-9 and abs(found.yaw) < 1e-9:
        return None  # the search finds no better place than where it stands
    moved = place_plan(plan, (found.x, found.y, found.yaw))
    stability, feasibility = _checked(design, moved, stability=design.stability)
    total = compose_placements(design.placement, (found.x, found.y, found.yaw))
    words = []
    if abs(found.yaw) > 1e-9:
        words.append(
            f"turned the structure {math.degrees(found.yaw):+.0f} deg about the plate centre"
        )
    if math.hypot(found.x, found.y) > 1e-9:
        what = "it" if words else "the structure"
        words.append(f"moved {what} by ({found.x:+.2f}, {found.y:+.2f}) m on the plate")
    text = " and ".join(words)
    repair = Repair(
        kind="place",
        description=text,
        placement=total,
        feasible=_works(design, stability, feasibility),
        failing=_failing(feasibility),
        components=len(moved.components),
        seconds=time.perf_counter() - start,
    )

    def apply(d: Design) -> None:
        d.placement = total
        d.plan, d.stability, d.feasibility = moved, stability, feasibility
        d.simulation = None
        d._checked.clear()  # every cached plan stands at the old place
        d.remember_checks()

    return Outcome(repair, plan, apply)


def _panel_labels(design: Design) -> set[int] | None:
    """The labels with an infeasible panel; None when a cube (or the way home) fails."""
    feas = design.feasibility
    bad = [c for c in feas.components if not c.ok]
    if feas.final_reason or any(c.kind != "panel" for c in bad):
        return None
    return {int(c.label) for c in bad if c.label is not None}


def _panels_of(plan: AssemblyPlan, labels: set[int]) -> int:
    return sum(c.kind == "panel" and c.label in labels for c in plan.components)


def _relabel(
    design: Design,
    kind: RepairKind,
    labels: set[int],
    text: str,
    lost: tuple[str, ...] = (),
    **fields: Any,
) -> Outcome:
    """Check the design with panels on ``labels`` instead of the current ones; the
    parts in ``lost`` lose their panels."""
    start = time.perf_counter()
    assert design.plan is not None and design.grid is not None and design.faces is not None
    kept = tuple(p for p in design.assignment.parts if p not in lost)
    revision = _revision(design, labels, kept, text)
    plan = replan_placed(design.plan, design.grid, design.faces, revision, design.placement)
    stability, feasibility = _checked(design, plan)
    repair = Repair(
        kind=kind,
        description=text,
        feasible=_works(design, stability, feasibility),
        failing=_failing(feasibility),
        components=len(plan.components),
        lost=lost,
        seconds=time.perf_counter() - start,
        **fields,
    )
    result = (plan, stability, feasibility)
    return Outcome(repair, design.plan, lambda d: _set_revision(d, revision, result))


def _move(design: Design) -> Outcome | None:
    """Panels of each failing label to the other side of the same part."""
    bad = _panel_labels(design)
    if not bad:
        return None
    assert design.faces is not None and design.plan is not None
    labels = set(design.assignment.labels)
    parts = label_parts(design.assignment, design.faces)
    pairs: list[tuple[int, int]] = []
    for label in sorted(bad):
        to = other_side(design.faces, label, labels | {p for _, p in pairs})
        if to is not None:
            pairs.append((label, to))
    if not pairs:
        return None
    moved = {a for a, _ in pairs}
    words = []
    for part in sorted({parts[a] for a in moved}):
        mine = [(a, b) for a, b in pairs if parts[a] == part]
        count = _panels_of(design.plan, {a for a, _ in mine})
        words.append(
            f"moved {count} panel{'s' * (count != 1)}{_of(part)} from "
            f"{_labels_text([a for a, _ in mine])} to {_labels_text([b for _, b in mine])}"
        )
    new = (labels - moved) | {b for _, b in pairs}
    return _relabel(design, "move", new, "; ".join(words), moved=tuple(pairs))


def _drop(design: Design) -> Outcome | None:
    """Leave out the panels of each failing label, naming what they were for."""
    bad = _panel_labels(design)
    if not bad:
        return None
    assert design.faces is not None and design.plan is not None
    a = design.assignment
    parts = label_parts(a, design.faces)
    rest = set(a.labels) - bad
    if not rest:  # every panel goes: every part loses its panels
        lost = a.parts or tuple(_labels_text([x]) for x in sorted(bad))
    else:
        served, still = {parts[x] for x in bad}, {parts[x] for x in rest}
        lost = tuple(p for p in a.parts if p in served and p not in still)
        lost += tuple(_labels_text([x]) for x in sorted(bad) if not parts[x])
    count = _panels_of(design.plan, bad)
    named = ", ".join(sorted({repr(parts[x]) for x in bad if parts[x]}))
    text = f"dropped {count} panel{'s' * (count != 1)}{_of(named)} on {_labels_text(bad)}"
    if lost:
        what = ", ".join(lost)
        text = f"{text}: the {what} {'has' if len(lost) == 1 else 'have'} no panels now"
    return _relabel(design, "drop", rest, text, lost=lost, dropped=tuple(sorted(bad)))


def _of(part: str) -> str:
    """ " of the 'seat'" for a named part, nothing for an unnamed one (``part`` may be a
    quoted list already)."""
    if not part:
        return ""
    return f" of the {part}" if part.startswith("'") else f" of the {part!r}"


def _labels_text(labels: Any) -> str:
    labels = sorted(labels)
    return f"label{'s' * (len(labels) != 1)} {', '.join(map(str, labels))}"


def cubes_across(design: Design) -> int:
    """Whole cubes across the design's largest extent (from its build-size mesh)."""
    assert design.mesh is not None
    return max(1, round(float(design.mesh.extents.max()) / design.options.cube_edge))


def _scale(design: Design, cubes: int) -> Outcome | None:
    """The whole pipeline again from the normalize stage at ``cubes`` across."""
    from t2a.errors import T2AError
    from t2a.pipeline.design import Design as _Design
    from t2a.pipeline.options import DesignOptions

    start = time.perf_counter()
    before = cubes_across(design)
    data = {**design.options.model_dump(), "cubes": cubes, "height": None}
    trial = _Design(design.prompt, DesignOptions.model_validate(data))
    text = f"scaled the object down from {before} to {cubes} cubes across"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the run's own warnings, again
            trial._run(design.source_mesh, lambda stage, event: None)
    except T2AError:
        return None  # the smaller object cannot be made (too few cubes, no plan): not a repair
    feas = trial.feasibility
    if feas is None:
        return None
    repair = Repair(
        kind="scale",
        description=text,
        cubes=(before, cubes),
        feasible=_works(design, trial.stability, feas),
        failing=_failing(feas),
        components=len(trial.plan.components) if trial.plan is not None else 0,
        seconds=time.perf_counter() - start,
    )
    assert design.plan is not None
    return Outcome(repair, design.plan, lambda d: _take_over(d, trial))


def _take_over(design: Design, other: Design) -> None:
    """Give ``design`` the stage results of ``other`` (the same prompt re-run, re-scaled)."""
    for name in ("options", "mesh", "scale", "grid", "faces", "images", "history", "plan"):
        setattr(design, name, getattr(other, name))
    design.stability, design.feasibility = other.stability, other.feasibility
    design.simulation = None
    design.placement = (0.0, 0.0, 0.0)
    design._checked = dict(other._checked)
    if other.vlm_log.exists():
        with design.vlm_log.open("ab") as log:
            log.write(other.vlm_log.read_bytes())


def restore_repairs(design: Design, summary: dict[str, Any]) -> None:
    """Read ``repairs`` and ``placement`` back into ``design`` from a saved `Design.summary`.

    Raises:
        ValueError: they are not what `Design.summary` writes.
    """
    design.repair_log = [Repair.model_validate(r) for r in summary.get("repairs", [])]
    x, y, yaw = (float(v) for v in summary.get("placement", (0.0, 0.0, 0.0)))
    design.placement = (x, y, yaw)


def propose_repairs(
    design: Design,
    *,
    every: bool = False,
    kinds: Sequence[str] | None = None,
    budget: float | None = None,
) -> list[Outcome]:
    """Propose and check the repairs of an infeasible design, cheapest first.

    Args:
        design: a design whose robot check failed.
        every: check every repair; by default stop at the first that works (each
            one costs a robot check of the whole plan, ``scale`` a whole run).
        kinds: only these kinds of repair (default all of `KINDS`).
        budget: seconds of wall time after which no further repair is started (the
            one running finishes; the first applicable one is always checked); None:
            no limit.

    Returns:
        The checked repairs in the order tried; empty when the plan is feasible,
        was not checked, or no repair applies.

    Raises:
        T2AError: ``kinds`` names a kind that does not exist.
    """
    from t2a.errors import T2AError
    from t2a.pipeline.scale import MIN_CUBES_ACROSS

    wanted = set(KINDS if kinds is None else kinds)
    if wanted - set(KINDS):
        raise T2AError(
            f"unknown repair kind(s) {sorted(wanted - set(KINDS))}; the kinds are "
            f"{', '.join(KINDS)}"
        )
    feas = design.feasibility
    if feas is None or feas.ok or design.plan is None or all(not c.ok for c in feas.components):
        return []  # feasible, not checked, or nothing buildable: the cell, not the design
    cheap = {"place": _place, "move": _move, "drop": _drop}
    tries: list[Callable[[], Outcome | None]] = [
        partial(cheap[k], design) for k in KINDS[:3] if k in wanted
    ]
    if "scale" in wanted and design.source_mesh is not None and design.mesh is not None:
        across = cubes_across(design)
        for k in range(1, MAX_SCALE_STEPS + 1):
            if across - k >= MIN_CUBES_ACROSS:
                tries.append(partial(_scale, design, across - k))
    out: list[Outcome] = []
    failing = _failing(design.feasibility)
    start = time.perf_counter()
    for attempt in tries:
        if out and budget is not None and time.perf_counter() - start > budget:
            break  # the first applicable repair is always checked
        outcome = attempt()
        if outcome is None:
            continue
        out.append(outcome)
        r = outcome.repair
        if r.feasible and not every:
            break
        if r.kind == "scale":
            if r.failing > failing:
                break  # smaller made it worse: smaller still will not help
            failing = r.failing
    return out


def apply_first_repair(design: Design, outcomes: list[Outcome]) -> Outcome | None:
    """Put the first working repair of ``outcomes`` into ``design`` and return it; None
    when none works (the design is unchanged).

    Raises:
        T2AError: the outcomes were made for another plan than the design's.
    """
    from t2a.errors import T2AError

    for outcome in outcomes:
        if not outcome.repair.feasible:
            continue
        if outcome.base is not design.plan:
            raise T2AError(
                "these repairs were checked for another plan of this design; "
                "call design.repairs() again, then design.repair()"
            )
        outcome.apply(design)
        return outcome
    return None
