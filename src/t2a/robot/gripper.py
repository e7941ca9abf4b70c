"""Gripper geometry and the grasp conventions: where the TCP goes on a component.

Conventions (all frames right-handed, metres):

- The **TCP** frame is ``Gripper.tcp`` in ``tool0``; its z axis points out of
  the fingers (the direction the gripper moves to grasp) and its x axis is the
  closing direction of the fingers.
- A **cube** is grasped from above by the grasp feature on its top face: the
  TCP sits at the centre of the top face with its z axis pointing down into the
  cube. At the S0 feeder the cube stands upright, so picking is from above too.
- A **panel** is grasped on its outer face (the face pointing along the
  panel normal, its frame z): the TCP sits at the centre of that face, TCP z =
  −normal. In the S1 stack a panel lies flat with its normal up, so it is
  picked from above; it is placed along ``Component.approach``.
- Both are symmetric under quarter turns about their z axis (half turns for
  a panel that is not square), so the gripper may turn by ``yaw_index · 90°``
  about the TCP z axis; the checks pick the turn the arm reaches best.

`grasp_offset` returns the TCP in the component frame; the held component in
the TCP frame is its inverse.

Gripper shapes are coarse boxes for collision checking: a body from the
flange to the finger base, and a finger block at the open width. Robotiq's
exact dimensions are not in our sources; these are documented approximations
(Hand-E body about 90 × 70 mm, fingers 40 mm; 2F-85 body about 140 × 70 mm,
fingers 50 mm).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from t2a.models import ComponentLibrary, Gripper
from t2a.robot.frames import held_size, pose_to_matrix

__all__ = [
    "MAX_GRASP_SHIFT",
    "MAX_GRASP_TILT",
    "GripperShape",
    "grasp_candidates",
    "grasp_offset",
    "grasp_shifts",
    "gripper_shape",
    "held_size",
    "holding_transform",
    "pick_grasp",
    "pick_shift",
    "turn_in_plane",
    "yaw_indices",
]


@dataclass(frozen=True)
class GripperShape:
    """Collision boxes of a gripper, in the TCP frame (z out of the fingers).

    Args:
        body: (x, y, z) size of the body box (m); it spans from the flange to
            ``finger_length`` before the TCP.
        finger_length: length of the fingers along TCP z (m).
        finger_thickness: size of one finger along the closing axis (m).
        finger_depth: size of a finger across the closing axis (m).
        mass: gripper mass (kg).
    """

    body: tuple[float, float]
    finger_length: float
    finger_thickness: float
    finger_depth: float
    mass: float

    def boxes(self, gripper: Gripper, width: float) -> list[tuple[np.ndarray, np.ndarray]]:
        """``(size (3,), pose 4x4 in the TCP frame)`` of the body and the finger block."""
        tcp_z = float(gripper.tcp[2])
        body_len = max(tcp_z - self.finger_length, 0.01)
        body = np.eye(4)
        body[2, 3] = -self.finger_length - body_len / 2
        fingers = np.eye(4)
        fingers[2, 3] = -self.finger_length / 2
        return [
            (np.array([*self.body, body_len]), body),
            (
                np.array(
                    [width + 2 * self.finger_thickness, self.finger_depth, self.finger_length]
                ),
                fingers,
            ),
        ]


_SHAPES = {
    "hand-e": GripperShape((0.09, 0.07), 0.04, 0.01, 0.02, 1.0),
    "2f-85": GripperShape((0.14, 0.07), 0.05, 0.012, 0.022, 0.925),
}


def gripper_shape(gripper: Gripper) -> GripperShape:
    """The collision shape of ``gripper.model``, with ``gripper.body`` when it is given."""
    shape = _SHAPES[gripper.model]
    if gripper.body is None:
        return shape
    return dataclasses.replace(shape, body=(float(gripper.body[0]), float(gripper.body[1])))


def yaw_indices(kind: str, library: ComponentLibrary) -> tuple[int, ...]:
    """The quarter turns about the TCP z axis under which the component looks the same."""
    if kind == "panel" and library.panel_size[0] != library.panel_size[1]:
        return (0, 2)
    return (0, 1, 2, 3)


#: How far the grasp may move off the centre of a panel's outer face, as a fraction
#: of the panel side along each in-plane axis: the panel's gripping openings run
#: from the centre to 0.3 of a side either way (a parameter: set it for your panels).
MAX_GRASP_SHIFT = 0.3

#: How far (rad) the gripper may tilt off a vertical panel's normal, the tool
#: coming down onto the panel: the fingers' play in the gripping openings.
MAX_GRASP_TILT = math.radians(30)


def grasp_offset(
    kind: str,
    library: ComponentLibrary,
    yaw_index: int = 0,
    shift: tuple[float, float] | np.ndarray = (0.0, 0.0),
    tilt: tuple[float, float] | np.ndarray = (0.0, 0.0),
) -> np.ndarray:
    """The TCP pose (4x4) in the component frame for a grasp turned ``yaw_index`` quarters.

    The TCP sits on the top face (cube) or outer face (panel), ``shift`` (x, y in
    the component frame, m) from its centre, its z axis pointing into the
    component, tilted by the in-plane rotation vector ``tilt`` (x, y in the
    component frame, rad) about the grasp point. Cubes are gripped centred and
    straight (leave ``shift`` and ``tilt`` zero).
    """
    half = 0.5 * (library.cube_edge if kind == "structural" else library.panel_thickness)
    at = pose_to_matrix([float(shift[0]), float(shift[1]), half, float(tilt[0]), float(tilt[1]), 0])
    flip = pose_to_matrix([0.0, 0.0, 0.0, math.pi, 0.0, 0.0])
    yaw = pose_to_matrix([0.0, 0.0, 0.0, 0.0, 0.0, yaw_index * math.pi / 2])
    return at @ flip @ yaw


def holding_transform(
    kind: str,
    library: ComponentLibrary,
    yaw_index: int,
    shift: tuple[float, float] | np.ndarray = (0.0, 0.0),
    tilt: tuple[float, float] | np.ndarray = (0.0, 0.0),
) -> np.ndarray:
    """The part in the TCP frame when grasped with quarter turn ``yaw_index`` (4x4).

    ``shift`` is the grasp point's offset from the gripped face's centre (component
    frame x, y, m) and ``tilt`` the tool's tilt (in-plane rotation vector, rad); see
    `grasp_offset`, whose inverse this is.
    """
    return np.linalg.inv(grasp_offset(kind, library, yaw_index, shift, tilt))


def turn_in_plane(vector: tuple[float, float] | np.ndarray, quarters: int) -> np.ndarray:
    """An in-plane (x, y) vector turned by ``quarters`` quarter turns about z."""
    a = quarters * math.pi / 2
    c, s = math.cos(a), math.sin(a)
    x, y = float(vector[0]), float(vector[1])
    return np.array([c * x - s * y, s * x + c * y])


def pick_shift(
    shift_place: tuple[float, float] | np.ndarray, yaw_pick: int, yaw_place: int
) -> np.ndarray:
    """The grasp shift at the pick (source frame) that holds the part as ``shift_place`` does.

    A grasp turned ``yaw_pick`` at the source and ``yaw_place`` at the target holds
    the part turned by ``(yaw_place - yaw_pick)`` quarters about its normal (a
    symmetry); the point gripped must turn with it, so the shift in the source
    frame is ``shift_place`` turned by that many quarters.
    """
    return turn_in_plane(shift_place, yaw_place - yaw_pick)


def pick_grasp(
    kind: str,
    library: ComponentLibrary,
    yaw_pick: int,
    yaw_place: int,
    shift: tuple[float, float] | np.ndarray,
    tilt: tuple[float, float] | np.ndarray,
) -> np.ndarray:
    """The TCP in the component frame (4x4) at the pick, for a grasp given at the place.

    ``shift`` (m) and ``tilt`` (rad) are the grasp's at the place, turned
    ``yaw_place`` quarters; at the pick, turned ``yaw_pick``, both turn with the
    part (`pick_shift`), so the gripper holds the same point the same way.
    """
    return grasp_offset(
        kind,
        library,
        yaw_pick,
        pick_shift(shift, yaw_pick, yaw_place),
        pick_shift(tilt, yaw_pick, yaw_place),
    )


def grasp_shifts(
    library: ComponentLibrary,
    rotation: np.ndarray,
    max_fraction: float = MAX_GRASP_SHIFT,
    away: np.ndarray | None = None,
) -> list[np.ndarray]:
    """Off-centre grasp candidates for a panel, best first: shifts (x, y) in its frame (m).

    Eight in-plane directions (the panel axes and diagonals) at ``max_fraction``
    and half of it of the panel side. They are ordered by how far they move the
    grasp up in the build frame (away from a surface below a vertical panel),
    then along ``away`` (a build-frame direction to free space, e.g. towards the
    robot), then the larger shift first.

    Args:
        library: the component library (panel size).
        rotation: the panel's target rotation (3x3) in the build frame.
        max_fraction: the largest shift per in-plane axis as a fraction of the
            panel side (see `MAX_GRASP_SHIFT`).
        away: optional unit build-frame vector breaking ties between directions.
    """
    if max_fraction <= 0:
        return []
    w, h = library.panel_size
    out = []
    for dx, dy in ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)):
        for frac in (max_fraction, max_fraction / 2):
            shift = np.array([dx * frac * w, dy * frac * h])
            world = rotation[:, :2] @ shift
            n = float(np.linalg.norm(world))
            up = round(world[2] / n, 6)
            side = 0.0 if away is None else round(float(world @ away) / n, 6)
            out.append((-up, -side, -n, shift))
    out.sort(key=lambda t: t[:3])
    return [t[3] for t in out]


def grasp_candidates(
    library: ComponentLibrary,
    rotation: np.ndarray,
    max_shift: float = MAX_GRASP_SHIFT,
    max_tilt: float = MAX_GRASP_TILT,
    away: np.ndarray | None = None,
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Off-centre and tilted grasps for a panel, best first: ``(shift (m), tilt (rad))``.

    First the shifts of `grasp_shifts` with the tool square to the panel; then,
    for a panel whose plane is not horizontal, tilts of a third, two thirds and
    all of ``max_tilt`` that bring the tool down onto the panel from above (the
    wrist higher, away from a surface below), centred and with the best shift.
    Both are in-plane vectors in the panel frame (`grasp_offset`).
    """
    shifts = grasp_shifts(library, rotation, max_shift, away)
    zero = np.zeros(2)
    out = [(s, zero) for s in shifts]
    up = rotation.T @ np.array([0.0, 0.0, 1.0])  # build z in the panel frame
    n = float(np.hypot(up[0], up[1]))
    if max_tilt > 0 and n > 1e-6:
        axis = np.array([-up[1], up[0]]) / n  # z x up: turns the tool z towards down
        best = shifts[0] if shifts else zero
        for frac in (1 / 3, 2 / 3, 1.0):
            for s in (zero, best):
                out.append((s, axis * max_tilt * frac))
    return out
