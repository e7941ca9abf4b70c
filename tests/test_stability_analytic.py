"""check_stability under loads in use, against answers derived by hand (issue 16).

The model (module docstring of `t2a.assembly.stability`): every component is a
rigid body; a magnet face of side ``e`` has four corners that each pull with at
most ``F/4`` (``F`` = ``magnet_force``) and push without limit, so it resists a
bending moment ``(e/2)(N + F)`` (``N`` its net compression, N); it resists
sliding with ``F_s + μ N`` (``F_s`` = ``magnet_shear``); the plate pushes only,
with friction ``μ N``. The margin ``λ`` is the factor on every load, gravity
included, at which the first capacity is used up. With the default
`t2a.ComponentLibrary`: ``e`` = 0.1 m, cube ``m`` = 0.2 kg, panel ``m_p`` =
0.04 kg, ``F`` = 40 N, ``F_s`` = 20 N, ``μ`` = 0.5, ``g`` = 9.81 m/s². Build
frame: metres, z up, the bottom layer on z = 0, centred on the plate in x and y.

Several derivations use symmetry: the program is a linear program, so the
average of an optimal solution and its mirror image is optimal too. Where the
structure and its loads are mirror-symmetric there is a mirror-symmetric
optimum, and in it a face on the mirror plane carries no shear across it.
"""

from __future__ import annotations

import math

import numpy as np
import pydantic
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import t2a
from assembly_fixtures import assign, faces_of, grid_of, labels_facing
from t2a.assembly import StabilityReport, check_stability

LIB = t2a.ComponentLibrary()
G = 9.81
E = LIB.cube_edge
CUBE_W = LIB.cube_mass * G  # N
PANEL_W = LIB.panel_mass * G  # N
F, FS, MU = LIB.magnet_force, LIB.magnet_shear, LIB.friction


def plan_of(occ, *directions, library=None):
    grid = grid_of(occ)
    faces = faces_of(grid)
    return t2a.plan_assembly(
        grid, faces, assign(faces, labels_facing(faces, *directions)), library=library
    )


def panel_labels(plan) -> tuple[int, ...]:
    return tuple(sorted({c.label for c in plan.components if c.t == 1}))


def t_shape(k: int) -> np.ndarray:
    """A column two cubes tall at x = 0 with an arm of ``k`` cubes each way on its top cube."""
    occ = np.zeros((2 * k + 1, 1, 2), bool)
    occ[k, 0, :] = True
    occ[:, 0, 1] = True
    return occ


# --- the symmetric T -----------------------------------------------------------------


@pytest.mark.parametrize(("k", "stands"), [(3, True), (4, True), (5, False)])
def test_the_symmetric_t_withstands_f_over_m_g_k_squared(k, stands):
    """An arm of k cubes hangs on one face, its root, and nothing else.

    The arm's equilibrium alone fixes what the root carries: no force along x
    (nothing else pushes the arm along x), so N = 0; a shear of k m g; and the
    moment of the arm's weight about the root's centre,
    m g e (1/2 + 3/2 + ... + (k - 1/2)) = m g e k²/2. Bending capacity
    (e/2)(N + F) = F e/2, so λ m g e k²/2 = F e/2: λ = F / (m g k²). The
    shear uses k m g / F_s of its capacity, less than the bending's
    m g k² / F when k > F / F_s = 2. The column carries the symmetric rest in
    pure compression. k = 4: 40 / (0.2 × 9.81 × 16) = 1.2742 (stands);
    k = 5: 0.8155 (does not), the issue's numbers.
    """
    report = check_stability(plan_of(t_shape(k)), sequence="none")
    assert report.margin == pytest.approx(F / (CUBE_W * k**2), rel=1e-6)
    assert report.stable is stands and report.exact
    assert report.weakest is not None and report.weakest.mode == "tension"
    root = {(k - 1, 0, 1), (k, 0, 1)}, {(k, 0, 1), (k + 1, 0, 1)}
    assert set(report.weakest.voxels) in root
    assert report.weakest.utilization == pytest.approx(1 / report.margin, rel=1e-6)


def test_a_t_with_one_cube_arms_is_limited_by_shear_not_bending():
    """k = 1 (k < F / F_s): the root slides before it opens, λ = F_s / (k m g)
    = 20 / 1.962 = 10.19, not F / (m g k²) = 20.39. So F / (m g k²) is the
    T's margin for k >= 2 only (k = 2: both 5.097)."""
    report = check_stability(plan_of(t_shape(1)), sequence="none")
    assert report.margin == pytest.approx(FS / CUBE_W, rel=1e-6)
    assert report.weakest is not None and report.weakest.mode == "shear"
    two = check_stability(plan_of(t_shape(2)), sequence="none")
    assert two.margin == pytest.approx(F / (CUBE_W * 4), rel=1e-6)
    assert two.margin == pytest.approx(FS / (2 * CUBE_W), rel=1e-6)


def test_the_issue_numbers_for_the_t():
    assert check_stability(plan_of(t_shape(4)), sequence="none").margin == pytest.approx(
        1.274, abs=5e-4
    )
    assert check_stability(plan_of(t_shape(5)), sequence="none").margin == pytest.approx(
        0.815, abs=5e-4
    )


@pytest.mark.parametrize(
    ("where", "lever"),
    [("end face", 3.0), ("top face", 2.5)],
    ids=["at-the-end-face", "on-the-top-face"],
)
def test_a_tip_load_on_one_arm_adds_its_moment_at_the_root(where, lever):
    """T with k = 3 and P = m g downward near the +x arm's end.

    The root of the +x arm is the face at x = e/2 (from the column's centre,
    x = 0). P at the end face centre, x = 3.5 e, acts k e = 3 e from it; at the
    top face centre of the last cube, x = 3 e, 2.5 e from it. The root carries
    λ (m g e k²/2 + P a) with a = lever × e, against F e/2:
    λ = F / (m g k² + 2 P a / e). End face: 40 / (1.962 × 15) = 1.3592.
    The column does not tip: the resultant of 8 m g + P sits
    P × 3.5 e / (9 m g) = 0.39 e from its axis, inside its half width e/2; and
    its middle face, under 7 m g + P of compression, takes the moment
    P × 3.5 e without pulling (3.5 m g e <= (e/2) × 8 m g).
    """
    k, p = 3, CUBE_W
    point = (3.5 * E, 0.0, 1.5 * E) if where == "end face" else (3.0 * E, 0.0, 2.0 * E)
    load = t2a.Load(force=(0.0, 0.0, -p), at=point, name="tip")
    report = check_stability(plan_of(t_shape(k)), sequence="none", loads=[load])
    (case,) = report.load_cases
    assert case.name == "loads" and case.loads == (load,)
    assert case.margin == pytest.approx(F / (CUBE_W * k**2 + 2 * p * lever), rel=1e-6)
    assert case.stable and case.exact and report.holds_loads
    assert case.weakest is not None and case.weakest.mode == "tension"
    assert set(case.weakest.voxels) == {(3, 0, 1), (4, 0, 1)}  # the loaded arm's root
    assert case.utilization[0] == case.weakest
    assert case.message.startswith(f"the structure holds loads (withstands {case.margin:.2f} ×")
    # the gravity check is the unloaded T's
    assert report.margin == pytest.approx(F / (CUBE_W * k**2), rel=1e-6)


def test_a_heavy_tip_load_tips_the_t_whatever_the_magnets():
    """P = 2 m g at the end face (x = 3.5 e): the resultant of 8 m g + P lies
    P × 3.5 e / (10 m g) = 0.7 e from the column's axis, outside its footprint
    (e/2). Scaling every load keeps it there: no equilibrium, margin 0."""
    load = t2a.Load(force=(0.0, 0.0, -2 * CUBE_W), at=(3.5 * E, 0.0, 1.5 * E))
    report = check_stability(plan_of(t_shape(3)), sequence="none", loads=[load])
    (case,) = report.load_cases
    assert case.margin == 0.0 and not case.stable and not report.holds_loads
    assert "tips over" in case.message
    assert report.stable  # without the load it stands


# --- compression only ------------------------------------------------------------------


def test_a_column_under_a_top_load_needs_no_magnet():
    """A load straight down the axis of a column of cubes: every face and the
    plate are in compression with the resultant on the axis, so no corner pulls
    and no face slides: margin infinite, whatever the load."""
    plan = plan_of(np.ones((1, 1, 3), bool), "+z")
    point = t2a.Load(force=(0.0, 0.0, -5000.0), at=(0.0, 0.0, 3 * E), name="top")
    spread = t2a.Load(force=(0.0, 0.0, -5000.0), labels=panel_labels(plan), name="on panel")
    cases = [
        t2a.LoadCase(name="point", loads=(point,)),
        t2a.LoadCase(name="spread", loads=(spread,)),
    ]
    report = check_stability(plan, loads=cases)
    assert [c.name for c in report.load_cases] == ["point", "spread"]
    for case in report.load_cases:
        assert math.isinf(case.margin) and case.stable and case.exact
        assert case.weakest is None and case.utilization == ()
        assert "compression and friction alone" in case.message
    assert StabilityReport.model_validate_json(report.model_dump_json()) == report  # inf kept


# --- a plate between two columns -------------------------------------------------------


def bridge(depth: int) -> np.ndarray:
    """A 6 × ``depth`` plate of cubes on layer 1 resting on two 1 × ``depth`` walls
    (x = 0 and x = 5, layer 0 and 1): a span of four hanging cubes."""
    occ = np.zeros((6, depth, 2), bool)
    occ[[0, 5], :, :] = True
    occ[:, :, 1] = True
    return occ


@pytest.mark.parametrize("friction", [0.5, 0.2])
@pytest.mark.parametrize("depth", [1, 2])
@pytest.mark.parametrize("total", [30.0, 60.0])
def test_a_plate_between_two_columns_holds_a_spread_load_by_shear_and_friction(
    friction, depth, total
):
    """Panels on every top face (6 × depth, one label) share ``total`` N.

    Per strip along x (the strips are mirror images in y, and the y faces
    between them carry no shear along x or z in the symmetric optimum), each
    hanging cube carries w = (m + m_p) g + total / (6 depth). By the mirror in
    x, the middle face carries no shear, so the root of each half (between a
    column and the first hanging cube) carries S = 2 w. Across the root there
    may be a thrust H (compression): the left column's only other horizontal
    force is the plate's friction, so H <= μ R, with R its vertical reaction,
    R = 2 m g + m_p g + total / (6 depth) + S. The root slides when
    λ S > F_s + μ λ H, so λ <= F_s / (S - μ² R). Bending stays below capacity
    (the half's moment 2 w e, shared by the root and the middle face, each
    good for (e/2)(F + H)), and the columns carry the thrust, so the bound is
    the margin: the plate holds by the magnets' shear and the arch that the
    plate's friction allows.
    """
    lib = t2a.ComponentLibrary(friction=friction)
    plan = plan_of(bridge(depth), "+z", library=lib)
    panels = sum(c.t == 1 for c in plan.components)
    assert panels == 6 * depth and len(panel_labels(plan)) == 1
    load = t2a.Load(force=(0.0, 0.0, -total), labels=panel_labels(plan), name="people")
    report = check_stability(plan, sequence="none", loads=[load])
    (case,) = report.load_cases
    w = CUBE_W + PANEL_W + total / panels
    shear = 2 * w
    reaction = 2 * CUBE_W + PANEL_W + total / panels + shear
    assert case.margin == pytest.approx(FS / (shear - friction**2 * reaction), rel=1e-6)
    assert case.exact and case.stable is (case.margin >= 1)
    assert case.weakest is not None  # a root, used to the full margin
    assert {v[0] for v in case.weakest.voxels} in ({0, 1}, {4, 5})
    assert case.weakest.utilization == pytest.approx(1 / case.margin, rel=1e-6)


def test_the_weakest_connection_of_the_plate_is_named_for_the_shear_that_limits_it():
    """The plate of the test above (depth 2, μ = 0.2, 30 N): more magnet pull
    does not raise its margin, more shear does, and the report says shear.

    The program is degenerate here: some optimal force distributions also use
    the root's bending to the full, so a mode read from the largest utilization
    of the solution found depends on the solver's path (scipy's HiGHS said
    "tension"); the shear rows' duals are what limit the margin.
    """
    lib = t2a.ComponentLibrary(friction=0.2)
    plan = plan_of(bridge(2), "+z", library=lib)
    load = t2a.Load(force=(0.0, 0.0, -30.0), labels=panel_labels(plan))
    (case,) = check_stability(plan, sequence="none", loads=[load]).load_cases
    assert case.weakest is not None and case.weakest.mode == "shear"
    stronger_pull = t2a.ComponentLibrary(friction=0.2, magnet_force=80.0)
    (pulled,) = check_stability(
        plan.model_copy(update={"library": stronger_pull}), sequence="none", loads=[load]
    ).load_cases
    assert pulled.margin == pytest.approx(case.margin, rel=1e-6)
    stronger_shear = t2a.ComponentLibrary(friction=0.2, magnet_shear=40.0)
    (sheared,) = check_stability(
        plan.model_copy(update={"library": stronger_shear}), sequence="none", loads=[load]
    ).load_cases
    assert sheared.margin > case.margin * 1.5


def test_without_friction_the_plate_holds_by_magnet_shear_alone():
    """μ → 0: no thrust, λ = F_s / (2 w), w = (m + m_p) g + 60 N / 6 = 12.3544 N:
    0.809, so 60 N over the plate of a 1-deep bridge is too much."""
    lib = t2a.ComponentLibrary(friction=1e-9)
    plan = plan_of(bridge(1), "+z", library=lib)
    load = t2a.Load(force=(0.0, 0.0, -60.0), labels=panel_labels(plan))
    (case,) = check_stability(plan, sequence="none", loads=[load]).load_cases
    assert case.margin == pytest.approx(FS / (2 * (CUBE_W + PANEL_W + 10.0)), rel=1e-6)
    assert not case.stable and "does not hold loads" in case.message


# --- a panel only its magnets carry ----------------------------------------------------


def side_panels():
    """One cube with panels on its +x and -x faces (centres at x = ±(e/2 + t/2))."""
    return plan_of(np.ones((1, 1, 1), bool), "+x", "-x")


def panel_centre(plan, face):
    (centre,) = [c.pose[:3] for c in plan.components if c.face == face]
    return tuple(float(v) for v in centre)


@pytest.mark.parametrize("p", [10.0, 30.0])
def test_a_side_panel_pressed_down_holds_by_magnet_shear(p):
    """P down at each side panel's centre (mirror-symmetric, so nothing tips).

    A panel's face connection is vertical: no compression across it (nothing
    pushes the panel along x), so it slides at λ (m_p g + P) = F_s:
    λ = F_s / (m_p g + P). The moment of the load about the face, (m_p g + P) t/2,
    uses 1/20 of what the shear uses.
    """
    plan = side_panels()
    loads = [t2a.Load(force=(0.0, 0.0, -p), at=panel_centre(plan, face)) for face in ("+x", "-x")]
    (case,) = check_stability(plan, loads=loads).load_cases
    assert case.margin == pytest.approx(FS / (PANEL_W + p), rel=1e-6)
    assert case.weakest is not None and case.weakest.kind == "cube-panel"
    assert case.weakest.mode == "shear"
    assert len(case.utilization) == 2  # both panels, equally used
    assert case.utilization[1].utilization == pytest.approx(1 / case.margin, rel=1e-6)


@pytest.mark.parametrize("p", [10.0, 30.0])
def test_a_side_panel_pulled_off_slides_first_as_tension_lowers_its_friction(p):
    """P outward at each side panel's centre (+x on the +x panel, -x on the -x one).

    The pull is a tension N = -P across the face: the corners hold it while
    λ (P + m_p g t / e) <= F (the panel's weight, t/2 off the face, bends it
    with lever t/2 over half side e/2); the face slides when
    λ m_p g > F_s + μ N = F_s - μ λ P, so λ = F_s / (m_p g + μ P). With the
    defaults (μ / F_s = 1 / F) the slide comes first: P = 10 N gives 3.709
    against 3.992.
    """
    plan = side_panels()
    loads = [
        t2a.Load(force=(p, 0.0, 0.0), at=panel_centre(plan, "+x")),
        t2a.Load(force=(-p, 0.0, 0.0), at=panel_centre(plan, "-x")),
    ]
    (case,) = check_stability(plan, loads=loads).load_cases
    slide = FS / (PANEL_W + MU * p)
    pull = F / (p + PANEL_W * LIB.panel_thickness / E)
    assert slide < pull
    assert case.margin == pytest.approx(slide, rel=1e-6)
    assert case.weakest is not None and case.weakest.mode == "shear"


def test_a_pull_the_plate_cannot_hold_slides_the_structure():
    """One side panel pulled with 10 N: the cube and its panels weigh
    (0.2 + 2 × 0.04) × 9.81 = 2.75 N, and the plate's friction holds at most
    μ times that, whatever the factor: no equilibrium, margin 0."""
    plan = side_panels()
    load = t2a.Load(force=(10.0, 0.0, 0.0), at=panel_centre(plan, "+x"))
    (case,) = check_stability(plan, loads=[load]).load_cases
    assert case.margin == 0.0 and not case.stable and "no equilibrium" in case.message


# --- bad loads -------------------------------------------------------------------------


def test_a_point_off_the_structure_names_the_point_and_the_nearest_component():
    plan = plan_of(np.ones((1, 1, 2), bool))
    load = t2a.Load(force=(0.0, 0.0, -10.0), at=(1.0, 0.0, 0.15), name="sitter")
    with pytest.raises(t2a.PlanError) as caught:
        check_stability(plan, loads=[load])
    text = str(caught.value)
    assert "(1.0, 0.0, 0.15) m" in text and "'sitter'" in text
    assert "nearest (step 1, voxel (0, 0, 1)) is 0.950 m away" in text
    assert "in metres in the build frame" in text


def test_a_point_within_a_millimetre_of_a_box_is_held():
    plan = plan_of(np.ones((1, 1, 2), bool))
    load = t2a.Load(force=(0.0, 0.0, -10.0), at=(0.0, 0.0, 2 * E + 0.0009))
    assert math.isinf(check_stability(plan, loads=[load]).load_cases[0].margin)


def test_labels_without_panels_list_the_labels_that_have_them():
    plan = plan_of(np.ones((1, 1, 2), bool), "+z")
    have = panel_labels(plan)
    load = t2a.Load(force=(0.0, 0.0, -10.0), labels=(99,), name="shelf")
    with pytest.raises(t2a.PlanError) as caught:
        check_stability(plan, loads=[load])
    text = str(caught.value)
    assert "'shelf'" in text and "label(s) 99" in text and "carry no panel" in text
    assert f"labels with panels: {', '.join(map(str, have))}" in text
    bare = plan_of(np.ones((1, 1, 2), bool))
    with pytest.raises(t2a.PlanError, match="labels with panels: none"):
        check_stability(bare, loads=[load])


@pytest.mark.parametrize(
    "kwargs",
    [
        {"at": (0.0, 0.0, 0.1), "labels": (1,)},
        {},
        {"force": (0.0, 0.0, math.inf), "at": (0.0, 0.0, 0.1)},
        {"force": (math.nan, 0.0, 0.0), "labels": (1,)},
        {"at": (0.0, math.inf, 0.1)},
        {"labels": (0,)},
    ],
    ids=["both-places", "no-place", "infinite-force", "nan-force", "infinite-point", "label-0"],
)
def test_a_malformed_load_is_refused_when_made(kwargs):
    args = {"force": (0.0, 0.0, -10.0), **kwargs}
    with pytest.raises(pydantic.ValidationError):
        t2a.Load(**args)


def test_load_cases_need_distinct_names_and_loads_need_the_right_type():
    plan = plan_of(np.ones((1, 1, 2), bool))
    load = t2a.Load(force=(0.0, 0.0, -1.0), at=(0.0, 0.0, 0.2))
    twice = [t2a.LoadCase(name="a", loads=(load,)), t2a.LoadCase(name="a", loads=(load,))]
    with pytest.raises(t2a.PlanError, match="names must differ"):
        check_stability(plan, loads=twice)
    with pytest.raises(t2a.PlanError, match="got tuple"):
        check_stability(plan, loads=[((0, 0, -1), (0, 0, 0.2))])


# --- a property: loads proportional to the weights -------------------------------------

_STEPS = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]


@st.composite
def small_structures(draw):
    """2 to 7 face-connected cubes grown from one on the plate, in a 4 × 4 × 4 box,
    with panels on the faces pointing in a random set of directions."""
    cubes = {(1, 1, 0)}
    for _ in range(draw(st.integers(1, 6))):
        base = draw(st.sampled_from(sorted(cubes)))
        dx, dy, dz = draw(st.sampled_from(_STEPS))
        cell = (base[0] + dx, base[1] + dy, base[2] + dz)
        if all(0 <= v < 4 for v in cell):
            cubes.add(cell)
    occ = np.zeros((4, 4, 4), bool)
    occ[tuple(np.array(sorted(cubes)).T)] = True
    occ = occ[:, :, : max(c[2] for c in cubes) + 1]
    directions = draw(st.sets(st.sampled_from(["+x", "-x", "+y", "-y", "+z"]), max_size=3))
    return occ, sorted(directions)


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(small_structures(), st.floats(0.1, 5.0))
def test_loads_of_k_times_each_weight_divide_the_margin_by_one_plus_k(structure, k):
    """Every component loaded with k times its own weight at its centre is gravity
    times 1 + k: the margin (a factor on all loads) is the gravity margin / (1 + k);
    infinite and zero margins stay so."""
    occ, directions = structure
    plan = plan_of(occ, *directions)
    mass = np.where(plan.types == 0, LIB.cube_mass, LIB.panel_mass)
    loads = [
        t2a.Load(force=(0.0, 0.0, -k * m * G), at=tuple(float(v) for v in c.pose[:3]))
        for m, c in zip(mass, plan.components, strict=True)
    ]
    report = check_stability(plan, sequence="none", loads=loads)
    (case,) = report.load_cases
    expected = report.margin / (1 + k)
    if math.isinf(report.margin) or report.margin == 0.0:
        assert case.margin == report.margin
    else:
        assert case.margin == pytest.approx(expected, rel=1e-6)
    assert case.stable is (case.margin >= 1 - 1e-9)
