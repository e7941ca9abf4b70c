"""voxelize: occupancy rule, grid placement, parts, islands, budget and bad input."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import trimesh
from hypothesis import example, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy import ndimage

import t2a
from discretize_shapes import box, box_between, chair, cup, l_shape, with_parts
from t2a.discretize import as_mesh
from t2a.models import DIRECTIONS, NORMALS, Mesh


def quiet_voxelize(mesh, pitch, **options):
    with warnings.catch_warnings():
        warnings.simplefilter("error", t2a.T2AWarning)
        return t2a.voxelize(mesh, pitch, **options)


def one_structure_on_the_ground(grid: t2a.VoxelGrid) -> bool:
    _, count = ndimage.label(grid.occupancy, structure=ndimage.generate_binary_structure(3, 1))
    return count == 1 and grid.occupancy[:, :, 0].any()


@pytest.mark.parametrize(
    ("extents", "pitch", "cells"),
    [
        ((0.3, 0.2, 0.1), 0.1, (3, 2, 1)),
        ((0.4, 0.4, 0.4), 0.1, (4, 4, 4)),
        ((0.5, 0.3, 0.7), 0.1, (5, 3, 7)),
        ((0.6, 0.2, 0.2), 0.05, (12, 4, 4)),
        ((0.03, 0.09, 0.27), 0.03, (1, 3, 9)),
    ],
)
def test_box_of_whole_pitches_becomes_exactly_that_many_cubes(extents, pitch, cells):
    grid = quiet_voxelize(t2a.normalize(box(extents)), pitch)
    assert grid.shape == cells
    assert grid.count == int(np.prod(cells))
    assert grid.pitch == pitch


def test_a_finely_triangulated_box_gives_the_same_cubes():
    coarse = box((0.4, 0.3, 0.2))
    fine = coarse.subdivide().subdivide().subdivide()
    a = quiet_voxelize(t2a.normalize(coarse), 0.1)
    b = quiet_voxelize(t2a.normalize(fine), 0.1)
    assert a == b
    assert a.count == 24


def test_the_l_shape_has_exactly_its_five_cubes():
    grid = quiet_voxelize(t2a.normalize(l_shape()), 0.1)
    assert grid.shape == (3, 1, 3)
    expected = np.zeros((3, 1, 3), bool)
    expected[:, 0, 0] = True
    expected[0, 0, :] = True
    assert np.array_equal(grid.occupancy, expected)


def test_the_l_shape_from_overlapping_boxes_is_the_same():
    soup = trimesh.util.concatenate(
        [box_between((0, 0, 0), (0.3, 0.1, 0.1)), box_between((0, 0, 0.1), (0.1, 0.1, 0.3))]
    )
    assert quiet_voxelize(t2a.normalize(soup), 0.1) == quiet_voxelize(t2a.normalize(l_shape()), 0.1)


def test_grid_rests_on_the_plate_and_is_centred_on_the_origin():
    grid = quiet_voxelize(t2a.normalize(box((0.3, 0.2, 0.2), centre=(5, -3, 7))), 0.1)
    assert grid.origin[2] == pytest.approx(0.05)
    centres = grid.centers()
    assert centres[:, 2].min() == pytest.approx(0.05)
    assert centres[:, :2].mean(axis=0) == pytest.approx([0.0, 0.0], abs=1e-12)
    # odd count: a cell centre on the origin; even count: a cell boundary
    assert np.isclose(centres[:, 0], 0.0).any()
    assert not np.isclose(centres[:, 1], 0.0).any()


def test_an_object_between_whole_pitches_takes_the_fewest_cells_symmetrically():
    grid = quiet_voxelize(t2a.normalize(box((0.24, 0.26, 0.1))), 0.1)
    assert grid.shape == (3, 3, 1)
    assert grid.centers()[:, :2].mean(axis=0) == pytest.approx([0, 0], abs=1e-12)


def test_thin_features_stay_at_least_one_cube_thick():
    top = box_between((-0.3, -0.2, 0.69), (0.3, 0.2, 0.70))  # a 1 cm tabletop
    legs = [
        box_between((x, y, 0), (x + 0.03, y + 0.03, 0.69))  # 3 cm legs
        for x in (-0.3, 0.27)
        for y in (-0.2, 0.17)
    ]
    grid = quiet_voxelize(t2a.normalize(trimesh.util.concatenate([top, *legs])), 0.1)
    assert grid.shape == (6, 4, 7)
    assert grid.occupancy[:, :, 6].all()  # the whole top, one layer
    assert grid.occupancy[:, :, :6].sum() == 4 * 6  # one column of cubes per leg
    assert one_structure_on_the_ground(grid)


def test_an_open_sheet_becomes_one_layer():
    sheet = Mesh(
        vertices=[[0, 0, 0], [0.5, 0, 0], [0.5, 0.3, 0], [0, 0.3, 0]],
        faces=[[0, 1, 2], [0, 2, 3]],
    )
    grid = quiet_voxelize(sheet, 0.1)
    assert grid.shape == (5, 3, 1)
    assert grid.count == 15


def test_a_thin_tray_thinner_than_a_cube_is_one_layer():
    tray = box((0.4, 0.3, 0.06))
    grid = quiet_voxelize(t2a.normalize(tray), 0.1)
    assert grid.shape == (4, 3, 1)
    assert grid.count == 12


def test_closed_interiors_are_filled_and_open_ones_are_not():
    ball = trimesh.creation.icosphere(subdivisions=4, radius=0.5)
    grid = quiet_voxelize(t2a.normalize(ball), 0.1)
    assert grid.occupancy[5, 5, 5]  # the centre
    # every cell the surface crosses, and all inside it: more than the volume, less than the box
    assert 4 / 3 * np.pi * 0.5**3 / 0.1**3 < grid.count < 1000
    hollow = quiet_voxelize(t2a.normalize(ball), 0.1, fill=False)
    assert not hollow.occupancy[5, 5, 5]
    open_cup = quiet_voxelize(t2a.normalize(cup()), 0.05)
    nx, ny, nz = open_cup.shape
    assert not open_cup.occupancy[nx // 2, ny // 2, nz - 1]  # the inside of the cup stays empty
    assert open_cup.occupancy[nx // 2, ny // 2, 0]  # its bottom is there


def test_an_open_box_missing_its_top_keeps_its_inside_empty():
    closed = box((0.5, 0.5, 0.5))
    normals = closed.face_normals
    open_box = trimesh.Trimesh(closed.vertices, closed.faces[normals[:, 2] < 0.5])
    grid = quiet_voxelize(t2a.normalize(open_box), 0.1)
    assert grid.shape == (5, 5, 5)
    assert grid.count == 125 - 3 * 3 * 4


def test_part_names_flow_to_cells_by_majority_and_to_filled_cells_by_nearest():
    grid = quiet_voxelize(t2a.normalize(chair(width=0.5, leg=0.1)), 0.1)
    assert set(grid.part_names) == {"backrest", "leg", "seat"}
    assert grid.part_of((0, 0, 0)) == "leg"
    assert grid.part_of((2, 2, 3)) == "seat"  # inside the seat slab
    assert grid.part_of((2, 4, 5)) == "backrest"
    assert grid.part_of((2, 2, 0)) is None  # empty cell


def test_a_thick_part_is_filled_with_its_own_name():
    slab = with_parts(
        [
            ("base", box_between((0, 0, 0), (0.5, 0.5, 0.5))),
            ("knob", box((0.1, 0.1, 0.1), (0.25, 0.25, 0.55))),
        ]
    )
    grid = quiet_voxelize(slab, 0.1)
    assert grid.part_of((2, 2, 2)) == "base"
    assert grid.part_of((2, 2, 5)) == "knob"


def floating_pair() -> trimesh.Trimesh:
    return trimesh.util.concatenate(
        [box_between((0, 0, 0), (0.3, 0.3, 0.3)), box_between((0, 0, 0.5), (0.2, 0.1, 0.6))]
    )


def test_loose_islands_are_dropped_with_a_warning_that_counts_their_cubes():
    with pytest.warns(
        t2a.T2AWarning, match=r"1 loose island\(s\) holding 2 cube\(s\) were dropped"
    ):
        grid = t2a.voxelize(t2a.normalize(floating_pair()), 0.1)
    assert grid.count == 27
    assert grid.shape == (3, 3, 3)  # cropped to what is left
    assert one_structure_on_the_ground(grid)


def test_loose_islands_can_be_joined_by_a_bridge():
    with pytest.warns(t2a.T2AWarning, match=r"joined .* by 2 added cube"):
        grid = t2a.voxelize(t2a.normalize(floating_pair()), 0.1, islands="join")
    assert grid.count == 27 + 2 + 2
    assert one_structure_on_the_ground(grid)


def test_loose_islands_can_be_kept_with_a_warning():
    with pytest.warns(t2a.T2AWarning, match="kept"):
        grid = t2a.voxelize(t2a.normalize(floating_pair()), 0.1, islands="keep")
    assert grid.count == 29
    assert not one_structure_on_the_ground(grid)


def test_a_second_grounded_body_is_an_island_too():
    two = trimesh.util.concatenate(
        [box_between((0, 0, 0), (0.3, 0.3, 0.3)), box_between((0.5, 0, 0), (0.6, 0.1, 0.1))]
    )
    with pytest.warns(t2a.T2AWarning, match="holding 1 cube"):
        grid = t2a.voxelize(t2a.normalize(two), 0.1)
    assert grid.count == 27


@settings(max_examples=25, deadline=None)
@given(
    st.lists(
        st.tuples(st.tuples(*[st.floats(-0.5, 0.5)] * 3), st.tuples(*[st.floats(0.12, 0.4)] * 3)),
        min_size=1,
        max_size=6,
    ),
    st.sampled_from(["drop", "join"]),
)
def test_the_result_is_always_one_structure_standing_on_the_ground(boxes, mode):
    soup = trimesh.util.concatenate([box(size, centre) for centre, size in boxes])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        grid = t2a.voxelize(t2a.normalize(soup), 0.1, islands=mode)
    assert one_structure_on_the_ground(grid)


@pytest.mark.parametrize("budget", [1000, 5000])  # far over (estimated), just over (counted)
def test_over_budget_says_which_pitch_and_size_fit_and_they_fit(budget):
    mesh = t2a.normalize(box((1.0, 1.0, 1.0)))
    with pytest.raises(t2a.DiscretizationError, match="with a pitch of at least") as info:
        t2a.voxelize(mesh, 0.05, max_cubes=budget)
    text = str(info.value)
    suggested = float(text.split("a pitch of at least ")[1].split(" m")[0])
    assert suggested > 0.05
    assert t2a.voxelize(mesh, suggested, max_cubes=budget).count <= budget
    across = int(text.split("--cubes ")[1].split(",")[0])
    smaller = t2a.normalize(box((1.0, 1.0, 1.0)), height=across * 0.05)
    assert t2a.voxelize(smaller, 0.05, max_cubes=budget).count <= budget


def test_a_pitch_far_too_fine_is_refused_before_allocating():
    with pytest.raises(t2a.DiscretizationError, match="with a pitch of at least"):
        t2a.voxelize(t2a.normalize(box((1.0, 1.0, 1.0))), 1e-4, max_cubes=None)


@pytest.mark.parametrize("pitch", [0, -0.1, float("nan"), float("inf"), "big"])
def test_a_bad_pitch_is_refused(pitch):
    with pytest.raises(t2a.DiscretizationError, match="pitch"):
        t2a.voxelize(t2a.normalize(box((1, 1, 1))), pitch)


def test_a_pitch_larger_than_the_object_everywhere_is_refused():
    with pytest.raises(t2a.DiscretizationError, match="larger than the object"):
        t2a.voxelize(t2a.normalize(box((0.3, 0.2, 0.1))), 0.5)


def test_a_mesh_not_in_the_build_frame_is_refused():
    mesh = as_mesh(box((1, 1, 1))).model_copy(update={"up": "+y"})
    with pytest.raises(t2a.DiscretizationError, match="normalize"):
        t2a.voxelize(mesh, 0.1)


def test_bad_meshes_and_options_raise_specific_errors():
    with pytest.raises(t2a.MeshError, match="empty"):
        t2a.voxelize(Mesh(vertices=np.zeros((0, 3)), faces=np.zeros((0, 3), int)), 0.1)
    with pytest.raises(t2a.MeshError, match="degenerate"):
        t2a.voxelize(Mesh(vertices=[[0, 0, 0], [1, 1, 1], [2, 2, 2]], faces=[[0, 1, 2]]), 0.1)
    inf = trimesh.Trimesh(
        vertices=[[0, 0, 0], [1, 0, 0], [0, np.inf, 0]], faces=[[0, 1, 2]], process=False
    )
    with pytest.raises(t2a.MeshError, match="NaN or infinite"):
        t2a.voxelize(inf, 0.1)
    with pytest.raises(t2a.DiscretizationError, match="islands"):
        t2a.voxelize(t2a.normalize(box((1, 1, 1))), 0.1, islands="float")
    with pytest.raises(t2a.DiscretizationError, match="max_cubes"):
        t2a.voxelize(t2a.normalize(box((1, 1, 1))), 0.1, max_cubes=0)


def test_accepts_a_trimesh_directly():
    grid = quiet_voxelize(box_between((-0.15, -0.1, 0), (0.15, 0.1, 0.1)), 0.1)
    assert grid.count == 6


def test_the_grid_round_trips_through_json():
    grid = quiet_voxelize(t2a.normalize(chair()), 0.1)
    assert t2a.VoxelGrid.model_validate_json(grid.model_dump_json()) == grid


@pytest.mark.parametrize(
    ("name", "pitch"),
    [("open_box_bin.stl", 0.05), ("cube_bookcase.obj", 0.1), ("oval_coffee_table.obj", 0.05)],
)
def test_the_shared_real_meshes_become_one_structure(shared_meshes, name, pitch):
    mesh = t2a.normalize(trimesh.load(shared_meshes / name, force="mesh"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        grid = t2a.voxelize(mesh, pitch)
    assert one_structure_on_the_ground(grid)
    expected = np.ceil(mesh.extents / pitch - 1e-6)
    assert np.all(np.array(grid.shape) <= expected)
    assert np.all(np.array(grid.shape) >= expected - 1)


def test_the_open_bin_is_a_floor_and_a_ring_of_walls(shared_meshes):
    mesh = t2a.normalize(trimesh.load(shared_meshes / "open_box_bin.stl", force="mesh"))
    grid = quiet_voxelize(mesh, 0.05)
    assert grid.shape == (4, 4, 2)
    assert grid.occupancy[:, :, 0].all()
    ring = np.ones((4, 4), bool)
    ring[1:3, 1:3] = False
    assert np.array_equal(grid.occupancy[:, :, 1], ring)


def post_on_a_plate() -> trimesh.Trimesh:
    """A 1 × 1 × 3 post standing on a 5 × 5 × 1 plate, every face on a grid plane."""
    plate = box_between((-0.25, -0.25, 0), (0.25, 0.25, 0.1))
    post = box_between((-0.05, -0.05, 0.1), (0.05, 0.05, 0.4))
    return trimesh.util.concatenate([plate, post])


def test_faces_on_interior_grid_planes_go_to_the_solid_side():
    grid = quiet_voxelize(t2a.normalize(post_on_a_plate()), 0.1)
    assert grid.shape == (5, 5, 4)
    assert grid.count == 25 + 3
    assert grid.occupancy[2, 2].all()


def test_inverted_winding_does_not_change_the_cubes():
    mesh = post_on_a_plate()
    inverted = trimesh.Trimesh(mesh.vertices, mesh.faces[:, ::-1], process=False)
    assert quiet_voxelize(t2a.normalize(inverted), 0.1) == quiet_voxelize(t2a.normalize(mesh), 0.1)


def test_a_double_sided_sheet_on_a_grid_plane_is_one_cube_thick():
    quad = np.array([[-0.2, -0.2, 0.2], [0.2, -0.2, 0.2], [0.2, 0.2, 0.2], [-0.2, 0.2, 0.2]])
    front = [[0, 1, 2], [0, 2, 3]]
    back = [[2, 1, 0], [3, 2, 0]]
    stand = box_between((-0.05, -0.05, 0), (0.05, 0.05, 0.3))  # passes through the sheet
    sheet = trimesh.Trimesh(quad, front + back, process=False)
    mesh = t2a.normalize(trimesh.util.concatenate([stand, sheet]))
    grid = quiet_voxelize(mesh, 0.1)
    assert grid.shape == (4, 4, 3)
    # the sheet lies between layers 1 and 2: it fills one of them, not both
    assert grid.occupancy[:, :, 1].all()
    assert grid.occupancy[:, :, 2].sum() == 4  # only the stand


@settings(max_examples=40, deadline=None)
@given(
    cells=st.tuples(*[st.integers(1, 7)] * 3),
    pitch=st.sampled_from([0.1, 0.05, 0.03, 0.125, 0.07]),
    shift=st.tuples(*[st.floats(-10, 10)] * 3),
    subdivide=st.booleans(),
)
def test_any_whole_pitch_box_anywhere_becomes_exactly_its_cubes(cells, pitch, shift, subdivide):
    solid = box(np.array(cells) * pitch, centre=shift)
    if subdivide:
        solid = solid.subdivide()
    grid = quiet_voxelize(t2a.normalize(solid), pitch)
    assert grid.shape == cells
    assert grid.count == int(np.prod(cells))
    assert grid.origin[2] == pytest.approx(pitch / 2)


def voxel_surface(occupancy: np.ndarray, pitch: float, flip: bool = False) -> trimesh.Trimesh:
    """The exact exterior surface of ``occupancy`` as a triangle mesh (outward winding)."""
    grid = t2a.VoxelGrid(occupancy=occupancy, origin=[0, 0, 0], pitch=pitch)
    quads = []
    for region in t2a.label_faces(grid).regions:
        d = DIRECTIONS.index(region.direction)
        axis, normal = d // 2, NORMALS[d]
        u, v = [a for a in range(3) if a != axis]
        if np.cross(np.eye(3)[u], np.eye(3)[v]) @ normal < 0:
            u, v = v, u
        for cell in region.faces:
            c = pitch * (cell + 0.5 * normal)
            du, dv = 0.5 * pitch * np.eye(3)[u], 0.5 * pitch * np.eye(3)[v]
            quads.append([c - du - dv, c + du - dv, c + du + dv, c - du + dv])
    q = np.array(quads).reshape(-1, 3)
    n = np.arange(0, len(q), 4)[:, None]
    faces = np.concatenate([n + np.array([0, 1, 2]), n + np.array([0, 2, 3])])
    if flip:
        faces = faces[:, ::-1]
    return trimesh.Trimesh(q, faces, process=False)


def turning_tunnel() -> np.ndarray:
    """A solid 6 × 5 × 5 block with a tunnel up from the floor that turns twice.

    The solid cell (4, 2, 1) borders the tunnel at depth 1, (3, 2, 1), and at
    its dead end, (4, 3, 1): it meets the outside across a face of the surface
    before the dead end does, which once sent that face into the dead end.
    """
    occupancy = np.ones((6, 5, 5), bool)
    occupancy[(3, 3, 3, 4), (2, 2, 3, 3), (0, 1, 1, 1)] = False
    return occupancy


@settings(max_examples=60, deadline=None)
@given(
    occupancy=arrays(bool, st.tuples(*[st.integers(1, 6)] * 3)),
    flip=st.booleans(),
)
@example(occupancy=turning_tunnel(), flip=False)
@example(occupancy=turning_tunnel(), flip=True)
def test_the_surface_of_any_cube_structure_voxelizes_back_to_it(occupancy, flip):
    if not occupancy[:, :, 0].any():
        return
    solid = ndimage.binary_fill_holes(occupancy)
    labels, _ = ndimage.label(solid, structure=ndimage.generate_binary_structure(3, 1))
    grounded = [label for label in np.unique(labels[:, :, 0]) if label]
    sizes = [(labels == label).sum() for label in grounded]
    expected = labels == grounded[int(np.argmax(sizes))]
    mesh = t2a.normalize(voxel_surface(expected, 0.1, flip=flip))
    grid = quiet_voxelize(mesh, 0.1, bridge=False)
    nonempty = [
        np.flatnonzero(expected.any(axis=tuple(b for b in range(3) if b != a))) for a in range(3)
    ]
    crop = tuple(slice(i[0], i[-1] + 1) for i in nonempty)
    assert np.array_equal(grid.occupancy, expected[crop])


def distance_to_cubes(grid: t2a.VoxelGrid, points: np.ndarray) -> np.ndarray:
    """Distance (m) from each point to the nearest occupied cell of ``grid`` (27-neighbourhood)."""
    lower = grid.origin - grid.pitch / 2
    cell = np.floor((points - lower) / grid.pitch).astype(int)
    best = np.full(len(points), np.inf)
    for offset in np.stack(np.meshgrid(*[[-1, 0, 1]] * 3, indexing="ij"), -1).reshape(-1, 3):
        c = cell + offset
        inside = np.all((c >= 0) & (c < grid.shape), axis=1)
        occupied = np.zeros(len(points), bool)
        occupied[inside] = grid.occupancy[tuple(c[inside].T)]
        lo = lower + grid.pitch * c
        gap = np.maximum(np.maximum(lo - points, points - (lo + grid.pitch)), 0)
        best = np.where(occupied, np.minimum(best, np.linalg.norm(gap, axis=1)), best)
    return best


@settings(max_examples=40, deadline=None)
@given(
    corners=arrays(np.float64, (6, 3, 3), elements=st.floats(-0.5, 0.5)),
    pitch=st.sampled_from([0.05, 0.1, 0.2]),
)
def test_no_point_of_the_surface_is_farther_than_04_pitch_from_a_cube(corners, pitch):
    area = np.linalg.norm(
        np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]), axis=1
    )
    corners = corners[area > 1e-6]
    if len(corners) == 0 or np.all(np.ptp(corners.reshape(-1, 3), axis=0) < pitch):
        return
    faces = np.arange(3 * len(corners)).reshape(-1, 3)
    soup = trimesh.Trimesh(corners.reshape(-1, 3), faces, process=False)
    mesh = t2a.normalize(soup)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        grid = t2a.voxelize(mesh, pitch, islands="keep", fill=False)
    points, _ = trimesh.sample.sample_surface(mesh.to_trimesh(), 2000, seed=0)
    assert distance_to_cubes(grid, points).max() <= 0.4 * pitch


def _edge_only_steps(occ: np.ndarray) -> int:
    """Pairs of cubes that touch only along an edge (both cells beside them empty)."""
    count = 0
    for a, b in ((0, 1), (0, 2), (1, 2)):
        for sign in (1, -1):
            u = [0, 0, 0]
            v = [0, 0, 0]
            u[a], v[b] = 1, sign
            p = np.pad(occ, 1)
            c = p[1:-1, 1:-1, 1:-1]
            far = np.roll(np.roll(p, -u[a], axis=a), -v[b], axis=b)[1:-1, 1:-1, 1:-1]
            at_u = np.roll(p, -u[a], axis=a)[1:-1, 1:-1, 1:-1]
            at_v = np.roll(p, -v[b], axis=b)[1:-1, 1:-1, 1:-1]
            count += int((c & far & ~at_u & ~at_v).sum())
    return count


@settings(max_examples=80, deadline=None)
@given(occupancy=arrays(bool, st.tuples(*[st.integers(2, 6)] * 3)))
def test_bridging_leaves_no_edge_only_contact_and_keeps_every_cube(occupancy):
    from t2a.discretize.bridges import bridge_edges

    bridged, added = bridge_edges(occupancy)
    assert (bridged | ~occupancy).all()  # every cube kept
    assert added == int(bridged.sum() - occupancy.sum())
    assert _edge_only_steps(bridged) == 0


def test_a_round_ring_becomes_face_connected():
    """A thin round wall (a lamp shade, a bin) steps diagonally; bridges join its cubes."""
    from t2a.pipeline.scale import fit_mesh

    mesh = fit_mesh(t2a.generate("Assemble a lamp"), pitch=0.1, cubes=10)  # as Design does
    loose = quiet_voxelize(mesh, 0.1, bridge=False)
    joined = quiet_voxelize(mesh, 0.1)
    assert _edge_only_steps(loose.occupancy) > 0
    assert _edge_only_steps(joined.occupancy) == 0
    assert joined.occupancy.sum() > loose.occupancy.sum()
