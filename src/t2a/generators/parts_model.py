"""The `parts` generator: a language model writes the object as a part program.

It asks a `vlm` provider (the same ``gemini`` / ``openai`` / ``anthropic`` /
``replay`` backends the `vlm` assigner uses; text only) for a part program
(`t2a.generators.part_program.PartProgram`): the system text carries the
schema, the rules and an example (`t2a.generators.parts_prompt`). The reply
is read, validated and checked (`check_program`: one body, on the ground,
parts thick enough, a plausible size for the kind of object). A program that
cannot be built gets one corrective turn that says exactly what was wrong;
if the second is no better, a `t2a.GeneratorError` names the problems.

Every exchange goes to the ``log`` (a run's ``vlm_log.jsonl``, keys never
written), so ``provider="replay"`` with ``recording=`` that log repeats the
run offline, bit for bit; the checked program goes to ``record`` (a run's
``parts.json``), which a person can edit and build with ``file-parts``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from t2a.errors import GeneratorError
from t2a.generators import parts_prompt
from t2a.generators.part_program import (
    PartProgram,
    build_program,
    check_program,
    save_program,
)
from t2a.models import Mesh
from t2a.plugins.backends import Generator
from t2a.providers.base import redact
from t2a.providers.session import Problem, Unanswered, open_session

__all__ = ["PartsGenerator"]


class PartsGenerator(Generator):
    """A language model writes a part program; t2a checks and builds it."""

    name = "parts"
    description = (
        "a language model writes the object as a part program (option provider=, "
        "default gemini; needs its key, or provider=replay)"
    )

    class Options(BaseModel):
        """Options of the parts generator; unknown ones go to the provider
        (``base_url``, ``timeout``, ``retries``, ``api_key_env``, ``recording``...)."""

        model_config = ConfigDict(extra="allow")

        provider: str = Field("gemini", description="the vlm backend to ask")
        model: str | None = Field(None, description="model name; None for the provider's")
        log: Path | None = Field(None, description="vlm_log.jsonl to append every exchange to")
        record: Path | None = Field(None, description="where to write the checked program")
        corrections: int = Field(1, ge=0, le=3, description="corrective turns")
        sections: int = Field(32, ge=6, le=256, description="segments around round parts")

    def generate(self, prompt: str, *, seed: int = 0, **options: Any) -> Mesh:
        """Ask for, check and build the part program of ``prompt``.

        ``seed`` is not sent (the hosted APIs do not all honour one); a rerun
        that must be exact replays the log.

        Raises:
            GeneratorError: no usable program after the corrective turns.
            ProviderError: the provider failed (no key, refused, unreachable).
        """
        opts = self.parse_options(options)
        session = open_session(
            opts.provider,
            opts.model,
            opts.model_extra or {},
            corrections=opts.corrections,
            log=opts.log,
        )

        def answer(reply: str) -> tuple[PartProgram | None, Problem | None]:
            program, unreadable = parts_prompt.read_program(reply)
            if program is None:
                why = unreadable or "the reply could not be read."
                return None, Problem(why[:1].upper() + why[1:])
            if not program.object:
                program = program.model_copy(update={"object": prompt})
            problems = check_program(program, sections=opts.sections)
            return (None, Problem(" ".join(problems))) if problems else (program, None)

        try:
            program = session.ask(
                parts_prompt.TASK,
                parts_prompt.system_text(),
                parts_prompt.user_text(prompt),
                (),
                answer,
                lambda problem: parts_prompt.correction(problem.text),
            )
        except Unanswered as failed:
            what = f"the {session.provider} model {session.model or '(default)'}"
            raise GeneratorError(
                f"{what} wrote no part program that can be built for {prompt!r}, after "
                f"{len(failed.replies) - 1} corrective turn(s): {redact(failed.problem.text)} "
                f"Try again, another model (model=...), or write the program yourself and "
                f"build it with the file-parts generator (see docs/generators.md)."
            ) from None
        if opts.record is not None:
            save_program(program, opts.record)
        return build_program(program, sections=opts.sections, source=self.name)
