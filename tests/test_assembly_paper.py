"""The paper's five objects, from prompt to plan: sound order, complete, checked."""

from __future__ import annotations

import warnings

import pytest

import t2a
from t2a.assembly import check_stability

PROMPTS = {
    "chair": "make me a chair",
    "bowl": "a wide bowl",
    "lamp": "assemble a lamp",
    "shelf": "build a shelf with two tiers",
    "table": "I want a round coffee table",
}


@pytest.fixture(scope="module", params=sorted(PROMPTS))
def design(request):
    prompt = PROMPTS[request.param]
    mesh = t2a.normalize(t2a.generate(prompt))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        grid = t2a.voxelize(mesh, 0.1)
    return prompt, grid, t2a.label_faces(grid)


def _faces(faces, labels):
    out = set()
    for label in labels:
        region = faces.region(label)
        out |= {(*map(int, f), region.direction) for f in region.faces}
    return out


@pytest.mark.parametrize("which", ["top", "all"])
def test_paper_object_plans_soundly_and_completely(design, which):
    prompt, grid, faces = design
    labels = (
        [r.label for r in faces.regions if r.label is not None and r.direction == "+z"]
        if which == "top"
        else faces.labels
    )
    assignment = t2a.Assignment(prompt=prompt, labels=tuple(labels), method="rule")
    plan = t2a.plan_assembly(grid, faces, assignment)
    found = t2a.verify_sequence(plan)
    if prompt == PROMPTS["lamp"] and which == "all":
        # the shade's lower ring hangs from the ring above it (nothing under it);
        # with panels on every face, the last of those cubes finds every way in
        # taken: verify says so, and only that
        for v in found:
            below = (v.component.voxel[0], v.component.voxel[1], v.component.voxel[2] - 1)
            assert v.code == "blocked" and v.component.kind == "structural"
            assert not grid.occupancy[below]
    else:
        assert found == []
    cubes = sorted(c.voxel for c in plan.components if c.kind == "structural")
    assert cubes == sorted(map(tuple, grid.indices.tolist()))
    panels = [(*c.voxel, c.face) for c in plan.components if c.kind == "panel"]
    assert len(panels) == len(set(panels)) and set(panels) == _faces(faces, labels)
    n = len(plan.components)
    assert plan.coordinates.shape == (n, 6) and plan.types.shape == (n,)
    report = check_stability(plan, sequence="none")
    assert report.message and report.margin >= 0


def test_paper_objects_stand_while_built_with_top_panels(design):
    prompt, grid, faces = design
    labels = [r.label for r in faces.regions if r.label is not None and r.direction == "+z"]
    plan = t2a.plan_assembly(
        grid, faces, t2a.Assignment(prompt=prompt, labels=tuple(labels), method="rule")
    )
    report = check_stability(plan)
    assert report.checks[-1].step == len(plan.components) - 1
    assert report.stable, report.message
