"""The `parametric` generator backend: `build_mesh` behind the generator plugin interface."""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from t2a.generators.parametric import build_mesh
from t2a.models import Mesh
from t2a.plugins.backends import Generator

__all__ = ["ParametricGenerator"]


class ParametricGenerator(Generator):
    """Offline default: everyday objects (chairs, tables, lamps, shelves...) built from parts."""

    name = "parametric"
    description = (
        "offline: chairs, stools, benches, tables, desks, lamps, shelves, bins, bowls, "
        "vases, boxes, stairs, arches, towers, houses, beds, cabinets, ladders, mugs, "
        "block letters and more, built from named parts (metres, z up)"
    )

    class Options(BaseModel):
        """Options of the parametric generator."""

        model_config = ConfigDict(extra="forbid")

        sections: int = Field(32, ge=6, le=256, description="segments around round parts")

    def generate(self, prompt: str, *, seed: int = 0, **options: Any) -> Mesh:
        """Read ``prompt`` and build its object; see `t2a.generators.parametric.build_mesh`."""
        opts = self.parse_options(options)
        return build_mesh(prompt, seed=seed, sections=opts.sections)
