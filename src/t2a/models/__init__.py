"""The typed core: pure-value pydantic models passed between the stages."""

from t2a.models.assignment import Assignment, Exchange
from t2a.models.cell import Cell, Gripper, Turntable
from t2a.models.directions import DIRECTIONS, NORMALS, Direction
from t2a.models.faces import FaceRegion, LabeledFaces
from t2a.models.library import ComponentLibrary
from t2a.models.mesh import Mesh
from t2a.models.plan import AssemblyPlan, Component
from t2a.models.voxels import VoxelGrid

__all__ = [
    "DIRECTIONS",
    "NORMALS",
    "AssemblyPlan",
    "Assignment",
    "Cell",
    "Component",
    "ComponentLibrary",
    "Direction",
    "Exchange",
    "FaceRegion",
    "Gripper",
    "LabeledFaces",
    "Mesh",
    "Turntable",
    "VoxelGrid",
]
