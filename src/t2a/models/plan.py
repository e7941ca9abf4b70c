"""`AssemblyPlan`: components in build order, with the paper's lists C and T as views."""

from __future__ import annotations

from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field, model_validator
from pydantic_core import PydanticCustomError

from t2a.models.base import Array, T2AModel
from t2a.models.cell import Cell
from t2a.models.directions import Direction
from t2a.models.library import ComponentLibrary

__all__ = ["PLAN_FORMAT", "PLAN_FORMAT_VERSION", "AssemblyPlan", "Component"]

_TYPE = {"structural": 0, "panel": 1}

#: The ``format`` key of ``plan.json``.
PLAN_FORMAT = "t2a-plan"
#: The ``format_version`` of the ``plan.json`` this t2a writes; it reads this one and older.
PLAN_FORMAT_VERSION = 1
_FILE_KEYS = frozenset({"C", "T", "S", "format", "format_version"})


def _check_format(data: dict[str, Any]) -> None:
    """Refuse JSON of another format or of a newer version (files without the keys pass:
    plan.json files written before the keys existed)."""
    fmt = data.get("format", PLAN_FORMAT)
    if fmt != PLAN_FORMAT:
        raise PydanticCustomError(
            "plan_format",
            "this is not a t2a plan: its format is {given}, a plan's is {want}",
            {"given": repr(fmt), "want": repr(PLAN_FORMAT)},
        )
    version = data.get("format_version", PLAN_FORMAT_VERSION)
    if isinstance(version, bool) or not isinstance(version, int) or version < 1:
        raise PydanticCustomError(
            "plan_format",
            "format_version must be a positive integer, got {given}",
            {"given": repr(version)},
        )
    if version > PLAN_FORMAT_VERSION:
        raise PydanticCustomError(
            "plan_format",
            "the plan is {fmt} version {version}, newer than this t2a reads (up to "
            "version {newest}); upgrade t2a to read it",
            {"fmt": PLAN_FORMAT, "version": version, "newest": PLAN_FORMAT_VERSION},
        )


class Component(T2AModel):
    """One component placed in the build frame.

    ``pose`` is the component's own frame: ``(x, y, z, rx, ry, rz)`` in metres
    and a rotation vector. For a panel, the frame's z axis is the panel normal
    (pointing out of the face it covers). ``t`` is the paper's type (0
    structural, 1 panel) and ``s`` its source (0 the S0 cube feeder, 1 the S1
    panel stack). ``approach`` is the unit direction the component moves along
    in its final approach (down for cubes and upward panels, against the
    outward normal for panels on vertical faces).
    """

    kind: Literal["structural", "panel"]
    t: Literal[0, 1]
    s: Literal[0, 1]
    pose: Annotated[np.ndarray, Array(np.float64, (6,))]
    approach: Annotated[np.ndarray, Array(np.float64, (3,))]
    voxel: tuple[int, int, int]
    face: Direction | None = None
    label: int | None = None

    @model_validator(mode="after")
    def _check(self) -> Component:
        if self.t != _TYPE[self.kind]:
            raise ValueError(f"a {self.kind} component has type t = {_TYPE[self.kind]}")
        if abs(float(np.linalg.norm(self.approach)) - 1.0) > 1e-6:
            raise ValueError("approach must be a unit vector")
        if self.kind == "panel" and self.face is None:
            raise ValueError("a panel names the voxel face it covers")
        return self


class AssemblyPlan(T2AModel):
    """Components in build order, and the library and cell the plan was made for.

    ``prompt`` and ``labels`` record what the plan was made from (the user's
    description and the assigned labels that carry panels). JSON written with
    the paper's lists beside the components (keys ``C``, ``T``, ``S``, as
    ``plan.json`` holds them) validates too: those lists must agree with the
    components and are then dropped, since they are views of them. So are
    ``plan.json``'s ``format`` and ``format_version``: another format, or a
    version newer than `PLAN_FORMAT_VERSION`, is refused.
    """

    components: tuple[Component, ...]
    library: ComponentLibrary = Field(default_factory=ComponentLibrary)
    cell: Cell = Field(default_factory=Cell)
    prompt: str | None = Field(default=None, description="the description the plan was made for")
    labels: tuple[int, ...] = Field(default=(), description="the labels that carry panels")

    @model_validator(mode="before")
    @classmethod
    def _drop_views(cls, data: Any) -> Any:
        if not isinstance(data, dict) or not _FILE_KEYS & set(data):
            return data
        _check_format(data)
        data = dict(data)
        data.pop("format", None)
        data.pop("format_version", None)
        views = {key: data.pop(key) for key in ("C", "T", "S") if key in data}
        if not views:
            return data
        comps = data.get("components", ())
        try:
            poses = [list(c["pose"] if isinstance(c, dict) else c.pose) for c in comps]
            types = [c["t"] if isinstance(c, dict) else c.t for c in comps]
            sources = [c["s"] if isinstance(c, dict) else c.s for c in comps]
        except (KeyError, TypeError):
            return data  # let field validation report the malformed components
        expected = {"C": poses, "T": types, "S": sources}
        for key, value in views.items():
            want = np.asarray(expected[key], dtype=float)
            got = np.asarray(value, dtype=float)
            if got.shape != want.shape or not np.allclose(got, want, atol=1e-9):
                raise ValueError(
                    f"{key} disagrees with the components; edit the components, "
                    f"not the {key} list (it is a view of them)"
                )
        return data

    @property
    def coordinates(self) -> np.ndarray:
        """The paper's C: (n, 6) poses in build order."""
        if not self.components:
            return np.zeros((0, 6))
        return np.stack([c.pose for c in self.components])

    @property
    def types(self) -> np.ndarray:
        """The paper's T: (n,) component types in build order (0 cube, 1 panel)."""
        return np.array([c.t for c in self.components], dtype=np.int8)

    @property
    def sources(self) -> np.ndarray:
        """(n,) source of each component (0 S0 feeder, 1 S1 stack)."""
        return np.array([c.s for c in self.components], dtype=np.int8)
