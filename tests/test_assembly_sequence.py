"""plan_assembly and verify_sequence: poses, a sound order, and what a bad order shows."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from scipy import ndimage
from scipy.spatial.transform import Rotation

import t2a
from assembly_fixtures import assign, cantilever, chair, faces_of, grid_of, labels_facing, shelf
from t2a.models import DIRECTIONS, NORMALS


def plan_of(occ, *directions, **kwargs):
    grid = grid_of(occ)
    faces = faces_of(grid)
    assignment = assign(faces, labels_facing(faces, *directions))
    return grid, faces, assignment, t2a.plan_assembly(grid, faces, assignment, **kwargs)


def face_set(faces, labels):
    out = set()
    for label in labels:
        region = faces.region(label)
        out |= {(*map(int, f), region.direction) for f in region.faces}
    return out


def check_complete(grid, faces, assignment, plan):
    cubes = [c.voxel for c in plan.components if c.kind == "structural"]
    panels = [(*c.voxel, c.face) for c in plan.components if c.kind == "panel"]
    assert sorted(cubes) == sorted(map(tuple, grid.indices.tolist()))
    assert len(panels) == len(set(panels))
    assert set(panels) == face_set(faces, assignment.labels)
    n = len(plan.components)
    assert plan.coordinates.shape == (n, 6) and plan.types.shape == (n,)
    assert (plan.types == plan.sources).all()


@pytest.mark.parametrize("occ", [shelf(), chair(), cantilever(4)], ids=["shelf", "chair", "arm"])
def test_every_cube_and_assigned_face_once_in_a_sound_order(occ):
    grid, faces, assignment, plan = plan_of(occ, "+z", "+x", "-y")
    check_complete(grid, faces, assignment, plan)
    assert t2a.verify_sequence(plan) == []


def test_cube_poses_sit_at_voxel_centres_on_the_plate():
    grid, _, _, plan = plan_of(chair(), "+z")
    cubes = [c for c in plan.components if c.kind == "structural"]
    for c in cubes:
        np.testing.assert_allclose(c.pose[:3], grid.centers(np.array([c.voxel]))[0])
        assert (c.pose[3:] == 0).all() and c.approach.tolist() == [0, 0, -1]
        assert c.t == 0 and c.s == 0 and c.face is None
    bottom = min(c.pose[2] for c in cubes) - grid.pitch / 2
    assert bottom == pytest.approx(0.0, abs=1e-12)


def test_plan_rests_a_floating_grid_on_the_plate():
    grid = grid_of(chair())
    high = t2a.VoxelGrid(
        occupancy=grid.occupancy, origin=grid.origin + np.array([0, 0, 0.37]), pitch=0.1
    )
    faces = faces_of(high)
    plan = t2a.plan_assembly(high, faces, assign(faces, ()))
    assert plan.coordinates[:, 2].min() == pytest.approx(0.05)


@pytest.mark.parametrize("d", range(6))
def test_panel_frame_z_is_the_outward_normal_and_sits_half_a_thickness_out(d):
    occ = np.ones((1, 1, 1), bool)
    grid = grid_of(occ)
    faces = faces_of(grid, label_down=True)
    name = DIRECTIONS[d]
    assignment = assign(faces, labels_facing(faces, name))
    plan = t2a.plan_assembly(grid, faces, assignment)
    (panel,) = [c for c in plan.components if c.kind == "panel"]
    lib = plan.library
    rot = Rotation.from_rotvec(np.array(panel.pose[3:])).as_matrix()
    np.testing.assert_allclose(rot[:, 2], NORMALS[d], atol=1e-12)
    if name in ("+z", "-z"):
        np.testing.assert_allclose(rot[:, 0], [1, 0, 0], atol=1e-12)
    else:
        np.testing.assert_allclose(rot[:, 1], [0, 0, 1], atol=1e-12)
    centre = grid.centers()[0] + NORMALS[d] * (grid.pitch + lib.panel_thickness) / 2
    np.testing.assert_allclose(panel.pose[:3], centre)
    want = [0, 0, -1] if name == "+z" else (-NORMALS[d]).tolist()
    np.testing.assert_allclose(panel.approach, want)
    assert panel.t == 1 and panel.s == 1 and panel.face == name and panel.label is not None


def test_layers_go_bottom_to_top_and_groups_stay_together():
    _, _, _, plan = plan_of(chair(), "+z")
    cubes = [c for c in plan.components if c.kind == "structural"]
    layers = [c.voxel[2] for c in cubes]
    assert layers == sorted(layers)
    # the four legs of layer 0 are four groups: each leg's cubes are consecutive per layer
    first = [c.voxel[:2] for c in cubes if c.voxel[2] == 0]
    assert len(set(first)) == 4


def test_each_panel_follows_its_cube():
    _, _, _, plan = plan_of(chair(), "+z", "-y")
    seen = set()
    for c in plan.components:
        if c.kind == "structural":
            seen.add(c.voxel)
        else:
            assert c.voxel in seen


def test_lower_shelf_panels_go_on_before_the_tier_above_blocks_them():
    occ = shelf(tiers=2, gap=1)  # a 10 cm gap, less than the 15 cm safe height
    *_, plan = plan_of(occ, "+z")
    lower = 1
    upper_cube_steps = [
        i for i, c in enumerate(plan.components) if c.kind == "structural" and c.voxel[2] == 3
    ]
    lower_panel_steps = [
        i
        for i, c in enumerate(plan.components)
        if c.kind == "panel" and c.voxel[2] == lower and 0 < c.voxel[0] < 3
    ]
    assert lower_panel_steps and max(lower_panel_steps) < min(upper_cube_steps)
    assert t2a.verify_sequence(plan) == []


def test_verify_names_a_blocked_panel_approach():
    _, _, _, plan = plan_of(shelf(tiers=2, gap=1), "+z")
    comps = list(plan.components)
    lower = [c for c in comps if c.kind == "panel" and c.voxel[2] == 1]
    late = plan.model_copy(
        update={"components": tuple([c for c in comps if c not in lower] + lower)}
    )
    found = t2a.verify_sequence(late)
    assert found and {v.code for v in found} == {"blocked"}
    assert all(v.component.kind == "panel" and v.component.voxel[2] == 1 for v in found)
    assert "cube at voxel" in found[0].message and "placed at step" in found[0].message


def test_verify_names_unsupported_cubes_and_panels_before_their_cube():
    _, _, _, plan = plan_of(chair(), "+z")
    backwards = plan.model_copy(update={"components": plan.components[::-1]})
    codes = {v.code for v in t2a.verify_sequence(backwards)}
    assert {"unsupported", "no-cube"} <= codes


def test_verify_names_duplicates_and_wrong_poses():
    _, _, _, plan = plan_of(cantilever(2), "+z")
    comps = list(plan.components)
    moved = comps[3].model_copy(update={"pose": comps[3].pose + np.array([0.01, 0, 0, 0, 0, 0])})
    bad = plan.model_copy(update={"components": (*comps[:3], moved, *comps[4:], comps[0])})
    codes = [v.code for v in t2a.verify_sequence(bad)]
    assert "duplicate" in codes and "pose" in codes


def test_a_part_hanging_from_above_comes_after_what_holds_it():
    occ = np.zeros((4, 1, 4), bool)
    occ[0, 0, :] = True  # a post
    occ[:, 0, 3] = True  # an arm on top
    occ[3, 0, 2] = True  # a cube hanging under the arm's end
    grid, faces, assignment, plan = plan_of(occ, "+z")
    steps = {c.voxel: i for i, c in enumerate(plan.components) if c.kind == "structural"}
    assert steps[(3, 0, 2)] > steps[(3, 0, 3)]
    hanging = plan.components[steps[(3, 0, 2)]]
    assert hanging.approach[2] == 0  # its way down is blocked: it comes in sideways
    check_complete(grid, faces, assignment, plan)
    assert t2a.verify_sequence(plan) == []


def test_a_hanging_cube_comes_in_from_outside_the_structure():
    """Both sides are free; the arm works from the outside, so the outer side wins."""
    occ = np.zeros((5, 1, 4), bool)
    occ[4, 0, :] = True  # a post at the +x end
    occ[:, 0, 3] = True  # an arm on top, towards -x
    occ[1, 0, 2] = True  # a cube hanging near the arm's outer (-x) end
    *_, plan = plan_of(occ, "+z")
    hanging = next(c for c in plan.components if c.voxel == (1, 0, 2))
    np.testing.assert_allclose(hanging.approach, [1.0, 0.0, 0.0])  # moving +x: from -x
    assert t2a.verify_sequence(plan) == []


def test_floating_cubes_are_an_error_that_names_them():
    occ = np.zeros((3, 1, 4), bool)
    occ[0, 0, 0] = True
    occ[2, 0, 3] = True
    grid = grid_of(occ)
    faces = faces_of(grid)
    with pytest.raises(t2a.PlanError, match=r"touch nothing.*\(2, 0, 3\)"):
        t2a.plan_assembly(grid, faces, assign(faces, ()))


def test_unknown_labels_list_the_valid_ones():
    grid = grid_of(chair())
    faces = faces_of(grid)
    with pytest.raises(t2a.AssignmentError, match=r"\[999\].*valid labels are \[1, 2"):
        t2a.plan_assembly(grid, faces, assign(faces, (1, 999)))


def test_empty_grid_is_a_plan_error():
    grid = t2a.VoxelGrid(occupancy=np.zeros((2, 2, 2), bool), origin=[0, 0, 0.05], pitch=0.1)
    faces = t2a.LabeledFaces(regions=(), pitch=0.1, origin=[0, 0, 0.05], grid_shape=(2, 2, 2))
    with pytest.raises(t2a.PlanError, match="no occupied cell"):
        t2a.plan_assembly(grid, faces, assign(faces, ()))


def test_library_must_fit_the_grid_and_have_positive_sizes():
    grid = grid_of(chair())
    faces = faces_of(grid)
    a = assign(faces, ())
    with pytest.raises(t2a.PlanError, match=r"cube_edge is 0\.2 m but the grid's pitch is 0\.1"):
        t2a.plan_assembly(grid, faces, a, library=t2a.ComponentLibrary(cube_edge=0.2))
    with pytest.raises(t2a.PlanError, match=r"library is invalid.*panel_thickness"):
        t2a.plan_assembly(grid, faces, a, library={"cube_edge": 0.1, "panel_thickness": -1})
    bad = t2a.ComponentLibrary.model_construct(
        **{**t2a.ComponentLibrary().model_dump(), "cube_mass": 0.0}
    )
    with pytest.raises(t2a.PlanError, match="cube_mass"):
        t2a.plan_assembly(grid, faces, a, library=bad)
    with pytest.raises(t2a.PlanError, match=r"larger than the 0\.1 m voxel face"):
        t2a.plan_assembly(grid, faces, a, library=t2a.ComponentLibrary(panel_size=(0.12, 0.1)))


def test_faces_from_another_grid_are_refused():
    faces = faces_of(grid_of(shelf()))
    with pytest.raises(t2a.PlanError, match=r"another grid|shape"):
        t2a.plan_assembly(grid_of(chair()), faces, assign(faces, ()))


def test_plan_records_its_library_cell_prompt_and_labels_and_round_trips():
    cell = t2a.Cell(safe_height=0.2)
    grid, _, assignment, plan = plan_of(chair(), "+z", cell=cell)
    assert plan.cell == cell and plan.library.cube_edge == grid.pitch
    assert plan.prompt == "test object" and plan.labels == assignment.labels
    back = t2a.AssemblyPlan.model_validate_json(plan.model_dump_json())
    assert back == plan


def test_replan_panels_keeps_every_cube_and_its_order():
    grid, faces, first, plan = plan_of(chair(), "+z", "-y")
    second = first.model_copy(update={"labels": labels_facing(faces, "+x"), "revision": 1})
    new = t2a.replan_panels(plan, grid, faces, second)
    old_cubes = [c for c in plan.components if c.kind == "structural"]
    new_cubes = [c for c in new.components if c.kind == "structural"]
    assert new_cubes == old_cubes
    check_complete(grid, faces, second, new)
    assert t2a.verify_sequence(new) == []
    assert new.labels == second.labels


def test_replan_panels_refuses_another_grid():
    *_, plan = plan_of(chair(), "+z")
    grid = grid_of(shelf())
    faces = faces_of(grid)
    with pytest.raises(t2a.PlanError, match=r"not the .* occupied voxels"):
        t2a.replan_panels(plan, grid, faces, assign(faces, ()))


def _grounded(occ):
    """The cubes of ``occ`` face-connected to its bottom layer."""
    labels, _ = ndimage.label(occ)
    keep = np.unique(labels[:, :, 0])
    return np.isin(labels, keep[keep > 0]) & occ


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    heights=hnp.arrays(
        np.int64, st.tuples(st.integers(1, 5), st.integers(1, 5)), elements=st.integers(0, 5)
    )
)
def test_any_heightmap_with_top_panels_plans_soundly(heights):
    occ = np.arange(6)[None, None, :] < heights[:, :, None]
    if not occ.any():
        return
    grid, faces, assignment, plan = plan_of(occ, "+z")
    check_complete(grid, faces, assignment, plan)
    assert t2a.verify_sequence(plan) == []


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(occ=hnp.arrays(bool, st.tuples(st.integers(1, 4), st.integers(1, 4), st.integers(1, 4))))
def test_any_grounded_structure_is_complete_and_every_cube_supported(occ):
    occ = _grounded(occ)
    if not occ.any():
        return
    grid, faces, assignment, plan = plan_of(occ, "+z", "+x", "-x", "+y", "-y")
    check_complete(grid, faces, assignment, plan)
    codes = {v.code for v in t2a.verify_sequence(plan)}
    assert codes <= {"blocked"}  # a pocket can make an approach impossible in any order
