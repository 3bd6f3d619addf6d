"""Segment objects standing on a mono-coloured table from one RGB-D view.

The paper separates objects from a mono-coloured table with SAM. Our default, TableSegmenter,
does it with geometry first and colour second, which is exact for a simulated depth camera and
cheap on a CPU:

1. Back-project a regular sample of the depth image into the robot base frame and fit the table
   plane with RANSAC around the work cell's prior (table top z = 0), refined by least squares.
   The plane's residual spread is the depth noise the thresholds adapt to. Height above the plane
   is then one fused pass over the image; full 3-D points are computed only where needed.
2. Height above the plane picks object seeds; next to the seeds, pixels a little above the plane
   join them (the bottom rim of the objects' sides), and so do pixels off the table's colour
   (estimated from the table inliers in this very image) where depth cannot decide: no depth, or
   a height inside the noise band of a noisy sensor.
3. Instances are separated on a top-down occupancy grid of the table, not in the image: seen
   from an oblique camera, a tall object in front overlaps one behind it in the image, but on the
   table their footprints stay apart (study objects are at least one inch apart). Objects set
   closer are split by image pieces: the seeds cut at depth jumps, colour edges and seam lines,
   and parted where they span steps in height seen from above.
4. Parts lower than the seeds (a seal's flat flippers, a lion's tail) are reached from each
   object's seeds through pixels a little above the plane (exact depth) or off the table's colour
   (noisy depth, where they join the mask only) and join it.
5. Per object: mask, box, crops (the shared crop_pair), footprint from the object's points
   projected onto the table plane (minAreaRect when box-like, else the rectangle along the
   principal axis: figurines), height above the plane (max), and the centroid as the footprint
   centre at half height, in the base frame. Objects taller than max_object_height_m (the arm)
   are dropped.

A SAM-style model plugs in as a MaskRefiner (prompted with each object's box); the geometry is
still computed from the depth seeds, so a refiner changes masks and crops, not localisation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Callable, Protocol, runtime_checkable

import cv2
import numpy as np

from hiviscont.perception.array_ops import sorted_unique
from hiviscont.perception.camera import CameraIntrinsics, pixel_rays, validate_pose
from hiviscont.perception.crops import CropPair, crop_pair, square_region
from hiviscont.workcell import DEFAULT_WORKCELL


@dataclass(frozen=True)
class Footprint:
    """Extent on the table: length >= width along/across the object's axis turned by yaw (base z)."""

    length: float
    width: float
    height: float
    yaw: float  # radians in (-pi/2, pi/2]; a footprint is symmetric under a half turn


@dataclass(frozen=True)
class ObjectDetection:
    id: int
    bbox_xyxy: tuple[int, int, int, int]  # pixel box, x1 and y1 exclusive
    mask: np.ndarray                      # (H, W) bool
    crops: CropPair
    centroid_base: np.ndarray             # (3,) metres, base frame
    footprint: Footprint
    confidence: float
    pixel_count: int = 0


@dataclass(frozen=True)
class TablePlane:
    """The table top n . p + offset = 0 in the base frame, n pointing up."""

    normal: np.ndarray
    offset: float
    noise_m: float                        # robust spread of the inlier residuals
    colour_rgb: np.ndarray                # median table colour in this image, float32 0..255
    inlier_fraction: float
    # spread of the (median-filtered) height image the thresholds apply to; None: noise_m
    height_noise_m: float | None = None

    @property
    def threshold_noise_m(self) -> float:
        return self.noise_m if self.height_noise_m is None else self.height_noise_m

    def height(self, points: np.ndarray) -> np.ndarray:
        return points @ self.normal.astype(points.dtype) + np.asarray(self.offset, dtype=points.dtype)

    def in_plane_axes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Origin and two in-plane unit axes, the first along base x as far as the tilt allows."""
        n = self.normal
        e1 = np.array([1.0, 0.0, 0.0]) - n[0] * n
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(n, e1)
        return -self.offset * n, e1, e2


@dataclass(frozen=True)
class SegmenterConfig:
    # Heights above the table plane (metres). Tiles are 10 mm tall, so seeds at 4 mm are safe.
    min_object_height_m: float = 0.004
    rim_height_m: float = 0.0002          # next to a seed, this much above the plane is object
    max_object_height_m: float = 0.15     # taller connected things (the arm) are not objects
    height_cap_m: float = 0.25            # points above this never join an object
    noise_factor: float = 4.0             # thresholds never below noise_factor * plane noise
    # Colour distance from the table: chromaticity distance, or brighter by this ratio.
    colour_chroma_distance: float = 0.05
    colour_brightness_ratio: float = 1.5
    rim_radius_px: int = 3                # how far from a seed the rim may reach
    # Parts lower than the seeds (flat flippers, fins) join their object's mask and footprint down
    # to this height, reached from its seeds within low_part_reach_px through such pixels, where
    # depth is exact (plane noise within colour_noise_floor_m); 0 turns it off.
    low_part_height_m: float = 0.0005
    low_part_reach_px: int = 12
    # With noisy depth a low part's height is lost in the noise: off the table's colour, not above
    # the seed height, reached from the seeds within this many pixels; 0: off.
    noisy_low_part_reach_px: int = 12
    # Those parts may also lack depth: a sensor invalidates thin tails and legs at their edges.
    noisy_low_part_without_depth: bool = True
    colour_noise_floor_m: float = 0.0002  # depth noisier than this: colour settles near-table pixels
    # Depth noisier than colour_noise_floor_m is median-filtered over this many pixels (3 or 5;
    # 0: off) before heights are taken: seeds, rims, depth jumps and footprints read the filtered
    # depth, and their thresholds scale with its spread, not the raw one.
    depth_median_px: int = 5
    # Instances on a top-down grid of the table plane.
    grid_cell_m: float = 0.002
    grid_dilation_cells: int = 2          # 4 mm: bridges sparse sampling, keeps 25 mm gaps open
    separation_m: float = 0.0254          # objects are at least one inch apart
    min_footprint_area_m2: float = 1.0e-4  # 1 cm^2: 1.5 dropped a thin figurine (seahorse) in noisy views
    # Objects set closer than the grid dilation bridges: a component that holds two pieces each
    # connected in the image (cut at depth jumps, where one object hides another), each of at
    # least min_split_piece_m2 and apart from the top, is split between them.
    split_close_objects: bool = True
    depth_jump_m: float = 0.003
    chroma_step: float = 0.08             # a chromaticity edge between neighbours that parts two pieces
    min_split_piece_m2: float = 2.5e-4  # 2.5 cm^2: pieces of objects set touching, not a figurine's leg
    max_piece_overlap: float = 0.2        # pieces sharing more of the smaller's cells are one object
    # Pieces below the split size whose cells touch and whose mean chromaticities are within this
    # (L1) count as one piece: a small figurine beside a big one, cut in two by a depth jump
    # (a seahorse's head above its coiled tail); 0: off.
    small_piece_join_chroma: float = 0.08
    min_joined_piece_m2: float = 2.0e-5   # smaller pieces do not join (noise)
    # Joined pieces split from this size when no other piece of their component shares their
    # colour (a patterned figurine's patches of one colour lie all over it); 0: the split size.
    min_joined_split_m2: float = 1.5e-4
    min_border_piece_m2: float = 1.0e-4   # pieces cut by the image frame split from this size (0: as others)
    # With a PieceGrouper: a group of pieces smaller than this is no object of its own and goes
    # with its nearest neighbour.
    min_group_m2: float = 1.0e-4
    # Cut seeds this close to a piece count as its own when its size is taken: a seam line
    # eats both sides of a thin strip (a tile mostly hidden behind a block); 0 turns it off.
    regrow_cut_px: int = 1
    # Top-down height steps: neighbouring grid cells (within level_reach_cells) whose highest
    # seeds differ by more than level_step_m are apart, and the image pieces are parted along
    # them: an oblique camera sees a tile's top run into the face of the block it touches, with
    # no depth jump between them, but from above the two stand at different heights. 0: off.
    level_step_m: float = 0.01
    level_reach_cells: int = 2
    # Two summits on one component's top-down height map, each standing this high above the pass
    # between them, with this much area within that height of its summit, are two objects
    # (figurines set touching: a seahorse beside a pig); 0: off.
    peak_prominence_m: float = 0.01
    min_peak_m2: float = 0.5e-4
    min_area_px: int = 25
    # Table plane fit.
    table_prior_band_m: float = 0.03      # |z| of candidate table points around the prior z = 0
    plane_inlier_m: float = 0.002
    plane_iterations: int = 64
    plane_sample_points: int = 2500
    plane_pixel_stride: int = 4
    reuse_table_plane: bool = True        # keep the plane per camera pose while frames agree
    min_table_points: int = 200
    # Region of interest on the table (base frame x, y); None = the work-cell table.
    roi_min_xy: tuple[float, float] | None = None
    roi_max_xy: tuple[float, float] | None = None
    height_quantile: float = 1.0          # of the seeds' heights, read as the top (1.0 = max) with exact depth
    # With noisy depth: a few pixels of a taller neighbour in a touching object's mask would
    # make the maximum theirs; exact depth keeps the maximum (a figurine's head is few pixels).
    noisy_height_quantile: float = 0.9
    # The top is read from the height image median-filtered over this many pixels (0: unfiltered):
    # the maximum of raw noisy depth is the noise's upper tail, a median keeps a flat top's level.
    top_median_px: int = 3
    rect_fill_min: float = 0.9            # hull/rectangle below this: irregular, principal axis
    crop_size: int = 64
    crop_padding: float = 0.15
    # other detected objects are painted out of each context crop (crops.crop_pair `others`)
    paint_out_others: bool = True
    seed: int = 0

    def roi(self) -> tuple[tuple[float, float], tuple[float, float]]:
        if self.roi_min_xy is not None and self.roi_max_xy is not None:
            return tuple(self.roi_min_xy), tuple(self.roi_max_xy)
        cx, cy = DEFAULT_WORKCELL.table_centre_xy
        sx, sy = DEFAULT_WORKCELL.table_size_xy
        return (cx - sx / 2, cy - sy / 2), (cx + sx / 2, cy + sy / 2)


class SegmentationError(ValueError):
    """The input cannot be segmented (wrong shapes or types, or no table in view)."""


@runtime_checkable
class Segmenter(Protocol):
    """Anything that turns one RGB-D view into object detections."""

    def segment(self, rgb: np.ndarray, depth: np.ndarray, intrinsics, camera_pose: np.ndarray
                ) -> list[ObjectDetection]: ...


@runtime_checkable
class SeamDetector(Protocol):
    """Finds where two objects meet in one view: (H, W) bool of pixels on such a boundary.
    pixel_area_m2: (H, W) area each pixel covers on a surface facing the camera at its depth."""

    def boundaries(self, rgb: np.ndarray, height: np.ndarray, seeds: np.ndarray,
                   pixel_area_m2: np.ndarray | None = None) -> np.ndarray: ...


@runtime_checkable
class FootprintRefiner(Protocol):
    """Where irregular objects stand, from their visible points: (centre_ab, yaw) or (centre_ab,
    yaw, top_m) per query (hiviscont.perception.footprint_net). A refiner with `context_cell_m`
    (not None) and `context_reach_m` attributes gets each query's FootprintContext too: the table
    and raised points within that reach of it, on a grid of that cell."""

    def refine(self, queries: list) -> list[tuple]: ...


@runtime_checkable
class PieceGrouper(Protocol):
    """Which neighbouring pieces of a view are one object (hiviscont.perception.piece_grouping)."""

    contact_px: int    # pieces this close in the image meet
    reach_cells: int   # pieces this close on the top-down grid are neighbours

    def group(self, graph) -> np.ndarray:
        """Group number of each piece 0..max(graph.pieces) of a piece_grouping.PieceGraph: the
        pieces of one object share one."""
        ...


class MaskRefiner(Protocol):
    """Hook for a promptable mask model (SAM-style): one refined mask per prompt box."""

    def refine(self, rgb: np.ndarray, boxes_xyxy: list[tuple[int, int, int, int]],
               coarse_masks: list[np.ndarray]) -> list[np.ndarray]: ...


def validate_inputs(rgb: np.ndarray, depth: np.ndarray, intrinsics) -> CameraIntrinsics:
    intrinsics = CameraIntrinsics.from_any(intrinsics)
    if not isinstance(rgb, np.ndarray) or rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise SegmentationError(f"colour image must be (H, W, 3) uint8, got "
                                f"{getattr(rgb, 'shape', None)} {getattr(rgb, 'dtype', None)}")
    if not isinstance(depth, np.ndarray) or depth.ndim != 2 or not np.issubdtype(depth.dtype, np.floating):
        raise SegmentationError(f"depth must be (H, W) float metres, got "
                                f"{getattr(depth, 'shape', None)} {getattr(depth, 'dtype', None)}")
    if depth.shape != rgb.shape[:2]:
        raise SegmentationError(f"depth is {depth.shape[1]}x{depth.shape[0]} but colour is "
                                f"{rgb.shape[1]}x{rgb.shape[0]}; both must come from the same camera")
    if (intrinsics.height, intrinsics.width) != rgb.shape[:2]:
        raise SegmentationError(f"camera info says {intrinsics.width}x{intrinsics.height} but the images "
                                f"are {rgb.shape[1]}x{rgb.shape[0]}")
    if intrinsics.fx <= 0 or intrinsics.fy <= 0:
        raise SegmentationError("camera intrinsics have non-positive focal length")
    return intrinsics


def _plane_from_triples(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(K, 3, 3) point triples -> unit normals (K, 3) with n_z >= 0 and offsets (K,)."""
    normals = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    norms = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = normals / np.maximum(norms, 1e-12)
    normals *= np.where(normals[:, 2:3] < 0, -1.0, 1.0)
    return normals, -np.einsum("kd,kd->k", normals, p[:, 0])


def fit_table_plane(flat: np.ndarray, colours: np.ndarray, config: SegmenterConfig,
                    rng: np.random.Generator) -> TablePlane:
    """RANSAC plane around the prior z = 0, refined by least squares on its inliers.

    flat: (N, 3) base-frame points (NaN where depth is invalid), colours: (N, 3) uint8 of them.
    """
    (x0, y0), (x1, y1) = config.roi()
    with np.errstate(invalid="ignore"):
        near_prior = (np.abs(flat[:, 2]) < config.table_prior_band_m) & (flat[:, 0] >= x0) & \
            (flat[:, 0] <= x1) & (flat[:, 1] >= y0) & (flat[:, 1] <= y1)
    candidates = np.flatnonzero(near_prior)
    if candidates.size < config.min_table_points:
        raise SegmentationError(
            f"no table in view: only {candidates.size} depth points lie near the table top z = 0 "
            f"(need {config.min_table_points}); check the camera pose and the depth image")
    if candidates.size > config.plane_sample_points:
        candidates = candidates[rng.integers(0, candidates.size, size=config.plane_sample_points)]
    sample = flat[candidates].astype(np.float64)
    triples = sample[rng.integers(0, len(sample), size=(config.plane_iterations, 3))]
    normals, offsets = _plane_from_triples(triples)
    # Keep near-horizontal hypotheses only: the table, not a block's side face.
    horizontal = normals[:, 2] > np.cos(np.deg2rad(20.0))
    if not horizontal.any():
        normals, offsets = np.array([[0.0, 0.0, 1.0]]), np.array([0.0])
    else:
        normals, offsets = normals[horizontal], offsets[horizontal]
    residuals = np.abs(sample @ normals.T + offsets)
    best = int(np.argmax((residuals < config.plane_inlier_m).sum(axis=0)))
    normal, offset = normals[best], offsets[best]
    for _ in range(2):  # least squares on the inliers, twice to let the inlier set settle
        inliers = np.abs(sample @ normal + offset) < config.plane_inlier_m
        if inliers.sum() < 3:
            break
        inlier_points = sample[inliers]
        centre = inlier_points.mean(axis=0)
        _, _, vt = np.linalg.svd(inlier_points - centre, full_matrices=False)
        normal = vt[2] if vt[2, 2] > 0 else -vt[2]
        offset = -float(normal @ centre)
    residual = sample @ normal + offset
    inliers = np.abs(residual) < config.plane_inlier_m
    if inliers.sum() < config.min_table_points // 4:
        raise SegmentationError("no table plane found: too few depth points agree on a plane near z = 0")
    spread = float(1.4826 * np.median(np.abs(residual[inliers] - np.median(residual[inliers]))))
    table_colour = np.median(colours[candidates[inliers]].astype(np.float32), axis=0)
    return TablePlane(normal=normal, offset=offset, noise_m=spread, colour_rgb=table_colour,
                      inlier_fraction=float(inliers.mean()))


def colour_differs(rgb_pixels: np.ndarray, table_colour: np.ndarray, config: SegmenterConfig) -> np.ndarray:
    """(N, 3) uint8 pixels -> bool: not the table's colour, ignoring shading (shadows stay table)."""
    table = table_colour.astype(np.float32) + 1.0
    table_chroma = table / table.sum()
    # per channel: numpy's reductions over a trailing axis of three are slow
    red, green, blue = (rgb_pixels[:, channel].astype(np.float32) + 1.0 for channel in range(3))
    brightness = red + green + blue
    distance_sq = ((red / brightness - table_chroma[0]) ** 2 + (green / brightness - table_chroma[1]) ** 2
                   + (blue / brightness - table_chroma[2]) ** 2)
    return ((distance_sq > np.float32(config.colour_chroma_distance) ** 2)
            | (brightness > config.colour_brightness_ratio * table.sum()))


def linear_quantile(values: np.ndarray, q: float) -> float:
    """float(np.quantile(values, q)) of a non-empty 1-D array (numpy's default linear method, NaN
    if any value is), without the general function's overhead, paid once per object and frame."""
    last = values.size - 1
    virtual = last * q
    below = int(np.floor(virtual))
    above = min(below + 1, last)
    ordered = np.partition(values, sorted({0, below, above, last}))
    if np.isnan(ordered[last]):
        return float("nan")
    a, b = ordered[below], ordered[above]
    gamma = virtual - below
    # numpy's interpolation, from the nearer end (exact at gamma 0 and 1)
    return float(b - (b - a) * (1 - gamma)) if gamma >= 0.5 else float(a + (b - a) * gamma)


def _wrap_half_turn(angle: float) -> float:
    """Wrap to (-pi/2, pi/2]."""
    wrapped = (float(angle) + math.pi / 2) % math.pi - math.pi / 2
    return math.pi / 2 if abs(wrapped + math.pi / 2) < 1e-9 else wrapped


def _min_area_rect(points: np.ndarray) -> tuple[np.ndarray, float, float, float]:
    rect = cv2.minAreaRect(points)
    corners = cv2.boxPoints(rect).astype(np.float64)
    side_a = corners[1] - corners[0]
    side_b = corners[2] - corners[1]
    len_a, len_b = float(np.linalg.norm(side_a)), float(np.linalg.norm(side_b))
    long_side = side_a if len_a >= len_b else side_b
    yaw = _wrap_half_turn(float(np.arctan2(long_side[1], long_side[0])))
    return corners.mean(axis=0), max(len_a, len_b), min(len_a, len_b), yaw


def _row_extremes(plane_ab: np.ndarray, row_m: float = 0.00025) -> np.ndarray:
    """The leftmost and rightmost point of each thin row (row_m) of in-plane points: the convex
    hull of these is the hull of all points to within row_m, at a fraction of the cost."""
    points = np.asarray(plane_ab, dtype=np.float32)
    if len(points) < 200:
        return np.ascontiguousarray(points)
    rows = ((points[:, 1] - points[:, 1].min()) / row_m).astype(np.intp)
    count = int(rows.max()) + 1
    low = np.full(count, np.inf, dtype=np.float32)
    high = np.full(count, -np.inf, dtype=np.float32)
    np.minimum.at(low, rows, points[:, 0])
    np.maximum.at(high, rows, points[:, 0])
    occupied = np.isfinite(low)
    y = (np.flatnonzero(occupied) + 0.5) * row_m + points[:, 1].min()
    return np.ascontiguousarray(np.concatenate([np.stack([low[occupied], y], axis=1),
                                                np.stack([high[occupied], y], axis=1)]), dtype=np.float32)


ISOTROPIC_RATIO = 0.8  # footprint second moments this close: no principal axis


def footprint_of_points(plane_ab: np.ndarray, cell_m: float = 0.002, min_fill: float = 0.9
                        ) -> tuple[np.ndarray, float, float, float]:
    """Footprint of in-plane points -> centre (2,), length >= width, yaw of the length axis
    (footprint_and_shape without the shape)."""
    return footprint_and_shape(plane_ab, cell_m, min_fill)[:4]


def footprint_and_shape(plane_ab: np.ndarray, cell_m: float = 0.002, min_fill: float = 0.9
                        ) -> tuple[np.ndarray, float, float, float, bool]:
    """Footprint of in-plane points -> centre (2,), length >= width, yaw of the length axis, and
    whether it is box-like.

    Box-like footprints (the convex hull fills at least min_fill of the minimum-area rectangle,
    whatever the sampling density) use that rectangle, exact for blocks. Irregular ones
    (figurines: legs, necks, tails) use the rectangle along the principal axis of the occupied
    area, which follows an animal's body axis where the minimum-area rectangle would turn towards
    a neck or a tail. Measured on simulated scenes: blocks fill >= 0.98 (5th percentile), zoo
    figurines <= 0.83 (95th percentile).
    """
    hull = cv2.convexHull(_row_extremes(plane_ab).reshape(-1, 1, 2))
    centre, length, width, yaw = _min_area_rect(hull)
    if cv2.contourArea(hull) >= min_fill * length * width or len(plane_ab) < 10:
        return centre, length, width, yaw, True
    cells = np.floor(plane_ab / cell_m).astype(np.int64)
    first = cells.min(axis=0)
    cells -= first
    span = int(cells[:, 1].max()) + 1
    occupied = sorted_unique(cells[:, 0] * span + cells[:, 1])
    # Cell centres weigh the area evenly, however densely the camera sampled each part.
    cell_centres = (np.stack([occupied // span, occupied % span], axis=1) + first + 0.5) * cell_m
    mean = cell_centres.mean(axis=0)
    values, vectors = np.linalg.eigh(np.cov((cell_centres - mean).T))
    if values[0] >= ISOTROPIC_RATIO * values[1]:
        # As long as it is wide (a square block whose noisy outline fills less of its rectangle):
        # no principal axis to follow, the rectangle's sides are the better heading.
        return centre, length, width, yaw, False
    axis = vectors[:, 1]
    principal = float(np.arctan2(axis[1], axis[0]))
    rotation = np.array([[np.cos(principal), -np.sin(principal)], [np.sin(principal), np.cos(principal)]])
    local = (plane_ab - mean) @ rotation
    lo, hi = local.min(axis=0), local.max(axis=0)
    centre = mean + rotation @ ((lo + hi) / 2)
    extent = hi - lo
    if extent[1] > extent[0]:
        principal += np.pi / 2
    return centre, float(extent.max()), float(extent.min()), _wrap_half_turn(principal), False


class DepthView:
    """One depth image with lazy back-projection: base-frame points only for the pixels asked for.

    Back-projecting all 300k pixels costs more than the rest of the pipeline; the plane fit needs
    a sample, and only pixels above the table need their x, y.
    """

    def __init__(self, depth: np.ndarray, rays: tuple[np.ndarray, np.ndarray], pose: np.ndarray):
        z = depth.astype(np.float32, copy=False).reshape(-1)
        with np.errstate(invalid="ignore"):
            self.z = np.where(np.isfinite(z) & (z > 0), z, np.float32(np.nan))
        self.shape = depth.shape
        self.x_over_z, self.y_over_z = rays
        self.rotation = pose[:3, :3].astype(np.float32)
        self.translation = pose[:3, 3].astype(np.float32)

    def strided_index(self, stride: int) -> np.ndarray:
        rows = np.arange(0, self.shape[0], stride)
        cols = np.arange(0, self.shape[1], stride)
        return (rows[:, None] * self.shape[1] + cols[None, :]).reshape(-1)

    def valid(self, index: np.ndarray) -> np.ndarray:
        return np.isfinite(self.z[index])

    def points(self, index: np.ndarray) -> np.ndarray:
        """(N, 3) float32 base-frame points of the flat pixel indices (NaN without depth)."""
        z = self.z[index]
        optical = np.stack([self.x_over_z[index] * z, self.y_over_z[index] * z, z], axis=1)
        return optical @ self.rotation.T + self.translation

    def _linear_coefficients(self, weights: np.ndarray, constant: float) -> tuple[np.float32, ...]:
        """w . p_base + c = (a x/z + b y/z + c') z + e for p_base = R (x/z, y/z, 1) z + t."""
        w = np.asarray(weights, dtype=np.float64)
        a, b, c = w @ self.rotation.astype(np.float64)
        e = w @ self.translation.astype(np.float64) + constant
        return np.float32(a), np.float32(b), np.float32(c), np.float32(e)

    def linear(self, weights: np.ndarray, constant: float, index: np.ndarray | None = None) -> np.ndarray:
        """w . p_base + c of the pixels (all of them when index is None) without building points."""
        if index is None:
            return self._linear_of(weights, constant, self.x_over_z, self.y_over_z, self.z)
        return self._linear_of(weights, constant, self.x_over_z[index], self.y_over_z[index], self.z[index])

    def _linear_of(self, weights: np.ndarray, constant: float, x_over_z: np.ndarray, y_over_z: np.ndarray,
                   z: np.ndarray) -> np.ndarray:
        a, b, c, e = self._linear_coefficients(weights, constant)
        values = x_over_z * a
        values += y_over_z * b
        values += c
        values *= z
        values += e
        return values

    def table_depth(self, table: TablePlane) -> np.ndarray:
        """Depth of the table plane along every pixel's ray (0 where the ray misses it)."""
        a, b, c, e = self._linear_coefficients(table.normal, table.offset)
        with np.errstate(divide="ignore", invalid="ignore"):
            table_z = -e / (self.x_over_z * a + self.y_over_z * b + c)
        return np.where(np.isfinite(table_z) & (table_z > 0), table_z, 0.0)

    def median_filtered(self, table: TablePlane, size_px: int, table_depth: np.ndarray | None = None
                        ) -> "DepthView":
        """This view with depth median-filtered over size_px; invalid pixels enter the filter as
        the table's depth (the projector's shadow falls on the far surface) and stay invalid.
        table_depth: table_depth(table), when the caller keeps it."""
        valid = np.isfinite(self.z)
        filled = np.where(valid, self.z, self.table_depth(table) if table_depth is None else table_depth)
        smoothed = cv2.medianBlur(filled.astype(np.float32).reshape(self.shape), size_px).reshape(-1)
        smoothed[~valid] = np.nan
        view = DepthView.__new__(DepthView)
        view.z, view.shape = smoothed, self.shape
        view.x_over_z, view.y_over_z = self.x_over_z, self.y_over_z
        view.rotation, view.translation = self.rotation, self.translation
        return view

    def height_image(self, table: TablePlane) -> np.ndarray:
        """Height above the table plane of every pixel, (H, W) float32, in one fused pass."""
        return self.linear(table.normal, table.offset).reshape(self.shape)

    def base_xy(self, index: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return (self.linear(np.array([1.0, 0.0, 0.0]), 0.0, index),
                self.linear(np.array([0.0, 1.0, 0.0]), 0.0, index))

    def plane_coordinates(self, index: np.ndarray, table: TablePlane) -> np.ndarray:
        """(N, 2) float32 coordinates of the pixels' points projected onto the table plane."""
        origin, e1, e2 = table.in_plane_axes()
        rays = self.x_over_z[index], self.y_over_z[index], self.z[index]   # gathered once for both axes
        return np.stack([self._linear_of(e1, -float(e1 @ origin), *rays),
                         self._linear_of(e2, -float(e2 @ origin), *rays)], axis=1)


def image_pieces(seeds: np.ndarray, depth: np.ndarray, jump_m: float, rgb: np.ndarray | None = None,
                 chroma_step: float = 0.0, boundaries: np.ndarray | None = None, regrow_px: int = 0) -> np.ndarray:
    """Labels of the seeds' 8-connected pieces in the image once every pixel just beyond a depth
    jump (a neighbour nearer by more than jump_m: where one surface hides another) is cut out,
    and, with `rgb`, every pixel whose chromaticity differs from a neighbour's by more than
    chroma_step (L1; shading changes brightness, not chromaticity, so an object's faces stay one);
    `boundaries` (bool, H x W): further pixels to cut, where objects meet (a SeamDetector's).
    regrow_px > 0: cut seeds within regrow_px 4-connected steps of a piece then join it."""
    all_seeds = seeds
    if boundaries is not None:
        seeds = seeds & ~boundaries
    rows, cols = np.flatnonzero(seeds.any(axis=1)), np.flatnonzero(seeds.any(axis=0))
    pieces = np.zeros(seeds.shape, dtype=np.int32)
    if rows.size == 0:
        return pieces
    # only the seeds' bounding box (plus a pixel) is looked at
    r0, r1 = max(rows[0] - 1, 0), min(rows[-1] + 2, seeds.shape[0])
    c0, c1 = max(cols[0] - 1, 0), min(cols[-1] + 2, seeds.shape[1])
    pieces[r0:r1, c0:c1] = _pieces_in_box(seeds[r0:r1, c0:c1], depth[r0:r1, c0:c1], jump_m,
                                          None if rgb is None else rgb[r0:r1, c0:c1], chroma_step)
    if regrow_px > 0:  # each step reaches a pixel further out than the box of uncut seeds
        reach = (slice(max(r0 - regrow_px + 1, 0), r1 + regrow_px - 1),
                 slice(max(c0 - regrow_px + 1, 0), c1 + regrow_px - 1))
        for _ in range(regrow_px):
            _rejoin_step(pieces[reach], all_seeds[reach])
    return pieces


def _rejoin_step(pieces: np.ndarray, seeds: np.ndarray) -> None:
    """Cut seeds (seeds with piece 0) beside a piece (4-connected) join it, in place; beside
    several, the first of up, down, left, right."""
    ys, xs = np.nonzero(seeds & (pieces == 0))
    if ys.size == 0:
        return
    height, width = pieces.shape
    joined = np.zeros(ys.size, dtype=pieces.dtype)
    for dy, dx in ((-1, 0), (1, 0), (0, -1), (0, 1)):
        y, x = ys + dy, xs + dx
        inside = (y >= 0) & (y < height) & (x >= 0) & (x < width)
        neighbour = np.zeros(ys.size, dtype=pieces.dtype)
        neighbour[inside] = pieces[y[inside], x[inside]]
        joined = np.where(joined == 0, neighbour, joined)
    pieces[ys, xs] = joined


def _pieces_in_box(seeds: np.ndarray, depth: np.ndarray, jump_m: float, rgb: np.ndarray | None,
                   chroma_step: float) -> np.ndarray:
    # the cuts are read at the seeds only: computed there, from each seed's 4 neighbours (a
    # missing neighbour at the image's edge is the seed itself, which changes no minimum or step)
    height, width = seeds.shape
    at = np.flatnonzero(seeds)
    rows, cols = np.divmod(at, width)
    neighbours = (np.where(rows > 0, at - width, at), np.where(rows < height - 1, at + width, at),
                  np.where(cols > 0, at - 1, at), np.where(cols < width - 1, at + 1, at))
    z = np.where(np.isfinite(depth), depth, np.inf).astype(np.float32, copy=False).reshape(-1)
    own = z[at]
    nearest = own.copy()
    for index in neighbours:
        np.minimum(nearest, z[index], out=nearest)
    with np.errstate(invalid="ignore"):  # inf - inf where neither pixel has depth: no cut
        cut = own - nearest > jump_m
    if rgb is not None and chroma_step > 0:
        blurred = cv2.blur(rgb, (3, 3)).reshape(-1, 3)  # sensor noise is not an edge

        def chroma_at(index):
            colour = blurred[index].astype(np.float32)
            total = np.maximum(colour[:, 0] + colour[:, 1] + colour[:, 2], 1.0)
            return [colour[:, k] / total for k in range(3)]

        centre = chroma_at(at)
        step = np.zeros(at.size, dtype=np.float32)
        for index in neighbours:
            other = chroma_at(index)
            difference = np.abs(other[0] - centre[0]) + np.abs(other[1] - centre[1]) + np.abs(other[2] - centre[2])
            np.maximum(step, difference, out=step)
        cut |= step > chroma_step
    kept = np.zeros(seeds.size, dtype=np.uint8)
    kept[at[~cut]] = 1
    _, pieces = cv2.connectedComponents(kept.reshape(seeds.shape), connectivity=8)
    return pieces


def height_levels(grid_ij: np.ndarray, seed_heights: np.ndarray, step_m: float, reach_cells: int
                  ) -> np.ndarray:
    """Per seed, the label of its grid cell's level: occupied cells joined when within
    reach_cells of each other (Chebyshev) and their highest seeds differ by at most step_m."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    # cells numbered in flat order on a grid padded by reach_cells, so offsets need no bounds checks
    index_grid = np.full((int(grid_ij[:, 1].max()) + 1 + 2 * reach_cells,
                          int(grid_ij[:, 0].max()) + 1 + 2 * reach_cells), -1, dtype=np.int64)
    seed_i, seed_j = grid_ij[:, 1] + reach_cells, grid_ij[:, 0] + reach_cells
    index_grid[seed_i, seed_j] = 0
    cell_i, cell_j = np.nonzero(index_grid == 0)
    index_grid[cell_i, cell_j] = np.arange(cell_i.size)
    cell_of_seed = index_grid[seed_i, seed_j]
    top = np.full(cell_i.size, -np.inf, dtype=np.float64)
    np.maximum.at(top, cell_of_seed, np.nan_to_num(seed_heights.astype(np.float64), nan=-np.inf))
    # each pair of offsets once: all at a time
    offsets = np.array([(di, dj) for di in range(0, reach_cells + 1) for dj in range(-reach_cells, reach_cells + 1)
                        if di > 0 or dj > 0], dtype=np.int64)
    other = index_grid[cell_i[:, None] + offsets[:, 0], cell_j[:, None] + offsets[:, 1]]
    a, slot = np.nonzero(other >= 0)
    b = other[a, slot]
    near = np.abs(top[a] - top[b]) <= step_m
    a, b = a[near], b[near]
    graph = coo_matrix((np.ones(a.size, dtype=np.int8), (a, b)), shape=(cell_i.size, cell_i.size))
    _, level_of_cell = connected_components(graph, directed=False)
    return level_of_cell[cell_of_seed] + 1


def part_pieces_by_level(pieces: np.ndarray, levels: np.ndarray) -> np.ndarray:
    """Pieces (per seed, 0 = cut) subdivided where a piece spans several levels, renumbered
    1..n with 0 kept for cut seeds."""
    combined = np.where(pieces > 0, pieces.astype(np.int64) * (int(levels.max()) + 1) + levels, 0)
    values, labels = np.unique(combined, return_inverse=True)
    return (labels + (values[0] != 0)).astype(np.int32)


def join_small_pieces(cells_of: dict[int, np.ndarray], piece_chroma: np.ndarray, grid_shape: tuple[int, int],
                      max_chroma: float) -> list[tuple[np.ndarray, np.ndarray]]:
    """(cells, pieces) of each union of two or more pieces whose cells touch (8-neighbours on
    the grid, flat indices) and whose mean chromaticities are within max_chroma (L1) of a
    member's."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    pieces = np.fromiter(cells_of, dtype=np.int64)
    all_cells = np.concatenate([cells_of[int(p)] for p in pieces])
    number_of_cell = np.repeat(np.arange(pieces.size), [cells_of[int(p)].size for p in pieces])
    owner = np.full(grid_shape[0] * grid_shape[1], -1, dtype=np.int64)  # a piece per cell (any)
    owner[all_cells] = number_of_cell
    width = grid_shape[1]
    pairs = []
    for offset in (1, width - 1, width, width + 1):  # half the neighbourhood: each pair once
        neighbour = owner[np.minimum(all_cells + offset, owner.size - 1)]
        apart = (neighbour >= 0) & (neighbour != number_of_cell)
        pairs.append(number_of_cell[apart] * pieces.size + neighbour[apart])
    a, b = np.divmod(sorted_unique(np.concatenate(pairs)), pieces.size)
    close = np.abs(piece_chroma[pieces[a]] - piece_chroma[pieces[b]]).sum(axis=1) <= max_chroma
    graph = coo_matrix((np.ones(int(close.sum()), dtype=np.int8), (a[close], b[close])),
                       shape=(pieces.size, pieces.size))
    count, union_of = connected_components(graph, directed=False)
    members = np.bincount(union_of, minlength=count)
    return [(sorted_unique(np.concatenate([cells_of[int(p)] for p in pieces[union_of == union]])),
             pieces[union_of == union]) for union in np.flatnonzero(members > 1)]


def split_by_pieces(labels: np.ndarray, count: int, grid_ij: np.ndarray, pieces: np.ndarray,
                    min_piece_cells: int, max_overlap: float, piece_min_cells: np.ndarray | None = None,
                    piece_chroma: np.ndarray | None = None, join_chroma: float = 0.0,
                    min_join_cells: int = 1, joined_piece_cells: int = 0) -> tuple[int, np.ndarray]:
    """Split grid components that hold several objects set close: each component's big image
    pieces (at least min_piece_cells occupied cells, or piece_min_cells[piece]) are grouped when
    their cells overlap by more than max_overlap of the smaller (parts of one object seen apart,
    e.g. under an arch); with two or more groups, every cell of the component goes to the nearest
    group. With piece_chroma (mean chromaticity per piece) and join_chroma > 0, smaller pieces
    (from min_join_cells) that touch and share a colour count as one piece when together they are
    big (join_small_pieces), or from joined_piece_cells when no other piece of their component
    has their colour. Returns (count, labels)."""
    from scipy import ndimage

    shape = labels.shape
    flat_cells = grid_ij[:, 1] * shape[1] + grid_ij[:, 0]
    cells_of: dict[int, np.ndarray] = {}
    order = np.argsort(pieces, kind="stable")
    bounds = np.searchsorted(pieces[order], np.arange(pieces.max() + 2))
    small_cells: dict[int, np.ndarray] = {}
    for piece in range(1, int(pieces.max()) + 1):
        cells = sorted_unique(flat_cells[order[bounds[piece]:bounds[piece + 1]]])
        if cells.size >= (min_piece_cells if piece_min_cells is None else piece_min_cells[piece]):
            cells_of[piece] = cells
        elif join_chroma > 0 and cells.size >= min_join_cells:
            small_cells[piece] = cells
    if join_chroma > 0 and piece_chroma is not None and len(small_cells) > 1:
        next_piece = first_joined = int(pieces.max()) + 1
        component_of: dict[int, int] = {}
        for cells, members in join_small_pieces(small_cells, piece_chroma, shape, join_chroma):
            keep = cells.size >= min_piece_cells
            if not keep and joined_piece_cells and cells.size >= joined_piece_cells:
                # smaller, but the only part of its colour in its component: not a patch of a
                # patterned figurine whose other patches of that colour lie elsewhere on it
                if not component_of:  # the image pieces only, not the joined ones added here
                    component_of = {p: int(np.bincount(labels.reshape(-1)[c]).argmax())
                                    for p, c in {**cells_of, **small_cells}.items() if p < first_joined}
                component, colour = component_of[int(members[0])], piece_chroma[members].mean(axis=0)
                others = np.array([p for p, c in component_of.items() if c == component], dtype=np.int64)
                others = others[~np.isin(others, members)]
                keep = not bool((np.abs(piece_chroma[others] - colour).sum(axis=1) <= join_chroma).any())
            if keep:
                cells_of[next_piece] = cells
                next_piece += 1
    by_component: dict[int, list[int]] = {}
    for piece, cells in cells_of.items():
        component = int(np.bincount(labels.reshape(-1)[cells]).argmax())
        by_component.setdefault(component, []).append(piece)
    out = labels.copy()
    next_label = count
    for component, members in by_component.items():
        if len(members) < 2 or component == 0:
            continue
        groups: list[set[int]] = []
        for piece in members:  # union of pieces that share cells
            joined = [g for g in groups if any(
                np.intersect1d(cells_of[piece], cells_of[other], assume_unique=True).size
                > max_overlap * min(cells_of[piece].size, cells_of[other].size) for other in g)]
            merged = {piece}.union(*joined)
            groups = [g for g in groups if g not in joined] + [merged]
        if len(groups) < 2:
            continue
        seeds_mask = np.zeros(labels.size, dtype=np.int32)
        for number, group in enumerate(groups, start=1):
            for piece in group:
                seeds_mask[cells_of[piece]] = number
        _, (ni, nj) = ndimage.distance_transform_edt(seeds_mask.reshape(shape) == 0, return_indices=True)
        nearest = seeds_mask.reshape(shape)[ni, nj]
        inside = labels == component
        for number in range(1, len(groups) + 1):
            out[inside & (nearest == number)] = next_label
            next_label += 1
    return _renumbered(labels, count, out, next_label)


def _renumbered(labels: np.ndarray, count: int, out: np.ndarray, next_label: int) -> tuple[int, np.ndarray]:
    """(count, labels) of a split: the labels unchanged when nothing split, else out renumbered
    1..n (0 kept)."""
    if next_label == count:
        return count, labels
    used = sorted_unique(out)
    remap = np.zeros(next_label, dtype=np.int32)
    nonzero = used[used > 0]
    remap[nonzero] = np.arange(1, nonzero.size + 1, dtype=np.int32)
    return int(nonzero.size + 1), remap[out]


def split_by_height_peaks(labels: np.ndarray, count: int, grid_ij: np.ndarray, seed_heights: np.ndarray,
                          occupied: np.ndarray, min_prominence_m: float, min_peak_cells: int,
                          reach_cells: int) -> tuple[int, np.ndarray]:
    """Split grid components whose top-down height map (the highest seed per occupied cell) holds
    two or more peaks that each stand at least min_prominence_m above the pass to any higher
    peak, with at least min_peak_cells within min_prominence_m of their summit: two figurines set
    touching, seen from above as two summits with a valley between. The peaks are the domes of
    the h-maxima transform (morphological reconstruction of the map lowered by the prominence
    under the map); cells within reach_cells (Chebyshev) are neighbours, which bridges cells an
    oblique camera does not see. Every cell of the component goes to the nearest peak.
    Returns (count, labels)."""
    from scipy import ndimage

    shape = labels.shape
    top = np.zeros(shape, dtype=np.float32)
    np.maximum.at(top, (grid_ij[:, 1], grid_ij[:, 0]),
                  np.maximum(np.nan_to_num(seed_heights.astype(np.float32), nan=0.0), 0.0))
    kernel = np.ones((2 * reach_cells + 1,) * 2, np.uint8)
    boxes = []
    for component, box in enumerate(ndimage.find_objects(labels), start=1):
        if box is None:
            continue
        cells = (labels[box] == component) & occupied[box]
        # two domes need cells min_prominence_m apart in height (a tile's map spans less)
        if int(cells.sum()) >= 2 * min_peak_cells and float(np.ptp(top[box][cells])) >= min_prominence_m:
            boxes.append((component, box))
    out = labels.copy()
    next_label = count
    if not boxes:
        return count, labels
    # every component's map side by side on one canvas, far enough apart that no dilation reaches
    # across: one reconstruction for all of them
    gap = 2 * reach_cells + 2
    offsets = np.cumsum([0] + [box[1].stop - box[1].start + gap for _, box in boxes])
    canvas = np.zeros((max(box[0].stop - box[0].start for _, box in boxes), int(offsets[-1])), np.float32)
    for (component, box), offset in zip(boxes, offsets):
        h, w = box[0].stop - box[0].start, box[1].stop - box[1].start
        cells = (labels[box] == component) & occupied[box]
        canvas[:h, offset:offset + w] = np.where(cells, top[box], 0.0)
    reconstructed = np.maximum(canvas - np.float32(min_prominence_m), 0.0)
    for step in range(4 * max(canvas.shape)):  # reconstruction by dilation, to stability
        grown = np.minimum(cv2.dilate(reconstructed, kernel), canvas)
        if step % 4 == 3 and np.array_equal(grown, reconstructed):
            break
        reconstructed = grown
    dome = canvas - reconstructed
    domes = (canvas > 0) & (dome > 1e-6)
    count_domes, dome_labels = cv2.connectedComponents(cv2.dilate(domes.view(np.uint8), kernel), connectivity=8)
    dome_labels = np.where(domes, dome_labels, 0)
    sizes = np.bincount(dome_labels.reshape(-1), minlength=count_domes)
    summit = np.zeros(count_domes, dtype=np.float32)
    np.maximum.at(summit, dome_labels.reshape(-1), dome.reshape(-1))
    prominent = (summit >= min_prominence_m - 1e-6) & (sizes >= min_peak_cells)
    prominent[0] = False
    for (component, box), offset in zip(boxes, offsets):
        h, w = box[0].stop - box[0].start, box[1].stop - box[1].start
        local = dome_labels[:h, offset:offset + w]
        peaks = [d for d in sorted_unique(local) if prominent[d]]
        if len(peaks) < 2:
            continue
        marks = np.zeros(local.shape, dtype=np.int32)
        for number, d in enumerate(peaks, start=1):
            marks[local == d] = number
        _, (ni, nj) = ndimage.distance_transform_edt(marks == 0, return_indices=True)
        nearest = marks[ni, nj]
        inside = labels[box] == component
        region = out[box]
        for number in range(1, len(peaks) + 1):
            region[inside & (nearest == number)] = next_label
            next_label += 1
    return _renumbered(labels, count, out, next_label)


class TableSegmenter:
    """Default segmenter: depth height above the calibrated table plane, plus table colour."""

    def __init__(self, config: SegmenterConfig | None = None, refiner: MaskRefiner | None = None,
                 seams: SeamDetector | None = None, footprints: FootprintRefiner | None = None,
                 grouper: PieceGrouper | None = None):
        self.config = config or SegmenterConfig()
        self.seams = seams
        self.footprints = footprints
        self.grouper = grouper
        for name in ("top_median_px", "depth_median_px"):
            if getattr(self.config, name) not in (0, 3, 5):
                raise ValueError(f"{name} must be 0 (off), 3 or 5, not {getattr(self.config, name)}")
        for name in ("height_quantile", "noisy_height_quantile"):
            if not 0.0 < getattr(self.config, name) <= 1.0:
                raise ValueError(f"{name} must be in (0, 1], not {getattr(self.config, name)}")
        if self.config.small_piece_join_chroma < 0 or self.config.min_joined_split_m2 < 0:
            raise ValueError("small_piece_join_chroma and min_joined_split_m2 must be >= 0 (0: off), not "
                             f"{self.config.small_piece_join_chroma} and {self.config.min_joined_split_m2}")
        if self.config.peak_prominence_m < 0 or self.config.min_peak_m2 < 0:
            raise ValueError("peak_prominence_m and min_peak_m2 must be >= 0 (0: off), not "
                             f"{self.config.peak_prominence_m} and {self.config.min_peak_m2}")
        if self.config.level_step_m < 0 or self.config.level_reach_cells < 1:
            raise ValueError("level_step_m must be >= 0 (0: off) and level_reach_cells >= 1, not "
                             f"{self.config.level_step_m} and {self.config.level_reach_cells}")
        self.refiner = refiner
        self.last_table: TablePlane | None = None
        self._ray_cache: tuple[CameraIntrinsics, tuple[np.ndarray, np.ndarray]] | None = None
        # Table planes calibrated per camera pose: a static camera recalibrates only when a
        # frame stops agreeing with its plane.
        self._plane_cache: dict[tuple[bytes, CameraIntrinsics], TablePlane] = {}
        self._table_depth_cache: dict[tuple, np.ndarray] = {}

    def with_config(self, **changes) -> "TableSegmenter":
        return TableSegmenter(replace(self.config, **changes), self.refiner, self.seams, self.footprints, self.grouper)

    def segment(self, rgb: np.ndarray, depth: np.ndarray, intrinsics, camera_pose: np.ndarray
                ) -> list[ObjectDetection]:
        view, table, height = self._heights(rgb, depth, intrinsics, camera_pose)
        seeds, candidates = self._foreground(rgb, view, height, table)
        intrinsics = CameraIntrinsics.from_any(intrinsics)
        labels, count, seed_ab = self._instances(view, table, seeds, candidates, rgb, height, intrinsics)
        if count == 0:
            return []
        low_index = self._low_parts(rgb, height, table, labels, seeds)
        seed_index = np.flatnonzero(seeds)
        # colour finds noisy low parts, not where they are: colour and depth disagree at an
        # object's far edge (the table behind), so they join the mask and not the footprint
        if low_index.size and self._exact_depth(table):
            seed_index = np.concatenate([seed_index, low_index])
            seed_ab = np.concatenate([seed_ab, view.plane_coordinates(low_index, table).astype(seed_ab.dtype)])
        return self._describe(rgb, height, table, labels, count, seed_index, seed_ab, view, intrinsics)

    def heights_and_seeds(self, rgb: np.ndarray, depth: np.ndarray, intrinsics, camera_pose: np.ndarray
                          ) -> tuple[np.ndarray, np.ndarray]:
        """The height image (NaN without depth) and the object seeds segment() starts from: what a
        SeamDetector is given, exposed for training one."""
        view, table, height = self._heights(rgb, depth, intrinsics, camera_pose)
        return height, self._foreground(rgb, view, height, table)[0]

    def _heights(self, rgb: np.ndarray, depth: np.ndarray, intrinsics, camera_pose: np.ndarray
                 ) -> tuple["DepthView", TablePlane, np.ndarray]:
        config = self.config
        intrinsics = validate_inputs(rgb, depth, intrinsics)
        try:
            pose = validate_pose(camera_pose)
        except ValueError as error:
            raise SegmentationError(str(error)) from error
        rng = np.random.default_rng(config.seed)
        view = DepthView(depth, self._rays(intrinsics), pose)
        key = (pose.tobytes(), intrinsics)
        table = self._plane_cache.get(key) if config.reuse_table_plane else None
        if table is not None:
            table = self._verify_plane(table, view, rgb)
        if table is None:
            sample_index = view.strided_index(config.plane_pixel_stride)
            table = fit_table_plane(view.points(sample_index), rgb.reshape(-1, 3)[sample_index], config, rng)
            if len(self._plane_cache) >= 8:
                self._plane_cache.clear()
            self._plane_cache[key] = table
        if config.depth_median_px and not self._exact_depth(table):
            # the table's depth per pixel depends on the camera and the plane only: kept
            depth_key = (key, table.normal.tobytes(), float(table.offset))
            table_depth = self._table_depth_cache.get(depth_key)
            if table_depth is None:
                if len(self._table_depth_cache) >= 8:
                    self._table_depth_cache.clear()
                table_depth = self._table_depth_cache[depth_key] = view.table_depth(table)
            view = view.median_filtered(table, config.depth_median_px, table_depth)
            table = replace(table, height_noise_m=self._height_spread(table, view))
        self.last_table = table
        return view, table, view.height_image(table)  # heights NaN where depth is invalid

    def _low_parts(self, rgb: np.ndarray, height: np.ndarray, table: TablePlane, labels: np.ndarray,
                   seeds: np.ndarray) -> np.ndarray:
        """Pixels of parts lower than the seed height (a seal's flippers, fins, hooves) reached from
        an object's seeds: with exact depth through pixels above low_part_height_m, with noisy
        depth through pixels off the table's colour. They join its label (and, with exact depth,
        its footprint). Labels is updated in place; returns the pixels' flat indices."""
        config = self.config
        min_height, _ = self._thresholds(table)
        exact = self._exact_depth(table)
        # with a noisy sensor a millimetre above the table is as likely a flying pixel or the
        # noise's tail (measured: footprints grew onto the table): there colour decides
        reach = config.low_part_reach_px if exact else config.noisy_low_part_reach_px
        if reach <= 0:
            return np.zeros(0, dtype=np.int64)
        rows, cols = np.flatnonzero(labels.any(axis=1)), np.flatnonzero(labels.any(axis=0))
        if rows.size == 0:
            return np.zeros(0, dtype=np.int64)
        r0, r1 = max(0, rows[0] - reach), min(labels.shape[0], rows[-1] + reach + 1)
        c0, c1 = max(0, cols[0] - reach), min(labels.shape[1], cols[-1] + reach + 1)
        window = height[r0:r1, c0:c1]
        if exact:
            floor = max(config.low_part_height_m, config.noise_factor * table.noise_m)
            with np.errstate(invalid="ignore"):
                allowed = (window > floor) & (window <= min_height)
        else:
            near = cv2.dilate((labels[r0:r1, c0:c1] > 0).view(np.uint8), np.ones((2 * reach + 1,) * 2, np.uint8))
            with np.errstate(invalid="ignore"):
                allowed = window <= min_height
                if config.noisy_low_part_without_depth:
                    allowed |= np.isnan(window)
                allowed &= near.view(bool)
            index = np.flatnonzero(allowed)
            allowed.reshape(-1)[index] = colour_differs(rgb[r0:r1, c0:c1].reshape(-1, 3)[index],
                                                         table.colour_rgb, config)
        grown = np.where(seeds[r0:r1, c0:c1], labels[r0:r1, c0:c1], 0).astype(np.uint16)
        free = allowed & (grown == 0)
        rows, cols = np.flatnonzero(free.any(axis=1)), np.flatnonzero(free.any(axis=0))
        if rows.size:  # growth reaches only free pixels, from labels within a pixel of them
            box = (slice(max(rows[0] - 1, 0), rows[-1] + 2), slice(max(cols[0] - 1, 0), cols[-1] + 2))
            grown_box, free_box = grown[box], free[box]
            kernel = np.ones((3, 3), np.uint8)
            for _ in range(reach):
                spread = cv2.dilate(grown_box, kernel)
                new = free_box & (spread > 0)
                if not new.any():
                    break
                np.copyto(grown_box, spread, where=new)
                free_box &= ~new
        low = allowed & (grown > 0)
        window_labels = labels[r0:r1, c0:c1]
        low &= (window_labels == 0) | (window_labels == grown)
        window_labels[low] = grown[low]
        low_rows, low_cols = np.nonzero(low)
        return (low_rows + r0) * labels.shape[1] + (low_cols + c0)

    def _verify_plane(self, table: TablePlane, view: "DepthView", rgb: np.ndarray) -> TablePlane | None:
        """The plane calibrated earlier for this camera pose, if a sparse sample of this frame
        still agrees with it (as many inliers near the plane as at calibration); its noise and
        colour re-measured on this frame. None: recalibrate."""
        config = self.config
        index = view.strided_index(2 * config.plane_pixel_stride)
        heights = view.linear(table.normal, table.offset, index)
        with np.errstate(invalid="ignore"):
            near = np.abs(heights) < config.table_prior_band_m
            inliers = np.abs(heights) < config.plane_inlier_m
        if near.sum() < config.min_table_points // 4:
            return None
        fraction = float(inliers.sum() / near.sum())
        if fraction < table.inlier_fraction - 0.1:
            return None
        residual = heights[inliers].astype(np.float64)
        spread = float(1.4826 * np.median(np.abs(residual - np.median(residual))))
        colour = np.median(rgb.reshape(-1, 3)[index[inliers]].astype(np.float32), axis=0)
        return replace(table, noise_m=spread, colour_rgb=colour, inlier_fraction=fraction)

    def _exact_depth(self, table: TablePlane) -> bool:
        """Depth as exact as a render's: the plane's noise within colour_noise_floor_m."""
        return table.noise_m <= self.config.colour_noise_floor_m

    def _height_spread(self, table: TablePlane, view: "DepthView") -> float:
        """Spread of a sparse sample's heights within plane_inlier_m of the table plane: the
        standard deviation, as filtered depth keeps the sensor's quantisation steps and a table
        square to the camera sits on one step (its median deviation reads 0)."""
        config = self.config
        heights = view.linear(table.normal, table.offset, view.strided_index(2 * config.plane_pixel_stride))
        with np.errstate(invalid="ignore"):
            near = heights[np.abs(heights) < config.plane_inlier_m].astype(np.float64)
        if near.size < config.min_table_points // 4:
            return table.noise_m
        return float(near.std())

    def _rays(self, intrinsics: CameraIntrinsics) -> tuple[np.ndarray, np.ndarray]:
        if self._ray_cache is None or self._ray_cache[0] != intrinsics:
            xz, yz = pixel_rays(intrinsics)
            self._ray_cache = (intrinsics, (np.ascontiguousarray(xz).reshape(-1),
                                            np.ascontiguousarray(yz).reshape(-1)))
        return self._ray_cache[1]

    # -- stages -------------------------------------------------------------------------------

    def _thresholds(self, table: TablePlane) -> tuple[float, float]:
        config = self.config
        noise = table.threshold_noise_m
        return (max(config.min_object_height_m, config.noise_factor * 2.0 * noise),
                max(config.rim_height_m, config.noise_factor * noise))

    def _foreground(self, rgb: np.ndarray, view: "DepthView", height: np.ndarray,
                    table: TablePlane) -> tuple[np.ndarray, np.ndarray]:
        config = self.config
        min_height, rim_height = self._thresholds(table)
        with np.errstate(invalid="ignore"):
            raised = (height > min_height) & (height < config.height_cap_m)
        # Region of interest, tested only where something stands above the table.
        raised_index = np.flatnonzero(raised)
        if raised_index.size:
            x, y = view.base_xy(raised_index)
            (x0, y0), (x1, y1) = config.roi()
            outside = (x < x0) | (x > x1) | (y < y0) | (y > y1)
            raised.reshape(-1)[raised_index[outside]] = False
        # Drop isolated noisy pixels (fewer than 3 seed neighbours in the 3x3 around them); an
        # opening would also shave the thin side faces an oblique camera sees. With exact depth
        # two neighbours are enough: a line one pixel wide is a thin part (a fin seen edge-on).
        neighbours = cv2.boxFilter(raised.view(np.uint8), cv2.CV_8U, (3, 3), normalize=False,
                                   borderType=cv2.BORDER_CONSTANT)
        exact = self._exact_depth(table)
        seeds = raised & (neighbours >= (3 if exact else 4))
        radius = config.rim_radius_px
        near = cv2.dilate(seeds.view(np.uint8),
                          cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * radius + 1,) * 2))
        rim_index = np.flatnonzero(near.view(bool) & ~seeds)
        candidates = seeds.copy()
        if rim_index.size:
            rim_height_values = height.reshape(-1)[rim_index]
            with np.errstate(invalid="ignore"):
                above = (rim_height_values > rim_height) & (rim_height_values < config.height_cap_m)
                # Colour decides only where depth cannot: no depth at all, or (noisy sensor) a
                # height inside the noise band. With exact depth, colour at the table's edge of
                # an object is only antialiasing blend, and the pixel is table.
                undecided = np.isnan(rim_height_values)
                if not exact:
                    undecided |= ~(rim_height_values < -rim_height)
            keep = above
            if undecided.any():
                off_colour = colour_differs(rgb.reshape(-1, 3)[rim_index[undecided]], table.colour_rgb, config)
                keep[np.flatnonzero(undecided)[off_colour]] = True
            candidates.reshape(-1)[rim_index[keep]] = True
        return seeds, candidates

    def _instances(self, view: "DepthView", table: TablePlane, seeds: np.ndarray,
                   candidates: np.ndarray, rgb: np.ndarray | None = None, height: np.ndarray | None = None,
                   intrinsics: CameraIntrinsics | None = None) -> tuple[np.ndarray, int, np.ndarray]:
        """Label image (0 = background) from components of the seeds' top-down footprints, the
        number of labels and the seeds' table-plane coordinates (in flatnonzero(seeds) order)."""
        config = self.config
        seed_index = np.flatnonzero(seeds)
        labels = np.zeros(seeds.size, dtype=np.int32)
        if seed_index.size < config.min_area_px:
            return labels.reshape(seeds.shape), 0, np.zeros((0, 2), np.float32)
        seed_ab = view.plane_coordinates(seed_index, table)
        cell = config.grid_cell_m
        pad = config.grid_dilation_cells + 2
        lo = seed_ab.min(axis=0) - pad * cell
        grid_ij = np.floor((seed_ab - lo) / cell).astype(np.int32)
        shape = grid_ij.max(axis=0) + pad + 1
        occupancy = np.zeros((int(shape[1]), int(shape[0])), dtype=np.uint8)  # rows = b, cols = a
        occupancy[grid_ij[:, 1], grid_ij[:, 0]] = 1
        # Dilation must leave the gap between objects open: 2 * r * cell < separation.
        r = min(config.grid_dilation_cells, max(0, int(config.separation_m / cell / 2) - 1))
        if r > 0:
            occupancy = cv2.dilate(occupancy, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * r + 1,) * 2))
        count, grid_labels = cv2.connectedComponents(occupancy, connectivity=8)
        # Footprint area from the cells the seeds really occupy, not the dilated ones.
        occupied = np.zeros(grid_labels.shape, dtype=bool)
        occupied[grid_ij[:, 1], grid_ij[:, 0]] = True
        if config.split_close_objects and r > 0:
            # a jump must stand out of the depth noise measured on the table
            jump = max(config.depth_jump_m, 4.0 * table.threshold_noise_m)
            boundaries = None
            if self.seams is not None and rgb is not None and height is not None:
                pixel_area = None
                if intrinsics is not None:  # read at the seeds only
                    pixel_area = np.zeros(seeds.shape, dtype=np.float32)
                    pixel_area.reshape(-1)[seed_index] = (np.square(view.z[seed_index])
                                                          / np.float32(intrinsics.fx * intrinsics.fy))
                boundaries = self.seams.boundaries(rgb, height, seeds, pixel_area)
            piece_image = image_pieces(seeds, view.z.reshape(seeds.shape), jump, rgb,
                                       config.chroma_step, boundaries, config.regrow_cut_px)
            pieces = piece_image.reshape(-1)[seed_index]
            if config.level_step_m > 0 and height is not None:
                pieces = part_pieces_by_level(pieces, height_levels(
                    grid_ij, height.reshape(-1)[seed_index], config.level_step_m, config.level_reach_cells))
            split_cells = int(round(config.min_split_piece_m2 / (cell * cell)))
            piece_min_cells = None
            if config.min_border_piece_m2 > 0:
                # a piece the image frame cuts shows only part of its object's footprint
                piece_min_cells = np.full(int(pieces.max()) + 1, split_cells, dtype=np.int64)
                rows, cols = np.divmod(seed_index, seeds.shape[1])
                on_frame = (rows == 0) | (rows == seeds.shape[0] - 1) | (cols == 0) | (cols == seeds.shape[1] - 1)
                piece_min_cells[sorted_unique(pieces[on_frame])] = int(round(config.min_border_piece_m2 / (cell * cell)))
            piece_chroma = None
            if config.small_piece_join_chroma > 0 and rgb is not None and self.grouper is None:
                colour = rgb.reshape(-1, 3)[seed_index].astype(np.float64)
                chroma = colour / np.maximum(colour.sum(axis=1, keepdims=True), 1.0)
                total = np.bincount(pieces, minlength=int(pieces.max()) + 1).astype(np.float64)
                piece_chroma = np.stack([np.bincount(pieces, weights=chroma[:, k], minlength=total.size)
                                         for k in range(3)], axis=1) / np.maximum(total, 1.0)[:, None]
            if self.grouper is not None and rgb is not None and height is not None:
                count, grid_labels = self._split_by_learned_groups(
                    grid_labels, count, grid_ij, pieces, seed_index, seeds.shape, rgb, height,
                    view.z.reshape(seeds.shape), boundaries)
            else:
                count, grid_labels = split_by_pieces(
                    grid_labels, count, grid_ij, pieces, split_cells, config.max_piece_overlap, piece_min_cells,
                    piece_chroma, config.small_piece_join_chroma,
                    max(1, int(round(config.min_joined_piece_m2 / (cell * cell)))),
                    int(round(config.min_joined_split_m2 / (cell * cell))))
        if config.peak_prominence_m > 0 and r > 0 and height is not None:
            count, grid_labels = split_by_height_peaks(
                grid_labels, count, grid_ij, height.reshape(-1)[seed_index], occupied, config.peak_prominence_m,
                max(1, int(round(config.min_peak_m2 / (cell * cell)))), config.level_reach_cells)
        area_cells = np.bincount(grid_labels[occupied], minlength=count)
        min_cells = config.min_footprint_area_m2 / (cell * cell)
        keep = np.zeros(count, dtype=bool)
        keep[1:] = area_cells[1:] >= min_cells
        remap = np.zeros(count, dtype=np.int32)
        remap[keep] = np.arange(1, int(keep.sum()) + 1)
        grid_labels = remap[grid_labels]
        labels[seed_index] = grid_labels[grid_ij[:, 1], grid_ij[:, 0]]

        # Rim pixels: the label of their grid cell if they have depth, else of the nearest seed.
        rim_index = np.flatnonzero(candidates.reshape(-1) & ~seeds.reshape(-1))
        if rim_index.size:
            has_depth = view.valid(rim_index)
            rim_labels = np.zeros(rim_index.size, dtype=np.int32)
            if has_depth.any():
                rim_ab = view.plane_coordinates(rim_index[has_depth], table)
                ij = np.floor((rim_ab - lo) / cell).astype(np.int32)
                inside = (ij[:, 0] >= 0) & (ij[:, 1] >= 0) & (ij[:, 0] < grid_labels.shape[1]) & \
                    (ij[:, 1] < grid_labels.shape[0])
                found = np.zeros(ij.shape[0], dtype=np.int32)
                found[inside] = grid_labels[ij[inside, 1], ij[inside, 0]]
                rim_labels[has_depth] = found
            no_depth = ~has_depth
            if no_depth.any():
                radius = config.rim_radius_px
                rows, cols = np.divmod(rim_index[no_depth], seeds.shape[1])
                # dilated only where it is read: the window reaches the radius beyond those pixels
                r0, c0 = max(int(rows.min()) - radius, 0), max(int(cols.min()) - radius, 0)
                r1, c1 = int(rows.max()) + radius + 1, int(cols.max()) + radius + 1
                window = labels.reshape(seeds.shape)[r0:r1, c0:c1].astype(np.float32)
                spread = cv2.dilate(window, np.ones((2 * radius + 1,) * 2, np.uint8)).astype(np.int32)
                rim_labels[no_depth] = spread[rows - r0, cols - c0]
            labels[rim_index] = rim_labels
        return labels.reshape(seeds.shape), int(keep.sum()), seed_ab

    def _split_by_learned_groups(self, grid_labels: np.ndarray, count: int, grid_ij: np.ndarray,
                                 pieces: np.ndarray, seed_index: np.ndarray, image_shape: tuple[int, int],
                                 rgb: np.ndarray, height: np.ndarray, depth: np.ndarray,
                                 boundaries: np.ndarray | None) -> tuple[int, np.ndarray]:
        from hiviscont.perception.piece_grouping import PieceView, piece_graph, split_by_groups

        if not pieces.size or int(pieces.max()) == 0:
            return count, grid_labels
        view = PieceView(pieces, seed_index, image_shape, grid_ij, grid_labels.shape, grid_labels,
                         self.config.grid_cell_m, height.reshape(-1)[seed_index], rgb, depth, boundaries)
        graph = piece_graph(view, self.grouper.contact_px, self.grouper.reach_cells)
        groups = self.grouper.group(graph)
        cell = self.config.grid_cell_m
        return split_by_groups(grid_labels, count, graph.cells, graph.cell_piece, groups,
                               max(1, int(round(self.config.min_group_m2 / (cell * cell)))))

    def _footprint_context(self, view: DepthView, table: TablePlane, labels: np.ndarray, height: np.ndarray,
                           intrinsics: CameraIntrinsics, windows: list[tuple[tuple[int, int, int, int], np.ndarray]],
                           centres_ab: np.ndarray, cell_m: float, reach: float):
        """The FootprintContext of a view's irregular objects: table and raised points whose
        pixels lie in the objects' boxes padded by the refiner's reach (m) at their depth."""
        from hiviscont.perception.footprint_net import FootprintContext

        rows, cols = labels.shape
        window = np.zeros(labels.shape, dtype=bool)
        for (x0, y0, x1, y1), seed_pixels in windows:
            nearest = float(np.nanmin(view.z[seed_pixels])) if seed_pixels.size else float("nan")
            pad = int(math.ceil(reach * intrinsics.fx / nearest)) if math.isfinite(nearest) and nearest > 0 else 0
            window[max(y0 - pad, 0):min(y1 + pad, rows), max(x0 - pad, 0):min(x1 + pad, cols)] = True
        index = np.flatnonzero(window)
        heights = height.reshape(-1)[index]
        min_height, rim_height = self._thresholds(table)
        with np.errstate(invalid="ignore"):
            table_seen = (heights < rim_height) & (labels.reshape(-1)[index] == 0)
            raised = (heights > min_height) & (heights < self.config.max_object_height_m)
        table_ab = view.plane_coordinates(index[table_seen], table)
        raised_ab = view.plane_coordinates(index[raised], table)
        return FootprintContext.from_points(table_ab, raised_ab, heights[raised], centres_ab.min(axis=0) - reach,
                                            centres_ab.max(axis=0) + reach, cell_m)

    def _describe(self, rgb: np.ndarray, height: np.ndarray, table: TablePlane, labels: np.ndarray,
                  count: int, seed_index: np.ndarray, seed_ab: np.ndarray, view: DepthView,
                  intrinsics: CameraIntrinsics) -> list[ObjectDetection]:
        camera_position = view.translation
        config = self.config
        flat_labels = labels.reshape(-1)
        index = np.flatnonzero(flat_labels)
        order = np.argsort(flat_labels[index], kind="stable")
        index = index[order]
        bounds = np.searchsorted(flat_labels[index], np.arange(1, count + 2))
        origin, e1, e2 = table.in_plane_axes()
        if config.top_median_px and seed_index.size:
            # filtered only around the seeds, the only pixels read (the same values as filtering
            # the whole image: the window reaches half the kernel beyond them)
            reach = int(config.top_median_px) // 2
            seed_rows, seed_cols = np.divmod(seed_index, labels.shape[1])
            r0, r1 = max(int(seed_rows.min()) - reach, 0), min(int(seed_rows.max()) + reach + 1, labels.shape[0])
            c0, c1 = max(int(seed_cols.min()) - reach, 0), min(int(seed_cols.max()) + reach + 1, labels.shape[1])
            filled = np.nan_to_num(height[r0:r1, c0:c1], nan=0.0, posinf=0.0, neginf=0.0).astype(np.float32)
            top_image = np.zeros(labels.shape, dtype=np.float32)
            top_image[r0:r1, c0:c1] = cv2.medianBlur(filled, int(config.top_median_px))
            flat_height = top_image.reshape(-1)
        else:
            flat_height = height.reshape(-1)
        width = labels.shape[1]
        min_height, _ = self._thresholds(table)
        quantile = config.height_quantile if self._exact_depth(table) else config.noisy_height_quantile

        # Seed pixels (with their table-plane coordinates from _instances) grouped by label.
        seed_labels = flat_labels[seed_index]
        seed_order = np.argsort(seed_labels, kind="stable")
        seed_index, seed_ab = seed_index[seed_order], seed_ab[seed_order]
        seed_bounds = np.searchsorted(seed_labels[seed_order], np.arange(1, count + 2))

        found: list[tuple[tuple[float, float], dict]] = []
        queries: list[tuple[int, "FootprintQuery"]] = []
        if self.footprints is not None:
            from hiviscont.perception.footprint_net import FootprintQuery
            camera = camera_position.astype(np.float64) - origin
            camera_ab = np.array([camera @ e1, camera @ e2])
            camera_height = float(table.height(camera_position.astype(np.float64)))
        for label in range(1, count + 1):
            pixels = index[bounds[label - 1]:bounds[label]]
            if pixels.size < config.min_area_px:
                continue
            seed_pixels = seed_index[seed_bounds[label - 1]:seed_bounds[label]]
            if seed_pixels.size < 3:
                continue
            heights = flat_height[seed_pixels]
            top = linear_quantile(heights, quantile) if quantile < 1 else float(heights.max())
            if top > config.max_object_height_m:
                continue  # the arm or another tall fixture standing on the table
            label_ab = seed_ab[seed_bounds[label - 1]:seed_bounds[label]]
            centre_ab, length, breadth, yaw, box = footprint_and_shape(label_ab, config.grid_cell_m,
                                                                      config.rect_fill_min)
            if self.footprints is not None and not box:
                queries.append((len(found), FootprintQuery(label_ab, heights, centre_ab, yaw, camera_ab, camera_height, top)))
            centroid = origin + centre_ab[0] * e1 + centre_ab[1] * e2 + 0.5 * top * table.normal
            cols = pixels % width
            # pixels are sorted (flat order), so the first and last give the row range.
            bbox = (int(cols.min()), int(pixels[0] // width), int(cols.max()) + 1, int(pixels[-1] // width) + 1)
            # Confidence: clear of the height threshold and more than a handful of pixels.
            confidence = float(np.clip((top - min_height) / (2.0 * min_height), 0.0, 1.0)
                               * np.clip(pixels.size / (4.0 * config.min_area_px), 0.0, 1.0))
            found.append(((float(centroid[0]), float(centroid[1])), dict(
                label=label, pixels=pixels, bbox=bbox, centroid=centroid, pixel_count=int(pixels.size),
                footprint=Footprint(length=length, width=breadth, height=top, yaw=yaw),
                confidence=max(confidence, 0.05))))

        context_cell_m = getattr(self.footprints, "context_cell_m", None)
        if queries and context_cell_m:
            context = self._footprint_context(
                view, table, labels, height, intrinsics,
                [(item["bbox"], seed_index[seed_bounds[item["label"] - 1]:seed_bounds[item["label"]]])
                 for item in (found[number][1] for number, _ in queries)],
                np.array([q.centre_ab for _, q in queries], np.float64), float(context_cell_m),
                float(self.footprints.context_reach_m))
            queries = [(number, replace(query, context=context)) for number, query in queries]
        if queries:
            for (number, query), refined in zip(queries, self.footprints.refine([q for _, q in queries])):
                item = found[number][1]
                centre_ab, yaw = refined[0], refined[1]
                top = float(refined[2]) if len(refined) > 2 else item["footprint"].height
                centroid = origin + centre_ab[0] * e1 + centre_ab[1] * e2 + 0.5 * top * table.normal
                item["centroid"] = centroid
                item["footprint"] = replace(item["footprint"], yaw=float(yaw), height=top)
                found[number] = ((float(centroid[0]), float(centroid[1])), item)
        # Stable ids: sorted by base x then y (rounded to a centimetre so jitter does not reorder).
        found.sort(key=lambda item: (round(item[0][0], 2), round(item[0][1], 2)))
        masks = []
        for _, item in found:
            mask = np.zeros(labels.shape, dtype=bool)
            mask.reshape(-1)[item["pixels"]] = True
            masks.append(mask)
        if self.refiner is not None and found:
            refined = self.refiner.refine(rgb, [item["bbox"] for _, item in found], masks)
            masks = [m.astype(bool) if m is not None and m.any() else c for m, c in zip(refined, masks)]

        others_in = None  # (window, own mask there) -> the other objects' pixels in the window
        if masks and self.config.paint_out_others:
            if self.refiner is None:
                # masks are sets of labels here, one label a pixel: another object's pixels are
                # those of another kept label
                kept = np.zeros(count + 1, dtype=bool)
                kept[[item["label"] for _, item in found]] = True

                def others_in(window, own):
                    return kept[labels[window]] & ~own
            else:
                coverage = np.sum(masks, axis=0, dtype=np.int16)  # refined masks may overlap

                def others_in(window, own):
                    return (coverage[window] - own) > 0
        detections = []
        for number, ((_, item), mask) in enumerate(zip(found, masks)):
            if self.refiner is None:
                bbox = item["bbox"]
            else:
                ys, xs = np.nonzero(mask)
                bbox = (int(xs.min()), int(ys.min()), int(xs.max()) + 1, int(ys.max()) + 1)
            detections.append(ObjectDetection(
                id=number, bbox_xyxy=bbox, mask=mask,
                crops=self._crops(rgb, mask, bbox, others_in),
                centroid_base=np.asarray(item["centroid"], dtype=np.float64),
                footprint=item["footprint"], confidence=item["confidence"],
                pixel_count=item["pixel_count"] if self.refiner is None else int(mask.sum())))
        return detections

    def _crops(self, rgb: np.ndarray, mask: np.ndarray, bbox: tuple[int, int, int, int],
               others_in: Callable[[tuple[slice, slice], np.ndarray], np.ndarray] | None = None) -> CropPair:
        """crop_pair on a window around the object: the same crops as on the full image (the
        window contains the padded square and starts at even offsets, so rounding agrees),
        without scanning the whole mask for its box. `others_in(window, own mask there)` gives the
        other objects' pixels to paint out of the context."""
        config = self.config
        height, width = mask.shape
        x0, y0, x1, y1 = square_region(bbox, (height, width), config.crop_padding)
        wx0, wy0 = max(0, x0 - 2) & ~1, max(0, y0 - 2) & ~1
        wx1, wy1 = min(width, x1 + 2), min(height, y1 + 2)
        window_mask = mask[wy0:wy1, wx0:wx1]
        others = None if others_in is None else others_in((slice(wy0, wy1), slice(wx0, wx1)), window_mask)
        window = crop_pair(rgb[wy0:wy1, wx0:wx1], window_mask, size=config.crop_size,
                           padding=config.crop_padding, others=others)
        bx0, by0, bx1, by1 = window.box_xyxy
        return CropPair(object_rgb=window.object_rgb, context_rgb=window.context_rgb,
                        box_xyxy=(bx0 + wx0, by0 + wy0, bx1 + wx0, by1 + wy0))


SEGMENTERS = ("table", "sam")


def make_segmenter(name: str = "table", config: SegmenterConfig | None = None,
                   refiner: MaskRefiner | None = None, model_dir=None, seams: SeamDetector | None = None,
                   footprints: FootprintRefiner | None = None, grouper: PieceGrouper | None = None) -> Segmenter:
    """The segmenter called name: "table" (depth + colour), or "sam": the same with masks refined
    by a local SAM checkpoint in model_dir (hiviscont.perception.sam; never downloads). `seams`:
    where touching objects meet (hiviscont.perception.seams.LearnedSeams), or None; `footprints`:
    where irregular objects stand (hiviscont.perception.footprint_net.LearnedFootprints), or None;
    `grouper`: which pieces are one object (hiviscont.perception.piece_grouping.LearnedPieceGrouper),
    or None for the rules of split_by_pieces."""
    if name == "table":
        return TableSegmenter(config, refiner, seams, footprints, grouper)
    if name == "sam":
        if model_dir is None:
            raise ValueError("the sam segmenter needs model_dir, a local SAM checkpoint directory")
        from hiviscont.perception.sam import SamBoxRefiner
        return TableSegmenter(config, SamBoxRefiner(model_dir), seams, footprints, grouper)
    raise ValueError(f"unknown segmenter {name!r}; known: {', '.join(SEGMENTERS)}")
