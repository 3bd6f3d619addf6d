"""Scoring a built structure against a session (shared/study/FORMAT.md), and comparing models.

Input is the simulator's ground truth after the build: every object with its type and pose in
the robot base frame. Objects inside the task area (grown by ``TASK_AREA_MARGIN_M``) count as
placed. Nodes are matched to placed objects in demonstration order: node i takes the unmatched
placed object nearest to where node i belongs *relative to its reference as actually built*
(the reference's placed footprint, the candidate's own footprint and FORMAT.md's placement rule),
within ``MATCH_RADIUS_M``; a node with no object that close is missing. When a reference is
missing, its own nominal position (recomputed the same way) stands in for it.

- node accuracy: fraction of nodes 1..N whose matched object has the expected type;
- success: all types right, every node within ``POSITION_TOLERANCE_M`` of its nominal position
  relative to its reference, and no two placed footprints overlapping by more than
  ``OVERLAP_TOLERANCE_M``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import asdict, dataclass, field

import numpy as np

from hiviscont.study.geometry import Footprint2D, leaf_size, overlap_depth, rotated_extent
from hiviscont.study.session import Session, nominal_layout, place_relative
from hiviscont.workcell import DEFAULT_WORKCELL, Workcell

POSITION_TOLERANCE_M = 0.03
OVERLAP_TOLERANCE_M = 0.005
# Farther than this from where it belongs, an object is not taken for the node. Adjacent nodes'
# nominal centres are at least 0.055 m apart (0.03 m objects + the 0.025 m gap), so a missing
# node cannot steal a correctly placed neighbour.
MATCH_RADIUS_M = 0.05
# Objects this far outside the task area's border still count as placed (pushed or dropped).
TASK_AREA_MARGIN_M = 0.03


@dataclass(frozen=True)
class PlacedObject:
    """One object of the simulator's ground truth (robot base frame, yaw about the vertical)."""

    name: str
    object_type: str
    x: float
    y: float
    yaw: float
    z: float = 0.0


@dataclass(frozen=True)
class TaskObject:
    """A placed object in the task frame with its footprint."""

    name: str
    object_type: str
    footprint: Footprint2D

    @property
    def extent(self) -> tuple[float, float]:
        return self.footprint.extent()


@dataclass
class NodeScore:
    index: int
    expected: str
    built: str | None  # type of the matched object; None: nothing where the node belongs
    object_name: str | None
    nominal_xy: tuple[float, float]  # task frame, relative to the reference as built
    position_error_m: float | None
    type_ok: bool
    position_ok: bool


@dataclass
class SessionScore:
    session_id: str
    success: bool
    node_accuracy: float
    nodes: list[NodeScore]
    overlaps: list[tuple[str, str, float]] = field(default_factory=list)
    unmatched_placed: list[str] = field(default_factory=list)

    @property
    def expected(self) -> list[str]:
        return [node.expected for node in self.nodes]

    @property
    def built(self) -> list[str | None]:
        return [node.built for node in self.nodes]

    def failure_reasons(self) -> list[str]:
        reasons = []
        for node in self.nodes:
            if node.built is None:
                reasons.append(f"node {node.index}: nothing placed where it belongs")
            elif not node.type_ok:
                reasons.append(f"node {node.index}: {node.built} instead of {node.expected}")
            if node.built is not None and not node.position_ok:
                reasons.append(f"node {node.index}: {node.position_error_m * 1000:.0f} mm from nominal")
        for first, second, depth in self.overlaps:
            reasons.append(f"{first} and {second} overlap by {depth * 1000:.1f} mm")
        return reasons

    def to_json(self) -> dict:
        return {"session_id": self.session_id, "success": self.success,
                "node_accuracy": self.node_accuracy, "expected": self.expected, "built": self.built,
                "nodes": [asdict(node) for node in self.nodes],
                "overlaps": [list(item) for item in self.overlaps],
                "unmatched_placed": self.unmatched_placed,
                "failure_reasons": self.failure_reasons()}


def to_task_objects(session: Session, objects: list[PlacedObject],
                    workcell: Workcell = DEFAULT_WORKCELL) -> list[TaskObject]:
    """The ground-truth objects lying in (or just beside) the task area, in the task frame."""
    placed = []
    for item in objects:
        if not workcell.task_area.contains(item.x, item.y, margin=-TASK_AREA_MARGIN_M):
            continue
        x, y = workcell.base_to_task(item.x, item.y)
        try:
            length, width, _ = leaf_size(session.domain, item.object_type)
        except KeyError:
            length = width = 0.0  # an unknown object still occupies its spot for matching
        placed.append(TaskObject(item.name, item.object_type,
                                 Footprint2D(x, y, length, width, workcell.yaw_base_to_task(item.yaw))))
    return placed


def score_build(session: Session, objects: list[PlacedObject],
                workcell: Workcell = DEFAULT_WORKCELL) -> SessionScore:
    """Score the simulator's ground truth after a build against the session's expected structure."""
    placed = to_task_objects(session, objects, workcell)
    layout = nominal_layout(session)
    # anchors[i]: position and extent node i is measured from (its placed object, else nominal).
    anchors: dict[int, tuple[tuple[float, float], tuple[float, float]]] = {0: ((0.0, 0.0), (0.0, 0.0))}
    taken: set[int] = set()
    node_scores = []
    for node, expected in zip(layout[1:], session.expected):
        ref_xy, ref_extent = anchors[node.reference]
        best = None
        for position, candidate in enumerate(placed):
            if position in taken:
                continue
            target = place_relative(ref_xy, ref_extent, candidate.extent, node.relation)
            error = math.hypot(candidate.footprint.x - target[0], candidate.footprint.y - target[1])
            if error <= MATCH_RADIUS_M and (best is None or error < best[0]):
                best = (error, position, target)
        if best is None:
            expected_extent = rotated_extent(*leaf_size(session.domain, expected)[:2], node.yaw)
            target = place_relative(ref_xy, ref_extent, expected_extent, node.relation)
            anchors[node.index] = (target, expected_extent)
            node_scores.append(NodeScore(node.index, expected, None, None, target, None, False, False))
            continue
        error, position, target = best
        taken.add(position)
        candidate = placed[position]
        anchors[node.index] = ((candidate.footprint.x, candidate.footprint.y), candidate.extent)
        node_scores.append(NodeScore(node.index, expected, candidate.object_type, candidate.name, target,
                                     error, candidate.object_type == expected,
                                     error <= POSITION_TOLERANCE_M))
    overlaps = []
    for i, first in enumerate(placed):
        for second in placed[i + 1:]:
            depth = overlap_depth(first.footprint, second.footprint)
            if depth > OVERLAP_TOLERANCE_M:
                overlaps.append((first.name, second.name, depth))
    count = len(node_scores)
    accuracy = sum(node.type_ok for node in node_scores) / count if count else 0.0
    success = bool(count) and all(n.type_ok and n.position_ok for n in node_scores) and not overlaps
    return SessionScore(session.id, success, accuracy, node_scores, overlaps,
                        [item.name for i, item in enumerate(placed) if i not in taken])


# ------------------------------------------------------------------------------ model comparison

def mean_std(values: list[float]) -> tuple[float, float]:
    """Mean and sample standard deviation (ddof 1, as the paper's table; 0 for one value)."""
    if not values:
        return (float("nan"), float("nan"))
    array = np.asarray(values, dtype=float)
    return float(array.mean()), float(array.std(ddof=1)) if len(array) > 1 else 0.0


def wilcoxon_signed_rank(first: list[float], second: list[float]) -> dict:
    """Two-sided Wilcoxon signed-rank test of paired values (scipy), robust to degenerate input.

    Zero differences are dropped (scipy's ``zero_method="wilcox"``, the classic test). With no
    non-zero difference, or fewer than one pair, the test is undefined: statistic and p-value are
    None and ``note`` says why, instead of raising or returning NaN.
    """
    if len(first) != len(second):
        raise ValueError(f"paired samples differ in length: {len(first)} vs {len(second)}")
    a, b = np.asarray(first, dtype=float), np.asarray(second, dtype=float)
    differences = a - b
    nonzero = int(np.count_nonzero(differences))
    result = {"n_pairs": int(len(a)), "n_nonzero": nonzero,
              "mean_difference": float(differences.mean()) if len(a) else None,
              "statistic": None, "p_value": None, "note": ""}
    if len(a) == 0:
        result["note"] = "no paired sessions: test not run"
        return result
    if nonzero == 0:
        result["note"] = "all paired differences are zero (identical results): test undefined, no difference"
        return result
    from scipy.stats import wilcoxon

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        outcome = wilcoxon(a, b, zero_method="wilcox", alternative="two-sided")
    result["statistic"] = float(outcome.statistic)
    result["p_value"] = float(outcome.pvalue)
    notes = []
    if nonzero < 6:
        notes.append(f"only {nonzero} non-zero differences: p cannot fall below "
                     f"{2 / 2 ** nonzero:.3g}")
    notes.extend(str(w.message) for w in caught)
    result["note"] = "; ".join(notes)
    return result


@dataclass
class SessionRecord:
    """One session run for one model: its score (None when nothing could be scored) and error."""

    session_id: str
    success: bool
    node_accuracy: float
    expected: list[str]
    built: list[str | None]
    error: str = ""
    wall_s: float = 0.0
    score: dict | None = None
    figure: str = ""

    def to_json(self) -> dict:
        return asdict(self)


def record_from_score(score: SessionScore, error: str = "", wall_s: float = 0.0) -> SessionRecord:
    return SessionRecord(score.session_id, score.success and not error, score.node_accuracy,
                         score.expected, score.built, error, wall_s, score.to_json())


def summarise_model(records: list[SessionRecord]) -> dict:
    """success_rate and node_accuracy (means) with their sample std over the scored sessions."""
    if not records:
        return {"success_rate": None, "success_rate_std": None, "node_accuracy": None,
                "node_accuracy_std": None, "n_sessions": 0, "n_errors": 0}
    success = [1.0 if record.success else 0.0 for record in records]
    accuracy = [record.node_accuracy for record in records]
    success_mean, success_std = mean_std(success)
    accuracy_mean, accuracy_std = mean_std(accuracy)
    return {"success_rate": success_mean, "success_rate_std": success_std,
            "node_accuracy": accuracy_mean, "node_accuracy_std": accuracy_std,
            "n_sessions": len(records), "n_errors": sum(bool(r.error) for r in records)}


def compare_models(records_by_model: dict[str, list[SessionRecord]]) -> list[dict]:
    """Wilcoxon tests between every pair of models on the sessions both have records of."""
    names = list(records_by_model)
    tests = []
    for i, first in enumerate(names):
        for second in names[i + 1:]:
            by_id_a = {r.session_id: r for r in records_by_model[first]}
            by_id_b = {r.session_id: r for r in records_by_model[second]}
            shared = [sid for sid in by_id_a if sid in by_id_b]
            for metric in ("node_accuracy", "success"):
                values_a = [float(getattr(by_id_a[sid], metric)) for sid in shared]
                values_b = [float(getattr(by_id_b[sid], metric)) for sid in shared]
                tests.append({"models": [first, second], "metric": metric, "sessions": shared,
                              **wilcoxon_signed_rank(values_a, values_b)})
    return tests


MODEL_TITLES = {"hiviscont": "Hi-Viscont", "falcon": "FALCON", "hull": "hull (ours)"}


def _percent(mean: float | None, std: float | None) -> str:
    if mean is None or math.isnan(mean):
        return "n/a"
    return f"${mean * 100:.2f}\\pm{std * 100:.2f}$"


def markdown_table(summaries: dict[str, dict], tests: list[dict] | None = None) -> str:
    """The paper's study table (Success Rate, Node Accuracy in %, mean ± sample std per model)."""
    names = list(summaries)
    header = "| Metrics | " + " | ".join(MODEL_TITLES.get(n, n) for n in names) + " |"
    lines = [header, "|" + "---|" * (len(names) + 1)]
    lines.append("| Success Rate(%) | " + " | ".join(
        _percent(summaries[n]["success_rate"], summaries[n]["success_rate_std"]) for n in names) + " |")
    lines.append("| Node Accuracy(%) | " + " | ".join(
        _percent(summaries[n]["node_accuracy"], summaries[n]["node_accuracy_std"]) for n in names) + " |")
    lines.append("| Sessions | " + " | ".join(
        f"{summaries[n]['n_sessions']} ({summaries[n]['n_errors']} errors)" for n in names) + " |")
    text = "\n".join(lines) + "\n"
    for test in tests or []:
        a, b = (MODEL_TITLES.get(n, n) for n in test["models"])
        if test["p_value"] is None:
            outcome = test["note"]
        else:
            outcome = f"W={test['statistic']:.1f}, p={test['p_value']:.3g}"
            if test["note"]:
                outcome += f" ({test['note']})"
        text += (f"\nWilcoxon signed-rank, {a} vs {b}, {test['metric']} over {test['n_pairs']} sessions: "
                 f"{outcome}")
    return text + ("\n" if tests else "")
