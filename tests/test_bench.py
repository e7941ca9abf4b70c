"""The assigner benchmark: manifests, functional agreement, and `t2a bench`."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import t2a
from t2a.cli import main
from t2a.evaluation.bench import markdown_table, run_bench, summarize
from t2a.evaluation.manifest import BenchObject, agreement, covered_parts, load_manifest

REPO = Path(__file__).resolve().parents[1]


def region(label, direction, z, parts=()):
    return t2a.FaceRegion(
        label=label,
        direction=direction,
        faces=[[0, 0, 0]],
        plane=z,
        area=0.01,
        centroid=[0.0, 0.0, z],
        parts=parts,
    )


FACES = t2a.LabeledFaces(
    regions=(
        region(1, "+z", 0.95, ("backrest",)),
        region(2, "+z", 0.5, ("seat", "leg")),
        region(3, "-y", 0.7, ("backrest",)),
        region(4, "+x", 0.2, ("leg",)),
    ),
    pitch=0.1,
    origin=[0, 0, 0.05],
    grid_shape=(5, 5, 10),
)
CHAIR = BenchObject(
    name="chair", prompt="a chair", acceptable=(("seat", "backrest"), ("seat",)), forbidden=("leg",)
)


def test_agreement_by_part_names():
    assert agreement((2,), FACES, CHAIR)
    assert agreement((2, 3), FACES, CHAIR)
    assert not agreement((3,), FACES, CHAIR)  # backrest alone is no acceptable set
    assert not agreement((2, 4), FACES, CHAIR)  # a leg is forbidden
    assert not agreement((), FACES, CHAIR)
    assert set(covered_parts((2, 3), FACES, CHAIR)) == {"seat", "backrest"}


def test_agreement_by_geometry_for_meshes_without_names():
    table = BenchObject(
        name="t",
        prompt="a table",
        acceptable=(("top",),),
        forbidden=("other",),
        parts={"top": {"direction": "+z", "min_height": 0.5}},
    )
    assert agreement((1,), FACES, table)
    assert agreement((1, 2), FACES, table)  # 0.5 m of a 1 m object is half its height
    assert not agreement((1, 4), FACES, table)  # a low side face is "other"
    shelf = BenchObject(
        name="s",
        prompt="a shelf",
        acceptable=(("board",),),
        parts={"board": {"direction": "+z"}},
        min_levels={"board": 2},
    )
    assert agreement((1, 2), FACES, shelf) and not agreement((1,), FACES, shelf)


def test_manifests_load_and_bad_ones_say_why(tmp_path):
    builtin = load_manifest()
    assert {"chair", "table", "lamp", "shelf", "trash can"} <= {o.name for o in builtin.objects}
    shared = load_manifest(REPO / "benchmarks" / "shared_meshes.json")
    assert all(shared.mesh_path(o).name.endswith((".obj", ".stl")) for o in shared.objects)
    bad = tmp_path / "m.json"
    bad.write_text(json.dumps({"objects": [{"name": "x", "prompt": "y"}]}))
    with pytest.raises(t2a.T2AError, match="acceptable"):
        load_manifest(bad)
    with pytest.raises(t2a.T2AError, match="cannot read"):
        load_manifest(tmp_path / "missing.json")


@pytest.mark.slow
def test_heuristic_beats_rule_beats_random_on_the_builtin_objects():
    results = run_bench(
        None, ("heuristic", "rule", "random"), workers=2, check_robot=False, image_size=256
    )
    assert not [r for r in results if r.error]
    s = summarize(results)
    assert s["heuristic"]["agreement"] > s["rule"]["agreement"] > s["random"]["agreement"]
    table = markdown_table(results)
    assert table.count("\n") == len(load_manifest().objects) + 2


@pytest.mark.slow
def test_workers_run_in_a_process_that_has_solved_a_stability_program():
    # HiGHS keeps a thread pool once it has solved; a forked worker of such a process hung
    # in its first solve (a notebook that made a design, then ran the benchmark).
    t2a.Design.from_prompt("a stool", cubes=5, check_robot=False, loads="none")
    results = run_bench(None, ("rule",), workers=2, check_robot=False, image_size=128)
    assert len(results) == len(load_manifest().objects) and not [r for r in results if r.error]


@pytest.mark.slow
def test_cli_bench_on_the_shared_meshes(shared_meshes, tmp_path, capsys):
    code = main(
        [
            "bench",
            "--manifest",
            str(REPO / "benchmarks" / "shared_meshes.json"),
            "--assigners",
            "heuristic,rule,vlm",
            "--workers",
            "1",
            "--out",
            str(tmp_path),
        ]
    )
    assert code == 0
    captured = capsys.readouterr()
    assert "skipped: vlm" in captured.out
    assert "bench [6/6]" in captured.err
    data = json.loads((tmp_path / "results.json").read_text())
    heuristic = [r for r in data["results"] if r["assigner"] == "heuristic"]
    assert all(r["agrees"] for r in heuristic), heuristic
    assert (tmp_path / "results.md").exists() and (tmp_path / "agreement.png").exists()
