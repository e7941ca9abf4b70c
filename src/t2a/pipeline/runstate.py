"""`RunState`: everything a run folder holds, as one value made from a `Design`.

`run_state` computes each artefact once (the bill of materials, the picture of
the assembly, the program); `RunState.files` serializes the state into the
bytes of every file but the report, which `t2a.pipeline.html_report` renders from
the same state. So `save_design` writes the folder from one value, and the
report never reads files back.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from t2a.models import AssemblyPlan, LabeledFaces, Mesh, VoxelGrid
from t2a.models.images import Images
from t2a.pipeline.edits import BuiltFiles
from t2a.pipeline.options import PARTS_FILE, DesignOptions

if TYPE_CHECKING:
    from t2a.pipeline.design import Design

__all__ = ["FORMAT", "FORMAT_VERSION", "RunState", "label_file", "run_state"]

FORMAT = "t2a-run"
FORMAT_VERSION = 1


def label_file(index: int, view: str) -> str:
    """The file name of labeled view ``index`` (from 0), seen from ``view``."""
    safe = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in view)
    return f"labels_{index + 1}_{safe}.png"


@dataclass(frozen=True)
class RunState:
    """A planned design and what its run folder shows, each part a value.

    Attributes:
        prompt: the cleaned prompt.
        options: the run's `DesignOptions`.
        history: the assignment revisions (`t2a.History`).
        mesh, grid, faces, plan: the stage results.
        images: shaded and labeled views, or None when not rendered.
        stability: the `t2a.StabilityReport`, or None.
        feasibility: the `t2a.FeasibilityReport`, or None when the check was skipped.
        bom: the `t2a.BillOfMaterials` of the plan.
        assembly_png: the picture of the assembled plan.
        program: the URScript, or None when it is not written (no check, or a
            failed check without ``force_program``).
        simulation: the last simulation's measurements, or None.
        summary: `Design.summary`.
        timings: seconds per stage.
        vlm_log: the model exchanges (JSON lines), or None when there were none.
        part_program: the part program the mesh was built from (``parts.json``), or
            None when the generator wrote none.
        built: the built object, its edit and disassembly
            (`t2a.pipeline.edits.BuiltFiles`; empty when never marked built).
    """

    prompt: str
    options: DesignOptions
    history: Any
    mesh: Mesh
    grid: VoxelGrid
    faces: LabeledFaces
    plan: AssemblyPlan
    images: Images | None
    stability: Any
    feasibility: Any
    bom: Any
    assembly_png: bytes
    program: str | None
    simulation: dict[str, Any] | None
    summary: dict[str, Any]
    timings: dict[str, float]
    vlm_log: bytes | None
    part_program: bytes | None = None
    built: BuiltFiles = field(default_factory=BuiltFiles)

    @property
    def assignment(self) -> Any:
        """The assignment in force (the last revision of ``history``)."""
        return self.history.current

    @property
    def label_names(self) -> tuple[str, ...]:
        """The view name of each labeled picture."""
        if self.images is None:
            return ()
        if self.images.label_views is not None:
            return tuple(self.images.label_views.views)
        return tuple(str(i) for i in range(len(self.images.labels)))

    def design_json(self, label_files: list[str]) -> dict[str, Any]:
        """The content of ``design.json``: what `load_design` needs besides the other files."""
        import t2a

        views = self.images.label_views if self.images is not None else None
        return {
            "format": FORMAT,
            "format_version": FORMAT_VERSION,
            "t2a_version": t2a.__version__,
            "prompt": self.prompt,
            "options": self.options.model_dump(mode="json"),
            "scale": self.summary.get("scale"),
            "timings": self.timings,
            "history": self.history.to_dict(),
            "grid": self.grid.model_dump(mode="json"),
            "faces": self.faces.model_dump(mode="json"),
            "label_files": label_files,
            "label_views": (
                views.model_dump(mode="json", exclude={"images"}) if views is not None else None
            ),
            "stability": (
                self.stability.model_dump(mode="json") if self.stability is not None else None
            ),
            "feasible": self.summary["feasible"],
            "built": self.built.design_json(),
            "summary": self.summary,
        }

    def simulation_json(self) -> bytes:
        """The content of ``simulation.json`` (``{}`` when there was no simulation)."""
        return json.dumps(self.simulation or {}, indent=2).encode("utf-8")

    def files(self) -> dict[str, bytes]:
        """File name -> bytes of every file of the run folder except ``report.html``."""
        from t2a.assembly.export import assembly_scene, components_csv, plan_json
        from t2a.pipeline.meshfile import mesh_to_glb

        out: dict[str, bytes] = {"mesh.glb": mesh_to_glb(self.mesh)}
        label_files: list[str] = []
        if self.images is not None:
            out["view.png"] = self.images.view
            for i, (png, view) in enumerate(zip(self.images.labels, self.label_names)):
                label_files.append(label_file(i, view))
                out[label_files[-1]] = png
        out["plan.json"] = plan_json(self.plan, indent=1).encode("utf-8")
        out["components.csv"] = components_csv(self.plan).encode("utf-8")
        out["assembly.glb"] = bytes(assembly_scene(self.plan).export(file_type="glb"))
        out["assembly.png"] = self.assembly_png
        out["bom.json"] = self.bom.model_dump_json(indent=1).encode("utf-8")
        if self.feasibility is not None:
            out["feasibility.json"] = self.feasibility.model_dump_json().encode("utf-8")
        if self.program is not None:
            out["program.script"] = self.program.encode("utf-8")
        if self.simulation is not None:
            out["simulation.json"] = self.simulation_json()
        if self.vlm_log is not None:
            out["vlm_log.jsonl"] = self.vlm_log
        if self.part_program is not None:
            out[PARTS_FILE] = self.part_program
        out.update(self.built.files())
        out["design.json"] = json.dumps(self.design_json(label_files), indent=1).encode("utf-8")
        return out


def run_state(design: Design, *, force_program: bool = False) -> RunState:
    """The state of a planned ``design``, ready to be written or reported.

    ``program.script`` is made when the robot check passed, or failed and
    ``force_program`` is True; never for a design that skipped the check.

    Raises:
        RunFolderError: the design has not been planned yet.
    """
    from t2a.assembly.bom import bill_of_materials
    from t2a.assembly.export import render_assembly
    from t2a.errors import RunFolderError
    from t2a.pipeline.edits import built_files
    from t2a.pipeline.program import program_text

    if design.grid is None or design.faces is None or design.plan is None:
        raise RunFolderError("this design has not been planned yet; nothing to save")
    assert design.mesh is not None
    program = None
    if design.feasible or (design.feasible is False and force_program):
        program = program_text(design, force=force_program)
    return RunState(
        prompt=design.prompt,
        options=design.options,
        history=design.history,
        mesh=design.mesh,
        grid=design.grid,
        faces=design.faces,
        plan=design.plan,
        images=design.images,
        stability=design.stability,
        feasibility=design.feasibility,
        bom=bill_of_materials(design.plan),
        assembly_png=render_assembly(design.plan),
        program=program,
        simulation=design.simulation,
        summary=design.summary(),
        timings=dict(design.timings),
        vlm_log=design.vlm_log.read_bytes() if design.vlm_log.exists() else None,
        part_program=(design.part_program.read_bytes() if design.part_program.exists() else None),
        built=built_files(design, force_program=force_program),
    )
