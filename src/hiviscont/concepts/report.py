"""`hiviscont report`: the concept-learning results report (docs/results/) from stored vqa.json runs.

Inputs: every `vqa.json` under the results directory (stored as runs/<domain>_<config>_seed<fold
seed>/vqa.json). Runs are grouped by domain and configuration name. Fold seeds 0-2 are the reported
partitions and the only ones in the headline tables; development runs (fold seeds >= 100) and any
other fold seed have sections of their own. Per group: mean and std (numpy's, ddof 0, as vqa.json)
over every fold of every fold seed, means per fold seed, paired t-tests (scipy.stats.ttest_rel, the
unit one fold's group F1) between each pair of models per fold seed and pooled over fold seeds,
the paper's Table 1 (test concepts only, split into leaf and non-leaf) and its tables by concept
type, the paper's figures beside ours, and each run's provenance. Output: README.md and one PNG
per domain and configuration (matplotlib Agg); the same inputs give the same files.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from itertools import combinations
from pathlib import Path

import numpy as np
from scipy import stats

from hiviscont.concepts.data import fold_seed_kind

# F1 mean and std over five folds, hiviscont-aaai2024.tex (/work/shared/paper); no CUB domain here.
PAPER_F1 = {
    # Table 1 (tab:test_three): F1 on the test concepts
    "test_concepts": {"house": {"hiviscont": (86.41, 5.28), "falcon": (87.17, 4.17)},
                      "zoo": {"hiviscont": (83.50, 8.44), "falcon": (85.12, 6.64)},
                      "cub": {"hiviscont": (74.39, 7.04), "falcon": (73.40, 5.77)}},
    # Table 2 (tab:CUB_depth): CUB by depth of concept (not reproduced: no CUB domain)
    "cub_depth": {"hiviscont": {"species": (87.1, 2.0), "genera": (90.4, 0.6), "family": (90.7, 1.7),
                                "order": (92.0, 0.8), "class": (95.9, 8.2)},
                  "falcon": {"species": (86.5, 1.4), "genera": (88.2, 1.0), "family": (84.3, 1.4),
                             "order": (84.3, 3.2), "class": (99.3, 1.0)}},
    # Table 3 (tab:house_type): house by concept type
    "house": {"hiviscont": {"object": (88.46, 1.58), "color": (99.24, 0.70), "affordance": (89.86, 9.12)},
              "falcon": {"object": (89.28, 0.93), "color": (87.27, 5.83), "affordance": (57.35, 9.23)}},
    # Table 4 (tab:zoo_type): zoo by leaf and non-leaf
    "zoo": {"hiviscont": {"leaf": (87.93, 3.40), "non_leaf": (85.84, 5.79)},
            "falcon": {"leaf": (88.99, 3.75), "non_leaf": (66.15, 5.34)}},
}
# Paired t-tests Hi-Viscont vs FALCON on F1, the paper's VQA Results text (p only).
PAPER_P = {"house": {"color": "0.005", "affordance": "0.002"}, "zoo": {"non_leaf": "0.001"}}
PAPER_NAMES = {"hiviscont": "Hi-Viscont", "falcon": "FALCON"}
TEST_GROUPS = ("all", "leaf", "non_leaf")


@dataclass
class Run:
    path: Path
    summary: dict
    domain: str
    config: str
    fold_seed: int | None
    provenance: dict = field(default_factory=dict)

    @property
    def kind(self) -> str:
        return "unknown" if self.fold_seed is None else fold_seed_kind(self.fold_seed)

    @property
    def models(self) -> list[str]:
        return list(self.summary["models"])

    @property
    def groups(self) -> list[str]:
        return list(self.summary.get("groups", []))

    def group_folds(self, model: str, group: str) -> list[float]:
        """Per-fold group F1 (balanced questions, every concept), as vqa.json stores it."""
        return list(self.summary["models"].get(model, {}).get("f1", {}).get(group, {}).get("folds", []))

    def concept_groups(self, concept: str) -> list[str]:
        stored = self.summary.get("concept_groups")
        if stored is not None:
            return stored.get(concept, [])
        return _graph_groups(self.domain, concept)

    def test_folds(self, model: str, group: str) -> list[float]:
        """Per-fold mean F1 over the fold's test concepts in `group` (all, leaf or non_leaf)."""
        values = []
        for fold, tests in zip(self.summary.get("per_concept", []), self.summary.get("test_concepts", [])):
            scores = [fold[model][c]["f1"] for c in tests
                      if c in fold.get(model, {}) and group in self.concept_groups(c)]
            if scores:
                values.append(float(np.mean(scores)))
        return values


_GRAPHS: dict = {}


def _graph_groups(domain: str, concept: str) -> list[str]:
    """A concept's evaluation groups from the domain's graph (runs stored before concept_groups)."""
    if domain not in _GRAPHS:
        from hiviscont.concepts.graph import load_graph
        _GRAPHS[domain] = load_graph(domain)
    graph = _GRAPHS[domain]
    if concept not in graph.concepts:
        return []
    groups = ["all", graph.kind(concept)]
    if graph.concept_types[concept] not in groups:
        groups.append(graph.concept_types[concept])
    return groups


def load_runs(results_dir: Path) -> list[Run]:
    """Every vqa.json under results_dir, sorted by path. The fold seed is the provenance's, else the
    directory name's `seed<N>` suffix (runs stored before provenance), else unknown."""
    runs = []
    for path in sorted(results_dir.rglob("vqa.json")):
        summary = json.loads(path.read_text())
        provenance = summary.get("provenance", {})
        fold_seed = provenance.get("fold_seed")
        if fold_seed is None:
            match = re.search(r"seed(\d+)$", path.parent.name)
            fold_seed = int(match.group(1)) if match else None
        runs.append(Run(path, summary, summary["domain"], summary.get("config", {}).get("name", "?"),
                        fold_seed, provenance))
    return runs


def mean_std(values: list[float]) -> tuple[float, float] | None:
    return (float(np.mean(values)), float(np.std(values))) if values else None


def paired_t(x: list[float], y: list[float]) -> dict | None:
    """ttest_rel over paired folds; None with fewer than two pairs or no difference at all."""
    if len(x) != len(y) or len(x) < 2 or np.all(np.array(x) == np.array(y)):
        return None
    t, p = stats.ttest_rel(x, y)
    return {"t": float(t), "p": float(p), "n": len(x), "mean_difference": float(np.mean(np.subtract(x, y)))}


def _cell(value: tuple[float, float] | None) -> str:
    return "-" if value is None else f"{value[0]:.2f} ± {value[1]:.2f}"


def _t_cell(test: dict | None) -> str:
    if test is None:
        return "-"
    return f"{test['mean_difference']:+.2f}, t = {test['t']:.3f}, p = {test['p']:.4g} (n = {test['n']})"


def _ordered(items) -> list:
    seen: list = []
    for item in items:
        if item not in seen:
            seen.append(item)
    return seen


class Group:
    """The runs of one domain and configuration with fold seeds of one kind."""

    def __init__(self, domain: str, config: str, runs: list[Run]):
        self.domain, self.config = domain, config
        self.runs = sorted(runs, key=lambda r: (r.fold_seed is None, r.fold_seed or 0, str(r.path)))
        self.models = _ordered(m for r in self.runs for m in r.models)
        self.groups = _ordered(g for r in self.runs for g in r.groups)
        self.seeds = [r.fold_seed for r in self.runs]

    def pooled(self, model: str, group: str, test: bool = False) -> list[float]:
        return [v for r in self.runs if model in r.models
                for v in (r.test_folds(model, group) if test else r.group_folds(model, group))]

    def pooled_pair(self, a: str, b: str, group: str, test: bool = False) -> tuple[list[float], list[float]]:
        x: list[float] = []
        y: list[float] = []
        for r in self.runs:
            if a in r.models and b in r.models:
                xa = r.test_folds(a, group) if test else r.group_folds(a, group)
                yb = r.test_folds(b, group) if test else r.group_folds(b, group)
                if len(xa) == len(yb):
                    x += xa
                    y += yb
        return x, y

    def fold_count(self) -> int:
        return sum(int(r.summary.get("folds", 0)) for r in self.runs)

    def digests(self) -> list[str]:
        return _ordered(r.provenance.get("config_digest", "unrecorded") for r in self.runs)


def _seed_list(seeds) -> str:
    return ", ".join("?" if s is None else str(s) for s in seeds)


def render_group(group: Group, headline: bool, figure: str | None) -> list[str]:
    domain, models, groups = group.domain, group.models, group.groups
    lines = [f"## {domain} / {group.config}: fold seeds {_seed_list(group.seeds)} "
             f"({group.fold_count()} folds)", ""]
    digests = group.digests()
    if len(digests) > 1:
        lines += [f"**Warning: the runs differ in configuration digest ({', '.join(digests)}); the pooled "
                  "figures mix configurations.**", ""]
    if headline:
        missing = [s for s in (0, 1, 2) if s not in group.seeds]
        if missing:
            lines += [f"Reported fold seeds missing: {_seed_list(missing)}.", ""]
    if figure:
        lines += [f"![F1 by concept group, {domain} / {group.config}]({figure})", ""]
    paper_types = PAPER_F1.get(domain, {}) if headline else {}
    table_name = {"house": "Table 3", "zoo": "Table 4"}.get(domain, "")
    # Table 1: test concepts only
    lines += ["### Test concepts only (the paper's Table 1, split into leaf and non-leaf)", "",
              "F1 on each fold's test concepts (`test_concepts` of vqa.json), balanced questions; mean ± std "
              "over the folds with such a test concept.", "", "| model | all test concepts | leaf | non-leaf |", "|---|---|---|---|"]
    folds = group.fold_count()
    for model in models:
        cells = []
        for g in TEST_GROUPS:
            values = group.pooled(model, g, test=True)
            cells.append(_cell(mean_std(values)) + (f" ({len(values)} of {folds} folds)" if len(values) < folds else ""))
        lines.append(f"| {model} | " + " | ".join(cells) + " |")
    if headline:
        for model, value in PAPER_F1["test_concepts"].get(domain, {}).items():
            lines.append(f"| paper {PAPER_NAMES[model]} | {_cell(value)} | | |")
    # all concepts by the evaluation's groups (the paper's tables by concept type)
    lines += ["", f"### All concepts by group{f' (the paper {table_name} beside ours)' if paper_types else ''}", "",
              "F1 per fold averaged over the group's concepts (vqa.json `models.<m>.f1.<group>.folds`); mean ± std "
              "over folds.", "", "| model | " + " | ".join(groups) + " |", "|---|" + "---|" * len(groups)]
    for model in models:
        lines.append(f"| {model} | " + " | ".join(_cell(mean_std(group.pooled(model, g))) for g in groups) + " |")
    for model, values in paper_types.items():
        lines.append(f"| paper {PAPER_NAMES[model]} | " + " | ".join(_cell(values.get(g)) if g in values else ""
                                                                      for g in groups) + " |")
    # per fold seed
    lines += ["", "### Per fold seed", "", "| fold seed | folds | model | " + " | ".join(groups) + " |",
              "|---|---|---|" + "---|" * len(groups)]
    for run in group.runs:
        for model in run.models:
            lines.append(f"| {_seed_list([run.fold_seed])} | {run.summary.get('folds', '?')} | {model} | "
                         + " | ".join(_cell(mean_std(run.group_folds(model, g))) for g in groups) + " |")
    # paired t-tests
    if len(models) >= 2:
        seeds_cols = [_seed_list([r.fold_seed]) for r in group.runs]
        header = "| group | pair | " + " | ".join(f"fold seed {s}" for s in seeds_cols) + " | pooled |"
        has_paper_p = headline and domain in PAPER_P
        if has_paper_p:
            header += " paper p |"
        lines += ["", "### Paired t-tests on F1 (unit: one fold's group F1)", "",
                  "Mean difference (first minus second), t, p and pairs.", "", header,
                  "|---|---|" + "---|" * (len(seeds_cols) + 1 + int(has_paper_p))]
        for g in ["test concepts"] + groups:
            test = g == "test concepts"
            key = "all" if test else g
            for a, b in combinations(models, 2):
                cells = []
                for run in group.runs:
                    if a in run.models and b in run.models:
                        x = run.test_folds(a, key) if test else run.group_folds(a, key)
                        y = run.test_folds(b, key) if test else run.group_folds(b, key)
                        cells.append(_t_cell(paired_t(x, y)))
                    else:
                        cells.append("-")
                cells.append(_t_cell(paired_t(*group.pooled_pair(a, b, key, test))))
                if has_paper_p:
                    paper = PAPER_P[domain].get(g, "") if {a, b} == {"hiviscont", "falcon"} and not test else ""
                    cells.append(paper)
                lines.append(f"| {g} | {a} vs {b} | " + " | ".join(cells) + " |")
    lines.append("")
    return lines


def bar_chart(group: Group, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    groups, models = group.groups, group.models
    paper = PAPER_F1.get(group.domain, {})
    fig, ax = plt.subplots(figsize=(1.4 * len(groups) + 2.5, 3.6))
    width = 0.8 / max(len(models), 1)
    for k, model in enumerate(models):
        values = [mean_std(group.pooled(model, g)) or (0.0, 0.0) for g in groups]
        x = np.arange(len(groups)) + k * width
        ax.bar(x, [v[0] for v in values], width, yerr=[v[1] for v in values], label=model, capsize=3)
        if model in paper:
            marks = [(xi, paper[model][g][0]) for xi, g in zip(x, groups) if g in paper[model]]
            if marks:
                ax.plot(*zip(*marks), "D", color="crimson", markersize=6, linestyle="none",
                        label=None if "paper" in ax.get_legend_handles_labels()[1] else "paper")
    ax.set_xticks(np.arange(len(groups)) + width * (len(models) - 1) / 2)
    ax.set_xticklabels(groups)
    ax.set_ylabel("F1")
    ax.set_ylim(0, 105)
    ax.set_title(f"{group.domain} / {group.config}: fold seeds {_seed_list(group.seeds)} ({group.fold_count()} folds)")
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(path, dpi=110, metadata={"Software": None})
    plt.close(fig)


def _relative(path: Path, base: Path) -> str:
    try:
        return str(path.resolve().relative_to(base.resolve()))
    except ValueError:
        return str(path)


def _groups_of(runs: list[Run]) -> list[Group]:
    keys = _ordered((r.domain, r.config) for r in runs)
    return [Group(d, c, [r for r in runs if (r.domain, r.config) == (d, c)]) for d, c in keys]


def render_report(runs: list[Run], results_dir: Path) -> tuple[str, dict[str, Group]]:
    """The README's markdown (run paths relative to results_dir) and the headline groups by PNG name."""
    lines = ["# Concept-learning results", "",
             "Generated by `hiviscont report` from the stored runs under `runs/` (do not edit by hand: add a run "
             "with `hiviscont vqa ... --fold-seed N --out docs/results/runs/<domain>_<config>_seed<N>`, then "
             "`hiviscont report`).", "",
             "Protocol: five concept folds per fold seed; the fold seed chooses the concept partition, the "
             "configuration's seed the training. **Fold seeds 0, 1 and 2 are the reported partitions** and the only "
             "ones in the headline tables; fold seeds >= 100 are development partitions (for choosing anything), "
             "reported apart. F1 on balanced yes/no questions per concept; std is over folds (ddof 0); paired "
             "t-tests pair folds (scipy.stats.ttest_rel). Paper figures: hiviscont-aaai2024 Tables 1, 3 and 4 "
             "(five folds; its Table 2 is CUB, which is not reproduced here).", "",
             "Sensors: the images are the renderer's, without the RGB-D sensor model (hiviscont.robot.sensor_model); "
             "the study replays say which sensors they ran with (study.json `sensors`).", ""]
    duplicates = [k for k in _ordered((r.domain, r.config, r.fold_seed) for r in runs)
                  if sum((r.domain, r.config, r.fold_seed) == k for r in runs) > 1]
    if duplicates:
        lines += ["**Warning: more than one run of " + "; ".join(f"{d} / {c} fold seed {s}" for d, c, s in duplicates)
                  + " (each is counted).**", ""]
    lines += ["## Runs", "", "| run | domain | config | fold seed | kind | folds | models | commit | config digest "
              "| training seed | threads | runner | wall |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    notes: list[str] = []
    for run in sorted(runs, key=lambda r: ({"reported": 0, "development": 1}.get(r.kind, 2), str(r.path))):
        p = run.provenance
        wall = p.get("wall_s", run.summary.get("seconds"))
        note = ""
        if p.get("note"):
            notes.append(p["note"])
            note = f" [{len(notes)}]"
        lines.append(f"| `{_relative(run.path.parent, results_dir)}` | {run.domain} | {run.config} | "
                     f"{_seed_list([run.fold_seed])} | {run.kind} | {run.summary.get('folds', '?')} | "
                     f"{', '.join(run.models)} | `{p.get('commit', 'unrecorded')}`{note} | "
                     f"`{p.get('config_digest', 'unrecorded')}` | {p.get('training_seed', '?')} | "
                     f"{p.get('threads', '?')} | {p.get('runner', '?')} | "
                     f"{'?' if wall is None else f'{wall / 60:.1f} min'} |")
    lines += [""] + [f"[{k}] {n}  " for k, n in enumerate(notes, 1)] + ([""] if notes else [])
    figures: dict[str, Group] = {}
    sections = (("reported", "Reported results (fold seeds 0-2)", True),
                ("development", "Development runs (fold seeds >= 100; not results)", False),
                ("other", "Other fold seeds (neither reported nor development)", False),
                ("unknown", "Runs of unknown fold seed", False))
    for kind, title, headline in sections:
        chosen = [r for r in runs if r.kind == kind]
        if not chosen and kind != "reported":
            continue
        lines += [f"# {title}", ""]
        if not chosen:
            lines += ["No reported runs yet.", ""]
        for group in _groups_of(chosen):
            figure = None
            if headline:
                figure = f"{group.domain}_{group.config}_f1.png"
                figures[figure] = group
            lines += render_group(group, headline, figure)
    return "\n".join(lines).rstrip() + "\n", figures


def write_report(results_dir: Path, out_dir: Path) -> dict:
    """README.md and the headline PNGs in out_dir from every vqa.json under results_dir."""
    runs = load_runs(results_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    text, figures = render_report(runs, results_dir)
    for name, group in figures.items():
        bar_chart(group, out_dir / name)
    index = out_dir / "README.md"
    index.write_text(text)
    return {"index": index, "runs": [r.path for r in runs], "figures": [out_dir / n for n in figures]}
