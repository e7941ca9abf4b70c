"""The error contract at plugin boundaries (issue 13).

What a user sees when a backend misbehaves: a `t2a.StageError` naming the stage
and the backend, one short line on the command line with exit code 2, and a
generator's result checked however it is called. Warnings on the command line
are one line too.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import t2a
import t2a.plugins
from t2a.cli import main
from t2a.plugins import Assigner, Generator, hookimpl

TRIANGLE = np.array([[0, 1, 2]])


def _nan_vertices() -> np.ndarray:
    vertices = np.arange(120, dtype=float).reshape(40, 3)
    vertices[7] = np.nan
    return vertices


class Faulty(Generator):
    """Does what ``prompt`` says: ``raise``, ``nan``, ``long``, ``construct``, ``empty``..."""

    name = "faulty"
    description = "misbehaves on request"

    def generate(self, prompt, *, seed=0, **options):
        if prompt == "raise":
            raise ValueError("the plugin's own bug")
        if prompt == "long":
            raise RuntimeError("x" * 5000)
        if prompt == "nan":  # the Mesh validator refuses: a pydantic ValidationError
            return t2a.Mesh(vertices=_nan_vertices(), faces=TRIANGLE)
        if prompt == "construct":  # skips validation, so only the check after can see it
            return t2a.Mesh.model_construct(vertices=_nan_vertices(), faces=TRIANGLE)
        if prompt == "empty":
            return t2a.Mesh(vertices=np.zeros((0, 3)), faces=np.zeros((0, 3), dtype=int))
        if prompt == "list":
            return [[0.0, 0.0, 0.0]]
        raise t2a.PromptError("say raise, long, nan, construct, empty or list")


class Crashing(Assigner):
    name = "crashing"
    description = "an assigner with a bug"

    def assign(self, context):
        return {}["labels"]


class Plugin:
    @hookimpl
    def register_generators(self, register):
        register(Faulty())

    @hookimpl
    def register_assigners(self, register):
        register(Crashing())


@pytest.fixture
def faulty(fresh_plugins):
    t2a.plugins.register_plugin(Plugin(), name="faulty-plugin")
    return t2a.get_generator("faulty")


def test_a_plugin_exception_becomes_a_stage_error_naming_stage_and_backend(faulty):
    with pytest.raises(t2a.StageError) as info:
        faulty.generate("raise")
    error = info.value
    assert error.stage == "generate"
    assert error.backend == "generator 'faulty' (from plugin faulty-plugin)"
    assert str(error) == (
        "stage 'generate' failed: generator 'faulty' (from plugin faulty-plugin) raised "
        "ValueError: the plugin's own bug"
    )
    assert isinstance(error.__cause__, ValueError)
    assert isinstance(error, t2a.T2AError)


def test_a_mesh_with_nan_vertices_is_one_short_line_not_the_array(faulty):
    with pytest.raises(t2a.StageError) as info:
        t2a.generate("nan", generator="faulty")
    text = str(info.value)
    assert "\n" not in text and len(text) < 400 and "[[" not in text
    assert "raised ValidationError: invalid Mesh: vertices: holds 3 NaN" in text
    assert "(got ndarray of shape (40, 3), float64)" in text


def test_a_long_message_is_cut(faulty):
    with pytest.raises(t2a.StageError) as info:
        faulty.generate("long")
    assert len(str(info.value)) < 400 and str(info.value).endswith("xxx...")


def test_a_t2a_error_from_a_plugin_passes_unchanged(faulty):
    with pytest.raises(t2a.PromptError, match="say raise, long"):
        faulty.generate("make me a chair")


@pytest.mark.parametrize(
    ("prompt", "says"),
    [
        ("list", r"returned list, not a t2a\.Mesh"),
        ("construct", r"returned an unusable mesh: invalid Mesh: vertices: holds 3 NaN"),
        ("empty", r"returned a mesh with no triangles"),
    ],
)
def test_what_a_generator_returns_is_checked_on_every_call(faulty, prompt, says):
    """``get_generator(name).generate`` checks the result as ``t2a.generate`` does."""
    pattern = r"generator 'faulty' \(from plugin faulty-plugin\) " + says
    with pytest.raises(t2a.GeneratorError, match=pattern):
        faulty.generate(prompt)
    with pytest.raises(t2a.GeneratorError, match=pattern):
        t2a.generate(prompt, generator="faulty")


def test_the_cli_prints_one_line_for_a_plugin_failure(faulty, tmp_path, capsys):
    argv = ["run", "nan", "--generator", "faulty", "--out", str(tmp_path / "run")]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith(
        "t2a: error: stage 'generate' failed: generator 'faulty' (from plugin faulty-plugin) "
        "raised ValidationError: invalid Mesh"
    )
    assert err[0].endswith("(`t2a --debug ...` shows the traceback)")
    with pytest.raises(t2a.StageError) as info:
        main(["--debug", *argv])
    assert info.value.__cause__ is not None


@pytest.mark.slow
def test_a_pipeline_stage_names_the_plugin_that_failed(faulty):
    with pytest.raises(t2a.StageError) as info:
        t2a.Design.from_prompt("a stool", assigner="crashing", check_robot=False, image_size=64)
    assert info.value.stage == "assign"
    assert info.value.backend == "assigner 'crashing' (from plugin faulty-plugin)"
    assert "raised KeyError: 'labels'" in str(info.value)


def test_cli_warnings_are_one_line_without_source(fresh_plugins, monkeypatch, capsys):
    monkeypatch.setenv("T2A_PLUGINS", "nothing-by-this-name")
    before = warnings.showwarning
    assert main(["plugins"]) == 0
    err = capsys.readouterr().err
    assert err.startswith("t2a: warning: T2A_PLUGINS names 'nothing-by-this-name'")
    assert err.count("\n") == 1 and ".py:" not in err
    assert warnings.showwarning is before  # embedding main() leaks no global state
