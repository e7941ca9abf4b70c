"""The docs: snippet includes that resolve, examples that run, behaviour as documented."""

from __future__ import annotations

import io
import re
import types
from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image

import t2a
import t2a.plugins
from assembly_fixtures import chair, faces_of, grid_of

REPO = Path(__file__).resolve().parents[1]
DOCS = sorted((REPO / "docs").glob("**/*.md"))

# pymdownx.snippets: `--8<-- "path"` on one line, or a block of paths between two `--8<--`
# lines. A leading `;` escapes a marker. Anything else that looks like the marker (such as
# `--8 < --"path"`, what a Python formatter makes of it) is shown as text, not included.
_INLINE = re.compile(r"""^\s*(;*)-+8<-+[ \t]+(["'])(.+?)\2\s*$""")
_BLOCK = re.compile(r"^\s*(;*)-+8<-+\s*$")
_LOOKALIKE = re.compile(r"-+\s*8\s*<\s*-+")


def _snippet_paths(text: str) -> list[tuple[int, str]]:
    """(line number, path) of every snippet include in a markdown text."""
    found = []
    block: list[tuple[int, str]] | None = None
    for number, line in enumerate(text.splitlines(), 1):
        if block is not None:
            if _BLOCK.match(line):
                found += block
                block = None
            elif line.strip():
                block.append((number, line.strip()))
            continue
        inline = _INLINE.match(line)
        if inline and not inline.group(1):
            found.append((number, inline.group(3)))
        elif (marker := _BLOCK.match(line)) and not marker.group(1):
            block = []
    assert block is None, "a --8<-- block is not closed"
    return found


def _resolve(path: str) -> Path:
    # `file.py:3:10` (lines) or `file.md:section` select part of a file.
    name = re.sub(r"(:[\w-]*)+$", "", path) if not (REPO / path).exists() else path
    return REPO / name


def test_snippet_parser_reads_both_forms_and_skips_escapes():
    text = '--8<-- "a.py"\n;--8<-- "no.py"\n```\n--8<--\nb.py\nc.py:2:4\n--8<--\n```\n'
    assert _snippet_paths(text) == [(1, "a.py"), (5, "b.py"), (6, "c.py:2:4")]


@pytest.mark.parametrize("page", DOCS, ids=lambda p: str(p.relative_to(REPO / "docs")))
def test_no_mangled_snippet_marker(page):
    for number, line in enumerate(page.read_text(encoding="utf-8").splitlines(), 1):
        for match in _LOOKALIKE.finditer(line):
            assert re.fullmatch(r"-+8<-+", match.group()), (
                f"{page.name}:{number}: {line.strip()!r} is not a snippet include "
                "(pymdownx.snippets needs `--8<--` exactly; a formatter may have mangled it)"
            )


@pytest.mark.parametrize("page", DOCS, ids=lambda p: str(p.relative_to(REPO / "docs")))
def test_every_snippet_include_names_an_existing_file(page):
    for number, path in _snippet_paths(page.read_text(encoding="utf-8")):
        assert _resolve(path).is_file(), f"{page.name}:{number}: {path} does not exist"


def test_plugin_page_includes_the_example_plugin():
    paths = [p for _, p in _snippet_paths((REPO / "docs" / "plugins.md").read_text())]
    assert "examples/plugin/src/t2a_pyramid/plugin.py" in paths


def test_the_strict_docs_build_fails_on_a_missing_snippet():
    config = yaml.safe_load((REPO / "mkdocs.yml").read_text())
    assert config["strict"] is True
    options = [
        e["pymdownx.snippets"]
        for e in config["markdown_extensions"]
        if isinstance(e, dict) and "pymdownx.snippets" in e
    ]
    assert options and options[0].get("check_paths") is True
    assert options[0].get("base_path") == ["."]  # paths are relative to the repository


# --------------------------------------------------------------------------- examples
def _python_block_after(page: str, heading: str) -> str:
    text = (REPO / "docs" / page).read_text(encoding="utf-8")
    section = text[text.index(heading) :]
    match = re.search(r"```python\n(.*?)```", section, flags=re.S)
    assert match, f"no python block after {heading!r} in {page}"
    return match.group(1)


@pytest.fixture
def framed_renderer(fresh_plugins):
    """The docs' wrapping renderer, registered in-process."""
    module = types.ModuleType("framed_doc_example")
    code = _python_block_after("plugins.md", "## Wrapping a built-in backend")
    exec(compile(code, "docs/plugins.md", "exec"), module.__dict__)
    t2a.plugins.register_plugin(module, name="framed-doc-example")
    yield module
    t2a.plugins.unregister_plugin(module)


def _pixels(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def test_the_documented_wrapping_renderer_works(framed_renderer):
    from t2a.reason.context import AssignContext

    assert [b.name for b in t2a.plugins.list_backends("renderer")] == ["default", "framed"]
    faces = faces_of(grid_of(chair()))
    views = t2a.get_renderer("framed").render_labels(faces, size=96)
    plain = t2a.get_renderer("default").render_labels(faces, size=96)
    assert isinstance(views, t2a.LabelViews)
    assert views.placements == plain.placements and views.views == plain.views
    for framed, original in zip(views.images, plain.images):
        a, b = _pixels(framed), _pixels(original)
        assert a.shape == b.shape == (96, 96, 3)
        assert (a[0] == 110).all() and (a[:, -1] == 110).all()  # the frame
        assert np.array_equal(a[3:-3, 3:-3], b[3:-3, 3:-3])  # the rest untouched
    # Assigners that look at pictures get the framed ones.
    context = AssignContext(prompt="a chair", faces=faces, renderer="framed")
    assert (_pixels(context.images.labels[0])[0] == 110).all()
    with pytest.raises(t2a.RenderError, match="bad option"):
        t2a.get_renderer("framed").render_labels(faces, colour="red")


def test_progress_is_called_as_documented():
    from t2a.pipeline.design import STAGES

    events: list[tuple[str, str]] = []
    design = t2a.Design.from_prompt(
        "a stool",
        cubes=6,
        check_robot=False,
        image_size=128,
        progress=lambda stage, event: events.append((stage, event)),
    )
    stages = [s for s in STAGES if s != "check"]
    counts = [e for s, e in events if e not in ("start", "done")]
    assert counts and all(("stability", e) in events for e in counts)  # "k/n" of a long stage
    assert counts[-1] == "{0}/{0}".format(counts[-1].split("/")[1])
    starts_and_ends = [(s, e) for s, e in events if e in ("start", "done")]
    assert starts_and_ends == [(s, e) for s in stages for e in ("start", "done")]
    assert set(design.timings) == set(stages)

    events.clear()
    before = design.assignment.labels
    design.feedback("no panels at all", progress=lambda s, e: events.append((s, e)))
    assert design.assignment.labels != before
    starts_and_ends = [(s, e) for s, e in events if e in ("start", "done")]
    assert starts_and_ends == [(s, e) for s in ("plan", "stability") for e in ("start", "done")]
    events.clear()
    design.undo(progress=lambda s, e: events.append((s, e)))
    assert events == []  # back to labels already checked: nothing re-runs

    events.clear()
    with pytest.raises(t2a.pipeline.design.StageError) as info:
        t2a.Design.from_prompt("make me a spaceship", progress=lambda s, e: events.append((s, e)))
    assert events == [(info.value.stage, "start")]
