"""`DesignOptions`: every choice a `Design` run depends on, saved with the run."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal

from pydantic import ConfigDict, Field, ValidationError, field_validator, model_validator
from pydantic_core import InitErrorDetails, PydanticCustomError

from t2a._text import label_text
from t2a.errors import T2AError
from t2a.models import Cell, ComponentLibrary
from t2a.models.base import T2AModel
from t2a.models.loads import LoadCase
from t2a.pipeline.use_loads import UseLoads

__all__ = ["DEFAULT_CUBES", "PARTS_FILE", "DesignOptions", "assigner_call", "generator_call"]

#: Cubes across the largest extent that a run aims at when no scale is asked for.
DEFAULT_CUBES = 10
#: File name of a run's part program (generators ``parts`` and ``file-parts``).
PARTS_FILE = "parts.json"
#: Generators that talk to a `vlm` provider: they get the run's provider, model and log.
_MODEL_GENERATORS = ("parts",)
#: Generators that record the part program they built.
_PROGRAM_GENERATORS = ("parts", "file-parts")


class DesignOptions(T2AModel):
    """Options of a run; the defaults run offline (parametric generator, heuristic assigner).

    Scale: the cube edge is ``pitch`` when given, else ``library.cube_edge``
    (0.10 m). The object is scaled so that its largest extent spans ``cubes``
    cubes, or so that it is ``height`` metres tall. With neither (``cubes`` None,
    the default) t2a chooses the size that fits the cell: the largest whole
    number of cubes across, at most `DEFAULT_CUBES`, at which the cubes fit the
    plate and the arm's reach (`t2a.pipeline.scale.fit_cell`; ``pitch`` alone
    still lets the count be chosen). An asked size that cannot fit is refused
    when ``check_robot`` is on.

    Numbers must be finite. The pitch must be larger than the panel thickness
    (panels cover the cube faces), and ``cubes`` at most ``max_cubes`` (an
    object that many cubes across has at least that many); whether the
    object fits the budget is estimated from its mesh when it is voxelized.
    """

    model_config = ConfigDict(allow_inf_nan=False)

    generator: str = "parametric"
    seed: int = 0
    generator_options: dict[str, Any] = Field(default_factory=dict)
    mesh_file: str | None = Field(default=None, description="name of the imported mesh file")
    up: str | None = Field(default=None, description="up axis of the input mesh, if not its own")
    units: str | None = Field(default=None, description="units of the input mesh, if not its own")
    pitch: float | None = Field(default=None, gt=0, description="cube edge override, metres")
    cubes: int | None = Field(
        default=None,
        ge=1,
        description="cubes across the largest extent; None: as many as fit the cell (at most 10)",
    )
    height: float | None = Field(default=None, gt=0, description="real height, metres")
    max_cubes: int | None = Field(default=20000, ge=1)
    islands: Literal["drop", "join", "keep"] = "drop"
    renderer: str = "default"
    image_size: int = Field(default=1024, ge=64, le=4096)
    assigner: str = "heuristic"
    vlm: str | None = Field(
        default=None, description="VLM provider for the vlm assigner and the parts generator"
    )
    model: str | None = Field(default=None, description="model name for the provider")
    assigner_options: dict[str, Any] = Field(default_factory=dict)
    component: str = "panel"
    library: ComponentLibrary = Field(default_factory=ComponentLibrary)
    cell: Cell = Field(default_factory=Cell)
    check_robot: bool = Field(default=True, description="run the robot feasibility check")
    loads: Literal["use", "none"] | tuple[LoadCase, ...] = Field(
        default="use",
        description="loads the finished structure must hold besides its weight: 'use' (by "
        "the function of its parts, `use_loads`), 'none' (gravity only), the load cases "
        "(t2a.Load and t2a.LoadCase values, N and m in the build frame) or a JSON file of them",
    )
    use_loads: UseLoads = Field(
        default_factory=UseLoads, description="the forces and density of loads='use'"
    )

    @field_validator("loads", mode="before")
    @classmethod
    def _load_cases(cls, value: Any) -> Any:
        """A file name or a list of loads and cases, as the load cases (`read_loads`)."""
        from t2a.pipeline.use_loads import as_load_cases, read_loads

        if isinstance(value, Path) or (isinstance(value, str) and value not in ("use", "none")):
            try:
                return read_loads(value)
            except T2AError as exc:
                raise ValueError(str(exc)) from None
        if isinstance(value, (list, tuple)):
            return as_load_cases(value)
        return value

    @field_validator("mesh_file")
    @classmethod
    def _saveable_name(cls, name: str | None) -> str | None:
        """A file name that was not UTF-8 is kept as a label that can be saved."""
        return None if name is None else label_text(name)

    @model_validator(mode="after")
    def _library_matches_pitch(self) -> DesignOptions:
        thickness = self.library.panel_thickness
        if self.pitch is not None and self.pitch <= thickness:
            _refuse(
                "pitch",
                self.pitch,
                f"the pitch (cube edge) of {self.pitch:g} m is too small: the panels on the "
                f"cube faces are {thickness:g} m thick, so give a pitch larger than "
                f"{thickness:g} m (the default cube is {ComponentLibrary().cube_edge:g} m)",
            )
        cubes = self.cubes
        if (
            self.height is None
            and self.max_cubes is not None
            and cubes is not None
            and cubes > self.max_cubes
        ):
            solid = math.floor(self.max_cubes ** (1 / 3) + 1e-9)  # a solid block that wide fits
            _refuse(
                "cubes",
                cubes,
                f"an object {cubes} cubes across has at least {cubes} cubes, over "
                f"the budget of {self.max_cubes}; ask for fewer: any shape fits at {solid} "
                f"cubes across, most shapes at two to three times that (the default is at most "
                f"{DEFAULT_CUBES}, as many as fit the cell)",
            )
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


def generator_call(options: DesignOptions, log_dir: Path) -> dict[str, Any]:
    """The generator's options for one run: the given ones, plus where a model-writing
    generator logs its exchanges (``log_dir``'s ``vlm_log.jsonl``) and records its
    program (``parts.json``), and the run's ``vlm`` and ``model`` as its provider and
    model unless the generator options name them."""
    call = dict(options.generator_options)
    if options.generator in _PROGRAM_GENERATORS:
        call.setdefault("record", log_dir / PARTS_FILE)
    if options.generator in _MODEL_GENERATORS:
        _model_defaults(options, call, log_dir)
    return call


def assigner_call(options: DesignOptions, method: str, log_dir: Path) -> dict[str, Any]:
    """The assigner's options for one run: the given ones and, for ``vlm``, the run's
    provider, model and log as defaults."""
    call = dict(options.assigner_options)
    if method == "vlm":
        _model_defaults(options, call, log_dir)
    return call


def _model_defaults(options: DesignOptions, call: dict[str, Any], log_dir: Path) -> None:
    from t2a.providers.log import LOG_NAME

    if options.vlm:
        call.setdefault("provider", options.vlm)
    if options.model:
        call.setdefault("model", options.model)
    call.setdefault("log", log_dir / LOG_NAME)


def _refuse(field: str, value: Any, message: str) -> None:
    """Raise the `ValidationError` of one field, found by a check across fields."""
    error = PydanticCustomError(f"{field}_out_of_range", message)  # no context: as is
    detail = InitErrorDetails(type=error, loc=(field,), input=value)
    raise ValidationError.from_exception_data("DesignOptions", [detail])
