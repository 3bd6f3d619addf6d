"""What a person may teach: concept names, descriptions and crops, checked before anything is learnt.

Names are limited to a documented character set and never rewritten beyond case and separators
("Green curve-block" is green_curve_block), so two different names cannot collide; anything else
is refused with the reason. A crop must show one separated object: the segmenter blacks out
everything but the object, so a crop whose pixels are all object (noise, a whole scene) or
almost none is not a teachable example.
"""

from __future__ import annotations

import numpy as np

from hiviscont.concepts.executor import normalise_name

MAX_NAME_CHARS = 64
MAX_DESCRIPTION_CHARS = 500
NAME_CHARACTERS = "ASCII letters, digits, spaces, '_' and '-'"
OBJECT_FRACTION = (0.03, 0.97)  # share of a masked crop's pixels that may be object
FOOTPRINT_LIMITS_M = {"length": (0.005, 0.40), "width": (0.003, 0.40), "height": (0.002, 0.30)}


class TeachingRefused(ValueError):
    """The request cannot be taught as given; the message says why and what to send instead."""


def concept_name(name) -> str:
    """The concept a taught name stands for, or TeachingRefused."""
    if not isinstance(name, str) or not name.strip():
        raise TeachingRefused("the concept needs a name, e.g. 'green curve block'")
    if len(name) > MAX_NAME_CHARS:
        raise TeachingRefused(f"a concept name has at most {MAX_NAME_CHARS} characters; this one has {len(name)}")
    bad = next((ch for ch in name if not (ch.isascii() and (ch.isalnum() or ch in " _-"))), None)
    if bad is not None:
        raise TeachingRefused(f"concept names use {NAME_CHARACTERS} only; {bad!r} is not one (names are not "
                              "rewritten, so that two different names never become one concept)")
    concept = normalise_name(name)
    if not concept or not concept[0].isalpha():
        raise TeachingRefused(f"a concept name starts with a letter, e.g. 'green curve block' (got {name[:40]!r})")
    return concept


def description_text(description) -> str:
    if not isinstance(description, str):
        raise TeachingRefused("the description must be text")
    if len(description) > MAX_DESCRIPTION_CHARS:
        raise TeachingRefused(f"a description has at most {MAX_DESCRIPTION_CHARS} characters; this one has "
                              f"{len(description)}")
    if any(ord(ch) < 32 and ch not in "\t\n" for ch in description):
        raise TeachingRefused("the description holds control characters")
    return description


def single_object_crop(object_rgb: np.ndarray) -> None:
    """Refuses a masked crop that does not show one separated object."""
    pixels = np.asarray(object_rgb)
    if pixels.ndim != 3 or pixels.shape[2] != 3 or min(pixels.shape[:2]) < 4:
        raise TeachingRefused(f"the object crop must be an RGB image of at least 4x4 pixels, got {pixels.shape}")
    fraction = float((pixels.reshape(-1, 3).max(axis=1) > 0).mean())
    low, high = OBJECT_FRACTION
    if not low <= fraction <= high:
        raise TeachingRefused(f"the crop does not show one separated object ({fraction:.0%} of its pixels are "
                              "object; a segmented object leaves its surroundings black): teach from a "
                              "detection of /perception/segment")


def plausible_footprint(length: float, width: float, height: float) -> None:
    """Refuses a detection whose measured size is not that of a tabletop object (all zero: unmeasured)."""
    values = {"length": length, "width": width, "height": height}
    if all(v == 0 for v in values.values()):
        return
    for name, value in values.items():
        low, high = FOOTPRINT_LIMITS_M[name]
        if not (np.isfinite(value) and low <= value <= high):
            raise TeachingRefused(f"the detection's {name} {value!r} m is not that of a tabletop object "
                                  f"({low} .. {high} m)")
