"""Part programs: an object written as named primitives, checked, then built.

A part program is a JSON document (`PartProgram`): what the object is and a
list of named parts, each one primitive (`Box`, `Cylinder`, `Frustum`,
`Sphere`, `Torus` segment, `Prism` for a gable roof) with its size in
metres, where its centre goes and how it is turned, and optionally repeated
(`Grid`: n x m copies, such as four legs at the corners; `Row`: k copies a
step apart, such as evenly spaced shelves).

Frame: metres, z up, x across the object's width, y along its depth (the
front faces -y); the object stands on z = 0. People write programs by hand
(the ``file-parts`` generator reads one from a file) and language models
write them (the schema, `part_program_schema`, goes in their prompt).

`check_program` says, in one sentence each, what keeps a program from being
built (a floating part, parts that are not one body, an object off the
ground, a size out of limits); `build_program` makes the `t2a.Mesh`, with
the part names per face.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from t2a.errors import GeneratorError, validation_summary
from t2a.models import Mesh
from t2a.plugins.backends import Generator

if TYPE_CHECKING:
    from t2a.models import Cell

__all__ = [
    "Box",
    "Cylinder",
    "Frustum",
    "Grid",
    "Part",
    "PartProgram",
    "PartsFileGenerator",
    "Prism",
    "Row",
    "Sphere",
    "Torus",
    "build_program",
    "check_program",
    "load_program",
    "part_program_schema",
    "plausible_size",
    "save_program",
]

#: Thinnest part dimension accepted, metres (a panel is 5 mm).
MIN_THICKNESS = 0.005
#: How far the lowest point may be from z = 0, metres.
GROUND_TOLERANCE = 0.01
#: Gap up to which two parts count as touching, metres.
CONTACT_TOLERANCE = 0.005
#: Most solids (parts times their copies) a program may make.
MAX_SOLIDS = 500
#: Largest and smallest extent of an object whose kind the size table does not know, metres.
MAX_SIZE, MIN_SIZE = 10.0, 0.05
#: How far past its kind's size range (`t2a.generators.parametric.sizing.LIMITS`) an
#: object may go: its largest extent may be this many times the range's largest
#: upper bound, and 1 / this times the largest lower bound.
SIZE_SLACK = 1.25

Length = Annotated[float, Field(gt=0, allow_inf_nan=False)]
Vec3 = tuple[
    Annotated[float, Field(allow_inf_nan=False)],
    Annotated[float, Field(allow_inf_nan=False)],
    Annotated[float, Field(allow_inf_nan=False)],
]


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Box(_Model):
    """An axis-aligned box centred on its part's ``at``."""

    kind: Literal["box"] = "box"
    size: tuple[Length, Length, Length] = Field(description="x, y, z extents, metres")

    def extents(self) -> tuple[float, ...]:
        """The dimensions checked against the size limits, metres."""
        return self.size


class Prism(_Model):
    """A triangular prism (a gable roof): the triangle stands in the x-z plane with its
    base on the bottom of the bounding box and its apex at the top centre, extruded along y."""

    kind: Literal["prism"] = "prism"
    size: tuple[Length, Length, Length] = Field(
        description="base width (x), length (y), apex height (z), metres"
    )

    def extents(self) -> tuple[float, ...]:
        """The dimensions checked against the size limits, metres."""
        return self.size


class Cylinder(_Model):
    """An upright cylinder about z, centred at mid-height; a tube when ``inner_radius`` > 0."""

    kind: Literal["cylinder"] = "cylinder"
    radius: Length = Field(description="outer radius, metres")
    height: Length = Field(description="along z, metres")
    inner_radius: float = Field(0.0, ge=0, description="radius of the hole, metres; 0: solid")

    @model_validator(mode="after")
    def _hole_fits(self) -> Cylinder:
        if self.inner_radius >= self.radius:
            raise ValueError(
                f"inner_radius {self.inner_radius} m must be smaller than radius {self.radius} m"
            )
        return self

    def extents(self) -> tuple[float, ...]:
        """The dimensions checked against the size limits, metres."""
        wall = self.radius - self.inner_radius
        return (2 * self.radius, self.height, wall)


class Frustum(_Model):
    """An upright cone or frustum about z, centred at mid-height (``top_radius`` 0: a cone)."""

    kind: Literal["frustum", "cone"] = "frustum"
    bottom_radius: float = Field(ge=0, description="radius at the bottom, metres")
    top_radius: float = Field(ge=0, description="radius at the top, metres")
    height: Length = Field(description="along z, metres")
    inner_radius: float = Field(0.0, ge=0, description="radius of the hole, metres; 0: solid")

    @model_validator(mode="after")
    def _radii(self) -> Frustum:
        if max(self.bottom_radius, self.top_radius) <= 0:
            raise ValueError("bottom_radius or top_radius must be more than 0")
        if self.inner_radius and self.inner_radius >= min(self.bottom_radius, self.top_radius):
            raise ValueError("inner_radius must be smaller than both bottom_radius and top_radius")
        return self

    def extents(self) -> tuple[float, ...]:
        """The dimensions checked against the size limits, metres."""
        return (2 * max(self.bottom_radius, self.top_radius), self.height)


class Sphere(_Model):
    """A sphere centred on its part's ``at``."""

    kind: Literal["sphere"] = "sphere"
    radius: Length = Field(description="metres")

    def extents(self) -> tuple[float, ...]:
        """The dimensions checked against the size limits, metres."""
        return (2 * self.radius,)


class Torus(_Model):
    """A torus or torus segment lying in the x-y plane about its centre (a mug's handle:
    ``start`` -90, ``angle`` 180, turned ``rotate`` [90, 0, 0] into the x-z plane)."""

    kind: Literal["torus"] = "torus"
    radius: Length = Field(description="from the centre to the middle of the tube, metres")
    tube_radius: Length = Field(description="radius of the tube, metres")
    start: float = Field(0.0, description="where the segment starts, degrees from +x")
    angle: float = Field(360.0, gt=0, le=360, description="how far it goes, degrees")

    @model_validator(mode="after")
    def _tube_fits(self) -> Torus:
        if self.tube_radius >= self.radius:
            raise ValueError("tube_radius must be smaller than radius (the ring would close)")
        return self

    def extents(self) -> tuple[float, ...]:
        """The dimensions checked against the size limits, metres."""
        return (2 * (self.radius + self.tube_radius), 2 * self.tube_radius)


Shape = Annotated[Box | Prism | Cylinder | Frustum | Sphere | Torus, Field(discriminator="kind")]


class Grid(_Model):
    """``nx`` x ``ny`` copies in the x-y plane, centred on the part's ``at``."""

    grid: tuple[Annotated[int, Field(ge=1, le=50)], Annotated[int, Field(ge=1, le=50)]]
    spacing: tuple[float, float] = Field(description="x, y distance between copies, metres")


class Row(_Model):
    """``count`` copies, the first at the part's ``at``, each ``step`` from the last."""

    count: int = Field(ge=1, le=100)
    step: Vec3 = Field(description="x, y, z offset from one copy to the next, metres")


class Part(_Model):
    """One named primitive, placed in the object frame, optionally repeated."""

    name: str = Field(min_length=1, max_length=60, description="part name, e.g. 'leg'")
    shape: Shape
    at: Vec3 = Field(
        (0.0, 0.0, 0.0),
        description="where the shape's centre goes, metres (the centre of a box, prism, "
        "sphere or torus; the mid-height point of a cylinder's or frustum's axis)",
    )
    rotate: Vec3 = Field(
        (0.0, 0.0, 0.0), description="turns about x, then y, then z, degrees, about the centre"
    )
    repeat: Grid | Row | None = None

    def offsets(self) -> list[tuple[float, float, float]]:
        """Where each copy's centre goes, metres."""
        x, y, z = self.at
        r = self.repeat
        if isinstance(r, Grid):
            (nx, ny), (dx, dy) = r.grid, r.spacing
            return [
                (x + (i - (nx - 1) / 2) * dx, y + (j - (ny - 1) / 2) * dy, z)
                for i in range(nx)
                for j in range(ny)
            ]
        if isinstance(r, Row):
            return [
                (x + i * r.step[0], y + i * r.step[1], z + i * r.step[2]) for i in range(r.count)
            ]
        return [self.at]


class PartProgram(_Model):
    """An object as named parts; metres, z up, standing on z = 0."""

    object: str = Field("", max_length=200, description="what the object is, e.g. 'dog house'")
    parts: list[Part] = Field(min_length=1, max_length=200)

    @model_validator(mode="after")
    def _few_enough_solids(self) -> PartProgram:
        count = sum(len(part.offsets()) for part in self.parts)
        if count > MAX_SOLIDS:
            raise ValueError(
                f"the parts and their copies make {count} solids, more than {MAX_SOLIDS}; "
                f"use fewer copies or larger parts"
            )
        return self


def part_program_schema() -> dict[str, Any]:
    """The JSON schema of `PartProgram`, for the docs and for a model's prompt."""
    return PartProgram.model_json_schema()


def load_program(path: str | Path) -> PartProgram:
    """Read and validate a part program JSON file.

    Raises:
        GeneratorError: the file is missing or unreadable, is not JSON, or does not
            follow the schema (the message names the field and the problem).
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise GeneratorError(f"no part program at {str(p)!r}; check the path") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise GeneratorError(f"cannot read the part program {p.name!r}: {exc}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise GeneratorError(
            f"the part program {p.name!r} is not JSON: {exc.msg} at line {exc.lineno}, "
            f"column {exc.colno}; fix it there"
        ) from None
    return _validated(data, p.name)


def save_program(program: PartProgram, path: str | Path) -> Path:
    """Write ``program`` as indented JSON that `load_program` reads back, atomically
    (a failed write leaves no half-written file). Returns the path."""
    from t2a._files import write_atomic

    return write_atomic(path, program.model_dump_json(indent=2) + "\n")


def _validated(data: Any, source: str) -> PartProgram:
    try:
        return PartProgram.model_validate(data)
    except ValidationError as exc:
        raise GeneratorError(
            f"{validation_summary(exc, what=f'part program {source!r}')}; "
            f"see 'The schema' under `file-parts` in docs/generators.md"
        ) from None


def check_program(
    program: PartProgram | Mapping[str, Any],
    *,
    cell: Cell | None = None,
    max_size: float | None = None,
    min_size: float | None = None,
    sections: int = 32,
) -> list[str]:
    """What keeps ``program`` from being built, one sentence each; empty if nothing.

    Args:
        program: a `PartProgram`, or its JSON data (if that breaks the schema, the
            schema problems are the only ones returned).
        cell: an optional `t2a.Cell`: the object at its real size must fit its plate.
        max_size: the object's largest extent must be at most this, metres; None:
            what is plausible for the kind of object it names (`plausible_size`).
        min_size: the object's largest extent must be at least this, metres; None:
            as for ``max_size``.
        sections: segments around round parts, as `build_program` will build them.
    """
    if not isinstance(program, PartProgram):
        try:
            program = PartProgram.model_validate(program)
        except ValidationError as exc:
            return [validation_summary(exc, what="part program") + "."]
    from t2a.generators.part_geometry import body_problems, ground_problems, part_solids

    problems: list[str] = []
    for part in program.parts:
        thin = min(part.shape.extents())
        if thin < MIN_THICKNESS:
            problems.append(
                f"Part {part.name!r} is {thin * 1000:.1f} mm thin; make it at least "
                f"{MIN_THICKNESS * 1000:.0f} mm."
            )
    solids = [(part.name, s) for part in program.parts for s in part_solids(part, sections)]
    points = np.vstack([v for _, (v, _) in solids])
    lo, hi = points.min(axis=0), points.max(axis=0)
    size = float((hi - lo).max())
    plausible_lo, plausible_hi = plausible_size(program.object)
    max_size = plausible_hi if max_size is None else max_size
    min_size = plausible_lo if min_size is None else min_size
    what = program.object or "object"
    if size > max_size:
        problems.append(
            f"The object is {size:.2f} m across, more than the {max_size:g} m a {what} "
            f"can plausibly be; give its parts real sizes in metres."
        )
    elif size < min_size:
        problems.append(
            f"The object is only {size * 100:.1f} cm across, less than the "
            f"{min_size * 100:g} cm a {what} can plausibly be; give its parts real sizes "
            f"in metres."
        )
    if cell is not None:
        px, py = cell.plate_size
        if hi[0] - lo[0] > px or hi[1] - lo[1] > py:
            problems.append(
                f"The object's footprint, {hi[0] - lo[0]:.2f} x {hi[1] - lo[1]:.2f} m, does not "
                f"fit the cell's {px:g} x {py:g} m plate; make it smaller."
            )
    problems += ground_problems(solids, float(lo[2]), GROUND_TOLERANCE)
    problems += body_problems(solids, CONTACT_TOLERANCE, GROUND_TOLERANCE)
    return problems


def plausible_size(what: str) -> tuple[float, float]:
    """The range of largest extents, metres, plausible for an object named ``what``.

    When ``what`` names a kind the parametric generator knows ("a mug", "dog
    house", "bookcase"), its size range (`t2a.generators.parametric.sizing.LIMITS`)
    widened by `SIZE_SLACK`; otherwise `MIN_SIZE` to `MAX_SIZE`.
    """
    import warnings

    from t2a.errors import PromptError
    from t2a.generators.parametric.sizing import LIMITS
    from t2a.generators.prompt import read_request

    if not what.strip():
        return MIN_SIZE, MAX_SIZE
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            category = read_request(what).category
    except PromptError:
        return MIN_SIZE, MAX_SIZE
    ranges = LIMITS.get(category)
    if ranges is None:
        return MIN_SIZE, MAX_SIZE
    return max(r[0] for r in ranges) / SIZE_SLACK, max(r[1] for r in ranges) * SIZE_SLACK


def build_program(
    program: PartProgram | Mapping[str, Any], *, sections: int = 32, source: str = "file-parts"
) -> Mesh:
    """The program's `t2a.Mesh`: metres, z up, on z = 0, ``part_names`` from the parts.

    It builds what it is given; call `check_program` first to know it is one body
    on the ground. ``sections``: segments around round parts; ``source``: recorded
    as the mesh's source (the generator's name).

    Raises:
        GeneratorError: the data does not follow the schema.
    """
    if not isinstance(program, PartProgram):
        program = _validated(program, "data")
    from t2a.generators.part_geometry import build_mesh_from

    return build_mesh_from(program, sections, source)


class PartsFileGenerator(Generator):
    """A part program written by hand (or saved by a run), checked and built."""

    name = "file-parts"
    description = "build a part program JSON file: named boxes, cylinders... (option program=...)"

    class Options(BaseModel):
        """Options of the file-parts generator."""

        model_config = ConfigDict(extra="forbid")

        program: Path = Field(description="the part program JSON file")
        sections: int = Field(32, ge=6, le=256, description="segments around round parts")
        record: Path | None = Field(
            None, description="where to write a copy of the checked program (a run's parts.json)"
        )

    def generate(self, prompt: str, *, seed: int = 0, **options: Any) -> Mesh:
        """Load, check and build the part program given as option ``program``."""
        if "program" not in options:
            raise GeneratorError(
                "the file-parts generator needs a part program: pass program=FILE "
                "(on the command line: --generator-option program=FILE)"
            )
        opts = self.parse_options(options)
        program = load_program(opts.program)
        problems = check_program(program, sections=opts.sections)
        if problems:
            raise GeneratorError(
                f"the part program {opts.program.name!r} cannot be built: " + " ".join(problems)
            )
        if opts.record is not None:
            save_program(program, opts.record)
        return build_program(program, sections=opts.sections)
