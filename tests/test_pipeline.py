"""The pipeline as people use it: Design in Python, run folders, and the command line."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import t2a
from t2a.cli import main
from t2a.pipeline.design import STAGES, StageError

REPO = Path(__file__).resolve().parents[1]
RUN_FILES = {
    "design.json",
    "mesh.glb",
    "view.png",
    "assembly.glb",
    "plan.json",
    "components.csv",
    "bom.json",
    "report.html",
    "feasibility.json",
    "program.script",
}


@pytest.fixture(scope="module")
def chair():
    """One offline chair design, shared by the read-only tests of this module."""
    return t2a.Design.from_prompt("Make me a chair", image_size=384)


def test_design_runs_every_stage_and_keeps_results(chair):
    assert set(chair.timings) == set(STAGES)
    assert chair.grid.count > 20 and chair.faces.labels
    assert set(chair.assignment.parts) <= {"seat", "backrest"} and "seat" in chair.assignment.parts
    assert t2a.verify_sequence(chair.plan) == []
    n_panels = int((chair.plan.types == 1).sum())
    covered = sum(len(chair.faces.region(label).faces) for label in chair.assignment.labels)
    assert n_panels == covered
    assert chair.images.view.startswith(b"\x89PNG") and len(chair.images.labels) >= 2
    assert chair.stability.stable
    assert chair.feasible is True, chair.feasibility.summary()
    assert "Design(prompt='Make me a chair'" in repr(chair)
    html = chair._repr_html_()
    assert html.count("<img") >= 3 and "seat" in html


def test_scale_follows_cubes_height_and_pitch():
    d = t2a.Design.from_prompt("a stool", cubes=6, check_robot=False, image_size=128)
    assert max(d.grid.shape) == 6
    d = t2a.Design.from_prompt(
        "a stool", height=0.45, pitch=0.05, check_robot=False, image_size=128
    )
    assert d.grid.pitch == pytest.approx(0.05) and d.plan.library.cube_edge == pytest.approx(0.05)
    assert d.grid.shape[2] == 9


def test_too_few_cubes_warns_what_to_change():
    with pytest.warns(t2a.T2AWarning, match="--cubes"):
        t2a.Design.from_prompt("a stool", cubes=3, check_robot=False, image_size=128)


def test_failed_stage_is_named():
    with pytest.raises(StageError) as info:
        t2a.Design.from_prompt("make me a spaceship", check_robot=False)
    assert info.value.stage == "generate"
    assert isinstance(info.value, t2a.T2AError)
    with pytest.raises(t2a.PromptError):
        t2a.Design.from_prompt("   ")


def test_save_load_continue_and_undo(chair, tmp_path):
    folder = chair.save(tmp_path / "chair")
    files = {p.name for p in folder.iterdir()}
    assert files >= RUN_FILES
    assert any(name.startswith("labels_") and name.endswith(".png") for name in files)
    loaded = t2a.Design.load(folder)
    assert loaded.grid == chair.grid and loaded.faces == chair.faces
    assert loaded.assignment == chair.assignment and loaded.plan == chair.plan
    assert loaded.mesh.part_names and np.allclose(loaded.mesh.bounds, chair.mesh.bounds, atol=1e-6)
    cubes_before = [c for c in loaded.plan.components if c.kind == "structural"]
    revised = loaded.feedback("no panels on the backrest")
    assert revised.revision == 1 and "backrest" not in revised.parts
    cubes_after = [c for c in loaded.plan.components if c.kind == "structural"]
    assert cubes_after == cubes_before
    loaded.save(folder)
    again = t2a.Design.load(folder)
    assert [a.revision for a in again.history.revisions] == [0, 1]
    assert again.undo() == chair.assignment


def test_failed_save_leaves_the_earlier_folder_whole(chair, tmp_path, monkeypatch):
    folder = chair.save(tmp_path / "run")
    before = {p.name: p.read_bytes() for p in folder.iterdir()}

    def broken(*args, **kwargs):
        raise t2a.T2AError("disk trouble")

    monkeypatch.setattr("t2a.pipeline.report.render_report", broken)
    with pytest.raises(t2a.T2AError, match="disk trouble"):
        chair.save(folder)
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before
    assert [p.name for p in tmp_path.iterdir()] == ["run"]


def test_load_rejects_what_is_not_a_run(tmp_path):
    with pytest.raises(t2a.RunFolderError, match="not a run folder"):
        t2a.Design.load(tmp_path)
    (tmp_path / "design.json").write_text("{")
    with pytest.raises(t2a.RunFolderError, match="not valid JSON"):
        t2a.Design.load(tmp_path)


def test_report_is_self_contained(chair, tmp_path):
    folder = chair.save(tmp_path / "chair")
    html = (folder / "report.html").read_text()
    # three.js names the XHTML namespace (createElementNS); a name, never fetched
    html_refs = html.replace("http://www.w3.org/1999/xhtml", "")
    assert "http://" not in html_refs and "https://" not in html_refs
    assert html.count("data:image/png;base64,") >= 4
    for words in (
        "Assignment",
        "History",
        "Bill of materials",
        "Stability",
        "Robot",
        "Stage timings",
    ):
        assert words in html
    # the chair is built with a few turns of the table: the operator is told what it needs
    assert any(seg.kind == "turn" for seg in chair.feasibility.segments())
    assert "The program turns the turntable" in html and "output integer register 24" in html
    assert "S1 panel stack runs empty" not in html  # 60 panels: one stack is enough


@pytest.mark.slow
def test_report_renders_in_headless_chromium(chair, tmp_path):
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if browser is None:
        pytest.skip("chromium is not installed")
    folder = chair.save(tmp_path / "chair")
    shot = tmp_path / "shot.png"
    subprocess.run(
        [
            browser,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            f"--user-data-dir={tmp_path / 'profile'}",
            f"--screenshot={shot}",
            "--window-size=1200,2000",
            (folder / "report.html").as_uri(),
        ],
        check=True,
        capture_output=True,
        timeout=120,
    )
    from PIL import Image

    img = np.asarray(Image.open(shot).convert("L"))
    assert img.shape == (2000, 1200)
    assert (img < 200).mean() > 0.02  # text and pictures, not a blank page


def test_cli_run_feedback_undo_export(tmp_path, capsys):
    out = tmp_path / "shelf"
    assert main(["run", "Build a shelf with two tiers", "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["feasible"] is True and summary["parts"] == ["shelf"]
    assert {p.name for p in out.iterdir()} >= RUN_FILES
    assert main(["feedback", str(out), "just the lowest tier please", "--json"]) == 0
    after = json.loads(capsys.readouterr().out)
    assert after["revision"] == 1 and 0 < len(after["panel_labels"]) < len(summary["panel_labels"])
    assert main(["undo", str(out), "--json"]) == 0
    back = json.loads(capsys.readouterr().out)
    assert back["revision"] == 0 and back["panel_labels"] == summary["panel_labels"]
    assert main(["export", str(out), "--format", "csv", "--to", str(tmp_path / "c.csv")]) == 0
    assert (tmp_path / "c.csv").read_text().count("\n") > summary["components"]
    capsys.readouterr()
    assert main(["export", str(out), "--format", "urscript"]) == 0
    assert capsys.readouterr().out.startswith("def ")


def test_cli_errors_are_one_line_and_exit_2(tmp_path, capsys):
    assert main(["run", "make me a spaceship", "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("t2a: error:") and err.count("\n") == 1 and "--mesh" in err
    assert not (tmp_path / "x").exists()
    assert main(["feedback", str(tmp_path), "only the seat"]) == 2
    assert "not a run folder" in capsys.readouterr().err


def test_cli_rejects_bad_options_before_any_stage(tmp_path, capsys):
    out = tmp_path / "x"
    assert main(["run", "a chair", "--pitch", "0", "--out", str(out)]) == 2
    assert "--pitch" in capsys.readouterr().err
    assert main(["run", "a chair", "--assigner", "foo", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "unknown assigner 'foo'" in err and "heuristic" in err
    assert "[1/9]" not in err  # refused before generating anything
    assert not out.exists()


def test_undo_reuses_the_checked_plan(chair):
    import copy

    d = copy.copy(chair)
    d.history = t2a.History.from_dict(chair.history.to_dict())
    d._checked = dict(chair._checked)
    first = d.plan
    d.feedback("no panels on the backrest")
    d.undo()
    assert d.plan is first


def test_cli_infeasible_plan_gets_folder_and_report_but_no_program(tmp_path, capsys):
    cell = t2a.Cell(base_pose=[0.0, -3.5, 0.0, 0.0, 0.0, 1.5708])
    cell_file = tmp_path / "far.json"
    cell_file.write_text(cell.model_dump_json())
    out = tmp_path / "far"
    code = main(["run", "a stool", "--cell", str(cell_file), "--out", str(out)])
    assert code == 3
    assert "cannot build" in capsys.readouterr().err
    files = {p.name for p in out.iterdir()}
    assert "report.html" in files and "plan.json" in files and "program.script" not in files
    assert main(["export", str(out), "--format", "urscript"]) == 2


def test_cli_run_on_a_mesh_file(shared_meshes, tmp_path, capsys):
    out = tmp_path / "table"
    code = main(
        [
            "run",
            "a coffee table",
            "--mesh",
            str(shared_meshes / "oval_coffee_table.obj"),
            "--out",
            str(out),
            "--no-check",
            "--json",
        ]
    )
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["panels"] > 0 and summary["feasible"] is None


@pytest.mark.slow
def test_examples_run(tmp_path):
    """The embedding script and the quickstart notebook run as a new user would run them."""
    env = {**os.environ, "PYTHONPATH": str(REPO / "src")}
    subprocess.run(
        [sys.executable, str(REPO / "examples" / "embed.py"), "a stool", str(tmp_path / "stool")],
        check=True,
        env=env,
        timeout=600,
        capture_output=True,
    )
    assert (tmp_path / "stool" / "report.html").exists()
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(REPO / "examples" / "quickstart.ipynb", as_version=4)
    NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    ).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    assert any("image/png" in o.get("data", {}) for o in outputs)
