"""`t2a built` and `t2a disassemble`: a run's object on the plate, changed or taken apart.

`t2a built RUN` records that the run's current plan stands on the plate;
`t2a feedback RUN "..."` then also writes ``edit.script`` (`report_edit`
prints what changes), and `t2a disassemble RUN` writes ``disassembly.script``.
Exit codes as for `t2a run`: 0, 2 bad input, 3 when the robot check of the
edit or the disassembly fails (its script is written only with ``--force``).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from t2a.cli.design import EXIT_INFEASIBLE, _load, _locked

__all__ = ["add_parser", "report_edit"]


def add_parser(sub: Any) -> None:
    """Register `t2a built` and `t2a disassemble`."""
    built = sub.add_parser(
        "built",
        help="record that a run's current plan stands on the plate: later feedback writes "
        "edit.script, the steps from it to the new plan",
    )
    built.add_argument("folder", type=Path)
    built.add_argument("--json", action="store_true", help="print a machine-readable summary")
    built.set_defaults(func=cmd_built)

    dis = sub.add_parser(
        "disassemble",
        help="write disassembly.script: the built object (or the current plan) back into stock",
    )
    dis.add_argument("folder", type=Path)
    dis.add_argument(
        "--force", action="store_true", help="write disassembly.script even if infeasible"
    )
    dis.add_argument("--json", action="store_true", help="print a machine-readable summary")
    dis.set_defaults(func=cmd_disassemble)


def cmd_built(args: argparse.Namespace) -> int:
    """`t2a built DIR`."""
    with _locked(args.folder):
        design = _load(args.folder)
        plan = design.mark_built()
        design.save(args.folder)
    if args.json:
        print(json.dumps({"built_revision": design.built_revision, "folder": str(args.folder)}))
        return 0
    print(
        f"{design.prompt}: revision {design.built_revision} marked built "
        f"({len(plan.components)} components on the plate); `t2a feedback` now writes "
        f"edit.script, `t2a disassemble` disassembly.script"
    )
    return 0


def cmd_disassemble(args: argparse.Namespace) -> int:
    """`t2a disassemble DIR`."""
    with _locked(args.folder):
        design = _load(args.folder)
        edit, report = design.disassembly()
        design.save(args.folder, force_program=args.force)
    written = report.ok or args.force
    if args.json:
        print(json.dumps({**_counts(edit, report, written), "folder": str(args.folder)}, indent=2))
    else:
        which = "built object" if design.built is not None else "current plan (never marked built)"
        print(f"{design.prompt}: taking the {which} apart in {len(edit.steps)} steps")
        _print_steps(edit, report)
        _print_script(args.folder / "disassembly.script", written)
    return _exit(report, args.force, "disassembly")


def report_edit(design: Any, folder: Path, force: bool, as_json: bool) -> int:
    """Print the edit of a built run after feedback or undo; its exit code (3: infeasible).

    Says nothing (and returns 0) for a run never marked built.
    """
    if design.built is None:
        return 0
    edit, report = design.edit, design.edit_feasibility
    if as_json:
        return 0 if report is None or report.ok else EXIT_INFEASIBLE
    if edit is None:
        print("  edit: none, the current plan is the built one")
        return 0
    info = design.summary()["edit"]
    print(
        f"  edit from revision {design.built_revision}: {info['removed']} removed, "
        f"{info['added']} added, {info['kept']} kept, {info['moved']} moved out of the way "
        f"({info['steps']} steps, against {info['rebuild_steps']} to rebuild)"
    )
    if "time_saved" in info:
        print(
            f"  robot time: {info['edit_time']:.0f} s, {info['time_saved']:.0f} s less than "
            f"rebuilding ({info['rebuild_time']:.0f} s)"
        )
    _print_steps(edit, report)
    if report is None:
        print("  edit.script: not written (the run skipped the robot check)")
        return 0
    _print_script(folder / "edit.script", report.ok or force)
    return _exit(report, force, "edit")


def _counts(edit: Any, report: Any, written: bool) -> dict[str, Any]:
    return {
        "steps": len(edit.steps),
        "feasible": bool(report.ok),
        "time": round(report.total_time, 2),
        "operator_notes": list(edit.operator_notes),
        "script": written,
    }


def _print_steps(edit: Any, report: Any) -> None:
    from t2a.pipeline.edits import step_lines

    for k, line in enumerate(step_lines(edit), 1):
        print(f"    {k}. {line}")
    for note in edit.operator_notes:
        print(f"  operator: {note}")
    if report is not None:
        print(f"  robot: {report.summary().splitlines()[0]}")


def _print_script(path: Path, written: bool) -> None:
    if written:
        print(f"  wrote {path}")
    else:
        print(f"  {path.name}: not written (the robot check failed; --force writes it)")


def _exit(report: Any, force: bool, kind: str) -> int:
    if report.ok:
        return 0
    lines = "; ".join(line.strip().rstrip(":") for line in report.summary().splitlines()[:4])
    tail = "" if force else f" (no {kind}.script written; --force writes it anyway)"
    print(f"t2a: the robot cannot make this {kind}: {lines}{tail}", file=sys.stderr)
    return EXIT_INFEASIBLE
