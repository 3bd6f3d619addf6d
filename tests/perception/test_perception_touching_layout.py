"""Touching layouts for the realistic perception benchmark: many pairs within 5 mm, none overlapping."""

from __future__ import annotations

import numpy as np

from hiviscont.perception.evaluation import footprint_corners, rectangles_gap_at_least, sample_touching_layout
from hiviscont.workcell import DEFAULT_WORKCELL


def test_touching_layouts_touch_without_overlap():
    sizes = {"cube": (0.03, 0.03, 0.03), "tile": (0.06, 0.03, 0.01), "plank": (0.09, 0.03, 0.01)}
    touching = 0
    for seed in range(5):
        placed = sample_touching_layout(np.random.default_rng(seed), ["cube", "tile", "plank"] * 3, sizes,
                                        DEFAULT_WORKCELL.pick_area)
        assert len(placed) >= 7
        boxes = [footprint_corners(p.x, p.y, p.yaw, *p.size_xyz[:2]) for p in placed]
        for i in range(len(boxes)):
            for j in range(i + 1, len(boxes)):
                assert rectangles_gap_at_least(boxes[i], boxes[j], -1e-9)
                touching += not rectangles_gap_at_least(boxes[i], boxes[j], 0.0051)
        for p in placed:
            assert DEFAULT_WORKCELL.pick_area.contains(p.x, p.y)
    assert touching >= 15
