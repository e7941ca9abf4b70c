"""The typed core: pure-value pydantic models passed between the stages or saved.

Every model derives from `T2AModel` (`t2a.models.base`): frozen, unknown
fields refused, numpy arrays validated (`Array`). The stage inputs and outputs
(mesh, grid, faces, assignment, plan, library, cell) sit beside the reports
the checks and executors return (`StabilityReport`, `FeasibilityReport`,
`ExecutionReport`) and the pictures a VLM sees (`Images`); those load on first
use, so ``import t2a`` pays only for the stage values.
"""

from typing import TYPE_CHECKING

from t2a._lazy import lazy_exports
from t2a.models.assignment import Assignment, Exchange
from t2a.models.base import Array, T2AModel
from t2a.models.cell import Cell, Gripper, Turntable
from t2a.models.directions import DIRECTIONS, NORMALS, Direction
from t2a.models.faces import FaceRegion, LabeledFaces
from t2a.models.library import ComponentLibrary
from t2a.models.mesh import Mesh
from t2a.models.plan import AssemblyPlan, Component
from t2a.models.voxels import VoxelGrid

if TYPE_CHECKING:
    from t2a.models.edit import EditPlan, EditStep, StackFill
    from t2a.models.execution import ComponentResult, ExecutionReport
    from t2a.models.feasibility import (
        STEPS,
        ComponentCheck,
        FeasibilityReport,
        MotionLimits,
        MotionStepCheck,
        Segment,
        Step,
    )
    from t2a.models.images import Images
    from t2a.models.loads import Load, LoadCase
    from t2a.models.stability import (
        BuildStateCheck,
        ConnectionLoad,
        LoadCaseCheck,
        Overhang,
        StabilityReport,
    )

#: The report models, loaded on first use: name -> module.
_LAZY = {
    "BuildStateCheck": "t2a.models.stability",
    "ConnectionLoad": "t2a.models.stability",
    "Overhang": "t2a.models.stability",
    "StabilityReport": "t2a.models.stability",
    "LoadCaseCheck": "t2a.models.stability",
    "Load": "t2a.models.loads",
    "LoadCase": "t2a.models.loads",
    "STEPS": "t2a.models.feasibility",
    "ComponentCheck": "t2a.models.feasibility",
    "FeasibilityReport": "t2a.models.feasibility",
    "MotionLimits": "t2a.models.feasibility",
    "MotionStepCheck": "t2a.models.feasibility",
    "Segment": "t2a.models.feasibility",
    "Step": "t2a.models.feasibility",
    "ComponentResult": "t2a.models.execution",
    "ExecutionReport": "t2a.models.execution",
    "Images": "t2a.models.images",
    "EditPlan": "t2a.models.edit",
    "EditStep": "t2a.models.edit",
    "StackFill": "t2a.models.edit",
}

__getattr__, __dir__ = lazy_exports(__name__, _LAZY)

__all__ = [
    "DIRECTIONS",
    "NORMALS",
    "STEPS",
    "Array",
    "AssemblyPlan",
    "Assignment",
    "BuildStateCheck",
    "Cell",
    "Component",
    "ComponentCheck",
    "ComponentLibrary",
    "ComponentResult",
    "ConnectionLoad",
    "Direction",
    "EditPlan",
    "EditStep",
    "Exchange",
    "ExecutionReport",
    "FaceRegion",
    "FeasibilityReport",
    "Gripper",
    "Images",
    "LabeledFaces",
    "Load",
    "LoadCase",
    "LoadCaseCheck",
    "Mesh",
    "MotionLimits",
    "MotionStepCheck",
    "Overhang",
    "Segment",
    "StabilityReport",
    "StackFill",
    "Step",
    "T2AModel",
    "Turntable",
    "VoxelGrid",
]
