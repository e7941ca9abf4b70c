"""`SceneState`: what takes part in a collision check, as a value.

A check asks "does the arm at q collide?" of a cell in some state of the build:
how many components stand, what the gripper holds and how, whether the parts
wait at the sources, how far the S1 stack has gone down, and the turntable's
angle. That state is a frozen value passed to
`t2a.robot.collision.CollisionScene.set_state` (as compas_fab passes a robot
cell state), so two equal states are one state and the scene rebuilds nothing
for the one in force.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["SceneState"]


@dataclass(frozen=True)
class SceneState:
    """What takes part in a check, as a value (`CollisionScene.set_state`).

    Attributes:
        placed: components ``0 .. placed-1`` stand in the structure.
        held: the kind of the part in the gripper, or ``None``.
        held_pose: that part in the TCP frame, a 4x4 matrix row by row (16 floats).
        source_parts: whether the parts waiting at S0 and at S1 are there.
        stack_picked: panels already taken from S1 (the stack is that much lower).
        table: the turntable angle (rad): the structure stands turned by it.
    """

    placed: int = 0
    held: str | None = None
    held_pose: tuple[float, ...] = ()
    source_parts: tuple[bool, bool] = (True, True)
    stack_picked: int = 0
    table: float = 0.0

    @classmethod
    def of(
        cls,
        *,
        placed: int,
        holding: tuple[str, np.ndarray] | None,
        source_parts: bool | tuple[bool, bool],
        stack_picked: int,
        table: float = 0.0,
    ) -> SceneState:
        """The state from ``holding`` as ``(kind, T_tcp_part)`` and one flag or two for the
        sources (the other arguments are the attributes)."""
        parts = (source_parts, source_parts) if isinstance(source_parts, bool) else source_parts
        return cls(
            placed=placed,
            held=None if holding is None else holding[0],
            held_pose=()
            if holding is None
            else tuple(np.asarray(holding[1], float).ravel().tolist()),
            source_parts=(bool(parts[0]), bool(parts[1])),
            stack_picked=stack_picked,
            table=table,
        )

    @property
    def held_matrix(self) -> np.ndarray:
        """``held_pose`` as a 4x4 matrix (the held part in the TCP frame)."""
        return np.array(self.held_pose, float).reshape(4, 4)
