"""The object table's built things: beds, cabinets, stairs, ladders, houses, towers...

What the offline heuristic knows about objects that are built rather than
furnished, in the same form as the everyday objects of
`t2a.reason.heuristic.objects` (which merges `BUILT` into its public
`OBJECTS`). This is the heuristic's own knowledge, in its own words: it never
reads the generator's categories or part names. Each part names a finder of
`t2a.reason.heuristic.locate.FINDERS` (those of built things are in
`t2a.reason.heuristic.locate_more`).
"""

from __future__ import annotations

from t2a.reason.heuristic.parts import ObjectFunction
from t2a.reason.heuristic.parts import part as _p

__all__ = ["BUILT"]

_ENCLOSE = "the walls enclose the inside and keep the weather out: they need closed faces"
_RIM = _p("rim", "rim", False, "the rim is the top edge of the walls", "top")

#: The built things the heuristic knows, each with its parts.
BUILT: tuple[ObjectFunction, ...] = (
    ObjectFunction(
        "bed",
        (
            "bed",
            "bunk bed",
            "bunkbed",
            "bunk",
            "loft bed",
            "crib",
            "cot",
            "cradle",
            "single bed",
            "double bed",
            "twin bed",
            "queen bed",
            "king bed",
            "queen size bed",
            "king size bed",
            "daybed",
            "day bed",
            "bedstead",
            "bed frame",
            "dog bed",
        ),
        "a raised surface to lie and sleep on",
        (
            _p(
                "mattress",
                "beds",
                True,
                "the mattress is where one lies: every bunk's needs a closed flat surface",
                "top",
                stacked=True,
            ),
            _p(
                "headboard",
                "headboard",
                True,
                "the headboard's face toward the mattress is what one leans on, sitting up",
                "backrest",
                "back",
            ),
            _p("frame", "legs", False, "the frame and legs carry the mattress", "leg", "rail"),
        ),
        ("sleep", "sleeping", "nap"),
    ),
    ObjectFunction(
        "cabinet",
        (
            "cabinet",
            "cupboard",
            "wardrobe",
            "armoire",
            "closet",
            "dresser",
            "chest of drawer",
            "drawer unit",
            "drawer chest",
            "tallboy",
            "highboy",
            "lowboy",
            "sideboard",
            "buffet",
            "credenza",
            "hutch",
            "locker",
            "pantry",
            "filing cabinet",
            "file cabinet",
            "kitchen cabinet",
            "kitchen island",
            "island",
            "kitchen counter",
        ),
        "a closed case that stores things behind doors or in drawers, with a top to work on",
        (
            _p("top", "top", True, "the top is a work or display surface that things are put on"),
            _p(
                "door",
                "front",
                True,
                "the doors and drawer fronts close the case and are what is opened: "
                "they need closed faces",
            ),
            _p(
                "shelf",
                "inner_boards",
                True,
                "the boards inside hold things when the front is open to reach them",
                "bottom",
                stacked=True,
            ),
            _p("side", "sides", False, "the sides only hold the case up", "wall"),
            _p("back", "back_panel", False, "the back closes the case against a wall"),
        ),
        ("clothe", "hang clothe", "store clothe"),
    ),
    ObjectFunction(
        "staircase",
        ("stair", "staircase", "stairway", "stairwell", "step", "flight of stair", "stoop"),
        "steps to walk up and down",
        (
            _p(
                "tread",
                "treads",
                True,
                "each tread is where a foot goes: every step's top needs a closed flat surface",
                "top",
                stacked=True,
            ),
            _p("riser", "risers", False, "the risers only lift one tread above the next"),
            _p("side", "outer_walls", False, "the sides close the flight off", "wall"),
        ),
        ("walk up", "go upstairs"),
    ),
    ObjectFunction(
        "ladder",
        ("ladder", "step ladder", "stepladder", "rope ladder", "library ladder"),
        "rungs between rails to climb on",
        (
            _p(
                "rung",
                "rungs",
                True,
                "each rung's top is where a foot goes and needs a closed flat surface",
                stacked=True,
            ),
            _p("rail", "rails", False, "the rails only hold the rungs up", "side", "leg"),
        ),
        ("climb",),
    ),
    ObjectFunction(
        "pyramid",
        ("pyramid", "step pyramid", "ziggurat"),
        "stacked tiers, each smaller than the one below",
        (
            _p(
                "step",
                "terraces",
                True,
                "each tier's top is the step it shows and is seen from above: closed flat surfaces",
                "tread",
                "shelf",
                "top",
                stacked=True,
            ),
            _p("side", "outer_walls", False, "the tiers' sides are the cubes' own faces", "wall"),
        ),
    ),
    ObjectFunction(
        "house",
        (
            "house",
            "cottage",
            "cabin",
            "log cabin",
            "hut",
            "shed",
            "garden shed",
            "tool shed",
            "barn",
            "bungalow",
            "chalet",
            "playhouse",
            "dollhouse",
            "doll house",
            "treehouse",
            "dog house",
            "doghouse",
            "kennel",
            "birdhouse",
            "bird house",
            "nest box",
            "nesting box",
            "bird box",
        ),
        "walls under a roof that shelter what is inside",
        (
            _p("roof", "roof", True, "the roof sheds rain and needs a closed surface", "top"),
            _p("outer wall", "house_walls", True, _ENCLOSE, "wall", "side"),
            _p(
                "floor",
                "inner_bottom",
                False,
                "the floor inside is walled in, mostly out of the robot's reach",
                "bottom",
            ),
        ),
        ("shelter", "live in"),
    ),
    ObjectFunction(
        "well",
        ("wishing well", "water well", "stone well", "garden well"),
        "a round wall around a shaft, often under a small roof",
        (
            _p("roof", "roof", True, "the roof sheds rain and needs a closed surface", "top"),
            _p("outer wall", "below_roof", True, "the wall closes the shaft off", "wall", "side"),
        ),
    ),
    ObjectFunction(
        "windmill",
        ("windmill", "wind mill"),
        "a tower of walls under a roof that carries sails",
        (
            _p("roof", "roof", True, "the roof sheds rain and needs a closed surface", "top"),
            _p("outer wall", "house_walls", True, _ENCLOSE, "wall", "side"),
        ),
    ),
    ObjectFunction(
        "tower",
        (
            "tower",
            "turret",
            "lighthouse",
            "light house",
            "watchtower",
            "bell tower",
            "clock tower",
            "minaret",
        ),
        "a tall structure with a platform on top",
        (
            _p("outer wall", "outer_walls", True, _ENCLOSE, "wall", "side"),
            _p("top", "top", True, "the platform on top is what one stands on to look out", "deck"),
            _p("battlement", "rim", False, "the battlements are a narrow edge around the top"),
        ),
    ),
    ObjectFunction(
        "castle",
        (
            "castle",
            "fort",
            "fortress",
            "citadel",
            "stronghold",
            "chateau",
            "sand castle",
            "sandcastle",
        ),
        "walls and towers that close a courtyard off",
        (
            _p("outer wall", "outer_walls", True, _ENCLOSE, "wall", "side"),
            _p("top", "top", True, "the tops of the walls and towers are walked on", "deck"),
            _p("battlement", "rim", False, "the battlements are a narrow edge around the top"),
        ),
    ),
    ObjectFunction(
        "arch",
        ("arch", "archway", "gateway", "triumphal arch"),
        "a span over an opening to pass through",
        (
            # Its only broad flat surface; the inside of the opening faces down or in.
            _p(
                "lintel",
                "top",
                True,
                "the lintel's top is the arch's one broad flat surface: it closes the span "
                "from above and is what a load on the arch bears on",
                "top",
            ),
            _p("pillar", "pillars", False, "the pillars only carry the lintel", "leg", "side"),
        ),
    ),
    ObjectFunction(
        "fence",
        (
            "fence",
            "picket fence",
            "garden fence",
            "rail fence",
            "palisade",
            "fence panel",
            "fencing",
            "railing",
            "gate",
            "garden gate",
            "handrail",
            "balustrade",
        ),
        "a line of boards between posts that closes an area off",
        (
            _p(
                "slat",
                "broad_faces",
                True,
                "the boards' faces on both sides of the line close it off and face out",
                "wall",
                "side",
            ),
            _p("post", "pillars", False, "the posts only hold the boards up", "leg", "pole"),
        ),
    ),
    ObjectFunction(
        "bridge",
        ("bridge", "footbridge", "foot bridge", "walkway", "overpass", "viaduct", "aqueduct"),
        "a deck that spans a gap to walk across",
        (
            _p(
                "deck", "deck", True, "the deck is walked on and needs a closed flat surface", "top"
            ),
            _p("pillar", "pillars", False, "the piers only carry the deck", "leg", "base"),
            _p("rail", "rim", False, "the railings are narrow edges along the deck"),
        ),
        ("cross",),
    ),
    ObjectFunction(
        "pedestal",
        (
            "pedestal",
            "podium",
            "plinth",
            "column",
            "pillar",
            "display stand",
            "statue base",
            "lectern",
            "rostrum",
            "pulpit",
        ),
        "a raised block that shows off what stands on it",
        (
            _p("top", "top", True, "the top is what things are displayed or stood on"),
            _p("side", "outer_walls", False, "the sides only raise the top", "wall", "base"),
        ),
    ),
    ObjectFunction(
        "sign",
        (
            "sign",
            "signpost",
            "sign post",
            "signboard",
            "billboard",
            "notice board",
            "noticeboard",
            "fingerpost",
            "road sign",
            "placard",
        ),
        "a board that shows a message",
        (
            _p("face", "broad_faces", True, "the sign's faces carry the message", "display"),
            _p("post", "pillars", False, "the post only holds the board up", "leg", "pole"),
        ),
    ),
    ObjectFunction(
        "letter",
        ("letter", "block letter", "block number", "digit", "numeral", "initial", "monogram"),
        "a block letter or digit, read from its faces",
        (
            _p("face", "broad_faces", True, "the letter is read from its faces", "display"),
            _p("top", "top", False, "the top edges of the strokes", "rim"),
        ),
    ),
    ObjectFunction(
        "tray",
        ("tray", "serving tray", "platter", "tea tray"),
        "a flat open container to carry things on",
        (
            _p("bottom", "floor_or_deck", True, "the bottom carries what is on the tray", "base"),
            _p("wall", "outer_walls", True, "the low walls keep things from sliding off", "side"),
            _RIM,
        ),
        ("carry thing",),
    ),
    ObjectFunction(
        "boat",
        (
            "boat",
            "ship",
            "rowboat",
            "sailboat",
            "yacht",
            "dinghy",
            "canoe",
            "kayak",
            "ferry",
            "tugboat",
            "steamboat",
            "steamship",
            "houseboat",
            "toy boat",
            "raft",
        ),
        "a hull that floats and carries a load",
        (
            _p("hull", "outer_walls", True, "the hull keeps the water out", "wall", "side"),
            _p(
                "deck", "floor_or_deck", True, "the deck or floor inside carries the load", "bottom"
            ),
            _RIM,
        ),
        ("sail", "float"),
    ),
    ObjectFunction(
        "vehicle",
        (
            "vehicle",
            "toy vehicle",
            "car",
            "toy car",
            "automobile",
            "taxi",
            "truck",
            "pickup truck",
            "fire engine",
            "lorry",
            "van",
            "bus",
            "minibus",
            "train",
            "locomotive",
            "steam engine",
            "tractor",
            "jeep",
        ),
        "a toy vehicle: a body with a roof on wheels",
        (
            _p("roof", "top", True, "the roof closes the body from above", "top"),
            _p("body", "outer_walls", True, "the body's sides are its shell", "wall", "side"),
        ),
        ("drive",),
    ),
    ObjectFunction(
        "rocket",
        ("rocket", "space rocket", "toy rocket", "rocket ship", "rocketship"),
        "a tall body with a nose and fins",
        (
            _p(
                "body", "outer_walls", True, "the body is the rocket's closed shell", "wall", "side"
            ),
            _p("nose", "top", False, "the nose is a narrow tip", "top"),
        ),
    ),
    ObjectFunction(
        "snowman",
        ("snowman", "snowmen", "snow man", "snowwoman", "snow woman"),
        "stacked round bodies with a face",
        (
            _p("body", "outer_walls", True, "the round bodies are what is seen", "wall", "side"),
            _p("top", "top", False, "the top of the head", "top"),
        ),
    ),
)
