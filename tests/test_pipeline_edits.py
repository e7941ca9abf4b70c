"""A built object in a Design and on the command line: edits from it, and its disassembly."""

from __future__ import annotations

import json

import pytest

import t2a
from t2a.cli import main
from t2a.executors import check_urscript
from t2a.models import EditPlan


def backrest_panels(design, plan):
    """Indices of ``plan``'s panels on the labels of the chair's backrest."""
    back = {r.label for r in design.faces.regions if r.parts and r.parts[0] == "backrest"}
    return {i for i, c in enumerate(plan.components) if c.kind == "panel" and c.label in back}


def changed(edit, action):
    """The indices of ``edit``'s steps of ``action``, without the parts only moved aside."""
    moved = {i if action == "remove" else j for i, j in edit.moved}
    steps = edit.removals if action == "remove" else edit.placements
    return {s.index for s in steps} - moved


@pytest.fixture(scope="module")
def edited():
    """The 6-cube chair built with seat and backrest panels, then asked for none on the back."""
    design = t2a.Design.from_prompt("make me a chair", cubes=6, loads="none", check_robot=True)
    built = design.mark_built()
    design.feedback("no panels on the backrest")
    return design, built


def test_feedback_on_a_built_chair_takes_off_exactly_the_backrest_panels(edited):
    design, built = edited
    edit = design.edit
    assert isinstance(edit, EditPlan) and edit.kind == "edit"
    back = backrest_panels(design, built)
    assert back and changed(edit, "remove") == back
    assert changed(edit, "place") == set()  # nothing new goes on
    assert design.edit_feasibility is not None and design.edit_feasibility.ok
    info = design.summary()["edit"]
    assert info["built_revision"] == 0 and info["removed"] == len(back) and info["added"] == 0
    assert info["removed"] + info["moved"] + info["kept"] == len(built.components)
    assert info["steps"] < info["rebuild_steps"]
    assert 0 < info["edit_time"] < info["rebuild_time"]
    assert info["time_saved"] == pytest.approx(info["rebuild_time"] - info["edit_time"], abs=0.02)


def test_the_run_folder_holds_a_checked_edit_script_and_the_report_shows_the_edit(edited, tmp_path):
    design, _ = edited
    folder = design.save(tmp_path / "run")
    script = (folder / "edit.script").read_text()
    check_urscript(script)
    assert "no panels on the backrest" in script
    assert EditPlan.model_validate_json((folder / "edit.json").read_bytes()) == design.edit
    page = (folder / "report.html").read_text()
    assert "Edit from the built object" in page
    info = design.summary()["edit"]
    assert f"{info['removed']} removed, 0 added, {info['kept']} kept" in page
    assert "take the panel at voxel" in page and "s saved" in page
    saved = json.loads((folder / "design.json").read_text())
    assert saved["built"] == {"revision": 0, "plan": "built_plan.json"}


def test_a_saved_built_run_loads_with_its_edit_and_undo_leaves_nothing_to_change(edited, tmp_path):
    design, built = edited
    again = t2a.Design.load(design.save(tmp_path / "run"))
    assert again.built_revision == 0 and again.built == built
    assert again.edit == design.edit and again.edit_feasibility.ok
    again.undo()  # back to the plan that stands on the plate
    assert again.assignment.revision == 0 and again.edit is None
    assert again.summary()["edit"]["changes"].startswith("none")
    folder = again.save(tmp_path / "run")
    assert not (folder / "edit.script").exists() and (folder / "built_plan.json").exists()


def test_the_reverse_edit_puts_the_backrest_panels_back(edited, tmp_path):
    design, _ = edited
    again = t2a.Design.load(design.save(tmp_path / "run"))
    seat_only = again.mark_built()  # the seat-only chair now stands on the plate
    assert again.built_revision == 1 and again.edit is None
    again.undo()
    added = changed(again.edit, "place")
    assert added == backrest_panels(again, again.plan) and changed(again.edit, "remove") == set()
    assert again.edit_feasibility.ok
    info = again.summary()["edit"]
    assert info["kept"] + info["moved"] == len(seat_only.components)


def test_an_edit_between_plates_that_differ_is_refused_and_changes_nothing(edited, tmp_path):
    design, built = edited
    again = t2a.Design.load(design.save(tmp_path / "run"))
    before = (tmp_path / "run" / "design.json").read_bytes()
    cell = built.cell.model_copy(update={"safe_height": built.cell.safe_height + 0.05})
    again.built = built.model_copy(update={"cell": cell})
    plan, edit = again.plan, again.edit
    with pytest.raises(t2a.PlanError, match=r"built at revision 0 cannot be edited into .*cell"):
        again.feedback("panels on the backrest too")
    assert again.assignment.revision == 1 and again.plan is plan and again.edit is edit
    assert (tmp_path / "run" / "design.json").read_bytes() == before


def test_a_run_folder_saved_before_built_states_loads_unbuilt(tmp_path):
    design = t2a.Design.from_prompt("make me a chair", cubes=6, loads="none", check_robot=False)
    folder = design.save(tmp_path / "old")
    data = json.loads((folder / "design.json").read_text())
    del data["built"]
    (folder / "design.json").write_text(json.dumps(data))
    loaded = t2a.Design.load(folder)
    assert loaded.built is None and loaded.edit is None and loaded.disassembled is None
    assert "edit" not in loaded.summary()
    loaded.feedback("no panels on the backrest")  # never built: a fresh plan, no edit
    assert loaded.edit is None


def test_the_command_line_marks_a_run_built_edits_it_and_takes_it_apart(tmp_path, capsys):
    run = tmp_path / "chair"
    assert (
        main(["run", "make me a chair", "--cubes", "6", "--loads", "none", "--out", str(run)]) == 0
    )
    assert main(["built", str(run)]) == 0
    assert "revision 0 marked built" in capsys.readouterr().out
    assert main(["feedback", str(run), "no panels on the backrest"]) == 0
    out = capsys.readouterr().out
    assert "edit from revision 0:" in out and f"wrote {run / 'edit.script'}" in out
    check_urscript((run / "edit.script").read_text())
    assert main(["disassemble", str(run), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    plan = t2a.Design.load(run).built
    assert info["steps"] == len(plan.components) and info["feasible"] and info["script"]
    check_urscript((run / "disassembly.script").read_text())
    dis = EditPlan.model_validate_json((run / "disassembly.json").read_bytes())
    assert dis.kind == "disassembly" and all(s.action == "remove" for s in dis.steps)
    assert dis.stacks_after.panels >= dis.stacks_before.panels + int((plan.types == 1).sum())


def test_an_edit_the_gripper_cannot_pull_off_exits_3_and_writes_its_script_only_forced(
    tmp_path, capsys
):
    cell = t2a.Cell()
    weak = cell.model_copy(update={"gripper": cell.gripper.model_copy(update={"force": 0})})
    (tmp_path / "cell.json").write_text(weak.model_dump_json())
    run = tmp_path / "chair"
    made = ["run", "make me a chair", "--cubes", "6", "--loads", "none", "--out", str(run)]
    assert main([*made, "--cell", str(tmp_path / "cell.json")]) == 0  # building pulls nothing
    assert main(["built", str(run)]) == 0
    assert main(["feedback", str(run), "no panels on the backrest"]) == 3
    err = capsys.readouterr().err
    assert "cannot make this edit" in err and "the gripper holds 20 N" in err
    assert "--force writes it" in err and not (run / "edit.script").exists()
    assert (run / "edit_check.json").exists() and (run / "program.script").exists()
    assert main(["undo", str(run)]) == 0  # back to the built plan: no edit left
    assert not (run / "edit.json").exists()
    assert main(["feedback", str(run), "no panels on the backrest", "--force"]) == 3
    assert (run / "edit.script").exists()


def test_the_edit_commands_refuse_a_folder_that_is_not_a_run(tmp_path, capsys):
    assert main(["built", str(tmp_path)]) == 2
    assert "not a run folder" in capsys.readouterr().err
    assert main(["disassemble", str(tmp_path / "missing")]) == 2
