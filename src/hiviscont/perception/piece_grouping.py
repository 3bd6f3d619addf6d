"""Learned piece grouping: which pieces of an over-cut view are one object.

TableSegmenter cuts the seeds of a close group of objects into pieces at depth jumps, colour
edges, seams and height levels, and must then decide which pieces belong together: a hippo's
head cut from its body by a fold of shading is one object, two leopards side by side are two.
PieceGrouperNet is a small MLP that reads, for each pair of neighbouring pieces, their sizes,
colours, heights and top-down shapes (each alone and joined) and how they meet in the image
(contact length, depth step, colour step, seam pixels between them), and gives the probability
that they are one object; pairs above the threshold are joined, and each joined group becomes
one object (`TableSegmenter(grouper=LearnedPieceGrouper.load(DIR))`).

It is trained from scratch on the project's own renders (`hiviscont train-grouper`,
hiviscont.perception.piece_grouping_training); weights are safetensors with a JSON configuration.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from hiviscont.perception.array_ops import sorted_unique
from hiviscont.perception.model_files import load_network, save_network

FEATURES = (
    "log_cells_a", "log_cells_b", "log_pixels_a", "log_pixels_b",
    "chroma_step_r", "chroma_step_g", "chroma_step_b", "log_brightness_ratio",
    "top_a_cm", "top_b_cm", "mean_height_a_cm", "mean_height_b_cm",
    "shared_cells", "adjacent_cells", "grid_gap_cells", "log_contacts", "contacts_per_side_b",
    "seam_contacts", "contact_depth_step_cm", "contact_chroma_step",
    "joined_major_cm", "joined_minor_cm", "major_a_cm", "minor_a_cm", "major_b_cm", "minor_b_cm",
    "centre_distance_cm", "log_component_pieces", "on_frame_a", "on_frame_b",
)
CM = 0.01


@dataclass(frozen=True)
class PieceGrouperConfig:
    hidden: int = 64
    threshold: float = 0.5     # probability of one object at which two pieces join
    grouping: str = "contract"  # "contract": greedy additive edge contraction; "threshold": every pair over it joins
    max_logit: float = 8.0     # pair evidence is clipped to this many nats either way when contracting
    contact_px: int = 3        # pieces this close in the image (along rows or columns) meet
    reach_cells: int = 4       # pieces this close on the grid (Chebyshev) are neighbours: the
                               # reach of the segmenter's grid dilation on both sides

    @classmethod
    def from_dict(cls, values: dict) -> "PieceGrouperConfig":
        return cls(**{k: v for k, v in dict(values).items() if k in cls.__dataclass_fields__})


@dataclass
class PieceGraph:
    """Neighbouring pieces of one view, as the segmenter hands them to a PieceGrouper."""

    pairs: np.ndarray        # (M, 2) piece numbers, the piece with more cells first
    features: np.ndarray     # (M, len(FEATURES)) float32
    pieces: np.ndarray       # (N,) piece per seed (0: cut), flatnonzero(seeds) order
    seed_index: np.ndarray   # (N,) flat pixel index of each seed
    cells: np.ndarray        # the distinct (flat grid cell, piece) pairs of the seeds (cell_pieces)
    cell_piece: np.ndarray


@dataclass
class PieceView:
    """What piece_graph reads: the seeds' pieces and their measurements."""

    pieces: np.ndarray          # (N,) piece per seed, 0 = cut
    seed_index: np.ndarray      # (N,) flat pixel index of each seed
    image_shape: tuple[int, int]
    grid_ij: np.ndarray         # (N, 2) grid cell (column a, row b) of each seed
    grid_shape: tuple[int, int]
    grid_labels: np.ndarray     # grid components
    cell_m: float
    heights: np.ndarray         # (N,) height above the table, NaN without
    rgb: np.ndarray             # (H, W, 3) uint8
    depth: np.ndarray           # (H, W) metres along the ray, inf/NaN without
    boundaries: np.ndarray | None  # (H, W) bool seam pixels, or None


def _image_contacts(view: PieceView, count: int, contact_px: int) -> tuple[np.ndarray, ...]:
    """Per pair key (a * count + b, a < b) of pieces that meet in the image within contact_px
    along rows or columns: keys, contacts, seam contacts, summed depth step, summed chroma step."""
    h, w = view.image_shape
    image = np.zeros(h * w, dtype=np.int16 if count < 2 ** 15 else np.int32)  # less to sweep
    image[view.seed_index] = view.pieces
    image = image.reshape(h, w)
    rows, cols = np.divmod(view.seed_index, w)
    r0, r1 = max(int(rows.min()) - 1, 0), min(int(rows.max()) + 2, h)
    c0, c1 = max(int(cols.min()) - 1, 0), min(int(cols.max()) + 2, w)
    image = image[r0:r1, c0:c1]
    seam = np.zeros(image.shape, bool) if view.boundaries is None else view.boundaries[r0:r1, c0:c1]
    height, width = image.shape
    nears, fars, seams = [], [], []
    for axis in (0, 1):
        n = image.shape[axis]
        for d in range(1, contact_px + 1):
            if d >= n:
                break
            near = [slice(None), slice(None)]
            far = [slice(None), slice(None)]
            near[axis], far[axis] = slice(0, n - d), slice(d, n)
            p, q = image[tuple(near)], image[tuple(far)]
            meet = (p > 0) & (q > 0) & (p != q)
            if d > 1:  # only across cut pixels: nothing of either piece in between
                between = np.zeros(meet.shape, bool)
                crossed = np.zeros(meet.shape, bool)
                for k in range(1, d):
                    mid = [slice(None), slice(None)]
                    mid[axis] = slice(k, n - d + k)
                    between |= image[tuple(mid)] > 0
                    crossed |= seam[tuple(mid)]
                meet &= ~between
            at = np.flatnonzero(meet)
            if not at.size:
                continue
            seams.append(crossed.reshape(-1)[at] if d > 1 else np.zeros(at.size, bool))
            if axis == 1:  # rows of width - d: back to the box's flat index
                at = (at // (width - d)) * width + at % (width - d)
            nears.append(at)
            fars.append(at + (d * width if axis == 0 else d))
    if not nears:
        empty = np.zeros(0, np.float64)
        return np.zeros(0, np.int64), empty, empty, empty, empty
    near, far = np.concatenate(nears), np.concatenate(fars)
    flat = image.reshape(-1)
    a, b = flat[near].astype(np.int64), flat[far].astype(np.int64)
    keys = [np.minimum(a, b) * count + np.maximum(a, b)]
    z = view.depth[r0:r1, c0:c1].astype(np.float32).reshape(-1)
    z = np.where(np.isfinite(z), z, np.nan)
    steps = [np.nan_to_num(np.abs(z[near] - z[far]), nan=0.0)]
    colour = np.ascontiguousarray(view.rgb[r0:r1, c0:c1]).reshape(-1, 3)
    one, two = colour[near].astype(np.float32), colour[far].astype(np.float32)
    chroma_steps = [np.abs(one / np.maximum(one.sum(axis=1, keepdims=True), 1.0)
                           - two / np.maximum(two.sum(axis=1, keepdims=True), 1.0)).sum(axis=1)]
    key = np.concatenate(keys)
    unique, inverse = np.unique(key, return_inverse=True)
    tally = lambda values: np.bincount(inverse, weights=np.concatenate(values).astype(np.float64),
                                       minlength=unique.size)
    return (unique, np.bincount(inverse, minlength=unique.size).astype(np.float64), tally(seams),
            tally(steps), tally(chroma_steps))


def cell_pieces(grid_ij: np.ndarray, grid_width: int, pieces: np.ndarray, count: int
                ) -> tuple[np.ndarray, np.ndarray]:
    """The distinct (flat grid cell, piece) pairs of the seeds with a piece, cell-major order."""
    cut = pieces > 0
    # int32 keys sort faster; wide grids of many pieces need int64
    dtype = np.int32 if (int(grid_ij[:, 1].max(initial=0)) + 1) * grid_width * count < 2 ** 31 else np.int64
    flat = grid_ij[cut, 1].astype(dtype) * dtype(grid_width) + grid_ij[cut, 0].astype(dtype)
    cells, piece = np.divmod(sorted_unique(flat * dtype(count) + pieces[cut].astype(dtype)), dtype(count))
    return cells.astype(np.int64), piece.astype(np.int64)


def _grid_contacts(view: PieceView, cells: np.ndarray, cell_piece: np.ndarray, count: int, reach_cells: int
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Per pair key of pieces with cells within reach_cells (Chebyshev) of each other: shared
    cells, bordering cells (8-neighbours) and the smallest gap in cells: (keys, [shared,
    bordering, gap])."""
    width = view.grid_shape[1]
    # one piece per cell (any), on a grid padded by the reach so no offset leaves it
    padded = width + 2 * reach_cells
    rows, cols = np.divmod(cells, width)
    at = (rows + reach_cells) * padded + cols + reach_cells
    owner = np.zeros((view.grid_shape[0] + 2 * reach_cells) * padded, dtype=np.int64)
    owner[at] = cell_piece
    # half the neighbourhood: a pair's cells meet from either side
    offsets = [(di, dj) for di in range(reach_cells + 1) for dj in range(-reach_cells, reach_cells + 1)
               if di > 0 or dj >= 0]
    step = np.array([di * padded + dj for di, dj in offsets], dtype=np.int64)
    other = owner[at[:, None] + step[None, :]]
    apart = (other > 0) & (other != cell_piece[:, None])
    mine = np.broadcast_to(cell_piece[:, None], other.shape)[apart]
    other = other[apart]
    key = np.minimum(other, mine) * count + np.maximum(other, mine)
    gap = np.broadcast_to(np.array([max(di, abs(dj)) for di, dj in offsets], dtype=np.int64), apart.shape)[apart]
    unique, inverse = np.unique(key, return_inverse=True)
    smallest = np.full(unique.size, reach_cells + 1, dtype=np.int64)
    np.minimum.at(smallest, inverse, gap)
    return (unique,
            np.stack([np.bincount(inverse, weights=gap == 0, minlength=unique.size),
                      np.bincount(inverse, weights=gap == 1, minlength=unique.size), smallest]))


def _axes(n: np.ndarray, mean: np.ndarray, second: np.ndarray) -> np.ndarray:
    """(M, 2) major and minor standard deviation from counts, means (M, 2) and raw second
    moments (M, 3: xx, yy, xy)."""
    cxx = second[:, 0] / n - mean[:, 0] ** 2
    cyy = second[:, 1] / n - mean[:, 1] ** 2
    cxy = second[:, 2] / n - mean[:, 0] * mean[:, 1]
    half = 0.5 * (cxx + cyy)
    root = np.sqrt(np.maximum(0.25 * (cxx - cyy) ** 2 + cxy ** 2, 0.0))
    return np.sqrt(np.maximum(np.stack([half + root, half - root], axis=1), 0.0))


def piece_graph(view: PieceView, contact_px: int = 3, reach_cells: int = 4) -> PieceGraph:
    """The pairs of pieces in one grid component that meet in the image (within contact_px) or
    lie within reach_cells of each other on the grid, with their FEATURES."""
    count = int(view.pieces.max()) + 1 if view.pieces.size else 1
    all_cells, all_cell_piece = cell_pieces(view.grid_ij, view.grid_shape[1], view.pieces, count)
    empty = PieceGraph(np.zeros((0, 2), np.int64), np.zeros((0, len(FEATURES)), np.float32), view.pieces,
                       view.seed_index, all_cells, all_cell_piece)
    if count < 3:
        return empty
    # only the seeds of components with two or more pieces: a piece alone has no pair
    seed_component = view.grid_labels[view.grid_ij[:, 1], view.grid_ij[:, 0]].astype(np.int64)
    piece_component = np.zeros(count, dtype=np.int64)
    piece_component[view.pieces] = seed_component
    present = np.zeros(count, dtype=bool)
    present[view.pieces] = True
    present[0] = False
    shared_component = np.bincount(piece_component[present], minlength=int(seed_component.max()) + 1) >= 2
    keep = shared_component[piece_component[view.pieces]] & (view.pieces > 0)
    if not keep.any():
        return empty
    full = view
    view = replace(view, pieces=view.pieces[keep], seed_index=view.seed_index[keep], grid_ij=view.grid_ij[keep],
                   heights=view.heights[keep])
    pieces = view.pieces
    kept_cell = shared_component[piece_component[all_cell_piece]]
    cells, cell_piece = all_cells[kept_cell], all_cell_piece[kept_cell]
    image_keys, contacts, seam_contacts, depth_steps, chroma_steps = _image_contacts(view, count, contact_px)
    grid_keys, grid_counts = _grid_contacts(view, cells, cell_piece, count, reach_cells)
    keys = sorted_unique(np.concatenate([image_keys, grid_keys]))
    if keys.size == 0:
        return empty
    a, b = np.divmod(keys, count)
    # pieces of one grid component only: the others are apart already
    width = view.grid_shape[1]
    component = piece_component
    same = component[a] == component[b]
    keys, a, b = keys[same], a[same], b[same]
    if keys.size == 0:
        return empty

    def lookup(source_keys, values):
        out = np.zeros(keys.size, np.float64)
        if source_keys.size:
            at = np.searchsorted(source_keys, keys)
            found = at < source_keys.size
            found[found] = source_keys[at[found]] == keys[found]
            out[found] = values[at[found]]
        return out

    n_contacts = lookup(image_keys, contacts)
    safe = np.maximum(n_contacts, 1.0)
    seam_share = lookup(image_keys, seam_contacts) / safe
    depth_step = lookup(image_keys, depth_steps) / safe / CM
    chroma_step = lookup(image_keys, chroma_steps) / safe
    shared, adjacent = lookup(grid_keys, grid_counts[0]), lookup(grid_keys, grid_counts[1])
    # pairs that meet only in the image have no cells within reach
    gap = np.where(np.isin(keys, grid_keys), lookup(grid_keys, grid_counts[2]), reach_cells + 1)

    # per piece
    pixels = np.bincount(pieces, minlength=count).astype(np.float64)
    cell_count = np.bincount(cell_piece, minlength=count).astype(np.float64)
    colour = view.rgb.reshape(-1, 3)[view.seed_index].astype(np.float32)
    total = colour.sum(axis=1)
    piece_colour = np.stack([np.bincount(pieces, weights=colour[:, k], minlength=count) for k in range(3)], axis=1)
    piece_sum = piece_colour.sum(axis=1)
    chroma = piece_colour / np.maximum(piece_sum, 1.0)[:, None]
    brightness = np.bincount(pieces, weights=total, minlength=count) / np.maximum(pixels, 1.0)
    heights = view.heights.astype(np.float64)
    known = np.isfinite(heights)
    with_height = np.bincount(pieces[known], minlength=count).astype(np.float64)
    mean_height = np.bincount(pieces[known], weights=heights[known], minlength=count) / np.maximum(with_height, 1.0)
    top = np.zeros(count)
    np.maximum.at(top, pieces[known], np.maximum(heights[known], 0.0))
    cell_xy = np.stack(np.divmod(cells, width)[::-1], axis=1).astype(np.float64) * (view.cell_m / CM)
    moments = np.stack([np.bincount(cell_piece, weights=w, minlength=count) for w in (
        cell_xy[:, 0], cell_xy[:, 1], cell_xy[:, 0] ** 2, cell_xy[:, 1] ** 2, cell_xy[:, 0] * cell_xy[:, 1])], axis=1)
    n_cells = np.maximum(cell_count, 1.0)
    mean_xy = moments[:, :2] / n_cells[:, None]
    axes = _axes(n_cells, mean_xy, moments[:, 2:])
    joined_n = n_cells[a] + n_cells[b]
    joined = _axes(joined_n, (moments[a, :2] + moments[b, :2]) / joined_n[:, None], moments[a, 2:] + moments[b, 2:])
    h, w = view.image_shape
    rows, cols = np.divmod(view.seed_index, w)
    on_frame = np.zeros(count)
    on_frame[sorted_unique(pieces[(rows == 0) | (rows == h - 1) | (cols == 0) | (cols == w - 1)])] = 1.0
    pieces_in_component = np.bincount(component[sorted_unique(cell_piece)], minlength=int(component.max()) + 1)

    # the piece with more cells first
    swap = cell_count[b] > cell_count[a]
    a, b = np.where(swap, b, a), np.where(swap, a, b)
    features = np.stack([
        np.log1p(cell_count[a]), np.log1p(cell_count[b]), np.log1p(pixels[a]), np.log1p(pixels[b]),
        *np.abs(chroma[a] - chroma[b]).T, np.abs(np.log(np.maximum(brightness[a], 1.0) / np.maximum(brightness[b], 1.0))),
        top[a] / CM, top[b] / CM, mean_height[a] / CM, mean_height[b] / CM,
        shared / np.maximum(np.minimum(cell_count[a], cell_count[b]), 1.0), adjacent / n_cells[b], gap,
        np.log1p(n_contacts), n_contacts / np.sqrt(np.maximum(pixels[b], 1.0)),
        seam_share, np.minimum(depth_step, 10.0), chroma_step,
        joined[:, 0], joined[:, 1], axes[a, 0], axes[a, 1], axes[b, 0], axes[b, 1],
        np.linalg.norm(mean_xy[a] - mean_xy[b], axis=1), np.log1p(pieces_in_component[component[a]]),
        on_frame[a], on_frame[b],
    ], axis=1).astype(np.float32)
    return PieceGraph(np.stack([a, b], axis=1), features, full.pieces, full.seed_index, all_cells, all_cell_piece)


def join_groups(count: int, pairs: np.ndarray, join: np.ndarray) -> np.ndarray:
    """Group number (0..) of each piece 0..count-1 once the pairs where join is true are joined."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    chosen = pairs[join]
    graph = coo_matrix((np.ones(len(chosen), dtype=np.int8), (chosen[:, 0], chosen[:, 1])), shape=(count, count))
    return connected_components(graph, directed=False)[1]


def contract_groups(count: int, pairs: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Group number (0..) of each piece 0..count-1 by greedy additive edge contraction: the two
    groups joined by the largest positive summed weight (log-odds of one object over all pairs
    between them) are joined, until every summed weight between groups is negative. One
    confident pair across two objects cannot join them against the others' evidence."""
    import heapq

    parent = np.arange(count)
    edges: dict[int, dict[int, float]] = {}
    for (a, b), w in zip(pairs.tolist(), weights.tolist()):
        if a == b:
            continue
        edges.setdefault(a, {})[b] = edges.setdefault(a, {}).get(b, 0.0) + w
        edges.setdefault(b, {})[a] = edges[a][b]
    heap = [(-w, a, b) for a, near in edges.items() for b, w in near.items() if a < b and w > 0]
    heapq.heapify(heap)
    while heap:
        negative, a, b = heapq.heappop(heap)
        if parent[a] != a or parent[b] != b or edges.get(a, {}).get(b) != -negative:
            continue  # stale: a side was joined, or the weight changed since
        # join b into a: b's neighbours become a's, weights adding
        for other, w in edges.pop(b, {}).items():
            near = edges[other]
            del near[b]
            if other == a:
                continue
            total = edges[a].get(other, 0.0) + w
            edges[a][other] = near[a] = total
            if total > 0:
                heapq.heappush(heap, (-total, min(a, other), max(a, other)))
        parent[b] = a
    # each piece to its group's root
    while True:
        root = parent[parent]
        if np.array_equal(root, parent):
            break
        parent = root
    return np.unique(parent, return_inverse=True)[1]


def split_by_groups(labels: np.ndarray, count: int, cells: np.ndarray, cell_piece: np.ndarray,
                    group_of_piece: np.ndarray, min_group_cells: int = 1) -> tuple[int, np.ndarray]:
    """Split each grid component that holds two or more piece groups of at least min_group_cells
    cells (cells, cell_piece: the seeds' distinct flat cells and pieces, cell_pieces): every cell
    of the component goes to the nearest such group's cells (smaller groups, a speck the grouper
    left alone, go with their nearest neighbour). Returns (count, labels)."""
    from scipy import ndimage

    from hiviscont.perception.segmenter import _renumbered

    shape = labels.shape
    group = group_of_piece[cell_piece].astype(np.int64)
    groups = int(group.max()) + 1 if group.size else 1
    cells, cell_group = np.divmod(sorted_unique(cells * groups + group), groups)
    big = np.bincount(cell_group, minlength=groups) >= min_group_cells
    cells, cell_group = cells[big[cell_group]], cell_group[big[cell_group]]
    component = labels.reshape(-1)[cells]
    # components holding two or more groups: the only ones to split
    component_groups = sorted_unique(component.astype(np.int64) * groups + cell_group) // groups
    shared = sorted_unique(component_groups[1:][component_groups[1:] == component_groups[:-1]])
    shared = shared[shared > 0]
    if shared.size == 0:
        return count, labels
    out = labels.copy()
    next_label = count
    boxes = ndimage.find_objects(labels)
    for number in shared:
        inside_groups = sorted_unique(cell_group[component == number])
        box = boxes[number - 1]
        rows, cols = np.divmod(cells[component == number], shape[1])
        marks = np.zeros((box[0].stop - box[0].start, box[1].stop - box[1].start), dtype=np.int32)
        marks[rows - box[0].start, cols - box[1].start] = np.searchsorted(inside_groups, cell_group[component == number]) + 1
        _, (ni, nj) = ndimage.distance_transform_edt(marks == 0, return_indices=True)
        nearest = marks[ni, nj]
        inside = labels[box] == number
        region = out[box]
        for mark in range(1, inside_groups.size + 1):
            region[inside & (nearest == mark)] = next_label
            next_label += 1
    return _renumbered(labels, count, out, next_label)


def build_network(config: PieceGrouperConfig):
    """Standardised FEATURES -> two hidden layers -> the logit of one object."""
    import torch
    import torch.nn as nn

    class PieceGrouperNet(nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.register_buffer("mean", torch.zeros(len(FEATURES)))
            self.register_buffer("scale", torch.ones(len(FEATURES)))
            self.layers = nn.Sequential(nn.Linear(len(FEATURES), config.hidden), nn.ReLU(),
                                        nn.Linear(config.hidden, config.hidden), nn.ReLU(),
                                        nn.Linear(config.hidden, 1))

        def forward(self, features):
            return self.layers((features - self.mean) / self.scale)[:, 0]

    return PieceGrouperNet()


@dataclass
class LearnedPieceGrouper:
    """A trained PieceGrouperNet as the segmenter's PieceGrouper."""

    network: object
    config: PieceGrouperConfig = field(default_factory=PieceGrouperConfig)

    @property
    def contact_px(self) -> int:
        return self.config.contact_px

    @property
    def reach_cells(self) -> int:
        return self.config.reach_cells

    def probabilities(self, features: np.ndarray) -> np.ndarray:
        from scipy.special import expit

        return expit(self.logits(features))

    def logits(self, features: np.ndarray) -> np.ndarray:
        import torch

        if len(features) == 0:
            return np.zeros(0, np.float32)
        with torch.inference_mode():
            return self.network(torch.from_numpy(np.ascontiguousarray(features, np.float32))).numpy()

    def group(self, graph: PieceGraph) -> np.ndarray:
        """Group number of each piece 0..max(graph.pieces): pieces of one object share one."""
        count = int(graph.pieces.max()) + 1 if graph.pieces.size else 1
        logits = self.logits(graph.features)
        if self.config.grouping == "contract":
            bias = float(np.log(self.config.threshold / (1.0 - self.config.threshold)))
            return contract_groups(count, graph.pairs, np.clip(logits - bias, -self.config.max_logit,
                                                                self.config.max_logit))
        return join_groups(count, graph.pairs, self.probabilities(graph.features) >= self.config.threshold)

    def save(self, directory: Path, metadata: dict | None = None) -> None:
        """config.json and model.safetensors in directory, written atomically file by file."""
        save_network(directory, self.network, {"piece_grouper": asdict(self.config), "features": list(FEATURES),
                                                **(metadata or {})})

    @classmethod
    def load(cls, directory: Path) -> "LearnedPieceGrouper":
        """Raises FileNotFoundError without a model, ValueError when it does not fit this code."""
        network, config = load_network(directory, "piece grouper", FEATURES, "piece_grouper",
                                       PieceGrouperConfig.from_dict, build_network)
        return cls(network=network, config=config)


def shipped_model_dir() -> Path:
    """The model trained by the project and shipped with it (sim_assets/models/grouper)."""
    from hiviscont.paths import sim_assets_dir
    return sim_assets_dir() / "models" / "grouper"
