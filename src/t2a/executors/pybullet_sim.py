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

import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from t2a.errors import ExecutionError
from t2a.executors.validate import check_motion
from t2a.models import AssemblyPlan, Cell, EditPlan
from t2a.models.execution import ExecutionReport
from t2a.robot.corners import inside_corners
from t2a.robot.frames import pose_to_matrix, table_turn
from t2a.robot.report import FeasibilityReport, Timeline

if TYPE_CHECKING:
    from t2a.executors.pybullet_world import World

__all__ = ["SimOptions", "replayed", "simulate"]

_R = TypeVar("_R", bound="_Replay")


class SimOptions(BaseModel):
    """How `simulate` runs (the ``pybullet`` executor's options)."""

    model_config = ConfigDict(extra="forbid")

    dt: float = Field(
        default=1.0 / 240.0, gt=0, description="simulation step (s); the motion is sampled at it"
    )
    settle: float = Field(
        default=1.0, ge=0, description="seconds the finished structure settles (0 to skip)"
    )
    contact_tolerance: float = Field(
        default=0.002, ge=0, description="penetration (m) beyond which a contact is unplanned"
    )
    frames: str | Path | None = Field(
        default=None, description="folder for PNG frames, one every frame_period"
    )
    gif: str | Path | None = Field(default=None, description="path of an animated GIF")
    frame_period: float = Field(default=2.0, gt=0, description="simulated seconds per frame")
    image_size: tuple[int, int] = Field(
        default=(320, 240), description="frame width and height in pixels"
    )
    tolerance: float = Field(
        default=0.005, gt=0, description="placement error (m) that still counts as placed"
    )


def simulate(
    plan: AssemblyPlan | EditPlan,
    report: FeasibilityReport,
    cell: Cell | None = None,
    **options: Any,
) -> ExecutionReport:
    """Build ``plan`` in PyBullet along ``report``'s checked motion.

    Args:
        plan: the plan; an `EditPlan` is carried out by
            `t2a.executors.pybullet_edit.simulate_edit` (its report is then
            `t2a.check_edit`'s).
        report: its feasibility report; components that failed the checks are skipped.
        cell: the cell (default ``plan.cell``).
        **options: the fields of `SimOptions` (``dt``, ``settle``,
            ``contact_tolerance``, ``frames``, ``gif``, ``frame_period``,
            ``image_size``, ``tolerance``).

    Returns:
        An `ExecutionReport` with per-component placement errors, unplanned contacts
        and settling displacement; ``stats`` has ``sim_time`` (s), ``wall_time`` (s),
        ``real_time_factor``, ``max_position_error`` (m), ``max_settled`` (m),
        ``table_angle`` (the turntable's final angle, rad) and ``max_final_error`` (m,
        the largest distance of a part at the end from its build pose turned by that
        angle); ``details`` has ``final_positions`` (component index -> x, y, z in the
        cell frame, m, after settling) and ``final_errors`` (index -> m).

    Raises:
        pydantic.ValidationError: an option is unknown or out of range.
        FeasibilityError: the report is not the checked motion of ``plan`` in ``cell``
            (`t2a.executors.validate.check_motion`).
        ExecutionError: the report turns the table and ``cell`` has no turntable.
    """
    from t2a.executors.pybullet_results import execution_report

    if isinstance(plan, EditPlan):
        from t2a.executors.pybullet_edit import simulate_edit

        return simulate_edit(plan, report, cell, **options)
    opts = SimOptions(**options)
    cell = cell or plan.cell
    check_motion(plan, report, cell)
    run, settled, final_pos, stats, files = replayed(
        lambda world: _Replay(world, plan, report, opts), plan, report, cell, opts
    )
    return execution_report(
        plan, report, run.results, settled, final_pos, stats, files, opts.tolerance
    )


def replayed(
    make: Callable[[World], _R],
    plan: AssemblyPlan,
    report: FeasibilityReport,
    cell: Cell,
    opts: SimOptions,
) -> tuple[_R, dict[int, float], dict[int, np.ndarray], dict[str, float], list[str]]:
    """Run ``report``'s checked motion in a new `World` of ``plan``'s library and ``cell``.

    ``make`` builds the replay in the world; after it the structure it leaves
    (`_Replay.structure`) settles under gravity.

    Returns:
        The replay, each structure part's settling displacement (m) and final
        position (cell frame, m), keyed as `_Replay.structure` keys them, the run's
        ``sim_time``, ``wall_time``, ``table_angle``, ``steps`` and ``settle_steps``,
        and the frame files written.

    Raises:
        ExecutionError: the report turns the table and ``cell`` has no turntable.
    """
    from t2a.executors.pybullet_results import settle
    from t2a.executors.pybullet_world import World

    if cell.turntable is None and any(s.kind == "turn" for s in report.segments()):
        raise ExecutionError(
            "the report turns the turntable but the cell has none: simulate it in the cell "
            "it was checked in (plan.cell), or check the plan again in this cell"
        )
    tl = report.timeline(opts.dt, cell.turntable)
    recording = opts.frames is not None or opts.gif is not None
    with tempfile.TemporaryDirectory(prefix="t2a_pybullet_") as tmp:
        world = World(plan, cell, opts.dt, Path(tmp), clearance=max(report.margin, 0.0005))
        run = make(world)
        try:
            wall0 = time.perf_counter()
            run.replay(tl)
            sim_time = float(tl.t[-1]) + report.gripper_time * len(tl.events)
            wall = time.perf_counter() - wall0
            final_angle = world.angle
            standing, bodies = run.structure()
            now = {i: world.body_pose(body) for i, body in bodies.items()}
            settled, final_pos, n_settle = settle(
                world, standing, now, bodies, opts.settle, opts.dt
            )
            if recording:
                run.images.append(_frame(world.p, opts.image_size))
        finally:
            world.p.disconnect()
    files = _write_frames(run.images, opts.frames, opts.gif, opts.frame_period)
    stats = {
        "sim_time": sim_time,
        "wall_time": wall,
        "table_angle": final_angle,
        "steps": float(len(tl.t)),
        "settle_steps": float(n_settle),
    }
    return run, settled, final_pos, stats, files


class _Replay:
    """One replay of the checked motion in a `World`: parts appear, are held, released.

    Attributes:
        placed: component index -> its static body, once released.
        results: component index -> ``contacts`` (names), and at release
            ``position_error`` (m) and ``angle_error`` (rad).
        images: frames rendered so far.
    """

    def __init__(
        self, world: World, plan: AssemblyPlan, report: FeasibilityReport, opts: SimOptions
    ) -> None:
        self.world, self.plan, self.report, self.opts = world, plan, report, opts
        lib = plan.library
        self.quarters = lib.panel_size[0] == lib.panel_size[1]
        self.corners = inside_corners(plan.components, lib, report.margin)
        self.checks = {c.index: c for c in report.components}
        self.placed: dict[int, int] = {}
        self.results: dict[int, dict[str, Any]] = {}
        self.images: list[Any] = []
        self.held: int | None = None
        self.held_body: int | None = None
        self.constraint: int | None = None

    def replay(self, tl: Timeline) -> None:
        """Step through the sampled motion ``tl``, one sample per time step."""
        world, opts = self.world, self.opts
        table = tl.table if tl.table is not None else np.zeros(len(tl.t))
        qd = np.zeros_like(tl.q)
        if len(tl.t) > 1:
            step = np.maximum(np.diff(tl.t), 1e-9)[:, None]
            qd[1:] = np.diff(tl.q, axis=0) / step
        events = {idx: (kind, comp) for idx, kind, comp in tl.events}
        gripper_steps = max(round(self.report.gripper_time / opts.dt), 1)
        recording = opts.frames is not None or opts.gif is not None
        current = -2
        next_frame = 0.0
        for i in range(len(tl.t)):
            comp_i = int(tl.component[i])
            if comp_i != current and comp_i >= 0:
                current = comp_i
                self._appear(comp_i)
            world.turn_table(float(table[i]))
            world.set_arm(tl.q[i], qd[i])
            world.step()
            self._contacts(comp_i)
            if tl.t[i] >= next_frame and recording:
                self.images.append(_frame(world.p, opts.image_size))
                next_frame += opts.frame_period
            if i not in events:
                continue
            kind, ci = events[i]
            if kind == "close":
                if self.held_body is not None:
                    self._close(ci)
                for _ in range(gripper_steps):
                    world.set_arm(tl.q[i], np.zeros(6))
                    world.p.stepSimulation()
            elif kind == "open" and self.held_body is not None and self.held == ci:
                self._open(ci, gripper_steps // 2)

    def _appear(self, ci: int) -> None:
        """Component ``ci``'s part at its source, a dynamic body the arm may touch."""
        world, lib = self.world, self.plan.library
        comp = self.plan.components[ci]
        if self.report.components[ci].refill:  # the operator refills S1
            world.picked = 0
            world.set_stack(0)
        src = pose_to_matrix(world.cell.pick_pose(comp.s, world.picked, lib.panel_thickness))
        mass = lib.cube_mass if comp.kind == "structural" else lib.panel_mass
        self.held_body = world.part(comp.kind, src, mass)
        world.ignore_robot(self.held_body)
        # panels the plan puts into each other at an inside corner, as checked
        for j in self.corners.get(ci, ()):
            if j in self.placed:
                world.p.setCollisionFilterPair(self.held_body, self.placed[j], -1, -1, 0)
        self.results[ci] = {"contacts": set()}

    def structure(self) -> tuple[AssemblyPlan, dict[int, int]]:
        """What stands on the plate: a plan of it and component index -> static body."""
        return self.plan, self.placed

    def _close(self, ci: int) -> None:
        """The gripper closes: the part is held where it is relative to the TCP."""
        self._grip(ci)
        if self.plan.components[ci].s == 1:
            self.world.picked += 1
            self.world.set_stack(self.world.picked)

    def _grip(self, ci: int) -> None:
        """Hold the held body by a fixed constraint at its pose relative to the TCP now."""
        world = self.world
        assert self.held_body is not None
        rel = np.linalg.inv(world.tcp_pose()) @ world.body_pose(self.held_body)
        self.constraint = world.join(world.robot, world.tcp_link, self.held_body, rel, 5000.0)
        self.held = ci

    def _open(self, ci: int, steps: int) -> None:
        """The gripper opens: the part is measured against its target and fixed there."""
        comp = self.plan.components[ci]
        target = table_turn(self.checks[ci].table_angle) @ pose_to_matrix(comp.pose)
        self._fix(ci, comp.kind, self._release(ci, target, steps))

    def _fix(self, key: int, kind: str, pose: np.ndarray) -> None:
        """Stand a part of ``kind`` in the structure at ``pose`` (4x4, cell frame, now), a
        static body turning with the table, as ``placed[key]``."""
        self.placed[key] = self.world.part(kind, pose, 0.0, static=True)
        self.world.fix_on_table(self.placed[key], pose)

    def _release(self, ci: int, target: np.ndarray, steps: int) -> np.ndarray:
        """Let the held part go for ``steps`` time steps, record its errors against
        ``target`` (4x4, cell frame) in ``results[ci]`` and take its body away; its pose."""
        from t2a.executors.pybullet_results import angle_error

        world, p = self.world, self.world.p
        assert self.held_body is not None and self.held is not None
        symmetric = self.quarters or self.checks[ci].kind == "structural"
        for _ in range(steps):
            p.stepSimulation()
        got = world.body_pose(self.held_body)
        self.results[ci]["position_error"] = float(np.linalg.norm(got[:3, 3] - target[:3, 3]))
        self.results[ci]["angle_error"] = angle_error(target, got, symmetric)
        if self.constraint is not None:
            p.removeConstraint(self.constraint)
            self.constraint = None
        p.removeBody(self.held_body)
        self.held_body, self.held = None, None
        return got

    def _names(self) -> dict[int, str]:
        """Body -> the name an unplanned contact with it is reported by."""
        world = self.world
        names = {world.plate: "plate", world.feeder: "S0 feeder"}
        if world.stack is not None:
            names[world.stack] = "S1 stack"
        names.update({b: f"component {ci}" for ci, b in self.placed.items()})
        return names

    def _contacts(self, comp_i: int) -> None:
        """Record contacts deeper than the tolerance of the robot or the held part."""
        world, p, tol = self.world, self.world.p, self.opts.contact_tolerance
        held_body = self.held_body
        movers = [(world.robot, "robot")]
        if held_body is not None:
            movers.append((held_body, "held part"))
        for body, who in movers:
            for c in world.contact_points(body):
                other = c[2]
                if other == world.robot or other == held_body or c[8] > -tol:
                    continue
                names = self._names()
                where = who
                if body == world.robot:
                    where = p.getJointInfo(world.robot, c[3])[12].decode() if c[3] >= 0 else "base"
                if comp_i in self.results:
                    self.results[comp_i]["contacts"].add(
                        f"{where} -> {names.get(other, f'body {other}')}"
                    )


def _frame(p: Any, size: tuple[int, int]) -> Any:
    """One TinyRenderer picture of the cell, ``size`` (width, height) pixels."""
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
    """Write the frames as PNGs to ``frames`` and as a GIF to ``gif``; the paths written."""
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
