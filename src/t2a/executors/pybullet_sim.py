"""The reference executor: the checked motion replayed in PyBullet.

The UR20 (the URDF of `t2a.robot.urdf` with the gripper's boxes appended),
the plate, the S0 feeder and the S1 stack are loaded in DIRECT mode (no
display). The arm follows the sampled checked trajectory exactly (joint states
set every step, so it moves as commanded and pushes what it meets). Each part
appears at its source as a dynamic body; when the gripper closes it is held by
a fixed constraint at the relative pose it has then; when the gripper opens it
is measured against its target (position and angle, modulo the part's
symmetry), then fixed in place as a static body (magnets), so placed parts stay
out of the dynamic solve. Contacts deeper than ``contact_tolerance`` between
the robot or the held part and anything else are reported as unplanned.

With a turntable (``cell.turntable``) the plate is its round top, a static
disc of the table's radius. During a ``"turn"`` segment the arm stands still
(its joints held) while the table turns from ``table[0]`` to ``table[1]`` along
its speed profile (`t2a.robot.report.turn_angles`), one angle per time step:
the disc and every placed part (static bodies) are moved to their build-frame
poses turned by the angle about the build z axis; the arm, the held part and
everything they touch are checked for contact as in any other motion. A part's
target is its build pose turned by its ``ComponentCheck.table_angle``.

At the end the structure is made dynamic, neighbouring parts joined by fixed
constraints as strong as the magnets, and left to settle under gravity; each
part's displacement is reported, with its final position in the cell frame
(``details["final_positions"]``) against its build pose turned by the table's
final angle (``stats["max_final_error"]``). Frames can be rendered (TinyRenderer) to PNGs
or a GIF.
"""

from __future__ import annotations

import math
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation

from t2a.errors import ExecutionError
from t2a.executors.report import ComponentResult, ExecutionReport
from t2a.executors.validate import check_motion
from t2a.models import AssemblyPlan, Cell, ComponentLibrary
from t2a.robot.collision import inside_corners, table_turn
from t2a.robot.gripper import gripper_shape, held_size
from t2a.robot.kinematics import pose_to_matrix
from t2a.robot.report import FeasibilityReport
from t2a.robot.urdf import JOINT_NAMES, ur_urdf

__all__ = ["simulate"]


def _quat(rot: np.ndarray) -> list[float]:
    return list(Rotation.from_matrix(rot).as_quat())  # x, y, z, w like PyBullet


def _matrix(pos: Sequence[float], quat: Sequence[float]) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3] = Rotation.from_quat(quat).as_matrix()
    out[:3, 3] = pos
    return out


def _box_xml(name: str, parent: str, pose: np.ndarray, size: np.ndarray, mass: float) -> str:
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


class _World:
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
            baseOrientation=_quat(base[:3, :3]),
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
        return p.createMultiBody(0, col, vis, basePosition=list(pos), baseOrientation=_quat(rot))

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
            baseOrientation=_quat(pose[:3, :3]),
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
        s1 = pose_to_matrix(cell.s1_pose)
        top = s1[2, 3] - picked * lib.panel_thickness - lib.panel_thickness / 2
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
        return _matrix(st[4], st[5])

    def body_pose(self, body: int) -> np.ndarray:
        pos, quat = self.p.getBasePositionAndOrientation(body)
        return _matrix(pos, quat)

    def fix_on_table(self, body: int, pose: np.ndarray) -> None:
        """Let a static part at ``pose`` (cell frame, now) turn with the table."""
        build = table_turn(-self.angle) @ pose
        self._turning.append(body)
        self._build_pos.append(build[:3, 3])
        self._build_quat.append(Rotation.from_matrix(build[:3, :3]).as_quat())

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

    def ignore_robot(self, body: int) -> None:
        for link in self.robot_links:
            self.p.setCollisionFilterPair(self.robot, body, link, -1, 0)


def _angle_error(target: np.ndarray, got: np.ndarray, quarters: bool) -> float:
    err = target[:3, :3].T @ got[:3, :3]
    best = math.inf
    for k in range(4 if quarters else 2):
        turn = Rotation.from_euler("z", k * (math.pi / 2 if quarters else math.pi)).as_matrix()
        best = min(best, float(Rotation.from_matrix(err @ turn.T).magnitude()))
    return best


def simulate(
    plan: AssemblyPlan,
    report: FeasibilityReport,
    cell: Cell | None = None,
    *,
    dt: float = 1.0 / 240.0,
    settle: float = 1.0,
    contact_tolerance: float = 0.002,
    frames: str | Path | None = None,
    gif: str | Path | None = None,
    frame_period: float = 2.0,
    image_size: tuple[int, int] = (320, 240),
    tolerance: float = 0.005,
) -> ExecutionReport:
    """Build ``plan`` in PyBullet along ``report``'s checked motion.

    Args:
        plan: the plan.
        report: its feasibility report; components that failed the checks are skipped.
        cell: the cell (default ``plan.cell``).
        dt: simulation step (s); the motion is sampled at the same period.
        settle: seconds the finished structure settles under gravity (0 to skip).
        contact_tolerance: penetration (m) beyond which a contact is unplanned.
        frames: folder for PNG frames (one every ``frame_period`` simulated seconds).
        gif: path of an animated GIF of those frames.
        frame_period: simulated seconds between frames.
        image_size: frame width and height in pixels.
        tolerance: placement error (m) a component may have and still count as placed.

    Returns:
        An `ExecutionReport` with per-component placement errors, unplanned contacts
        and settling displacement; ``stats`` has ``sim_time`` (s), ``wall_time`` (s),
        ``real_time_factor``, ``max_position_error`` (m), ``max_settled`` (m),
        ``table_angle`` (the turntable's final angle, rad) and ``max_final_error`` (m,
        the largest distance of a part at the end from its build pose turned by that
        angle); ``details`` has ``final_positions`` (component index -> x, y, z in the
        cell frame, m, after settling) and ``final_errors`` (index -> m).

    Raises:
        FeasibilityError: the report is not the checked motion of ``plan`` in ``cell``
            (`t2a.executors.validate.check_motion`).
        ExecutionError: the report turns the table and ``cell`` has no turntable.
    """
    cell = cell or plan.cell
    check_motion(plan, report, cell)
    lib = plan.library
    if cell.turntable is None and any(s.kind == "turn" for s in report.segments()):
        raise ExecutionError(
            "the report turns the turntable but the cell has none: simulate it in the cell "
            "it was checked in (plan.cell), or check the plan again in this cell"
        )
    tl = report.timeline(dt, cell.turntable)
    table = tl.table if tl.table is not None else np.zeros(len(tl.t))
    checks = {c.index: c for c in report.components}
    qd = np.zeros_like(tl.q)
    if len(tl.t) > 1:
        step = np.maximum(np.diff(tl.t), 1e-9)[:, None]
        qd[1:] = np.diff(tl.q, axis=0) / step
    events = {idx: (kind, comp) for idx, kind, comp in tl.events}
    quarters = lib.panel_size[0] == lib.panel_size[1]
    corners = inside_corners(plan.components, lib, report.margin)
    images: list[Any] = []
    frame_files: list[str] = []
    results: dict[int, dict[str, Any]] = {}
    with tempfile.TemporaryDirectory(prefix="t2a_pybullet_") as tmp:
        world = _World(plan, cell, dt, Path(tmp), clearance=max(report.margin, 0.0005))
        p = world.p
        placed: dict[int, int] = {}
        held: int | None = None
        held_body: int | None = None
        constraint: int | None = None
        current = -2
        next_frame = 0.0
        wall0 = time.perf_counter()
        n_settle_steps = 0
        try:
            gripper_steps = max(round(report.gripper_time / dt), 1)
            for i in range(len(tl.t)):
                comp_i = int(tl.component[i])
                if comp_i != current and comp_i >= 0:
                    current = comp_i
                    comp = plan.components[comp_i]
                    src = pose_to_matrix(cell.s0_pose if comp.s == 0 else cell.s1_pose)
                    if report.components[comp_i].refill:  # the operator refills S1
                        world.picked = 0
                        world.set_stack(0)
                    if comp.s == 1:
                        src[2, 3] -= world.picked * lib.panel_thickness
                    mass = lib.cube_mass if comp.kind == "structural" else lib.panel_mass
                    held_body = world.part(comp.kind, src, mass)
                    world.ignore_robot(held_body)
                    # panels the plan puts into each other at an inside corner, as checked
                    for j in corners.get(comp_i, ()):
                        if j in placed:
                            p.setCollisionFilterPair(held_body, placed[j], -1, -1, 0)
                    results[comp_i] = {"contacts": set()}
                world.turn_table(float(table[i]))
                world.set_arm(tl.q[i], qd[i])
                world.step()
                _contacts(world, held_body, placed, comp_i, contact_tolerance, results)
                if tl.t[i] >= next_frame and (frames is not None or gif is not None):
                    images.append(_frame(p, image_size))
                    next_frame += frame_period
                if i in events:
                    kind, ci = events[i]
                    comp = plan.components[ci]
                    if kind == "close" and held_body is not None:
                        tcp = world.tcp_pose()
                        rel = np.linalg.inv(tcp) @ world.body_pose(held_body)
                        constraint = p.createConstraint(
                            world.robot,
                            world.tcp_link,
                            held_body,
                            -1,
                            p.JOINT_FIXED,
                            [0, 0, 0],
                            list(rel[:3, 3]),
                            [0, 0, 0],
                            _quat(rel[:3, :3]),
                        )
                        p.changeConstraint(constraint, maxForce=5000.0)
                        held = ci
                        if comp.s == 1:
                            world.picked += 1
                            world.set_stack(world.picked)
                    elif kind == "open" and held_body is not None and held == ci:
                        for _ in range(gripper_steps // 2):
                            p.stepSimulation()
                        got = world.body_pose(held_body)
                        target = table_turn(checks[ci].table_angle) @ pose_to_matrix(comp.pose)
                        results[ci]["position_error"] = float(
                            np.linalg.norm(got[:3, 3] - target[:3, 3])
                        )
                        results[ci]["angle_error"] = _angle_error(
                            target, got, quarters or comp.kind == "structural"
                        )
                        if constraint is not None:
                            p.removeConstraint(constraint)
                            constraint = None
                        p.removeBody(held_body)
                        placed[ci] = world.part(comp.kind, got, 0.0, static=True)
                        world.fix_on_table(placed[ci], got)
                        held_body, held = None, None
                        continue
                    for _ in range(gripper_steps if kind == "close" else 0):
                        world.set_arm(tl.q[i], np.zeros(6))
                        p.stepSimulation()
            sim_time = float(tl.t[-1]) + report.gripper_time * len(tl.events)
            wall = time.perf_counter() - wall0
            final_angle = world.angle
            now = {ci: world.body_pose(body) for ci, body in placed.items()}
            settled, final_pos, n_settle_steps = _settle(world, plan, now, placed, settle, dt)
            if frames is not None or gif is not None:
                images.append(_frame(p, image_size))
        finally:
            p.disconnect()
    files = _write_frames(images, frames, gif, frame_period)
    frame_files.extend(files)
    comps = []
    for check in report.components:
        r = results.get(check.index)
        if r is None or "position_error" not in r:
            comps.append(ComponentResult(index=check.index, kind=check.kind, placed=False))
            continue
        comps.append(
            ComponentResult(
                index=check.index,
                kind=check.kind,
                placed=r["position_error"] <= tolerance,
                position_error=r["position_error"],
                angle_error=r["angle_error"],
                contacts=tuple(sorted(r["contacts"])),
                settled_displacement=settled.get(check.index, 0.0),
            )
        )
    final_turn = table_turn(final_angle)
    final_errors = {
        i: float(
            np.linalg.norm(pos - (final_turn @ pose_to_matrix(plan.components[i].pose))[:3, 3])
        )
        for i, pos in final_pos.items()
    }
    errors = [c.position_error for c in comps if c.placed or c.position_error]
    ok = all(c.placed and not c.contacts for c in comps)
    stats = {
        "sim_time": sim_time,
        "wall_time": wall,
        "real_time_factor": sim_time / wall if wall > 0 else math.inf,
        "max_position_error": max(errors, default=0.0),
        "max_angle_error": max((c.angle_error for c in comps), default=0.0),
        "max_settled": max((c.settled_displacement for c in comps), default=0.0),
        "max_final_error": max(final_errors.values(), default=0.0),
        "table_angle": final_angle,
        "steps": float(len(tl.t)),
        "settle_steps": float(n_settle_steps),
    }
    bad = [c.index for c in comps if not c.placed]
    touched = [c.index for c in comps if c.contacts]
    message = "all components placed within tolerance without unplanned contact"
    if not ok:
        message = f"not placed: {bad[:20]}; unplanned contacts: {touched[:20]}"
    return ExecutionReport(
        executor="pybullet",
        ok=ok,
        message=message,
        components=tuple(comps),
        stats=stats,
        files=tuple(frame_files),
        details={
            "final_positions": {i: pos.tolist() for i, pos in sorted(final_pos.items())},
            "final_errors": final_errors,
        },
    )


def _contacts(
    world: _World,
    held_body: int | None,
    placed: dict[int, int],
    comp_i: int,
    tol: float,
    results: dict[int, dict[str, Any]],
) -> None:
    p = world.p
    movers = [(world.robot, "robot")]
    if held_body is not None:
        movers.append((held_body, "held part"))
    for body, who in movers:
        for c in world.contact_points(body):
            other = c[2]
            if other == world.robot or other == held_body or c[8] > -tol:
                continue
            names = {world.plate: "plate", world.feeder: "S0 feeder"}
            if world.stack is not None:
                names[world.stack] = "S1 stack"
            names.update({b: f"component {ci}" for ci, b in placed.items()})
            where = who
            if body == world.robot:
                where = p.getJointInfo(world.robot, c[3])[12].decode() if c[3] >= 0 else "base"
            if comp_i in results:
                results[comp_i]["contacts"].add(f"{where} -> {names.get(other, f'body {other}')}")


def _settle(
    world: _World,
    plan: AssemblyPlan,
    now: dict[int, np.ndarray],
    placed: dict[int, int],
    seconds: float,
    dt: float,
) -> tuple[dict[int, float], dict[int, np.ndarray], int]:
    """Make the placed structure dynamic, join neighbours, let it settle.

    Args:
        now: each placed part's pose (4x4, cell frame) at the end of the build, the
            table at its final angle.

    Returns:
        Each part's displacement while settling (m), its final position (cell frame, m)
        and the number of steps.
    """
    done = sorted(now)
    if seconds <= 0 or not done:
        return {}, {i: now[i][:3, 3].copy() for i in done}, 0
    p, lib = world.p, plan.library
    p.removeBody(world.robot)
    for body in placed.values():
        p.removeBody(body)
    placed.clear()
    bodies = {}
    for i in done:
        comp = plan.components[i]
        mass = lib.cube_mass if comp.kind == "structural" else lib.panel_mass
        bodies[i] = world.part(comp.kind, now[i], mass)
    for a, b in _neighbours(plan, done, lib):
        ta, tb = world.body_pose(bodies[a]), world.body_pose(bodies[b])
        rel = np.linalg.inv(ta) @ tb
        c = p.createConstraint(
            bodies[a],
            -1,
            bodies[b],
            -1,
            p.JOINT_FIXED,
            [0, 0, 0],
            list(rel[:3, 3]),
            [0, 0, 0],
            _quat(rel[:3, :3]),
        )
        p.changeConstraint(c, maxForce=lib.magnet_force)
    start = {i: world.body_pose(bodies[i])[:3, 3].copy() for i in done}
    steps = max(round(seconds / dt), 1)
    for _ in range(steps):
        p.stepSimulation()
    final = {i: world.body_pose(bodies[i])[:3, 3].copy() for i in done}
    return {i: float(np.linalg.norm(final[i] - start[i])) for i in done}, final, steps


def _neighbours(
    plan: AssemblyPlan, done: list[int], lib: ComponentLibrary
) -> list[tuple[int, int]]:
    """Pairs of placed components joined face to face by magnets."""
    centres = np.array([plan.components[i].pose[:3] for i in done])
    kinds = [plan.components[i].kind for i in done]
    e, t = lib.cube_edge, lib.panel_thickness
    out = []
    tree = cKDTree(centres)
    for a, b in tree.query_pairs(e * 1.01):
        d = float(np.linalg.norm(centres[a] - centres[b]))
        cubes = kinds[a] == kinds[b] == "structural"
        mixed = kinds[a] != kinds[b]
        if (cubes and abs(d - e) < 0.01 * e) or (mixed and abs(d - (e + t) / 2) < 0.01 * e):
            out.append((done[a], done[b]))
    return out


def _frame(p: Any, size: tuple[int, int]) -> Any:
    from PIL import Image

    w, h = size
    view = p.computeViewMatrix([1.8, -2.2, 1.6], [0, -0.2, 0.4], [0, 0, 1])
    proj = p.computeProjectionMatrixFOV(45, w / h, 0.1, 10)
    img = p.getCameraImage(w, h, view, proj, renderer=p.ER_TINY_RENDERER)
    rgba = np.reshape(np.asarray(img[2], dtype=np.uint8), (h, w, 4))
    return Image.fromarray(rgba[:, :, :3])


def _write_frames(
    images: list[Any], frames: str | Path | None, gif: str | Path | None, period: float
) -> list[str]:
    out = []
    if frames is not None and images:
        folder = Path(frames)
        folder.mkdir(parents=True, exist_ok=True)
        for k, im in enumerate(images):
            path = folder / f"frame_{k:04d}.png"
            im.save(path)
            out.append(str(path))
    if gif is not None and images:
        path = Path(gif)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(".tmp.gif")
        images[0].save(tmp, save_all=True, append_images=images[1:], duration=200, loop=0)
        tmp.replace(path)
        out.append(str(path))
    if (frames is not None or gif is not None) and not images:
        raise ExecutionError("no frames were rendered; is the plan empty?")
    return out
