"""What the `parts` generator says to a language model, and how it reads the reply.

The system text explains the frame and the rules, carries the JSON schema of
`t2a.generators.part_program.PartProgram` and one worked example (the chair
of `t2a.generators.part_examples`); the user text is the request. A reply is
read as the first JSON object in it (a fenced code block or bare), then
validated against the schema; `correction` is the follow-up turn that says
what was wrong.
"""

from __future__ import annotations

import json
import re
from typing import Any

from pydantic import ValidationError

from t2a.errors import validation_summary
from t2a.generators.part_program import (
    CONTACT_TOLERANCE,
    MAX_SOLIDS,
    MIN_THICKNESS,
    PartProgram,
    part_program_schema,
)

__all__ = ["TASK", "correction", "read_program", "system_text", "user_text"]

#: The task name of a part-program exchange in the ``vlm_log.jsonl``.
TASK = "program"

_FENCE = re.compile(r"```(?:json|JSON)?\s*(.*?)```", re.DOTALL)


def system_text() -> str:
    """The system prompt: frame, rules, schema and an example; the same for every request."""
    from t2a.generators.part_examples import CHAIR

    schema = json.dumps(part_program_schema(), separators=(",", ":"))
    example = json.dumps(CHAIR, separators=(",", ":"))
    return (
        "You design physical objects as part programs: a JSON document that lists the "
        "object's parts, each one primitive shape (box, prism, cylinder or tube, frustum, "
        "sphere, torus segment) with its real size, where its centre is and how it is "
        "turned. A robot will build the object from 10 cm cubes, so give the parts their "
        "real sizes.\n"
        "Frame: metres; z is up; x runs across the object's width, y along its depth, "
        "and its front faces -y. The object stands on the ground, z = 0: its lowest "
        "point is at z = 0 and nothing hangs below it.\n"
        "Rules:\n"
        "- Every part touches or overlaps another part, so that the object is one body "
        f"(a gap of more than {CONTACT_TOLERANCE * 1000:g} mm leaves a part floating).\n"
        "- Real, plausible sizes for the object (a mug is about 0.1 m tall, a chair "
        "seat about 0.45 m up, a dog house about 1 m long).\n"
        f"- No part thinner than {MIN_THICKNESS * 1000:g} mm.\n"
        "- Name each part by what it is for (seat, leg, backrest, roof, wall, door, "
        "shelf, top, handle...). Use repeat for copies (legs at the corners: a grid; "
        f"evenly spaced shelves: a row); at most {MAX_SOLIDS} solids in all.\n"
        "Reply with the part program only: one JSON object that follows this JSON "
        f"schema:\n{schema}\n"
        f"Example, a chair:\n{example}"
    )


def user_text(request: str) -> str:
    """The user turn: the request as the person wrote it."""
    return f"Write the part program for this request: {request}"


def correction(problems: str) -> str:
    """The corrective turn after a program that could not be read or built."""
    return (
        f"Your part program cannot be built: {problems} Reply again with the whole "
        f"corrected part program, as one JSON object only."
    )


def read_program(reply: str) -> tuple[PartProgram | None, str | None]:
    """The part program in a reply, or why there is none (one sentence or more).

    The JSON is the first fenced code block when there is one, else the text
    from the first ``{`` to the last ``}``.
    """
    fenced = _FENCE.search(reply)
    text = fenced.group(1) if fenced else reply
    start, end = text.find("{"), text.rfind("}")
    if start < 0 or end <= start:
        return None, "the reply holds no JSON object."
    try:
        data: Any = json.loads(text[start : end + 1])
    except json.JSONDecodeError as exc:
        return None, f"the reply's JSON does not parse ({exc.msg} at character {exc.pos})."
    try:
        return PartProgram.model_validate(data), None
    except ValidationError as exc:
        return None, f"it does not follow the schema: {validation_summary(exc, what='program')}."
