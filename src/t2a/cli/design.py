"""`t2a run`, `feedback`, `undo`, `simulate`, `export`: the main job and the conversation."""

from __future__ import annotations

import argparse
import json
import sys
import time
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from t2a._files import write_atomic
from t2a._text import slug
from t2a.errors import T2AError

#: Exit code of `t2a run` when the plan is made but the robot cannot build it.
EXIT_INFEASIBLE = 3


class _Progress:
    """Stage progress on stderr: one updating line on a terminal, plain lines otherwise."""

    def __init__(self, quiet: bool) -> None:
        self.quiet = quiet
        self.tty = sys.stderr.isatty()
        self.start = 0.0

    def __call__(self, stage: str, event: str) -> None:
        if self.quiet:
            return
        from t2a.pipeline.design import STAGES

        n = STAGES.index(stage) + 1 if stage in STAGES else 0
        if event.startswith("long: "):
            self._clear()
            print(f"t2a: {stage} will be long: {event[6:]}", file=sys.stderr, flush=True)
            return
        if "/" in event:  # k of n parts of a long stage
            done, total = event.split("/")
            if self.tty:
                bar = "#" * n + "." * (len(STAGES) - n)
                line = f"\r[{bar}] {stage}: {done} of {total} build states checked..."
                print(line.ljust(60), end="", file=sys.stderr, flush=True)
            elif done == total or int(done) % max(1, int(total) // 4) == 0:
                print(f"t2a: {stage}: {done} of {total} build states checked", file=sys.stderr)
            return
        if event == "start":
            self.start = time.perf_counter()
            if self.tty:
                bar = "#" * n + "." * (len(STAGES) - n)
                print(f"\r[{bar}] {stage}...".ljust(60), end="", file=sys.stderr, flush=True)
            return
        took = time.perf_counter() - self.start
        if not self.tty:
            print(f"t2a: [{n}/{len(STAGES)}] {stage} {took:.2f} s", file=sys.stderr)

    def _clear(self) -> None:
        if self.tty:
            print("\r".ljust(61) + "\r", end="", file=sys.stderr, flush=True)

    def finish(self) -> None:
        """Clear the progress bar, so that what follows starts on a clean line."""
        if not self.quiet:
            self._clear()


#: ``t2a run`` flags whose help lists the installed backends: flag dest -> backend kind.
_BACKEND_FLAGS = {
    "generator": "generator",
    "renderer": "renderer",
    "assigner": "assigner",
    "vlm": "vlm",
}


def _installed(kind: str) -> str | None:
    """The names of the installed backends of ``kind``, plugins included; None if listing
    fails (a broken plugin must not break ``--help``)."""
    try:
        from t2a.plugins import list_backends

        names = [info.name for info in list_backends(kind)]
    except Exception:
        return None
    return ", ".join(names) or None


class _RunHelp(argparse.HelpFormatter):
    """Help of `t2a run`: the backend flags list what is installed.

    Listing loads every plugin, so it happens only when this help is shown,
    never when the parser is built (``t2a --help`` and every command stay fast).
    """

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = super()._get_help_string(action) or ""
        kind = _BACKEND_FLAGS.get(action.dest)
        if kind is None:
            return text
        names = _installed(kind)
        listed = f"installed: {names}" if names else "`t2a plugins` lists them"
        return f"{text} ({listed.replace('%', '%%')})"


def _key_values(flag: str, items: list[str] | None) -> dict[str, Any]:
    """``KEY=VALUE`` strings as a dict; a VALUE that parses as JSON (3, 0.5, true, null,
    "text", [1, 2]) is that value, any other is the string. A later KEY wins."""
    out: dict[str, Any] = {}
    for item in items or ():
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise T2AError(f"{flag} {item!r} is not KEY=VALUE; e.g. {flag} seed=3")
        try:
            out[key] = json.loads(text, parse_constant=_no_constant)
        except ValueError:
            out[key] = text
    return out


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a JSON number")  # NaN and Infinity stay strings


def add_parser(sub: Any) -> None:
    """Register the design commands."""
    run = sub.add_parser(
        "run", help="the main job: a sentence to a checked robot plan", formatter_class=_RunHelp
    )
    run.add_argument("prompt", help='what to build, e.g. "make me a chair"')
    run.add_argument("--mesh", type=Path, help="use this mesh file instead of generating")
    run.add_argument("--generator", default="parametric", help="generator of the mesh")
    run.add_argument(
        "--parts",
        type=Path,
        metavar="FILE",
        help="build this part program JSON file (a run's parts.json, or one written by hand): "
        "short for --generator file-parts --generator-option program=FILE",
    )
    run.add_argument(
        "--generator-option",
        action="append",
        metavar="KEY=VALUE",
        help="an option of the generator, repeatable (e.g. sections=64); VALUE is read as "
        "JSON when it parses (numbers, true, false), else as text",
    )
    run.add_argument("--seed", type=int, default=0)
    run.add_argument("--renderer", help="renderer of the shaded and labeled views")
    run.add_argument("--assigner", default="heuristic", help="who picks the panels")
    run.add_argument(
        "--assigner-option",
        action="append",
        metavar="KEY=VALUE",
        help="an option of the assigner, repeatable (e.g. seed=3 for random); VALUE as for "
        "--generator-option",
    )
    run.add_argument(
        "--vlm", help="VLM provider for --assigner vlm and --generator parts (default gemini)"
    )
    run.add_argument("--model", help="model name for the provider")
    run.add_argument("--pitch", type=float, help="cube edge in metres (default 0.10)")
    run.add_argument(
        "--cubes",
        type=int,
        help="cubes across the largest extent (default: as many as fit the cell, at most 10)",
    )
    run.add_argument("--height", type=float, help="real height in metres instead of --cubes")
    run.add_argument("--cell", type=Path, help="robot cell JSON (t2a.Cell)")
    run.add_argument("--up", help="up axis of --mesh if not its own (+y, +z, ...)")
    run.add_argument("--units", help="units of --mesh if not its own (m, cm, mm, inch)")
    run.add_argument("--no-check", action="store_true", help="skip the robot check")
    run.add_argument(
        "--loads",
        default="use",
        metavar="none|use|FILE",
        help="loads the finished structure must hold besides its weight: 'use' (default: "
        "by the function of its parts: a sitter on a seat, things on a table top or shelf "
        "boards, a vessel's contents), 'none', or a JSON file: a list of loads "
        '({"force": [0, 0, -500], "at": [0, 0, 0.5]} or {"force": [...], "labels": [2]}; '
        'N, m, build frame) or {"cases": [{"name": ..., "loads": [...]}]}',
    )
    run.add_argument(
        "--repair",
        action="store_true",
        help="when the robot cannot build the plan, apply the first repair that makes it "
        "feasible (move the structure on the plate, move or drop unreachable panels, "
        "scale down); without it the repairs that would work are only reported",
    )
    run.add_argument("--simulate", action="store_true", help="also run the pybullet executor")
    run.add_argument(
        "--force",
        action="store_true",
        help="write program.script even if infeasible, and write the run into a non-empty "
        "folder that is not a run folder (its files are kept)",
    )
    run.add_argument("--out", type=Path, help="run folder (default runs/<prompt>)")
    run.add_argument("--json", action="store_true", help="print a machine-readable summary")
    run.set_defaults(func=cmd_run)

    fb = sub.add_parser("feedback", help="revise the panels of a run in plain words")
    fb.add_argument("folder", type=Path)
    fb.add_argument("text", help='e.g. "I want panels only on the seat"')
    undo = sub.add_parser("undo", help="step a run back to its previous revision")
    undo.add_argument("folder", type=Path)
    for cmd in (fb, undo):
        cmd.add_argument("--json", action="store_true")
        cmd.add_argument("--force", action="store_true", help=_FORCE_EDIT)
    fb.set_defaults(func=cmd_feedback)
    undo.set_defaults(func=cmd_undo)

    sim = sub.add_parser("simulate", help="build a run's plan in the pybullet simulator")
    sim.add_argument("folder", type=Path)
    sim.add_argument("--gif", type=Path, help="also write an animation")
    sim.add_argument("--json", action="store_true")
    sim.set_defaults(func=cmd_simulate)

    exp = sub.add_parser("export", help="write one of a run's artefacts elsewhere")
    exp.add_argument("folder", type=Path)
    exp.add_argument("--format", required=True, choices=["urscript", "json", "csv", "glb"])
    exp.add_argument("--to", type=Path, help="destination file or folder (default: print it)")
    exp.add_argument("--force", action="store_true", help="export URScript of an infeasible plan")
    exp.set_defaults(func=cmd_export)


_FORCE_EDIT = "after `t2a built`: write edit.script even if the robot check of the edit fails"


def _report(design: Any, folder: Path, as_json: bool) -> None:
    summary = {**design.summary(), "folder": str(folder)}
    if as_json:
        print(json.dumps(summary, indent=2))
        return
    a = design.assignment
    print(f"{design.prompt}: {summary.get('cubes', 0)} cubes, {summary.get('panels', 0)} panels")
    if design.scale is not None:
        print(f"  scale: {design.scale.line()}")
    print(f"  panels on labels {list(a.labels)} ({', '.join(a.parts) or 'no parts'}) by {a.method}")
    if design.stability is not None:
        print(f"  stability: {design.stability.message}")
        for case in design.stability.load_cases:
            print(f"  load case: {case.message}")
        for note in design.stability.load_notes:
            print(f"  loads: {note}")
    if design.feasibility is not None:
        print(f"  robot: {design.feasibility.summary().splitlines()[0]}")
    print(f"  run folder: {folder} (open report.html)")


def _loads(value: str) -> Any:
    """``--loads``: 'use' or 'none' as they are, else the load cases of the file it names."""
    if value in ("use", "none"):
        return value
    from t2a.pipeline.use_loads import read_loads

    return read_loads(Path(value))  # before any stage runs: a bad file writes nothing


def _try_repairs(design: Any, apply: bool, quiet: bool) -> Any:
    """Check the repairs of an infeasible plan; with ``apply``, apply the first that works.

    Returns:
        The applied `t2a.pipeline.repair.Repair`, or None.
    """
    if design.feasible is not False:
        return None
    if not quiet:
        print("t2a: the robot cannot build the plan; checking repairs...", file=sys.stderr)
    if apply:
        return design.repair()
    design.repairs(budget=design.timings.get("check"))  # naming one costs at most ~a check
    return None


def _infeasible_exit(design: Any, force: bool, repaired: bool = False) -> int:
    if design.feasible is False:
        lines = design.feasibility.summary().splitlines()
        print(
            "t2a: the robot cannot build this plan: "
            + "; ".join(line.strip() for line in lines[:4])
            + ("" if force else " (no program.script written; --force writes it anyway)"),
            file=sys.stderr,
        )
        tried = [r for r in design.repair_log if not r.applied]
        works = [r for r in tried if r.feasible]
        if works:
            print(f"t2a: {works[0].line()} (--repair applies it)", file=sys.stderr)
        elif tried and not repaired:  # the search stopped at its budget (a check's time)
            names = "; ".join(f"{r.kind}: {r.failing} of {r.components} fail" for r in tried)
            print(
                f"t2a: no repair checked within {design.timings.get('check', 0):.0f} s saves "
                f"this plan (tried {names}); --repair tries every repair",
                file=sys.stderr,
            )
        elif tried:
            names = "; ".join(f"{r.kind}: {r.failing} of {r.components} fail" for r in tried)
            print(f"t2a: no repair saves this plan (tried {names})", file=sys.stderr)
        elif repaired:
            print(
                "t2a: no repair applies to this plan (none of: a better place on the plate, "
                "moving or dropping failing panels, fewer cubes across); change the cell "
                "(--cell) or the object",
                file=sys.stderr,
            )
        return EXIT_INFEASIBLE
    return 0


def cmd_run(args: argparse.Namespace) -> int:
    """`t2a run`."""
    from t2a.models import Cell
    from t2a.pipeline.design import Design
    from t2a.pipeline.runfolder import check_target

    folder = args.out or Path("runs") / slug(args.prompt)
    check_target(folder, force=args.force)  # before minutes of work, not after

    options: dict[str, Any] = {
        "seed": args.seed,
        "assigner": args.assigner,
        "cubes": args.cubes,
        "check_robot": not args.no_check,
        "loads": _loads(args.loads),
    }
    for key in ("renderer", "vlm", "model", "pitch", "height", "up", "units"):
        if getattr(args, key) is not None:
            options[key] = getattr(args, key)
    generator_options = _key_values("--generator-option", args.generator_option)
    if generator_options and args.mesh is not None:
        raise T2AError("--generator-option has no effect with --mesh: no generator runs")
    if args.parts is not None:
        if args.mesh is not None or args.generator not in ("parametric", "file-parts"):
            raise T2AError(
                "--parts builds a part program with the file-parts generator; drop --mesh "
                "and --generator, or drop --parts"
            )
        args.generator = "file-parts"
        generator_options["program"] = str(args.parts)
    if generator_options:
        options["generator_options"] = generator_options
    if args.assigner_option:
        options["assigner_options"] = _key_values("--assigner-option", args.assigner_option)
    if args.cell is not None:
        options["cell"] = Cell.from_file(args.cell)
    progress = _Progress(quiet=args.json)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            if args.mesh is not None:
                design = Design.from_mesh(args.mesh, args.prompt, progress=progress, **options)
            else:
                options["generator"] = args.generator
                design = Design.from_prompt(args.prompt, progress=progress, **options)
        finally:
            progress.finish()
    for w in caught:
        print(f"t2a: warning: {w.message}", file=sys.stderr)
    applied = _try_repairs(design, args.repair, args.json)
    design.save(folder, force_program=args.force, force=args.force)
    if args.simulate:
        _simulate(design, folder, None)
    _report(design, folder, args.json)
    if applied is not None and not args.json:
        print(applied.line())
    return _infeasible_exit(design, args.force, args.repair)


def _load(folder: Path) -> Any:
    from t2a.pipeline.design import Design

    return Design.load(folder)


def _waiting(holder: int | None) -> None:
    who = f"t2a process {holder}" if holder else "another t2a process"
    print(f"t2a: waiting for {who} to finish with this run folder...", file=sys.stderr)


@contextmanager
def _locked(folder: Path) -> Iterator[None]:
    """Hold the run folder for a read-change-write, so concurrent commands never lose one."""
    from t2a.pipeline.runlock import lock_run

    with lock_run(folder, on_wait=_waiting):
        yield


def cmd_feedback(args: argparse.Namespace) -> int:
    """`t2a feedback DIR TEXT` (on a built run also the edit: `t2a.cli.edits.report_edit`)."""
    from t2a.cli.edits import report_edit

    with _locked(args.folder):
        design = _load(args.folder)
        design.feedback(args.text)
        design.save(args.folder, force_program=args.force)
    _report(design, args.folder, args.json)
    return report_edit(design, args.folder, args.force, args.json)


def cmd_undo(args: argparse.Namespace) -> int:
    """`t2a undo DIR` (on a built run also the edit, as `cmd_feedback`)."""
    from t2a.cli.edits import report_edit

    with _locked(args.folder):
        design = _load(args.folder)
        design.undo()
        design.save(args.folder, force_program=args.force)
    _report(design, args.folder, args.json)
    return report_edit(design, args.folder, args.force, args.json)


def _simulate(design: Any, folder: Path, gif: Path | None) -> Any:
    from t2a.pipeline.simulate import simulate_design

    return simulate_design(design, folder, gif=gif)


def cmd_simulate(args: argparse.Namespace) -> int:
    """`t2a simulate DIR`."""
    with _locked(args.folder):
        design = _load(args.folder)
        result = _simulate(design, args.folder, args.gif)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        for key, value in result.items():
            if not isinstance(value, (list, dict)):
                print(f"{key}: {value}")
    return 0


_EXPORTS = {
    "urscript": "program.script",
    "json": "plan.json",
    "csv": "components.csv",
    "glb": "assembly.glb",
}


def cmd_export(args: argparse.Namespace) -> int:
    """`t2a export DIR --format F`."""
    name = _EXPORTS[args.format]
    source = args.folder / name
    if not (args.folder / "design.json").exists():
        raise T2AError(f"{args.folder} is not a run folder (no design.json); use `t2a run` first")
    if not source.exists():
        if args.format != "urscript":
            raise T2AError(f"{source} is missing; re-run the design")
        from t2a.pipeline.program import write_program

        with _locked(args.folder):
            design = _load(args.folder)
            if design.feasible is False and not args.force:
                raise T2AError(
                    "this plan failed the robot check, so it has no program.script; "
                    "use --force to export it anyway"
                )
            write_program(design, source, force=args.force)
    if args.to is None:
        if args.format == "glb":
            print(source)
        else:
            sys.stdout.write(source.read_text(encoding="utf-8"))
        return 0
    target = args.to / name if args.to.is_dir() else args.to
    try:
        write_atomic(target, source.read_bytes())
    except OSError as exc:
        raise T2AError(f"cannot write {target}: {exc.strerror}; choose another --to") from None
    print(target)
    return 0
