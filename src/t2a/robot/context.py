"""What every step of `t2a.robot.check_plan` reads: the settings and the plan in the cell.

`CheckSettings` is the check's one frozen value of options. `CheckContext` is
the fixed geometry of one plan in one cell, computed once: the arm, the
collision scene, the robot Base and TCP transforms, the structure's height
before each component, the lever arms that turn joint motion into point
travel, and the turntable's stops. Frames: poses named ``*_base`` are 4x4 TCP
poses in the robot Base frame; build poses are in the build frame (m, rad).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from t2a.models import AssemblyPlan, Cell, ComponentLibrary
from t2a.models.feasibility import MotionLimits
from t2a.robot.collision import CollisionScene
from t2a.robot.corners import inside_corners
from t2a.robot.frames import held_size, pose_to_matrix
from t2a.robot.gripper import MAX_GRASP_SHIFT, MAX_GRASP_TILT, grasp_offset
from t2a.robot.kinematics import URArm

__all__ = ["CheckContext", "CheckSettings"]


@dataclass(frozen=True)
class CheckSettings:
    """How `t2a.robot.check_plan` checks (the arguments of the same names there).

    Attributes:
        margin: shrink of component boxes per side (m).
        resolution: largest point travel between collision samples on transit
            moves, and the IK point spacing on straight moves (m).
        gripper_time: seconds per gripper close or open.
        max_grasp_shift: off-centre grasp limit, a fraction of the panel side.
        max_grasp_tilt: tool tilt limit off a vertical panel's normal (rad).
        max_tries: grasp candidates (quarter turns and arm branches) tried per move.
        max_grasp_tries: off-centre or tilted grasps whose motion is checked, per component.
        max_angles: table angles within reach whose standing-still screen runs, per
            component, for the centred grasp (the others are not tried).
        max_angle_tries: table angles whose full motion check runs, per component,
            for the centred grasp.
        max_grasp_angles: table angles at which a panel's off-centre and tilted
            grasps are searched, per component.
        max_grasp_screens: those grasps screened standing still, per component.
        max_grasp_searches: failing panels per plan that get that search; past
            them failures are taken to be systematic (a cell or plan to change) and
            further panels fail without it, so a plan that cannot be built stays cheap.
        coarse_samples: evenly spaced samples of a joint move checked before the dense walk.
        max_line_jump: largest joint change (rad) between neighbouring IK points of
            a straight move before it counts as passing a singularity.
    """

    margin: float = 0.001
    resolution: float = 0.01
    gripper_time: float = 0.5
    max_grasp_shift: float = MAX_GRASP_SHIFT
    max_grasp_tilt: float = MAX_GRASP_TILT
    max_tries: int = 8
    max_grasp_tries: int = 12
    max_angles: int = 6
    max_angle_tries: int = 3
    max_grasp_angles: int = 2
    max_grasp_screens: int = 24
    max_grasp_searches: int = 6
    coarse_samples: int = 9
    max_line_jump: float = 0.1


class CheckContext:
    """One plan in one cell, as the checks see it; set once, never changed.

    Args:
        plan: the plan (build frame), after any placement on the plate.
        cell: the robot cell.
        arm: the arm model.
        limits: the motion limits the segments are timed with.
        settings: the check's settings.

    Attributes:
        scene: the collision scene (its state is set per check, `t2a.robot.state`).
        base, base_inv: the robot Base frame in the build frame and its inverse (4x4).
        tcp, tcp_inv: the TCP in ``tool0`` and its inverse (4x4).
        tops: highest point (build z, m) of the structure before each component,
            and after all of them (``tops[-1]``).
        corners: panel -> earlier panels it meets at an inside corner.
        lever: per joint, the farthest any point of the arm and tool can be from
            its axis (m): joint motion (rad) times it bounds point travel.
        stops: the turntable angles the structure may stand at (rad).
    """

    def __init__(
        self,
        plan: AssemblyPlan,
        cell: Cell,
        arm: URArm,
        limits: MotionLimits,
        settings: CheckSettings,
    ) -> None:
        self.plan, self.cell, self.arm, self.limits = plan, cell, arm, limits
        self.settings = settings
        self.lib: ComponentLibrary = plan.library
        self.base = pose_to_matrix(cell.base_pose)
        self.base_inv = np.linalg.inv(self.base)
        self.tcp = pose_to_matrix(cell.gripper.tcp)
        self.tcp_inv = np.linalg.inv(self.tcp)
        p = arm.params
        tool = float(cell.gripper.tcp[2]) + 0.9 * float(
            max(self.lib.cube_edge, *self.lib.panel_size)
        )
        wrist = p.d5 + p.d6 + tool
        tops = [0.0]
        for c in plan.components:
            rot = pose_to_matrix(c.pose)[:3, :3]
            half = 0.5 * np.abs(rot[2]) @ held_size(c.kind, self.lib)
            tops.append(max(tops[-1], float(c.pose[2] + half)))
        self.tops = tops
        self.lever = np.array(
            [p.reach + tool, p.reach + tool, abs(p.a3) + wrist, wrist, p.d6 + tool, tool]
        )
        self.stops = (0.0,) if cell.turntable is None else tuple(cell.turntable.stops().tolist())

    @cached_property
    def scene(self) -> CollisionScene:
        """The collision scene, built on first use (the cheap screens need none)."""
        return CollisionScene(
            self.arm, self.cell, self.lib, self.plan.components, margin=self.settings.margin
        )

    @cached_property
    def poses(self) -> tuple[np.ndarray, ...]:
        """Each component's target pose in the build frame (4x4), in build order."""
        return tuple(pose_to_matrix(c.pose) for c in self.plan.components)

    @cached_property
    def centred(self) -> dict[str, tuple[np.ndarray, ...]]:
        """The centred grasp (TCP in the part frame, 4x4) per kind, for each quarter turn."""
        kinds = ("structural", "panel")
        return {kind: tuple(grasp_offset(kind, self.lib, k) for k in range(4)) for kind in kinds}

    @cached_property
    def corners(self) -> dict[int, tuple[int, ...]]:
        """Panel -> earlier panels it meets at an inside corner (built on first use)."""
        return inside_corners(self.plan.components, self.lib, self.settings.margin)

    def tcp_base(self, build_pose: np.ndarray) -> np.ndarray:
        """A TCP pose in the build frame (4x4) -> the TCP in the robot Base frame."""
        return self.base_inv @ build_pose

    def ik_tcp(self, tcp_base: np.ndarray, seed: np.ndarray) -> np.ndarray | None:
        """Joint values (rad) putting the TCP at ``tcp_base`` (Base frame), near ``seed``."""
        return self.arm.ik(tcp_base @ self.tcp_inv, seed)

    def tcp_at(self, q: np.ndarray) -> np.ndarray:
        """The TCP (Base frame, 4x4) at joint values ``q`` (rad)."""
        return self.arm.fk(q) @ self.tcp

    def travel(self, q: np.ndarray, q_ref: np.ndarray) -> float:
        """The bound (m) on point travel from joint values ``q_ref`` to ``q`` (rad)."""
        return float(np.abs(q - q_ref) @ self.lever)

    def unreachable(self, tcp_base: np.ndarray) -> str:
        """Why no joint solution puts the TCP at ``tcp_base`` (Base frame), with numbers."""
        x, y, z = tcp_base[:3, 3]
        dist = float(np.hypot(x, y))
        return (
            f"no joint solution within the limits for the TCP at ({x:.3f}, {y:.3f}, {z:.3f}) m "
            f"in the robot Base frame ({dist:.2f} m from the base axis; reach "
            f"{self.arm.params.reach} m to the flange)"
        )
