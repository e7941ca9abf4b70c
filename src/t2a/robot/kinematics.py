"""Forward and inverse kinematics of a UR arm on Pinocchio.

`URArm` loads the URDF of `t2a.robot.urdf` into Pinocchio. Poses are 4x4
homogeneous matrices of ``tool0`` (the flange) in the controller's ``base``
frame, metres; joint values are radians in UR's order (shoulder pan, shoulder
lift, elbow, wrist 1, wrist 2, wrist 3). Inverse kinematics is a damped Newton
(closed-loop inverse kinematics) on the SE(3) logarithm, started from the
caller's seed and, if that fails, from a fixed set of seeds covering the arm's
eight branches; the solution returned is within the joint limits and, among
those found, the closest to the seed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from t2a.errors import FeasibilityError
from t2a.robot.params import URParams, ur_params
from t2a.robot.urdf import JOINT_NAMES, ur_urdf

__all__ = ["UR20", "URArm", "matrix_to_pose", "pose_to_matrix"]

_TWO_PI = 2.0 * math.pi


def pose_to_matrix(pose: Sequence[float] | np.ndarray) -> np.ndarray:
    """``(x, y, z, rx, ry, rz)`` (metres, rotation vector) to a 4x4 matrix."""
    p = np.asarray(pose, dtype=float).reshape(6)
    out = np.eye(4)
    out[:3, :3] = pin.exp3(p[3:])
    out[:3, 3] = p[:3]
    return out


def matrix_to_pose(matrix: np.ndarray) -> np.ndarray:
    """A 4x4 matrix to ``(x, y, z, rx, ry, rz)`` (metres, rotation vector, |r| <= π)."""
    m = np.asarray(matrix, dtype=float)
    return np.concatenate([m[:3, 3], pin.log3(m[:3, :3])])


def _seed_set(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Deterministic seeds: the eight branches (shoulder, elbow, wrist) times two pans."""
    seeds = []
    for pan in (0.0, math.pi / 2, -math.pi / 2, math.pi):
        for lift, elbow in ((-math.pi / 2 + 0.4, 1.2), (-math.pi / 2 - 0.4, -1.2)):
            for w2 in (-math.pi / 2, math.pi / 2):
                seeds.append([pan, lift, elbow, -math.pi / 2, w2, 0.0])
                seeds.append([pan, -math.pi - lift, -elbow, -math.pi / 2, w2, 0.0])
    return np.clip(np.array(seeds), lower, upper)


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
        self._seeds = _seed_set(self.lower, self.upper)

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
        max_iter: int = 60,
        restarts: bool = True,
    ) -> np.ndarray | None:
        """Joint values (rad) that put ``tool0`` at ``pose`` in the ``base`` frame.

        Args:
            pose: 4x4 matrix (m) of ``tool0`` in ``base``.
            q_seed: the configuration to stay close to (default: the first seed).
            tol: squared norm of the SE(3) error (m, rad) at which to stop.
            max_iter: Newton iterations per seed.
            restarts: try the built-in seeds when the caller's seed fails.

        Returns:
            A (6,) array within the joint limits, or ``None`` when no seed converges
            (the pose is out of reach or only reachable outside the limits).
        """
        target = pin.SE3(np.asarray(pose, dtype=float))
        goal = self.world_base * target
        seed = None if q_seed is None else np.asarray(q_seed, dtype=float).reshape(6)
        first = seed if seed is not None else self._seeds[0]
        q = self._solve(goal, first, tol, max_iter)
        if q is not None:
            q = self._into_limits(q, first)
            if q is not None:
                return q
        if not restarts:
            return None
        best: np.ndarray | None = None
        best_d = math.inf
        ref = first
        for s in self._seeds:
            q = self._solve(goal, s, tol, max_iter)
            if q is None:
                continue
            q = self._into_limits(q, ref)
            if q is None:
                continue
            d = float(np.abs(q - ref).max())
            if d < best_d:
                best, best_d = q, d
        return best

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

    def _into_limits(self, q: np.ndarray, ref: np.ndarray) -> np.ndarray | None:
        """Shift each joint by multiples of 2π to lie within limits, nearest to ``ref``."""
        out = q.copy()
        for i in range(6):
            lo, hi = self.lower[i], self.upper[i]
            k_lo = math.ceil((lo - q[i]) / _TWO_PI - 1e-12)
            k_hi = math.floor((hi - q[i]) / _TWO_PI + 1e-12)
            if k_lo > k_hi:
                return None
            ks = np.arange(k_lo, k_hi + 1)
            cand = q[i] + ks * _TWO_PI
            out[i] = cand[np.argmin(np.abs(cand - ref[i]))]
        return out

    def ik_all(self, pose: np.ndarray, tol: float = 1e-14) -> np.ndarray:
        """Every distinct solution the built-in seeds find (k, 6), within limits."""
        goal = self.world_base * pin.SE3(np.asarray(pose, dtype=float))
        found: list[np.ndarray] = []
        for s in self._seeds:
            q = self._solve(goal, s, tol, 60)
            if q is None:
                continue
            q = self._into_limits(q, np.zeros(6))
            if q is None:
                continue
            if all(np.abs((q - f + math.pi) % _TWO_PI - math.pi).max() > 1e-5 for f in found):
                found.append(q)
        if not found:
            return np.zeros((0, 6))
        return np.stack(found)


class UR20(URArm):
    """The Universal Robots UR20 (reach 1.75 m, payload 20 kg)."""

    def __init__(self) -> None:
        super().__init__("ur20")
