"""`ComponentLibrary`: the sizes, masses and magnets of the predefined components."""

from __future__ import annotations

from pydantic import Field, model_validator

from t2a.models.base import T2AModel

__all__ = ["ComponentLibrary"]


class ComponentLibrary(T2AModel):
    """The two component types of the paper (Appendix A), as numbers.

    Defaults describe a 10 cm magnetic lattice cube and a matching 5 mm panel;
    they are plausible values for 3D-printed parts, not measurements of the
    authors' hardware: set your own. Lengths in metres, masses in kilograms,
    forces in newtons.
    """

    cube_edge: float = Field(default=0.10, gt=0, allow_inf_nan=False)
    panel_size: tuple[float, float] = Field(default=(0.10, 0.10))
    panel_thickness: float = Field(default=0.005, gt=0, allow_inf_nan=False)
    cube_mass: float = Field(default=0.20, gt=0, allow_inf_nan=False)
    panel_mass: float = Field(default=0.04, gt=0, allow_inf_nan=False)
    magnet_force: float = Field(
        default=40.0,
        gt=0,
        allow_inf_nan=False,
        description="pull-off force of one face-to-face magnetic connection (16 magnets), N",
    )
    magnet_shear: float = Field(
        default=20.0,
        gt=0,
        allow_inf_nan=False,
        description="sliding force one face connection resists, N",
    )
    friction: float = Field(default=0.5, gt=0, allow_inf_nan=False, description="coefficient")

    @model_validator(mode="after")
    def _check(self) -> ComponentLibrary:
        w, h = self.panel_size
        if not (w > 0 and h > 0) or w != w or h != h:
            raise ValueError("panel_size must be two positive lengths in metres")
        if self.panel_thickness >= min(w, h):
            raise ValueError("panel_thickness must be smaller than the panel's sides")
        return self
