"""The geometric judge of function, and the real-mesh corpus it judges."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import t2a
from t2a.errors import T2AError
from t2a.evaluation.judge import CATEGORY_NEEDS, UNJUDGED, judge, judge_design
from t2a.models import AssemblyPlan, Component, VoxelGrid
from t2a.models.directions import DIRECTIONS, NORMALS

REPO = Path(__file__).resolve().parents[1]
PITCH = 0.1


def grid_of(occ: np.ndarray) -> VoxelGrid:
    return VoxelGrid(occupancy=occ, origin=[0.0, 0.0, PITCH / 2], pitch=PITCH)


def exterior(occ: np.ndarray, direction: str) -> list[tuple[int, int, int]]:
    """Cubes whose face pointing ``direction`` has no cube next to it."""
    n = NORMALS[DIRECTIONS.index(direction)].astype(int)
    out = []
    for i, j, k in np.argwhere(occ):
        a, b, c = i + n[0], j + n[1], k + n[2]
        inside = 0 <= a < occ.shape[0] and 0 <= b < occ.shape[1] and 0 <= c < occ.shape[2]
        if not (inside and occ[a, b, c]):
            out.append((int(i), int(j), int(k)))
    return out


def plan_of(panels: list[tuple[tuple[int, int, int], str]]) -> AssemblyPlan:
    """A plan of just these panels (the judge reads only which faces they cover)."""
    return AssemblyPlan(
        components=tuple(
            Component(
                kind="panel",
                t=1,
                s=1,
                pose=np.zeros(6),
                approach=[0.0, 0.0, -1.0],
                voxel=voxel,
                face=face,
            )
            for voxel, face in panels
        )
    )


def table(nx: int = 6, ny: int = 4, nz: int = 5) -> np.ndarray:
    """A top one cube thick on four legs."""
    occ = np.zeros((nx, ny, nz), dtype=bool)
    occ[:, :, -1] = True
    for i in (0, nx - 1):
        for j in (0, ny - 1):
            occ[i, j, :] = True
    return occ


def top_faces(occ: np.ndarray) -> list[tuple[tuple[int, int, int], str]]:
    return [(v, "+z") for v in exterior(occ, "+z") if v[2] == occ.shape[2] - 1]


def test_a_table_with_panels_on_its_top_is_functional_and_one_without_is_not():
    occ = table()
    covered = judge(grid_of(occ), plan_of(top_faces(occ)), "table")
    assert covered.functional is True
    assert [n.name for n in covered.needs] == ["top"]
    assert covered.needs[0].faces == 24 and covered.needs[0].height == pytest.approx(0.5)
    bare = judge(grid_of(occ), plan_of([]), "table")
    assert bare.functional is False
    assert "top at 0.50 m: 0/24 faces covered" in bare.reason


def test_a_table_with_panels_on_its_legs_only_or_everywhere_is_not_functional():
    occ = table()
    legs = [(v, "+x") for v in exterior(occ, "+x") if v[2] < occ.shape[2] - 1]
    assert judge(grid_of(occ), plan_of(legs), "desk").functional is False
    everywhere = [(v, d) for d in DIRECTIONS for v in exterior(occ, d)]
    verdict = judge(grid_of(occ), plan_of(everywhere), "table")
    assert verdict.functional is False
    assert "panels are on no surface a table needs" in verdict.reason


@settings(max_examples=25, deadline=None)
@given(
    nx=st.integers(2, 7),
    ny=st.integers(2, 7),
    nz=st.integers(2, 6),
    share=st.floats(0.0, 1.0),
)
def test_a_table_is_functional_exactly_when_most_of_its_top_is_covered(nx, ny, nz, share):
    occ = table(nx, ny, nz)
    top = top_faces(occ)
    n = round(share * len(top))
    verdict = judge(grid_of(occ), plan_of(top[:n]), "table")
    assert verdict.needs[0].faces == nx * ny
    assert verdict.functional is (n / len(top) >= 0.6)


def bookcase() -> np.ndarray:
    """Sides, back, bottom, a board at k = 3, a top at k = 6; a divider splits the lower tier."""
    occ = np.zeros((7, 3, 7), dtype=bool)
    occ[0, :, :] = occ[-1, :, :] = True  # sides
    occ[:, -1, :] = True  # back
    occ[:, :, 0] = occ[:, :, 3] = occ[:, :, 6] = True  # bottom, board, top
    occ[3, :, 0:3] = True  # a divider in the lower tier
    return occ


def test_every_board_of_a_shelf_counts_boards_split_by_a_divider_too():
    occ = bookcase()
    up = exterior(occ, "+z")
    verdict = judge(grid_of(occ), plan_of([(v, "+z") for v in up]), "bookcase")
    boards = [n for n in verdict.needs if n.name == "board"]
    # the bottom is split in two by the divider; the board at k = 3 is one
    assert sorted(round(b.height, 2) for b in boards) == [0.1, 0.1, 0.4]
    assert verdict.functional is True
    assert verdict.reason == "panels cover the 3 boards, top"
    left_bottom = [(v, "+z") for v in up if not (v[2] == 0 and v[0] < 3)]
    missing = judge(grid_of(occ), plan_of(left_bottom), "shelf")
    assert missing.functional is False
    assert "board at 0.10 m: 0/" in missing.reason


def test_a_shelf_whose_cubes_show_no_board_is_judged_on_its_top_and_says_so():
    occ = np.ones((3, 3, 6), dtype=bool)
    verdict = judge(grid_of(occ), plan_of(top_faces(occ)), "shelf")
    assert verdict.functional is True
    assert verdict.reason == "panels cover the top (the cubes show no board under the top)"


def bin_(height: int = 4, n: int = 5) -> np.ndarray:
    occ = np.zeros((n, n, height), dtype=bool)
    occ[:, :, 0] = True
    occ[0, :, :] = occ[-1, :, :] = occ[:, 0, :] = occ[:, -1, :] = True
    return occ


def walls_outside(occ: np.ndarray) -> list[tuple[tuple[int, int, int], str]]:
    n = occ.shape[0]
    out = []
    for d, fixed in (("+x", (0, n - 1)), ("-x", (0, 0)), ("+y", (1, n - 1)), ("-y", (1, 0))):
        axis, value = fixed
        out += [(v, d) for v in exterior(occ, d) if v[axis] == value and v[2] >= 1]
    return out


def test_a_bin_needs_its_walls_and_a_bowl_its_walls_and_bottom():
    occ = bin_()
    walls = walls_outside(occ)
    assert judge(grid_of(occ), plan_of(walls), "bin").functional is True
    assert judge(grid_of(occ), plan_of([]), "bin").functional is False
    bowl = judge(grid_of(occ), plan_of(walls), "bowl")
    assert bowl.functional is False and "bottom at 0.10 m: 0/9 faces" in bowl.reason
    floor = [(v, "+z") for v in exterior(occ, "+z") if v[2] == 0]
    assert len(floor) == 9
    assert judge(grid_of(occ), plan_of(walls + floor), "bowl").functional is True


@settings(max_examples=25, deadline=None)
@given(height=st.integers(2, 6), n=st.integers(3, 8), share=st.floats(0.0, 1.0))
def test_a_bin_is_functional_exactly_when_most_of_its_walls_are_covered(height, n, share):
    occ = bin_(height, n)
    walls = walls_outside(occ)
    assert len(walls) == 4 * n * (height - 1)
    k = round(share * len(walls))
    verdict = judge(grid_of(occ), plan_of(walls[:k]), "trash can")
    assert verdict.needs[0].faces == len(walls)
    assert verdict.functional is (k / len(walls) >= 0.6)


def test_walls_covered_from_inside_count_too():
    occ = bin_()
    n = occ.shape[0]
    inner = []
    for d, axis, value in (("+x", 0, 0), ("-x", 0, n - 1), ("+y", 1, 0), ("-y", 1, n - 1)):
        inner += [(v, d) for v in exterior(occ, d) if v[axis] == value and v[2] >= 1]
    verdict = judge(grid_of(occ), plan_of(inner), "basket")
    assert verdict.functional is True
    assert verdict.needs[0].faces == len(inner)


def test_a_solid_block_is_no_container():
    occ = np.ones((4, 4, 3), dtype=bool)
    verdict = judge(grid_of(occ), plan_of(top_faces(occ)), "bin")
    assert verdict.functional is False
    assert verdict.reason.startswith("no walls: the cubes enclose no hollow")


def chair() -> np.ndarray:
    """A seat at k = 4 (of 10 layers) on legs, a back rising at j = 4 (+y side)."""
    occ = np.zeros((5, 5, 10), dtype=bool)
    occ[:, :, 4] = True
    for i in (0, 4):
        for j in (0, 4):
            occ[i, j, :4] = True
    occ[:, 4, 5:] = True
    return occ


def test_a_chair_needs_its_seat_and_the_front_of_its_backrest():
    occ = chair()
    seat = [(v, "+z") for v in exterior(occ, "+z") if v[2] == 4]
    back = [(v, "-y") for v in exterior(occ, "-y") if v[1] == 4 and v[2] >= 5]
    assert len(seat) == 20 and len(back) == 25
    verdict = judge(grid_of(occ), plan_of(seat + back), "chair")
    assert verdict.functional is True
    names = {n.name: n for n in verdict.needs}
    assert names["seat"].faces == 20
    assert names["seat"].height == pytest.approx(0.5)
    seat_only = judge(grid_of(occ), plan_of(seat), "sofa")
    assert seat_only.functional is False and "backrest" in seat_only.reason
    top_of_back = [(v, "+z") for v in exterior(occ, "+z") if v[2] == 9]
    assert judge(grid_of(occ), plan_of(top_of_back + back), "chair").functional is False


def test_unknown_and_unjudged_categories():
    occ = table()
    with pytest.raises(T2AError, match=r"knows no category 'spaceship'; use one of: .*table"):
        judge(grid_of(occ), plan_of([]), "spaceship")
    lamp = judge(grid_of(occ), plan_of([]), "Lamp")
    assert lamp.functional is None and "not judged" in lamp.reason


def test_judge_design_reads_a_finished_design():
    design = t2a.Design.from_prompt("a table", check_robot=False)
    verdict = judge_design(design, "table")
    assert verdict.functional is True
    assert verdict.panels == int((design.plan.types == 1).sum()) > 0
    assert verdict.as_dict()["needs"][0]["name"] == "top"


@pytest.fixture(scope="module")
def bench():
    """benchmarks/bench_real_meshes.py as a module (benchmarks are scripts, not a package)."""
    name = "bench_real_meshes"
    spec = importlib.util.spec_from_file_location(
        name, REPO / "benchmarks" / "bench_real_meshes.py"
    )
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # its dataclass resolves annotations through it
    try:
        spec.loader.exec_module(module)
        yield module
    finally:
        del sys.modules[name]


def test_the_corpus_manifest_names_real_meshes_the_judge_can_judge(bench):
    data = json.loads((REPO / "benchmarks" / "real_meshes.json").read_text("utf-8"))
    meshes = data["meshes"]
    assert len(meshes) >= 20
    assert len({m["category"] for m in meshes}) >= 8
    assert len({m["name"] for m in meshes}) == len(meshes)
    for m in meshes:
        assert m["category"] in CATEGORY_NEEDS and m["category"] not in UNJUDGED
        assert m["licence"] and m["package"] and m["distribution"] and m["files"]
        assert m["up"] in DIRECTIONS and m["height"] > 0
        assert m["prompt"].startswith("a ")
    assert bench.run_args({"up": "+y", "units": None}) == ["--up=+y"]
    assert bench.run_args({"up": "+z", "units": "cm"}) == ["--units=cm"]
    assert bench.run_args({"up": "+z", "units": "m"}) == []


def test_the_corpus_table_names_failing_runs_with_their_cause(bench):
    good = bench.Result(
        "a",
        "table",
        feasible=True,
        functional=True,
        seconds=3.0,
        stages={"check": 2.0, "plan": 0.5},
    )
    bad = bench.Result("b", "bin", feasible=False, functional=True, seconds=9.5, cause="reach")
    table = bench.markdown([good, bad])
    assert "| a | table | 0 | 0 | yes | yes | yes | 3.0 | check 2.0 |" in table
    assert "**1/2 (50 %)**" in table and "max 9.5" in table
    assert table.endswith("- b: reach")
    with pytest.raises(FileNotFoundError, match="pip install no-such-dist"):
        bench.package_file("t2a_no_such_package", "x.obj", "no-such-dist")
