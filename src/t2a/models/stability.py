"""The stability report: what `t2a.assembly.stability.check_stability` found.

The finished structure's margin (the gravity factor it withstands), the magnet
connection that limits it, the overhangs, and one `BuildStateCheck` per build
state checked. Pure data: the linear program lives in `t2a.assembly.stability`.
"""

from __future__ import annotations

from typing import Literal

from pydantic import ConfigDict, Field

from t2a.models.base import T2AModel
from t2a.models.loads import Load

__all__ = ["BuildStateCheck", "ConnectionLoad", "LoadCaseCheck", "Overhang", "StabilityReport"]


class ConnectionLoad(T2AModel):
    """How hard one magnet connection works in the solution found."""

    first: int = Field(description="build step of the component the force comes from")
    second: int = Field(description="build step of the component it holds")
    voxels: tuple[tuple[int, int, int], tuple[int, int, int]]
    kind: Literal["cube-cube", "cube-panel"]
    mode: Literal["tension", "shear", "torsion"]
    utilization: float = Field(description="fraction of the connection's capacity in use")


class Overhang(T2AModel):
    """Face-connected cubes with no column of cubes under them down to the plate."""

    steps: tuple[int, ...]
    voxels: tuple[tuple[int, int, int], ...]


class BuildStateCheck(T2AModel):
    """The stability of the structure built up to and including ``step``.

    (Named ``StepCheck`` before; that name remains a deprecated alias in
    `t2a.assembly.stability`.)
    """

    model_config = ConfigDict(
        frozen=True, extra="forbid", validate_default=True, ser_json_inf_nan="strings"
    )

    step: int
    layer: int
    stable: bool
    margin: float = Field(description="gravity factor withstood; inf needs no magnet; 0 tips")
    exact: bool = Field(description="False: the margin is a lower bound (reduced program)")


class LoadCaseCheck(T2AModel):
    """What one load case does to the finished structure."""

    model_config = ConfigDict(
        frozen=True, extra="forbid", validate_default=True, ser_json_inf_nan="strings"
    )

    name: str
    loads: tuple[Load, ...]
    stable: bool = Field(description="the structure holds gravity and the loads (margin >= 1)")
    margin: float = Field(
        description="factor on every load, gravity included, the structure withstands "
        "(inf: no magnet needed; 0: no equilibrium)"
    )
    exact: bool = Field(description="False: the margin is a lower bound")
    weakest: ConnectionLoad | None = None
    utilization: tuple[ConnectionLoad, ...] = Field(
        default=(), description="the most used magnet connections, most used first"
    )
    message: str


class StabilityReport(T2AModel):
    """The static check of a plan: the finished structure and its build states."""

    model_config = ConfigDict(
        frozen=True, extra="forbid", validate_default=True, ser_json_inf_nan="strings"
    )

    stable: bool = Field(description="the finished structure stands (margin >= 1)")
    margin: float = Field(
        description="gravity factor the finished structure withstands (inf: no magnet "
        "needed; 0: no equilibrium, it tips over)"
    )
    exact: bool = Field(
        description="the margin is the optimum over every connection (False: a lower bound "
        "from the reduced program, for plans over ``exact_limit`` components)"
    )
    weakest: ConnectionLoad | None = Field(
        default=None, description="the connection that limits the margin, if any magnet works"
    )
    overhangs: tuple[Overhang, ...] = ()
    checks: tuple[BuildStateCheck, ...] = Field(default=(), description="build states checked")
    first_unstable_step: int | None = Field(
        default=None, description="first build step found unstable (the finished one included)"
    )
    message: str
    load_cases: tuple[LoadCaseCheck, ...] = Field(
        default=(), description="the finished structure under each load case, gravity included"
    )
    load_notes: tuple[str, ...] = Field(
        default=(), description="how the load cases were chosen (parts with no known use)"
    )

    @property
    def holds_loads(self) -> bool:
        """Every load case holds (True when none was checked)."""
        return all(case.stable for case in self.load_cases)
