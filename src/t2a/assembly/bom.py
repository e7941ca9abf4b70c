"""`bill_of_materials`: what a plan needs from the feeder and the panel stack."""

from __future__ import annotations

import numpy as np
from pydantic import Field

from t2a.assembly.components import component_boxes
from t2a.models import AssemblyPlan
from t2a.models.base import T2AModel

__all__ = ["BillOfMaterials", "bill_of_materials"]


class BillOfMaterials(T2AModel):
    """Counts, masses and sizes of one plan (kilograms, metres, square metres)."""

    cubes: int = Field(ge=0, description="structural cubes (source S0)")
    panels: int = Field(ge=0, description="panels (source S1)")
    panels_by_label: dict[int, int] = Field(default_factory=dict)
    panels_by_face: dict[str, int] = Field(default_factory=dict)
    cube_mass: float = Field(ge=0, description="kg, all cubes")
    panel_mass: float = Field(ge=0, description="kg, all panels")
    total_mass: float = Field(ge=0, description="kg")
    panel_area: float = Field(ge=0, description="m², panel faces covered")
    size: tuple[float, float, float] = Field(description="bounding box x, y, z, metres")
    layers: int = Field(ge=0, description="cube layers")
    panel_stacks: int = Field(ge=0, description="full S1 stacks needed (cell.s1_count each)")

    def to_text(self) -> str:
        """A short human-readable summary, one item a line."""
        x, y, z = self.size
        lines = [
            f"structural cubes  {self.cubes:>8d}   {self.cube_mass:10.2f} kg",
            f"panels            {self.panels:>8d}   {self.panel_mass:10.2f} kg"
            f"   {self.panel_area:.3f} m²",
            f"total                        {self.total_mass:10.2f} kg",
            f"size              {x:.2f} × {y:.2f} × {z:.2f} m, {self.layers} layers",
        ]
        lines += [f"  label {k:>4d}: {v} panels" for k, v in sorted(self.panels_by_label.items())]
        return "\n".join(lines)


def bill_of_materials(plan: AssemblyPlan) -> BillOfMaterials:
    """Count a plan's components and add up their masses and panel area.

    Args:
        plan: the plan; masses and panel size come from its library.
    """
    lib = plan.library
    types = plan.types
    n_cubes = int((types == 0).sum())
    n_panels = int((types == 1).sum())
    by_label: dict[int, int] = {}
    by_face: dict[str, int] = {}
    layers = set()
    for c in plan.components:
        if c.kind == "panel":
            if c.label is not None:
                by_label[c.label] = by_label.get(c.label, 0) + 1
            if c.face is not None:
                by_face[c.face] = by_face.get(c.face, 0) + 1
        else:
            layers.add(c.voxel[2])
    if plan.components:
        lo, hi, _ = component_boxes(plan)
        size = tuple(float(v) for v in hi.max(axis=0) - lo.min(axis=0))
    else:
        size = (0.0, 0.0, 0.0)
    cube_mass = n_cubes * lib.cube_mass
    panel_mass = n_panels * lib.panel_mass
    return BillOfMaterials(
        cubes=n_cubes,
        panels=n_panels,
        panels_by_label=by_label,
        panels_by_face=by_face,
        cube_mass=cube_mass,
        panel_mass=panel_mass,
        total_mass=cube_mass + panel_mass,
        panel_area=n_panels * float(np.prod(lib.panel_size)),
        size=size,
        layers=len(layers),
        panel_stacks=-(-n_panels // plan.cell.s1_count),
    )
