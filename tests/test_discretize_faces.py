"""label_faces: exterior faces, coplanar regions, reachability and labels."""

from __future__ import annotations

import warnings
from collections import Counter

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import t2a
from discretize_shapes import box, box_between, chair, cup, l_shape
from t2a.discretize.reach import DOWNWARD, ENCLOSED, INWARD
from t2a.models import DIRECTIONS, NORMALS, VoxelGrid


def grid_of(occupancy, pitch=0.1) -> VoxelGrid:
    occupancy = np.asarray(occupancy, bool)
    nx, ny, _ = occupancy.shape
    origin = [-(nx - 1) * pitch / 2, -(ny - 1) * pitch / 2, pitch / 2]
    return VoxelGrid(occupancy=occupancy, origin=origin, pitch=pitch)


def faces_of(occupancy: np.ndarray) -> set[tuple[int, int, int, int]]:
    """Every exterior face (i, j, k, direction index), by brute force."""
    out = set()
    shape = occupancy.shape
    for i, j, k in np.argwhere(occupancy):
        for d in range(6):
            n = (np.array([i, j, k]) + NORMALS[d].astype(int)).tolist()
            inside = all(0 <= n[a] < shape[a] for a in range(3))
            if not inside or not occupancy[tuple(n)]:
                out.add((int(i), int(j), int(k), d))
    return out


def by_direction(faces: t2a.LabeledFaces) -> Counter:
    return Counter(r.direction for r in faces.regions)


def test_a_box_has_six_regions_and_five_labels():
    faces = t2a.label_faces(t2a.voxelize(t2a.normalize(box((0.3, 0.2, 0.1))), 0.1))
    assert len(faces.regions) == 6
    assert faces.labels == [1, 2, 3, 4, 5]
    top = faces.region(1)
    assert top.direction == "+z"
    assert len(top.faces) == 6
    assert top.area == pytest.approx(0.06)
    assert top.plane == pytest.approx(0.1)
    assert top.centroid == pytest.approx([0, 0, 0.1], abs=1e-12)
    bottom = next(r for r in faces.regions if r.direction == "-z")
    assert (bottom.label, bottom.reachable, bottom.reason) == (None, False, DOWNWARD)
    assert bottom.plane == pytest.approx(0.0)
    side = next(r for r in faces.regions if r.direction == "+x")
    assert side.plane == pytest.approx(0.15)
    assert side.area == pytest.approx(0.02)


def test_the_l_shape_has_eight_regions_with_exact_face_counts():
    faces = t2a.label_faces(t2a.voxelize(t2a.normalize(l_shape()), 0.1))
    counts = sorted((r.direction, len(r.faces)) for r in faces.regions)
    assert counts == [
        ("+x", 1),
        ("+x", 2),
        ("+y", 5),
        ("+z", 1),
        ("+z", 2),
        ("-x", 3),
        ("-y", 5),
        ("-z", 3),
    ]
    inner = next(r for r in faces.regions if r.direction == "+x" and len(r.faces) == 2)
    # the upright's inner side faces the open side of the foot: nothing blocks it
    assert inner.reachable
    assert inner.plane == pytest.approx(-0.05)


def test_no_downward_region_has_a_label():
    mesh = t2a.normalize(chair())
    faces = t2a.label_faces(t2a.voxelize(mesh, 0.1))
    downward = [r for r in faces.regions if r.direction == "-z"]
    assert downward
    assert all(r.label is None and r.reason == DOWNWARD for r in downward)


def test_a_cups_inner_walls_are_unreachable_but_its_floor_and_rim_are_labelled():
    grid = t2a.voxelize(t2a.normalize(cup(radius=0.1, height=0.3)), 0.05)
    faces = t2a.label_faces(grid)
    centre = grid.origin + grid.pitch * (np.array(grid.shape) - 1) / 2
    inward = [r for r in faces.regions if r.reason == INWARD]
    assert inward
    for r in faces.regions:
        if r.direction in ("+z", "-z"):
            continue
        axis = DIRECTIONS.index(r.direction) // 2
        sign = 1 if r.direction[0] == "+" else -1
        points_to_centre = sign * (r.centroid[axis] - centre[axis]) < 0
        if points_to_centre:
            assert r.reason == INWARD, r
        else:
            assert r.reachable, r
    floor = [r for r in faces.regions if r.direction == "+z" and r.centroid[2] < 0.1]
    assert floor and all(r.reachable for r in floor)


def test_a_chairs_inner_leg_faces_are_unreachable_and_its_outside_is_labelled():
    faces = t2a.label_faces(t2a.voxelize(t2a.normalize(chair(width=0.3, leg=0.1)), 0.1))
    inner = [r for r in faces.regions if r.reason == INWARD]
    assert len(inner) == 8  # two inner sides on each of four legs
    assert all(r.parts == ("leg",) for r in inner)
    assert all(r.centroid[2] < 0.3 for r in inner)
    seat = [r for r in faces.regions if r.label is not None and "seat" in r.parts]
    assert any(r.direction == "+z" for r in seat)
    assert all(r.reachable for r in faces.regions if r.direction == "+z")


def test_a_wider_chair_leaves_its_leg_sides_reachable_at_the_default_distance():
    grid = t2a.voxelize(t2a.normalize(chair(width=0.5, leg=0.1)), 0.1)
    assert not [r for r in t2a.label_faces(grid).regions if r.reason == INWARD]
    blocked = t2a.label_faces(grid, approach_distance=0.35)
    assert len([r for r in blocked.regions if r.reason == INWARD]) == 8
    assert blocked.options["approach_distance"] == 0.35


def test_an_upward_face_under_an_overhang_keeps_its_label():
    shelf = trimesh.util.concatenate(
        [
            box_between((0, 0, 0), (0.5, 0.3, 0.1)),  # lower tier
            box_between((0, 0, 0.1), (0.1, 0.3, 0.3)),  # post
            box_between((0, 0, 0.2), (0.5, 0.3, 0.3)),  # upper tier, covering the lower one
        ]
    )
    faces = t2a.label_faces(t2a.voxelize(t2a.normalize(shelf), 0.1))
    lower = [r for r in faces.regions if r.direction == "+z" and r.plane == pytest.approx(0.1)]
    assert len(lower) == 1 and lower[0].reachable and lower[0].label is not None


def test_faces_around_an_enclosed_void_are_unreachable():
    occ = np.ones((3, 3, 3), bool)
    occ[1, 1, 1] = False
    faces = t2a.label_faces(grid_of(occ))
    enclosed = [r for r in faces.regions if r.reason == ENCLOSED]
    assert len(enclosed) == 6
    assert sorted(r.direction for r in enclosed) == sorted(DIRECTIONS)
    assert all(len(r.faces) == 1 and r.label is None for r in enclosed)
    assert faces.labels == [1, 2, 3, 4, 5]


def test_labels_follow_the_documented_order():
    faces = t2a.label_faces(t2a.voxelize(t2a.normalize(chair()), 0.1))
    labelled = [faces.region(label) for label in faces.labels]
    rank = {d: i for i, d in enumerate(("+z", "+x", "-x", "+y", "-y"))}
    keys = [(rank[r.direction], -round(r.centroid[2], 9)) for r in labelled]
    assert keys == sorted(keys)
    assert [r.label for r in faces.regions[: len(labelled)]] == faces.labels
    assert all(r.label is None for r in faces.regions[len(labelled) :])


def test_labels_are_deterministic():
    grid = t2a.voxelize(t2a.normalize(chair()), 0.1)
    assert t2a.label_faces(grid) == t2a.label_faces(grid)


def test_part_names_flow_to_regions():
    faces = t2a.label_faces(t2a.voxelize(t2a.normalize(chair(width=0.5)), 0.1))
    tops = {r.parts: r.label for r in faces.regions if r.direction == "+z"}
    assert ("seat",) in tops
    assert ("backrest",) in tops


def test_options_are_recorded_and_checked():
    grid = grid_of(np.ones((2, 2, 2)))
    faces = t2a.label_faces(grid, approach_distance=0.2, blocked_fraction=0.25)
    assert faces.options["approach_distance"] == 0.2
    assert faces.options["blocked_fraction"] == 0.25
    assert faces.options["approach_steps"] == 2
    assert "label_order" in faces.options
    with pytest.raises(t2a.DiscretizationError, match="approach_distance"):
        t2a.label_faces(grid, approach_distance=-1)
    with pytest.raises(t2a.DiscretizationError, match="approach_distance"):
        t2a.label_faces(grid, approach_distance="far")  # type: ignore[arg-type]
    with pytest.raises(t2a.DiscretizationError, match="blocked_fraction"):
        t2a.label_faces(grid, blocked_fraction=1.5)
    with pytest.raises(t2a.DiscretizationError, match="no cube"):
        t2a.label_faces(grid_of(np.zeros((2, 2, 2))))
    with pytest.raises(t2a.DiscretizationError, match="VoxelGrid"):
        t2a.label_faces(np.ones((2, 2, 2), bool))  # type: ignore[arg-type]


def test_labeled_faces_round_trip_through_json():
    faces = t2a.label_faces(t2a.voxelize(t2a.normalize(chair()), 0.1))
    again = t2a.LabeledFaces.model_validate_json(faces.model_dump_json())
    assert again == faces


def test_the_shared_bin_has_unreachable_inner_walls(shared_meshes):
    mesh = t2a.normalize(trimesh.load(shared_meshes / "open_box_bin.stl", force="mesh"))
    faces = t2a.label_faces(t2a.voxelize(mesh, 0.05))
    assert by_direction(faces) == Counter({"+z": 2, "+x": 2, "-x": 2, "+y": 2, "-y": 2, "-z": 1})
    inner = [r for r in faces.regions if r.reason == INWARD]
    assert len(inner) == 4
    assert all(abs(r.plane) == pytest.approx(0.05) for r in inner)


@pytest.mark.parametrize("name", ["cube_bookcase.obj", "oval_coffee_table.obj"])
def test_the_shared_furniture_gets_labels(shared_meshes, name):
    mesh = t2a.normalize(trimesh.load(shared_meshes / name, force="mesh"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        grid = t2a.voxelize(mesh, 0.1)
    faces = t2a.label_faces(grid)
    assert faces.labels == list(range(1, len(faces.labels) + 1))
    tops = [r for r in faces.regions if r.direction == "+z"]
    assert max(r.plane for r in tops) == pytest.approx(grid.pitch * grid.shape[2])


# --- properties on random occupancy grids ------------------------------------------


occupancies = arrays(bool, st.tuples(*[st.integers(1, 6)] * 3))


def check_partition(occ: np.ndarray, faces: t2a.LabeledFaces) -> None:
    expected = faces_of(occ)
    seen: list[tuple[int, int, int, int]] = []
    for r in faces.regions:
        d = DIRECTIONS.index(r.direction)
        seen.extend((int(i), int(j), int(k), d) for i, j, k in r.faces)
    assert len(seen) == len(set(seen))  # each face in exactly one region
    assert set(seen) == expected


@settings(max_examples=120, deadline=None)
@given(occupancies)
def test_every_exterior_face_is_in_exactly_one_region(occ):
    if not occ.any():
        return
    faces = t2a.label_faces(grid_of(occ))
    check_partition(occ, faces)
    pairs = sum(int((occ[1:] & occ[:-1]).sum()) for occ in (occ, occ.transpose(1, 0, 2), occ.T))
    total = sum(len(r.faces) for r in faces.regions)
    assert total == 6 * int(occ.sum()) - 2 * pairs


@settings(max_examples=120, deadline=None)
@given(occupancies)
def test_regions_are_coplanar_connected_and_maximal(occ):
    if not occ.any():
        return
    faces = t2a.label_faces(grid_of(occ))
    owner = {}
    for n, r in enumerate(faces.regions):
        d = DIRECTIONS.index(r.direction)
        axis = d // 2
        members = {tuple(int(v) for v in f) for f in r.faces}
        planes = {f[axis] for f in members}
        assert len(planes) == 1  # coplanar
        expected_plane = faces.origin[axis] + faces.pitch * (planes.pop() + 0.5 * NORMALS[d, axis])
        assert r.plane == pytest.approx(expected_plane)
        assert r.area == pytest.approx(len(members) * faces.pitch**2)
        # connected: flood fill over in-plane edge neighbours
        start = next(iter(members))
        reached, todo = {start}, [start]
        while todo:
            c = todo.pop()
            for a in range(3):
                if a == axis:
                    continue
                for step in (-1, 1):
                    n_ = list(c)
                    n_[a] += step
                    t = tuple(n_)
                    if t in members and t not in reached:
                        reached.add(t)
                        todo.append(t)
        assert reached == members
        for f in members:
            owner[(f, d)] = n
    # maximal: two edge-adjacent coplanar faces of one direction share a region
    for (f, d), n in owner.items():
        for a in range(3):
            if a == d // 2:
                continue
            g = list(f)
            g[a] += 1
            other = owner.get((tuple(g), d))
            if other is not None:
                assert other == n


@settings(max_examples=80, deadline=None)
@given(occupancies)
def test_labels_are_one_to_n_and_never_on_downward_or_enclosed_regions(occ):
    if not occ.any():
        return
    faces = t2a.label_faces(grid_of(occ))
    assert faces.labels == list(range(1, len(faces.labels) + 1))
    for r in faces.regions:
        if r.direction == "-z":
            assert r.label is None
        if r.direction == "+z" and r.reason is not None:
            assert r.reason == ENCLOSED
        assert r.reachable == (r.label is not None)
