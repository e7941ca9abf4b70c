"""`DesignOptions`: every choice a `Design` run depends on, saved with the run."""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, model_validator

from t2a.models import Cell, ComponentLibrary
from t2a.models._base import T2AModel

__all__ = ["DesignOptions"]


class DesignOptions(T2AModel):
    """Options of a run; the defaults run offline (parametric generator, heuristic assigner).

    Scale: the cube edge is ``pitch`` when given, else ``library.cube_edge``
    (0.10 m). The object is scaled so that its largest extent spans ``cubes``
    cubes, unless ``height`` (metres) asks for a real height instead.
    """

    generator: str = "parametric"
    seed: int = 0
    generator_options: dict[str, Any] = Field(default_factory=dict)
    mesh_file: str | None = Field(default=None, description="name of the imported mesh file")
    up: str | None = Field(default=None, description="up axis of the input mesh, if not its own")
    units: str | None = Field(default=None, description="units of the input mesh, if not its own")
    pitch: float | None = Field(default=None, gt=0, description="cube edge override, metres")
    cubes: int = Field(default=10, ge=1, description="cubes across the largest extent")
    height: float | None = Field(default=None, gt=0, description="real height, metres")
    max_cubes: int | None = Field(default=20000, ge=1)
    islands: Literal["drop", "join", "keep"] = "drop"
    renderer: str = "default"
    image_size: int = Field(default=1024, ge=64, le=4096)
    assigner: str = "heuristic"
    vlm: str | None = Field(default=None, description="VLM provider for the vlm assigner")
    model: str | None = Field(default=None, description="model name for the provider")
    assigner_options: dict[str, Any] = Field(default_factory=dict)
    component: str = "panel"
    library: ComponentLibrary = Field(default_factory=ComponentLibrary)
    cell: Cell = Field(default_factory=Cell)
    check_robot: bool = Field(default=True, description="run the robot feasibility check")

    @model_validator(mode="after")
    def _library_matches_pitch(self) -> DesignOptions:
        if self.pitch is not None and self.pitch != self.library.cube_edge:
            w, h = self.library.panel_size
            scale = self.pitch / self.library.cube_edge
            library = self.library.model_copy(
                update={"cube_edge": self.pitch, "panel_size": (w * scale, h * scale)}
            )
            object.__setattr__(self, "library", library)
        return self

    @property
    def cube_edge(self) -> float:
        """The structural cube edge in force, metres."""
        return self.library.cube_edge
