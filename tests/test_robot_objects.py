"""The paper's objects, end to end: generate -> voxelize -> label -> plan -> check -> run."""

from __future__ import annotations

import numpy as np
import pytest

import t2a
from t2a.evaluation.paper import PAPER_BUILDS
from t2a.executors import validate_urscript
from t2a.robot import pose_to_matrix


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


def _design_and_check(name: str) -> dict:
    """One object through `t2a.Design` at the default cell (runs in a worker process)."""
    from t2a.executors import validate_urscript as validate

    prompt, feedback = PAPER_BUILDS[name]
    design = t2a.Design.from_prompt(prompt, image_size=64, check_robot=feedback is None)
    if feedback:
        design.feedback(feedback)
    report = design.feasibility or t2a.check_plan(design.plan)
    program = (
        t2a.get_executor("urscript").execute(design.plan, None, report).program if report.ok else ""
    )
    return {
        "ok": report.ok,
        "summary": report.summary(),
        "components": len(design.plan.components),
        "panels": sum(c.kind == "panel" for c in design.plan.components),
        "turns": sum(s.kind == "turn" for s in report.segments()),
        "problems": validate(program) if program else ["no program"],
        "picks": program.count("rq_close_and_wait()"),
    }


@pytest.fixture(scope="module")
def paper_objects() -> dict[str, dict]:
    """Every paper object checked, two at a time (the machine has two cores)."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        return dict(zip(PAPER_BUILDS, pool.map(_design_and_check, PAPER_BUILDS)))


@pytest.mark.slow
@pytest.mark.parametrize("name", list(PAPER_BUILDS))
def test_the_papers_objects_pass_the_check_and_their_programs_validate(paper_objects, name):
    got = paper_objects[name]
    assert got["ok"], got["summary"]
    assert got["panels"] > 0
    assert got["problems"] == []
    assert got["picks"] == got["components"]


@pytest.mark.slow
def test_panels_all_round_need_the_turntable(paper_objects):
    """Lamp shade and bin walls face every way: the far ones are turned towards the arm."""
    assert paper_objects["lamp"]["turns"] > 0
    assert paper_objects["trash can"]["turns"] > 0
    assert paper_objects["table"]["turns"] == 0  # a tabletop is reached from one side


@pytest.fixture(scope="module")
def chair_design():
    """The main job: the offline chair with the heuristic's panels (seat and backrest)."""
    return t2a.Design.from_prompt("Make me a chair", image_size=64)


@pytest.mark.slow
def test_backrest_panels_above_the_seat_need_an_off_centre_grasp(chair_design):
    """A vertical panel right above a horizontal surface: feasible only off centre."""
    d = chair_design
    assert d.feasible, d.feasibility.summary()
    report = d.feasibility
    moved = [c for c in report.components if c.grasp_shift != (0.0, 0.0)]
    assert moved, "no panel needed an off-centre grasp"
    lib = d.plan.library
    for c in moved:
        comp = d.plan.components[c.index]
        rot = pose_to_matrix(comp.pose)[:3, :3]
        assert abs(comp.approach[2]) < 1e-9  # on a vertical face
        assert (rot[:, :2] @ np.array(c.grasp_shift))[2] > 0  # moved up, away from the seat
        assert np.all(np.abs(c.grasp_shift) <= 0.3 * np.array(lib.panel_size) + 1e-12)
    # the same plan with the grasp kept centred fails exactly there
    centred = t2a.check_plan(d.plan, max_grasp_shift=0.0, max_grasp_tilt=0.0)
    failing = {i for i, _ in centred.failures()}
    assert failing and failing <= {c.index for c in moved}
    # the program carries the checked grasp: the payload's centre of gravity moves with it
    program = t2a.get_executor("urscript").execute(d.plan, None, report).program
    assert validate_urscript(program) == []
