"""Opt-in: the paper's tasks against a real model service.

Runs only when ``T2A_LIVE_VLM`` names a provider (``gemini``, ``openai``,
``anthropic``) whose key is set; ``T2A_LIVE_MODEL`` and ``T2A_LIVE_BASE_URL``
pick a model and an endpoint (for example a local Ollama). Costs money and
needs the network, so CI never sets it.
"""

from __future__ import annotations

import os

import pytest

import t2a
from t2a.providers import read_log

PROVIDER = os.environ.get("T2A_LIVE_VLM", "")

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not PROVIDER, reason="set T2A_LIVE_VLM=gemini|openai|anthropic to run"),
]


def test_a_real_model_assigns_and_revises_a_chair(tmp_path) -> None:
    options = {"provider": PROVIDER, "log": tmp_path / "vlm_log.jsonl"}
    if os.environ.get("T2A_LIVE_MODEL"):
        options["model"] = os.environ["T2A_LIVE_MODEL"]
    if os.environ.get("T2A_LIVE_BASE_URL"):
        options["base_url"] = os.environ["T2A_LIVE_BASE_URL"]
    mesh = t2a.normalize(t2a.generate("make me a chair"))
    grid = t2a.voxelize(mesh, 0.1)
    faces = t2a.label_faces(grid)
    first = t2a.assign("make me a chair", faces, method="vlm", mesh=mesh, grid=grid, **options)
    assert first.parts and first.labels and set(first.labels) <= set(faces.labels)
    second = t2a.feedback(first, "panels only on the seat", faces, mesh=mesh, grid=grid, **options)
    assert set(second.labels) <= set(faces.labels) and second.revision == 1
    assert len(read_log(options["log"])) >= 3
