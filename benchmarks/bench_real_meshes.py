"""Real meshes at the defaults: `t2a run` on each mesh of a corpus, judged for function.

Run: ``python benchmarks/bench_real_meshes.py [--only NAME] [--jobs N] [--repair]
[--markdown FILE] [--results FILE] [--out DIR]``. The corpus is
``benchmarks/real_meshes.json`` (see its ``about``): real meshes nobody in t2a
made, fetched from installed packages (``pip install -e ".[corpus]"``;
``pybullet_data`` comes with pybullet).

For each mesh, as a new user would: ``t2a run "<prompt>" --mesh FILE`` as a
subprocess at the defaults, plus only the ``--up``/``--units`` the file needs
(its ``up`` when not +z, its ``units`` when not metres), with a time limit per
run (default 120 s). Then the run folder is loaded (`t2a.Design.load`) and
judged by `t2a.evaluation.judge.judge_design` for the mesh's category, which
never reads part names. Per mesh: feasible (the robot check passed), functional
(the judge's verdict), both, the wall time of the run (s) and, when it fails,
the cause (the run's error or the judge's reason). A multi-file object is
joined into one STL file as its package places the pieces (``offset``).

Prints a markdown table; ``--markdown`` and ``--results`` also write it and a
JSON file of the results (with each run's stage times and chosen scale). Runs
go to ``--out`` (default: a temporary folder, removed at the end). ``--repair``
passes ``--repair`` to every run, to measure the repairs (that is not the
defaults).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field
from importlib.util import find_spec
from pathlib import Path
from typing import Any

MANIFEST = Path(__file__).with_name("real_meshes.json")
#: The issue's limit on one run, seconds.
TIME_LIMIT = 120.0
#: `t2a run`'s exit code for a plan the robot cannot build.
EXIT_INFEASIBLE = 3
_CLI = "import sys; from t2a.cli import main; sys.exit(main())"


@dataclass
class Result:
    """One corpus mesh through `t2a run` and the judge.

    Attributes:
        name: the mesh's name in the manifest.
        category: its object category.
        feasible: the robot check passed; None when the run made no plan.
        functional: the judge's verdict; None when there was nothing to judge.
        seconds: wall time of the run, seconds.
        cause: why it is not both feasible and functional (empty when it is).
        cubes, panels: the plan's counts.
        exit_code: `t2a run`'s exit code (None on a timeout).
        stages: seconds per finished stage of the run (and of the repair search).
        scale: the run summary's line on the scale it chose.
    """

    name: str
    category: str
    feasible: bool | None = None
    functional: bool | None = None
    seconds: float = 0.0
    cause: str = ""
    cubes: int = 0
    panels: int = 0
    exit_code: int | None = None
    stages: dict[str, float] = field(default_factory=dict)
    scale: str = ""

    @property
    def both(self) -> bool:
        """Feasible and functional."""
        return bool(self.feasible and self.functional)


def load_corpus(path: Path = MANIFEST) -> list[dict[str, Any]]:
    """The manifest's meshes; `SystemExit` naming the problem when it cannot be read."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise SystemExit(f"cannot read the corpus manifest {path}: {exc}") from None
    meshes: list[dict[str, Any]] = data["meshes"]
    return meshes


def package_file(package: str, relative: str, distribution: str) -> Path:
    """The file ``relative`` inside the installed ``package`` (namespace packages too)."""
    spec = find_spec(package)
    roots = list(spec.submodule_search_locations or ()) if spec else []
    for root in roots:
        path = Path(root) / relative
        if path.is_file():
            return path
    if not roots:
        raise FileNotFoundError(
            f"package {package} is not installed: pip install {distribution} "
            f"(or pip install -e '.[corpus]')"
        )
    raise FileNotFoundError(
        f"{relative} is not in the installed {package} ({', '.join(map(str, roots))}); "
        f"install the distribution that holds it: pip install {distribution}"
    )


def mesh_file(entry: dict[str, Any], folder: Path) -> Path:
    """The mesh file of a manifest entry; pieces of a multi-file object joined into one STL."""
    paths = [
        package_file(entry["package"], f["path"], entry["distribution"]) for f in entry["files"]
    ]
    if len(paths) == 1 and not entry["files"][0].get("offset"):
        return paths[0]
    import trimesh

    pieces = []
    for path, piece in zip(paths, entry["files"]):
        mesh = trimesh.load(path, force="mesh", process=False)
        mesh.apply_translation(piece.get("offset", (0.0, 0.0, 0.0)))
        pieces.append(mesh)
    joined = folder / f"{entry['name']}.stl"
    trimesh.util.concatenate(pieces).export(joined)
    return joined


def run_args(entry: dict[str, Any]) -> list[str]:
    """The `t2a run` options the file needs: its up axis when not +z, its units when not m."""
    args = []
    if entry.get("up", "+z") != "+z":
        args.append(f"--up={entry['up']}")
    if entry.get("units") not in (None, "m"):
        args.append(f"--units={entry['units']}")
    return args


def run_one(
    entry: dict[str, Any], folder: Path, limit: float, extra: tuple[str, ...] = ()
) -> Result:
    """`t2a run` on one mesh (with the options ``extra``), then the judge on its run folder."""
    result = Result(entry["name"], entry["category"])
    try:
        path = mesh_file(entry, folder)
    except (OSError, ValueError) as exc:
        result.cause = f"mesh not available: {exc}"
        return result
    out = folder / entry["name"]
    cmd = [sys.executable, "-c", _CLI, "run", entry["prompt"], "--mesh", str(path)]
    cmd += [*run_args(entry), *extra, "--out", str(out)]
    start = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=limit, check=False)
    except subprocess.TimeoutExpired as exc:
        result.seconds = time.perf_counter() - start
        err = _text(exc.stderr)
        result.stages = _stages(err)
        result.cause = f"timed out after {limit:g} s in the {_running(result.stages, err)} stage"
        return result
    result.seconds = time.perf_counter() - start
    result.exit_code = proc.returncode
    result.stages = _stages(proc.stderr)
    if proc.returncode not in (0, EXIT_INFEASIBLE):
        result.cause = "run failed: " + _last_line(proc.stderr)
        return result
    scale = re.search(r"^\s*scale: (.+)$", proc.stdout, flags=re.MULTILINE)
    result.scale = scale.group(1).strip() if scale else ""
    causes = [_infeasible_cause(proc.stderr)] if proc.returncode == EXIT_INFEASIBLE else []
    causes += _judge(result, out)
    result.cause = "; ".join(causes)
    return result


def _text(output: str | bytes | None) -> str:
    return output.decode(errors="replace") if isinstance(output, bytes) else output or ""


def _stages(stderr: str) -> dict[str, float]:
    """Seconds per finished stage, from `t2a run`'s progress lines
    (``t2a: [3/9] voxelize 1.20 s``)."""
    found = re.findall(r"^t2a: \[\d+/\d+\] (\w+) ([\d.]+) s$", stderr, flags=re.MULTILINE)
    return {stage: float(seconds) for stage, seconds in found}


def _running(done: dict[str, float], stderr: str) -> str:
    """The stage that was running: the one after the last finished one, or, after the
    robot check, the repair search or the save."""
    from t2a.pipeline.design import STAGES

    finished = [STAGES.index(s) for s in done if s in STAGES]
    nxt = max(finished, default=-1) + 1
    if nxt < len(STAGES):
        return STAGES[nxt]
    return "repair" if "checking repairs" in stderr else "save"


def _judge(result: Result, out: Path) -> list[str]:
    """Fill the counts and the verdict from the run folder ``out``; the causes of failure."""
    import warnings

    import t2a
    from t2a.evaluation.judge import judge_design

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        design = t2a.Design.load(out)
    result.feasible = design.feasible
    assert design.grid is not None and design.plan is not None
    result.cubes = design.grid.count
    result.panels = int((design.plan.types == 1).sum())
    if "repair" in design.timings:
        result.stages["repair"] = round(float(design.timings["repair"]), 2)
    verdict = judge_design(design, result.category)
    result.functional = verdict.functional
    return [] if verdict.functional else [f"not functional: {verdict.reason}"]


def _infeasible_cause(stderr: str) -> str:
    """The robot check's failure line, and what the repair search found."""
    lines = stderr.splitlines()
    failure = [line for line in lines if "cannot build this plan" in line]
    repairs = [line for line in lines if "--repair applies it" in line or "no repair" in line]
    found = [_last_line(failure[-1] if failure else stderr)]
    return "; ".join(found + [_last_line(line) for line in repairs[-1:]])


def _last_line(text: str, width: int = 300) -> str:
    lines = [line.strip() for line in text.strip().splitlines() if line.strip()]
    line = lines[-1] if lines else "(no message)"
    return line if len(line) <= width else line[: width - 1] + "…"


def _mark(value: bool | None) -> str:
    return {True: "yes", False: "**no**", None: "–"}[value]


def markdown(results: list[Result]) -> str:
    """The results as a markdown table, with a summary line and the failing causes."""
    lines = [
        "| mesh | category | cubes | panels | feasible | functional | both | time (s) "
        "| slowest stage (s) |",
        "|---|---|---:|---:|---|---|---|---:|---|",
    ]
    for r in results:
        slowest = max(r.stages.items(), key=lambda kv: kv[1], default=None)
        stage = f"{slowest[0]} {slowest[1]:.1f}" if slowest else ""
        lines.append(
            f"| {r.name} | {r.category} | {r.cubes} | {r.panels} | {_mark(r.feasible)} | "
            f"{_mark(r.functional)} | {_mark(r.both)} | {r.seconds:.1f} | {stage} |"
        )
    s = summary(results)
    n = s["meshes"]
    lines.append(
        f"| **{n} meshes** | {s['categories']} categories | | | **{s['feasible']}/{n}** | "
        f"**{s['functional']}/{n}** | **{s['both']}/{n} ({100 * s['both_share']:.0f} %)** | "
        f"max {s['max_seconds']:.1f} | |"
    )
    causes = [f"- {r.name}: {r.cause}" for r in results if not r.both]
    if causes:
        lines += ["", "Failing runs:", "", *causes]
    return "\n".join(lines)


def summary(results: list[Result]) -> dict[str, Any]:
    """Counts of feasible, functional and both; the longest run and runs over the limit."""
    n = len(results)
    both = sum(r.both for r in results)
    return {
        "meshes": n,
        "categories": len({r.category for r in results}),
        "feasible": sum(bool(r.feasible) for r in results),
        "functional": sum(bool(r.functional) for r in results),
        "both": both,
        "both_share": both / n if n else 0.0,
        "max_seconds": max((r.seconds for r in results), default=0.0),
        "over_limit": sum(r.seconds > TIME_LIMIT for r in results),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--manifest", type=Path, default=MANIFEST)
    parser.add_argument("--only", action="append", help="run only this mesh (repeatable)")
    parser.add_argument("--jobs", type=int, default=1, help="runs at a time (default 1)")
    parser.add_argument("--timeout", type=float, default=TIME_LIMIT, help="seconds per run")
    parser.add_argument("--markdown", type=Path, help="also write the table to this file")
    parser.add_argument("--results", type=Path, help="also write the results as JSON here")
    parser.add_argument("--out", type=Path, help="keep the run folders here")
    parser.add_argument(
        "--repair", action="store_true", help="pass --repair to every run (not the defaults)"
    )
    args = parser.parse_args(argv)
    corpus = load_corpus(args.manifest)
    load_start = os.getloadavg()[0]  # other work on the machine slows every run
    if args.only:
        unknown = set(args.only) - {e["name"] for e in corpus}
        if unknown:
            names = ", ".join(e["name"] for e in corpus)
            parser.error(f"no mesh called {', '.join(sorted(unknown))}; the corpus has {names}")
        corpus = [e for e in corpus if e["name"] in args.only]
    with tempfile.TemporaryDirectory(prefix="t2a-corpus-") as tmp:
        folder = args.out or Path(tmp)
        folder.mkdir(parents=True, exist_ok=True)

        def job(entry: dict[str, Any]) -> Result:
            r = run_one(entry, folder, args.timeout, ("--repair",) if args.repair else ())
            print(
                f"{r.name}: feasible {r.feasible}, functional {r.functional}, "
                f"{r.seconds:.1f} s {r.cause}",
                file=sys.stderr,
                flush=True,
            )
            return r

        with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
            results = list(pool.map(job, corpus))
    table = markdown(results)
    print(table)
    if args.markdown:
        args.markdown.write_text(table + "\n", encoding="utf-8")
    if args.results:
        data = {
            "results": [{**asdict(r), "both": r.both} for r in results],
            "summary": summary(results),
            "environment": {
                "python": platform.python_version(),
                "cpus": os.cpu_count(),
                "load_average_1min": {"start": load_start, "end": os.getloadavg()[0]},
                "jobs": args.jobs,
                "timeout": args.timeout,
                "repair": args.repair,
            },
        }
        args.results.write_text(json.dumps(data, indent=2) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
