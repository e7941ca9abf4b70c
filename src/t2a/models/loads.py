"""Loads in use: forces that rest on a structure besides its own weight.

A `Load` is a force in newtons in the build frame (metres, z up), either at a
point (carried by the component that holds that point) or spread evenly over
the panels of some labels. A `LoadCase` is a named set of loads checked
together; `t2a.check_stability` reports one
`t2a.models.stability.LoadCaseCheck` per case, whose
margin is the factor on every load of the case, gravity included.
"""

from __future__ import annotations

import math

from pydantic import Field, field_validator, model_validator

from t2a.models.base import T2AModel

__all__ = ["Load", "LoadCase"]


class Load(T2AModel):
    """A force on the structure: at a point, or spread over the panels of labels.

    Give exactly one of ``at`` and ``labels``.
    """

    force: tuple[float, float, float] = Field(description="newtons, build frame (z up)")
    at: tuple[float, float, float] | None = Field(
        default=None, description="point of application, metres, build frame"
    )
    labels: tuple[int, ...] = Field(
        default=(), description="spread evenly over the panels of these labels"
    )
    name: str = ""

    @field_validator("force", "at")
    @classmethod
    def _finite(cls, value: tuple[float, ...] | None) -> tuple[float, ...] | None:
        if value is not None and not all(math.isfinite(v) for v in value):
            raise ValueError("a load's force and point must be finite numbers")
        return value

    @field_validator("labels")
    @classmethod
    def _positive(cls, labels: tuple[int, ...]) -> tuple[int, ...]:
        if any(label < 1 for label in labels):
            raise ValueError("labels are positive integers")
        return tuple(sorted(set(labels)))

    @model_validator(mode="after")
    def _one_place(self) -> Load:
        if (self.at is None) == (not self.labels):
            raise ValueError(
                "give a load either a point (at=(x, y, z) in metres) or the labels "
                "whose panels carry it (labels=(...)), not both and not neither"
            )
        return self

    def describe(self) -> str:
        """One line: the force and where it acts."""
        fx, fy, fz = (v + 0.0 for v in self.force)  # no "-0"
        where = (
            "at ({:.2f}, {:.2f}, {:.2f}) m".format(*self.at)
            if self.at is not None
            else "over the panels of label(s) " + ", ".join(map(str, self.labels))
        )
        head = f"{self.name}: " if self.name else ""
        return f"{head}({fx:.0f}, {fy:.0f}, {fz:.0f}) N {where}"


class LoadCase(T2AModel):
    """Loads checked together, on top of gravity."""

    name: str
    loads: tuple[Load, ...]
