"""PNG drawing of a scene graph in the task frame: footprints, node numbers, reference arrows."""

from __future__ import annotations

import math
from pathlib import Path

from hiviscont.tasks.scene_graph import SceneGraph

COLOURS = {"blue": "#3b6fd4", "green": "#3fa34d", "orange": "#f08a24", "red": "#d23c3c", "wood": "#b48a5a",
           "yellow": "#e8c930"}


def _colour(object_type: str) -> str:
    for name, colour in COLOURS.items():
        if object_type.startswith(name):
            return colour
    return "#999999"


def draw_scene_graph(graph: SceneGraph, path: Path, places: dict[int, tuple[float, float]] | None = None,
                     title: str | None = None) -> Path:
    """Draw nodes at `places` (task frame; default the recorded positions) and save a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    places = places or {n.index: n.position_task for n in graph.nodes}
    fig, ax = plt.subplots(figsize=(5, 5))
    for node in graph.nodes:
        x, y = places[node.index]
        if node.index == 0:
            ax.plot([x], [y], marker="s", color="black", markersize=8)
            ax.annotate("0 origin", (x, y), textcoords="offset points", xytext=(4, -12), fontsize=7)
            continue
        from hiviscont.workcell import DEFAULT_WORKCELL

        yaw = DEFAULT_WORKCELL.yaw_base_to_task(node.footprint.yaw)
        c, s = math.cos(yaw), math.sin(yaw)
        hl, hw = node.footprint.length / 2, node.footprint.width / 2
        corners = [(x + c * dx - s * dy, y + s * dx + c * dy) for dx, dy in ((-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw))]
        edge = "black" if not node.changed else "magenta"
        ax.add_patch(Polygon(corners, closed=True, facecolor=_colour(node.object_type), edgecolor=edge, alpha=0.85))
        label = f"{node.index}"
        if graph.kind == "goal" and node.concepts:
            label += "\n" + "+".join(node.concepts)
        ax.annotate(label, (x, y), ha="center", va="center", fontsize=6)
        rx, ry = places[node.reference]
        ax.annotate("", xy=(x, y), xytext=(rx, ry), arrowprops={"arrowstyle": "->", "color": "gray", "lw": 0.6})
    xs = [p[0] for p in places.values()]
    ys = [p[1] for p in places.values()]
    margin = 0.05
    ax.set_xlim(min(xs) - margin, max(xs) + margin)
    ax.set_ylim(min(ys) - margin, max(ys) + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("task x (m, right)")
    ax.set_ylabel("task y (m, top)")
    ax.set_title(title or (f"{graph.kind} graph" + (f": {graph.request}" if graph.request else "")), fontsize=8)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp.png")
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    tmp.replace(path)
    return path
