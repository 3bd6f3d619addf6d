"""One-shot concept learners in box space: FALCON, and Hi-Viscont = FALCON + ARGNN ancestor update.

FALCON (Mei et al. 2022), as used by Hi-Viscont:
  1. K particles are sampled from a learnable Dirichlet prior (one Dirichlet for the centre,
     one for the log-offset, each rescaled to box coordinates);
  2. a relation GNN passes a message from every related known concept to each particle along the
     typed edge (has_color / has_affordance / is_a);
  3. an example GNN passes a message from the example object's (near-point) box;
  4. particles are weighted by how well they contain the example (log containment, softmax);
     training uses the weighted mixture (differentiable), inference the best particle.
Hi-Viscont adds the Ancestor Relational GNN: for every related concept c' with relation r,
  e_c'^1 = ARGNN(o_c, r, e_c'^0)
a message from the example box along the same relation replaces c''s current box. Its structural
part is the hull of the old box and the example (margin learned per dimension), so a parent grows to
cover a new child; an optional learned residual MLP (zero at initialisation) corrects it.

A concept that began at its own example is a hull of examples: with `relation_margin_decays` its
margin shrinks as the hull holds more of them (`margin_after`; `paper` decays has_affordance, where
a roof has five examples and the pillars and walls sixteen; house five folds, affordance 87.6 -> 89.4).

Two Hi-Viscont choices, each a LearnerConfig switch, measured on house fold 0 with a frozen encoder
(balanced questions, see evaluation.py; exhaustive F1 in brackets):
  * `root_from_example`: a concept with no known relatives (a colour, an affordance, a zoo root) starts
    as its example box grown by the ARGNN margin, not as FALCON's guess of its extent from one
    example: its descendants will grow it. FALCON's guess is wide in most dimensions, and the hull
    can only grow, so every later update inherited it (affordance precision 58).
  * `argnn_residual`: the MLP residual on top of the hull. Trained on validation questions that ask
    about the parent's members at every step (also those of children not yet inserted), it learned
    to shrink boxes and lost recall on the final memory (affordance recall 52). Off by default:
    hull + margin with root_from_example gives colour 96.4 (89.1), affordance 86.9 (76.3), against
    93.0 (82.6) and 58.5 (45.7) with the residual and FALCON's root boxes. Trained instead on
    questions about the members of children already taught (rounds.ancestor_positives: taught, as
    the final memory's ancestors are), it tightens the hull on house fold 0 (session 8: affordance
    90.8 -> 92.5, precision 85 -> 91) but not on fold 1 (82.0 both): off, pending five folds.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import torch
import torch.nn.functional as F
from torch import nn

from hiviscont.concepts.box import (EMBEDDING_DIM, MAX_OFFSET, MIN_OFFSET, log_containment,
                                    object_box, stack_box, BoxConfig)
from hiviscont.concepts.graph import RELATION_TYPES

MODEL_NAMES = ("hiviscont", "falcon")
# examples at which a count-dependent ARGNN margin equals the relation's learned margin
MARGIN_REFERENCE = 4


def examples_absorbed(concept: str, relations: dict[str, list[tuple[str, str]]], present: set[str]) -> int:
    """How many examples a Hi-Viscont box of `concept` is the hull of, for a concept that began at
    its own example (it has no relations of its own): that one plus one per present concept related
    to it. 0 for any other concept (its box came from the one-shot learner, not from examples)."""
    if relations.get(concept):
        return 0
    return 1 + sum(1 for other in present if other != concept
                   and any(target == concept for _, target in relations.get(other, [])))


@dataclass(frozen=True)
class LearnerConfig:
    dim: int = EMBEDDING_DIM
    hidden: int = 128
    particles: int = 8
    relation_embedding: int = 16
    weight_temperature: float = 1.0
    hull_margin: float = 0.15
    # Hi-Viscont: the ARGNN margin's starting value per relation type (others: hull_margin); learned
    relation_margins: dict = field(default_factory=dict)
    argnn_residual: bool = False  # Hi-Viscont: learned MLP correction of the hull (see module doc)
    root_from_example: bool = True  # Hi-Viscont: a concept without known relatives starts at its example
    # Hi-Viscont: the share of the way from the old box to the hull that an update moves, learned per
    # relation type and dimension from this start (1: the hull itself, no parameter). One example
    # far from its siblings (a test leaf the encoder never saw) stretches a hull in every dimension.
    argnn_move: float = 1.0
    # Hi-Viscont: a concept that began at its own example is a hull of examples; with an exponent
    # g > 0 for a relation type, its margin after n examples along it is the relation's margin times
    # (MARGIN_REFERENCE / n)^g, and an update re-derives the hull from the box (the old margin taken
    # off) before growing it by the new one. Few examples (a roof's five curve blocks) leave much of
    # the members' spread uncovered, many (sixteen pillars and walls) little: one margin for both is
    # too tight for the one or too wide for the other. Relation types not named: one margin.
    relation_margin_decays: dict = field(default_factory=dict)


def box_features(box: torch.Tensor) -> torch.Tensor:
    """(..., 2, D) box -> (..., 2D) features: centre and log offset."""
    return torch.cat([box[..., 0, :], torch.log(box[..., 1, :])], dim=-1)


def features_to_box(features: torch.Tensor) -> torch.Tensor:
    dim = features.shape[-1] // 2
    centre = features[..., :dim]
    offset = torch.exp(features[..., dim:].clamp(min=float(torch.log(torch.tensor(MIN_OFFSET))),
                                                  max=float(torch.log(torch.tensor(MAX_OFFSET)))))
    return stack_box(centre, offset)


def _mlp(inputs: int, hidden: int, outputs: int) -> nn.Sequential:
    net = nn.Sequential(nn.Linear(inputs, hidden), nn.ReLU(), nn.Linear(hidden, hidden), nn.ReLU(),
                        nn.Linear(hidden, outputs))
    nn.init.zeros_(net[-1].weight)  # residual messages start at zero: a stable first round
    nn.init.zeros_(net[-1].bias)
    return net


class DirichletPrior(nn.Module):
    """Learnable Dirichlet prior over box particles."""

    def __init__(self, dim: int) -> None:
        super().__init__()
        self.centre_concentration = nn.Parameter(torch.zeros(dim))  # softplus -> alpha
        self.offset_concentration = nn.Parameter(torch.zeros(dim))
        self.centre_scale = nn.Parameter(torch.tensor(1.0))
        self.centre_mean = nn.Parameter(torch.zeros(dim))
        self.log_offset_mean = nn.Parameter(torch.full((dim,), -0.5))
        self.log_offset_scale = nn.Parameter(torch.tensor(0.5))

    def sample(self, count: int) -> torch.Tensor:
        dim = self.centre_mean.shape[0]
        alpha_c = F.softplus(self.centre_concentration) + 0.5
        alpha_o = F.softplus(self.offset_concentration) + 0.5
        u_c = torch.distributions.Dirichlet(alpha_c).rsample((count,))
        u_o = torch.distributions.Dirichlet(alpha_o).rsample((count,))
        centre = self.centre_mean + self.centre_scale * (u_c * dim - 1.0)
        log_offset = self.log_offset_mean + self.log_offset_scale * (u_o * dim - 1.0)
        return torch.cat([centre, log_offset], dim=-1)  # (K, 2D) features


class ConceptLearner(nn.Module):
    """FALCON's learner; with `ancestor_update=True` it is Hi-Viscont's (ARGNN added)."""

    def __init__(self, config: LearnerConfig = LearnerConfig(), ancestor_update: bool = False) -> None:
        super().__init__()
        self.config = config
        self.ancestor_update = ancestor_update
        d2, h = 2 * config.dim, config.hidden
        self.prior = DirichletPrior(config.dim)
        self.relation_embedding = nn.Embedding(len(RELATION_TYPES), config.relation_embedding)
        self.relation_gnn = _mlp(2 * d2 + config.relation_embedding, h, d2)
        self.relation_gate = nn.Linear(2 * d2 + config.relation_embedding, config.dim)
        self.example_gnn = _mlp(2 * d2, h, d2)
        self.example_gate = nn.Linear(2 * d2, config.dim)
        nn.init.zeros_(self.example_gate.weight)
        nn.init.constant_(self.example_gate.bias, 2.0)  # particles start close to the example
        nn.init.zeros_(self.relation_gate.weight)
        nn.init.constant_(self.relation_gate.bias, -2.0)
        # ARGNN (used only when ancestor_update): learned margins + optional residual around the hull
        self.argnn = _mlp(2 * d2 + config.relation_embedding, h, d2)
        # root boxes start at their example grown by this margin; the ARGNN grows a related concept
        # by a margin of its own per relation type (an affordance spans fewer dimensions than a colour)
        self.argnn_log_margin = nn.Parameter(torch.full((config.dim,), float(torch.log(torch.tensor(config.hull_margin)))))
        unknown = set(config.relation_margins) - set(RELATION_TYPES)
        if unknown:
            raise ValueError(f"relation_margins names unknown relation types {sorted(unknown)}")
        starts = torch.tensor([float(config.relation_margins.get(r, config.hull_margin)) for r in RELATION_TYPES])
        self.argnn_relation_log_margin = nn.Parameter(torch.log(starts)[:, None].repeat(1, config.dim))
        unknown = set(config.relation_margin_decays) - set(RELATION_TYPES)
        if unknown:
            raise ValueError(f"relation_margin_decays names unknown relation types {sorted(unknown)}")
        if not 0.0 < config.argnn_move <= 1.0:
            raise ValueError(f"argnn_move must be in (0, 1], not {config.argnn_move}")
        if config.argnn_move < 1.0:
            start = float(torch.logit(torch.tensor(config.argnn_move)))
            self.argnn_move_logit = nn.Parameter(torch.full((len(RELATION_TYPES), config.dim), start))
        self.box_config = BoxConfig(dim=config.dim)

    @property
    def model_name(self) -> str:
        return "hiviscont" if self.ancestor_update else "falcon"

    def _relation_index(self, relation: str) -> torch.Tensor:
        return torch.tensor(RELATION_TYPES.index(relation))

    def new_concept(self, example_centre: torch.Tensor, related: list[tuple[str, torch.Tensor]],
                    hard: bool = False) -> torch.Tensor:
        """Box (2, D) for a novel concept from one example (D,) and its related known boxes."""
        if self.ancestor_update and self.config.root_from_example and not related:
            return stack_box(example_centre, torch.exp(self.argnn_log_margin))
        example = object_box(example_centre, self.box_config)
        example_feat = box_features(example)
        particles = self.prior.sample(self.config.particles)  # (K, 2D)
        dim = self.config.dim
        if related:
            messages, gates = [], []
            for relation, box in related:
                source = box_features(box).expand_as(particles)
                rel = self.relation_embedding(self._relation_index(relation)).expand(particles.shape[0], -1)
                inputs = torch.cat([particles, source, rel], dim=-1)
                gate = torch.sigmoid(self.relation_gate(inputs))
                pull = torch.cat([gate * (source[:, :dim] - particles[:, :dim]),
                                  gate * (source[:, dim:] - particles[:, dim:])], dim=-1)
                messages.append(pull + self.relation_gnn(inputs))
            particles = particles + torch.stack(messages).mean(dim=0)
        inputs = torch.cat([particles, example_feat.expand_as(particles)], dim=-1)
        gate = torch.sigmoid(self.example_gate(inputs))
        centre = particles[:, :dim] + gate * (example_centre - particles[:, :dim])
        particles = torch.cat([centre, particles[:, dim:]], dim=-1) + self.example_gnn(inputs)
        boxes = features_to_box(particles)  # (K, 2, D)
        score = log_containment(example[None], boxes)[0]  # how well each particle contains the example
        if hard:
            return boxes[int(torch.argmax(score))]
        weights = torch.softmax(score / self.config.weight_temperature, dim=0)
        return features_to_box((weights[:, None] * box_features(boxes)).sum(dim=0))

    def margin_after(self, relation: str, examples: int) -> torch.Tensor:
        """The ARGNN margin (D,) of a hull of `examples` examples along `relation` (relation_margin_decays);
        a hull of one, a concept's own example, has the root margin; 0 (count unknown): the relation's
        learned margin."""
        if examples == 1 and self.config.root_from_example:
            return torch.exp(self.argnn_log_margin)
        margin = torch.exp(self.argnn_relation_log_margin[self._relation_index(relation)])
        decay = self.config.relation_margin_decays.get(relation, 0.0)
        if decay and examples > 0:
            margin = margin * (MARGIN_REFERENCE / examples) ** decay
        return margin

    def update_ancestor(self, example_centre: torch.Tensor, relation: str, box: torch.Tensor,
                        absorbed: int = 0) -> torch.Tensor:
        """ARGNN: the related concept's new box (2, D) after a child example arrived along `relation`.

        `absorbed`: how many examples `box` is the hull of (examples_absorbed; 0: unknown, or a box
        from the one-shot learner); used only with relation_margin_decays."""
        if not self.ancestor_update:
            return box
        if self.config.relation_margin_decays.get(relation) and absorbed > 0 and self.config.root_from_example:
            margin = self.margin_after(relation, absorbed + 1)
            # the hull of the examples (the old margin taken off), grown by the new margin
            half = (box[1] - self.margin_after(relation, absorbed)).clamp_min(0.0) + margin
        else:
            margin, half = self.margin_after(relation, 0), box[1]
        low, high = box[0] - half, box[0] + half
        hull_low = torch.minimum(low, example_centre - margin)
        hull_high = torch.maximum(high, example_centre + margin)
        if self.config.argnn_move < 1.0:
            move = torch.sigmoid(self.argnn_move_logit[self._relation_index(relation)])
            hull_low, hull_high = low + move * (hull_low - low), high + move * (hull_high - high)
        if not self.config.argnn_residual:
            return stack_box((hull_low + hull_high) / 2, (hull_high - hull_low) / 2)
        rel = self.relation_embedding(self._relation_index(relation))
        inputs = torch.cat([box_features(box), box_features(object_box(example_centre, self.box_config)), rel])
        residual = self.argnn(inputs)
        dim = self.config.dim
        centre = (hull_low + hull_high) / 2 + residual[:dim]
        offset = (hull_high - hull_low) / 2 * torch.exp(residual[dim:])
        return stack_box(centre, offset)


def make_learner(model: str, config: LearnerConfig = LearnerConfig()) -> ConceptLearner:
    if model not in MODEL_NAMES:
        raise ValueError(f"unknown model {model!r}; expected one of {MODEL_NAMES}")
    return ConceptLearner(config, ancestor_update=(model == "hiviscont"))
