"""The PyBullet world of one simulated build: the arm with its gripper, plate, sources, parts.

The UR arm is the URDF of `t2a.robot.urdf` with the gripper's boxes and a
``tcp`` frame appended, loaded in DIRECT mode (no display) with its base at the
cell's Base frame; the plate (or the turntable's disc), the S0 feeder and the
S1 stack are static boxes; parts are boxes a little smaller than the part
(the check's margin), dynamic until they are placed. Poses are 4x4 in the
cell frame (m); the table's angle is in rad about the build z axis.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from t2a.models import AssemblyPlan, Cell
from t2a.robot.frames import held_size, pose_to_matrix, table_turn
from t2a.robot.gripper import gripper_shape
from t2a.robot.urdf import JOINT_NAMES, ur_urdf

__all__ = ["World", "quaternion", "transform"]


def quaternion(rot: np.ndarray) -> list[float]:
    """A rotation matrix (3x3) as PyBullet's quaternion."""
    return list(Rotation.from_matrix(rot).as_quat())  # x, y, z, w like PyBullet


def transform(pos: Sequence[float], quat: Sequence[float]) -> np.ndarray:
    """A PyBullet position (m) and quaternion as a 4x4 matrix."""
    out = np.eye(4)
    out[:3, :3] = Rotation.from_quat(quat).as_matrix()
    out[:3, 3] = pos
    return out


def _box_xml(name: str, parent: str, pose: np.ndarray, size: np.ndarray, mass: float) -> str:
    """A box link of ``size`` (m) and ``mass`` (kg) fixed to ``parent`` at ``pose`` (4x4)."""
    xyz = " ".join(f"{v:.9g}" for v in pose[:3, 3])
    rpy = " ".join(f"{v:.9g}" for v in Rotation.from_matrix(pose[:3, :3]).as_euler("xyz"))
    dims = " ".join(f"{v:.9g}" for v in size)
    i = mass * float(np.mean(size) ** 2) / 6.0
    geom = f'<geometry><box size="{dims}"/></geometry>'
    return (
        f'<link name="{name}"><visual>{geom}<material name="grey"><color rgba="0.3 0.3 0.35 1"/>'
        f"</material></visual><collision>{geom}</collision>"
        f'<inertial><mass value="{mass:.9g}"/><inertia ixx="{i:.9g}" ixy="0" ixz="0" '
        f'iyy="{i:.9g}" iyz="0" izz="{i:.9g}"/></inertial></link>'
        f'<joint name="{parent}-{name}" type="fixed"><parent link="{parent}"/>'
        f'<child link="{name}"/><origin xyz="{xyz}" rpy="{rpy}"/></joint>'
    )


def _robot_urdf(cell: Cell) -> str:
    """The arm's URDF with the gripper boxes and a ``tcp`` frame fixed to ``tool0``."""
    text = ur_urdf(cell.robot)
    tiny = (
        '<inertial><mass value="0.001"/><inertia ixx="1e-7" ixy="0" ixz="0" iyy="1e-7" '
        'iyz="0" izz="1e-7"/></inertial>'
    )
    for name in ("base_link", "flange", "tool0", "base"):  # PyBullet wants every link massive
        text = text.replace(f'<link name="{name}"></link>', f'<link name="{name}">{tiny}</link>')
    tool_tcp = pose_to_matrix(cell.gripper.tcp)
    shape = gripper_shape(cell.gripper)
    extra = []
    for k, (size, pose) in enumerate(shape.boxes(cell.gripper, cell.gripper.open_width)):
        extra.append(_box_xml(f"gripper_{k}", "tool0", tool_tcp @ pose, size, shape.mass / 2))
    xyz = " ".join(f"{v:.9g}" for v in tool_tcp[:3, 3])
    rpy = " ".join(f"{v:.9g}" for v in Rotation.from_matrix(tool_tcp[:3, :3]).as_euler("xyz"))
    extra.append(
        '<link name="tcp"><inertial><mass value="0.001"/><inertia ixx="1e-7" ixy="0" ixz="0" '
        'iyy="1e-7" iyz="0" izz="1e-7"/></inertial></link>'
        f'<joint name="tool0-tcp" type="fixed"><parent link="tool0"/><child link="tcp"/>'
        f'<origin xyz="{xyz}" rpy="{rpy}"/></joint>'
    )
    return text.replace("</robot>", "\n".join(extra) + "\n</robot>")


class World:
    """One PyBullet world for one run."""

    def __init__(
        self, plan: AssemblyPlan, cell: Cell, dt: float, folder: Path, clearance: float
    ) -> None:
        import pybullet
        from pybullet_utils.bullet_client import BulletClient

        self.p = BulletClient(connection_mode=pybullet.DIRECT)
        p = self.p
        # the per-step calls go to the module directly: BulletClient wraps every call
        self._raw = pybullet
        self._cid = p._client
        p.setGravity(0, 0, -9.81)
        p.setTimeStep(dt)
        p.setPhysicsEngineParameter(numSolverIterations=50)
        self.plan, self.cell, self.lib = plan, cell, plan.library
        self.clearance = clearance  # m per side, the check's margin: flush parts keep its gap
        urdf = folder / "robot.urdf"
        urdf.write_text(_robot_urdf(cell))
        # base_link = Base turned by π about z (see t2a.robot.urdf)
        base = pose_to_matrix(cell.base_pose) @ pose_to_matrix([0, 0, 0, 0, 0, math.pi])
        self.robot = p.loadURDF(
            str(urdf),
            basePosition=list(base[:3, 3]),
            baseOrientation=quaternion(base[:3, :3]),
            useFixedBase=True,
            flags=p.URDF_USE_INERTIA_FROM_FILE,
        )
        names = {}
        for j in range(p.getNumJoints(self.robot)):
            info = p.getJointInfo(self.robot, j)
            names[info[1].decode()] = j
            names["link:" + info[12].decode()] = j
        self.joints = [names[n] for n in JOINT_NAMES]
        self.tcp_link = names["link:tcp"]
        self.robot_links = list(range(-1, p.getNumJoints(self.robot)))
        t = cell.plate_thickness
        plate_rgba = (0.8, 0.8, 0.75, 1)
        if cell.turntable is None:
            w, d = cell.plate_size
            self.plate = self.static_box([0, 0, -t / 2], np.eye(3), [w, d, t], plate_rgba)
        else:
            r = cell.turntable.radius
            col = p.createCollisionShape(p.GEOM_CYLINDER, radius=r, height=t)
            vis = p.createVisualShape(p.GEOM_CYLINDER, radius=r, length=t, rgbaColor=plate_rgba)
            self.plate = p.createMultiBody(0, col, vis, basePosition=[0, 0, -t / 2])
        #: the turntable's angle now (rad)
        self.angle = 0.0
        # placed parts turning with the table: bodies and their build-frame poses
        self._turning: list[int] = []
        self._build_pos: list[np.ndarray] = []
        self._build_quat: list[np.ndarray] = []
        lib = self.lib
        s0 = pose_to_matrix(cell.s0_pose)
        top = float(s0[2, 3]) - lib.cube_edge / 2
        floor = -t
        height = max(top - floor, 0.01)
        self.feeder = self.static_box(
            [s0[0, 3], s0[1, 3], floor + height / 2],
            s0[:3, :3],
            [0.3, 0.3, height],
            (0.4, 0.5, 0.6, 1),
        )
        self.stack: int | None = None
        self.picked = 0
        self.set_stack(0)

    def static_box(
        self, pos: Sequence[float], rot: np.ndarray, size: Sequence[float], rgba: Any = None
    ) -> int:
        p = self.p
        half = [s / 2 for s in size]
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half)
        vis = p.createVisualShape(
            p.GEOM_BOX, halfExtents=half, rgbaColor=rgba or (0.7, 0.7, 0.7, 1)
        )
        return p.createMultiBody(
            0, col, vis, basePosition=list(pos), baseOrientation=quaternion(rot)
        )

    def part(self, kind: str, pose: np.ndarray, mass: float, static: bool = False) -> int:
        p = self.p
        size = held_size(kind, self.lib)
        half = list(size / 2)
        # real parts have clearance: the collision box is a little smaller than the part
        col = p.createCollisionShape(
            p.GEOM_BOX, halfExtents=list(np.maximum(size / 2 - self.clearance, 1e-4))
        )
        rgba = (0.85, 0.55, 0.2, 1) if kind == "structural" else (0.2, 0.5, 0.85, 1)
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=rgba)
        body = p.createMultiBody(
            0.0 if static else mass,
            col,
            vis,
            basePosition=list(pose[:3, 3]),
            baseOrientation=quaternion(pose[:3, :3]),
        )
        p.changeDynamics(body, -1, lateralFriction=self.lib.friction)
        return body

    def set_stack(self, picked: int) -> None:
        """The S1 stack and its stand below the current top panel, down to the floor (static).

        The floor is the plate's underside; the last panel of a stack rests on the stand.
        """
        p, cell, lib = self.p, self.cell, self.lib
        if self.stack is not None:
            p.removeBody(self.stack)
            self.stack = None
        s1 = pose_to_matrix(cell.pick_pose(1, picked, lib.panel_thickness))
        top = s1[2, 3] - lib.panel_thickness / 2
        h = top + cell.plate_thickness
        if h <= 1e-6:
            return
        w, d = lib.panel_size
        self.stack = self.static_box(
            [s1[0, 3], s1[1, 3], top - h / 2], s1[:3, :3], [w, d, h], (0.3, 0.4, 0.8, 1)
        )

    def set_arm(self, q: np.ndarray, qd: np.ndarray) -> None:
        self._raw.resetJointStatesMultiDof(
            self.robot,
            self.joints,
            targetValues=[[float(v)] for v in q],
            targetVelocities=[[float(w)] for w in qd],
            physicsClientId=self._cid,
        )

    def step(self) -> None:
        self._raw.stepSimulation(physicsClientId=self._cid)

    def contact_points(self, body: int) -> Any:
        return self._raw.getContactPoints(bodyA=body, physicsClientId=self._cid)

    def tcp_pose(self) -> np.ndarray:
        st = self.p.getLinkState(self.robot, self.tcp_link, computeForwardKinematics=True)
        return transform(st[4], st[5])

    def body_pose(self, body: int) -> np.ndarray:
        pos, quat = self.p.getBasePositionAndOrientation(body)
        return transform(pos, quat)

    def fix_on_table(self, body: int, pose: np.ndarray) -> None:
        """Let a static part at ``pose`` (cell frame, now) turn with the table."""
        build = table_turn(-self.angle) @ pose
        self._turning.append(body)
        self._build_pos.append(build[:3, 3])
        self._build_quat.append(Rotation.from_matrix(build[:3, :3]).as_quat())

    def unfix(self, body: int) -> None:
        """Stop turning ``body`` with the table (a part taken off the structure)."""
        k = self._turning.index(body)
        del self._turning[k], self._build_pos[k], self._build_quat[k]

    def turn_table(self, angle: float) -> None:
        """Stand the plate and every placed part turned by ``angle`` (rad) about build z."""
        if angle == self.angle:
            return
        self.angle = float(angle)
        turn = Rotation.from_euler("z", self.angle)
        reset = self._raw.resetBasePositionAndOrientation
        cid = self._cid
        reset(
            self.plate,
            [0.0, 0.0, -self.cell.plate_thickness / 2],
            turn.as_quat(),
            physicsClientId=cid,
        )
        if not self._turning:
            return
        pos = np.asarray(self._build_pos) @ turn.as_matrix().T
        quat = (turn * Rotation.from_quat(np.asarray(self._build_quat))).as_quat()
        for body, xyz, xyzw in zip(self._turning, pos.tolist(), quat.tolist()):
            reset(body, xyz, xyzw, physicsClientId=cid)

    def join(self, parent: int, link: int, child: int, rel: np.ndarray, force: float) -> int:
        """Hold ``child`` at ``rel`` (4x4) in the frame of ``parent``'s ``link`` (-1: its
        base) by a fixed constraint of at most ``force`` (N); the constraint's id."""
        p = self.p
        joint = p.createConstraint(
            parent,
            link,
            child,
            -1,
            p.JOINT_FIXED,
            [0, 0, 0],
            list(rel[:3, 3]),
            [0, 0, 0],
            quaternion(rel[:3, :3]),
        )
        p.changeConstraint(joint, maxForce=force)
        return joint

    def ignore_robot(self, body: int) -> None:
        for link in self.robot_links:
            self.p.setCollisionFilterPair(self.robot, body, link, -1, 0)
