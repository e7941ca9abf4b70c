"""The robot layer: UR arms, gripper, reachability and collision checks, motion.

``t2a.robot.UR20()`` is the paper's arm; `check_plan` proves a plan buildable
and returns the checked motion the executors run (see ``docs/robot.md``).
"""

from __future__ import annotations

from t2a.robot.check import check_plan
from t2a.robot.kinematics import UR20, URArm, analytic_ik, matrix_to_pose, pose_to_matrix
from t2a.robot.motion import MotionLimits, motion_limits
from t2a.robot.params import UR_MODELS, URParams, ur_params
from t2a.robot.placement import Placement, apply_placement, search_placement
from t2a.robot.report import ComponentCheck, FeasibilityReport, Segment, StepCheck
from t2a.robot.urdf import ur_urdf

__all__ = [
    "UR20",
    "UR_MODELS",
    "ComponentCheck",
    "FeasibilityReport",
    "MotionLimits",
    "Placement",
    "Segment",
    "StepCheck",
    "URArm",
    "URParams",
    "analytic_ik",
    "apply_placement",
    "check_plan",
    "matrix_to_pose",
    "motion_limits",
    "pose_to_matrix",
    "search_placement",
    "ur_params",
    "ur_urdf",
]
