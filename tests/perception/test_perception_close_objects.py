"""Objects set closer than the instance grid's dilation: the grid alone merges them; the
image-piece split (SegmenterConfig.split_close_objects, on by default) parts them by colour edges,
depth jumps and steps in height seen from above."""

from __future__ import annotations

import math

import numpy as np
import pytest

from perception_synthetic import Box, intrinsics, pick_camera_pose, render, task_camera_pose

from hiviscont.perception.segmenter import SegmenterConfig, TableSegmenter


def _scene(x: float, y: float) -> list[Box]:
    # a red block and a blue block side by side, 3 mm apart, and a yellow tile 3 mm from the red
    return [Box((x, y), (0.06, 0.03, 0.03), 0.0, (200, 30, 30)),
            Box((x, y + 0.033), (0.06, 0.03, 0.03), 0.0, (30, 40, 200)),
            Box((x + 0.063, y), (0.06, 0.03, 0.01), 0.0, (220, 200, 40))]


def test_close_objects_merge_on_the_grid_and_split_in_pieces():
    cam = intrinsics()
    for pose, boxes in ((pick_camera_pose(), _scene(0.46, -0.25)), (task_camera_pose(), _scene(0.42, 0.2))):
        rgb, depth, _ = render(boxes, pose, cam)
        merged = TableSegmenter(SegmenterConfig(split_close_objects=False)).segment(rgb, depth, cam, pose)
        split = TableSegmenter(SegmenterConfig(split_close_objects=True)).segment(rgb, depth, cam, pose)
        assert len(merged) < 3
        assert len(split) == 3, [d.centroid_base for d in split]
        for box in boxes:
            nearest = min(split, key=lambda d: math.dist(d.centroid_base[:2], box.centre_xy))
            assert math.dist(nearest.centroid_base[:2], box.centre_xy) < 0.006


def test_cut_seeds_beside_a_piece_rejoin_the_nearest_one():
    import numpy as np

    from hiviscont.perception.segmenter import image_pieces

    seeds = np.zeros((30, 50), dtype=bool)
    seeds[5:25, 5:45] = True
    seam = np.zeros_like(seeds)
    seam[:, 23:28] = True  # a 5 px line of cut pixels parts the seeds
    depth = np.full(seeds.shape, 0.5, dtype=np.float32)
    plain = image_pieces(seeds, depth, 0.003, boundaries=seam)
    grown = image_pieces(seeds, depth, 0.003, boundaries=seam, regrow_px=1)
    assert len(np.unique(plain[seeds])) == 3 and len(np.unique(grown[seeds])) == 3  # two pieces and the cut
    left, right = plain[10, 10], plain[10, 40]
    assert (grown[5:25, 23] == left).all() and (grown[5:25, 27] == right).all()
    assert (grown[5:25, 24:27] == 0).all()  # farther than a pixel: still cut
    assert (grown[~seeds] == 0).all()


def test_a_tile_running_into_the_face_of_the_block_it_touches_is_parted_by_height():
    # Same colour, the tile on the pick camera's side of the block: the tile's top runs into the
    # block's face with neither a depth jump nor a colour edge, but from above the two stand 10
    # and 30 mm high.
    cam, pose = intrinsics(), pick_camera_pose()
    green = (60, 170, 60)
    block = Box((0.48, -0.22), (0.03, 0.03, 0.03), 0.0, green)
    tile = Box((0.4497, -0.22), (0.03, 0.03, 0.01), 0.0, green)
    rgb, depth, _ = render([block, tile], pose, cam)
    (merged,) = TableSegmenter(SegmenterConfig(level_step_m=0.0)).segment(rgb, depth, cam, pose)
    found = TableSegmenter().segment(rgb, depth, cam, pose)
    assert len(found) == 2, [d.centroid_base for d in found]
    for box in (block, tile):
        nearest = min(found, key=lambda d: math.dist(d.centroid_base[:2], box.centre_xy))
        assert math.dist(nearest.centroid_base[:2], box.centre_xy) < 0.0015
        assert abs(nearest.footprint.height - box.size_xyz[2]) < 0.0015
    assert math.dist(merged.centroid_base[:2], block.centre_xy) > 0.01
    with pytest.raises(ValueError, match="level_step_m"):
        TableSegmenter(SegmenterConfig(level_step_m=-0.01))


def test_small_pieces_of_one_colour_that_touch_split_off_together():
    import numpy as np

    from hiviscont.perception.segmenter import split_by_pieces

    # one grid component: a big piece (8 x 10 cells) and, beside it, a small object that a depth
    # jump cut into two pieces of 5 x 6 cells each (below the 50-cell split size on their own)
    labels = np.zeros((20, 30), dtype=np.int32)
    labels[2:12, 2:24] = 1
    cells, pieces = [], []
    for piece, (rows, cols) in {1: (range(2, 12), range(2, 10)), 2: (range(2, 7), range(12, 18)),
                                3: (range(7, 12), range(12, 18))}.items():
        for i in rows:
            for j in cols:
                cells.append((j, i))
                pieces.append(piece)
    grid_ij, pieces = np.array(cells, dtype=np.int32), np.array(pieces, dtype=np.int32)
    orange, white = [0.55, 0.36, 0.09], [0.34, 0.33, 0.33]
    same = np.array([[0, 0, 0], white, orange, orange])
    differ = np.array([[0, 0, 0], white, orange, white])
    count, _ = split_by_pieces(labels, 2, grid_ij, pieces, 50, 0.2)
    assert count == 2  # the background and one object: each small piece alone is too small
    count, _ = split_by_pieces(labels, 2, grid_ij, pieces, 50, 0.2, piece_chroma=same, join_chroma=0.08)
    assert count == 3
    count, _ = split_by_pieces(labels, 2, grid_ij, pieces, 50, 0.2, piece_chroma=differ, join_chroma=0.08)
    assert count == 2


def test_joined_pieces_below_the_split_size_split_only_when_no_other_part_has_their_colour():
    import numpy as np

    from hiviscont.perception.segmenter import split_by_pieces

    # a big white piece, a small orange object cut in two (2 x 5 x 4 cells, below the 50-cell
    # split size together) and, in one variant, a white patch of the big object beside it
    labels = np.zeros((20, 40), dtype=np.int32)
    labels[2:12, 2:34] = 1
    cells, pieces = [], []
    for piece, (rows, cols) in {1: (range(2, 12), range(2, 10)), 2: (range(2, 7), range(12, 16)),
                                3: (range(7, 12), range(12, 16)), 4: (range(2, 6), range(26, 32))}.items():
        for i in rows:
            for j in cols:
                cells.append((j, i))
                pieces.append(piece)
    grid_ij, pieces = np.array(cells, dtype=np.int32), np.array(pieces, dtype=np.int32)
    orange, white, green = [0.55, 0.36, 0.09], [0.34, 0.33, 0.33], [0.2, 0.6, 0.2]
    unique = np.array([[0, 0, 0], white, orange, orange, green])
    shared = np.array([[0, 0, 0], white, orange, orange, orange])

    def count(chroma, joined_cells):
        return split_by_pieces(labels, 2, grid_ij, pieces, 50, 0.2, piece_chroma=chroma, join_chroma=0.08,
                               joined_piece_cells=joined_cells)[0]

    assert count(unique, 0) == 2       # 40 joined cells are below the split size
    assert count(unique, 30) == 3      # the only orange part of the component: an object
    assert count(shared, 30) == 2      # another orange patch on the component: a pattern


def test_several_joined_pieces_in_one_component_are_checked_against_the_image_pieces_only():
    import numpy as np

    from hiviscont.perception.segmenter import split_by_pieces

    # one component: a big piece and two small objects, each cut in two; the first union is big
    # enough to split, the second is checked for its colour after the first was added as a piece
    labels = np.zeros((30, 40), dtype=np.int32)
    labels[2:26, 2:20] = 1
    cells, pieces = [], []
    layout = {1: (range(2, 12), range(2, 10)), 2: (range(2, 7), range(12, 18)), 3: (range(7, 12), range(12, 18)),
              4: (range(16, 21), range(12, 16)), 5: (range(21, 26), range(12, 16))}
    for piece, (rows, cols) in layout.items():
        for i in rows:
            for j in cols:
                cells.append((j, i))
                pieces.append(piece)
    orange, white, blue = [0.55, 0.36, 0.09], [0.34, 0.33, 0.33], [0.1, 0.2, 0.7]
    chroma = np.array([[0, 0, 0], white, orange, orange, blue, blue])
    count, _ = split_by_pieces(labels, 2, np.array(cells, dtype=np.int32), np.array(pieces, dtype=np.int32),
                               50, 0.2, piece_chroma=chroma, join_chroma=0.08, joined_piece_cells=30)
    assert count == 4


def _two_humps(valley_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    # a top-down grid (2 mm cells) of one component: a 40 mm and a 30 mm summit, 30 mm apart,
    # joined by a ridge valley_m high
    rows, cols = np.mgrid[0:20, 0:40]
    first = 0.040 * np.exp(-((cols - 10) ** 2 + (rows - 10) ** 2) / 30.0)
    second = 0.030 * np.exp(-((cols - 28) ** 2 + (rows - 10) ** 2) / 30.0)
    height = np.maximum(np.maximum(first, second), valley_m * (np.abs(rows - 10) < 4) * (cols > 5) * (cols < 33))
    occupied = height > 0.002
    labels = occupied.astype(np.int32)
    grid_ij = np.stack([cols[occupied], rows[occupied]], axis=1)
    return labels, grid_ij, height[occupied], occupied


def test_two_summits_with_a_deep_valley_between_split_a_shallow_one_does_not():
    from hiviscont.perception.segmenter import split_by_height_peaks

    labels, grid_ij, heights, occupied = _two_humps(0.012)  # the lower summit stands 18 mm above the pass
    count, split = split_by_height_peaks(labels, 2, grid_ij, heights, occupied, 0.01, 12, 2)
    assert count == 3
    assert split[10, 10] != split[10, 28] and split[10, 10] > 0 and split[10, 28] > 0
    labels, grid_ij, heights, occupied = _two_humps(0.024)  # 6 mm: one object's head and back
    count, same = split_by_height_peaks(labels, 2, grid_ij, heights, occupied, 0.01, 12, 2)
    assert count == 2 and (same == labels).all()
    # too small a summit (fewer cells within the prominence of its top than asked) does not split
    labels, grid_ij, heights, occupied = _two_humps(0.012)
    count, _ = split_by_height_peaks(labels, 2, grid_ij, heights, occupied, 0.01, 400, 2)
    assert count == 2
    with pytest.raises(ValueError, match="peak_prominence_m"):
        TableSegmenter(SegmenterConfig(peak_prominence_m=-0.01))
