"""One way through the pipeline: the renderer the options name draws the pictures,
`Design.execute` runs any executor under one rule for a missing robot check, and
the run folder and its report come from one state."""

from __future__ import annotations

import json

import pytest

import t2a
import t2a.plugins
from t2a.cli import main
from t2a.pipeline.program import write_program
from t2a.pipeline.report import render_report
from t2a.pipeline.runstate import run_state
from t2a.plugins import Renderer

MARK = b"\x89PNG marked"


class MarkedRenderer(Renderer):
    """The default renderer's label views; a fixed 'picture' of the mesh."""

    name = "marked"
    description = "test renderer"

    def render_mesh(self, mesh, **options):
        return MARK

    def render_labels(self, faces, **options):
        return t2a.get_renderer("default").render_labels(faces, **options)


class ListRenderer(MarkedRenderer):
    """Returns the label pictures as a list, not a LabelViews."""

    name = "list"

    def render_labels(self, faces, **options):
        return [MARK]


class MarkedPlugin:
    @t2a.hookimpl
    def register_renderers(self, register):
        register(MarkedRenderer())
        register(ListRenderer())


@pytest.fixture
def marked(fresh_plugins):
    plugin = MarkedPlugin()
    t2a.plugins.register_plugin(plugin, name="marked-plugin")
    yield plugin
    t2a.plugins.unregister_plugin(plugin)


@pytest.fixture(scope="module")
def unchecked():
    """A stool planned without the robot check."""
    return t2a.Design.from_prompt("a stool", cubes=6, check_robot=False, image_size=128)


def test_the_renderer_named_in_the_options_draws_the_pictures(marked):
    design = t2a.Design.from_prompt(
        "a stool", cubes=6, renderer="marked", check_robot=False, image_size=128
    )
    assert design.images.view == MARK
    assert design.images.label_views.images == design.images.labels
    with pytest.raises(t2a.UnknownBackendError, match="unknown renderer 'nonesuch'"):
        t2a.Design.from_prompt("a stool", renderer="nonesuch")
    with pytest.raises(t2a.StageError, match="returned list from render_labels") as info:
        t2a.Design.from_prompt("a stool", cubes=6, renderer="list", check_robot=False)
    assert info.value.stage == "render"


def test_t2a_run_takes_the_renderer(marked, tmp_path, capsys):
    out = tmp_path / "stool"
    args = ["run", "a stool", "--cubes", "6", "--no-check", "--out", str(out)]
    assert main([*args, "--renderer", "marked", "--json"]) == 0
    assert (out / "view.png").read_bytes() == MARK
    assert json.loads((out / "design.json").read_text())["options"]["renderer"] == "marked"
    capsys.readouterr()
    assert main([*args, "--renderer", "nonesuch"]) == 2
    assert "unknown renderer 'nonesuch'" in capsys.readouterr().err


def test_a_missing_check_is_refused_by_every_executor_and_the_program(unchecked, tmp_path):
    for name in ("urscript", "pybullet"):
        with pytest.raises(t2a.FeasibilityError, match="run the check first"):
            unchecked.execute(name)
    with pytest.raises(t2a.FeasibilityError, match="run the check first"):
        write_program(unchecked, tmp_path / "program.script")
    assert not (tmp_path / "program.script").exists() and unchecked.feasibility is None
    with pytest.raises(t2a.UnknownBackendError, match="unknown executor"):
        unchecked.execute("nonesuch")


def test_execute_runs_the_check_when_asked_and_returns_the_report(tmp_path):
    design = t2a.Design.from_prompt("a stool", cubes=6, check_robot=False, image_size=128)
    report = design.execute("urscript", check=True, path=str(tmp_path / "a.script"))
    assert isinstance(report, t2a.ExecutionReport) and report.executor == "urscript"
    assert design.feasible is True and "check" in design.timings
    assert (tmp_path / "a.script").read_text() == report.program
    again = design.execute("urscript")  # checked now: no check=True needed
    assert again.program == report.program
    path = write_program(design, tmp_path / "b.script")
    assert "movej" in path.read_text()
    with pytest.raises(t2a.T2AError, match="bad option"):
        design.execute("urscript", colour="red")


def test_the_report_is_rendered_from_the_state_alone(unchecked):
    state = run_state(unchecked)
    page = render_report(state)  # no folder: nothing is read back
    pictured = sum(1 for case in state.stability.load_cases if case.utilization)
    assert page.count("data:image/png;base64,") == 2 + len(state.images.labels) + pictured
    assert "Bill of materials" in page and str(state.bom.cubes) in page
    assert "The robot check was not run" in page and "Simulation" not in page
    assert "program.script" not in state.files()


def test_a_simulation_is_part_of_the_state_until_the_plan_changes(tmp_path):
    design = t2a.Design.from_prompt("a stool", cubes=6, check_robot=False, image_size=128)
    design.simulation = {"ok": True, "message": "built", "placement_error": 0.001}
    folder = design.save(tmp_path / "run")
    assert json.loads((folder / "simulation.json").read_text()) == design.simulation
    assert "<h2>Simulation</h2>" in (folder / "report.html").read_text()
    loaded = t2a.Design.load(folder)
    assert loaded.simulation == design.simulation
    loaded.feedback("no panels at all")  # another plan: the measurements are of the old one
    assert loaded.simulation is None
    loaded.save(folder)
    assert not (folder / "simulation.json").exists()
    (folder / "simulation.json").write_text("[1, 2]")
    with pytest.raises(t2a.RunFolderError, match=r"simulation\.json is damaged"):
        t2a.Design.load(folder)
