"""The gemini, openai and anthropic providers drive their official SDKs against loopback
servers that speak each wire format: what is sent, retries, timeouts, keys."""

from __future__ import annotations

import io

import pytest
from PIL import Image

import t2a
from providers_wire import WIRES, Reply, WireServer
from t2a.providers import AnthropicVLM, GeminiVLM, OpenAIVLM
from t2a.reason import prompts

PROVIDERS = {"gemini": GeminiVLM, "openai": OpenAIVLM, "anthropic": AnthropicVLM}
KEYS = {
    "gemini": "AIzaTESTKEY-0123456789abcdefghij",
    "openai": "sk-test-openai-0123456789",
    "anthropic": "sk-ant-test-0123456789",
}
ALL_KEY_VARS = ("GEMINI_API_KEY", "GOOGLE_API_KEY", "OPENAI_API_KEY", "ANTHROPIC_API_KEY")


def png(color: tuple[int, int, int], size: int = 4) -> bytes:
    out = io.BytesIO()
    Image.new("RGB", (size, size), color).save(out, format="PNG")
    return out.getvalue()


@pytest.fixture(params=sorted(PROVIDERS))
def name(request: pytest.FixtureRequest) -> str:
    return request.param


@pytest.fixture
def keyed(name: str, monkeypatch: pytest.MonkeyPatch) -> str:
    for var in ALL_KEY_VARS:
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv(WIRES[name].key_env, KEYS[name])
    return KEYS[name]


class Sleeps(list):
    def __call__(self, seconds: float) -> None:
        self.append(seconds)


def provider(name: str) -> tuple[t2a.plugins.VLM, Sleeps]:
    backend = PROVIDERS[name]()
    sleeps = Sleeps()
    backend.sleep = sleeps
    return backend, sleeps


def test_sends_system_query_images_and_model(name: str, keyed: str) -> None:
    wire = WIRES[name]
    task = prompts.parts_prompt("I want a chair", "panel")
    view, other = png((200, 10, 10)), png((10, 10, 200), 6)
    with WireServer([Reply(body=wire.ok("Parts = [seat, backrest]"))]) as server:
        backend, _ = provider(name)
        reply = backend.complete(
            task.system,
            task.user,
            (view, other),
            model="test-model-7",
            base_url=wire.base_url(server.url),
        )
    assert reply == "Parts = [seat, backrest]"
    (request,) = server.requests
    sent = wire.sent(request)
    assert sent.model == "test-model-7"
    assert sent.system == prompts.PARTS_SYSTEM
    assert sent.key == keyed
    ((role, text, images),) = sent.turns
    assert role == "user"
    assert text == (
        "Given an image of I want a chair, identify which parts of the object should have "
        "panel component based on the object's intended functionality. Select only the "
        "minimal number of distinct parts required. Output format: Parts = []"
    )
    assert images == [("image/png", view), ("image/png", other)]


def test_history_keeps_roles_and_the_images_stay_in_the_first_turn(name: str, keyed: str) -> None:
    wire = WIRES[name]
    image = png((0, 255, 0))
    history = (("user", "Given a labeled image of a stool..."), ("assistant", "Labels = [99]"))
    with WireServer([Reply(body=wire.ok("Labels = [3]"))]) as server:
        backend, _ = provider(name)
        reply = backend.complete(
            "SYSTEM",
            "Use only offered labels.",
            (image,),
            history,
            base_url=wire.base_url(server.url),
        )
    assert reply == "Labels = [3]"
    turns = wire.sent(server.requests[0]).turns
    assert [(role, text) for role, text, _ in turns] == [
        ("user", "Given a labeled image of a stool..."),
        (wire.assistant_role, "Labels = [99]"),
        ("user", "Use only offered labels."),
    ]
    assert [len(images) for _, _, images in turns] == [1, 0, 0]


def test_default_gemini_model_is_the_papers(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("GEMINI_API_KEY", KEYS["gemini"])
    wire = WIRES["gemini"]
    with WireServer([Reply(body=wire.ok("Parts = [top]"))]) as server:
        GeminiVLM().complete("s", "u", base_url=server.url)
    assert wire.sent(server.requests[0]).model == "gemini-2.5-pro"
    assert ":generateContent" in server.requests[0].path


def test_429_is_retried_after_the_wait_the_server_asks_for(name: str, keyed: str) -> None:
    wire = WIRES[name]
    script = [
        Reply(429, wire.error(429, "slow down"), {"Retry-After": "7"}),
        Reply(body=wire.ok("Labels = [1]")),
    ]
    with WireServer(script) as server:
        backend, sleeps = provider(name)
        reply = backend.complete("s", "u", base_url=wire.base_url(server.url), backoff=0.5)
    assert reply == "Labels = [1]"
    assert len(server.requests) == 2
    assert sleeps == [7.0]


def test_500_is_retried_with_exponential_backoff(name: str, keyed: str) -> None:
    wire = WIRES[name]
    script = [Reply(500, wire.error(500, "boom")), Reply(503, wire.error(503, "busy"))]
    script.append(Reply(body=wire.ok("ok")))
    with WireServer(script) as server:
        backend, sleeps = provider(name)
        reply = backend.complete("s", "u", base_url=wire.base_url(server.url), backoff=1.0)
    assert reply == "ok"
    assert len(server.requests) == 3
    assert len(sleeps) == 2
    assert 1.0 <= sleeps[0] <= 1.1 and 2.0 <= sleeps[1] <= 2.2


def test_persistent_5xx_gives_up_after_the_retries(name: str, keyed: str) -> None:
    wire = WIRES[name]
    with WireServer([Reply(502, wire.error(502, "bad gateway"))]) as server:
        backend, sleeps = provider(name)
        with pytest.raises(t2a.ProviderError, match=r"after 3 attempt\(s\).*502") as info:
            backend.complete("s", "u", base_url=wire.base_url(server.url), retries=2, backoff=0)
    assert len(server.requests) == 3
    assert len(sleeps) == 2
    assert keyed not in str(info.value)


def test_a_retry_after_longer_than_max_wait_fails_at_once(name: str, keyed: str) -> None:
    wire = WIRES[name]
    script = [Reply(429, wire.error(429, "quota"), {"Retry-After": "3600"})]
    with WireServer(script) as server:
        backend, sleeps = provider(name)
        with pytest.raises(t2a.ProviderError, match="max_wait"):
            backend.complete("s", "u", base_url=wire.base_url(server.url), max_wait=60)
    assert sleeps == [] and len(server.requests) == 1


def test_timeout_is_retried(name: str, keyed: str) -> None:
    wire = WIRES[name]
    script = [Reply(body=wire.ok("late"), delay=1.2), Reply(body=wire.ok("Parts = [seat]"))]
    with WireServer(script) as server:
        backend, sleeps = provider(name)
        reply = backend.complete(
            "s", "u", base_url=wire.base_url(server.url), timeout=0.5, backoff=0.0
        )
    assert reply == "Parts = [seat]"
    assert len(server.requests) == 2 and len(sleeps) == 1


def test_refused_key_is_not_retried_and_never_shown(name: str, keyed: str) -> None:
    wire = WIRES[name]
    echo = f"invalid api key {keyed}"  # a careless server echoes the key
    with WireServer([Reply(401, wire.error(401, echo))]) as server:
        backend, sleeps = provider(name)
        with pytest.raises(t2a.ProviderError, match=wire.key_env) as info:
            backend.complete("s", "u", base_url=wire.base_url(server.url))
    assert len(server.requests) == 1 and sleeps == []
    message = str(info.value)
    assert keyed not in message and "[redacted]" in message
    assert info.value.__cause__ is None and info.value.__suppress_context__


def test_missing_key_names_the_variable(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    for var in ALL_KEY_VARS:
        monkeypatch.delenv(var, raising=False)
    backend, _ = provider(name)
    with pytest.raises(t2a.ProviderError, match=WIRES[name].key_env):
        backend.complete("s", "u", base_url=None if name == "openai" else "http://127.0.0.1:9")
    monkeypatch.setenv("MY_TEAM_KEY", "")
    with pytest.raises(t2a.ProviderError, match="MY_TEAM_KEY"):
        backend.complete("s", "u", api_key_env="MY_TEAM_KEY")


def test_api_key_env_reads_another_variable(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    for var in ALL_KEY_VARS:
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv("MY_TEAM_KEY", "sk-team-abcdef123456")
    wire = WIRES[name]
    with WireServer([Reply(body=wire.ok("hi"))]) as server:
        backend, _ = provider(name)
        backend.complete("s", "u", base_url=wire.base_url(server.url), api_key_env="MY_TEAM_KEY")
    assert wire.sent(server.requests[0]).key == "sk-team-abcdef123456"


def test_openai_compatible_local_server_needs_no_key(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    wire = WIRES["openai"]
    with WireServer([Reply(body=wire.ok("Labels = [2]"))]) as server:
        reply = OpenAIVLM().complete("s", "u", model="llava:13b", base_url=server.url + "/v1")
    assert reply == "Labels = [2]"
    assert wire.sent(server.requests[0]).model == "llava:13b"


def test_images_must_be_png_or_jpeg(name: str, keyed: str) -> None:
    backend, _ = provider(name)
    with pytest.raises(t2a.ProviderError, match="PNG"):
        backend.complete("s", "u", (b"GIF89a....",), base_url="http://127.0.0.1:9")


def test_unknown_option_lists_the_known_ones(name: str, keyed: str) -> None:
    backend, _ = provider(name)
    with pytest.raises(t2a.T2AError, match="timeout"):
        backend.complete("s", "u", temprature=0.2)


def test_the_providers_are_registered_builtins(fresh_plugins: None) -> None:
    for name in ("gemini", "openai", "anthropic", "replay"):
        info = [b for b in t2a.plugins.list_backends("vlm") if b.name == name]
        assert info and info[0].origin == "built-in"
    assert isinstance(t2a.get_vlm("gemini"), GeminiVLM)


def test_the_vlm_assigner_speaks_through_each_sdk(name: str, keyed: str) -> None:
    import numpy as np

    from t2a.models import FaceRegion, LabeledFaces
    from t2a.reason.context import AssignContext, Images
    from t2a.reason.vlm import VLMAssigner

    regions = tuple(
        FaceRegion(
            label=label,
            direction="+z",
            faces=np.array([[label, 0, 0]], dtype=np.int32),
            plane=0.4,
            area=0.01,
            centroid=np.array([0.1 * label, 0.0, 0.4]),
        )
        for label in (2, 5)
    )
    faces = LabeledFaces(regions=regions, pitch=0.1, origin=np.zeros(3), grid_shape=(6, 1, 5))
    view, front, back = png((90, 90, 90)), png((250, 0, 0)), png((0, 0, 250))
    wire = WIRES[name]
    script = [
        Reply(body=wire.ok("Parts = [seat]")),
        Reply(429, wire.error(429, "busy"), {"retry-after": "0"}),
        Reply(body=wire.ok("Labels = [9]")),
        Reply(body=wire.ok("```\nLabels = [5]\n```")),
    ]
    with WireServer(script) as server:
        options = {"provider": name, "base_url": wire.base_url(server.url), "model": "m-1"}
        ctx = AssignContext(prompt="a stool", faces=faces, options=options)
        result = VLMAssigner().assign(ctx.with_images(Images(view=view, labels=(front, back))))
    assert (result.parts, result.labels, result.provider, result.model) == (
        ("seat",),
        (5,),
        name,
        "m-1",
    )
    sent = [wire.sent(r) for r in server.requests]
    assert len(sent) == 4 and sent[1].body == sent[2].body  # the 429 was retried as is
    assert [images for _, _, images in sent[0].turns] == [[("image/png", view)]]
    correction = sent[3].turns
    assert [role for role, _, _ in correction] == ["user", wire.assistant_role, "user"]
    assert correction[0][2] == [("image/png", front), ("image/png", back)]
    assert correction[1][1] == "Labels = [9]" and "2, 5" in correction[2][1]
    assert all(s.system == prompts.LABELS_SYSTEM for s in sent[1:])


def test_a_refused_call_leaves_no_key_in_the_run_log(name: str, keyed: str, tmp_path) -> None:
    import numpy as np

    from t2a.models import FaceRegion, LabeledFaces
    from t2a.providers import read_log
    from t2a.reason.context import AssignContext, Images
    from t2a.reason.vlm import VLMAssigner

    region = FaceRegion(
        label=1,
        direction="+z",
        faces=np.array([[0, 0, 0]], dtype=np.int32),
        plane=0.1,
        area=0.01,
        centroid=np.array([0.05, 0.05, 0.1]),
    )
    faces = LabeledFaces(regions=(region,), pitch=0.1, origin=np.zeros(3), grid_shape=(1, 1, 1))
    wire = WIRES[name]
    log = tmp_path / "vlm_log.jsonl"
    with WireServer([Reply(403, wire.error(403, f"key {keyed} is revoked"))]) as server:
        options = {"provider": name, "base_url": wire.base_url(server.url), "log": log}
        ctx = AssignContext(prompt="a box", faces=faces, options=options)
        ctx.with_images(Images(view=png((1, 2, 3)), labels=(png((3, 2, 1)),)))
        with pytest.raises(t2a.ProviderError) as info:
            VLMAssigner().assign(ctx)
    assert keyed not in str(info.value)
    (entry,) = read_log(log)
    assert entry.reply is None and "403" in (entry.error or "")
    assert keyed not in log.read_text()
