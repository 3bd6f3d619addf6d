"""Top-down pictures of a session: the demonstration beside what a model built (task frame)."""

from __future__ import annotations

import os
import textwrap
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

from hiviscont.study.geometry import Footprint2D, house_leaf_parts  # noqa: E402
from hiviscont.study.scoring import SessionScore, TaskObject  # noqa: E402
from hiviscont.study.session import NominalNode, Session  # noqa: E402

# Matches the simulator's block colours (hiviscont.domains.blocks.COLOR_RGBA) when that is present.
_FALLBACK_COLOURS = {"blue": (0.10, 0.30, 0.90), "green": (0.10, 0.62, 0.22), "orange": (1.0, 0.5, 0.05),
                     "red": (0.85, 0.08, 0.10), "wood": (0.85, 0.68, 0.45), "yellow": (0.98, 0.90, 0.12)}
_SHAPE_LABELS = {"curve_block": "curve", "square_block": "sq blk", "square_tile": "sq tile",
                 "short_rectangular_block": "short blk", "short_rectangular_tile": "short tile",
                 "long_rectangular_tile": "long tile"}


def _colour(leaf: str) -> tuple[float, float, float]:
    colour = house_leaf_parts(leaf)[0]
    try:
        from hiviscont.domains.blocks import COLOR_RGBA

        if colour in COLOR_RGBA:
            return tuple(COLOR_RGBA[colour][:3])
    except ImportError:
        pass
    return _FALLBACK_COLOURS.get(colour, (0.6, 0.6, 0.6))


def _label(leaf: str) -> str:
    shape = house_leaf_parts(leaf)[1]
    return _SHAPE_LABELS.get(shape, leaf.replace("_", " "))


def _draw_footprint(axes, footprint: Footprint2D, leaf: str, text: str, edge="black", style="-") -> None:
    axes.add_patch(Polygon(footprint.corners(), closed=True, facecolor=_colour(leaf), edgecolor=edge,
                           linewidth=1.5 if edge == "black" else 2.5, linestyle=style, alpha=0.9))
    axes.text(footprint.x, footprint.y, text, ha="center", va="center", fontsize=6)


def _frame(axes, title: str) -> None:
    axes.plot([0], [0], marker="s", color="black", markersize=6)
    axes.set_title(title, fontsize=9)
    axes.set_aspect("equal")
    axes.set_xlabel("task x (m, right)")
    axes.set_ylabel("task y (m, top)")
    axes.grid(alpha=0.3)


def draw_session(session: Session, nodes: list[NominalNode], placed: list[TaskObject],
                 score: SessionScore | None, model: str, path: Path, error: str = "",
                 photo: np.ndarray | None = None) -> Path:
    """Write a PNG: demonstration (nominal layout) on the left, the model's build in the middle and,
    when `photo` (the task camera's colour frame after the build) is given, that picture on the right.

    In the middle, dashed outlines mark where each node belongs relative to its reference as built;
    objects of a wrong type or position have a red edge.
    """
    if photo is None:
        figure, (left, right) = plt.subplots(1, 2, figsize=(10, 5.6), sharex=True, sharey=True)
    else:
        figure = plt.figure(figsize=(15, 5.6))
        left = figure.add_subplot(1, 3, 1)
        right = figure.add_subplot(1, 3, 2, sharex=left, sharey=left)
        camera = figure.add_subplot(1, 3, 3)
        camera.imshow(photo)
        camera.set_title("task camera after the build", fontsize=10)
        camera.set_axis_off()
    for node in nodes[1:]:
        _draw_footprint(left, node.footprint, node.object_type, f"{node.index}\n{_label(node.object_type)}")
    _frame(left, f"{session.id}: demonstration")
    by_name = {}
    if score is not None:
        for node in score.nodes:
            if node.object_name:
                by_name[node.object_name] = node
            expected_node = nodes[node.index]
            outline = Footprint2D(node.nominal_xy[0], node.nominal_xy[1], expected_node.length,
                                  expected_node.width, expected_node.yaw)
            right.add_patch(Polygon(outline.corners(), closed=True, fill=False, edgecolor="grey",
                                    linestyle="--", linewidth=1.0))
    for item in placed:
        node = by_name.get(item.name)
        good = node is not None and node.type_ok and node.position_ok
        text = (f"{node.index}\n" if node else "?\n") + _label(item.object_type)
        _draw_footprint(right, item.footprint, item.object_type, text, edge="black" if good else "red")
    if score is None:
        verdict = "not scored"
    else:
        verdict = f"{'SUCCESS' if score.success else 'failure'}, node accuracy {score.node_accuracy * 100:.0f}%"
    _frame(right, f"built by {model}: {verdict}")
    notes = [] if score is None else score.failure_reasons()
    if error:
        notes.insert(0, f"error: {error}")
    if notes:
        text = "\n".join(textwrap.fill(note, 150) for note in notes[:6])
        figure.text(0.01, 0.01, text, fontsize=6.5, va="bottom", ha="left", color="darkred")
    xs = [c[0] for n in nodes[1:] for c in n.footprint.corners()] + [i.footprint.x for i in placed] + [0]
    ys = [c[1] for n in nodes[1:] for c in n.footprint.corners()] + [i.footprint.y for i in placed] + [0]
    left.set_xlim(min(xs) - 0.04, max(xs) + 0.04)
    left.set_ylim(min(ys) - 0.04, max(ys) + 0.04)
    figure.tight_layout(rect=(0, 0.04 + 0.025 * min(len(notes), 6), 1, 1))
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = path.with_name(path.stem + ".tmp.png")
    figure.savefig(temporary, dpi=110)
    plt.close(figure)
    os.replace(temporary, path)
    return path
