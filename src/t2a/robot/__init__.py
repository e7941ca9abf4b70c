"""The robot layer: UR arms, gripper, reachability and collision checks, motion.

``t2a.robot.UR20()`` is the paper's arm; `check_plan` proves a plan buildable
and returns the checked motion the executors run (see ``docs/robot.md``).
Names load on first use: importing the package, or reading a report
(`t2a.robot.report`), loads no solver; `URArm` loads Pinocchio, `check_plan`
Pinocchio, coal and Ruckig.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from t2a._lazy import lazy_exports

if TYPE_CHECKING:
    from t2a.robot.check import check_plan
    from t2a.robot.context import CheckSettings
    from t2a.robot.edit_check import check_edit
    from t2a.robot.envelope import CellEnvelope, cell_envelope
    from t2a.robot.frames import held_size, matrix_to_pose, pose_to_matrix, table_turn
    from t2a.robot.kinematics import UR20, URArm, analytic_ik
    from t2a.robot.motion import MotionLimits, motion_limits
    from t2a.robot.params import UR_MODELS, URParams, ur_params
    from t2a.robot.placement import Placement, apply_placement, search_placement
    from t2a.robot.report import ComponentCheck, FeasibilityReport, MotionStepCheck, Segment
    from t2a.robot.state import SceneState
    from t2a.robot.urdf import ur_urdf

__all__ = [
    "UR20",
    "UR_MODELS",
    "CellEnvelope",
    "CheckSettings",
    "ComponentCheck",
    "FeasibilityReport",
    "MotionLimits",
    "MotionStepCheck",
    "Placement",
    "SceneState",
    "Segment",
    "URArm",
    "URParams",
    "analytic_ik",
    "apply_placement",
    "cell_envelope",
    "check_edit",
    "check_plan",
    "held_size",
    "matrix_to_pose",
    "motion_limits",
    "pose_to_matrix",
    "search_placement",
    "table_turn",
    "ur_params",
    "ur_urdf",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "UR20": "t2a.robot.kinematics",
        "UR_MODELS": "t2a.robot.params",
        "CellEnvelope": "t2a.robot.envelope",
        "CheckSettings": "t2a.robot.context",
        "ComponentCheck": "t2a.robot.report",
        "FeasibilityReport": "t2a.robot.report",
        "MotionLimits": "t2a.robot.motion",
        "MotionStepCheck": "t2a.robot.report",
        "Placement": "t2a.robot.placement",
        "SceneState": "t2a.robot.state",
        "Segment": "t2a.robot.report",
        "StepCheck": "t2a.robot.report",  # deprecated: MotionStepCheck
        "URArm": "t2a.robot.kinematics",
        "URParams": "t2a.robot.params",
        "analytic_ik": "t2a.robot.kinematics",
        "apply_placement": "t2a.robot.placement",
        "cell_envelope": "t2a.robot.envelope",
        "check_edit": "t2a.robot.edit_check",
        "check_plan": "t2a.robot.check",
        "held_size": "t2a.robot.frames",
        "matrix_to_pose": "t2a.robot.frames",
        "motion_limits": "t2a.robot.motion",
        "pose_to_matrix": "t2a.robot.frames",
        "search_placement": "t2a.robot.placement",
        "table_turn": "t2a.robot.frames",
        "ur_params": "t2a.robot.params",
        "ur_urdf": "t2a.robot.urdf",
    },
)
