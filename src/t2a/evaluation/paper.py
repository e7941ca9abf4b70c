"""The numbers the paper reports, for checking t2a's statistics against them.

Table 1 gives, per method and object, how many of the 32 participants selected
it; the appendix table gives the discordant counts (b, c) of each pairwise
McNemar test. The two tables are not exactly consistent: b - c should equal the
difference of the two methods' totals, and it is off by one for VLM vs Rule
(56 - 7 = 49, totals 145 - 95 = 50) and Rule vs Random (94 - 2 = 92, totals
95 - 4 = 91). So no single raw CSV reproduces both; t2a reproduces each table
from its own numbers and reports the mismatch rather than bending either.
"""

from __future__ import annotations

__all__ = ["DISCORDANT", "PAPER_BUILDS", "PARTICIPANTS", "TABLE1_COUNTS"]

PARTICIPANTS = 32

#: Table 1: participants (of 32) selecting each method, per object.
TABLE1_COUNTS: dict[str, dict[str, int]] = {
    "VLM": {"chair": 31, "table": 32, "lamp": 26, "shelf": 32, "trash can": 24},
    "Rule": {"chair": 6, "table": 32, "lamp": 11, "shelf": 32, "trash can": 14},
    "Random": {"chair": 0, "table": 0, "lamp": 0, "shelf": 2, "trash can": 2},
}

#: Appendix table: (method A, method B) -> (b, c) discordant counts.
DISCORDANT: dict[tuple[str, str], tuple[int, int]] = {
    ("VLM", "Rule"): (56, 7),
    ("VLM", "Random"): (143, 2),
    ("Rule", "Random"): (94, 2),
}

#: The objects the paper builds, as a user would ask for them: the five of the user
#: study (Table 1) and the appendix's bowl and round coffee table. Name ->
#: (prompt, the paper's feedback or None).
PAPER_BUILDS: dict[str, tuple[str, str | None]] = {
    "chair": ("Make me a chair", None),
    "table": ("a table", None),
    "lamp": ("Assemble a lamp", "Put panels on the lampshade"),
    "shelf": ("Build a shelf with two tiers", None),
    "trash can": ("a trash can", None),
    "bowl": ("A wide bowl", "Panels only for the bottom"),
    "round coffee table": ("I want a round coffee table", None),
}
