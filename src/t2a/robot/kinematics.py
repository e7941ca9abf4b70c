"""Forward and inverse kinematics of a UR arm on Pinocchio.

`URArm` loads the URDF of `t2a.robot.urdf` into Pinocchio. Poses are 4x4
homogeneous matrices of ``tool0`` (the flange) in the controller's ``base``
frame, metres; joint values are radians in UR's order (shoulder pan, shoulder
lift, elbow, wrist 1, wrist 2, wrist 3). Inverse kinematics is a damped Newton
(closed-loop inverse kinematics) on the SE(3) logarithm, started from the
caller's seed and, if that fails, from the arm's closed-form solutions (its up
to eight branches, `analytic_ik`); the solution returned is within the joint
limits and, among those found, the closest to the seed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from t2a.errors import FeasibilityError
from t2a.robot.frames import matrix_to_pose, pose_to_matrix
from t2a.robot.params import URParams, ur_params
from t2a.robot.urdf import JOINT_NAMES, ur_urdf

__all__ = ["UR20", "URArm", "analytic_ik", "matrix_to_pose", "pose_to_matrix"]

_TWO_PI = 2.0 * math.pi


#: Where IK starts without a seed: elbow up, tool pointing down.
_DEFAULT_SEED = (0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0.0)


def analytic_ik(params: URParams, pose: np.ndarray) -> np.ndarray:
    """Closed-form IK of a UR arm: up to eight solutions (k, 6) for ``tool0`` at ``pose``.

    The classic geometric solution for the UR's three parallel axes and
    spherical-like wrist (θ1 from the wrist centre, the wrist from a Z-Y-Z
    decomposition, θ2 and θ3 from a planar two-link problem). Values are in
    (-π, π]; they are exact up to rounding and used to seed the Newton refinement.
    At a wrist singularity (θ5 = 0 or π) one representative per branch is given,
    with θ6 = 0.

    Args:
        params: the arm's DH parameters.
        pose: 4x4 ``tool0`` in the ``base`` frame (m).
    """
    d1, a2, a3, d4, d5, d6 = params.d1, params.a2, params.a3, params.d4, params.d5, params.d6
    rot, pos = pose[:3, :3], pose[:3, 3]
    p5 = pos - d6 * rot[:, 2]
    r = math.hypot(p5[0], p5[1])
    if r < abs(d4) - 1e-12:
        return np.zeros((0, 6))
    psi = math.atan2(p5[1], p5[0])
    phi = math.asin(max(-1.0, min(1.0, d4 / r)))
    out = []
    for t1 in (psi + phi, psi + math.pi - phi):
        c1, s1 = math.cos(t1), math.sin(t1)
        # frame 1 (after Rz(t1) Tz(d1) Rx(pi/2)) axes in base
        r01 = np.array([[c1, 0.0, s1], [s1, 0.0, -c1], [0.0, 1.0, 0.0]])
        r16 = r01.T @ rot
        c5 = max(-1.0, min(1.0, r16[2, 2]))
        for sign in (1.0, -1.0):
            t5 = sign * math.acos(c5)
            sb = -math.sin(t5)  # R16 = Rz(t234) Ry(-t5) Rz(t6)
            if abs(sb) < 1e-10:
                # wrist singularity (wrists 1 and 3 aligned): only t234 + t6 (or
                # t234 - t6) is fixed; take t6 = 0, R16 = Rz(t234) Ry(-t5)
                cb = math.cos(t5)
                t234 = math.atan2(cb * r16[1, 0], cb * r16[0, 0])
                t6 = 0.0
            else:
                t234 = math.atan2(r16[1, 2] / sb, r16[0, 2] / sb)
                t6 = math.atan2(r16[2, 1] / sb, -r16[2, 0] / sb)
            z4 = r01 @ np.array([math.sin(t234), -math.cos(t234), 0.0])
            p3 = p5 - d5 * z4 - d4 * r01[:, 2] - np.array([0.0, 0.0, d1])
            x, y = r01[:, 0] @ p3, r01[:, 1] @ p3
            c3 = (x * x + y * y - a2 * a2 - a3 * a3) / (2 * a2 * a3)
            if abs(c3) > 1.0 + 1e-9:
                continue
            c3 = max(-1.0, min(1.0, c3))
            for t3 in (math.acos(c3), -math.acos(c3)):
                t2 = math.atan2(y, x) - math.atan2(a3 * math.sin(t3), a2 + a3 * math.cos(t3))
                t4 = t234 - t2 - t3
                out.append([t1, t2, t3, t4, t5, t6])
    if not out:
        return np.zeros((0, 6))
    q = np.array(out)
    return (q + math.pi) % _TWO_PI - math.pi


class URArm:
    """A UR arm: kinematics on Pinocchio, parameters from `t2a.robot.params`.

    Args:
        model: a UR model name (``"ur20"``, ``"ur10"``, ``"ur5"``, ``"ur3"``) or a table.

    Attributes:
        params: the published parameter table.
        urdf: the generated URDF text.
        model: the Pinocchio model (its world frame is ``base_link``).
        lower, upper: joint position limits (rad), shape (6,).
        velocity: joint speed limits (rad/s), shape (6,).
    """

    def __init__(self, model: str | URParams = "ur20") -> None:
        self.params = model if isinstance(model, URParams) else ur_params(model)
        self.urdf = ur_urdf(self.params)
        self.model = pin.buildModelFromXML(self.urdf)
        self.data = self.model.createData()
        names = [self.model.names[i] for i in range(1, self.model.njoints)]
        if tuple(names) != JOINT_NAMES:  # pragma: no cover - generator invariant
            raise FeasibilityError(f"unexpected joint order {names} in the generated URDF")
        self.tool_frame = self.model.getFrameId("tool0")
        base = self.model.getFrameId("base")
        pin.framesForwardKinematics(self.model, self.data, pin.neutral(self.model))
        #: base_link (Pinocchio's world) -> controller Base frame
        self.world_base = self.data.oMf[base].copy()
        self._base_world = self.world_base.inverse()
        # tool0 is fixed to wrist_3_link's joint; cache its placement there
        self._joint6 = self.model.frames[self.tool_frame].parentJoint
        self._tool_in_joint = self.model.frames[self.tool_frame].placement.copy()
        self.lower = np.array(self.params.lower, dtype=float)
        self.upper = np.array(self.params.upper, dtype=float)
        self.velocity = np.array(self.params.velocity, dtype=float)

    # --- forward ------------------------------------------------------------
    def fk(self, q: Sequence[float] | np.ndarray) -> np.ndarray:
        """``tool0`` in the ``base`` frame for joint values ``q`` (rad): a 4x4 matrix (m)."""
        return self._fk_se3(np.asarray(q, dtype=float)).homogeneous

    def _fk_se3(self, q: np.ndarray) -> pin.SE3:
        pin.forwardKinematics(self.model, self.data, q)
        return self._base_world * self.data.oMi[self._joint6] * self._tool_in_joint

    def fk_many(self, qs: np.ndarray) -> np.ndarray:
        """Forward kinematics of an (n, 6) array: (n, 4, 4)."""
        qs = np.asarray(qs, dtype=float).reshape(-1, 6)
        return np.stack([self.fk(q) for q in qs]) if len(qs) else np.zeros((0, 4, 4))

    def within_limits(self, q: np.ndarray, tol: float = 1e-9) -> bool:
        """True when every joint is inside its position limits."""
        q = np.asarray(q, dtype=float)
        return bool(np.all(q >= self.lower - tol) and np.all(q <= self.upper + tol))

    # --- inverse ------------------------------------------------------------
    def ik(
        self,
        pose: np.ndarray,
        q_seed: Sequence[float] | np.ndarray | None = None,
        *,
        tol: float = 1e-14,
        max_iter: int = 20,
        restarts: bool = True,
    ) -> np.ndarray | None:
        """Joint values (rad) that put ``tool0`` at ``pose`` in the ``base`` frame.

        Args:
            pose: 4x4 matrix (m) of ``tool0`` in ``base``.
            q_seed: the configuration to stay close to (default: the first seed).
            tol: squared norm of the SE(3) error (m, rad) at which to stop.
            max_iter: Newton iterations per seed.
            restarts: try every closed-form branch when the caller's seed fails.

        Returns:
            A (6,) array within the joint limits, or ``None`` when no seed converges
            (the pose is out of reach or only reachable outside the limits).
        """
        target = pin.SE3(np.asarray(pose, dtype=float))
        goal = self.world_base * target
        seed = None if q_seed is None else np.asarray(q_seed, dtype=float).reshape(6)
        first = seed if seed is not None else np.asarray(_DEFAULT_SEED)
        # from a caller's seed Newton converges in a few steps or not usefully at all;
        # without one, the closed-form branches are the better start
        q = self._solve(goal, first, tol, max_iter) if seed is not None or not restarts else None
        if q is not None:
            q = self.into_limits(q, first)
            if q is not None:
                return q
        if not restarts:
            return None
        best: np.ndarray | None = None
        best_d = math.inf
        for q in self._branches(goal, target.homogeneous, tol, max_iter):
            q = self.into_limits(q, first)
            if q is None:
                continue
            d = float(np.abs(q - first).max())
            if d < best_d:
                best, best_d = q, d
        return best

    def _branches(
        self, goal: pin.SE3, pose: np.ndarray, tol: float, max_iter: int
    ) -> list[np.ndarray]:
        """The closed-form solutions, each polished by Newton on the Pinocchio model."""
        out = []
        for q0 in analytic_ik(self.params, pose):
            q = self._solve(goal, q0, tol, max_iter)
            if q is not None:
                out.append(q)
        return out

    def _solve(self, goal: pin.SE3, q0: np.ndarray, tol: float, max_iter: int) -> np.ndarray | None:
        model, data = self.model, self.data
        q = q0.copy()
        damp = 1e-8
        for _ in range(max_iter):
            pin.forwardKinematics(model, data, q)
            current = data.oMi[self._joint6] * self._tool_in_joint
            err_m = current.actInv(goal)
            err = pin.log6(err_m).vector
            if err @ err < tol:
                return q
            jac = pin.computeJointJacobian(model, data, q, self._joint6)
            # tool0 frame Jacobian (LOCAL) from the joint's LOCAL Jacobian
            jac = self._tool_in_joint.inverse().action @ jac
            jac = pin.Jlog6(err_m.inverse()) @ jac
            jjt = jac @ jac.T
            jjt[np.diag_indices(6)] += damp
            v = jac.T @ np.linalg.solve(jjt, err)
            step = float(np.abs(v).max())
            if step > 0.5:  # keep Newton steps small far from the goal
                v *= 0.5 / step
            q = q + v
        return None

    def into_limits(self, q: np.ndarray, ref: np.ndarray) -> np.ndarray | None:
        """``q`` (rad) with each joint shifted by whole turns into its limits, nearest ``ref``.

        Returns ``None`` when some joint has no such turn (the limits span less than
        a turn there and ``q`` falls outside them).
        """
        k_lo = np.ceil((self.lower - q) / _TWO_PI - 1e-12)
        k_hi = np.floor((self.upper - q) / _TWO_PI + 1e-12)
        if np.any(k_lo > k_hi):
            return None
        k = np.clip(np.round((ref - q) / _TWO_PI), k_lo, k_hi)
        return q + k * _TWO_PI

    def ik_all(self, pose: np.ndarray, tol: float = 1e-14) -> np.ndarray:
        """Every distinct solution (k, 6) within the limits, up to eight, ordered by branch.

        Args:
            pose: 4x4 ``tool0`` in ``base`` (m).
            tol: squared SE(3) error at which the Newton polish stops.
        """
        pose = np.asarray(pose, dtype=float)
        goal = self.world_base * pin.SE3(pose)
        found: list[np.ndarray] = []
        for raw in self._branches(goal, pose, tol, 20):
            q = self.into_limits(raw, np.zeros(6))
            if q is None:
                continue
            if all(np.abs((q - f + math.pi) % _TWO_PI - math.pi).max() > 1e-6 for f in found):
                found.append(q)
        return np.stack(found) if found else np.zeros((0, 6))


class UR20(URArm):
    """The Universal Robots UR20 (reach 1.75 m, payload 20 kg)."""

    def __init__(self) -> None:
        super().__init__("ur20")
