"""`t2a run --generator-option / --assigner-option`, and the backend lists in its help."""

from __future__ import annotations

import dataclasses
import json
import math
from typing import ClassVar

import pytest

import t2a
import t2a.plugins
from t2a.cli import main
from t2a.cli.design import _key_values
from t2a.plugins import Assigner, Generator


class RecordingGenerator(Generator):
    """The parametric generator, remembering the options it was given."""

    name = "recording"
    description = "parametric, recording its options (test)"
    seen: ClassVar[dict] = {}

    class Options(Generator.Options):
        sections: int = 32
        scale: float = 1.0
        label: str = ""
        flag: bool = False

    def generate(self, prompt, *, seed=0, **options):
        RecordingGenerator.seen = dict(options)
        opts = self.parse_options(options)
        return t2a.get_generator("parametric").generate(prompt, seed=seed, sections=opts.sections)


class RecordingAssigner(Assigner):
    """The rule baseline, remembering the options it was given."""

    name = "recording"
    description = "rule, recording its options (test)"
    seen: ClassVar[dict] = {}

    def assign(self, context):
        RecordingAssigner.seen = dict(context.options)
        result = t2a.get_assigner("rule").assign(dataclasses.replace(context, options={}))
        return result.model_copy(update={"method": self.name})


class _Plugin:
    @t2a.hookimpl
    def register_generators(self, register):
        register(RecordingGenerator())

    @t2a.hookimpl
    def register_assigners(self, register):
        register(RecordingAssigner())


@pytest.fixture
def recording(fresh_plugins):
    plugin = _Plugin()
    t2a.plugins.register_plugin(plugin, name="recording-test")
    yield plugin
    t2a.plugins.unregister_plugin(plugin)


def test_values_are_json_when_they_parse_else_text():
    items = [
        "a=3",
        "b=0.25",
        "c=true",
        "d=false",
        "e=null",
        "f=hello",
        'g="quoted"',
        "h=[1, 2]",
        "i=",
        "j=x=y",
        "k=NaN",
        " l =1e3",
        "a=4",
    ]
    assert _key_values("--generator-option", items) == {
        "a": 4,  # the later one wins
        "b": 0.25,
        "c": True,
        "d": False,
        "e": None,
        "f": "hello",
        "g": "quoted",
        "h": [1, 2],
        "i": "",
        "j": "x=y",
        "k": "NaN",  # not a number: JSON has no NaN
        "l": 1000.0,
    }
    assert not any(isinstance(v, float) and math.isnan(v) for v in _key_values("x", ["k=NaN"]))
    assert _key_values("--generator-option", None) == {}


@pytest.mark.parametrize("flag", ["--generator-option", "--assigner-option"])
@pytest.mark.parametrize("bad", ["sections", "=3", ""])
def test_a_malformed_option_is_one_line_and_exit_2(tmp_path, capsys, flag, bad):
    code = main(["run", "a stool", flag, bad, "--out", str(tmp_path / "run")])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and err.startswith("t2a: error: ")
    assert f"{flag} {bad!r} is not KEY=VALUE" in err
    assert not (tmp_path / "run").exists()


def test_options_reach_the_generator_and_the_assigner(recording, tmp_path, capsys):
    out = tmp_path / "run"
    code = main(
        [
            "run",
            "a stool",
            "--generator",
            "recording",
            "--generator-option",
            "sections=12",
            "--generator-option",
            "scale=0.5",
            "--generator-option",
            "label=oak",
            "--generator-option",
            "flag=true",
            "--assigner",
            "recording",
            "--assigner-option",
            "count=2",
            "--assigner-option",
            "note=top only",
            "--cubes",
            "5",
            "--no-check",
            "--out",
            str(out),
            "--json",
        ]
    )
    assert code == 0, capsys.readouterr().err
    assert RecordingGenerator.seen == {"sections": 12, "scale": 0.5, "label": "oak", "flag": True}
    assert RecordingAssigner.seen == {"count": 2, "note": "top only"}
    saved = json.loads((out / "design.json").read_text())["options"]
    assert saved["generator_options"] == RecordingGenerator.seen
    assert saved["assigner_options"] == RecordingAssigner.seen


def test_an_unknown_option_is_named_by_its_backend(tmp_path, capsys):
    code = main(
        ["run", "a stool", "--generator-option", "sectons=12", "--out", str(tmp_path / "r")]
    )
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1
    assert "sectons" in err and "parametric" in err and "sections" in err


def test_generator_options_with_a_mesh_are_refused(tmp_path, capsys):
    mesh = tmp_path / "box.obj"
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    args = ["run", "a box", "--mesh", str(mesh), "--generator-option", "sections=12"]
    code = main([*args, "--out", str(tmp_path / "r")])
    assert code == 2
    assert "--generator-option has no effect with --mesh" in capsys.readouterr().err


def _run_help(capsys) -> str:
    with pytest.raises(SystemExit) as info:
        main(["run", "--help"])
    assert info.value.code == 0
    return " ".join(capsys.readouterr().out.split())  # unwrap argparse's line breaks


def test_run_help_lists_installed_backends_plugins_included(recording, capsys):
    text = _run_help(capsys)
    assert "--generator-option KEY=VALUE" in text and "--assigner-option KEY=VALUE" in text
    assert "(installed: file, file-parts, http, meshy, parametric, parts, recording, tripo)" in text
    assert "(installed: heuristic, random, recording, rule, vlm)" in text
    assert "(installed: anthropic, gemini, openai, replay)" in text
    assert (
        "--renderer RENDERER renderer of the shaded and labeled views (installed: default)" in text
    )


def test_help_never_crashes_and_top_level_help_does_not_list(monkeypatch, capsys):
    calls = []

    def broken(kind=None):
        calls.append(kind)
        raise t2a.PluginError("the t2a plugin 'bad' failed to load")

    monkeypatch.setattr(t2a.plugins, "list_backends", broken)
    with pytest.raises(SystemExit) as info:
        main(["--help"])
    assert info.value.code == 0 and calls == []  # building the parser lists nothing
    capsys.readouterr()
    text = _run_help(capsys)
    assert calls == ["generator", "renderer", "assigner", "vlm"]
    assert text.count("(`t2a plugins` lists them)") == 4
