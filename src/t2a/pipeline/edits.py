"""A built object in a `Design`: the edit from it to the current plan, and its disassembly.

After `Design.mark_built` the design remembers the plan that stands on the
plate (``design.built``, made at revision ``design.built_revision``). Each
`Design.feedback` or `Design.undo` that changes the plan then also makes
``design.edit``, `t2a.edit_plan` from the built plan to the new one, and, when
the robot check is on, ``design.edit_feasibility`` (`t2a.check_edit`). An edit
that cannot be made (`t2a.EditError`: the message names the blocking
components) leaves the design as it was before the request.
`Design.disassembly` takes the built object (or the current plan, if none was
marked built) back into stock.

`BuiltFiles` is what a run folder holds of this: ``built_plan.json``,
``edit.json`` (the `t2a.EditPlan`), ``edit_check.json`` (its
`t2a.FeasibilityReport`), ``edit.script`` (only when that check passed, or
forced), and the same three for ``disassembly``. Poses are in the build frame
(z up, x width, y depth, the front faces -y, objects stand on z = 0), metres.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from t2a.errors import EditError, PlanError, RunFolderError, T2AError
from t2a.models import AssemblyPlan, EditPlan
from t2a.models.feasibility import FeasibilityReport

if TYPE_CHECKING:
    from t2a.pipeline.design import Design

__all__ = [
    "BuiltFiles",
    "built_files",
    "disassemble",
    "edit_summary",
    "mark_built",
    "read_built",
    "revising",
    "step_lines",
    "update_edit",
]

#: The run-folder files of an edit or a disassembly, per kind: plan, check, program.
KIND_FILES = {
    kind: (f"{kind}.json", f"{kind}_check.json", f"{kind}.script")
    for kind in ("edit", "disassembly")
}
BUILT_PLAN = "built_plan.json"


def mark_built(design: Design) -> AssemblyPlan:
    """Record that ``design``'s current plan stands on the plate; return it.

    The edit of an earlier built plan and the disassembly are forgotten: the
    new built plan is where the next edit starts.

    Raises:
        T2AError: the design has no plan yet.
    """
    if design.plan is None or not design.plan.components:
        raise T2AError("this design has no plan to build yet; run the pipeline first")
    design.built = design.plan
    design.built_revision = design.assignment.revision
    design.edit = design.edit_feasibility = design.disassembled = None
    return design.plan


def update_edit(design: Design) -> None:
    """Make ``design.edit`` (and its check) from the built plan to the current one.

    Nothing is done for a design never marked built; the edit is None while the
    current plan is the built one, or when this raises. The check runs when ``options.check_robot``
    is on; its time is ``timings["edit"]`` (s).

    Raises:
        EditError: the built object cannot become the current plan; the message
            names the revisions and the blocking components (``blockers``).
        PlanError: the plans do not share a plate frame (another library or cell).
    """
    import t2a

    if design.built is None or design.plan is None:
        return
    start = time.perf_counter()
    design.edit = design.edit_feasibility = edit = None  # none while it cannot be made
    if design.plan is not design.built:
        try:
            edit = t2a.edit_plan(design.built, design.plan)
        except EditError as exc:
            raise EditError(_cannot(design, exc), exc.blockers) from exc
        except PlanError as exc:
            raise PlanError(_cannot(design, exc)) from exc
        if not edit.steps:
            edit = None
    design.edit = edit
    if edit is not None and design.options.check_robot:
        design.edit_feasibility = t2a.check_edit(edit, design.options.cell)
    design.timings["edit"] = time.perf_counter() - start


def _cannot(design: Design, exc: Exception) -> str:
    return (
        f"the object built at revision {design.built_revision} cannot be edited into "
        f"revision {design.assignment.revision}: {exc}. Nothing was changed; ask for "
        "another change, or clear the plate and `t2a built RUN` (design.mark_built()) "
        "after building this revision from scratch"
    )


@contextmanager
def revising(design: Design) -> Iterator[None]:
    """Run a revision of ``design`` (feedback, undo), then its edit; undo it all on failure.

    The history, plan, checks and edit are put back as they were when the
    revision or its edit raises, so a refused edit changes nothing.
    """
    import t2a

    saved = (
        t2a.History.from_dict(design.history.to_dict()),
        design.plan,
        design.stability,
        design.feasibility,
        design.simulation,
        design.edit,
        design.edit_feasibility,
    )
    try:
        yield
        update_edit(design)
    except BaseException:
        (
            design.history,
            design.plan,
            design.stability,
            design.feasibility,
            design.simulation,
            design.edit,
            design.edit_feasibility,
        ) = saved
        raise


def disassemble(design: Design) -> tuple[EditPlan, FeasibilityReport]:
    """The disassembly of the built plan (the current one if none was marked) and its check.

    Kept as ``design.disassembled`` so that the next save writes it.

    Raises:
        PlanError: there is no plan, or it has no components.
        EditError: a part's way out is blocked; ``blockers`` names it.
    """
    import t2a

    plan = design.built if design.built is not None else design.plan
    if plan is None:
        raise PlanError("this design has no plan yet: there is nothing to take apart")
    start = time.perf_counter()
    edit = t2a.disassembly_plan(plan)
    report = t2a.check_edit(edit, design.options.cell)
    design.timings["disassembly"] = time.perf_counter() - start
    design.disassembled = (edit, report)
    return design.disassembled


def edit_summary(design: Design) -> dict[str, Any] | None:
    """What the edit changes, JSON-ready; None when the design was never marked built.

    ``time_saved`` compares the edit with rebuilding the current plan from an
    empty plate: the motion durations (s) when both were checked, else the
    step counts (``steps_saved``).
    """
    if design.built is None:
        return None
    out: dict[str, Any] = {"built_revision": design.built_revision}
    edit, report = design.edit, design.edit_feasibility
    if edit is None:
        out["changes"] = "none: the current plan is the built one"
        return out
    rebuild = len(design.plan.components) if design.plan is not None else 0
    out.update(
        removed=len(edit.removals) - len(edit.moved),
        added=len(edit.placements) - len(edit.moved),
        kept=len(edit.kept),
        moved=len(edit.moved),
        steps=len(edit.steps),
        rebuild_steps=rebuild,
        steps_saved=rebuild - len(edit.steps),
        operator_notes=list(edit.operator_notes),
        feasible=None if report is None else bool(report.ok),
    )
    if report is not None and design.feasibility is not None:
        out["edit_time"] = round(report.total_time, 2)
        out["rebuild_time"] = round(design.feasibility.total_time, 2)
        out["time_saved"] = round(design.feasibility.total_time - report.total_time, 2)
    return out


def step_lines(edit: EditPlan) -> list[str]:
    """One line per step of ``edit``: what the robot does, and the operator's stops."""
    stacks = {0: "the S0 cube feeder", 1: "the S1 panel stack"}
    moved = {"remove": {i for i, _ in edit.moved}, "place": {j for _, j in edit.moved}}
    lines = []
    for s in edit.steps:
        c = s.component
        what = f"{c.kind} at voxel {tuple(c.voxel)}"
        if s.action == "remove":
            line = f"take the {what} off, onto {stacks[s.stack]} (slot {s.slot})"
            aside = " (it is in the way: it goes back on later)"
        else:
            line = f"put the {what} on, from {stacks[s.stack]} (slot {s.slot})"
            aside = " (back where it was)"
        if s.index in moved[s.action]:
            line += aside
        if s.operator is not None:
            line += f" (first the operator must {s.operator} the stack)"
        lines.append(line)
    return lines


@dataclass(frozen=True)
class BuiltFiles:
    """The built state of a run as files: the built plan, the edit, the disassembly.

    Attributes:
        built: the built plan, or None when the run was never marked built.
        built_revision: the revision it was planned at.
        edit, edit_check, edit_program: the edit to the current plan, its check
            (None when not checked) and its URScript (None when not written).
        disassembly, disassembly_check, disassembly_program: the same for taking
            the built object apart (None until `Design.disassembly`).
    """

    built: AssemblyPlan | None = None
    built_revision: int | None = None
    edit: EditPlan | None = None
    edit_check: FeasibilityReport | None = None
    edit_program: str | None = None
    disassembly: EditPlan | None = None
    disassembly_check: FeasibilityReport | None = None
    disassembly_program: str | None = None

    def design_json(self) -> dict[str, Any] | None:
        """The ``built`` entry of ``design.json`` (None: never marked built)."""
        if self.built is None:
            return None
        return {"revision": self.built_revision, "plan": BUILT_PLAN}

    def files(self) -> dict[str, bytes]:
        """File name -> bytes of every file of the built state."""
        from t2a.assembly.export import plan_json

        out: dict[str, bytes] = {}
        if self.built is not None:
            out[BUILT_PLAN] = plan_json(self.built, indent=1).encode("utf-8")
        for kind, edit, check, program in (
            ("edit", self.edit, self.edit_check, self.edit_program),
            ("disassembly", self.disassembly, self.disassembly_check, self.disassembly_program),
        ):
            plan_name, check_name, script_name = KIND_FILES[kind]
            if edit is not None:
                out[plan_name] = edit.model_dump_json().encode("utf-8")
            if check is not None:
                out[check_name] = check.model_dump_json().encode("utf-8")
            if program is not None:
                out[script_name] = program.encode("utf-8")
        return out


def built_files(design: Design, *, force_program: bool = False) -> BuiltFiles:
    """The built state of ``design`` with its programs (written as ``program.script`` is:
    when the check passed, or failed and ``force_program``)."""
    dis = design.disassembled or (None, None)
    return BuiltFiles(
        built=design.built,
        built_revision=design.built_revision,
        edit=design.edit,
        edit_check=design.edit_feasibility,
        edit_program=_program(design, design.edit, design.edit_feasibility, force_program),
        disassembly=dis[0],
        disassembly_check=dis[1],
        disassembly_program=_program(design, dis[0], dis[1], force_program),
    )


def _program(
    design: Design, edit: EditPlan | None, report: FeasibilityReport | None, force: bool
) -> str | None:
    from t2a.executors.urscript_edit import edit_program

    if edit is None or report is None or not (report.ok or force):
        return None
    comments = [f"prompt: {design.prompt}"]
    if edit.kind == "edit":
        comments.append(
            f"from the object built at revision {design.built_revision} to revision "
            f"{design.assignment.revision}: {design.assignment.feedback or 'the first plan'}"
        )
    return edit_program(edit, report, design.options.cell, comments=comments, force=force)


def read_built(design: Design, folder: Path, entry: Any) -> None:
    """Restore the built state saved in ``folder`` (``entry``: design.json's ``built``).

    A folder saved before t2a kept a built state has no entry: ``design.built``
    stays None.

    Raises:
        RunFolderError: the entry or one of its files is damaged.
    """
    from t2a.assembly.export import load_plan

    if entry is not None:
        revision = entry.get("revision") if isinstance(entry, dict) else None
        if not isinstance(revision, int) or isinstance(revision, bool) or revision < 0:
            raise RunFolderError(
                f"{folder}/design.json is damaged (built must name the revision it was built "
                f"at, got {str(entry)[:60]!r}); mark the run built again (`t2a built RUN`)"
            )
        design.built = load_plan(folder / BUILT_PLAN)
        design.built_revision = revision
    edit, check = (_read(folder / name, m) for name, m in zip(KIND_FILES["edit"], _MODELS))
    design.edit, design.edit_feasibility = edit, check
    plan, check = (_read(folder / name, m) for name, m in zip(KIND_FILES["disassembly"], _MODELS))
    design.disassembled = (plan, check) if plan is not None and check is not None else None


_MODELS = (EditPlan, FeasibilityReport)


def _read(path: Path, model: Any) -> Any:
    """The model in JSON file ``path``, or None when the file is absent."""
    if not path.exists():
        return None
    try:
        return model.model_validate_json(path.read_bytes())
    except ValueError as exc:
        first = str(exc).splitlines()[0][:120]
        raise RunFolderError(
            f"{path} is damaged ({first}); mark the run built again (`t2a built RUN`) or "
            "delete the file"
        ) from None
