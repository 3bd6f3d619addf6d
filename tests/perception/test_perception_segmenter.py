"""TableSegmenter on exact synthetic RGB-D scenes (boxes on the plane z = 0) with known answers."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest
from perception_synthetic import (Box, intrinsics, pick_camera_pose, random_boxes, render,
                                  task_camera_pose)

from hiviscont.perception.crops import crop_pair, median_colour
from hiviscont.perception.evaluation import yaw_error_deg
from hiviscont.perception.segmenter import (ObjectDetection, SegmentationError, Segmenter, SegmenterConfig,
                                            TableSegmenter, linear_quantile, make_segmenter)

CAM = intrinsics()
AREAS = {"pick": ((0.48, -0.24), (0.28, 0.30)), "task": ((0.45, 0.22), (0.30, 0.30))}
POSES = {"pick": pick_camera_pose(), "task": task_camera_pose()}


def match(detections: list[ObjectDetection], boxes: list[Box]) -> dict[int, ObjectDetection]:
    """Box index -> the detection nearest its centroid."""
    out = {}
    for index, box in enumerate(boxes):
        errors = [np.linalg.norm(d.centroid_base - box.centroid) for d in detections]
        out[index] = detections[int(np.argmin(errors))]
    return out


@pytest.mark.parametrize("camera", ["pick", "task"])
@pytest.mark.parametrize("seed", [0, 1])
def test_random_scenes_are_segmented_and_localised_exactly(camera, seed):
    rng = np.random.default_rng(seed)
    boxes = random_boxes(rng, 10, *AREAS[camera])
    assert len(boxes) >= 8
    rgb, depth, ids = render(boxes, POSES[camera], CAM)
    detections = TableSegmenter().segment(rgb, depth, CAM, POSES[camera])
    assert len(detections) == len(boxes)
    assert [d.id for d in detections] == list(range(len(boxes)))
    for index, det in match(detections, boxes).items():
        box, truth = boxes[index], ids == index
        iou = (truth & det.mask).sum() / (truth | det.mask).sum()
        assert iou > 0.98
        assert np.linalg.norm(det.centroid_base - box.centroid) < 0.001
        assert det.footprint.height == pytest.approx(box.size_xyz[2], abs=0.001)
        assert det.footprint.length == pytest.approx(max(box.size_xyz[:2]), abs=0.002)
        assert det.footprint.width == pytest.approx(min(box.size_xyz[:2]), abs=0.002)
        assert det.footprint.length >= det.footprint.width
        assert -np.pi / 2 < det.footprint.yaw <= np.pi / 2
        if box.size_xyz[0] != box.size_xyz[1]:
            assert yaw_error_deg(det.footprint.yaw, box.yaw) < 1.0
        assert 0.0 < det.confidence <= 1.0
        ys, xs = np.nonzero(det.mask)
        assert det.bbox_xyxy == (xs.min(), ys.min(), xs.max() + 1, ys.max() + 1)


def test_objects_overlapping_in_the_oblique_image_are_separated_on_the_table():
    pose = POSES["pick"]
    view = pose[:2, 2] / np.linalg.norm(pose[:2, 2])  # horizontal viewing direction
    front_xy = np.array([0.44, -0.28])
    back_xy = front_xy + view * (0.030 + 0.026)  # 26 mm gap between the footprints, along the view
    yaw = float(np.arctan2(view[1], view[0]) + np.pi / 2)  # long side across the view
    boxes = [Box(tuple(front_xy), (0.06, 0.03, 0.06), yaw, (200, 40, 40)),
             Box(tuple(back_xy), (0.06, 0.03, 0.03), yaw, (200, 40, 40))]
    rgb, depth, ids = render(boxes, pose, CAM)
    count, _ = cv2.connectedComponents((ids >= 0).astype(np.uint8))
    assert count - 1 == 1, "the scene must merge in image space for this test to mean anything"
    detections = TableSegmenter().segment(rgb, depth, CAM, pose)
    assert len(detections) == 2
    for index, det in match(detections, boxes).items():
        assert np.linalg.norm(det.centroid_base - boxes[index].centroid) < 0.001


def test_empty_table_gives_no_detections():
    for camera in ("pick", "task"):
        rgb, depth, _ = render([], POSES[camera], CAM)
        assert TableSegmenter().segment(rgb, depth, CAM, POSES[camera]) == []


def test_flat_marker_tall_fixture_and_specks_are_not_objects():
    boxes = [Box((0.40, -0.20), (0.02, 0.02, 0.0005), 0.0, (10, 10, 10)),   # the origin tape
             Box((0.55, -0.30), (0.05, 0.05, 0.30), 0.0, (200, 200, 200)),  # an arm-like post
             Box((0.45, -0.30), (0.004, 0.004, 0.02), 0.0, (200, 40, 40)),  # a 4 mm speck
             Box((0.50, -0.15), (0.06, 0.03, 0.03), 0.4, (40, 80, 200))]
    rgb, depth, _ = render(boxes, POSES["pick"], CAM)
    detections = TableSegmenter().segment(rgb, depth, CAM, POSES["pick"])
    assert len(detections) == 1
    assert np.linalg.norm(detections[0].centroid_base - boxes[3].centroid) < 0.001


def test_depth_noise_and_holes_are_tolerated():
    rng = np.random.default_rng(5)
    boxes = random_boxes(rng, 8, *AREAS["pick"])
    rgb, depth, ids = render(boxes, POSES["pick"], CAM)
    noisy = depth + rng.normal(0.0, 0.0004, depth.shape).astype(np.float32)
    holes = rng.random(depth.shape) < 0.02
    noisy[holes] = np.nan
    detections = TableSegmenter().segment(rgb, noisy, CAM, POSES["pick"])
    assert len(detections) == len(boxes)
    for index, det in match(detections, boxes).items():
        truth = ids == index
        assert (truth & det.mask).sum() / (truth | det.mask).sum() > 0.9
        assert np.linalg.norm(det.centroid_base - boxes[index].centroid) < 0.003


def test_crops_are_the_shared_crop_pair_of_the_mask():
    rng = np.random.default_rng(7)
    boxes = random_boxes(rng, 5, *AREAS["task"])
    rgb, depth, _ = render(boxes, POSES["task"], CAM)
    detections = TableSegmenter().segment(rgb, depth, CAM, POSES["task"])
    for det in detections:
        others = np.any([d.mask for d in detections if d is not det], axis=0)
        reference = crop_pair(rgb, det.mask, others=others)
        assert det.crops.box_xyxy == reference.box_xyxy
        np.testing.assert_array_equal(det.crops.object_rgb, reference.object_rgb)
        np.testing.assert_array_equal(det.crops.context_rgb, reference.context_rgb)
        assert det.crops.six_channel().shape == (6, 64, 64)


def test_bad_inputs_raise_a_clear_segmentation_error():
    rgb, depth, _ = render([Box((0.48, -0.24), (0.03, 0.03, 0.03), 0.0, (200, 40, 40))], POSES["pick"], CAM)
    segmenter = TableSegmenter()
    with pytest.raises(SegmentationError, match="uint8"):
        segmenter.segment(rgb.astype(np.float32), depth, CAM, POSES["pick"])
    with pytest.raises(SegmentationError, match="same camera"):
        segmenter.segment(rgb, depth[:, :-2], CAM, POSES["pick"])
    with pytest.raises(SegmentationError, match="camera info"):
        segmenter.segment(rgb[:-2], depth[:-2], CAM, POSES["pick"])
    with pytest.raises(SegmentationError, match="float"):
        segmenter.segment(rgb, (depth * 1000).astype(np.uint16), CAM, POSES["pick"])
    with pytest.raises(SegmentationError, match="no table"):
        segmenter.segment(rgb, np.full_like(depth, np.inf), CAM, POSES["pick"])
    with pytest.raises(SegmentationError, match="rotation"):
        segmenter.segment(rgb, depth, CAM, np.diag([1.0, 1.0, -1.0, 1.0]))


class ErodingRefiner:
    """A stand-in mask model: shrinks each coarse mask by one pixel."""

    def __init__(self):
        self.calls = 0

    def refine(self, rgb, boxes_xyxy, coarse_masks):
        self.calls += 1
        assert len(boxes_xyxy) == len(coarse_masks)
        return [cv2.erode(m.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool) for m in coarse_masks]


def test_mask_refiner_hook_changes_masks_not_localisation():
    rng = np.random.default_rng(9)
    boxes = random_boxes(rng, 6, *AREAS["task"])
    rgb, depth, _ = render(boxes, POSES["task"], CAM)
    plain = TableSegmenter().segment(rgb, depth, CAM, POSES["task"])
    refiner = ErodingRefiner()
    refined = make_segmenter("table", SegmenterConfig(), refiner=refiner).segment(rgb, depth, CAM, POSES["task"])
    assert refiner.calls == 1 and len(refined) == len(plain)
    for a, b in zip(plain, refined):
        assert b.mask.sum() < a.mask.sum() and not (b.mask & ~a.mask).any()
        np.testing.assert_allclose(a.centroid_base, b.centroid_base)
    assert isinstance(TableSegmenter(), Segmenter)
    with pytest.raises(ValueError, match="unknown segmenter"):
        make_segmenter("sam-without-weights")


def test_table_plane_is_reused_per_camera_pose_and_recalibrated_when_frames_disagree():
    rng = np.random.default_rng(12)
    boxes = random_boxes(rng, 6, *AREAS["pick"])
    pose = POSES["pick"]
    rgb, depth, _ = render(boxes, pose, CAM)
    segmenter = TableSegmenter()
    first = segmenter.segment(rgb, depth, CAM, pose)
    calibrated = segmenter.last_table
    again = segmenter.segment(rgb, depth, CAM, pose)
    assert len(segmenter._plane_cache) == 1
    np.testing.assert_array_equal(segmenter.last_table.normal, calibrated.normal)
    fresh = TableSegmenter(SegmenterConfig(reuse_table_plane=False)).segment(rgb, depth, CAM, pose)
    for a, b, c in zip(first, again, fresh):
        np.testing.assert_array_equal(a.mask, b.mask)
        np.testing.assert_allclose(a.centroid_base, c.centroid_base, atol=1e-6)
    # The same pose seeing a table 2 cm lower (say the camera was bumped up): recalibrated, and
    # heights are measured from the table actually seen.
    lowered = pose.copy()
    lowered[2, 3] += 0.02
    rgb2, depth2, _ = render(boxes, lowered, CAM)
    shifted = segmenter.segment(rgb2, depth2, CAM, pose)
    assert segmenter.last_table.offset == pytest.approx(0.02, abs=1e-3)
    assert len(shifted) == len(boxes)
    for det, box in zip(shifted, sorted(boxes, key=lambda b: (round(b.centre_xy[0], 2), round(b.centre_xy[1], 2)))):
        assert det.footprint.height == pytest.approx(box.size_xyz[2], abs=0.001)
    segmenter.segment(*render(boxes, POSES["task"], CAM)[:2], CAM, POSES["task"])
    assert len(segmenter._plane_cache) == 2


def test_other_objects_are_painted_out_of_the_context_crop_only():
    table, red, blue = (90, 100, 120), (200, 30, 30), (30, 40, 210)
    rgb = np.full((120, 160, 3), table, np.uint8)
    mask = np.zeros((120, 160), bool)
    mask[40:80, 50:90] = True
    rgb[mask] = red
    neighbour = np.zeros_like(mask)
    neighbour[40:80, 93:120] = True  # 3 px away: inside the padded context square
    rgb[neighbour] = blue
    plain = crop_pair(rgb, mask, size=32)
    painted = crop_pair(rgb, mask, size=32, others=neighbour)
    is_blue = lambda image: (np.abs(image.astype(int) - blue).sum(axis=2) < 30).any()
    assert is_blue(plain.context_rgb) and not is_blue(painted.context_rgb)
    np.testing.assert_array_equal(painted.object_rgb, plain.object_rgb)
    # painted with the surface colour around the object, never over the object itself
    assert np.abs(painted.context_rgb[16, -1].astype(int) - table).sum() < 6
    np.testing.assert_array_equal(painted.context_rgb[16, 16], red)


def test_fast_quantile_and_median_colour_equal_numpys():
    rng = np.random.default_rng(4)
    for trial in range(300):
        values = (rng.random(int(rng.integers(1, 300))) * 0.05).astype(np.float32 if trial % 2 else np.float64)
        if trial % 5 == 0:
            values = np.round(values, 3)  # ties
        q = float(rng.choice([0.0, 0.5, 0.9, 0.95, 1.0, rng.random()]))
        assert linear_quantile(values, q) == float(np.quantile(values, q))
        h, w = (int(v) for v in rng.integers(1, 40, 2))
        image = rng.integers(0, 256, (h + 2, w + 2, 3), dtype=np.uint8)[1:-1, 1:-1]  # a view, as in crops
        where = rng.random((h, w)) < 0.5
        if where.any():
            np.testing.assert_array_equal(median_colour(image, where),
                                          np.median(image[where], axis=0).astype(np.uint8))
    assert math.isnan(linear_quantile(np.array([0.01, np.nan, 0.02]), 0.9))


def test_sorted_unique_equals_numpys_unique():
    from hiviscont.perception.array_ops import sorted_unique

    rng = np.random.default_rng(6)
    for trial in range(100):
        shape = (int(rng.integers(0, 50)),) if trial % 3 else (int(rng.integers(1, 9)), int(rng.integers(1, 9)))
        values = rng.integers(-20, 20 + 10 ** (trial % 6), shape).astype(np.int32 if trial % 2 else np.int64)
        expected = np.unique(values)
        got = sorted_unique(values)
        assert got.dtype == expected.dtype
        np.testing.assert_array_equal(got, expected)


def dense_pieces_in_box(seeds, depth, jump_m, rgb, chroma_step):
    """The piece cut computed over every pixel of the box, as a reference for the seeds-only one."""
    z = np.where(np.isfinite(depth), depth, np.inf).astype(np.float32)
    nearest = z.copy()
    nearest[1:] = np.minimum(nearest[1:], z[:-1])
    nearest[:-1] = np.minimum(nearest[:-1], z[1:])
    nearest[:, 1:] = np.minimum(nearest[:, 1:], z[:, :-1])
    nearest[:, :-1] = np.minimum(nearest[:, :-1], z[:, 1:])
    with np.errstate(invalid="ignore"):
        cut = z - nearest > jump_m
    planes = [p.astype(np.float32) for p in cv2.split(cv2.blur(rgb, (3, 3)))]
    total = np.maximum(planes[0] + planes[1] + planes[2], 1.0)
    chroma = [p / total for p in planes]
    right = sum(np.abs(c[:, 1:] - c[:, :-1]) for c in chroma)
    down = sum(np.abs(c[1:] - c[:-1]) for c in chroma)
    step = np.zeros(seeds.shape, np.float32)
    step[:, 1:] = np.maximum(step[:, 1:], right)
    step[:, :-1] = np.maximum(step[:, :-1], right)
    step[1:] = np.maximum(step[1:], down)
    step[:-1] = np.maximum(step[:-1], down)
    cut |= step > chroma_step
    return cv2.connectedComponents((seeds & ~cut).view(np.uint8), connectivity=8)[1]


def test_the_piece_cut_at_the_seeds_equals_the_cut_over_every_pixel():
    """Seeds reaching the box's edges, missing depth, depth steps and colour edges."""
    from hiviscont.perception.segmenter import _pieces_in_box

    rng = np.random.default_rng(8)
    for trial in range(20):
        h, w = (int(v) for v in rng.integers(5, 40, 2))
        seeds = rng.random((h, w)) < 0.7
        depth = (0.5 + 0.01 * rng.integers(0, 3, (h, w))).astype(np.float32)
        depth[rng.random((h, w)) < 0.1] = np.nan
        rgb = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
        rgb[:, : w // 2] = (200, 40, 40)  # a flat colour region beside the noise
        np.testing.assert_array_equal(_pieces_in_box(seeds, depth, 0.005, rgb, 0.08),
                                      dense_pieces_in_box(seeds, depth, 0.005, rgb, 0.08))


class KeepingRefiner:
    """A mask model that returns the coarse masks: the segmenter's refined-mask path, unchanged masks."""

    def refine(self, rgb, boxes_xyxy, coarse_masks):
        return [m.copy() for m in coarse_masks]


def test_context_crops_paint_out_the_same_neighbours_with_and_without_a_mask_refiner():
    rng = np.random.default_rng(12)
    boxes = random_boxes(rng, 8, *AREAS["pick"])
    rgb, depth, _ = render(boxes, POSES["pick"], CAM)
    plain = TableSegmenter().segment(rgb, depth, CAM, POSES["pick"])
    kept = TableSegmenter(refiner=KeepingRefiner()).segment(rgb, depth, CAM, POSES["pick"])
    assert len(plain) == len(kept) == 8
    for a, b in zip(plain, kept):
        np.testing.assert_array_equal(a.mask, b.mask)
        np.testing.assert_array_equal(a.crops.context_rgb, b.crops.context_rgb)
        np.testing.assert_array_equal(a.crops.object_rgb, b.crops.object_rgb)


def test_a_square_footprint_below_the_box_fill_keeps_its_rectangle_heading():
    """A square outline that fills less of its rectangle than a box (corners cut, as a noisy view
    leaves them) has no principal axis: its heading comes from the rectangle, not the moments."""
    import math

    from hiviscont.perception.segmenter import footprint_of_points

    rng = np.random.default_rng(3)
    local = rng.uniform(-0.015, 0.015, size=(4000, 2))
    local = local[np.abs(local[:, 0]) + np.abs(local[:, 1]) < 0.022]  # an octagon: corners cut
    yaw = math.radians(20.0)
    rotation = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    centre, length, width, found = footprint_of_points((local @ rotation.T + [0.4, -0.2]).astype(np.float32))
    error = abs(((found - yaw) * 4 + math.pi) % (2 * math.pi) - math.pi) / 4
    assert math.degrees(error) < 3.0
    assert np.hypot(*(centre - [0.4, -0.2])) < 0.001 and abs(length - width) < 0.004


def test_a_flat_part_lower_than_the_seed_height_joins_its_object():
    # a 40 mm body with a 12 mm flipper 2 mm tall at one end (below the 4 mm seed height): one
    # object 52 mm long, whose centre lies 6 mm towards the flipper
    cam = intrinsics()
    for pose, (x, y) in ((task_camera_pose(), (0.44, 0.21)), (pick_camera_pose(), (0.47, -0.24))):
        body = Box((x, y), (0.04, 0.02, 0.02), 0.0, (120, 110, 100))
        flipper = Box((x - 0.026, y), (0.012, 0.016, 0.002), 0.0, (70, 60, 60))
        rgb, depth, _ = render([body, flipper], pose, cam)
        (found,) = TableSegmenter().segment(rgb, depth, cam, pose)
        assert abs(found.footprint.length - 0.052) < 0.002, found.footprint
        assert math.dist(found.centroid_base[:2], (x - 0.006, y)) < 0.0015, found.centroid_base
        (body_only,) = TableSegmenter(SegmenterConfig(low_part_reach_px=0)).segment(rgb, depth, cam, pose)
        assert abs(body_only.footprint.length - 0.04) < 0.002


def test_with_noisy_depth_a_low_part_off_the_tables_colour_joins_the_mask_not_the_footprint():
    # the flipper of the test above, 2 mm tall, in depth noise that hides it: its colour reaches
    # it from the body's seeds; colour and depth disagree at an object's far edge, so the
    # footprint stays the body's
    cam = intrinsics()
    rng = np.random.default_rng(5)
    for pose, (x, y) in ((task_camera_pose(), (0.44, 0.21)), (pick_camera_pose(), (0.47, -0.24))):
        body = Box((x, y), (0.04, 0.02, 0.02), 0.0, (120, 110, 100))
        flipper = Box((x - 0.026, y), (0.012, 0.016, 0.002), 0.0, (200, 60, 50))
        rgb, depth, ids = render([body, flipper], pose, cam)
        noisy = (depth + rng.normal(0.0, 0.0008, depth.shape)).astype(np.float32)
        (found,) = TableSegmenter().segment(rgb, noisy, cam, pose)
        (without,) = TableSegmenter(SegmenterConfig(noisy_low_part_reach_px=0)).segment(rgb, noisy, cam, pose)
        assert (found.mask & (ids == 1)).sum() > 0.8 * (ids == 1).sum() > 0
        assert (without.mask & (ids == 1)).sum() < 0.3 * (ids == 1).sum()
        table = ids == -1
        assert (found.mask & table).sum() - (without.mask & table).sum() < 0.1 * (ids == 1).sum()
        assert abs(found.footprint.length - 0.04) < 0.003, found.footprint
        assert math.dist(found.centroid_base[:2], without.centroid_base[:2]) < 1e-9


def test_with_noisy_depth_a_low_part_without_depth_joins_the_mask_by_its_colour():
    # a sensor drops the depth of thin parts at their edges: the flipper above with no depth at
    # all still joins its body's mask; with the option off it stays out, and the footprint is
    # the body's either way
    cam = intrinsics()
    rng = np.random.default_rng(6)
    pose, (x, y) = pick_camera_pose(), (0.47, -0.24)
    body = Box((x, y), (0.04, 0.02, 0.02), 0.0, (120, 110, 100))
    flipper = Box((x - 0.026, y), (0.012, 0.016, 0.002), 0.0, (200, 60, 50))
    rgb, depth, ids = render([body, flipper], pose, cam)
    noisy = (depth + rng.normal(0.0, 0.0008, depth.shape)).astype(np.float32)
    noisy[ids == 1] = np.nan
    (found,) = TableSegmenter().segment(rgb, noisy, cam, pose)
    (without,) = TableSegmenter(SegmenterConfig(noisy_low_part_without_depth=False)).segment(rgb, noisy, cam, pose)
    assert (found.mask & (ids == 1)).sum() > 0.8 * (ids == 1).sum() > 0
    assert (without.mask & (ids == 1)).sum() < 0.3 * (ids == 1).sum()
    assert (found.mask & (ids == -1)).sum() - (without.mask & (ids == -1)).sum() < 0.1 * (ids == 1).sum()
    assert math.dist(found.centroid_base[:2], without.centroid_base[:2]) < 1e-9


def test_with_noisy_depth_a_few_taller_pixels_do_not_set_an_objects_top():
    # A 10 mm tile whose mask holds a 6 mm square of something 30 mm tall (a neighbour's corner
    # caught in a touching tile's mask): with noisy depth the top is the 90 % quantile of its
    # heights, the tile's; with exact depth the maximum, as a figurine's head needs.
    cam, pose = intrinsics(), task_camera_pose()
    tile = Box((0.45, 0.22), (0.05, 0.025, 0.010), 0.3, (200, 60, 50))
    corner = Box((0.45 + 0.02 * math.cos(0.3), 0.22 + 0.02 * math.sin(0.3)), (0.006, 0.006, 0.030), 0.3,
                 (200, 60, 50))
    rgb, depth, _ = render([tile, corner], pose, cam)
    (exact,) = TableSegmenter().segment(rgb, depth, cam, pose)
    assert abs(exact.footprint.height - 0.030) < 0.001, exact.footprint
    rng = np.random.default_rng(3)
    noisy = (depth + rng.normal(0.0, 0.0008, depth.shape)).astype(np.float32)
    (found,) = TableSegmenter().segment(rgb, noisy, cam, pose)
    assert abs(found.footprint.height - 0.010) < 0.0015, found.footprint
    (maximum,) = TableSegmenter(SegmenterConfig(noisy_height_quantile=1.0)).segment(rgb, noisy, cam, pose)
    assert maximum.footprint.height > 0.025, maximum.footprint
    with pytest.raises(ValueError, match="noisy_height_quantile"):
        TableSegmenter(SegmenterConfig(noisy_height_quantile=0.0))


def test_a_touching_object_cut_by_the_image_frame_is_parted_from_the_one_in_view():
    # a green tile touching a red one, 8 mm of it inside the frame (2 cm^2, below the size from
    # which pieces of touching objects split): its strip is an object of its own
    cam, pose = intrinsics(), task_camera_pose()
    inside = Box((0.668, 0.22), (0.05, 0.025, 0.010), 0.0, (200, 60, 50))
    cut = Box((0.668 + 0.0502, 0.22), (0.05, 0.025, 0.010), 0.0, (50, 170, 60))
    rgb, depth, ids = render([inside, cut], pose, cam)
    assert ids[0].any() and 100 < (ids == 1).sum() < 400
    rng = np.random.default_rng(3)
    noisy = (depth + rng.normal(0.0, 0.0008, depth.shape)).astype(np.float32)
    for frame in (depth, noisy):
        found = TableSegmenter().segment(rgb, frame, cam, pose)
        assert len(found) == 2
        assert math.dist(match(found, [inside])[0].centroid_base[:2], inside.centre_xy) < 0.0015
        (merged,) = TableSegmenter(SegmenterConfig(min_border_piece_m2=0.0)).segment(rgb, frame, cam, pose)
        assert math.dist(merged.centroid_base[:2], inside.centre_xy) > 0.003
