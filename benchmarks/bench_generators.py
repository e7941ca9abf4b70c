"""Benchmark: the generators' speed against their nearest peers, and the offline coverage.

Run as a script. Two modes:

``python benchmarks/bench_generators.py`` (speed, the default). Both sides of
each ratio run in this one process, alternating, best of a few repeats.

- ``load_mesh`` (flattening a scene, keeping group names, checking values)
  against plain ``trimesh.load(path, force="mesh", process=False)``, on the
  shared real meshes and a 20-node GLB scene. Ratio = t2a / trimesh.
- ``build_mesh`` for the paper's prompts (reading the request and building
  the parts), against ``trimesh.creation`` making and concatenating the same
  number of primitives (boxes and 32-sided cylinders). Ratio = t2a / trimesh.

``python benchmarks/bench_generators.py --coverage [--seeds N] [--requests FILE]
[--out FILE]`` (coverage). Every request of ``benchmarks/generator_requests.json``
(everyday requests as a new user phrases them, each with the family expected,
or null when a refusal is expected, and its group) goes through `build_mesh`
with seeds 0 to N - 1 (default 1: seed 0), in this one process. A built object
is checked by `generator_sanity.sanity` (family, real size, one body, on the
ground, not tipping). Prints Markdown: per group and overall the share built
(target: at least 90 %), the share sane among those built, the refusals expected
and the ones built instead; then every failure with its reason (the
`t2a.PromptError` message, or the sanity check that failed). ``--out`` also
writes it to a file. The families are read from `t2a.generators.CATEGORIES`
at run time: a request for a family not (yet) there counts as a failure.
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh
from generator_sanity import family_names, sanity

from t2a.errors import PromptError, T2AWarning
from t2a.generators import CATEGORIES, build_mesh, load_mesh, read_request

PAPER = [
    "Make me a chair",
    "A wide bowl",
    "Assemble a lamp",
    "Build a shelf with two tiers",
    "I want a round coffee table",
    "a table",
    "a trash can",
    "a stool",
]
SHARED = Path(__file__).resolve().parents[2] / "shared" / "meshes"
REQUESTS = Path(__file__).resolve().parent / "generator_requests.json"

#: Share of the requests to build that the offline generator should build.
TARGET_BUILT = 0.90


def best(fn: Callable[[], object], repeats: int) -> float:
    """Fastest of ``repeats`` runs, seconds."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def scene_file(folder: Path) -> Path:
    """A GLB scene of 20 transformed nodes (boxes and cylinders)."""
    rng = np.random.default_rng(0)
    scene = trimesh.Scene()
    for i in range(20):
        geom = (
            trimesh.creation.box((0.1, 0.2, 0.3)) if i % 2 else trimesh.creation.cylinder(0.05, 0.4)
        )
        pose = trimesh.transformations.random_rotation_matrix(rng.random(3))
        pose[:3, 3] = rng.random(3)
        scene.add_geometry(geom, node_name=f"Node_{i:02d}.001", transform=pose)
    path = folder / "scene.glb"
    scene.export(path)
    return path


def peer_primitives(n_box: int, n_round: int) -> trimesh.Trimesh:
    parts = [trimesh.creation.box((0.1, 0.1, 0.1)) for _ in range(n_box)]
    parts += [trimesh.creation.cylinder(0.05, 0.3, sections=32) for _ in range(n_round)]
    return trimesh.util.concatenate(parts)


def speed(repeats: int) -> None:
    """Print the speed tables (milliseconds, best of ``repeats``)."""
    print(f"load_mesh vs trimesh.load (ms, best of {repeats})")
    with tempfile.TemporaryDirectory() as tmp:
        files = (
            sorted(SHARED.glob("*.obj")) + sorted(SHARED.glob("*.stl")) if SHARED.is_dir() else []
        )
        files.append(scene_file(Path(tmp)))
        for path in files:
            ours = best(lambda p=path: load_mesh(p), repeats)
            peer = best(lambda p=path: trimesh.load(str(p), force="mesh", process=False), repeats)
            print(f"  {path.name:24} t2a {ours * 1e3:8.2f}  trimesh {peer * 1e3:8.2f}  "
                  f"ratio {ours / peer:5.2f}")  # fmt: skip
    print("build_mesh vs trimesh.creation of as many primitives (ms)")
    for prompt in PAPER:
        mesh = build_mesh(prompt)
        faces = len(mesh.faces)
        n_round = faces // 128
        n_box = max(1, (faces - 128 * n_round) // 12)
        ours = best(lambda p=prompt: build_mesh(p), repeats)
        peer = best(lambda b=n_box, r=n_round: peer_primitives(b, r), repeats)
        print(f"  {prompt:30} {faces:5d} faces  t2a {ours * 1e3:7.2f}  trimesh {peer * 1e3:7.2f}  "
              f"ratio {ours / peer:5.2f}")  # fmt: skip


@dataclass(frozen=True)
class Entry:
    """One request of the list.

    Attributes:
        request: the text, as a user types it.
        family: the family expected (several: any of them), or None when a
            refusal is expected.
        group: the table row it counts in (furniture, containers, ...).
    """

    request: str
    family: str | tuple[str, ...] | None
    group: str


@dataclass(frozen=True)
class Case:
    """What one request did with one seed.

    Attributes:
        entry: the request.
        seed: the seed it was built with.
        built: `build_mesh` returned a mesh.
        failures: why it is not a success: the refusal, a sanity check that
            failed, or a build where a refusal was expected (empty: success).
        seconds: the time `build_mesh` took (reading included).
    """

    entry: Entry
    seed: int
    built: bool
    failures: tuple[str, ...]
    seconds: float


def load_requests(path: Path = REQUESTS) -> list[Entry]:
    """The entries of a request file (see ``generator_requests.json``'s ``about``).

    Raises:
        ValueError: an entry lacks a key or has a wrong type; the message names it.
    """
    data = json.loads(Path(path).read_text("utf-8"))
    entries = []
    for i, item in enumerate(data["requests"]):
        family = item.get("family")
        if isinstance(family, list):
            family = tuple(family)
        ok = (
            isinstance(item.get("request"), str)
            and isinstance(item.get("group"), str)
            and "family" in item
            and (family is None or isinstance(family, (str, tuple)))
        )
        if not ok:
            raise ValueError(
                f"{path}: request {i} ({item!r}) needs 'request' (text), 'group' (text) and "
                "'family' (a family name, a list of them, or null for an expected refusal)"
            )
        entries.append(Entry(item["request"], family, item["group"]))
    return entries


def run_case(entry: Entry, seed: int) -> Case:
    """Build one request with one seed and check what comes out."""
    t0 = time.perf_counter()
    try:
        with warnings.catch_warnings():
            # respelt names and ignored parts are no failure here
            warnings.simplefilter("ignore", T2AWarning)
            request = read_request(entry.request)
            mesh = build_mesh(request, seed=seed)
    except PromptError as error:
        refusal = () if entry.family is None else (f"refused: {_first_sentence(str(error))}",)
        return Case(entry, seed, False, refusal, time.perf_counter() - t0)
    except Exception as error:  # a builder that crashes is a finding, not the end of the run
        failure = f"crashed: {type(error).__name__}: {error}"
        return Case(entry, seed, False, (failure,), time.perf_counter() - t0)
    seconds = time.perf_counter() - t0
    if entry.family is None:
        failures = [f"built a {request.category} where a refusal is expected"]
    else:
        failures = sanity(mesh, read=request.category, expected=entry.family, stated=request.sizes)
    return Case(entry, seed, True, tuple(failures), seconds)


def _first_sentence(text: str) -> str:
    """The message up to its first full stop (a refusal goes on to list every family)."""
    end = text.find(". ")
    return text if end < 0 else text[: end + 1]


def run_coverage(entries: Sequence[Entry], seeds: int = 1) -> list[Case]:
    """Every entry with seeds 0 to ``seeds`` - 1, in order."""
    return [run_case(entry, seed) for entry in entries for seed in range(seeds)]


@dataclass(frozen=True)
class Tally:
    """Counts over some cases (one case = one request with one seed).

    Attributes:
        cases: all of them.
        to_build: cases whose request names a family.
        built: of those, the ones `build_mesh` built.
        sane: of those built, the ones that passed every sanity check.
        to_refuse: cases whose request should be refused.
        refused: of those, the ones refused with a `t2a.PromptError`.
        built_instead: of those, the ones built all the same.
    """

    cases: int
    to_build: int
    built: int
    sane: int
    to_refuse: int
    refused: int
    built_instead: int

    @classmethod
    def of(cls, cases: Sequence[Case]) -> Tally:
        build = [c for c in cases if c.entry.family is not None]
        refuse = [c for c in cases if c.entry.family is None]
        return cls(
            cases=len(cases),
            to_build=len(build),
            built=sum(c.built for c in build),
            sane=sum(c.built and not c.failures for c in build),
            to_refuse=len(refuse),
            refused=sum(not c.built and not c.failures for c in refuse),
            built_instead=sum(c.built for c in refuse),
        )

    def row(self, name: str, *, refusals: bool = True) -> str:
        """One Markdown table row (``refusals``: with the three refusal columns)."""
        built, sane = _share(self.built, self.to_build), _share(self.sane, self.built)
        row = f"| {name} | {self.to_build} | {self.built} | {built} | {self.sane} | {sane} |"
        if refusals:
            row += f" {self.to_refuse} | {self.refused} | {self.built_instead} |"
        return row


def _share(part: int, whole: int) -> str:
    return f"{100 * part / whole:.0f} %" if whole else "-"


def _header(name: str, *, refusals: bool = True) -> str:
    """The head of a table of `Tally.row` rows."""
    head = f"| {name} | to build | built | built % | sane | sane % of built |"
    rule = "| --- |" + " ---: |" * 5
    if refusals:
        head += " to refuse | refused | built instead |"
        rule += " ---: |" * 3
    return f"{head}\n{rule}"


def _family_name(family: str | tuple[str, ...]) -> str:
    return " or ".join(family_names(family))


def coverage_markdown(cases: Sequence[Case]) -> str:
    """The coverage report: a table per group and overall, one per family expected,
    then every failure."""
    groups = list(dict.fromkeys(c.entry.group for c in cases))
    seeds = sorted({c.seed for c in cases})
    total = Tally.of(cases)
    lines = [
        "## Offline generator coverage",
        "",
        f"{len({c.entry for c in cases})} requests × {len(seeds)} seed(s) "
        f"({', '.join(map(str, seeds))}); {len(CATEGORIES)} families known; "
        f"mean build {1e3 * sum(c.seconds for c in cases) / max(1, len(cases)):.1f} ms.",
        "",
        _header("group"),
    ]
    lines += [Tally.of([c for c in cases if c.entry.group == g]).row(g) for g in groups]
    lines.append(total.row("**all**"))
    met = total.to_build and total.built >= TARGET_BUILT * total.to_build
    lines += [
        "",
        f"Target: at least {100 * TARGET_BUILT:.0f} % built: {'met' if met else 'missed'} "
        f"({_share(total.built, total.to_build)}).",
        "",
        "### By family expected",
        "",
        _header("family", refusals=False),
    ]
    by_family: dict[str, list[Case]] = {}
    for case in cases:
        if case.entry.family is not None:
            by_family.setdefault(_family_name(case.entry.family), []).append(case)
    order = {name: i for i, name in enumerate(CATEGORIES)}
    for name in sorted(by_family, key=lambda n: (order.get(n, len(order)), n)):
        lines.append(Tally.of(by_family[name]).row(name, refusals=False))
    lines += ["", "### Failures", ""]
    failed: dict[tuple[Entry, tuple[str, ...]], list[int]] = {}
    for case in cases:
        if case.failures:
            failed.setdefault((case.entry, case.failures), []).append(case.seed)
    lines += [_failure_line(e, f, s) for (e, f), s in failed.items()] or ["None."]
    return "\n".join(lines) + "\n"


def _failure_line(entry: Entry, failures: tuple[str, ...], seeds: list[int]) -> str:
    """One failure, for every seed that failed the same way."""
    family = entry.family
    if family is None:
        expected = "a refusal"
    else:
        unknown = [n for n in family_names(family) if n not in CATEGORIES]
        expected = _family_name(family) + (" (not in CATEGORIES)" if unknown else "")
    reasons = "; ".join(" ".join(f.split()) for f in failures)
    seed = f"seed{'s' if len(seeds) > 1 else ''} {', '.join(map(str, seeds))}"
    return f"- {entry.group}: {entry.request!r} ({seed}, expected {expected}): {reasons}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="speed: repeats per timing")
    parser.add_argument("--coverage", action="store_true", help="run the coverage report")
    parser.add_argument("--seeds", type=int, default=1, help="coverage: seeds 0 to N - 1")
    parser.add_argument("--requests", type=Path, default=REQUESTS, help="coverage: request file")
    parser.add_argument("--out", type=Path, help="coverage: also write the Markdown here")
    args = parser.parse_args()
    if not args.coverage:
        speed(args.repeats)
        return
    if args.seeds < 1:
        parser.error(f"--seeds must be at least 1, got {args.seeds}")
    report = coverage_markdown(run_coverage(load_requests(args.requests), args.seeds))
    print(report, end="")
    if args.out:
        args.out.write_text(report, "utf-8")


if __name__ == "__main__":
    main()
