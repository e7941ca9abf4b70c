"""`CellEnvelope`: how large a structure a cell can hold and its arm can build, found cheaply.

The envelope is a screen, run before any plan exists: it bounds the
structure's footprint on the plate and its height, so that a build size can be
chosen (or refused) in milliseconds instead of after minutes of robot
checking. It is necessary, not sufficient: a structure inside the envelope may
still fail the full check (`t2a.check_plan`) on a panel the arm cannot reach or
a collision, but one outside it cannot be built as planned.

All lengths are metres in the build frame (origin at the plate centre on its
top face, z up); with a turntable the plate axis is the build z axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from t2a.models import Cell, ComponentLibrary

__all__ = ["FOOTPRINT_MARGIN", "CellEnvelope", "cell_envelope"]

#: How far (m) every cube corner stays inside the plate's edge: room for a 5 mm side
#: panel and as much again for placement play.
FOOTPRINT_MARGIN = 0.01

#: Resolution (m) of the reach height search.
_HEIGHT_TOLERANCE = 0.005
#: Turntable angles tried per radius (evenly over the full turn).
_ANGLES = 24
#: Radii (as fractions of the footprint radius) at which the height is screened.
_RADII = (0.0, 1 / 3, 2 / 3, 1.0)
#: A TCP height (m above the plate) no arm t2a knows reaches, the top of the search.
_HEIGHT_CEILING = 4.0

_CACHE: dict[tuple[str, str], CellEnvelope] = {}


@dataclass(frozen=True)
class CellEnvelope:
    """The footprint and the height a structure must keep to in a cell.

    **Footprint.** A structure fits the plate when every corner of its cubes, as
    the planner places them (seen from above: voxel centres plus or minus half
    a pitch in x and y), lies within ``radius`` of the plate axis (with a
    turntable: its top's radius less `FOOTPRINT_MARGIN`), or, for a fixed
    plate, within ``half_extents`` of its centre (the plate's half sides less the
    margin).

    **Height.** ``max_height`` is the highest top (m above the plate) a stack of
    cubes may have so that a cube placed top-down on it and a panel lying on
    that cube can both be placed: the arm must reach the TCP's place pose (the
    top face's centre, tool pointing down) and its pre-place ``cell.safe_height``
    above, by inverse kinematics within the joint limits. With a turntable it is
    the lowest, over radii from the axis to ``radius``, of the highest such top
    at the best turntable angle for that radius (the table turns a cube towards
    the arm); for a fixed plate it is measured over the plate centre. It is 0
    when not even the first layer can be placed there. Reachability along a
    vertical line is taken to be one interval starting at the plate, as it is
    for a floor-mounted arm beside the plate.

    Attributes:
        radius: largest distance of a cube corner from the plate axis (m), with a
            turntable; None for a fixed plate.
        half_extents: largest |x| and |y| of a cube corner (m) on a fixed plate;
            None with a turntable.
        max_height: highest structure top the arm builds (m above the plate).
        margin: the footprint margin used (m).
        plate: the plate in words, for messages ("the turntable's top is 0.6 m in
            radius").
    """

    radius: float | None
    half_extents: tuple[float, float] | None
    max_height: float
    margin: float
    plate: str

    def footprint_problem(self, corners: np.ndarray) -> str | None:
        """Why cube corners (n, 2) (build x, y, m) are off the plate, or None when they fit.

        The text completes "... would put cube corners ...", e.g. ``"0.71 m from the
        turntable axis (limit 0.58 m)"``.
        """
        pts = np.asarray(corners, dtype=float).reshape(-1, 2)
        if not len(pts):
            return None
        if self.radius is not None:
            far = float(np.hypot(pts[:, 0], pts[:, 1]).max())
            if far <= self.radius + 1e-9:
                return None
            far_text, limit_text = _distinct(far, self.radius)
            return f"{far_text} m from the turntable axis (limit {limit_text} m)"
        assert self.half_extents is not None
        reach = np.abs(pts).max(axis=0)
        hx, hy = self.half_extents
        if reach[0] <= hx + 1e-9 and reach[1] <= hy + 1e-9:
            return None
        (x_text, hx_text), (y_text, hy_text) = _distinct(reach[0], hx), _distinct(reach[1], hy)
        return (
            f"{x_text} m and {y_text} m (x, y) from the plate centre "
            f"(limits {hx_text} m and {hy_text} m)"
        )

    def height_problem(self, top: float) -> str | None:
        """Why a structure whose top is ``top`` m above the plate is too tall, or None."""
        if top <= self.max_height + 1e-9:
            return None
        top_text, limit_text = _distinct(top, self.max_height)
        return (
            f"its top would be {top_text} m above the plate, and the arm places a cube "
            f"top-down at most {limit_text} m up"
        )


def cell_envelope(cell: Cell, library: ComponentLibrary) -> CellEnvelope:
    """The `CellEnvelope` of ``cell`` for the components of ``library`` (cached).

    The first call for a cell and library runs a few hundred inverse kinematics
    solutions (well under half a second); later calls return the cached value.
    """
    key = (cell.model_dump_json(), library.model_dump_json())
    found = _CACHE.get(key)
    if found is None:
        found = _CACHE[key] = _measure(cell, library)
    return found


def _measure(cell: Cell, library: ComponentLibrary) -> CellEnvelope:
    margin = FOOTPRINT_MARGIN
    table = cell.turntable
    if table is not None:
        radius = max(table.radius - margin, 0.0)
        half = None
        plate = f"the turntable's top is {table.radius:g} m in radius"
        points = [(r * radius, True) for r in _RADII]
    else:
        w, d = cell.plate_size
        radius = None
        half = (max(w / 2 - margin, 0.0), max(d / 2 - margin, 0.0))
        plate = f"the plate is {w:g} m x {d:g} m"
        points = [(0.0, False)]
    reach = _Reach(cell, library)
    height = math.inf
    for rho, turning in points:
        height = reach.best_top(rho, turning, height)
    return CellEnvelope(
        radius=radius,
        half_extents=half,
        max_height=max(height - library.panel_thickness, 0.0),
        margin=margin,
        plate=plate,
    )


class _Reach:
    """Top-down cube places over the plate: which TCP heights the arm reaches."""

    def __init__(self, cell: Cell, library: ComponentLibrary) -> None:
        from t2a.robot.frames import pose_to_matrix
        from t2a.robot.gripper import grasp_offset
        from t2a.robot.kinematics import URArm

        self.arm = URArm(cell.robot)
        self.cell = cell
        self.edge = library.cube_edge
        self.base = pose_to_matrix(cell.base_pose)
        self.base_inv = np.linalg.inv(self.base)
        self.tcp_inv = np.linalg.inv(pose_to_matrix(cell.gripper.tcp))
        self.grasp = grasp_offset("structural", library, 0)
        self.seed = np.asarray(cell.home_q, float)

    def reaches(self, x: float, y: float, tcp_z: float) -> bool:
        """Whether the TCP reaches down onto a cube top at cell (x, y, ``tcp_z``) (m).

        A cube the turntable has turned there counts the same: turning only changes
        the cube's yaw, which the last wrist joint (a full turn either way) absorbs.
        """
        cube = np.eye(4)
        cube[:3, 3] = (x, y, tcp_z - self.edge / 2)
        place = self.base_inv @ cube @ self.grasp
        pre = self.base_inv @ _lift(self.cell.safe_height) @ cube @ self.grasp
        q = self.arm.ik(pre @ self.tcp_inv, self.seed)
        if q is None or self.arm.ik(place @ self.tcp_inv, q) is None:
            return False
        self.seed = q
        return True

    def highest(self, x: float, y: float, below: float) -> float:
        """The highest TCP height (m, to `_HEIGHT_TOLERANCE`) reached at (x, y) under ``below``.

        0 when the TCP does not reach even the top of the first layer.
        """
        lo, hi = self.edge, min(below, _HEIGHT_CEILING)
        if hi <= lo or not self.reaches(x, y, lo):
            return 0.0
        if self.reaches(x, y, hi):
            return hi
        while hi - lo > _HEIGHT_TOLERANCE:
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if self.reaches(x, y, mid) else (lo, mid)
        return lo

    def best_top(self, rho: float, turning: bool, limit: float) -> float:
        """min(``limit``, the highest TCP height at radius ``rho`` at its best table angle).

        Angles are tried nearest the robot's base first; the first that reaches
        ``limit`` ends the search (it cannot lower the minimum).
        """
        count = _ANGLES if turning and rho > 0 else 1
        angles = np.linspace(-math.pi, math.pi, count, endpoint=False)
        spots = [(rho * math.cos(a), rho * math.sin(a)) for a in angles]
        bx, by = float(self.base[0, 3]), float(self.base[1, 3])
        spots.sort(key=lambda p: math.hypot(p[0] - bx, p[1] - by))
        if math.isfinite(limit) and any(self.reaches(x, y, limit) for x, y in spots):
            return limit
        return min(max(self.highest(x, y, limit) for x, y in spots), limit)


def _distinct(value: float, limit: float) -> tuple[str, str]:
    """``value`` and ``limit`` (m) printed to centimetres, or finer when they would read alike."""
    for digits in (2, 3, 4):
        a, b = f"{value:.{digits}f}", f"{limit:.{digits}f}"
        if a != b:
            return a, b
    return a, b


def _lift(height: float) -> np.ndarray:
    """A move straight up by ``height`` (m) in the cell frame (4x4)."""
    out = np.eye(4)
    out[2, 3] = height
    return out
