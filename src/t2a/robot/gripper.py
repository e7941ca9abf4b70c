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

import math
from dataclasses import dataclass

import numpy as np

from t2a.models import ComponentLibrary, Gripper
from t2a.robot.kinematics import pose_to_matrix

__all__ = [
    "GripperShape",
    "grasp_offset",
    "gripper_shape",
    "held_size",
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
    """The collision shape of ``gripper.model``."""
    return _SHAPES[gripper.model]


def held_size(kind: str, library: ComponentLibrary) -> np.ndarray:
    """Box size (x, y, z) in the component frame (m)."""
    if kind == "structural":
        return np.full(3, library.cube_edge)
    w, h = library.panel_size
    return np.array([w, h, library.panel_thickness])


def yaw_indices(kind: str, library: ComponentLibrary) -> tuple[int, ...]:
    """The quarter turns about the TCP z axis under which the component looks the same."""
    if kind == "panel" and library.panel_size[0] != library.panel_size[1]:
        return (0, 2)
    return (0, 1, 2, 3)


def grasp_offset(kind: str, library: ComponentLibrary, yaw_index: int = 0) -> np.ndarray:
    """The TCP pose (4x4) in the component frame for a grasp turned ``yaw_index`` quarters.

    The TCP sits at the centre of the top face (cube) or outer face (panel), its
    z axis pointing into the component.
    """
    half = 0.5 * (library.cube_edge if kind == "structural" else library.panel_thickness)
    flip = pose_to_matrix([0.0, 0.0, half, math.pi, 0.0, 0.0])
    yaw = pose_to_matrix([0.0, 0.0, 0.0, 0.0, 0.0, yaw_index * math.pi / 2])
    return flip @ yaw
