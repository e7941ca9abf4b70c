"""Shared fixtures."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import settings

import t2a.plugins

REPO = Path(__file__).resolve().parents[1]

# CI draws the same examples every run, so that a landing never depends on luck; a
# developer's run explores new ones (and keeps failures in .hypothesis/). Neither has a
# deadline: these machines are shared, and a first example that pays for imports or a
# cache is no failure (speed lives in benchmarks/, not in tests).
settings.register_profile("ci", derandomize=True, print_blob=True, deadline=None)
settings.register_profile("dev", deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else "dev")
SHARED_MESHES = REPO.parent / "shared" / "meshes"


@pytest.fixture
def fresh_plugins(monkeypatch):
    """A plugin registry loaded afresh for this test and reset afterwards."""
    t2a.plugins.reset()
    yield
    t2a.plugins.reset()


@pytest.fixture
def shared_meshes() -> Path:
    """The folder of real meshes shared with the project (skip when absent)."""
    if not SHARED_MESHES.is_dir():
        pytest.skip("../shared/meshes is not beside this checkout")
    return SHARED_MESHES
