"""What every hosted provider shares: options, keys, retries, redaction, image checks.

A hosted provider (`gemini`, `openai`, `anthropic`) subclasses `HostedVLM` and
implements three small methods: make an SDK client, send one request, and say
whether an SDK exception is worth retrying. `HostedVLM.complete` does the rest:
it validates the options, reads the API key from the environment (a missing
key names the variable), retries 429, 5xx, timeouts and dropped connections
with exponential backoff (honouring ``Retry-After``), and makes sure no key
ever appears in an error message.

Conversation convention: ``history`` holds earlier ``(role, text)`` turns, role
``"user"`` or ``"assistant"``, oldest first; the PNG ``images`` belong to the
first user turn of the conversation (the first user turn of ``history``, or
``user`` when there is no history), which is where they were first shown.
"""

from __future__ import annotations

import email.utils
import hashlib
import math
import os
import random
import re
import time
from abc import abstractmethod
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any, ClassVar, TypeVar

from pydantic import ConfigDict, Field

from t2a.errors import ProviderError
from t2a.plugins.backends import VLM

__all__ = [
    "KEY_ENV_VARS",
    "Failure",
    "HostedOptions",
    "HostedVLM",
    "Turn",
    "api_key",
    "call_with_retries",
    "conversation",
    "image_mime",
    "image_sha256",
    "parse_retry_after",
    "redact",
    "status_failure",
    "transport_failure",
]

T = TypeVar("T")

#: Environment variables that hold API keys; their values are scrubbed from every
#: error and log line. Providers add the variables they read (including overrides).
KEY_ENV_VARS: set[str] = {
    "GEMINI_API_KEY",
    "GOOGLE_API_KEY",
    "OPENAI_API_KEY",
    "ANTHROPIC_API_KEY",
}

_SECRET_PATTERNS = (
    re.compile(r"\bsk-[A-Za-z0-9_\-]{8,}"),  # OpenAI and Anthropic style keys
    re.compile(r"\bAIza[0-9A-Za-z_\-]{20,}"),  # Google API keys
    re.compile(r"(?i)\b(bearer\s+)[A-Za-z0-9._\-~+/=]{8,}"),
    re.compile(
        r"(?i)\b((?:x-)?(?:goog-)?api[-_]?key|key|token|authorization)(\s*[=:]\s*)[^\s&\"',;]+"
    ),
)
REDACTED = "[redacted]"

#: Keys at least this long are removed wherever they occur; shorter ones only where
#: they stand alone (not inside a longer run of letters, digits, ``_`` or ``-``), so
#: that a one-letter test key does not eat every "a" of a reply.
SHORT_KEY = 4


def _known_secrets(extra: Iterable[str] = ()) -> list[str]:
    values = [os.environ.get(name, "") for name in KEY_ENV_VARS]
    values.extend(extra)
    # Stripped as `api_key` strips them (what is sent); an empty value is no key.
    # Longest first, so a key that contains another is removed whole.
    return sorted({v.strip() for v in values if v.strip()}, key=len, reverse=True)


def redact(text: str, secrets: Iterable[str] = (), *, patterns: bool = True) -> str:
    """Remove API keys from ``text``.

    Scrubs the given ``secrets`` and the current values of every variable in
    `KEY_ENV_VARS` (a key shorter than `SHORT_KEY` characters only where it is
    a whole token); with ``patterns``, also anything shaped like a key
    (``sk-...``, ``AIza...``, ``Bearer ...``, ``key=...``). Logs and the stored
    model exchanges use ``patterns=False`` so that recorded prompts and replies
    stay exact apart from the keys.
    """
    for secret in _known_secrets(secrets):
        if len(secret) >= SHORT_KEY:
            text = text.replace(secret, REDACTED)
        else:
            token = rf"(?<![A-Za-z0-9_\-]){re.escape(secret)}(?![A-Za-z0-9_\-])"
            text = re.sub(token, REDACTED, text)
    if not patterns:
        return text
    for pattern in _SECRET_PATTERNS:
        if pattern.groups == 0:
            text = pattern.sub(REDACTED, text)
        elif pattern.groups == 1:
            text = pattern.sub(lambda m: m.group(1) + REDACTED, text)
        else:
            text = pattern.sub(lambda m: m.group(1) + m.group(2) + REDACTED, text)
    return text


def api_key(variables: tuple[str, ...], provider: str) -> str:
    """The first non-empty environment variable of ``variables``.

    Raises:
        ProviderError: none is set; the message names the variable(s) to set.
    """
    KEY_ENV_VARS.update(variables)
    for name in variables:
        value = os.environ.get(name, "").strip()
        if value:
            return value
    names = " or ".join(variables)
    raise ProviderError(
        f"the {provider} provider needs an API key: set the environment variable "
        f"{variables[0]} (read from {names}), or name another variable with the "
        f"api_key_env option. Without a key, answer from a recording (provider='replay', "
        f"recording=a run's vlm_log.jsonl) or work offline: the heuristic assigner "
        f"(method='heuristic'), the parametric or file-parts generator."
    )


def parse_retry_after(
    headers: Mapping[str, str] | None, *, now: float | None = None
) -> float | None:
    """Seconds to wait from ``Retry-After`` (seconds or an HTTP date) or ``retry-after-ms``.

    Returns None when the headers say nothing usable.
    """
    if not headers:
        return None
    lower = {str(k).lower(): str(v) for k, v in headers.items()}
    ms = lower.get("retry-after-ms")
    if ms is not None:
        try:
            value = float(ms) / 1000.0
            if math.isfinite(value) and value >= 0:
                return value
        except ValueError:
            pass
    raw = lower.get("retry-after")
    if raw is None:
        return None
    raw = raw.strip()
    try:
        value = float(raw)
        return value if math.isfinite(value) and value >= 0 else None
    except ValueError:
        pass
    try:
        when = email.utils.parsedate_to_datetime(raw)
    except (TypeError, ValueError, IndexError):
        return None
    if when is None:
        return None
    current = time.time() if now is None else now
    return max(0.0, when.timestamp() - current)


@dataclass(frozen=True)
class Failure:
    """What went wrong in one attempt, as a provider classifies an SDK exception.

    Attributes:
        message: what happened, for people (keys are scrubbed before use).
        retryable: True for 429, 5xx, timeouts and dropped connections.
        status: the HTTP status, when there was a response.
        retry_after: seconds the server asked us to wait, if it said.
    """

    message: str
    retryable: bool
    status: int | None = None
    retry_after: float | None = None


class _Retry(Exception):
    def __init__(self, failure: Failure) -> None:
        super().__init__(failure.message)
        self.failure = failure


def call_with_retries(
    attempt: Callable[[], T],
    classify: Callable[[Exception], Failure | None],
    *,
    retries: int,
    backoff: float,
    max_wait: float,
    sleep: Callable[[float], None] = time.sleep,
    describe: str = "the request",
    secrets: Iterable[str] = (),
) -> T:
    """Run ``attempt`` until it succeeds, retrying transient failures.

    Waits ``backoff * 2**n`` seconds (with up to 10 % jitter) before retry
    ``n + 1``, or what ``Retry-After`` asked for when the server said, and at
    most ``max_wait`` seconds at a time.

    Args:
        attempt: makes one call and returns its result.
        classify: maps an exception to a `Failure`, or None for an exception
            that is not the SDK's (it propagates untouched).
        retries: how many times to retry after the first attempt.
        backoff: first wait, seconds.
        max_wait: longest single wait, seconds; a longer ``Retry-After`` fails
            at once instead of hanging.
        sleep: the wait function (tests pass a recorder).
        describe: what is being attempted, for the error message.
        secrets: strings to scrub from error messages (the API key).

    Raises:
        ProviderError: a permanent failure, or a transient one that outlasted
            the retries; the message says which and what to do.
    """
    secrets = tuple(secrets)
    tries = 0
    while True:
        try:
            return attempt()
        except ProviderError:
            raise
        except Exception as exc:
            failure = classify(exc)
            if failure is None:
                raise
        message = redact(failure.message, secrets)
        if not failure.retryable:
            raise ProviderError(f"{describe} failed: {message}") from None
        if tries >= retries:
            raise ProviderError(
                f"{describe} failed after {tries + 1} attempt(s): {message}. The service is "
                f"busy or unreachable; try again later or raise the retries option."
            ) from None
        wait = failure.retry_after
        if wait is None:
            wait = backoff * (2**tries) * (1.0 + 0.1 * random.random())
        elif wait > max_wait:
            raise ProviderError(
                f"{describe} failed: {message}; the server asked to retry after {wait:.0f} s, "
                f"longer than max_wait={max_wait:.0f} s. Try again later or raise max_wait."
            ) from None
        sleep(min(wait, max_wait))
        tries += 1


Turn = tuple[str, str]


def conversation(user: str, history: Iterable[Turn]) -> tuple[list[tuple[str, str]], int]:
    """The whole conversation as ``(role, text)`` turns, and the index of the turn
    that carries the images (the first user turn).

    Raises:
        ProviderError: a role other than "user" or "assistant", or a history
            that does not start with a user turn.
    """
    turns = []
    for item in history:
        if not (isinstance(item, tuple | list) and len(item) == 2):
            raise ProviderError(f"history turns are (role, text) pairs; got {item!r:.80}")
        role, text = item
        if role not in ("user", "assistant"):
            raise ProviderError(f"history roles are 'user' or 'assistant'; got {role!r}")
        turns.append((role, str(text)))
    turns.append(("user", user))
    first_user = next(i for i, (role, _) in enumerate(turns) if role == "user")
    if first_user != 0:
        raise ProviderError("a conversation starts with a user turn; history starts otherwise")
    return turns, first_user


def image_mime(data: bytes) -> str:
    """The MIME type of an image from its first bytes (PNG or JPEG).

    Raises:
        ProviderError: empty or neither PNG nor JPEG.
    """
    if data.startswith(b"\x89PNG\r\n\x1a\n"):
        return "image/png"
    if data.startswith(b"\xff\xd8\xff"):
        return "image/jpeg"
    head = data[:8]
    raise ProviderError(
        f"an image for the model is not a PNG or JPEG (first bytes {head!r}); "
        f"pass the renderer's PNG bytes"
    )


def image_sha256(images: Iterable[bytes]) -> tuple[str, ...]:
    """Hex SHA-256 of each image, as recorded in exchanges and logs."""
    return tuple(hashlib.sha256(data).hexdigest() for data in images)


class HostedOptions(VLM.Options):
    """Options every hosted provider takes.

    Attributes:
        model: the model name; None for the provider's default.
        timeout: per-call timeout, seconds.
        retries: retries after the first attempt on 429, 5xx, timeouts.
        backoff: first backoff wait, seconds (doubles each retry).
        max_wait: longest single wait, seconds, including ``Retry-After``.
        api_key_env: the environment variable to read the key from instead
            of the provider's usual one (the key itself is never an option, so
            it never lands in a run folder).
        base_url: the service's base URL (a proxy, a compatible server, a test).
        temperature: sampling temperature; None for the service's default.
        max_output_tokens: longest reply, tokens; None for the default.
    """

    model_config = ConfigDict(extra="forbid")

    model: str | None = None
    timeout: float = Field(default=180.0, gt=0)
    retries: int = Field(default=4, ge=0, le=20)
    backoff: float = Field(default=2.0, ge=0)
    max_wait: float = Field(default=120.0, ge=0)
    api_key_env: str | None = None
    base_url: str | None = None
    temperature: float | None = Field(default=None, ge=0)
    max_output_tokens: int | None = Field(default=None, gt=0)


class HostedVLM(VLM):
    """A provider behind an HTTP API reached through its official SDK."""

    class Options(HostedOptions):
        """`HostedOptions`."""

    #: Environment variables holding the key, in order of preference.
    key_env: ClassVar[tuple[str, ...]] = ()
    #: Model used when the ``model`` option is not given.
    default_model: ClassVar[str] = ""

    def __init__(self) -> None:
        self.sleep: Callable[[float], None] = time.sleep

    def model_name(self, options: HostedOptions) -> str:
        """The model the options select: the ``model`` option, else `default_model`."""
        return options.model or self.default_model

    def key(self, opts: HostedOptions) -> str | None:
        """The API key for these options (`ProviderError` naming the variable if unset)."""
        variables = (opts.api_key_env,) if opts.api_key_env else self.key_env
        return api_key(variables, self.name)

    def complete(
        self,
        system: str,
        user: str,
        images: tuple[bytes, ...] = (),
        history: tuple[tuple[str, str], ...] = (),
        **options: Any,
    ) -> str:
        """One multimodal call; see the module docstring for the conversation convention."""
        opts = self.parse_options(options)
        turns, image_turn = conversation(user, history)
        pictures = [(image_mime(data), data) for data in images]
        key = self.key(opts)
        client = self.client(key, opts)
        model = self.model_name(opts)

        def attempt() -> str:
            return self.send(client, model, system, turns, image_turn, pictures, opts)

        return call_with_retries(
            attempt,
            self.classify,
            retries=opts.retries,
            backoff=opts.backoff,
            max_wait=opts.max_wait,
            sleep=self.sleep,
            describe=f"the {self.name} call to model {model!r}",
            secrets=(key,) if key else (),
        )

    def import_sdk(self, module: str) -> Any:
        """Import the provider's SDK, or say which extra installs it."""
        import importlib

        try:
            return importlib.import_module(module)
        except ImportError as exc:
            raise ProviderError(
                f"the {self.name} provider needs the {module} package ({exc}); "
                f"install it with: pip install 't2a[{self.extra}]'"
            ) from None

    @abstractmethod
    def client(self, key: str | None, opts: HostedOptions) -> Any:
        """An SDK client with the SDK's own retries off and the per-call timeout set."""

    @abstractmethod
    def send(
        self,
        client: Any,
        model: str,
        system: str,
        turns: list[tuple[str, str]],
        image_turn: int,
        images: list[tuple[str, bytes]],
        opts: HostedOptions,
    ) -> str:
        """Make one request and return the reply text."""

    @abstractmethod
    def classify(self, exc: Exception) -> Failure | None:
        """A `Failure` for an SDK or transport exception; None for anything else."""


def status_failure(
    status: int, message: str, headers: Mapping[str, str] | None, *, provider: str, key_hint: str
) -> Failure:
    """Classify an HTTP error status into a `Failure` with advice."""
    retry_after = parse_retry_after(headers)
    if status == 429 or status == 408 or status >= 500:
        return Failure(f"HTTP {status}: {message}", True, status, retry_after)
    if status in (401, 403):
        return Failure(
            f"HTTP {status}: {message}. The key was refused: check {key_hint}", False, status
        )
    if status == 404:
        return Failure(
            f"HTTP {status}: {message}. Check the model name (model option) and base_url",
            False,
            status,
        )
    return Failure(f"HTTP {status} from {provider}: {message}", False, status)


def transport_failure(exc: Exception) -> Failure | None:
    """A retryable `Failure` for timeouts and dropped connections of httpx2/httpx."""
    for module_name in ("httpx2", "httpx"):
        try:
            module = __import__(module_name)
        except ImportError:
            continue
        if isinstance(exc, module.TimeoutException):
            return Failure(f"timed out ({type(exc).__name__})", True)
        if isinstance(exc, module.TransportError):
            return Failure(f"connection failed ({type(exc).__name__}: {exc})", True)
    return None
