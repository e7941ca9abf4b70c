"""Run folders never lose anything: what t2a did not write is kept, a killed save
leaves the old run or the new one, concurrent writers never drop a revision."""

from __future__ import annotations

import json
import os
import random
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

import t2a
from t2a.cli import main


@pytest.fixture(scope="module")
def stool():
    """A small offline design without the robot check (a few seconds)."""
    return t2a.Design.from_prompt("a stool", cubes=6, check_robot=False, image_size=128)


@pytest.fixture
def run(stool, tmp_path):
    """A saved run folder with a file the user added."""
    folder = stool.save(tmp_path / "run")
    (folder / "notes.txt").write_text("my notes")
    return folder


def _revisions(folder: Path) -> list[int]:
    data = json.loads((folder / "design.json").read_text())
    return [r["revision"] for r in data["history"]["revisions"]]


def _leftovers(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if p.name.startswith("."))


# --- t2a only replaces what it wrote -------------------------------------------------------
def test_run_refuses_a_folder_of_other_things(tmp_path, capsys):
    mine = tmp_path / "photos"
    mine.mkdir()
    (mine / "holiday.jpg").write_bytes(b"jpeg")
    code = main(["run", "a stool", "--cubes", "6", "--no-check", "--out", str(mine)])
    assert code == 2
    err = capsys.readouterr().err
    assert "not a t2a run folder" in err and "--force" in err and "Traceback" not in err
    assert [p.name for p in mine.iterdir()] == ["holiday.jpg"]


def test_run_with_force_adds_the_run_and_keeps_the_files(tmp_path):
    mine = tmp_path / "photos"
    mine.mkdir()
    (mine / "holiday.jpg").write_bytes(b"jpeg")
    code = main(["run", "a stool", "--cubes", "6", "--no-check", "--force", "--out", str(mine)])
    assert code == 0
    assert (mine / "holiday.jpg").read_bytes() == b"jpeg"
    assert (mine / "design.json").exists() and (mine / "report.html").exists()


def test_run_refuses_a_file_as_the_folder(tmp_path, capsys):
    target = tmp_path / "notes.txt"
    target.write_text("keep me")
    code = main(["run", "a stool", "--cubes", "6", "--no-check", "--force", "--out", str(target)])
    assert code == 2
    assert "is a file" in capsys.readouterr().err
    assert target.read_text() == "keep me"


def test_force_refuses_files_named_as_t2a_writes_them(stool, tmp_path):
    mine = tmp_path / "site"
    mine.mkdir()
    (mine / "report.html").write_text("<p>my own page</p>")
    with pytest.raises(t2a.RunFolderError, match=r"report\.html"):
        stool.save(mine, force=True)
    assert (mine / "report.html").read_text() == "<p>my own page</p>"


def test_feedback_keeps_the_files_a_user_added(run, capsys):
    (run / "sketches").mkdir()
    (run / "sketches" / "a.svg").write_text("<svg/>")
    assert main(["feedback", str(run), "no panels on the seat"]) == 0
    assert (run / "notes.txt").read_text() == "my notes"
    assert (run / "sketches" / "a.svg").read_text() == "<svg/>"
    assert _revisions(run) == [0, 1]
    assert _leftovers(run.parent) == []


def test_a_save_drops_t2a_files_of_the_earlier_run(run):
    (run / "simulation.json").write_text("{}")  # stale after a new revision
    design = t2a.Design.load(run)
    design.feedback("no panels on the seat")
    design.save(run)
    assert not (run / "simulation.json").exists() and (run / "notes.txt").exists()


def test_files_follow_the_users_umask(stool, tmp_path):
    old = os.umask(0o027)
    try:
        folder = stool.save(tmp_path / "run")
    finally:
        os.umask(old)
    modes = {p.name: stat.S_IMODE(p.stat().st_mode) for p in folder.iterdir()}
    assert set(modes.values()) == {0o640}, modes
    assert stat.S_IMODE(folder.stat().st_mode) == 0o750


# --- what a run folder says is not trusted ---------------------------------------------------
def _edit_design_json(folder: Path, **changes):
    data = json.loads((folder / "design.json").read_text())
    data.update(changes)
    (folder / "design.json").write_text(json.dumps(data))


def test_label_files_outside_the_folder_are_refused(run):
    _edit_design_json(run, label_files=["/etc/passwd"])
    with pytest.raises(t2a.RunFolderError, match="outside the run folder"):
        t2a.Design.load(run)
    _edit_design_json(run, label_files=["../run/view.png"])
    with pytest.raises(t2a.RunFolderError, match="outside the run folder"):
        t2a.Design.load(run)


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"timings": [1, 2]}, "timings must map stage names to seconds"),
        ({"timings": {"plan": "fast"}}, "timings must map"),
        ({"format_version": "1"}, "format_version must be an integer"),
        ({"history": 5}, "damaged"),
    ],
)
def test_damaged_design_json_is_one_clear_line(run, capsys, changes, message):
    _edit_design_json(run, **changes)
    assert main(["feedback", str(run), "no panels"]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and err.count("\n") == 1


def test_design_json_that_is_not_utf8(run, capsys):
    (run / "design.json").write_bytes(b'{"format": "t2a-run", "prompt": "\xff\xfe"}')
    assert main(["undo", str(run)]) == 2
    assert "not UTF-8" in capsys.readouterr().err


def test_feedback_on_a_file(tmp_path, capsys):
    target = tmp_path / "chair.txt"
    target.write_text("x")
    assert main(["feedback", str(target), "no panels"]) == 2
    assert "is a file, not a run folder" in capsys.readouterr().err


def test_export_into_an_existing_folder(run, tmp_path, capsys):
    out = tmp_path / "exports"
    out.mkdir()
    assert main(["export", str(run), "--format", "csv", "--to", str(out)]) == 0
    assert (out / "components.csv").read_text() == (run / "components.csv").read_text()


# --- concurrency ------------------------------------------------------------------------------
def test_a_save_never_overwrites_a_revision_saved_meanwhile(run):
    first, second = t2a.Design.load(run), t2a.Design.load(run)
    first.feedback("no panels on the seat")
    first.save(run)
    second.feedback("panels on the seat")
    with pytest.raises(t2a.RunFolderError, match="changed by another t2a process"):
        second.save(run)
    assert _revisions(run) == [0, 1]


def test_the_lock_of_a_killed_holder_is_taken_over(run):
    from t2a.pipeline.runlock import lock_path, lock_run

    holder = subprocess.Popen(
        [sys.executable, "-c", _HOLD_LOCK, str(run)], stdout=subprocess.PIPE, text=True
    )
    assert holder.stdout is not None and holder.stdout.readline().strip() == "held"
    busy = pytest.raises(t2a.RunFolderError, match=f"t2a process {holder.pid}")
    with busy, lock_run(run, timeout=0.3):
        pass
    holder.send_signal(signal.SIGKILL)
    holder.wait()
    assert lock_path(run).exists()  # left behind by the killed holder: stale
    design = t2a.Design.load(run)
    design.save(run)
    assert not lock_path(run).exists()


_HOLD_LOCK = """
import sys, time
from t2a.pipeline.runlock import lock_run
with lock_run(sys.argv[1]):
    print("held", flush=True)
    time.sleep(60)
"""


@pytest.mark.slow
def test_concurrent_feedback_keeps_every_revision(run):
    script = "; ".join(
        [
            "import sys",
            "from t2a.cli import main",
            "codes = [main(['feedback', sys.argv[1], t, '--json']) for t in sys.argv[2:]]",
            "sys.exit(max(codes))",
        ]
    )
    texts = [
        ["no panels on the seat", "panels on the seat", "no panels"],
        ["panels on the seat"] * 3,
    ]
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", script, str(run), *t],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            text=True,
        )
        for t in texts
    ]
    for proc in procs:
        _, err = proc.communicate(timeout=300)
        assert proc.returncode == 0, err
    assert _revisions(run) == list(range(7))
    assert (run / "notes.txt").exists() and _leftovers(run.parent) == []


# --- a killed save ----------------------------------------------------------------------------
_DIE_AT_REPLACE = """
import os, sys
import t2a
folder, k = sys.argv[1], int(sys.argv[2])
design = t2a.Design.load(folder)
design.feedback("no panels on the seat")
calls = 0
replace = os.replace
def dying(src, dst):
    global calls
    calls += 1
    if calls == k:
        os._exit(9)
    replace(src, dst)
os.replace = dying
design.save(folder)
print(calls)
"""


def _check_old_or_new(folder: Path) -> list[int]:
    design = t2a.Design.load(folder)  # finishes or undoes the interrupted save
    revisions = [r.revision for r in design.history.revisions]
    assert revisions in ([0], [0, 1]), revisions
    assert (folder / "notes.txt").read_text() == "my notes"
    assert _leftovers(folder.parent) == []
    return revisions


@pytest.mark.slow
def test_a_save_killed_at_each_rename_leaves_the_old_run_or_the_new(stool, tmp_path):
    probe = tmp_path / "probe"
    stool.save(probe)
    out = subprocess.run(
        [sys.executable, "-c", _DIE_AT_REPLACE, str(probe), "0"],
        capture_output=True,
        text=True,
        check=True,
    )
    renames = int(out.stdout.split()[-1])
    assert renames >= 3  # files in the staging folder, then the two folder renames
    seen = set()
    for k in range(1, renames + 1):
        folder = tmp_path / f"run{k}"
        stool.save(folder)
        (folder / "notes.txt").write_text("my notes")
        died = subprocess.run([sys.executable, "-c", _DIE_AT_REPLACE, str(folder), str(k)])
        assert died.returncode == 9
        seen.add(tuple(_check_old_or_new(folder)))
    assert seen == {(0,), (0, 1)}  # some deaths came before the swap, some after


_SAVE_FOREVER = """
import sys
import t2a
folder = sys.argv[1]
design = t2a.Design.load(folder)
texts = ["no panels on the seat", "panels on the seat"]
for i in range(1000):
    design.feedback(texts[i % 2])
    design.save(folder)
    design = t2a.Design.load(folder)
"""


@pytest.mark.slow
def test_a_save_killed_at_random_points(stool, tmp_path):
    rng = random.Random(13)
    folder = stool.save(tmp_path / "run")
    (folder / "notes.txt").write_text("my notes")
    last = 1
    for _ in range(6):
        proc = subprocess.Popen([sys.executable, "-c", _SAVE_FOREVER, str(folder)])
        time.sleep(rng.uniform(2.0, 6.0))
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        design = t2a.Design.load(folder)
        count = len(design.history.revisions)
        assert count >= last  # never fewer revisions than before: nothing lost
        assert (folder / "notes.txt").read_text() == "my notes"
        assert _leftovers(folder.parent) == []
        last = count


def test_stale_staging_and_log_folders_are_removed(run, tmp_path):
    import tempfile

    staging = run.parent / f".{run.name}.t2a-new"
    staging.mkdir()
    (staging / "plan.json").write_text("{}")  # a killed save, never completed
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True
    )
    stale_log = Path(tempfile.gettempdir()) / f"t2a-vlm-{int(dead.stdout)}-abcd"
    stale_log.mkdir(exist_ok=True)
    design = t2a.Design.load(run)
    assert not staging.exists() and not stale_log.exists()
    assert design.vlm_log.parent.exists()


def test_a_run_whose_folder_vanished_mid_swap_is_restored(run):
    old = run.parent / f".{run.name}.t2a-old"
    os.replace(run, old)  # as if killed right after the first rename, with no new run
    design = t2a.Design.load(run)
    assert [r.revision for r in design.history.revisions] == [0]
    assert (run / "notes.txt").exists() and not old.exists()
