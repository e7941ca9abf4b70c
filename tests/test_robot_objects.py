"""The paper's objects, end to end: generate -> voxelize -> label -> plan -> check -> run."""

from __future__ import annotations

import pytest

import t2a
from t2a.executors import validate_urscript


def _plan(prompt: str, part: str | None, direction: str | None = "+z") -> t2a.AssemblyPlan:
    mesh = t2a.normalize(t2a.generate(prompt))
    grid = t2a.voxelize(mesh, 0.1)
    faces = t2a.label_faces(grid)
    if part is None:
        assignment = t2a.assign(prompt, faces, mesh=mesh, grid=grid, method="heuristic")
    else:
        labels = tuple(
            r.label
            for r in faces.regions
            if r.reachable and part in r.parts and (direction is None or r.direction == direction)
        )
        assert labels, f"no {part} regions"
        assignment = t2a.Assignment(prompt=prompt, labels=labels, method="rule")
    return t2a.plan_assembly(grid, faces, assignment)


@pytest.fixture(scope="module")
def chair():
    plan = _plan("make me a chair", "seat")  # the paper's feedback: panels on the seat
    return plan, t2a.check_plan(plan)


@pytest.mark.slow
def test_chair_passes_and_its_program_validates(chair):
    plan, report = chair
    assert report.ok, report.summary()
    program = t2a.get_executor("urscript").execute(plan, None, report).program
    assert validate_urscript(program) == []
    assert program.count("rq_close_and_wait()") == len(plan.components)


@pytest.mark.slow
def test_chair_builds_in_simulation_within_5_mm(chair):
    plan, report = chair
    sim = t2a.get_executor("pybullet").execute(plan, None, report, settle=0.5)
    assert sim.ok, sim.message
    assert sim.stats["max_position_error"] < 0.005


@pytest.mark.slow
def test_shelf_passes():
    plan = _plan("build a shelf with two tiers", None)
    report = t2a.check_plan(plan)
    assert report.ok, report.summary()
