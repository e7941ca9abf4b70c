"""The VLM log (vlm_log.jsonl), the replay provider, and the shared provider helpers."""

from __future__ import annotations

import io
import json
from datetime import datetime, timedelta, timezone
from email.utils import format_datetime

import pytest
from PIL import Image

import t2a
from t2a.providers import (
    LogEntry,
    ReplayVLM,
    VLMLog,
    call_with_retries,
    image_sha256,
    parse_retry_after,
    read_log,
    redact,
)
from t2a.providers.base import Failure


def png(color: tuple[int, int, int]) -> bytes:
    out = io.BytesIO()
    Image.new("RGB", (3, 3), color).save(out, format="PNG")
    return out.getvalue()


RED, BLUE = png((255, 0, 0)), png((0, 0, 255))


def entry(user: str, reply: str | None, *, images=(RED,), history=(), model="m1", **kw) -> LogEntry:
    return LogEntry(
        provider="gemini",
        model=model,
        system="SYS",
        user=user,
        history=history,
        image_sha256=image_sha256(images),
        reply=reply,
        **kw,
    )


def test_log_round_trips_every_field(tmp_path) -> None:
    log = VLMLog(tmp_path / "run" / "vlm_log.jsonl")
    first = entry("q1", "Parts = [seat]", task="parts", seconds=1.5)
    second = entry("fix it", None, history=(("user", "q1"), ("assistant", "??")), error="boom")
    log.append(first)
    log.append(second)
    assert read_log(log.path) == [first, second]
    assert list(log) == [first, second]
    lines = log.path.read_text().splitlines()
    assert len(lines) == 2 and all(json.loads(line)["system"] == "SYS" for line in lines)


def test_log_never_holds_a_key(tmp_path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("OPENAI_API_KEY", "sk-live-abcdefghijklmnop")
    log = VLMLog(tmp_path / "vlm_log.jsonl")
    log.append(entry("q", "reply", error="401 for key sk-live-abcdefghijklmnop"))
    text = log.path.read_text()
    assert "sk-live-abcdefghijklmnop" not in text and "[redacted]" in text


def test_a_damaged_log_names_the_line(tmp_path) -> None:
    path = tmp_path / "vlm_log.jsonl"
    VLMLog(path).append(entry("q", "r"))
    with open(path, "a") as handle:
        handle.write('{"provider": "gemini", "sys')
    with pytest.raises(t2a.ProviderError, match="line 2"):
        read_log(path)
    with pytest.raises(t2a.ProviderError, match="no VLM log"):
        read_log(tmp_path / "missing.jsonl")


def test_replay_answers_exactly_the_recorded_call(tmp_path) -> None:
    path = tmp_path / "vlm_log.jsonl"
    log = VLMLog(path)
    log.append(entry("q1", None, error="timed out"))  # failed calls are never replayed
    log.append(entry("q1", "Parts = [seat]"))
    log.append(entry("fix", "Labels = [2]", history=(("user", "q1"), ("assistant", "x"))))
    log.append(entry("q1", "Parts = [lid]", images=(BLUE,), model="m2"))
    replay = ReplayVLM()
    assert replay.complete("SYS", "q1", (RED,), recording=path) == "Parts = [seat]"
    assert replay.complete("SYS", "q1", (BLUE,), recording=path) == "Parts = [lid]"
    assert replay.complete("SYS", "q1", (BLUE,), recording=path, model="m2") == "Parts = [lid]"
    history = (("user", "q1"), ("assistant", "x"))
    assert replay.complete("SYS", "fix", (RED,), history, recording=path) == "Labels = [2]"


def test_replay_says_why_a_call_was_not_recorded(tmp_path) -> None:
    path = tmp_path / "vlm_log.jsonl"
    VLMLog(path).append(entry("q1", "Parts = [seat]"))
    replay = ReplayVLM()
    with pytest.raises(t2a.ProviderError, match="prompt or request differs"):
        replay.complete("SYS", "another prompt", (RED,), recording=path)
    with pytest.raises(t2a.ProviderError, match="match_images=False"):
        replay.complete("SYS", "q1", (BLUE,), recording=path)
    assert replay.complete("SYS", "q1", (BLUE,), recording=path, match_images=False)
    with pytest.raises(t2a.ProviderError, match="other earlier turns"):
        replay.complete("SYS", "q1", (RED,), (("user", "a"), ("assistant", "b")), recording=path)
    with pytest.raises(t2a.ProviderError, match="recording="):
        replay.complete("SYS", "q1", (RED,))


def test_replay_sees_entries_appended_later(tmp_path) -> None:
    path = tmp_path / "vlm_log.jsonl"
    log = VLMLog(path)
    log.append(entry("q1", "one"))
    replay = ReplayVLM()
    assert replay.complete("SYS", "q1", (RED,), recording=path) == "one"
    log.append(entry("q2", "two, a longer reply"))
    assert replay.complete("SYS", "q2", (RED,), recording=path) == "two, a longer reply"


def test_retry_after_in_seconds_milliseconds_and_dates() -> None:
    assert parse_retry_after({"Retry-After": "12"}) == 12.0
    assert parse_retry_after({"retry-after-ms": "1500", "retry-after": "9"}) == 1.5
    now = datetime(2026, 1, 1, tzinfo=timezone.utc)
    date = format_datetime(now + timedelta(seconds=30), usegmt=True)
    assert parse_retry_after({"Retry-After": date}, now=now.timestamp()) == pytest.approx(30)
    assert parse_retry_after({"Retry-After": "soon"}) is None
    assert parse_retry_after({"Retry-After": "-4"}) is None
    assert parse_retry_after(None) is None


def test_redact_removes_key_shapes_and_known_values(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ANTHROPIC_API_KEY", "plain-secret-value")
    text = (
        "url?key=AIzaSyA-0123456789abcdefghijkl&alt=json Bearer abc.def.ghi-123 "
        "sk-proj-1234567890 plain-secret-value"
    )
    cleaned = redact(text)
    for secret in ("AIzaSyA", "abc.def.ghi-123", "sk-proj-1234567890", "plain-secret-value"):
        assert secret not in cleaned
    assert "alt=json" in cleaned
    assert redact("key: keep me", patterns=False) == "key: keep me"


def test_call_with_retries_leaves_foreign_errors_alone() -> None:
    def boom() -> str:
        raise KeyError("not an SDK error")

    with pytest.raises(KeyError):
        call_with_retries(boom, lambda exc: None, retries=3, backoff=0, max_wait=1)

    calls = []

    def flaky() -> str:
        calls.append(1)
        if len(calls) < 3:
            raise RuntimeError("transient")
        return "done"

    waits: list[float] = []
    result = call_with_retries(
        flaky,
        lambda exc: Failure(str(exc), True),
        retries=5,
        backoff=0.25,
        max_wait=0.3,
        sleep=waits.append,
    )
    assert result == "done" and len(waits) == 2 and waits[1] == 0.3  # capped at max_wait


def test_a_missing_sdk_names_the_extra_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    from t2a.providers import OpenAIVLM

    monkeypatch.setenv("OPENAI_API_KEY", "sk-test-0123456789")
    monkeypatch.setitem(sys.modules, "openai", None)  # importing it now fails
    with pytest.raises(t2a.ProviderError, match=r"pip install 't2a\[openai\]'"):
        OpenAIVLM().complete("s", "u")
