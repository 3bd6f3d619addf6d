"""One-shot concept learners in box space: FALCON, Hi-Viscont (FALCON + ARGNN), and `hull`.

FALCON (Mei et al. 2022; facts from FALCON-Release, models/fewshot/falcon and models/fewshot/nn):
  1. K = 128 particles are drawn from the prior: per dimension a 3-way Dirichlet (21.85, 21.86, 3.96)
     sample (a, b, c) gives centre 0.5 (b - a) and offset 0.5 c;
  2. the relation GNN (two layers) passes messages from every related known concept to each particle
     along the typed edge (has_color / has_affordance / is_a);
  3. the example GNN (two layers) passes a message from the example object's box;
  4. each particle is scored by its entailment by the example, log Vol(particle ∩ example) /
     Vol(particle), and the best one is kept (REDUCTION "max"; "mean" weights them instead).
A GNN layer works per dimension: the message MLP (4 -> 20 -> 10 per edge type, no biases, leaky
ReLU) reads (centre, offset) of source and target, the messages are max-aggregated over edges, and
the updater MLP (2 + 10 -> 20 -> 4) adds sigmoid(gate) x value to the target's (centre, offset).

Hi-Viscont (Gu et al. 2024) learns the novel concept by FALCON's method, then its Ancestor
Relational GNN writes each related concept's new box, e1_c' = ARGNN(o_c, rel, e0_c'): a GNN of
FALCON's kind with a message from the example's box to the related concept's current box along the
relation type. It is trained in the insertion rounds by validation questions on every related
concept (training.insert_concept).

`hull` is ours, not the paper's: Hi-Viscont's structure with a most-specific-hypothesis rule in
place of the ARGNN. A concept with no known relatives starts at its example grown by a learned
margin; an update grows the related concept's box to the hull of its old box and the new example
plus a margin per relation type and dimension, optionally shrinking with the number of examples
the hull holds (`relation_margin_decays`), moving part of the way (`argnn_move`) or corrected by a
learned residual (`argnn_residual`).

Where ours differs from the published code: boxes are clamped to offset >= 1e-4 after each learner
(our memory stores valid boxes); the Hi-Viscont code squashes GNN outputs into (-0.5, 0.5) to fit
its ImageNet encoder's features, ours live in (-2, 2) and are not squashed; the Dirichlet
concentration stays at FALCON's value (sampled without reparameterisation, and Hi-Viscont's code
trains no prior regulariser); the ARGNN sends each related concept the message along its own
relation type (the Hi-Viscont code uses the first relation's type for all).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch
import torch.nn.functional as F
from torch import nn

from hiviscont.concepts.box import EMBEDDING_DIM, BoxConfig, log_containment, object_box, stack_box
from hiviscont.concepts.graph import RELATION_TYPES

MODEL_NAMES = ("hiviscont", "falcon", "hull")
# the model the concept server, run_nodes.sh and the demo use unless told otherwise: the best on the
# development partitions (fold seed 100, `fast`, five folds; non-leaf F1 hull / hiviscont / falcon:
# house 95.1 / 82.1 / 53.0, zoo 88.5 / 73.4 / 46.5; leaves within 1.5 of each other)
DEPLOYED_MODEL = "hull"
# examples at which a count-dependent hull margin equals the relation's learned margin
MARGIN_REFERENCE = 4


def examples_absorbed(concept: str, relations: dict[str, list[tuple[str, str]]], present: set[str]) -> int:
    """How many examples a hull box of `concept` is the hull of, for a concept that began at its own
    example (it has no relations of its own): that one plus one per present concept related to it.
    0 for any other concept (its box came from the one-shot learner, not from examples)."""
    if relations.get(concept):
        return 0
    return 1 + sum(1 for other in present if other != concept
                   and any(target == concept for _, target in relations.get(other, [])))


@dataclass(frozen=True)
class LearnerConfig:
    dim: int = EMBEDDING_DIM
    particles: int = 128  # FALCON: BAYES.N_PARTICLES
    gnn_layers: int = 2   # FALCON: GNN.N_LAYERS
    gnn_mid: int = 20     # FALCON: GNN.MID_CHANNELS
    gnn_out: int = 10     # FALCON: GNN.OUT_CHANNELS
    prior_concentration: tuple = (21.85, 21.86, 3.96)  # FALCON: BAYES.PRIOR.BOX_PARAMS
    prior_scale: float = 0.5
    # hull only: the residual MLP's width, the root margin and the per-relation margin starts
    hidden: int = 128
    relation_embedding: int = 16
    hull_margin: float = 0.15
    relation_margins: dict = field(default_factory=dict)
    argnn_residual: bool = False
    # hull only: the share of the way from the old box to the hull that an update moves, learned per
    # relation type and dimension from this start (1: the hull itself, no parameter)
    argnn_move: float = 1.0
    # hull only: with an exponent g > 0 for a relation type, a root's margin after n examples along it
    # is the relation's margin times (MARGIN_REFERENCE / n)^g, the hull re-derived at each update;
    # few examples (a roof's five) leave more of the members' spread uncovered than many (sixteen)
    relation_margin_decays: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        for name in ("relation_margins", "relation_margin_decays"):
            unknown = set(getattr(self, name)) - set(RELATION_TYPES)
            if unknown:
                raise ValueError(f"{name} names unknown relation types {sorted(unknown)}")
        if not 0.0 < self.argnn_move <= 1.0:
            raise ValueError(f"argnn_move must be in (0, 1], not {self.argnn_move}")
        if self.particles < 1 or self.gnn_layers < 1:
            raise ValueError("particles and gnn_layers must be >= 1")
        if len(self.prior_concentration) != 3 or min(self.prior_concentration) <= 0:
            raise ValueError(f"prior_concentration must be three positive numbers, not {self.prior_concentration}")


def _falcon_mlp(inputs: int, hidden: int, outputs: int) -> nn.Sequential:
    """FALCON's MLP: linear, leaky ReLU, linear, without biases."""
    return nn.Sequential(nn.Linear(inputs, hidden, bias=False), nn.LeakyReLU(), nn.Linear(hidden, outputs, bias=False))


class BoxGNNLayer(nn.Module):
    """One message-passing step into a target box from typed source edges, per dimension."""

    def __init__(self, mid: int, out: int, edge_types: int) -> None:
        super().__init__()
        self.out, self.edge_types = out, edge_types
        self.message = _falcon_mlp(4, mid, out * edge_types)
        self.updater = _falcon_mlp(2 + out, mid, 4)

    def forward(self, target: torch.Tensor, sources: torch.Tensor, edges: torch.Tensor) -> torch.Tensor:
        """target (P, 2, D), sources (P, E, 2, D), edges (E,) type indices -> the new target (P, 2, D)."""
        to = target.transpose(-1, -2)  # (P, D, 2): centre, offset per dimension
        count, dim = to.shape[0], to.shape[1]
        if sources.shape[1]:
            frm = sources.transpose(-1, -2)  # (P, E, D, 2)
            pairs = torch.cat([frm, to[:, None].expand_as(frm)], dim=-1)
            messages = self.message(pairs).view(count, frm.shape[1], dim, self.edge_types, self.out)
            typed = F.one_hot(edges, self.edge_types).to(messages.dtype)
            aggregated = torch.einsum("pedko,ek->pedo", messages, typed).max(dim=1).values
        else:
            aggregated = to.new_zeros(count, dim, self.out)
        gate, value = self.updater(torch.cat([to, aggregated], dim=-1)).chunk(2, dim=-1)
        return (to + torch.sigmoid(gate) * value).transpose(-1, -2)


class BoxGNN(nn.Module):
    """FALCON's ConceptGraphGNN: layers of BoxGNNLayer updating one target box."""

    def __init__(self, config: LearnerConfig, edge_types: int) -> None:
        super().__init__()
        self.layers = nn.ModuleList(BoxGNNLayer(config.gnn_mid, config.gnn_out, edge_types)
                                    for _ in range(config.gnn_layers))
        with torch.no_grad():  # FALCON's initialisation: the last update starts by widening the offset
            self.layers[-1].updater[-1].weight[3] += 1.0

    def forward(self, target: torch.Tensor, sources: torch.Tensor, edges: torch.Tensor) -> torch.Tensor:
        for layer in self.layers:
            target = layer(target, sources, edges)
        return target


class DirichletPrior(nn.Module):
    """FALCON's box prior: per dimension a Dirichlet sample (a, b, c), centre s (b - a), offset s c."""

    def __init__(self, dim: int, concentration: tuple, scale: float) -> None:
        super().__init__()
        self.dim, self.scale = dim, scale
        self.register_buffer("concentration", torch.tensor([float(c) for c in concentration]))

    def sample(self, count: int) -> torch.Tensor:
        drawn = torch.distributions.Dirichlet(self.concentration).sample((count, self.dim))  # (K, D, 3)
        return torch.stack([self.scale * (drawn[..., 1] - drawn[..., 0]), self.scale * drawn[..., 2]], dim=-2)


def _relation_indices(relations: list[str]) -> torch.Tensor:
    return torch.tensor([RELATION_TYPES.index(r) for r in relations], dtype=torch.long)


class ConceptLearner(nn.Module):
    """FALCON's one-shot learner; related concepts are never changed."""

    MODEL = "falcon"
    ancestor_update = False

    def __init__(self, config: LearnerConfig = LearnerConfig()) -> None:
        super().__init__()
        self.config = config
        self.box_config = BoxConfig(dim=config.dim)
        self.prior = DirichletPrior(config.dim, config.prior_concentration, config.prior_scale)
        self.relation_gnn = BoxGNN(config, len(RELATION_TYPES))
        self.example_gnn = BoxGNN(config, 1)

    @property
    def model_name(self) -> str:
        return self.MODEL

    def particles(self, example_centre: torch.Tensor, related: list[tuple[str, torch.Tensor]],
                  drawn: torch.Tensor | None = None) -> torch.Tensor:
        """The candidate boxes (K, 2, D) after the relation and example GNNs, from `drawn` prior
        samples (default: K fresh ones). Each particle is updated on its own."""
        particles = (self.prior.sample(self.config.particles) if drawn is None else drawn).to(example_centre.dtype)
        count = particles.shape[0]
        if related:
            sources = torch.stack([box for _, box in related])[None].expand(count, -1, -1, -1)
            particles = self.relation_gnn(particles, sources, _relation_indices([r for r, _ in related]))
        example = object_box(example_centre, self.box_config)
        particles = self.example_gnn(particles, example[None, None].expand(count, 1, -1, -1),
                                     torch.zeros(1, dtype=torch.long))
        return stack_box(particles[:, 0], particles[:, 1])

    def particle_scores(self, boxes: torch.Tensor, example_centre: torch.Tensor) -> torch.Tensor:
        """FALCON's weight of each particle (K,): log Vol(particle ∩ example) / Vol(particle)."""
        return log_containment(boxes, object_box(example_centre, self.box_config)[None])[:, 0]

    def new_concept(self, example_centre: torch.Tensor, related: list[tuple[str, torch.Tensor]],
                    hard: bool = True) -> torch.Tensor:
        """Box (2, D) of a novel concept from one example (D,) and its related known boxes: the best
        particle (hard, FALCON's "max" reduction) or their score-weighted mean ("mean")."""
        drawn = self.prior.sample(self.config.particles)
        if hard:
            # the gradient reaches only the best particle: choose without a graph, then redo that one
            training = torch.is_grad_enabled()
            with torch.no_grad():
                boxes = self.particles(example_centre, related, drawn)
                best = int(torch.argmax(self.particle_scores(boxes, example_centre)))
            return self.particles(example_centre, related, drawn[best:best + 1])[0] if training else boxes[best]
        boxes = self.particles(example_centre, related, drawn)
        score = self.particle_scores(boxes, example_centre)
        weights = torch.softmax(score, dim=0)
        mean = (weights[:, None, None] * boxes).sum(dim=0)
        return stack_box(mean[0], mean[1])

    def update_ancestor(self, example_centre: torch.Tensor, relation: str, box: torch.Tensor,
                        absorbed: int = 0) -> torch.Tensor:
        """The related concept's box after a new concept's example arrived along `relation`."""
        return box


class HiViscontLearner(ConceptLearner):
    """FALCON's learner plus the ARGNN, which rewrites every related concept's box."""

    MODEL = "hiviscont"
    ancestor_update = True

    def __init__(self, config: LearnerConfig = LearnerConfig()) -> None:
        super().__init__(config)
        self.argnn = BoxGNN(config, len(RELATION_TYPES))

    def update_ancestor(self, example_centre: torch.Tensor, relation: str, box: torch.Tensor,
                        absorbed: int = 0) -> torch.Tensor:
        """e1_c' = ARGNN(o_c, rel, e0_c'); `absorbed` is not used (the hull rule's count)."""
        example = object_box(example_centre, self.box_config)
        updated = self.argnn(box[None], example[None, None], _relation_indices([relation]))[0]
        return stack_box(updated[0], updated[1])


class HullLearner(ConceptLearner):
    """FALCON's learner plus our hull rule for related concepts (see the module doc)."""

    MODEL = "hull"
    ancestor_update = True

    def __init__(self, config: LearnerConfig = LearnerConfig()) -> None:
        super().__init__(config)
        d2 = 2 * config.dim
        self.relation_embedding = nn.Embedding(len(RELATION_TYPES), config.relation_embedding)
        self.residual = nn.Sequential(nn.Linear(2 * d2 + config.relation_embedding, config.hidden), nn.ReLU(),
                                      nn.Linear(config.hidden, config.hidden), nn.ReLU(),
                                      nn.Linear(config.hidden, d2))
        nn.init.zeros_(self.residual[-1].weight)  # the correction starts at zero: the hull itself
        nn.init.zeros_(self.residual[-1].bias)
        self.root_log_margin = nn.Parameter(torch.full((config.dim,), float(torch.log(torch.tensor(config.hull_margin)))))
        starts = torch.tensor([float(config.relation_margins.get(r, config.hull_margin)) for r in RELATION_TYPES])
        self.relation_log_margin = nn.Parameter(torch.log(starts)[:, None].repeat(1, config.dim))
        if config.argnn_move < 1.0:
            start = float(torch.logit(torch.tensor(config.argnn_move)))
            self.move_logit = nn.Parameter(torch.full((len(RELATION_TYPES), config.dim), start))

    def new_concept(self, example_centre: torch.Tensor, related: list[tuple[str, torch.Tensor]],
                    hard: bool = True) -> torch.Tensor:
        """A concept without known relatives starts at its example grown by the root margin (the hull
        rule can only grow a box, so it must start small); others by FALCON's method."""
        if not related:
            return stack_box(example_centre, torch.exp(self.root_log_margin))
        return super().new_concept(example_centre, related, hard)

    def margin_after(self, relation: str, examples: int) -> torch.Tensor:
        """The margin (D,) of a hull of `examples` examples along `relation`: the root margin for one,
        the relation's learned margin for 0 (count unknown), decayed by relation_margin_decays."""
        if examples == 1:
            return torch.exp(self.root_log_margin)
        margin = torch.exp(self.relation_log_margin[RELATION_TYPES.index(relation)])
        decay = self.config.relation_margin_decays.get(relation, 0.0)
        if decay and examples > 0:
            margin = margin * (MARGIN_REFERENCE / examples) ** decay
        return margin

    def update_ancestor(self, example_centre: torch.Tensor, relation: str, box: torch.Tensor,
                        absorbed: int = 0) -> torch.Tensor:
        """The hull of `box` and the example plus a margin. `absorbed`: how many examples `box` is the
        hull of (examples_absorbed; 0: unknown or a box from the one-shot learner)."""
        if self.config.relation_margin_decays.get(relation) and absorbed > 0:
            margin = self.margin_after(relation, absorbed + 1)
            # the hull of the examples (the old margin taken off), grown by the new margin
            half = (box[1] - self.margin_after(relation, absorbed)).clamp_min(0.0) + margin
        else:
            margin, half = self.margin_after(relation, 0), box[1]
        low, high = box[0] - half, box[0] + half
        hull_low = torch.minimum(low, example_centre - margin)
        hull_high = torch.maximum(high, example_centre + margin)
        if self.config.argnn_move < 1.0:
            move = torch.sigmoid(self.move_logit[RELATION_TYPES.index(relation)])
            hull_low, hull_high = low + move * (hull_low - low), high + move * (hull_high - high)
        if not self.config.argnn_residual:
            return stack_box((hull_low + hull_high) / 2, (hull_high - hull_low) / 2)
        rel = self.relation_embedding(torch.tensor(RELATION_TYPES.index(relation)))
        example = object_box(example_centre, self.box_config)
        features = [torch.cat([b[0], torch.log(b[1])]) for b in (box, example)]
        residual = self.residual(torch.cat([*features, rel]))
        dim = self.config.dim
        centre = (hull_low + hull_high) / 2 + residual[:dim]
        offset = (hull_high - hull_low) / 2 * torch.exp(residual[dim:])
        return stack_box(centre, offset)


LEARNERS = {"falcon": ConceptLearner, "hiviscont": HiViscontLearner, "hull": HullLearner}


def make_learner(model: str, config: LearnerConfig = LearnerConfig()) -> ConceptLearner:
    if model not in MODEL_NAMES:
        raise ValueError(f"unknown model {model!r}; expected one of {MODEL_NAMES}")
    return LEARNERS[model](config)
