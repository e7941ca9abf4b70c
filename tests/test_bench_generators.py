"""The offline generator's coverage benchmark: its counts, its report and its sanity checks."""

from __future__ import annotations

import importlib
import json
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from t2a.generators import CATEGORIES, build_mesh

REPO = Path(__file__).resolve().parents[1]
GROUPS = {"furniture", "containers", "toys", "buildings", "letters", "outdoor", "other"}


@pytest.fixture(scope="module")
def bench():
    """benchmarks/bench_generators.py and its generator_sanity (scripts, not a package)."""
    folder = str(REPO / "benchmarks")
    sys.path.insert(0, folder)
    try:
        yield importlib.import_module("bench_generators")
    finally:
        sys.path.remove(folder)
        sys.modules.pop("bench_generators", None)
        sys.modules.pop("generator_sanity", None)


@pytest.fixture(scope="module")
def sanity(bench):
    return sys.modules["generator_sanity"]


def mesh_of(*boxes: tuple[tuple[float, float, float], tuple[float, float, float], str]) -> t2a.Mesh:
    """A mesh of named boxes, each given as (extents, centre, part name), metres."""
    parts = [trimesh.creation.box(size, trimesh.transformations.translation_matrix(at))
             for size, at, _ in boxes]  # fmt: skip
    joined = trimesh.util.concatenate(parts)
    face_part = np.repeat(np.arange(len(parts), dtype=np.int32), [len(p.faces) for p in parts])
    return t2a.Mesh(
        vertices=joined.vertices,
        faces=joined.faces,
        part_names=tuple(name for _, _, name in boxes),
        face_part=face_part,
    )


def failures(sanity, mesh: t2a.Mesh, family: str = "box", stated=None) -> list[str]:
    return sanity.sanity(mesh, read=family, expected=family, stated=stated or {})


def test_the_report_counts_built_sane_and_refused(bench):
    entries = [
        bench.Entry("Make me a chair", "chair", "furniture"),
        bench.Entry("a stool", "chair", "furniture"),  # built, but not the family expected
        bench.Entry("a flux capacitor", "chair", "furniture"),  # refused, unexpectedly
        bench.Entry("a mug", ("mug", "vase"), "containers"),
        bench.Entry("a teapot", None, "other"),
        bench.Entry("a table", None, "other"),  # built where a refusal was expected
    ]
    cases = bench.run_coverage(entries, seeds=2)
    assert len(cases) == 12
    total = bench.Tally.of(cases)
    assert (total.to_build, total.built, total.sane) == (8, 6, 4)
    assert (total.to_refuse, total.refused) == (4, 2)
    furniture = bench.Tally.of([c for c in cases if c.entry.group == "furniture"])
    assert (furniture.to_build, furniture.built, furniture.sane) == (6, 4, 2)

    report = bench.coverage_markdown(cases)
    assert "| furniture | 6 | 4 | 67 % | 2 | 50 % | 0 | 0 | 0 |" in report
    assert "| containers | 2 | 2 | 100 % | 2 | 100 % | 0 | 0 | 0 |" in report
    assert "| other | 0 | 0 | - | 0 | - | 4 | 2 | 2 |" in report
    assert "| **all** | 8 | 6 | 75 % | 4 | 67 % | 4 | 2 | 2 |" in report
    assert "missed (75 %)" in report
    by_family = report.split("### By family expected")[1].split("### Failures")[0]
    assert "| chair | 6 | 4 | 67 % | 2 | 50 % |\n" in by_family
    assert "| mug or vase | 2 | 2 | 100 % | 2 | 100 % |\n" in by_family
    failed = report.split("### Failures")[1].strip().splitlines()
    assert len(failed) == 3  # one line per request, both seeds on it
    assert any("'a stool' (seeds 0, 1" in f and "read as 'stool', expected 'chair'" in f
               for f in failed)  # fmt: skip
    assert any("'a flux capacitor'" in f and "refused: " in f for f in failed)
    assert any(
        "'a table'" in f and "built a table where a refusal is expected" in f for f in failed
    )
    assert "teapot" not in report.split("### Failures")[1]  # an expected refusal is a success


def test_a_family_not_known_yet_is_named_in_the_failure(bench):
    cases = bench.run_coverage([bench.Entry("a zorblat", "zorblat", "toys")])
    assert not cases[0].built
    assert "expected zorblat (not in CATEGORIES)" in bench.coverage_markdown(cases)


def test_the_request_list_covers_every_group_and_expected_refusals(bench):
    entries = bench.load_requests()
    assert len(entries) >= 100
    assert len({e.request for e in entries}) == len(entries)
    assert {e.group for e in entries} == GROUPS
    assert sum(e.family is None for e in entries) >= 10
    expected = {name for e in entries if e.family for name in bench.family_names(e.family)}
    assert expected <= set(CATEGORIES)  # a misspelt family would only ever fail
    assert len(expected) >= 0.8 * len(CATEGORIES)  # nearly every family is asked for


def test_a_builder_that_crashes_is_reported_not_fatal(bench, monkeypatch):
    def broken(request, *, seed):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr(bench, "build_mesh", broken)
    cases = bench.run_coverage([bench.Entry("a chair", "chair", "furniture")])
    assert not cases[0].built
    assert cases[0].failures == ("crashed: ZeroDivisionError: division by zero",)


def test_a_bad_request_file_names_the_entry(bench, tmp_path):
    path = tmp_path / "requests.json"
    path.write_text(json.dumps({"requests": [{"request": "a chair", "group": "furniture"}]}))
    with pytest.raises(ValueError, match=r"request 0 .*'family'"):
        bench.load_requests(path)


def test_the_command_line_writes_the_report(bench, tmp_path, monkeypatch, capsys):
    path = tmp_path / "requests.json"
    rows = [{"request": "a bowl", "family": "bowl", "group": "containers"}]
    path.write_text(json.dumps({"requests": rows}))
    out = tmp_path / "coverage.md"
    argv = ["bench_generators.py", "--coverage", "--requests", str(path), "--out", str(out)]
    monkeypatch.setattr(sys, "argv", argv)
    bench.main()
    assert out.read_text("utf-8") == capsys.readouterr().out
    assert "| containers | 1 | 1 | 100 % | 1 | 100 % | 0 | 0 | 0 |" in out.read_text()


def test_a_generated_chair_is_sane(sanity):
    assert failures(sanity, build_mesh("a chair"), "chair") == []


def test_a_floating_part_is_caught_and_named(sanity):
    lamp = mesh_of(
        ((0.3, 0.3, 0.02), (0, 0, 0.01), "base"),
        ((0.03, 0.03, 1.0), (0, 0, 0.52), "pole"),
        ((0.4, 0.4, 0.3), (0, 0, 1.3), "shade"),  # 13 cm above the pole's top
    )
    found = failures(sanity, lamp, "lamp")
    assert len(found) == 1
    assert found[0].startswith("one body: 2 separate pieces") and "shade" in found[0]


def test_a_3_m_mug_is_caught(sanity):
    mug = mesh_of(((0.08, 0.08, 3.0), (0, 0, 1.5), "body"))
    found = failures(sanity, mug, "mug")
    assert any(f.startswith("size: 3 m tall, outside") for f in found)
    assert any("a mug is under 0.3 m tall" in f for f in found)
    # stated, the everyday rule is the user's call, the generator's limits are not
    stated = failures(sanity, mug, "mug", {"height": 3.0})
    assert [f for f in stated if "LIMITS" in f] and not [f for f in stated if "under 0.3" in f]


def test_a_stated_size_not_built_is_caught(sanity):
    desk = mesh_of(((0.9, 0.6, 0.75), (0, 0, 0.375), "top"))
    assert failures(sanity, desk, "desk", {"width": 0.9, "height": 0.75}) == []
    assert failures(sanity, desk, "desk", {"width": 1.2}) == [
        "size: asked width 1.2 m, built 0.9 / 0.6 m"
    ]


def test_a_mesh_off_the_ground_is_caught(sanity):
    box = mesh_of(((0.4, 0.3, 0.2), (0, 0, 0.3), "box"))  # bottom at z = 0.2 m
    found = failures(sanity, box)
    assert found == ["ground: its lowest point is at z = 0.2 m (floats; it should stand on z = 0)"]


def test_an_object_that_tips_over_is_caught(sanity):
    crane = mesh_of(
        ((0.1, 0.1, 0.02), (0, 0, 0.01), "foot"),
        ((0.04, 0.04, 0.5), (0, 0, 0.27), "post"),
        ((1.0, 0.2, 0.2), (0.5, 0, 0.6), "arm"),  # overhangs +x far past the foot
    )
    found = failures(sanity, crane)
    assert len(found) == 1 and found[0].startswith("tipping: the centre of mass")


@settings(max_examples=25, deadline=None)
@given(
    size=st.tuples(*[st.floats(0.05, 2.0)] * 3),
    at=st.tuples(st.floats(-1, 1), st.floats(-1, 1)),
    lift=st.floats(0.005, 0.5),
)
def test_any_box_on_the_ground_stands_and_any_lifted_one_floats(sanity, size, at, lift):
    w, d, h = size
    shape = "test block"  # no family: the generator's size limits do not apply
    grounded = mesh_of((size, (at[0], at[1], h / 2), "block"))
    assert failures(sanity, grounded, shape) == []
    assert failures(sanity, grounded, shape, {"width": w, "depth": d, "height": h}) == []
    lifted = mesh_of((size, (at[0], at[1], h / 2 + lift), "block"))
    assert [f.split(":")[0] for f in failures(sanity, lifted, shape)] == ["ground"]
