"""`t2a.assign`: one context in, one Assignment out, for any registered assigner."""

from __future__ import annotations

from typing import ClassVar

import pytest

import t2a
import t2a.plugins
from assign_objects import OBJECTS, build
from t2a.reason.context import AssignContext, Images

PAPER_PROMPTS = [
    ("Make me a chair", "chair"),
    ("I want a chair", "chair"),
    ("A wide bowl", "bowl"),
    ("Assemble a lamp", "lamp"),
    ("Build a shelf with two tiers", "shelf"),
    ("I want a round coffee table", "coffee table"),
]


@pytest.mark.parametrize("method", ["heuristic", "rule", "random"])
@pytest.mark.parametrize(("prompt", "name"), PAPER_PROMPTS)
def test_every_offline_method_on_every_paper_prompt(method, prompt, name):
    grid, faces = build(OBJECTS[name]())
    a = t2a.assign(prompt, faces, method=method, grid=grid)
    assert isinstance(a, t2a.Assignment)
    assert a.method == method and a.prompt == prompt and a.revision == 0
    assert a.labels and set(a.labels) <= set(faces.labels)
    assert a.provider is None and a.model is None and a.exchanges == ()
    assert a.notes


def test_builtins_are_listed():
    names = {b.name for b in t2a.plugins.list_backends("assigner")}
    assert {"heuristic", "rule", "random"} <= names
    assert t2a.get_assigner("heuristic").description


class _Recorder(t2a.plugins.Assigner):
    name = "recorder"
    description = "test assigner that records its context"
    seen: ClassVar[list[AssignContext]] = []

    class Options(t2a.plugins.Assigner.Options):
        pick: int = 1

    def assign(self, context):
        opts = self.parse_options(context.options)
        self.seen.append(context)
        return t2a.Assignment(prompt=context.prompt, labels=(opts.pick,), method=self.name)


class _Plugin:
    @t2a.hookimpl
    def register_assigners(self, register):
        register(_Recorder())


@pytest.fixture
def recorder(fresh_plugins):
    plugin = _Plugin()
    t2a.plugins.register_plugin(plugin, name="recorder-test")
    _Recorder.seen.clear()
    yield _Recorder
    t2a.plugins.unregister_plugin(plugin)


def test_a_plugin_assigner_receives_one_context(recorder):
    grid, faces = build(OBJECTS["table"]())
    pictures = Images(view=b"png", labels=(b"a", b"b"))
    a = t2a.assign("a table", faces, method="recorder", grid=grid, images=pictures, pick=2)
    assert a.labels == (2,)
    (ctx,) = recorder.seen
    assert ctx.prompt == "a table" and ctx.faces is faces and ctx.grid is grid
    assert ctx.component == "panel" and ctx.options == {"pick": 2}
    assert not ctx.is_feedback and ctx.images is pictures


def test_labels_a_plugin_invents_are_refused(recorder):
    _grid, faces = build(OBJECTS["table"]())
    with pytest.raises(t2a.AssignmentError, match="do not have"):
        t2a.assign("a table", faces, method="recorder", pick=999)


def test_bad_input():
    _grid, faces = build(OBJECTS["table"]())
    with pytest.raises(t2a.PromptError, match="empty"):
        t2a.assign("  ", faces)
    with pytest.raises(t2a.UnknownBackendError, match="heuristic"):
        t2a.assign("a table", faces, method="oracle")


def test_feedback_checks_what_it_revises():
    grid, faces = build(OBJECTS["table"]())
    _, other = build(OBJECTS["stool"]())
    a = t2a.assign("a table", faces, grid=grid)
    with pytest.raises(t2a.AssignmentError, match="do not have"):
        t2a.feedback(a, "remove all panels", other)
    with pytest.raises(t2a.AssignmentError, match="got dict"):
        t2a.feedback({"labels": [1]}, "remove all panels", faces)
    with pytest.raises(t2a.AssignmentError, match="LabeledFaces"):
        t2a.assign("a table", grid)
