"""Discretize: a mesh into structural cubes and labeled coplanar faces.

- `normalize`: any mesh into the build frame (z up, on z = 0, centred, metres).
- `voxelize`: the mesh into a `t2a.VoxelGrid`, one occupied cell per cube.
- `label_faces`: the grid's exterior faces into `t2a.LabeledFaces` regions,
  labeled where a panel can reach them.

The rules (occupancy, grid placement, islands, reachability, label order) are
in ``docs/discretize.md`` and in the docstrings of the modules here.

These names are imported at once, not on first use: two of them share their
module's name (`t2a.discretize.normalize`, `voxelize`), and a lazy function would
turn into the module as soon as that module is imported. The modules need only
numpy and scipy.
"""

from t2a.discretize.convert import as_mesh
from t2a.discretize.faces import label_faces
from t2a.discretize.normalize import normalize
from t2a.discretize.voxelize import voxelize

__all__ = ["as_mesh", "label_faces", "normalize", "voxelize"]
