"""The `vlm` assigner: the paper's tasks 1, 2 and 3 over a provider, with correction, records
and logs. A scripted in-process VLM stands in for the model."""

from __future__ import annotations

import hashlib
import io
from typing import Any

import numpy as np
import pytest
from PIL import Image

import t2a
import t2a.plugins
from t2a.models import Assignment, FaceRegion, LabeledFaces
from t2a.plugins import VLM, hookimpl
from t2a.providers import read_log
from t2a.reason import prompts
from t2a.reason.context import AssignContext, Images
from t2a.reason.vlm import VLMAssigner


def png(color: tuple[int, int, int], size: int = 5) -> bytes:
    out = io.BytesIO()
    Image.new("RGB", (size, size), color).save(out, format="PNG")
    return out.getvalue()


VIEW, FRONT, BACK = png((128, 128, 128)), png((255, 0, 0)), png((0, 0, 255))
IMAGES = Images(view=VIEW, labels=(FRONT, BACK))


def sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def region(label: int | None, direction: str, z: float, **kw: Any) -> FaceRegion:
    return FaceRegion(
        label=label,
        direction=direction,
        faces=np.array([[0, 0, int(z * 10)]], dtype=np.int32),
        plane=z,
        area=0.01,
        centroid=np.array([0.05, 0.05, z]),
        **kw,
    )


FACES = LabeledFaces(
    regions=(
        region(2, "+z", 0.4),
        region(4, "+x", 0.6),
        region(6, "+z", 0.1),
        region(None, "-z", 0.0, reachable=False, reason="downward face"),
    ),
    pitch=0.1,
    origin=np.zeros(3),
    grid_shape=(2, 2, 8),
)


class ScriptedVLM(VLM):
    """Answers from a list of replies and records every call."""

    name = "scripted"
    description = "test double"

    class Options(VLM.Options):
        model: str | None = "scripted-1"
        flavour: str = "plain"

    def __init__(self) -> None:
        self.replies: list[Any] = []
        self.calls: list[dict[str, Any]] = []

    def complete(self, system, user, images=(), history=(), **options):
        opts = self.parse_options(options)
        self.calls.append(
            {
                "system": system,
                "user": user,
                "images": tuple(images),
                "history": tuple(history),
                "options": opts,
            }
        )
        reply = self.replies.pop(0)
        if isinstance(reply, Exception):
            raise reply
        return reply


@pytest.fixture
def vlm(fresh_plugins: None) -> ScriptedVLM:
    backend = ScriptedVLM()

    class Plugin:
        @hookimpl
        def register_vlms(self, register: Any) -> None:
            register(backend)

    plugin = Plugin()
    t2a.plugins.register_plugin(plugin, name="scripted-plugin")
    yield backend
    t2a.plugins.unregister_plugin(plugin)


def context(**options: Any) -> AssignContext:
    options.setdefault("provider", "scripted")
    return AssignContext(prompt="I want a chair", faces=FACES, options=options).with_images(IMAGES)


def test_tasks_one_and_two_send_the_papers_prompts_and_images(vlm: ScriptedVLM) -> None:
    vlm.replies = ["Parts = [seat, backrest]", "Labels = [2, 4]"]
    result = VLMAssigner().assign(context())
    first, second = vlm.calls
    assert first["system"] == prompts.PARTS_SYSTEM
    assert first["user"] == (
        "Given an image of I want a chair, identify which parts of the object should have "
        "panel component based on the object's intended functionality. Select only the "
        "minimal number of distinct parts required. Output format: Parts = []"
    )
    assert first["images"] == (VIEW,) and first["history"] == ()
    assert second["system"] == prompts.LABELS_SYSTEM
    assert second["user"] == (
        "Given a labeled image of I want a chair, select the label numbers that exactly "
        "correspond to the following parts: seat, backrest. Select only the minimal set of "
        "labels needed. Output format: Labels = []"
    )
    assert second["images"] == (FRONT, BACK)
    assert result.labels == (2, 4) and result.parts == ("seat", "backrest")
    assert (result.method, result.provider, result.model) == ("vlm", "scripted", "scripted-1")
    assert result.revision == 0 and result.feedback is None
    assert [e.task for e in result.exchanges] == ["parts", "labels"]
    assert result.exchanges[0].image_sha256 == (sha(VIEW),)
    assert result.exchanges[1].image_sha256 == (sha(FRONT), sha(BACK))
    assert result.exchanges[1].reply == "Labels = [2, 4]"
    assert Assignment.model_validate_json(result.model_dump_json()) == result


def test_component_type_fills_the_query(vlm: ScriptedVLM) -> None:
    vlm.replies = ["Parts = [lid]", "Labels = [2]"]
    ctx = context()
    ctx.component = "hinged lid"
    result = VLMAssigner().assign(ctx)
    assert "should have hinged lid component" in vlm.calls[0]["user"]
    assert result.component == "hinged lid"


def test_model_and_provider_options_reach_the_provider(vlm: ScriptedVLM) -> None:
    vlm.replies = ["Parts = [seat]", "Labels = [2]"]
    result = VLMAssigner().assign(context(model="big-model", flavour="spicy"))
    assert vlm.calls[0]["options"].model == "big-model"
    assert vlm.calls[0]["options"].flavour == "spicy"
    assert result.model == "big-model"


def test_a_bad_provider_option_fails_before_any_call(vlm: ScriptedVLM) -> None:
    with pytest.raises(t2a.T2AError, match="flavour"):
        VLMAssigner().assign(context(flavor="typo"))
    assert vlm.calls == []
    with pytest.raises(t2a.UnknownBackendError, match="scripted"):
        VLMAssigner().assign(context(provider="nope"))


def test_a_label_not_offered_gets_one_corrective_turn(vlm: ScriptedVLM) -> None:
    vlm.replies = ["Parts = [seat]", "Labels = [2, 9]", "Labels = [2]"]
    result = VLMAssigner().assign(context())
    retry = vlm.calls[2]
    assert "9" in retry["user"] and "2, 4, 6" in retry["user"]
    assert retry["history"] == (
        ("user", vlm.calls[1]["user"]),
        ("assistant", "Labels = [2, 9]"),
    )
    assert retry["images"] == (FRONT, BACK) and retry["system"] == prompts.LABELS_SYSTEM
    assert result.labels == (2,)
    assert [e.task for e in result.exchanges] == ["parts", "labels", "labels"]
    assert any("correction" in note for note in result.notes)


def test_labels_still_not_offered_after_the_correction_is_an_assignment_error(
    vlm: ScriptedVLM,
) -> None:
    vlm.replies = ["Parts = [seat]", "Labels = [9]", "Labels = [11]"]
    with pytest.raises(t2a.AssignmentError, match="not in the image") as info:
        VLMAssigner().assign(context())
    message = str(info.value)
    assert "Labels = [9]" in message and "Labels = [11]" in message
    assert len(vlm.calls) == 3


def test_an_unreadable_reply_twice_is_a_provider_error_showing_both(vlm: ScriptedVLM) -> None:
    vlm.replies = ["I would put panels where people sit.", "The seat, I think, mostly."]
    with pytest.raises(t2a.ProviderError, match="task 1") as info:
        VLMAssigner().assign(context())
    assert "where people sit" in str(info.value) and "mostly" in str(info.value)
    assert "Parts = [part, part]" in vlm.calls[1]["user"]


def test_an_empty_answer_is_corrected(vlm: ScriptedVLM) -> None:
    vlm.replies = ["Parts = []", "Parts = [seat]", "", "Labels = [6]"]
    result = VLMAssigner().assign(context())
    assert result.parts == ("seat",) and result.labels == (6,)
    assert len(vlm.calls) == 4


def test_no_corrections_when_asked_for_none(vlm: ScriptedVLM) -> None:
    vlm.replies = ["Parts = [seat]", "Labels = [99]"]
    with pytest.raises(t2a.AssignmentError, match="0 corrective"):
        VLMAssigner().assign(context(corrections=0))


def test_feedback_uses_task_three_with_the_current_labels(vlm: ScriptedVLM) -> None:
    previous = Assignment(
        prompt="I want a chair", labels=(2, 4), parts=("seat", "backrest"), method="vlm"
    )
    vlm.replies = ["Labels = [2]"]
    ctx = context()
    ctx.previous, ctx.request = previous, "No panels on the backrest."
    result = VLMAssigner().assign(ctx)
    (call,) = vlm.calls
    paper = (
        "Given a labeled image of I want a chair, select the label numbers that match the "
        "following request: No panels on the backrest. Select only the minimal set of labels "
        "needed. Output format: Labels = []"
    )
    assert call["system"] == prompts.FEEDBACK_SYSTEM
    assert call["user"].startswith(paper + "\n")
    assert "Labels = [2, 4]" in call["user"].removeprefix(paper)
    assert call["images"] == (FRONT, BACK)
    assert result.labels == (2,) and result.revision == 1
    assert result.feedback == "No panels on the backrest."
    assert [e.task for e in result.exchanges] == ["feedback"]


def test_feedback_may_remove_every_panel(vlm: ScriptedVLM) -> None:
    previous = Assignment(prompt="I want a chair", labels=(2,), method="vlm", revision=3)
    vlm.replies = ["Labels = []"]
    ctx = context()
    ctx.previous, ctx.request = previous, "remove all panels"
    result = VLMAssigner().assign(ctx)
    assert result.labels == () and result.revision == 4


def test_every_exchange_goes_to_the_log_and_replays_exactly(vlm: ScriptedVLM, tmp_path) -> None:
    log = tmp_path / "run" / "vlm_log.jsonl"
    vlm.replies = ["Parts = [seat, backrest]", "Labels = [2, 7]", "Labels = [2, 4]"]
    recorded = VLMAssigner().assign(context(log=log))
    entries = read_log(log)
    assert [e.task for e in entries] == ["parts", "labels", "labels"]
    assert all(e.provider == "scripted" and e.model == "scripted-1" for e in entries)
    assert entries[0].image_sha256 == (sha(VIEW),)
    assert entries[2].history == ((("user", entries[1].user)), ("assistant", "Labels = [2, 7]"))
    assert [e.reply for e in entries] == [x.reply for x in recorded.exchanges]

    replayed = VLMAssigner().assign(context(provider="replay", recording=log))
    assert (replayed.labels, replayed.parts) == (recorded.labels, recorded.parts)
    assert replayed.exchanges == recorded.exchanges
    assert replayed.provider == "replay"


def test_a_provider_failure_is_logged_and_raised(vlm: ScriptedVLM, tmp_path) -> None:
    log = tmp_path / "vlm_log.jsonl"
    vlm.replies = [t2a.ProviderError("the scripted service is down")]
    with pytest.raises(t2a.ProviderError, match="down"):
        VLMAssigner().assign(context(log=log))
    (entry,) = read_log(log)
    assert entry.reply is None and "down" in (entry.error or "")


def test_missing_pictures_are_clear_errors(vlm: ScriptedVLM) -> None:
    no_view = AssignContext(
        prompt="a chair", faces=FACES, options={"provider": "scripted"}
    ).with_images(Images(view=b"", labels=(FRONT,)))
    with pytest.raises(t2a.AssignmentError, match="shaded view"):
        VLMAssigner().assign(no_view)
    no_labels = AssignContext(
        prompt="a chair", faces=FACES, options={"provider": "scripted"}
    ).with_images(Images(view=VIEW, labels=()))
    with pytest.raises(t2a.AssignmentError, match="labeled views"):
        VLMAssigner().assign(no_labels)
    assert vlm.calls == []


def test_the_vlm_assigner_is_a_registered_builtin(fresh_plugins: None) -> None:
    assert isinstance(t2a.get_assigner("vlm"), VLMAssigner)
    info = [b for b in t2a.plugins.list_backends("assigner") if b.name == "vlm"]
    assert info[0].origin == "built-in"


def test_feedback_asks_the_provider_and_model_that_made_the_assignment(vlm: ScriptedVLM) -> None:
    previous = Assignment(
        prompt="I want a chair", labels=(2,), method="vlm", provider="scripted", model="m-9"
    )
    vlm.replies = ["Labels = [2, 6]"]
    ctx = AssignContext(
        prompt="I want a chair", faces=FACES, previous=previous, request="also the base"
    ).with_images(IMAGES)
    result = VLMAssigner().assign(ctx)
    assert vlm.calls[0]["options"].model == "m-9"
    assert (result.provider, result.model, result.labels) == ("scripted", "m-9", (2, 6))


def test_public_assign_and_feedback_run_the_vlm_method(vlm: ScriptedVLM) -> None:
    vlm.replies = ["Parts = [seat, backrest]", "Labels = [2, 4]", "Labels = [2]"]
    first = t2a.assign("I want a chair", FACES, method="vlm", images=IMAGES, provider="scripted")
    assert first.labels == (2, 4) and first.method == "vlm"
    second = t2a.feedback(first, "panels only on the seat", FACES, images=IMAGES)
    assert second.labels == (2,) and second.revision == 1
    assert second.feedback == "panels only on the seat"
    assert "panels only on the seat" in vlm.calls[2]["user"]


def _paper_texts() -> tuple[list[str], list[str]]:
    from pathlib import Path

    tex = Path(__file__).resolve().parents[2] / "shared" / "paper" / "text-to-robotic-assembly.tex"
    if not tex.is_file():
        pytest.skip("../shared/paper is not beside this checkout")
    text = tex.read_text(encoding="utf-8")
    methods = text[text.index("VLM for Function Aware") : text.index("\\section{Experiments")]
    # A LaTeX paragraph runs until a blank line; a single newline is a space.
    paragraphs = [" ".join(p.split()) for p in methods.split("\n\n")]
    paragraphs = [p.replace("\\{", "{").replace("\\}", "}") for p in paragraphs]
    systems = [p.removeprefix("System Prompt: ") for p in paragraphs if p.startswith("System")]
    queries = [p.removeprefix("Query: ") for p in paragraphs if p.startswith("Query:")]
    return systems, queries


def test_prompts_are_the_papers_word_for_word() -> None:
    systems, queries = _paper_texts()
    assert systems == [prompts.PARTS_SYSTEM, prompts.LABELS_SYSTEM, prompts.FEEDBACK_SYSTEM]
    assert queries == [
        prompts.PARTS_QUERY.format(prompt="{user text prompt}", component="panel"),
        prompts.LABELS_QUERY.format(prompt="{prompt}", parts="{parts}"),
        prompts.FEEDBACK_QUERY.format(prompt="{user prompt}", request="{user feedback}"),
    ]
