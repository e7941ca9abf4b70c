"""t2a: text to robotic assembly.

A sentence becomes a mesh, the mesh becomes structural cubes with numbered
faces, a vision-language model (or an offline heuristic) picks the faces that
need panels, and the result becomes a pick-and-place plan for a UR20 arm.

Every public name is importable from here, and every subpackage is an
attribute (``t2a.robot.UR20()`` needs no ``import t2a.robot``). Names and
subpackages load on first use, so ``import t2a`` and a backend lookup
(``t2a.get_generator("parametric")``) import no robot solver or simulator.
"""

from __future__ import annotations

from t2a._lazy import lazy_exports
from t2a.errors import (
    AssignmentError,
    BackendClashError,
    BackendError,
    DiscretizationError,
    EditError,
    ExecutionError,
    FeasibilityError,
    GeneratorError,
    MeshError,
    PlanError,
    PluginError,
    PromptError,
    ProviderError,
    RenderError,
    RunFolderError,
    StageError,
    T2AError,
    T2AWarning,
    UnknownBackendError,
)
from t2a.models import (
    AssemblyPlan,
    Assignment,
    Cell,
    Component,
    ComponentLibrary,
    FaceRegion,
    Gripper,
    LabeledFaces,
    Mesh,
    Turntable,
    VoxelGrid,
)
from t2a.plugins import (
    get_assigner,
    get_executor,
    get_generator,
    get_renderer,
    get_vlm,
    hookimpl,
)

__version__ = "0.1.0.dev0"

#: Public names defined in modules that load on first use: name -> module.
_LAZY: dict[str, str] = {
    # "public_name": "t2a.module.path",
    "Design": "t2a.pipeline.design",
    "DesignOptions": "t2a.pipeline.options",
    "assign": "t2a.reason.assign",
    "feedback": "t2a.reason.assign",
    "AssignContext": "t2a.reason.context",
    "History": "t2a.reason.history",
    "generate": "t2a.generators.api",
    "load_mesh": "t2a.generators.files",
    "render_mesh": "t2a.render.api",
    "render_labels": "t2a.render.api",
    "render_boxes": "t2a.render.api",
    "LabelViews": "t2a.render.views",
    "normalize": "t2a.discretize.normalize",
    "voxelize": "t2a.discretize.voxelize",
    "label_faces": "t2a.discretize.faces",
    "plan_assembly": "t2a.assembly.sequence",
    "replan_panels": "t2a.assembly.sequence",
    "verify_sequence": "t2a.assembly.verify",
    "Violation": "t2a.assembly.verify",
    "check_stability": "t2a.assembly.stability",
    "StabilityReport": "t2a.models.stability",
    "Load": "t2a.models.loads",
    "LoadCase": "t2a.models.loads",
    "UseLoads": "t2a.pipeline.use_loads",
    "use_loads": "t2a.pipeline.use_loads",
    "edit_plan": "t2a.assembly.edit",
    "disassembly_plan": "t2a.assembly.edit",
    "EditPlan": "t2a.models.edit",
    "EditStep": "t2a.models.edit",
    "StackFill": "t2a.models.edit",
    "bill_of_materials": "t2a.assembly.bom",
    "BillOfMaterials": "t2a.assembly.bom",
    "render_assembly": "t2a.assembly.export",
    "export_plan": "t2a.assembly.export",
    "load_plan": "t2a.assembly.export",
    "check_plan": "t2a.robot.check",
    "check_edit": "t2a.robot.edit_check",
    "FeasibilityReport": "t2a.models.feasibility",
    "ExecutionReport": "t2a.models.execution",
    "urscript_program": "t2a.executors.urscript",
    "TurntableCalls": "t2a.executors.urscript",
    "validate_urscript": "t2a.executors.validate",
}


#: Subpackages, attributes of `t2a` that import on first use (``t2a.robot.UR20``).
_SUBPACKAGES = (
    "assembly",
    "cli",
    "discretize",
    "evaluation",
    "executors",
    "generators",
    "models",
    "pipeline",
    "plugins",
    "providers",
    "reason",
    "render",
    "robot",
    "serve",
    "view",
)


__getattr__, __dir__ = lazy_exports(__name__, _LAZY, subpackages=_SUBPACKAGES)

__all__ = [
    "AssemblyPlan",
    "Assignment",
    "AssignmentError",
    "BackendClashError",
    "BackendError",
    "Cell",
    "Component",
    "ComponentLibrary",
    "DiscretizationError",
    "EditError",
    "ExecutionError",
    "FaceRegion",
    "FeasibilityError",
    "GeneratorError",
    "Gripper",
    "Turntable",
    "LabeledFaces",
    "Mesh",
    "MeshError",
    "PlanError",
    "PluginError",
    "PromptError",
    "ProviderError",
    "RenderError",
    "RunFolderError",
    "StageError",
    "T2AError",
    "T2AWarning",
    "UnknownBackendError",
    "VoxelGrid",
    "__version__",
    "get_assigner",
    "get_executor",
    "get_generator",
    "get_renderer",
    "get_vlm",
    "hookimpl",
    *_LAZY,
]
