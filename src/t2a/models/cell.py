"""`Cell`: the robot cell an assembly is built in (robot, plate, sources, gripper).

Every number of a cell must be finite (``Infinity`` and ``NaN`` are refused,
in JSON too), the robot must be a known model and its home configuration
within that model's joint limits: a cell is checked whole when it is made or
read (`Cell.from_file`), not at the robot check minutes later.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import ConfigDict, Field, ValidationError, field_validator, model_validator

from t2a.errors import T2AError
from t2a.models.base import Array, T2AModel

__all__ = ["Cell", "Gripper", "Turntable"]

_HOME = np.array([0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0.0])


class Gripper(T2AModel):
    """A parallel gripper on the flange.

    Robotiq publishes its TCP offsets in manuals not available to us: the
    defaults are documented guesses (Hand-E: TCP 0.15 m out of the flange;
    2F-85: 0.175 m). Widths in metres; ``force`` on Robotiq's 0-255 scale.
    """

    model_config = ConfigDict(allow_inf_nan=False)

    model: Literal["hand-e", "2f-85"] = "hand-e"
    tcp: Annotated[np.ndarray, Array(np.float64, (6,))] = Field(
        default=np.array([0.0, 0.0, 0.15, 0.0, 0.0, 0.0]),
        description="TCP in the flange (tool0) frame: x, y, z (m), rotation vector (rad)",
    )
    stroke: float = Field(default=0.05, gt=0, description="full opening, metres")
    open_width: float = Field(default=0.05, gt=0, description="w_open, metres")
    release_width: float = Field(default=0.04, gt=0, description="w_release, metres")
    force: int = Field(default=100, ge=0, le=255, description="f_grab, Robotiq 0-255")
    body: tuple[float, float] | None = Field(
        default=None,
        description="collision box of the body across the TCP axis: along the closing axis "
        "and across it (m); None: the model's (Hand-E 0.09 x 0.07, 2F-85 0.14 x 0.07)",
    )

    @model_validator(mode="after")
    def _check(self) -> Gripper:
        if self.open_width > self.stroke or self.release_width > self.stroke:
            raise ValueError(f"widths cannot exceed the gripper's stroke ({self.stroke} m)")
        if self.body is not None and min(self.body) <= 0:
            raise ValueError(
                f"the body's size must be two positive lengths in metres, not {self.body}"
            )
        return self


class Turntable(T2AModel):
    """A rotary table under the build plate: it turns the structure about the build z axis.

    A 1 m object with panels on every side cannot be built by one arm from one
    base pose: the far side's panels are out of reach and the near side's are
    too close to the base. The turntable presents each side to the arm. Its
    axis is the build frame's z axis (the plate centre); at angle 0 the build
    frame is the cell frame, in which every other `Cell` pose is given. A turn
    by ``angle`` rotates the plate and everything on it by ``angle`` (rad,
    counter-clockwise seen from above); the robot and the sources stay.

    The table stops at multiples of ``step`` (default 15°, 24 stops): the check
    searches these angles for one from which the arm can place each component
    (`t2a.robot.component`), so a finer step gives it more ways to present a
    side, at the price of more angles to screen. The robot's program commands it
    through the controller's general purpose registers with a handshake that a
    PLC or the table's own controller answers (`t2a.executors.urscript`):
    the target angle in millidegrees on output integer register
    ``angle_register``, a request on output boolean register
    ``request_register``, and the table's "in position" on input boolean
    register ``done_register``.
    """

    model_config = ConfigDict(allow_inf_nan=False)

    radius: float = Field(default=0.6, gt=0, description="the round top's radius, metres")
    step: float = Field(
        default=math.pi / 12, gt=0, le=2 * math.pi, description="angle between stops, rad"
    )
    speed: float = Field(default=math.radians(45), gt=0, description="top speed, rad/s")
    acceleration: float = Field(default=math.radians(90), gt=0, description="rad/s^2")
    settle: float = Field(default=0.5, ge=0, description="s, after each turn")
    angle_register: int = Field(default=24, ge=0, le=47, description="output int register")
    request_register: int = Field(default=64, ge=0, le=127, description="output bool register")
    done_register: int = Field(default=64, ge=0, le=127, description="input bool register")

    def stops(self) -> np.ndarray:
        """The angles the table stops at, wrapped into (-pi, pi] (rad), smallest turn first."""
        n = max(1, round(2 * math.pi / self.step))
        angles = np.remainder(self.step * np.arange(n) + math.pi, 2 * math.pi) - math.pi
        angles[angles <= -math.pi + 1e-12] = math.pi
        return angles[np.lexsort((-angles, np.abs(angles)))]

    def turn_duration(self, start: float, end: float) -> float:
        """Seconds for a turn from ``start`` to ``end`` (rad): trapezoidal profile plus settle."""
        delta = abs(end - start)
        if delta < 1e-12:
            return 0.0
        v, a = self.speed, self.acceleration
        cruise = delta >= v * v / a  # reaches top speed
        moving = delta / v + v / a if cruise else 2.0 * math.sqrt(delta / a)
        return moving + self.settle


class Cell(T2AModel):
    """The robot cell, in the build frame (origin at the plate centre, z up, metres).

    Poses are ``(x, y, z, rx, ry, rz)``: metres and a rotation vector. ``s0_pose``
    is where a structural cube is picked (its centre); ``s1_pose`` is the centre
    of the top panel of a full ``s1_count`` stack, which drops by one panel
    thickness per pick: the default 100 panels of 5 mm stand 0.5 m tall on a
    stand whose top is 2 cm above the plate, so the last panel is still
    picked above the plate. When the stack is empty the program waits for the
    operator to refill it and say so on digital input ``s1_refill_input``.
    The S0 feeder holds ``s0_count`` cubes (100 by default, a 0.1 m³ magazine
    of 10 cm cubes); it presents each cube at ``s0_pose`` and takes returned
    cubes back at the same pose (`t2a.edit_plan`, `t2a.disassembly_plan`). A
    return to a full stack or feeder waits for the operator to empty it.

    With a ``turntable`` (the default) the build plate is its round top
    (``turntable.radius``, ``plate_thickness`` thick) and turns with it;
    ``plate_size`` is the square plate of a cell without one. A turn is used
    only when the arm cannot place a component at the current angle.
    """

    model_config = ConfigDict(allow_inf_nan=False)

    robot: str = Field(default="ur20", description="robot model name")
    base_pose: Annotated[np.ndarray, Array(np.float64, (6,))] = Field(
        default=np.array([0.0, -1.05, 0.0, 0.0, 0.0, math.pi / 2]),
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
    s0_count: int = Field(
        default=100,
        ge=1,
        description="cubes the S0 feeder holds when full; an edit or a disassembly returns "
        "cubes into it at s0_pose until it is full",
    )
    s1_pose: Annotated[np.ndarray, Array(np.float64, (6,))] = Field(
        default=np.array([-0.75, -0.55, 0.52, 0.0, 0.0, 0.0]),
        description="top panel of a full S1 stack; the stack (s1_count panels) stands below it",
    )
    s1_count: int = Field(default=100, ge=1, description="panels in a full stack")
    s1_refill_input: int | None = Field(
        default=0,
        ge=0,
        le=7,
        description="standard digital input the operator sets after refilling an empty S1 "
        "stack (the program waits for it to go on, then off); None: no refills",
    )
    safe_height: float = Field(default=0.15, gt=0, description="h_safe, metres")
    gripper: Gripper = Field(default_factory=Gripper)
    turntable: Turntable | None = Field(
        default_factory=Turntable,
        description="the rotary table under the plate; None for a fixed plate",
    )

    @field_validator("robot")
    @classmethod
    def _known_robot(cls, robot: str) -> str:
        known = _robot_models()
        if _robot_key(robot) not in known:
            raise ValueError(
                f"unknown robot model {robot!r}; known models: {', '.join(sorted(known))}"
            )
        return robot

    @model_validator(mode="after")
    def _check(self) -> Cell:
        w, d = self.plate_size
        if not (w > 0 and d > 0):
            raise ValueError("plate_size must be two positive lengths in metres")
        params = _robot_models()[_robot_key(self.robot)]
        lower, upper = np.asarray(params.lower), np.asarray(params.upper)
        outside = np.flatnonzero((self.home_q < lower - 1e-9) | (self.home_q > upper + 1e-9))
        if len(outside):
            j = int(outside[0])
            raise ValueError(
                f"home_q joint {j + 1} is {self.home_q[j]:.4g} rad, outside the {params.name} "
                f"limits [{lower[j]:.4g}, {upper[j]:.4g}] rad"
            )
        return self

    def pick_pose(self, source: int, picked: int = 0, panel_thickness: float = 0.0) -> np.ndarray:
        """Where the next part is picked at ``source`` (0 or 1): a pose (m, rotation vector).

        S0's cube waits at ``s0_pose``; the top panel of the S1 stack is
        ``s1_pose`` lowered by ``picked`` (panels already taken) times
        ``panel_thickness`` (m).
        """
        if source == 0:
            return self.s0_pose.copy()
        pose = self.s1_pose.copy()
        pose[2] -= picked * panel_thickness
        return pose

    @classmethod
    def from_file(cls, path: str | os.PathLike[str]) -> Cell:
        """Read a cell from a JSON file (UTF-8, the fields of `Cell`; all optional).

        Raises:
            T2AError: the file cannot be read, is not UTF-8, is not JSON (or uses
                ``NaN``/``Infinity``), or is not a valid cell; the one-line
                message names the file and the field.
        """
        p = Path(path)
        name = f"the cell file {str(p)!r}"
        try:
            data = p.read_bytes()
        except FileNotFoundError:
            raise T2AError(f"{name} does not exist; check the path") from None
        except IsADirectoryError:
            raise T2AError(f"{name} is a folder; give the path of a cell JSON file") from None
        except OSError as exc:
            raise T2AError(f"cannot read {name}: {exc.strerror or exc}") from None
        try:
            text = data.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            raise T2AError(
                f"{name} is not UTF-8 text (byte 0x{data[exc.start]:02x} at offset "
                f"{exc.start}); save it as UTF-8 JSON"
            ) from None
        try:
            raw = json.loads(text, parse_constant=_refuse_constant)
        except json.JSONDecodeError as exc:
            raise T2AError(
                f"{name} is not valid JSON: {exc.msg} at line {exc.lineno}, column {exc.colno}"
            ) from None
        except ValueError as exc:
            raise T2AError(f"{name} is not valid JSON for a cell: {exc}") from None
        if not isinstance(raw, dict):
            raise T2AError(
                f"{name} must hold one JSON object of Cell fields "
                f'(e.g. {{"robot": "ur20"}}), not a {type(raw).__name__}'
            )
        try:
            return cls.model_validate(raw)
        except ValidationError as exc:
            raise T2AError(f"{name} is not a valid cell: {_problems(exc)}") from None


def _robot_key(robot: str) -> str:
    """The robot name as `t2a.robot.ur_params` looks it up."""
    return robot.lower().replace("-", "").replace("_", "")


def _robot_models() -> dict[str, Any]:
    from t2a.robot.params import UR_MODELS  # here: t2a.robot imports the models

    return UR_MODELS


def _refuse_constant(word: str) -> Any:
    raise ValueError(f"{word} is not a number a cell can hold; give finite numbers")


def _problems(exc: ValidationError) -> str:
    """The problems of an invalid cell on one line: the field, what is wrong, the value."""
    out = []
    for error in exc.errors():
        loc = ".".join(str(part) for part in error["loc"]) or "cell"
        given = error.get("input")
        shown = "" if isinstance(given, (dict, list)) else f" (got {given!r})"
        msg = str(error["msg"]).removeprefix("Value error, ")
        out.append(f"{loc}: {msg[:1].lower() + msg[1:]}{shown}")
    return "; ".join(out)
