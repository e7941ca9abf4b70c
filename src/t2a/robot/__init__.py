"""The robot layer: UR arms, gripper, reachability and collision checks, motion.

``t2a.robot.UR20()`` is the paper's arm; `check_plan` proves a plan buildable
and returns the checked motion the executors run.
"""

from __future__ import annotations

from t2a.robot.kinematics import UR20, URArm, matrix_to_pose, pose_to_matrix
from t2a.robot.params import UR_MODELS, URParams, ur_params
from t2a.robot.urdf import ur_urdf

__all__ = [
    "UR20",
    "UR_MODELS",
    "URArm",
    "URParams",
    "matrix_to_pose",
    "pose_to_matrix",
    "ur_params",
    "ur_urdf",
]
