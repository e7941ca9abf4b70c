"""Jerk-limited motion with Ruckig: one state-to-state trajectory per segment.

Two kinds of segment, matching what the controller runs:

- **transit** (URScript ``movej``): rest to rest in joint space. Ruckig with
  phase synchronization makes every joint start, accelerate and stop together,
  so the path is the straight line between the two joint vectors, which is
  also the path ``movej`` follows. That line is what the checks sample.
- **line** (URScript ``movel``): the TCP moves along a straight line. Its path
  parameter (metres along the line) follows a 1-DoF Ruckig profile within the
  linear limits; the joint path is the IK solution at closely spaced points,
  interpolated.

The community Ruckig has no intermediate waypoints, hence one trajectory per
segment, each from rest to rest. Times in seconds, angles in radians. Ruckig
loads when the first trajectory is computed: `MotionLimits` (plain data, in
`t2a.models.feasibility`) is re-exported here.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from t2a.errors import FeasibilityError
from t2a.models.feasibility import MotionLimits
from t2a.robot.params import URParams

if TYPE_CHECKING:
    from ruckig import Trajectory

__all__ = [
    "MotionLimits",
    "joint_duration",
    "joint_trajectory",
    "line_duration",
    "line_trajectory",
    "motion_limits",
    "sample_line",
    "sample_transit",
]


def motion_limits(
    params: URParams,
    *,
    speed: float = 0.5,
    linear_speed: float = 0.25,
    linear_acceleration: float = 1.2,
) -> MotionLimits:
    """Limits for a UR model at a fraction ``speed`` (0..1] of its joint speed limits."""
    if not 0 < speed <= 1:
        raise FeasibilityError(f"speed must be a fraction in (0, 1], got {speed}")
    return MotionLimits(
        velocity=np.array(params.velocity) * speed,
        acceleration=np.array(params.acceleration) * speed,
        jerk=np.array(params.jerk) * speed,
        linear_speed=linear_speed,
        linear_acceleration=linear_acceleration,
    )


def _calculate(dofs: int, start: Any, target: Any, vel: Any, acc: Any, jerk: Any) -> Trajectory:
    """One rest-to-rest Ruckig trajectory (Ruckig is imported here, on first use)."""
    from ruckig import InputParameter, Result, Ruckig, Synchronization, Trajectory

    otg = Ruckig(dofs)
    inp = InputParameter(dofs)
    inp.current_position = list(map(float, start))
    inp.target_position = list(map(float, target))
    inp.max_velocity = list(map(float, vel))
    inp.max_acceleration = list(map(float, acc))
    inp.max_jerk = list(map(float, jerk))
    inp.synchronization = Synchronization.Phase
    traj = Trajectory(dofs)
    result = otg.calculate(inp, traj)
    if result not in (Result.Working, Result.Finished):
        raise FeasibilityError(f"Ruckig could not plan from {start} to {target}: {result}")
    return traj


def joint_trajectory(q0: np.ndarray, q1: np.ndarray, limits: MotionLimits) -> Trajectory:
    """The rest-to-rest Ruckig trajectory from ``q0`` to ``q1`` (rad)."""
    return _calculate(6, q0, q1, limits.velocity, limits.acceleration, limits.jerk)


def joint_duration(q0: np.ndarray, q1: np.ndarray, limits: MotionLimits) -> float:
    """Duration (s) of the transit from ``q0`` to ``q1``."""
    if np.allclose(q0, q1, atol=1e-12):
        return 0.0
    return float(joint_trajectory(q0, q1, limits).duration)


def line_trajectory(length: float, limits: MotionLimits) -> Trajectory:
    """The 1-DoF rest-to-rest profile of the path parameter over ``length`` metres."""
    return _calculate(
        1,
        [0.0],
        [length],
        [limits.linear_speed],
        [limits.linear_acceleration],
        [limits.linear_jerk],
    )


def line_duration(length: float, limits: MotionLimits) -> float:
    """Duration (s) of a straight TCP move of ``length`` metres."""
    return 0.0 if length <= 1e-12 else float(line_trajectory(length, limits).duration)


def sample_transit(
    q0: np.ndarray, q1: np.ndarray, limits: MotionLimits, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """Times (n,) and joint values (n, 6) of a transit, every ``dt`` seconds, ends included."""
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    if np.allclose(q0, q1, atol=1e-12):
        return np.zeros(1), q0.reshape(1, 6)
    traj = joint_trajectory(q0, q1, limits)
    times = _times(traj.duration, dt)
    return times, np.array([traj.at_time(float(t))[0] for t in times])


def sample_line(
    path: np.ndarray, length: float, limits: MotionLimits, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """Times (n,) and joint values (n, 6) along a straight TCP move.

    Args:
        path: (m, 6) IK solutions at evenly spaced points of the line, ends included.
        length: the line's length (m).
        limits: the linear limits used.
        dt: sample period (s).
    """
    path = np.asarray(path, float)
    if length <= 1e-12 or len(path) < 2:
        return np.zeros(1), path[:1]
    traj = line_trajectory(length, limits)
    times = _times(traj.duration, dt)
    s = np.array([traj.at_time(float(t))[0][0] for t in times]) / length
    u = np.clip(s, 0.0, 1.0) * (len(path) - 1)
    i = np.minimum(np.floor(u).astype(int), len(path) - 2)
    f = (u - i)[:, None]
    return times, path[i] * (1 - f) + path[i + 1] * f


def _times(duration: float, dt: float) -> np.ndarray:
    n = max(int(np.ceil(duration / dt)), 1)
    return np.linspace(0.0, duration, n + 1)
