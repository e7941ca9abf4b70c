"""Collision checks of the arm, gripper and held component in the cell.

`CollisionScene` holds one Pinocchio geometry model: the arm's cylinders from
the URDF, the gripper boxes and the held component (fixed to the wrist 3
joint), and in the cell the plate, the S0 feeder with the cube waiting on it,
the S1 stack with its top panel, and every component of the plan. Which of
them take part changes along the build: a `SceneState` value says it
(components already placed are obstacles, the held one moves with the gripper,
the source part sits on its source until picked) and `CollisionScene.set_state`
stands the scene so, rebuilding nothing when that state is already in force.

Geometry is checked with coal through Pinocchio (`pinocchio.computeCollision`)
on the candidate pairs a vectorized bounding-sphere test leaves
(`t2a.robot.spheres`). Boxes of
components are shrunk by ``margin`` on every side, so parts that touch flush
(a cube on the plate, two cubes side by side) do not count as colliding,
while anything that overlaps by more than ``2 * margin`` does. The one
exception is `CollisionScene.excuse`: panels the plan itself puts into each
other at an inside corner (`t2a.robot.corners`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import coal
import numpy as np
import pinocchio as pin

from t2a.models import Cell, Component, ComponentLibrary
from t2a.robot.corners import inside_corners
from t2a.robot.frames import held_size, pose_to_matrix, table_turn
from t2a.robot.gripper import gripper_shape
from t2a.robot.kinematics import URArm
from t2a.robot.spheres import cover, half_extents, self_pairs
from t2a.robot.state import SceneState

__all__ = ["CollisionScene", "Contact", "SceneState", "inside_corners", "table_turn"]


@dataclass(frozen=True)
class Contact:
    """A colliding pair: the robot-side object and the obstacle, by name."""

    robot: str
    obstacle: str

    def __str__(self) -> str:
        return f"{self.robot} hits {self.obstacle}"


def _shape(geom: coal.CollisionGeometry) -> tuple[str, tuple[float, ...]]:
    """A coal box or cylinder as `t2a.robot.spheres` takes it: kind and size (m)."""
    if isinstance(geom, coal.Cylinder):
        return "cylinder", (float(geom.radius), float(geom.halfLength))
    if isinstance(geom, coal.Box):
        return "box", tuple(np.asarray(geom.halfSide, float).tolist())
    raise TypeError(f"no sphere cover for {type(geom).__name__}")  # pragma: no cover


class CollisionScene:
    """The cell's collision world for one plan.

    Args:
        arm: the arm (its URDF carries the link cylinders).
        cell: the cell (base pose, plate, sources, gripper).
        library: component sizes.
        components: the plan's components in build order (build frame).
        margin: shrink of every component box per side (m).
    """

    def __init__(
        self,
        arm: URArm,
        cell: Cell,
        library: ComponentLibrary,
        components: Sequence[Component],
        *,
        margin: float = 0.001,
    ) -> None:
        self.arm, self.cell, self.library, self.margin = arm, cell, library, margin
        gm = pin.buildGeomFromUrdfString(arm.model, arm.urdf, pin.COLLISION)
        self.geom_model = gm
        self.world_build = arm.world_base.homogeneous @ np.linalg.inv(
            pose_to_matrix(cell.base_pose)
        )
        self._tool_in_joint = arm.model.frames[arm.tool_frame].placement.homogeneous
        self.tool_tcp = pose_to_matrix(cell.gripper.tcp)
        links = list(range(gm.ngeoms))
        self._build_tool(arm.model.getJointId("wrist_3_joint"))
        self._build_plate()
        self._source: dict[int, tuple[int, int]] = {}
        self._build_sources()
        self._component_poses = [pose_to_matrix(c.pose) for c in components]
        self._component_half = [(held_size(c.kind, library) - 2 * margin) / 2 for c in components]
        self._components = [
            self._env(f"component {i} ({c.kind})", pose, held_size(c.kind, library) - 2 * margin)
            for i, (c, pose) in enumerate(zip(components, self._component_poses))
        ]
        self.table_angle = 0.0
        self._build_pairs(links)
        self.geom_data = pin.GeometryData(gm)
        for req in self.geom_data.collisionRequests:
            # Pinocchio's defaults (no contact, cached GJK guess) miss coincident boxes
            req.enable_contact = True
            req.gjk_initial_guess = coal.GJKInitialGuess.DefaultGuess
        self._names = [g.name for g in gm.geometryObjects]
        self._excused: set[tuple[int, int]] = set()
        self._local_spheres = {
            i: cover(*_shape(gm.geometryObjects[i].geometry)) for i in range(gm.ngeoms)
        }
        self._active = np.zeros(gm.ngeoms, dtype=bool)
        self._active[links] = True
        self._active[self._gripper] = True
        self._active[self._plate] = True
        self._state: SceneState | None = None  # the state in force
        self.set_state(SceneState())

    # --- building ---------------------------------------------------------
    def _build_tool(self, joint6: int) -> None:
        """The gripper boxes and one held-part box per kind, fixed to wrist 3."""
        gripper, lib = self.cell.gripper, self.library
        shape = gripper_shape(gripper)
        self._gripper = []
        for k, (size, pose) in enumerate(shape.boxes(gripper, gripper.open_width)):
            placement = self._tool_in_joint @ self.tool_tcp @ pose
            self._gripper.append(self._add(f"gripper_{k}", joint6, placement, size))
        # the held part's placement is set per grasp (set_state)
        self._held = {
            kind: self._add(
                f"held_{kind}", joint6, np.eye(4), held_size(kind, lib) - 2 * self.margin
            )
            for kind in ("structural", "panel")
        }

    def _build_plate(self) -> None:
        """The square plate, or the turntable's round top (the same at every angle)."""
        cell = self.cell
        t = cell.plate_thickness
        plate = np.eye(4)
        plate[2, 3] = -t / 2 - self.margin
        if cell.turntable is None:
            w, d = cell.plate_size
            self._plate = self._env("plate", plate, np.array([w, d, t]))
            return
        disc = coal.Cylinder(cell.turntable.radius, t)
        self._plate = int(
            self.geom_model.addGeometryObject(
                pin.GeometryObject("plate", 0, 0, pin.SE3(self.world_build @ plate), disc)
            )
        )

    def _build_pairs(self, links: list[int]) -> None:
        """Robot-obstacle pairs, and the self pairs: tool against the upper arm, wrist
        against the shoulder."""
        gm = self.geom_model
        robot = self._robot_objects()
        env = [self._plate, *[i for pair in self._source.values() for i in pair]]
        env += self._components
        self._robot_ids = np.array(robot)
        self._env_ids = np.array(env)
        self._pair_index = np.full((gm.ngeoms, gm.ngeoms), -1, dtype=np.int64)
        for r in robot:
            for e in env:
                self._pair(r, e)
        joint_of = [g.parentJoint for g in gm.geometryObjects]
        self._joint_of = np.array(joint_of)
        wrist = [i for i in links if joint_of[i] >= 5]
        self._self_pairs: list[tuple[int, int]] = []
        for r in (*self._gripper, *self._held.values()):
            self._self_pairs += [(r, link) for link in links if joint_of[link] <= 3]
        for r in wrist:
            self._self_pairs += [(r, link) for link in links if joint_of[link] <= 2]
        for a, b in self._self_pairs:
            self._pair(a, b)

    def _add(self, name: str, joint: int, placement: np.ndarray, size: np.ndarray) -> int:
        size = np.maximum(np.asarray(size, float), 1e-4)
        obj = pin.GeometryObject(name, joint, 0, pin.SE3(placement), coal.Box(*size))
        return int(self.geom_model.addGeometryObject(obj))

    def _env(self, name: str, pose_build: np.ndarray, size: np.ndarray) -> int:
        return self._add(name, 0, self.world_build @ pose_build, size)

    def _build_sources(self) -> None:
        cell, lib, m = self.cell, self.library, self.margin
        floor = -cell.plate_thickness
        # S0: a feeder table under the waiting cube, and the cube itself
        s0 = pose_to_matrix(cell.s0_pose)
        top = float(s0[2, 3]) - lib.cube_edge / 2
        table = s0.copy()
        table[2, 3] = (top + floor) / 2 - m
        part = s0.copy()
        self._source[0] = (
            self._env("S0 feeder", table, np.array([0.3, 0.3, max(top - floor, 0.01)])),
            self._env("cube waiting at S0", part, held_size("structural", lib) - 2 * m),
        )
        # S1: the stack under the top panel, and the top panel itself
        s1 = pose_to_matrix(cell.s1_pose)
        w, h = lib.panel_size
        height = cell.s1_count * lib.panel_thickness
        self._source[1] = (
            self._env("S1 stack", s1.copy(), np.array([w, h, height])),
            self._env("top panel of S1", s1, held_size("panel", lib) - 2 * m),
        )

    def _robot_objects(self) -> list[int]:
        moving = [
            i
            for i in range(self.geom_model.ngeoms)
            if self.geom_model.geometryObjects[i].parentJoint >= 1
            and i not in self._gripper
            and i not in self._held.values()
        ]
        return [*moving, *self._gripper, *self._held.values()]

    def _pair(self, a: int, b: int) -> None:
        if self._pair_index[a, b] >= 0:
            return
        self.geom_model.addCollisionPair(pin.CollisionPair(a, b))
        idx = len(self.geom_model.collisionPairs) - 1
        self._pair_index[a, b] = self._pair_index[b, a] = idx

    # --- state ------------------------------------------------------------
    def set_state(self, state: SceneState | None = None, **fields: Any) -> None:
        """Stand the scene in ``state`` for the next checks (nothing to do if it is in force).

        Args:
            state: what takes part; instead of it, its fields may be given as the
                keywords of `SceneState.of` (``placed``, ``holding``, ``source_parts``,
                ``stack_picked``, ``table``).
        """
        if state is None:
            state = SceneState.of(**fields)
        if state == self._state:
            return  # the scene stands as asked
        self._state = state
        gm = self.geom_model
        self._set_table(state.table)
        comps = np.array(self._components, dtype=int)
        self._active[comps] = False
        self._active[comps[: state.placed]] = True
        for kind, idx in self._held.items():
            self._active[idx] = state.held == kind
            if state.held == kind:
                placement = self._tool_in_joint @ self.tool_tcp @ state.held_matrix
                gm.geometryObjects[idx].placement = pin.SE3(placement)
        lib, m = self.library, self.margin
        s1 = pose_to_matrix(self.cell.pick_pose(1, state.stack_picked, lib.panel_thickness))
        height = self.cell.s1_count * lib.panel_thickness
        stack = s1.copy()
        stack[2, 3] -= lib.panel_thickness / 2 + height / 2 + m
        stack_id, top_id = self._source[1]
        gm.geometryObjects[stack_id].placement = pin.SE3(self.world_build @ stack)
        gm.geometryObjects[top_id].placement = pin.SE3(self.world_build @ s1)
        for source, (base_id, part_id) in self._source.items():
            self._active[base_id] = True
            self._active[part_id] = state.source_parts[source]
        if state.stack_picked >= self.cell.s1_count:
            self._active[top_id] = False
        self._refresh()

    def _set_table(self, angle: float) -> None:
        """Stand the structure's components turned by ``angle`` (rad); `_refresh` after."""
        if angle == self.table_angle:
            return
        turn = self.world_build @ table_turn(angle)
        objects = self.geom_model.geometryObjects
        for idx, pose in zip(self._components, self._component_poses):
            objects[idx].placement = pin.SE3(turn @ pose)
        self.table_angle = angle

    def turn_collisions(
        self, q: np.ndarray, start: float, end: float, resolution: float
    ) -> list[Contact]:
        """Contacts while the turntable turns from ``start`` to ``end`` (rad), the arm at ``q``.

        The components in place sweep a cylinder about the table axis; when no
        sphere of the arm, gripper or held part comes into it the turn is free.
        Otherwise the turn is sampled so that no point of the structure moves
        more than ``resolution`` (m) between samples, and each sample is checked.
        Leaves the scene at ``end``.
        """
        self._state = None  # the table moves outside set_state
        try:
            return self._sweep_hits(np.asarray(q, float), start, end, resolution)
        finally:
            self._set_table(end)
            self._refresh()

    def _sweep_hits(
        self, q: np.ndarray, start: float, end: float, resolution: float
    ) -> list[Contact]:
        """`turn_collisions` without restoring the table (it may stop at a sampled angle)."""
        placed = [k for k, idx in enumerate(self._components) if self._active[idx]]
        if not placed or start == end:
            return []
        poses = np.array([self._component_poses[k] for k in placed])
        half = np.array([self._component_half[k] for k in placed])
        ext = np.einsum("nij,nj->ni", np.abs(poses[:, :3, :3]), half)  # AABB half sizes
        centre = poses[:, :3, 3]
        radius = float(
            (np.hypot(centre[:, 0], centre[:, 1]) + np.hypot(ext[:, 0], ext[:, 1])).max()
        )
        z_lo, z_hi = (
            float((centre[:, 2] - ext[:, 2]).min()),
            float((centre[:, 2] + ext[:, 2]).max()),
        )
        to_build = np.linalg.inv(self.world_build)
        spheres = self._sphere_centres(q) @ to_build[:3, :3].T + to_build[:3, 3]
        r = self._sphere_radius
        outside = (
            (np.hypot(spheres[:, 0], spheres[:, 1]) - r > radius)
            | (spheres[:, 2] - r > z_hi)
            | (spheres[:, 2] + r < z_lo)
        )
        if outside.all():
            return []
        n = max(2, math.ceil(abs(end - start) * radius / resolution) + 1)
        for angle in np.linspace(start, end, n):
            self._set_table(float(angle))
            self._refresh()
            hits = self.collisions(q)
            if hits:
                return hits
        return []

    def excuse(self, components: Sequence[int]) -> None:
        """Let the held part overlap these placed components (indices in build order).

        For panels meeting at an inside corner: the plan puts them one panel
        thickness into each other in the finished object (`t2a.assembly.corridor`),
        so the held panel's contact with them is the plan's, not the motion's.
        The arm and the gripper still collide with them. Replaces the previous set.
        """
        held = list(self._held.values())
        self._excused = {(h, int(self._components[c])) for h in held for c in components}

    def _refresh(self) -> None:
        """Rebuild the arrays the bounds use after the active set or placements changed."""
        gm = self.geom_model
        pin.updateGeometryPlacements(
            self.arm.model, self.arm.data, gm, self.geom_data, np.zeros(self.arm.model.nq)
        )
        env = self._env_ids[self._active[self._env_ids]]
        self._env_active = env
        lo, hi = [], []
        for e in env:
            m = self.geom_data.oMg[int(e)]
            half = np.abs(m.rotation) @ half_extents(*_shape(gm.geometryObjects[int(e)].geometry))
            lo.append(m.translation - half)
            hi.append(m.translation + half)
        self._env_lo = np.array(lo).reshape(-1, 3)
        self._env_hi = np.array(hi).reshape(-1, 3)
        # two levels: the placed components are tested one by one only by the spheres
        # that come near their common box
        is_comp = np.isin(env, np.array(self._components, dtype=int))
        self._lvl_single = np.nonzero(~is_comp)[0]
        self._lvl_comp = np.nonzero(is_comp)[0]
        if len(self._lvl_comp):
            self._comp_lo = self._env_lo[self._lvl_comp].min(axis=0)
            self._comp_hi = self._env_hi[self._lvl_comp].max(axis=0)
        robot = self._robot_ids[self._active[self._robot_ids]]
        self._robot_active = robot
        # spheres of the active robot objects, grouped by joint, in joint frames
        groups: dict[int, list[tuple[np.ndarray, np.ndarray, int]]] = {}
        for r in robot:
            r = int(r)
            placement = gm.geometryObjects[r].placement.homogeneous
            c, rad = self._local_spheres[r]
            c = c @ placement[:3, :3].T + placement[:3, 3]
            groups.setdefault(int(self._joint_of[r]), []).append((c, rad, r))
        self._sphere_joints = sorted(groups)
        self._sphere_local = [
            np.concatenate([g[0] for g in groups[j]]) for j in self._sphere_joints
        ]
        self._sphere_radius = np.concatenate(
            [np.concatenate([g[1] for g in groups[j]]) for j in self._sphere_joints]
        )
        self._sphere_owner = np.concatenate(
            [
                np.concatenate([np.full(len(g[1]), g[2]) for g in groups[j]])
                for j in self._sphere_joints
            ]
        )
        self._self_active = [(a, b) for a, b in self._self_pairs if self._active[a]]
        self._self = self_pairs(
            self._sphere_owner, self._sphere_radius, self._self_active, self._fixed_spheres
        )

    def _fixed_spheres(self, obj: int) -> tuple[np.ndarray, np.ndarray] | None:
        """The spheres of a fixed object in the world (centres, radii); None if it moves."""
        if self._joint_of[obj] != 0:
            return None
        c, rad = self._local_spheres[obj]
        m = self.geom_model.geometryObjects[obj].placement.homogeneous
        return c @ m[:3, :3].T + m[:3, 3], rad

    def _sphere_centres(self, q: np.ndarray) -> np.ndarray:
        data = self.arm.data
        pin.forwardKinematics(self.arm.model, data, q)
        out = []
        for j, local in zip(self._sphere_joints, self._sphere_local):
            m = data.oMi[j]
            out.append(local @ m.rotation.T + m.translation)
        return np.concatenate(out)

    # --- queries ----------------------------------------------------------
    def probe(self, q: np.ndarray, *, first: bool = True) -> tuple[float, list[Contact]]:
        """A lower bound on the clearance (m) at joint values ``q``, and the contacts.

        The bound comes from spheres covering the robot's objects and the axis-aligned
        boxes around the obstacles; pairs whose bound is not positive go to coal. A
        pair that coal finds free contributes a clearance of zero.
        """
        q = np.asarray(q, float)
        centres = self._sphere_centres(q)
        radius, owner = self._sphere_radius, self._sphere_owner
        clearance = math.inf
        candidates: list[tuple[int, int]] = []
        rows_all, cols_all = [], []

        def gaps(sel: np.ndarray, env_rows: np.ndarray) -> np.ndarray:
            c = centres[sel][:, None, :]
            near = np.maximum(
                np.minimum(c, self._env_hi[env_rows][None]), self._env_lo[env_rows][None]
            )
            d = near - c
            return np.sqrt((d * d).sum(axis=2)) - radius[sel][:, None]

        every = np.arange(len(centres))
        if len(self._lvl_single):
            g = gaps(every, self._lvl_single)
            close = g <= 0
            r, c = np.nonzero(close)
            rows_all.append(r)
            cols_all.append(self._lvl_single[c])
            if (~close).any():
                clearance = float(g[~close].min())
        if len(self._lvl_comp):
            c = centres[:, None, :]
            near = np.maximum(np.minimum(c, self._comp_hi), self._comp_lo)
            d = near - c
            box_gap = np.sqrt((d * d).sum(axis=2))[:, 0] - radius
            inside = np.nonzero(box_gap <= 0)[0]
            if (box_gap > 0).any():
                clearance = min(clearance, float(box_gap[box_gap > 0].min()))
            if len(inside):
                g = gaps(inside, self._lvl_comp)
                close = g <= 0
                r, cc = np.nonzero(close)
                rows_all.append(inside[r])
                cols_all.append(self._lvl_comp[cc])
                if (~close).any():
                    clearance = min(clearance, float(g[~close].min()))
        if rows_all:
            rows, cols = np.concatenate(rows_all), np.concatenate(cols_all)
            if len(rows):
                keys = np.unique(owner[rows] * 100000 + self._env_active[cols])
                candidates = [(int(k // 100000), int(k % 100000)) for k in keys]
        sp = self._self
        if len(sp.starts):
            all_c = np.concatenate([centres, sp.fixed_centres])
            d = np.linalg.norm(all_c[sp.first] - all_c[sp.second], axis=1)
            g = d - sp.radii[sp.first] - sp.radii[sp.second]
            per_pair = np.minimum.reduceat(g, sp.starts)
            hit = per_pair <= 0
            candidates += [sp.pairs[k] for k in np.nonzero(hit)[0]]
            if (~hit).any():
                clearance = min(clearance, float(per_pair[~hit].min()) / 2)  # both ends move
        if not candidates:
            return clearance, []
        model, data, gm, gd = self.arm.model, self.arm.data, self.geom_model, self.geom_data
        pin.updateGeometryPlacements(model, data, gm, gd, q)
        found: list[Contact] = []
        for a, b in candidates:
            if (a, b) in self._excused:
                continue
            idx = int(self._pair_index[a, b])
            if idx >= 0 and pin.computeCollision(gm, gd, idx):
                found.append(Contact(self._names[a], self._names[b]))
                if first:
                    break
        return (0.0 if found else min(clearance, 0.0) if candidates else clearance), found

    def collisions(self, q: np.ndarray, *, first: bool = True) -> list[Contact]:
        """Colliding pairs at joint values ``q`` (rad); only the first when ``first``."""
        return self.probe(q, first=first)[1]
