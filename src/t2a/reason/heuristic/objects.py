"""The built-in table of object functions: what each everyday object's parts are for.

This is what the offline heuristic knows instead of a model's world knowledge:
for each everyday object, which of its parts need a panel (a flat surface)
and why, which parts do not, and the words people use for the object and its
parts. Each part names a *finder*: the geometric rule in `t2a.reason.heuristic.locate`
that finds the part on labeled faces without reading any part name.
`t2a.reason.heuristic.recognize` finds the object a prompt asks for.
`OBJECTS` is the one public table: the everyday objects here and the built
things (beds, cabinets, stairs, houses...) of `t2a.reason.heuristic.objects_built`.
"""

from __future__ import annotations

from t2a.reason.heuristic.objects_built import BUILT
from t2a.reason.heuristic.parts import ObjectFunction, PartFunction
from t2a.reason.heuristic.parts import part as _p

__all__ = [
    "GENERIC",
    "OBJECTS",
    "PART_WORDS",
    "ObjectFunction",
    "PartFunction",
    "known_objects",
]


_LEGS = "legs carry the load to the floor; they are structure, and a panel on them serves no use"

#: The parts every open vessel has besides its walls and bottom: no panels by default.
_VESSEL_EDGES = (
    _p(
        "inner wall",
        "inner_walls",
        False,
        "the inner walls face the contents; the outer walls already close the vessel",
    ),
    _p("rim", "rim", False, "the rim is the top edge of the walls", "top"),
)

#: Canonical part word -> the words and phrases (lower case, singular) that mean it.
PART_WORDS: dict[str, tuple[str, ...]] = {
    "seat": ("seat", "seating", "seating surface", "sitting surface", "sitting area", "cushion"),
    "backrest": (
        "backrest",
        "back rest",
        "chair back",
        "seat back",
        "back support",
        "backboard",
        "lean",
    ),
    "back": ("back", "rear"),
    "armrest": ("armrest", "arm rest", "arm", "armrest top", "elbow rest"),
    "leg": ("leg", "feet", "stretcher", "support leg"),
    "top": (
        "top",
        "tabletop",
        "table top",
        "desktop",
        "desk top",
        "worktop",
        "work surface",
        "top surface",
        "countertop",
        "surface",
        "tablet",
    ),
    "apron": ("apron", "skirt", "apron rail", "table rail", "frieze", "rail under the top"),
    "shade": ("shade", "lampshade", "lamp shade", "hood", "diffuser", "light shade"),
    "pole": ("pole", "stem", "rod", "post", "shaft", "neck", "column", "upright"),
    "base": ("base", "foot", "pedestal", "stand", "plinth", "footing"),
    "shelf": (
        "shelf",
        "shelf board",
        "board",
        "tier",
        "level",
        "layer",
        "shelving",
        "compartment",
        "storey",
        "story",
    ),
    "side": ("side", "side panel", "end panel", "upright side"),
    "wall": ("wall", "outside", "exterior", "outer wall", "outer surface", "outer side", "body"),
    "inner wall": (
        "inner wall",
        "inside wall",
        "interior wall",
        "inside",
        "interior",
        "inner side",
        "inside face",
        "inner face",
        "inner surface",
        "inside surface",
    ),
    "bottom": ("bottom", "floor", "inner bottom", "inside bottom", "base plate", "underneath"),
    "rim": ("rim", "edge", "lip", "brim", "top edge"),
    "lid": ("lid", "cap"),
    "mattress": ("mattress", "bed surface", "sleeping surface", "lying surface", "bunk", "berth"),
    "headboard": ("headboard", "head board", "bedhead", "head end"),
    "frame": ("frame", "bed frame", "carcass"),
    "door": ("door", "cabinet door", "cupboard door", "drawer", "drawer front"),
    "tread": ("tread", "step", "stair", "stair tread", "footstep", "landing"),
    "riser": ("riser", "stair riser", "kick plate"),
    "rung": ("rung", "ladder rung", "foot rung"),
    "rail": (
        "rail",
        "stile",
        "side rail",
        "ladder rail",
        "handrail",
        "hand rail",
        "railing",
        "banister",
        "balustrade",
        "guardrail",
    ),
    "roof": ("roof", "rooftop", "roof top", "gable", "roofing", "ridge"),
    "deck": ("deck", "walkway", "roadway", "boardwalk", "platform", "wall walk"),
    "battlement": ("battlement", "crenellation", "merlon", "parapet", "crenel"),
    "lintel": ("lintel", "keystone", "crown", "header beam"),
    "pillar": ("pillar", "pier", "jamb", "abutment", "support"),
    "slat": ("slat", "picket", "plank", "fence board", "paling"),
    "display": ("display", "sign face", "signboard", "lettering", "message"),
    "hull": ("hull", "keel"),
    "handle": ("handle", "grip", "mug handle", "cup handle"),
}

_SEAT = _p("seat", "seat", True, "the seat carries the sitter and needs a closed flat surface")
_BACKREST = _p(
    "backrest",
    "backrest",
    True,
    "the backrest supports the sitter's back; its front face needs a surface",
    "back",
)
_ARMREST = _p(
    "armrest", "armrest", False, "armrests are narrow rails; the frame alone supports an arm"
)
_LEGS_PART = _p("leg", "legs", False, _LEGS, "base")
_TOP = _p("top", "top", True, "the top is the working surface that things are put on")
_APRON = _p(
    "apron",
    "apron",
    False,
    "the apron is the rail under the top that stiffens the legs; nothing is put on it",
)

#: The objects the heuristic knows, each with its parts.
OBJECTS: tuple[ObjectFunction, ...] = (
    ObjectFunction(
        "chair",
        (
            "chair",
            "armchair",
            "arm chair",
            "desk chair",
            "office chair",
            "dining chair",
            "side chair",
            "kitchen chair",
            "rocking chair",
            "highchair",
            "high chair",
            "seat",
            "throne",
        ),
        "a seat for one person with a back to lean on",
        (_SEAT, _BACKREST, _ARMREST, _LEGS_PART),
        ("sit", "sitting", "sit down"),
    ),
    ObjectFunction(
        "stool",
        ("stool", "barstool", "bar stool", "footstool", "step stool", "tabouret", "ottoman"),
        "a seat without a back",
        (_SEAT, _LEGS_PART),
    ),
    ObjectFunction(
        "bench",
        ("bench", "pew", "park bench", "garden bench"),
        "a long seat for several people, sometimes with a back",
        (_SEAT, _BACKREST, _ARMREST, _LEGS_PART),
    ),
    ObjectFunction(
        "sofa",
        ("sofa", "couch", "settee", "loveseat", "love seat", "divan", "chesterfield"),
        "an upholstered seat for several people with a back and arms",
        (_SEAT, _BACKREST, _ARMREST, _LEGS_PART),
        ("lounge", "lie down"),
    ),
    ObjectFunction(
        "coffee table",
        ("coffee table", "cocktail table", "tea table", "low table"),
        "a low table in front of a sofa",
        (_TOP, _p("leg", "legs", False, _LEGS, "base", "pole"), _APRON),
    ),
    ObjectFunction(
        "desk",
        ("desk", "writing desk", "workstation", "work table", "workbench", "secretary"),
        "a table to work at",
        (_TOP, _p("leg", "legs", False, _LEGS, "base", "side"), _APRON),
        ("work", "write", "writing", "study"),
    ),
    ObjectFunction(
        "table",
        (
            "table",
            "side table",
            "end table",
            "dining table",
            "kitchen table",
            "nightstand",
            "night stand",
            "bedside table",
            "console",
            "console table",
        ),
        "a raised flat surface to put things on",
        (_TOP, _p("leg", "legs", False, _LEGS, "base", "pole"), _APRON),
        ("eat", "dine", "dining", "meal", "put thing on"),
    ),
    ObjectFunction(
        "lamp",
        (
            "lamp",
            "floor lamp",
            "table lamp",
            "desk lamp",
            "standing lamp",
            "reading lamp",
            "bedside lamp",
            "light",
            "lantern",
            "lampshade",
            "lamp shade",
        ),
        "a light source whose shade diffuses and directs the light",
        (
            _p("shade", "shade", True, "the shade diffuses the light; it must be closed", "top"),
            _p("pole", "pole", False, "the pole only holds the shade up", "leg"),
            _p("base", "lamp_base", False, "the base keeps the lamp upright", "bottom", "leg"),
        ),
        ("lighting", "illuminate", "read at night"),
    ),
    ObjectFunction(
        "shelf",
        (
            "shelf",
            "bookshelf",
            "book shelf",
            "bookcase",
            "book case",
            "shelving unit",
            "shelving",
            "etagere",
            "rack",
            "display case",
            "storage unit",
            "cubby",
            "storage cube",
            "cube storage",
            "cube organizer",
            "cube shelf",
            "cube bookcase",
        ),
        "stacked boards that hold things at several heights",
        (
            _p(
                "shelf",
                "boards",
                True,
                "every tier's board holds things, so each needs a closed surface",
                "top",
                "bottom",
                "deck",
                stacked=True,
            ),
            _p("side", "sides", False, "the sides only hold the boards up", "wall", "leg"),
            _p(
                "back",
                "back_panel",
                False,
                "the back closes the tiers off behind; things stand on the boards, not on it",
            ),
        ),
        ("book", "store book", "display"),
    ),
    ObjectFunction(
        "trash can",
        (
            "trash can",
            "trashcan",
            "trash bin",
            "garbage can",
            "garbage bin",
            "waste bin",
            "wastebin",
            "waste basket",
            "wastebasket",
            "waste paper basket",
            "wastepaper basket",
            "rubbish bin",
            "litter bin",
            "dustbin",
            "recycling bin",
            "bin",
            "trash",
            "basket",
            "hamper",
        ),
        "an open container that keeps waste in",
        (
            _p("wall", "outer_walls", True, "the walls keep the contents in", "side", "rim"),
            _p("bottom", "inner_bottom", False, "the bottom holds the contents", "base"),
            *_VESSEL_EDGES,
        ),
        ("waste", "rubbish", "garbage", "litter"),
    ),
    ObjectFunction(
        "bowl",
        ("bowl", "basin", "dish", "salad bowl", "fruit bowl", "serving bowl"),
        "an open vessel that holds food or loose things",
        (
            _p("wall", "outer_walls", True, "the walls hold the contents in", "side"),
            _p("bottom", "inner_bottom", True, "the bottom carries the contents", "base"),
            *_VESSEL_EDGES,
        ),
        ("fruit", "salad", "soup", "serve"),
    ),
    ObjectFunction(
        "mug",
        (
            "mug",
            "cup",
            "teacup",
            "tea cup",
            "coffee cup",
            "coffee mug",
            "tumbler",
            "beaker",
            "tankard",
            "stein",
        ),
        "a small vessel to drink from",
        (
            _p("wall", "vessel_walls", True, "the walls hold the drink in", "side"),
            _p("bottom", "inner_bottom", True, "the bottom carries the drink", "base"),
            _p("handle", "handle", False, "the handle is a grip held in the hand"),
            *_VESSEL_EDGES,
        ),
        ("drink", "coffee", "tea"),
    ),
    ObjectFunction(
        "vase",
        ("vase", "urn", "jar", "amphora", "carafe"),
        "a tall vessel for flowers in water",
        (
            _p("wall", "outer_walls", True, "the walls hold the water in", "side"),
            _p("bottom", "inner_bottom", False, "the bottom closes the vessel", "base"),
            *_VESSEL_EDGES,
        ),
        ("flower", "bouquet"),
    ),
    ObjectFunction(
        "planter",
        (
            "planter",
            "flower pot",
            "flowerpot",
            "plant pot",
            "pot",
            "flower box",
            "planter box",
            "window box",
            "raised bed",
            "flower bed",
            "garden bed",
            "jardiniere",
        ),
        "an open vessel that holds soil for a plant",
        (
            _p("wall", "outer_walls", True, "the walls hold the soil in", "side"),
            _p(
                "bottom",
                "inner_bottom",
                True,
                "the bottom carries the weight of the soil; it needs a closed surface",
                "base",
            ),
            *_VESSEL_EDGES,
        ),
        ("plant", "soil", "grow", "herb"),
    ),
    ObjectFunction(
        "box",
        ("box", "crate", "chest", "storage box", "toy box", "trunk", "container"),
        "a closed or open container for storing things",
        (
            _p("wall", "outer_walls", True, "the walls keep the contents in", "side"),
            _p("bottom", "inner_bottom", True, "the bottom carries the contents", "base"),
            _p("lid", "lid", True, "a lid closes the box; it needs a closed surface", "top"),
            *_VESSEL_EDGES,
        ),
        ("store", "storage", "toy", "keep thing"),
    ),
    *BUILT,
)

#: What the heuristic assumes about an object it does not know: its broad top
#: surfaces are what it is used by.
GENERIC = ObjectFunction(
    "object",
    (),
    "an object the table does not know: its broad top surfaces are assumed to be used",
    (
        _p("top", "top", True, "broad upward surfaces are the likeliest working surfaces"),
        _p("wall", "outer_walls", False, "the outer walls", "side"),
        _p("bottom", "inner_bottom", False, "a floor inside walls", "base"),
        _p("shelf", "boards", False, "broad upward surfaces at several heights"),
        _p("leg", "legs", False, "thin supports under a surface"),
        _p("rim", "rim", False, "narrow top edges"),
    ),
)


def known_objects() -> list[str]:
    """Names of every object the table knows."""
    return [obj.name for obj in OBJECTS]
