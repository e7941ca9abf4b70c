"""The object categories the parametric generator builds, and the names people give them.

`CATEGORIES` lists the categories; `CATEGORY_WORDS` maps each name and synonym
(as word stems, "bar stool", "bookcase") to its category and the presets it
implies (a variant, a shape, size words, features, counts); `HINTS` are words
that imply an object without naming it. `t2a.generators.prompt` reads them.
"""

from __future__ import annotations

from typing import Any

__all__ = ["CATEGORIES", "CATEGORY_WORDS", "HINTS", "Preset"]

#: Every object category the parametric generator builds, with a few of the names it answers to.
CATEGORIES: dict[str, str] = {
    "chair": "chair, armchair, dining/office chair",
    "stool": "stool, bar stool, footstool",
    "bench": "bench, park bench, settee",
    "table": "table: dining, round, square, side table, nightstand",
    "coffee table": "coffee table, cocktail table (round or square)",
    "desk": "desk, writing/computer desk",
    "lamp": "lamp: table, desk or floor lamp, with a shade",
    "shelf": "shelf, bookshelf, bookcase, shelving unit (N tiers)",
    "trash can": "trash can, waste bin, garbage can, dustbin",
    "bowl": "bowl (wide or deep)",
    "vase": "vase, planter, flower pot",
    "box": "box, crate, storage box, chest",
}

Preset = dict[str, Any]

#: Category names people use, as space-separated word stems -> (category, presets).
# Presets may set "variant", "shape", "adjectives" (tuple), "features" (dict), "counts" (dict).
CATEGORY_WORDS: dict[str, tuple[str, Preset]] = {
    # chair
    "chair": ("chair", {}),
    "armchair": ("chair", {"features": {"armrests": True}}),
    "arm chair": ("chair", {"features": {"armrests": True}}),
    "easy chair": ("chair", {"features": {"armrests": True}}),
    "lounge chair": ("chair", {"features": {"armrests": True}, "adjectives": ("low",)}),
    "recliner": ("chair", {"features": {"armrests": True}}),
    "throne": ("chair", {"features": {"armrests": True}, "adjectives": ("tall",)}),
    "desk chair": ("chair", {}),
    "office chair": ("chair", {"features": {"armrests": True}}),
    "dining chair": ("chair", {}),
    "kitchen chair": ("chair", {}),
    "side chair": ("chair", {}),
    "rocking chair": ("chair", {"features": {"armrests": True}}),
    "seat": ("chair", {}),
    # stool
    "stool": ("stool", {}),
    "bar stool": ("stool", {"variant": "bar"}),
    "barstool": ("stool", {"variant": "bar"}),
    "counter stool": ("stool", {"variant": "bar"}),
    "kitchen stool": ("stool", {"variant": "bar"}),
    "step stool": ("stool", {"variant": "step"}),
    "footstool": ("stool", {"variant": "step"}),
    "foot stool": ("stool", {"variant": "step"}),
    "milking stool": ("stool", {"variant": "step", "counts": {"legs": 3}}),
    "ottoman": ("stool", {"variant": "step", "shape": "square"}),
    "pouf": ("stool", {"variant": "step"}),
    "tabouret": ("stool", {}),
    # bench
    "bench": ("bench", {}),
    "park bench": ("bench", {"features": {"back": True}}),
    "garden bench": ("bench", {"features": {"back": True}}),
    "settee": ("bench", {"features": {"back": True, "armrests": True}}),
    "loveseat": ("bench", {"features": {"back": True, "armrests": True}}),
    "love seat": ("bench", {"features": {"back": True, "armrests": True}}),
    "sofa": ("bench", {"features": {"back": True, "armrests": True}}),
    "couch": ("bench", {"features": {"back": True, "armrests": True}}),
    "pew": ("bench", {"features": {"back": True}}),
    # table
    "table": ("table", {}),
    "dining table": ("table", {"variant": "dining"}),
    "kitchen table": ("table", {"variant": "dining"}),
    "dinner table": ("table", {"variant": "dining"}),
    "side table": ("table", {"variant": "side"}),
    "end table": ("table", {"variant": "side"}),
    "lamp table": ("table", {"variant": "side"}),
    "accent table": ("table", {"variant": "side"}),
    "bedside table": ("table", {"variant": "side"}),
    "nightstand": ("table", {"variant": "side"}),
    "night stand": ("table", {"variant": "side"}),
    "night table": ("table", {"variant": "side"}),
    "console table": ("table", {"variant": "console"}),
    "hall table": ("table", {"variant": "console"}),
    "pedestal table": ("table", {"features": {"pedestal": True}, "shape": "round"}),
    "bistro table": ("table", {"variant": "side", "shape": "round"}),
    "cafe table": ("table", {"variant": "side", "shape": "round"}),
    "plant stand": ("table", {"variant": "side"}),
    "tv stand": ("table", {"variant": "console", "adjectives": ("low",)}),
    # coffee table
    "coffee table": ("coffee table", {}),
    "cocktail table": ("coffee table", {}),
    "tea table": ("coffee table", {}),
    "center table": ("coffee table", {}),
    "centre table": ("coffee table", {}),
    "low table": ("coffee table", {}),
    # desk
    "desk": ("desk", {}),
    "writing desk": ("desk", {}),
    "computer desk": ("desk", {}),
    "office desk": ("desk", {}),
    "work desk": ("desk", {}),
    "study table": ("desk", {}),
    "writing table": ("desk", {}),
    "workstation": ("desk", {}),
    # lamp
    "lamp": ("lamp", {}),
    "table lamp": ("lamp", {"variant": "table"}),
    "desk lamp": ("lamp", {"variant": "table"}),
    "bedside lamp": ("lamp", {"variant": "table"}),
    "reading lamp": ("lamp", {"variant": "table"}),
    "floor lamp": ("lamp", {"variant": "floor"}),
    "standing lamp": ("lamp", {"variant": "floor"}),
    "standard lamp": ("lamp", {"variant": "floor"}),
    "lampshade": ("lamp", {}),
    "lamp shade": ("lamp", {}),
    # shelf
    "shelf": ("shelf", {}),
    "bookshelf": ("shelf", {"variant": "bookcase"}),
    "book shelf": ("shelf", {"variant": "bookcase"}),
    "bookcase": ("shelf", {"variant": "bookcase"}),
    "book case": ("shelf", {"variant": "bookcase"}),
    "shelving": ("shelf", {}),
    "shelving unit": ("shelf", {}),
    "shelf unit": ("shelf", {}),
    "etagere": ("shelf", {}),
    "rack": ("shelf", {}),
    "shoe rack": ("shelf", {"adjectives": ("low",)}),
    "storage rack": ("shelf", {}),
    "display rack": ("shelf", {}),
    # trash can
    "trash can": ("trash can", {}),
    "trashcan": ("trash can", {}),
    "trash bin": ("trash can", {}),
    "garbage can": ("trash can", {}),
    "garbage bin": ("trash can", {}),
    "waste bin": ("trash can", {}),
    "waste can": ("trash can", {}),
    "wastebin": ("trash can", {}),
    "wastebasket": ("trash can", {}),
    "waste basket": ("trash can", {}),
    "wastepaper basket": ("trash can", {}),
    "waste paper basket": ("trash can", {}),
    "rubbish bin": ("trash can", {}),
    "dustbin": ("trash can", {}),
    "litter bin": ("trash can", {}),
    "recycling bin": ("trash can", {}),
    "pedal bin": ("trash can", {"features": {"lid": True}}),
    "bin": ("trash can", {}),
    "trash": ("trash can", {}),
    "garbage": ("trash can", {}),
    "rubbish": ("trash can", {}),
    "litter": ("trash can", {}),
    # bowl
    "bowl": ("bowl", {}),
    "salad bowl": ("bowl", {"adjectives": ("wide",)}),
    "fruit bowl": ("bowl", {"adjectives": ("wide",)}),
    "serving bowl": ("bowl", {}),
    "mixing bowl": ("bowl", {"adjectives": ("deep",)}),
    "basin": ("bowl", {"adjectives": ("wide",)}),
    # vase
    "vase": ("vase", {}),
    "urn": ("vase", {}),
    "amphora": ("vase", {}),
    "planter": ("vase", {"variant": "planter"}),
    "planter box": ("vase", {"variant": "planter", "shape": "square"}),
    "window box": ("vase", {"variant": "planter", "shape": "rectangular"}),
    "flowerpot": ("vase", {"variant": "planter"}),
    "flower pot": ("vase", {"variant": "planter"}),
    "plant pot": ("vase", {"variant": "planter"}),
    "pot": ("vase", {"variant": "planter"}),
    # box
    "box": ("box", {}),
    "storage box": ("box", {}),
    "storage bin": ("box", {}),
    "toy box": ("box", {}),
    "toolbox": ("box", {"features": {"lid": True}}),
    "tool box": ("box", {"features": {"lid": True}}),
    "crate": ("box", {"variant": "crate"}),
    "chest": ("box", {"features": {"lid": True}}),
    "toy chest": ("box", {"features": {"lid": True}}),
    "trunk": ("box", {"features": {"lid": True}}),
    "container": ("box", {}),
    "tote": ("box", {}),
}

#: Words that hint at an object without naming it, used only when no name is found:
#: "somewhere to sit" is a chair, "a place for my books" a shelf.
HINTS: dict[str, tuple[str, Preset]] = {
    "seating": ("chair", {}),
    "sit": ("chair", {}),
    "sitting": ("chair", {}),
    "book": ("shelf", {"variant": "bookcase"}),
    "novel": ("shelf", {"variant": "bookcase"}),
    "flower": ("vase", {}),
    "bouquet": ("vase", {}),
    "plant": ("vase", {"variant": "planter"}),
    "lighting": ("lamp", {}),
    "light": ("lamp", {}),
    "reading": ("lamp", {}),
    "dining": ("table", {"variant": "dining"}),
    "waste": ("trash can", {}),
    "footrest": ("stool", {"variant": "step"}),
}
