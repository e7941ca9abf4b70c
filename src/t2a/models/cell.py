"""`Cell`: the robot cell an assembly is built in (robot, plate, sources, gripper)."""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from t2a.models._base import Array, T2AModel

__all__ = ["Cell", "Gripper"]

_HOME = np.array([0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0.0])


class Gripper(T2AModel):
    """A parallel gripper on the flange.

    Robotiq publishes its TCP offsets in manuals not available to us: the
    defaults are documented guesses (Hand-E: TCP 0.15 m out of the flange;
    2F-85: 0.175 m). Widths in metres; ``force`` on Robotiq's 0-255 scale.
    """

    model: Literal["hand-e", "2f-85"] = "hand-e"
    tcp: Annotated[np.ndarray, Array(np.float64, (6,))] = Field(
        default=np.array([0.0, 0.0, 0.15, 0.0, 0.0, 0.0]),
        description="TCP in the flange (tool0) frame: x, y, z (m), rotation vector (rad)",
    )
    stroke: float = Field(default=0.05, gt=0, description="full opening, metres")
    open_width: float = Field(default=0.05, gt=0, description="w_open, metres")
    release_width: float = Field(default=0.04, gt=0, description="w_release, metres")
    force: int = Field(default=100, ge=0, le=255, description="f_grab, Robotiq 0-255")

    @model_validator(mode="after")
    def _check(self) -> Gripper:
        if self.open_width > self.stroke or self.release_width > self.stroke:
            raise ValueError(f"widths cannot exceed the gripper's stroke ({self.stroke} m)")
        return self


class Cell(T2AModel):
    """The robot cell, in the build frame (origin at the plate centre, z up, metres).

    Poses are ``(x, y, z, rx, ry, rz)``: metres and a rotation vector. ``s0_pose``
    is where a structural cube is picked (its centre); ``s1_pose`` is the centre
    of the top panel of a full ``s1_count`` stack, which drops by one panel
    thickness per pick: the default 100 panels of 5 mm stand 0.5 m tall on a
    stand whose top is 2 cm above the plate, so the last panel is still
    picked above the plate.
    """

    robot: str = Field(default="ur20", description="robot model name")
    base_pose: Annotated[np.ndarray, Array(np.float64, (6,))] = Field(
        default=np.array([0.0, -0.85, 0.0, 0.0, 0.0, math.pi / 2]),
        description="robot Base frame in the build frame",
    )
    home_q: Annotated[np.ndarray, Array(np.float64, (6,))] = Field(
        default=_HOME, description="p_root, radians"
    )
    plate_size: tuple[float, float] = Field(default=(1.2, 1.2), description="x, y extent, m")
    plate_thickness: float = Field(default=0.02, gt=0, description="below z = 0, metres")
    s0_pose: Annotated[np.ndarray, Array(np.float64, (6,))] = Field(
        default=np.array([0.75, -0.55, 0.05, 0.0, 0.0, 0.0]),
        description="cube pick pose (S0 feeder)",
    )
    s1_pose: Annotated[np.ndarray, Array(np.float64, (6,))] = Field(
        default=np.array([-0.75, -0.55, 0.52, 0.0, 0.0, 0.0]),
        description="top panel of a full S1 stack; the stack (s1_count panels) stands below it",
    )
    s1_count: int = Field(default=100, ge=1, description="panels in a full stack")
    safe_height: float = Field(default=0.15, gt=0, description="h_safe, metres")
    gripper: Gripper = Field(default_factory=Gripper)

    @model_validator(mode="after")
    def _check(self) -> Cell:
        w, d = self.plate_size
        if not (w > 0 and d > 0):
            raise ValueError("plate_size must be two positive lengths in metres")
        return self
