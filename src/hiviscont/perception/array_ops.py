"""Array operations the perception pipeline runs many times a frame, faster than numpy's own."""

from __future__ import annotations

import numpy as np


def sorted_unique(values: np.ndarray) -> np.ndarray:
    """np.unique(values) for an integer array: its distinct values, sorted. Sorting and keeping
    the first of each run is several times faster than np.unique's hash table (numpy 2.3+) on
    the tens of thousands of grid keys a frame has."""
    flat = np.sort(np.asarray(values).reshape(-1))
    if flat.size == 0:
        return flat
    first = np.empty(flat.size, dtype=bool)
    first[0] = True
    np.not_equal(flat[1:], flat[:-1], out=first[1:])
    return flat[first]
