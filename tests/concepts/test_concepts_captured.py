"""Capture folders (hiviscont.concepts.captured) and training on them, without ROS: what a view
must be, what is refused with a reason, and a tiny memory from captured views plus renders."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hiviscont.concepts.captured import (CaptureError, captured_domain_data, list_views, save_view,
                                         uncovered_concepts, view_input)
from hiviscont.concepts.graph import load_graph
from hiviscont.concepts.names import TeachingRefused


def crops(colour, size=40):
    """An object crop (a disc of `colour` on black) and its context (the disc on a grey table)."""
    yy, xx = np.mgrid[:size, :size]
    disc = (yy - size / 2) ** 2 + (xx - size / 2) ** 2 < (size / 3) ** 2
    obj = np.zeros((size, size, 3), np.uint8)
    obj[disc] = colour
    context = np.full((size, size, 3), 90, np.uint8)
    context[disc] = colour
    return obj, context


def test_views_are_stored_safely_and_read_back_at_the_training_size(tmp_path):
    obj, context = crops((200, 30, 30))
    first = save_view(tmp_path, "Red Square Block", obj, context, {"camera": "pick_camera"})
    second = save_view(tmp_path, "red_square_block", obj, context)
    assert first.name == second.name == "red_square_block"
    assert [p.name for p in sorted((tmp_path / "red_square_block").iterdir())] == [
        "0000.json", "0000_context.png", "0000_object.png", "0001.json", "0001_context.png", "0001_object.png"]
    assert json.loads((tmp_path / "red_square_block" / "0000.json").read_text())["camera"] == "pick_camera"
    views = list_views(tmp_path)
    assert len(views) == 2
    six = view_input(views[0], 32)
    assert six.shape == (6, 32, 32) and six.dtype == np.float32 and 0.7 < six[0].max() <= 1.0
    with pytest.raises(TeachingRefused):
        save_view(tmp_path, "grün", obj, context)
    with pytest.raises(TeachingRefused):  # a crop that is all object is no segmented object
        save_view(tmp_path, "red_square_block", np.full_like(obj, 200), context)
    with pytest.raises(CaptureError):
        save_view(tmp_path, "red_square_block", obj, context[:20])
    assert len(list_views(tmp_path)) == 2  # refused views left nothing behind
    (tmp_path / "red_square_block" / "0001_context.png").unlink()
    with pytest.raises(CaptureError, match="no context crop"):
        list_views(tmp_path)
    with pytest.raises(CaptureError, match="not a folder"):
        list_views(tmp_path / "missing")


def test_names_must_be_domain_objects_and_uncaptured_concepts_are_left_out(tmp_path):
    obj, context = crops((30, 30, 200))
    save_view(tmp_path / "a", "blue_square_block", obj, context)
    data = captured_domain_data("house", 32, [tmp_path / "a"])
    assert data.train.leaves == ["blue_square_block"] and data.source == "captured" and len(data.test) == 0
    left_out = uncovered_concepts(load_graph("house"), {"blue_square_block"})
    assert "blue" not in left_out and "flooring" not in left_out
    assert "supporting" in left_out and "red_square_block" in left_out
    save_view(tmp_path / "b", "teapot", obj, context)
    with pytest.raises(CaptureError, match="not objects of the house domain: teapot"):
        captured_domain_data("house", 32, [tmp_path / "b"])


def test_a_tiny_memory_from_captured_views_and_renders(tmp_path):
    import torch

    from hiviscont.concepts.memories import train_memory_from_images
    from hiviscont.concepts.service import ConceptService
    from hiviscont.concepts.training import load_config

    torch.set_num_threads(1)
    for colour, leaf in (((200, 30, 30), "red_square_block"), ((30, 200, 30), "green_square_block")):
        for shade in range(3):
            obj, context = crops(tuple(max(0, c - 20 * shade) for c in colour))
            save_view(tmp_path / "captures", leaf, obj, context)
    paths = train_memory_from_images("house", ("hull",), load_config("tiny"), tmp_path / "memories",
                                     [tmp_path / "captures"], with_renders=True, progress=False)
    manifest = json.loads((tmp_path / "memories" / "manifest.json").read_text())
    assert manifest["views_per_name"] == {"green_square_block": 3, "red_square_block": 3}
    assert manifest["render_images"] > 0 and manifest["data_source"] == "synthetic+captured"
    service = ConceptService(paths["hull"])
    try:
        assert {"red_square_block", "green_square_block", "wood_square_tile"} <= {r.name for r in service.list_concepts()}
    finally:
        service.writer_lock.release()
