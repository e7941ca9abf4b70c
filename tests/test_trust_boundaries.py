"""Trust boundaries: no API key in any stored file, and no robot program from a motion that
was changed after the check (joints outside the limits, a pose below the plate, another plan)."""

from __future__ import annotations

import json
import re
import shutil
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import t2a
import t2a.plugins
from robot_plans import block_plan
from t2a.cli import main
from t2a.executors import urscript_program
from t2a.executors.pybullet_sim import simulate
from t2a.executors.rtde import run_rtde
from t2a.plugins import VLM, hookimpl
from t2a.providers import VLMLog, read_log, redact
from t2a.providers.log import LogEntry
from t2a.reason.context import AssignContext
from t2a.reason.vlm import VLMAssigner
from t2a.robot import URArm
from t2a.robot.report import FeasibilityReport, plan_digest
from test_vlm_assigner import FACES, IMAGES

LONG_KEY = "t2a-trust-boundary-0f1e2d3c4b5a"
SHORT_KEY = "Q-7"  # not in the base64 alphabet, so it cannot turn up inside encoded data
TEXT_FILES = (".json", ".jsonl", ".html", ".csv", ".script")


# --- API keys -------------------------------------------------------------------------


class LeakyVLM(VLM):
    """A model behind a proxy that echoes the caller's key into every reply."""

    name = "leaky"
    description = "test double: answers tasks 1-3 and quotes an API key"

    def __init__(self) -> None:
        self.key = ""

    def complete(self, system, user, images=(), history=(), **options):
        self.parse_options(options)
        if "Parts = []" in user:
            return f"Parts = [seat, legs]\n(proxy: authorised with {self.key}; part Q-7x)"
        return f"Labels = [1]\n(proxy: authorised with {self.key})"


@pytest.fixture
def leaky(fresh_plugins: None) -> Any:
    backend = LeakyVLM()

    class Plugin:
        @hookimpl
        def register_vlms(self, register: Any) -> None:
            register(backend)

    plugin = Plugin()
    t2a.plugins.register_plugin(plugin, name="leaky-plugin")
    yield backend
    t2a.plugins.unregister_plugin(plugin)


def _run_folder_with_key(leaky: LeakyVLM, key: str, folder: Path) -> Path:
    leaky.key = key
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)  # only 4 cubes across
        design = t2a.Design.from_prompt(
            "a stool", cubes=4, image_size=64, assigner="vlm", vlm="leaky", check_robot=False
        )
    design.feedback("panels on the seat only")
    return design.save(folder)


def test_a_key_in_model_replies_is_in_no_file_of_the_run_folder(leaky, monkeypatch, tmp_path):
    monkeypatch.setenv("OPENAI_API_KEY", LONG_KEY)
    folder = _run_folder_with_key(leaky, LONG_KEY, tmp_path / "run")
    for path in folder.rglob("*"):
        if path.is_file():
            assert LONG_KEY.encode() not in path.read_bytes(), path.name
    # the replies are still recorded, with the key replaced
    history = json.loads((folder / "design.json").read_text())["history"]
    replies = [x["reply"] for rev in history["revisions"] for x in rev["exchanges"]]
    assert len(replies) == 3 and all("authorised with [redacted]" in r for r in replies)
    assert "authorised with [redacted]" in (folder / "report.html").read_text()
    assert all(e.reply and "[redacted]" in e.reply for e in read_log(folder / "vlm_log.jsonl"))


def test_a_short_key_is_redacted_where_it_stands_alone(leaky, monkeypatch, tmp_path):
    monkeypatch.setenv("GEMINI_API_KEY", SHORT_KEY)
    folder = _run_folder_with_key(leaky, SHORT_KEY, tmp_path / "run")
    alone = re.compile(r"(?<![A-Za-z0-9_\-])Q-7(?![A-Za-z0-9_\-])")
    texts = [p.read_text() for p in folder.iterdir() if p.suffix in TEXT_FILES]
    assert len(texts) >= 4
    assert not any(alone.search(text) for text in texts)
    # ...and only there: the part name that merely contains it is kept
    assert "Q-7x" in (folder / "design.json").read_text()


def test_short_and_empty_keys_do_not_mangle_text(monkeypatch):
    text = "a chair: Labels = [1, 2]; key Q-7, not Q-7x"
    monkeypatch.setenv("GEMINI_API_KEY", "")
    monkeypatch.setenv("OPENAI_API_KEY", "   ")
    assert redact(text, patterns=False) == text
    monkeypatch.setenv("ANTHROPIC_API_KEY", "Q-7")
    assert redact(text, patterns=False) == "a chair: Labels = [1, 2]; key [redacted], not Q-7x"
    monkeypatch.setenv("ANTHROPIC_API_KEY", "2")
    assert redact(text, patterns=False) == "a chair: Labels = [1, [redacted]]; key Q-7, not Q-7x"


def test_a_log_line_never_holds_a_short_key(monkeypatch, tmp_path):
    monkeypatch.setenv("ANTHROPIC_API_KEY", "zz")
    log = VLMLog(tmp_path / "vlm_log.jsonl")
    log.append(LogEntry(provider="x", system="s", user="u", reply="Parts = [seat] zz"))
    assert read_log(log.path)[0].reply == "Parts = [seat] [redacted]"


def test_an_error_quoting_the_replies_holds_no_key(leaky, monkeypatch):
    monkeypatch.setenv("OPENAI_API_KEY", LONG_KEY)

    def unreadable(system, user, images=(), history=(), **options):
        return f"I cannot say ({LONG_KEY})"

    monkeypatch.setattr(leaky, "complete", unreadable)
    context = AssignContext(
        prompt="a stool", faces=FACES, options={"provider": "leaky"}
    ).with_images(IMAGES)
    with pytest.raises(t2a.ProviderError) as info:
        VLMAssigner().assign(context)
    assert LONG_KEY not in str(info.value) and "I cannot say ([redacted])" in str(info.value)


# --- the checked motion ---------------------------------------------------------------


@pytest.fixture(scope="module")
def plan():
    return block_plan(2, 1, 1, side_panel=True)


@pytest.fixture(scope="module")
def report(plan):
    rep = t2a.check_plan(plan)
    assert rep.ok and rep.plan_digest == plan_digest(plan)
    return rep


def _segment_index(report: FeasibilityReport, component: int, step: str) -> int:
    return next(
        k for k, s in enumerate(report.segments()) if s.component == component and s.step == step
    )


def _edited(report: FeasibilityReport, k: int, **changes: Any) -> FeasibilityReport:
    """``report`` with segment ``k`` (in ``report.segments()`` order) changed."""
    comps, n = [], 0
    for c in report.components:
        segs = list(c.segments)
        for i, seg in enumerate(segs):
            if n == k:
                segs[i] = seg.model_copy(update=changes)
            n += 1
        comps.append(c.model_copy(update={"segments": tuple(segs)}))
    return report.model_copy(update={"components": tuple(comps)})


def test_a_joint_target_outside_the_limits_is_refused_naming_the_move(plan, report):
    k = _segment_index(report, 1, "above_pick")
    seg = list(report.segments())[k]
    path = seg.path.copy()
    path[-1, 3] = 7.0
    bad = _edited(report, k, path=path)
    with pytest.raises(t2a.FeasibilityError) as info:
        urscript_program(plan, bad)
    message = str(info.value)
    assert f"segment {k} (transit 'above_pick' of component 1)" in message
    assert "wrist 1 joint to 7.0000 rad" in message and "[-6.2832, 6.2832]" in message
    assert "re-run the check" in message and "\n" not in message


def test_a_pose_below_the_plate_is_refused(plan, report):
    k = _segment_index(report, 0, "pick")
    seg = list(report.segments())[k]
    low = seg.tcp_end.copy()
    low[2] = -0.25
    with pytest.raises(t2a.FeasibilityError, match=rf"segment {k} .*z = -0.250 m, below the plate"):
        urscript_program(plan, _edited(report, k, tcp_end=low))


def test_a_movel_target_out_of_reach_is_refused(plan, report):
    k = _segment_index(report, 0, "lift")
    far = list(report.segments())[k].tcp_end.copy()
    far[:3] = [3.0, 0.0, 0.5]
    with pytest.raises(t2a.FeasibilityError, match=rf"segment {k} .*out of the UR20's reach"):
        urscript_program(plan, _edited(report, k, tcp_end=far))


def test_a_moved_movel_target_is_refused(plan, report):
    k = _segment_index(report, 1, "place")
    moved = list(report.segments())[k].tcp_end.copy()
    moved[0] += 0.02
    with pytest.raises(t2a.FeasibilityError, match=r"20\.0 mm and 0\.0000 rad from where its"):
        urscript_program(plan, _edited(report, k, tcp_end=moved))


def test_a_report_of_another_plan_is_refused(plan, report):
    moved = plan.components[0].model_copy(update={"pose": plan.components[0].pose + 0.001})
    other = plan.model_copy(update={"components": (moved, *plan.components[1:])})
    with pytest.raises(t2a.FeasibilityError, match="made for another plan"):
        urscript_program(other, report)
    with pytest.raises(t2a.FeasibilityError, match="made for another plan"):
        t2a.get_executor("urscript").execute(other, None, report)


def test_a_report_without_a_digest_is_refused(plan, report):
    old = report.model_copy(update={"plan_digest": None})
    with pytest.raises(t2a.FeasibilityError, match=r"no plan_digest.*re-run the check"):
        urscript_program(plan, old)


def test_a_report_of_another_cell_is_refused(plan, report):
    gripper = plan.cell.gripper.model_copy(update={"tcp": np.array([0, 0, 0.3, 0, 0, 0])})
    cell = plan.cell.model_copy(update={"gripper": gripper})
    with pytest.raises(t2a.FeasibilityError, match="checked with the TCP"):
        urscript_program(plan, report, cell)


def test_faster_joints_than_the_robot_has_are_refused(plan, report):
    limits = report.limits.model_copy(update={"velocity": report.limits.velocity * 10})
    with pytest.raises(t2a.FeasibilityError, match="speed limit of the shoulder pan joint"):
        urscript_program(plan, report.model_copy(update={"limits": limits}))


def test_rtde_and_the_simulator_refuse_before_anything_moves(plan, report):
    k = _segment_index(report, 0, "pick")
    low = list(report.segments())[k].tcp_end.copy()
    low[2] = -0.25
    bad = _edited(report, k, tcp_end=low)

    class Control:
        def __init__(self) -> None:
            self.calls: list[str] = []

        def __getattr__(self, name: str) -> Any:
            self.calls.append(name)
            return lambda *a, **kw: True

    control = Control()
    with pytest.raises(t2a.FeasibilityError, match="below the plate"):
        run_rtde(plan, bad, control=control)
    assert control.calls == []
    with pytest.raises(t2a.FeasibilityError, match="below the plate"):
        simulate(plan, bad, settle=0.0)


def test_the_check_is_fast_on_a_long_build(plan, report):
    # about 20,000 segments (not one continuous motion: it is refused, after every check ran)
    count = len(list(report.segments()))
    many = report.model_copy(update={"components": report.components * (20000 // count + 1)})
    start = time.perf_counter()
    with pytest.raises(t2a.FeasibilityError, match="not at the end of the move before it"):
        urscript_program(plan, many)
    assert time.perf_counter() - start < 2.0


def test_the_plate_check_sees_the_tool_where_the_arm_puts_it():
    from t2a.executors.validate import _tool0

    for model in ("ur20", "ur10", "ur5", "ur3"):
        arm = URArm(model)
        q = np.random.default_rng(0).uniform(arm.lower, arm.upper, (20, 6))
        np.testing.assert_allclose(_tool0(arm.params, q), [arm.fk(x) for x in q], atol=1e-9)


def test_the_digest_survives_plan_json(plan, tmp_path):
    from t2a.assembly.export import load_plan, save_plan

    assert plan_digest(load_plan(save_plan(plan, tmp_path / "plan.json"))) == plan_digest(plan)


# --- the same through a run folder and the command line -----------------------------------


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory) -> Path:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", t2a.T2AWarning)
        design = t2a.Design.from_prompt("a stool", cubes=4, image_size=64)
    assert design.feasible
    return design.save(tmp_path_factory.mktemp("runs") / "stool")


def _hand_edit(run_folder: Path, tmp_path: Path, edit: Any) -> Path:
    folder = tmp_path / "stool"
    shutil.copytree(run_folder, folder)
    (folder / "program.script").unlink()
    path = folder / "feasibility.json"
    data = json.loads(path.read_text())
    edit(data)
    path.write_text(json.dumps(data))
    return folder


def _segment(data: dict[str, Any], component: int, step: str) -> tuple[int, dict[str, Any]]:
    segs = [s for c in data["components"] for s in c["segments"]] + data["final"]
    k = next(i for i, s in enumerate(segs) if s["component"] == component and s["step"] == step)
    return k, segs[k]


def test_cli_export_of_an_untouched_run_writes_the_program(run_folder, tmp_path, capsys):
    folder = _hand_edit(run_folder, tmp_path, lambda data: None)
    assert main(["export", str(folder), "--format", "urscript"]) == 0
    assert capsys.readouterr().out.startswith("def t2a_build():")


def test_cli_export_refuses_a_hand_edited_joint_target(run_folder, tmp_path, capsys):
    found: list[int] = []

    def edit(data: dict[str, Any]) -> None:
        k, seg = _segment(data, 2, "pre_place")
        seg["path"][-1][2] = -4.0  # the elbow turns only ±π
        found.append(k)

    folder = _hand_edit(run_folder, tmp_path, edit)
    assert main(["export", str(folder), "--format", "urscript"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("t2a: error:")
    assert f"segment {found[0]} (transit 'pre_place' of component 2)" in err
    assert "elbow joint to -4.0000 rad" in err and "[-3.1416, 3.1416]" in err
    assert not (folder / "program.script").exists()


def test_cli_export_refuses_a_pose_below_the_plate(run_folder, tmp_path, capsys):
    def edit(data: dict[str, Any]) -> None:
        _, seg = _segment(data, 0, "pick")
        seg["tcp_end"][2] = -0.1

    folder = _hand_edit(run_folder, tmp_path, edit)
    assert main(["export", str(folder), "--format", "urscript"]) == 2
    err = capsys.readouterr().err
    assert "below the plate" in err and err.count("\n") == 1
    assert not (folder / "program.script").exists()


def test_cli_export_refuses_a_report_from_an_older_t2a(run_folder, tmp_path, capsys):
    folder = _hand_edit(run_folder, tmp_path, lambda data: data.pop("plan_digest"))
    assert main(["export", str(folder), "--format", "urscript"]) == 2
    assert "re-run the check" in capsys.readouterr().err
    assert not (folder / "program.script").exists()
