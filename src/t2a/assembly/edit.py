"""`edit_plan` and `disassembly_plan`: change a built structure, or take it back into stock.

**Matching.** A component of the built plan stays when the wanted plan has
the same one: the same kind, voxel and face, the wanted plan's voxels moved
into the built plan's grid (`plate_offset`), and the same pose within 1 µm and
1 µrad. Everything else the built plan holds is removed; everything else the
wanted plan holds is added. A cube that stays never moves; a panel that stays
moves only when it is in the way of another part (it comes off and goes back
on at its pose, `EditPlan.moved`).

**Order.** Removals go in the reverse of the built plan's build order, so
top-down, each panel before the cube it sits on; then the additions, in the
wanted plan's build order (bottom-up), once every removal has made room.

**Why every removal state is supported.** List the components that stay in a
supported order (`t2a.assembly.cube_order.order_cubes`), then the removed ones
in their built order: the state after the k-th removal is a prefix of that
list. A removed cube is held, in the built order, by cubes built before it:
ones that stay (listed first) or removed ones built earlier (listed before it,
and removed after it). So the support rule of `t2a.verify_sequence` holds in
every removal state as soon as what stays stands on its own, which is checked
first (a cube that would hang is an `EditError` naming what it rests on). The
checks themselves are `t2a.assembly.edit_checks`'s, stacks and slots
`t2a.assembly.edit_stacks`'s.

Frames: the build frame (origin at the plate centre, z up, x width, y depth,
the front faces -y, objects stand on z = 0), metres.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from scipy import ndimage

from t2a.assembly.components import UP, direction_index
from t2a.assembly.cube_order import order_cubes
from t2a.assembly.edit_checks import edit_problems, edit_stability, raise_problems
from t2a.assembly.edit_stacks import filled_after_build, stack_steps
from t2a.assembly.verify import describe
from t2a.errors import Blocker, EditError, PlanError
from t2a.models import NORMALS, AssemblyPlan, Component
from t2a.models.edit import EditPlan, StackFill

__all__ = ["disassembly_plan", "edit_plan", "plate_offset"]

#: Poses of a component that stays agree within these (m, rad).
POSITION_TOLERANCE = 1e-6
ROTATION_TOLERANCE = 1e-6
_STEP = NORMALS.astype(np.int64)
_Pair = tuple[int, int]


def edit_plan(
    built: AssemblyPlan,
    wanted: AssemblyPlan,
    *,
    check_stability: bool | Literal["cubes", "steps"] = True,
    stacks: StackFill | None = None,
    move_panels: bool = True,
) -> EditPlan:
    """The steps that turn the ``built`` structure into the ``wanted`` one.

    Args:
        built: the plan of what stands on the plate.
        wanted: the plan of what should stand there, on the same plate frame
            (same library and cell, cube grids a whole number of cubes apart).
        check_stability: check that the structure stands (`EditPlan.checks`):
            ``True`` or ``"cubes"`` after each step that moves a cube, after the
            last removal and after the last step; ``"steps"`` after every
            step; ``False`` not at all. The support and corridor checks always
            run.
        stacks: what the S0 feeder and S1 stack hold before the first step;
            by default what building ``built`` from full stacks left.
        move_panels: a panel both plans hold that stands in the way of a
            removal or an addition (a seat panel under the way out of the
            lowest backrest panel) comes off and goes back on at the same pose
            (`EditPlan.moved`); with False it stops the edit instead.

    Returns:
        The edit: the components that stay, the removals (reverse build order,
        each with the stack slot it lands in), then the placements (wanted build
        order, each with the slot it is picked from), and the operator's notes.
        A cube whose own way out or in is blocked by a part that stays goes
        from above or sideways (the step's ``component.approach``).

    Raises:
        PlanError: the plans are for different libraries or cells (the message
            names the fields), their cube grids are not a whole number of cubes
            apart, or a plan holds a component twice.
        EditError: the wanted plan cannot be reached: a cube that stays would
            hang once the cubes it rests on are removed, or stands in the way
            of a removal or an addition (as does a panel, without
            ``move_panels``); ``blockers`` names them.
    """
    _check_option(check_stability)
    offset = plate_offset(built, wanted)
    kept, removed, added = _match(built, wanted, offset)
    moved: list[_Pair] = []
    ways = _Ways(built, wanted)
    while True:
        order = _supported_order(built, kept, removed)
        edit = _edit(
            "edit", built, wanted, offset, order, removed[::-1], added, stacks, moved, ways
        )
        found = edit_problems(edit)
        in_way = sorted({p.in_way for p in found if p.in_way is not None}) if move_panels else []
        turned = ways.next_for({p.stuck for p in found if p.stuck is not None})
        if not found or not (in_way or turned):
            break
        # panels in the way come off (reverse build order) and go back (wanted order)
        moved += in_way
        gone = set(in_way)
        kept = [p for p in kept if p not in gone]
        removed = sorted(removed + [i for i, _ in in_way])
        added = sorted(added + [j for _, j in in_way])
    raise_problems(found)
    return _checked(edit, check_stability)


class _Ways:
    """The way each moving cube goes: along its own approach, else from above, else sideways.

    A cube built from above under a cube that stays cannot leave upwards, nor
    come in from above once that cube is there; it slides out or in sideways,
    as a cube under a hanging part does in a build
    (`t2a.assembly.cube_order.cube_backs`). Keys are (action, index in its plan).
    """

    def __init__(self, built: AssemblyPlan, wanted: AssemblyPlan) -> None:
        self.plans = {"remove": built, "place": wanted}
        self.tried: dict[tuple[str, int], int] = {}  # how many ways tried
        self.done: set[tuple[str, int]] = set()  # no way is free: keep its own for the error

    def _ways(self, key: tuple[str, int]) -> list[int]:
        own = direction_index(-self.plans[key[0]].components[key[1]].approach)
        return [own] + [d for d in (UP, 0, 1, 2, 3) if d != own]

    def next_for(self, stuck: set[tuple[str, int]]) -> bool:
        """Try the next way for each ``stuck`` cube; False when none has one left."""
        turned = False
        for key in sorted(stuck - self.done):
            self.tried[key] = self.tried.get(key, 0) + 1
            if self.tried[key] < len(self._ways(key)):
                turned = True
            else:
                del self.tried[key]
                self.done.add(key)
        return turned

    def component(self, action: str, i: int) -> Component:
        """Component ``i`` of the plan ``action`` takes it from, going the way it goes."""
        c = self.plans[action].components[i]
        key = (action, i)
        if key not in self.tried:
            return c
        approach = -NORMALS[self._ways(key)[self.tried[key]]]
        approach.setflags(write=False)
        return c.model_copy(update={"approach": approach})


def disassembly_plan(
    plan: AssemblyPlan,
    *,
    check_stability: bool | Literal["cubes", "steps"] = True,
    stacks: StackFill | None = None,
) -> EditPlan:
    """The steps that take the structure of ``plan`` apart, every part back on its stack.

    Components come off in the reverse of the build order (top-down, each
    panel before its cube): each state is then a state of the build itself,
    so it is supported whenever the build order is (`t2a.verify_sequence`),
    and it stands whenever that build state does. Cubes return to the S0
    feeder, panels to the S1 stack; when one is full, the operator empties it
    (`EditPlan.operator_notes`).

    Args:
        plan: the plan of what stands on the plate.
        check_stability: which states to check for stability, as for `edit_plan`.
        stacks: what the stacks hold before the first step; by default what
            building ``plan`` from full stacks left, so that a disassembly
            fills them back to where the build found them.

    Raises:
        PlanError: a plan with no components.
        EditError: a component's way out is blocked (a plan whose own build
            order is blocked there); ``blockers`` names what is in the way.
    """
    _check_option(check_stability)
    if not plan.components:
        raise PlanError("the plan has no components: there is nothing to take apart")
    empty = AssemblyPlan.model_construct(
        components=(), library=plan.library, cell=plan.cell, prompt=None, labels=()
    )
    removals = list(range(len(plan.components)))[::-1]
    ways = _Ways(plan, empty)
    while True:
        edit = _edit("disassembly", plan, empty, (0, 0, 0), [], removals, [], stacks, [], ways)
        found = edit_problems(edit)
        if not found or not ways.next_for({p.stuck for p in found if p.stuck is not None}):
            break
    raise_problems(found)
    return _checked(edit, check_stability)


def _check_option(check_stability: object) -> None:
    if check_stability not in (True, False, "cubes", "steps"):
        raise PlanError(
            f"check_stability must be True, False, 'cubes' or 'steps', got {check_stability!r}"
        )


def plate_offset(built: AssemblyPlan, wanted: AssemblyPlan) -> tuple[int, int, int]:
    """How many cubes the wanted plan's grid is from the built plan's (wanted voxel + it = built).

    Raises:
        PlanError: the plans were made with different component libraries or
            cells (the message names each field that differs and both values),
            or their cube grids are not a whole number of cubes apart.
    """
    for what, a, b, fix in (
        ("component libraries", built.library, wanted.library, "library=built.library"),
        ("cells", built.cell, wanted.cell, "cell=built.cell"),
    ):
        diff = _differences(a.model_dump(mode="json"), b.model_dump(mode="json"))
        if diff:
            raise PlanError(
                f"the two plans were made for different {what}: {'; '.join(diff[:4])}; plan "
                f"the wanted object with the built one's (plan_assembly(..., {fix}))"
            )
    ob, ow = _grid_origin(built), _grid_origin(wanted)
    if ob is None or ow is None:
        return (0, 0, 0)
    e = float(built.library.cube_edge)
    shift = (ow - ob) / e
    whole = np.round(shift)
    if np.abs(shift - whole).max() > 1e-6:
        moved = tuple(round(float(v), 4) for v in ow - ob)
        raise PlanError(
            f"the wanted plan's cube grid is {moved} m from the built plan's, not a whole "
            f"number of {e:g} m cubes: the two are not on the same plate frame, so no "
            f"component could stay; voxelize the wanted object on the built one's grid (same "
            f"origin and pitch), or take the built one apart (t2a.disassembly_plan) and build "
            f"the new one"
        )
    return (int(whole[0]), int(whole[1]), int(whole[2]))


def _differences(a: Any, b: Any, path: str = "") -> list[str]:
    """Each field where two model dumps differ: its dotted path and both values."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for key in sorted(set(a) | set(b)):
            out += _differences(a.get(key), b.get(key), f"{path}.{key}" if path else key)
        return out
    same = a == b
    if not same and isinstance(a, (list, int, float)) and isinstance(b, (list, int, float)):
        try:
            same = bool(np.allclose(np.asarray(a, float), np.asarray(b, float), atol=1e-12))
        except ValueError:  # lists of different lengths
            same = False
    return [] if same else [f"{path} is {a!r} in the built plan and {b!r} in the wanted one"]


def _grid_origin(plan: AssemblyPlan) -> np.ndarray | None:
    """Where the plan's voxel (0, 0, 0) centre is (build frame, m); None without cubes."""
    cubes = [c for c in plan.components if c.kind == "structural"]
    if not cubes:
        return None
    e = float(plan.library.cube_edge)
    poses = np.array([c.pose[:3] for c in cubes])
    voxels = np.array([c.voxel for c in cubes], dtype=float)
    return np.asarray(np.median(poses - e * voxels, axis=0))


def _keys(plan: AssemblyPlan, offset: tuple[int, int, int], which: str) -> dict[Any, int]:
    """Each component's identity (kind, voxel in the built grid, face) -> its index."""
    out: dict[Any, int] = {}
    for i, c in enumerate(plan.components):
        key = (c.kind, tuple(int(v) + o for v, o in zip(c.voxel, offset)), c.face)
        if key in out:
            raise PlanError(
                f"the {which} plan holds the {describe(c)} twice (steps {out[key]} and {i}); "
                f"t2a.verify_sequence shows what else is wrong with it"
            )
        out[key] = i
    return out


def _same_pose(a: Component, b: Component) -> bool:
    d = np.abs(np.asarray(a.pose) - np.asarray(b.pose))
    return bool(d[:3].max() <= POSITION_TOLERANCE and d[3:].max() <= ROTATION_TOLERANCE)


def _match(
    built: AssemblyPlan, wanted: AssemblyPlan, offset: tuple[int, int, int]
) -> tuple[list[_Pair], list[int], list[int]]:
    """(built, wanted) index pairs that stay, built indices removed, wanted indices added."""
    have = _keys(built, (0, 0, 0), "built")
    want = _keys(wanted, offset, "wanted")
    kept = [
        (i, want[key])
        for key, i in have.items()
        if key in want and _same_pose(built.components[i], wanted.components[want[key]])
    ]
    stay_b = {i for i, _ in kept}
    stay_w = {j for _, j in kept}
    removed = [i for i in range(len(built.components)) if i not in stay_b]
    added = [j for j in range(len(wanted.components)) if j not in stay_w]
    return kept, removed, added


def _supported_order(built: AssemblyPlan, kept: list[_Pair], removed: list[int]) -> list[_Pair]:
    """The pairs that stay in an order that builds them with support: cubes, then panels.

    Raises:
        EditError: cubes that stay would hang once the removals are done.
    """
    comps = built.components
    cubes = sorted(p for p in kept if comps[p[0]].kind == "structural")
    panels = sorted(p for p in kept if comps[p[0]].kind == "panel")
    if not cubes:
        return panels  # panels without their cube: the verification names them
    cells = np.array([comps[i].voxel for i, _ in cubes], dtype=np.int64)
    e = float(built.library.cube_edge)
    z = np.array([comps[i].pose[2] for i, _ in cubes])
    on_plate = np.abs(z - e / 2) <= POSITION_TOLERANCE * max(e, 1.0)
    lo = cells.min(axis=0)
    occ = np.zeros(tuple(cells.max(axis=0) - lo + 1), bool)
    occ[tuple((cells - lo).T)] = True
    labels, _ = ndimage.label(occ)  # face-connected groups
    group = labels[tuple((cells - lo).T)]
    grounded = np.isin(group, group[on_plate])
    if not grounded.all():
        _hanging(built, [cubes[k] for k in np.flatnonzero(~grounded)], removed)
    plate = int(cells[np.flatnonzero(on_plate)[0], 2] - lo[2])
    order, _, shape = order_cubes(np.pad(occ, 1), plate + 1, {})
    placed = np.array(np.unravel_index(order, tuple(shape))).T - 1 + lo
    at = {tuple(c): p for c, p in zip(cells.tolist(), cubes)}
    return [at[tuple(c)] for c in placed.tolist()] + panels


def _hanging(built: AssemblyPlan, hanging: list[_Pair], removed: list[int]) -> None:
    """Raise the error for cubes that stay but would hang: name the removed cubes they need."""
    comps = built.components
    gone = {comps[i].voxel: i for i in removed if comps[i].kind == "structural"}
    holders = sorted(
        {
            gone[n]
            for i, _ in hanging
            for n in map(tuple, (np.asarray(comps[i].voxel) + _STEP).tolist())
            if n in gone
        }
    )
    shown = ", ".join(f"the {describe(comps[i])} (built step {i})" for i, _ in hanging[:3])
    if holders:
        held = ", ".join(f"the {describe(comps[i])} (built step {i})" for i in holders[:5])
        why = (
            f"they rest on cubes the wanted plan leaves out: {held}; keep those cubes in the "
            f"wanted plan, or leave out what rests on them too"
        )
        blockers = [Blocker("built", i, "structural", comps[i].voxel) for i in holders]
    else:
        why = "they touch nothing that rests on the plate, in the built plan already"
        blockers = [Blocker("built", i, "structural", comps[i].voxel) for i, _ in hanging]
    raise EditError(
        f"the wanted plan cannot be reached from the built one: {len(hanging)} cube(s) that "
        f"stay would hang once the removals are done, e.g. {shown}; {why}",
        blockers,
    )


def _edit(
    kind: Literal["edit", "disassembly"],
    built: AssemblyPlan,
    wanted: AssemblyPlan,
    offset: tuple[int, int, int],
    kept: list[_Pair],
    removals: list[int],
    added: list[int],
    stacks: StackFill | None,
    moved: list[_Pair],
    ways: _Ways,
) -> EditPlan:
    """The edit of these removals, then these additions, with their stack slots (unchecked)."""
    before = filled_after_build(built) if stacks is None else stacks
    actions: list[tuple[Literal["remove", "place"], Component, int]] = [
        ("remove", ways.component("remove", i), i) for i in removals
    ]
    actions += [("place", ways.component("place", j), j) for j in added]
    steps, after, notes = stack_steps(built.cell, built.library, before, actions)
    return EditPlan.model_construct(
        kind=kind,
        built=built,
        wanted=wanted,
        offset=offset,
        kept=tuple(kept),
        moved=tuple(sorted(moved)),
        steps=tuple(steps),
        stacks_before=before,
        stacks_after=after,
        checks=(),
        operator_notes=tuple(notes),
    )


def _checked(edit: EditPlan, check_stability: bool | Literal["cubes", "steps"]) -> EditPlan:
    """``edit`` with the stability of its states, when asked for."""
    if not check_stability:
        return edit
    checks = edit_stability(edit, every=check_stability == "steps")
    return edit.model_copy(update={"checks": tuple(checks)})
