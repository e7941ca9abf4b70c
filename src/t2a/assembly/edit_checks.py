"""Checking an edit's states: support and ways in and out, then stability.

An edit has two phases, and every state of each is a prefix of one sequence
(`t2a.models.edit.EditPlan.state`): ``state(0)`` lists the components that
stay, then the removed ones in their built order, so the state after the k-th
removal is a prefix; ``state(len(steps))`` lists those that stay, then the
placed ones, so the state after each placement is a prefix. So one
`t2a.verify_sequence` per phase checks every state's support and every moving
part's corridor (a removed part leaves the way it came in, reversed), and one
stability program per phase (`t2a.assembly.stability_program.build_program`)
is solved per state (`t2a.assembly.stability_states.States`).
"""

from __future__ import annotations

from dataclasses import dataclass

from t2a.assembly.stability import GRAVITY
from t2a.assembly.stability_program import build_program
from t2a.assembly.stability_states import States
from t2a.assembly.verify import Violation, describe, verify_sequence
from t2a.errors import Blocker, EditError
from t2a.models import Component
from t2a.models.edit import EditPlan
from t2a.models.stability import BuildStateCheck

__all__ = ["EditProblem", "edit_problems", "edit_stability", "raise_problems"]


@dataclass(frozen=True)
class EditProblem:
    """One thing that stops an edit: what, the components to blame, and a panel in the way.

    ``in_way`` is the (built, wanted) pair of a panel that stays but blocks a
    part's way in or out: taking it off and putting it back clears the way.
    ``stuck`` is (action, index in its plan) of a moving cube whose way out or
    in is blocked: it may go another way.
    """

    text: str
    blockers: tuple[Blocker, ...]
    in_way: tuple[int, int] | None = None
    stuck: tuple[str, int] | None = None


def _origin(edit: EditPlan, phase: int, pos: int) -> tuple[str, int, int | None]:
    """Which plan and index the component at ``pos`` of a phase's state is, and its step."""
    n_kept, n_removed = len(edit.kept), len(edit.removals)
    if pos < n_kept:
        return "built", edit.kept[pos][0], None
    step = n_removed - 1 - (pos - n_kept) if phase == 0 else n_removed + pos - n_kept
    return ("built" if phase == 0 else "wanted"), edit.steps[step].index, step


def _component(edit: EditPlan, plan: str, index: int) -> Component:
    return (edit.built if plan == "built" else edit.wanted).components[index]


def edit_problems(edit: EditPlan) -> list[EditProblem]:
    """What `verify_sequence` finds wrong with either phase, as the edit sees it."""
    n_kept = len(edit.kept)
    out: list[EditProblem] = []
    for phase, state in ((0, edit.state(0)), (1, edit.state(len(edit.steps)))):
        for v in verify_sequence(state):
            if v.step < n_kept and v.code == "blocked":
                continue  # a part that stays does not move
            out.append(_problem(edit, phase, v))
    return out


def raise_problems(problems: list[EditProblem]) -> None:
    """Raise the `EditError` of ``problems`` (the first three in words, every blocker)."""
    if not problems:
        return
    more = f" (and {len(problems) - 3} more)" if len(problems) > 3 else ""
    blockers = list(dict.fromkeys(b for p in problems for b in p.blockers))
    raise EditError(
        f"the wanted plan cannot be reached from the built one: "
        f"{'; '.join(p.text for p in problems[:3])}{more}",
        blockers,
    )


def _problem(edit: EditPlan, phase: int, v: Violation) -> EditProblem:
    """One violation of a phase's state as the edit sees it."""
    plan, index, step = _origin(edit, phase, v.step)
    c = _component(edit, plan, index)
    me = Blocker(plan, index, c.kind, c.voxel)
    what = f"the {describe(c)} ({plan} step {index})"
    if v.code != "blocked" or step is None:
        return EditProblem(
            f"the {plan} plan is unsound at step {index}: {v.message.split(': ', 1)[-1]} "
            f"({describe(c)}); t2a.verify_sequence shows it",
            (me,),
        )
    verb = "come off: its way out" if phase == 0 else "go on: its way in"
    stuck = (("remove", "place")[phase], index) if c.kind == "structural" else None
    if v.blocker is None:
        return EditProblem(
            f"{what} cannot {verb} is blocked by the build plate"
            + ("; no way from above or from the side is free either" if stuck else ""),
            (me,),
            stuck=stuck,
        )
    bplan, bindex, bstep = _origin(edit, phase, v.blocker)
    b = _component(edit, bplan, bindex)
    in_way = None
    if bstep is None:
        why = "which stays"
        if b.kind == "panel":
            in_way = edit.kept[v.blocker]
            why += " (edit_plan(..., move_panels=True) takes it off and puts it back)"
        else:
            why += "; leave it out of the wanted plan too, or keep this part"
    else:
        why = "which the built plan placed after it"
    if stuck is not None:
        why += "; no way from above or from the side is free either"
    return EditProblem(
        f"{what} cannot {verb} is blocked by the {describe(b)} ({bplan} step {bindex}), {why}",
        (Blocker(bplan, bindex, b.kind, b.voxel),),
        in_way,
        stuck,
    )


def edit_stability(edit: EditPlan, *, every: bool) -> list[BuildStateCheck]:
    """Stability of the states after the steps checked, phase by phase, up to the first fall.

    With ``every`` false, the state after a step that moves a panel is checked
    only when it ends a phase (the last removal, the last step): the states
    after cube steps and the ends of both phases are always checked.
    """
    n_kept, n_removed, n = len(edit.kept), len(edit.removals), len(edit.steps)
    out: list[BuildStateCheck] = []
    phases = (
        (edit.state(0), [(s, n_kept + n_removed - s - 2) for s in range(n_removed)]),
        (edit.state(n), [(s, n_kept + s - n_removed) for s in range(n_removed, n)]),
    )
    for state, points in phases:
        end = points[-1][0] if points else -1
        points = [
            (s, last)
            for s, last in points
            if last >= 0 and (every or s == end or edit.steps[s].component.kind == "structural")
        ]
        if not points:
            continue
        states = States(build_program(state, GRAVITY), state, "highs-ipm", None, exact_limit=0)
        results = states.in_order([last for _, last in points], stop=True)
        for (s, _), r in zip(points, results):
            layer = edit.steps[s].component.voxel[2]
            if edit.steps[s].action == "place":
                layer += edit.offset[2]
            out.append(
                BuildStateCheck(
                    step=s, layer=layer, stable=r.stable, margin=r.margin, exact=r.exact
                )
            )
        if not all(r.stable for r in results):
            break
    return out
