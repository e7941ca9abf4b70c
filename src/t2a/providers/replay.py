"""`replay`: answers from a recorded ``vlm_log.jsonl``, so a run repeats exactly offline.

A call is answered with the reply of the first recorded entry whose system
text, user text, earlier turns and image hashes all equal the call's (image
hashes can be ignored with ``match_images=False`` when only the renderer
changed). A call that was never recorded is an error that says what differs.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from pydantic import ConfigDict

from t2a.errors import ProviderError
from t2a.plugins.backends import VLM
from t2a.providers.base import conversation, image_sha256
from t2a.providers.log import LogEntry, read_log

__all__ = ["ReplayVLM"]


class ReplayOptions(VLM.Options):
    """Options of `ReplayVLM`.

    Attributes:
        recording: path of the ``vlm_log.jsonl`` to answer from (required).
        model: if given, answer only from entries recorded with this model.
        match_images: require the image hashes to match too.
    """

    model_config = ConfigDict(extra="forbid")

    recording: Path | None = None
    model: str | None = None
    match_images: bool = True


class ReplayVLM(VLM):
    """Answers from a recorded log; no network, no key."""

    name = "replay"
    description = "answers from a recorded vlm_log.jsonl (option recording=...): offline, exact"

    class Options(ReplayOptions):
        """`ReplayOptions`."""

    def __init__(self) -> None:
        self._cache: dict[Path, tuple[float, int, list[LogEntry]]] = {}

    def entries(self, path: Path) -> list[LogEntry]:
        """The entries of ``path``, re-read when the file changed."""
        path = path.resolve()
        try:
            stat = os.stat(path)
        except FileNotFoundError:
            raise ProviderError(
                f"no VLM log at {path}; pass recording= the vlm_log.jsonl of an earlier run"
            ) from None
        cached = self._cache.get(path)
        if cached is not None and cached[:2] == (stat.st_mtime, stat.st_size):
            return cached[2]
        entries = read_log(path)
        self._cache[path] = (stat.st_mtime, stat.st_size, entries)
        return entries

    def complete(
        self,
        system: str,
        user: str,
        images: tuple[bytes, ...] = (),
        history: tuple[tuple[str, str], ...] = (),
        **options: Any,
    ) -> str:
        """The recorded reply to exactly this call."""
        opts = self.parse_options(options)
        if opts.recording is None:
            raise ProviderError(
                "the replay provider needs recording= the path of a vlm_log.jsonl "
                "(a run folder's vlm_log.jsonl)"
            )
        turns, _ = conversation(user, history)
        wanted_history = tuple(turns[:-1])
        hashes = image_sha256(images)
        entries = [e for e in self.entries(opts.recording) if e.reply is not None]
        if opts.model is not None:
            entries = [e for e in entries if e.model == opts.model]
        for entry in entries:
            if (
                entry.system == system
                and entry.user == user
                and tuple(tuple(t) for t in entry.history) == wanted_history
                and (not opts.match_images or entry.image_sha256 == hashes)
            ):
                assert entry.reply is not None
                return entry.reply
        raise ProviderError(
            self._miss(
                opts.recording, entries, system, user, hashes, wanted_history, opts.match_images
            )
        )

    @staticmethod
    def _miss(
        path: Path,
        entries: list[LogEntry],
        system: str,
        user: str,
        hashes: tuple[str, ...],
        history: tuple[tuple[str, str], ...],
        match_images: bool,
    ) -> str:
        head = f"the recording {path} has no reply to this call (user text {user[:120]!r})"
        same_text = [e for e in entries if e.system == system and e.user == user]
        if not entries:
            why = "it holds no replies"
        elif not same_text:
            why = "no recorded call has this system and user text: the prompt or request differs"
        elif not any(tuple(tuple(t) for t in e.history) == history for e in same_text):
            why = "the text was recorded, but with other earlier turns"
        elif match_images and not any(e.image_sha256 == hashes for e in same_text):
            why = (
                "the text was recorded with other images; pass match_images=False if "
                "only the rendering changed"
            )
        else:  # pragma: no cover - every differing field is named above
            why = "the recorded call differs"
        return f"{head}: {why}. Replay needs the same prompt, request and images as the recording."
