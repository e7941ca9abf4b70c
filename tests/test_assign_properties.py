"""Property tests: on any voxel model, assigners return valid labels or a T2AError."""

from __future__ import annotations

import warnings

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import t2a
from assign_objects import label
from t2a.reason.descriptors import describe

grids = arrays(
    bool,
    st.tuples(st.integers(1, 6), st.integers(1, 6), st.integers(1, 6)),
    elements=st.booleans(),
).filter(lambda occ: occ.any())

prompts = st.sampled_from(
    ["a chair", "a table", "a lamp", "a shelf", "a bin", "a bowl", "a stool", "a sofa", "a vase"]
)

requests = st.sampled_from(
    [
        "panels only on the seat",
        "no panels on the backrest",
        "put panels on the lampshade",
        "only the bottom two tiers",
        "remove all panels",
        "also the base",
        "everything but the legs",
        "add label 1",
    ]
)


def _faces(occ):
    grid = t2a.VoxelGrid(occupancy=occ, origin=np.zeros(3), pitch=0.1)
    return grid, label(grid, approach=0.2)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(grids, prompts, st.sampled_from(["heuristic", "rule", "random"]))
def test_assign_gives_valid_labels_or_a_t2a_error(occ, prompt, method):
    grid, faces = _faces(occ)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        a = t2a.assign(prompt, faces, grid=grid, method=method)
    assert set(a.labels) <= set(faces.labels)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(grids, prompts, requests)
def test_feedback_gives_valid_labels_or_an_assignment_error(occ, prompt, text):
    grid, faces = _faces(occ)
    a = t2a.assign(prompt, faces, grid=grid, method="rule")
    try:
        b = t2a.feedback(a, text, faces, grid=grid)
    except t2a.AssignmentError as exc:
        assert str(exc)
        return
    assert set(b.labels) <= set(faces.labels) and b.revision == 1


@settings(max_examples=60, deadline=None)
@given(grids)
def test_descriptors_are_bounded(occ):
    grid, faces = _faces(occ)
    d = describe(faces, grid)
    assert np.all(d.z_min >= -1e-9) and np.all(d.z_max <= d.height + 1e-9)
    assert np.all((d.enclosed >= 0) & (d.enclosed <= 1))
    assert np.all((d.exposed >= 0) & (d.exposed <= 1))
    assert np.all(np.abs(d.outward) <= 1 + 1e-9)
    assert np.all(d.width >= 1)
    assert np.all((d.fill > 0) & (d.fill <= 1))
    sizes = np.array([len(r.faces) for r in faces.regions])
    assert np.all(d.width**2 <= sizes)
    for j in d.mirror_x:
        if j >= 0:
            assert d.mirror_x[j] >= 0
