"""Training protocol of the paper's appendix, for FALCON and Hi-Viscont.

Stage 1: pre-train the visual encoder by question answering ("is this object a <c>?") on the training
  concepts, with a free box per concept; those boxes are discarded afterwards.
Stage 2: the encoder is frozen; rounds of continual insertion of the training concepts, ancestors
  first, each insertion one episode (one support example, its relations, validation questions on the
  new concept and, for Hi-Viscont, on every related concept after the ARGNN update); the concept table
  is reset after each round.
Finally (build_concept_table) the training concepts and then the test concepts are inserted into a
  fresh table: the memory that evaluation and the concept server use.
"""

from __future__ import annotations

import copy
import hashlib
import json
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F
import yaml
from tqdm import tqdm

from hiviscont.concepts.box import OBJECT_OFFSET, BoxConfig, corners, membership_logits, object_box, stack_box
from hiviscont.concepts.data import IMAGES_PER_LEAF, DomainData, Fold
from hiviscont.concepts.encoder import EncoderConfig, VisualEncoder
from hiviscont.concepts.graph import ConceptGraph
from hiviscont.concepts.learners import ConceptLearner, LearnerConfig, examples_absorbed, make_learner

CONFIG_DIR = Path(__file__).resolve().parent / "configs"
# how build_concept_table scores a candidate example of a known concept
SUPPORT_SCORES = ("own", "ancestors")


@dataclass(frozen=True)
class PretrainConfig:
    iterations: int = 600
    batch_size: int = 10
    lr: float = 1e-3
    augment: bool = False  # flips, shifts, brightness; off: in 2000 iterations it underfit (leaf F1 30 vs 63)
    weight_decay: float = 0.0
    # Self-supervised auxiliary of stage 1: a linear decoder from the box centre reconstructs the
    # masked object crop at reconstruction_size^2 pixels (mean squared error, this weight; 0: off).
    # QA on the training concepts alone lets a from-scratch encoder drop what tells a concept it has
    # never seen (a sixth colour) from one it has; the paper's ImageNet-pretrained encoder keeps such
    # general appearance. The decoder is discarded with the stage-1 boxes.
    reconstruction: float = 0.0
    reconstruction_size: int = 8
    # Self-supervised colour auxiliary (weight; 0: off): each batch is also seen recoloured (the
    # object's pixels scaled per channel by random gains, channels permuted), and a linear head on
    # the box centre regresses the object's mean colour. The encoder then places colours it was never
    # asked about (a test colour) apart from those it was, as a pretrained encoder would.
    recolour: float = 0.0
    # With encoder.colour_statistics: the backbone sees every stage-1 crop recoloured (recolour_batch)
    # while the colour statistics come from the true crop, so colour reaches the box centre through
    # the statistics alone and the backbone learns shape. A colour it never saw then leaves an
    # object's shape features where its siblings' are, instead of off in every dimension.
    recolour_backbone: bool = False
    # A non-leaf concept's stage-1 box as a hull, not a free box: "leaf_boxes", the hull of its
    # training leaves' boxes; "examples", the hull of one recent embedding (detached) of each of its
    # training leaves grown by a learned margin, the way the memory builds it (the ARGNN: one example
    # per child). Why: an encoder trained to answer through free boxes can leave non-members inside
    # such a hull (a curve block inside the hull of short blocks and tiles, all of one footprint).
    ancestor_hulls: str = "off"
    # Half-width of the object boxes stage 1 answers with (evaluation and the memory use
    # box.OBJECT_OFFSET). Wider, an object near a box's side is only partly inside it, so the
    # encoder is trained to keep members that far inside their concepts and non-members that far
    # out: a margin the one-shot hulls of the memory then have to spare.
    object_offset: float = OBJECT_OFFSET
    # Stage 1 returns an exponential moving average of the encoder's weights (and BatchNorm
    # statistics) with this decay per iteration (0: off, the last iterate). Why: encoders of the same
    # protocol on different folds, or 5000 against 10000 iterations, differ by 5-20 affordance points;
    # an average over the last ~1/(1 - ema) iterations is a flatter, less seed-bound solution.
    ema: float = 0.0
    # "constant" (the paper's Adam at lr) or "cosine": lr decays to zero over the iterations.
    lr_schedule: str = "constant"
    # Half of each batch seen mirrored (left-right): the view of the same object from the mirrored
    # side, the one label-preserving change of a crop here (shifts and brightness cost colour, see
    # `augment`); it trains the views that encoder.mirror_average averages over.
    mirror: bool = False

    def __post_init__(self) -> None:
        if not 0.0 <= self.ema < 1.0:
            raise ValueError(f"pretrain.ema must be in [0, 1), not {self.ema}")
        if self.lr_schedule not in ("constant", "cosine"):
            raise ValueError(f"pretrain.lr_schedule must be constant or cosine, not {self.lr_schedule!r}")
        if self.reconstruction < 0:
            raise ValueError(f"pretrain.reconstruction must be >= 0, not {self.reconstruction}")
        if self.recolour < 0:
            raise ValueError(f"pretrain.recolour must be >= 0, not {self.recolour}")
        if not 0.0 < self.object_offset <= 1.0:
            raise ValueError(f"pretrain.object_offset must be in (0, 1], not {self.object_offset}")
        if self.ancestor_hulls not in ("off", "leaf_boxes", "examples"):
            raise ValueError(f"pretrain.ancestor_hulls must be off, leaf_boxes or examples, not {self.ancestor_hulls!r}")
        if self.reconstruction_size < 1:
            raise ValueError(f"pretrain.reconstruction_size must be >= 1, not {self.reconstruction_size}")


@dataclass(frozen=True)
class RoundsConfig:
    count: int = 30
    lr: float = 1e-3
    decay_every: int = 8
    decay: float = 0.1
    questions: int = 15  # positives and negatives per validated concept
    hard_negatives: bool = False  # half the negatives share a related concept with the positive
    hard_inference: bool = True  # FALCON's "max" reduction (the best particle), in training too; False: "mean"
    # Hi-Viscont's episode loss: the new concept's own questions at full weight plus the mean over
    # its updated ancestors', rather than one mean over all of them. The mean halved (or thirded)
    # the weight of the questions that train the shared one-shot learner against FALCON's, whose
    # episodes have no ancestor questions; the ancestors' questions only train the ARGNN margins
    # (table boxes are detached).
    own_questions_full_weight: bool = False
    # Hi-Viscont: which members of an updated ancestor its validation questions count as positives.
    # "all": every pool member, also those of children not inserted yet in this round, which trains
    # the ARGNN margin to cover leaves it has never been shown (too wide once the hierarchy is
    # complete). "taught": only members of descendants already in the table (the new concept
    # included), as the final memory's ancestors have been taught exactly those.
    ancestor_positives: str = "all"
    # Fraction of each training leaf's images kept out of stage 1; the rounds then draw their
    # examples and questions from these alone (0: from every training image). Boxes sized on images
    # the encoder has fit come out too tight for images it has not (test recall below precision).
    unseen_images: float = 0.0

    def __post_init__(self) -> None:
        if self.ancestor_positives not in ("all", "taught"):
            raise ValueError(f"rounds.ancestor_positives must be 'all' or 'taught', not {self.ancestor_positives!r}")
        if not 0.0 <= self.unseen_images < 1.0:
            raise ValueError(f"rounds.unseen_images must be in [0, 1), not {self.unseen_images}")


# (section of TrainConfig.to_dict() or "" for the top level, field, default) of every field added
# after memories were first cached; TrainConfig.digest leaves each out at its default
FIELDS_ADDED_LATER = (("", "workcell_views", 0.0), ("", "sensor_colour", False), ("", "memory_support_candidates", 1),
                      ("rounds", "ancestor_positives", "all"), ("rounds", "unseen_images", 0.0),
                      ("pretrain", "reconstruction", 0.0), ("pretrain", "recolour", 0.0),
                      ("learner", "argnn_move", 1.0), ("encoder", "colour_statistics", 0.0),
                      ("encoder", "colour_dims", 0), ("pretrain", "recolour_backbone", False),
                      ("pretrain", "ancestor_hulls", "off"),
                      ("pretrain", "object_offset", OBJECT_OFFSET),
                      ("learner", "relation_margin_decays", {}), ("encoder", "shape_statistics", 0.0),
                      ("", "evaluation_support_candidates", 1), ("", "support_score", "own"),
                      ("pretrain", "ema", 0.0), ("pretrain", "lr_schedule", "constant"),
                      ("encoder", "mirror_average", False), ("pretrain", "mirror", False))


@dataclass(frozen=True)
class TrainConfig:
    name: str = "fast"
    seed: int = 0
    data_source: str = "auto"
    # rendered images per leaf (70 % of them for training); the paper's house and zoo have 10 on an
    # ImageNet-pretrained encoder, ours learns from scratch, so configurations may render more
    images_per_leaf: int = IMAGES_PER_LEAF
    # fraction of the renders seen as the work cell's pick camera sees its inventory (DatasetConfig)
    workcell_views: float = 0.0
    # renders with the simulated camera's colour noise, exposure and white balance (DatasetConfig)
    sensor_colour: bool = False
    # deployed memories (concept server, study) only: examples tried per known concept, the best
    # kept (build_concept_table)
    memory_support_candidates: int = 1
    # the same for the known (training) concepts of an evaluation's table (1: one random example
    # each). The candidates are training images and are scored on the training images alone; the
    # test concepts always keep one random example, so this chooses the prior knowledge, never
    # what is learnt one-shot.
    evaluation_support_candidates: int = 1
    # how a candidate is scored, for both: "own" (the concept's box alone) or "ancestors" (also every
    # ancestor box it updated; build_concept_table)
    support_score: str = "own"
    encoder: EncoderConfig = field(default_factory=EncoderConfig)
    learner: LearnerConfig = field(default_factory=LearnerConfig)
    pretrain: PretrainConfig = field(default_factory=PretrainConfig)
    rounds: RoundsConfig = field(default_factory=RoundsConfig)

    def __post_init__(self) -> None:
        for name in ("memory_support_candidates", "evaluation_support_candidates"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1, not {getattr(self, name)}")
        if self.support_score not in SUPPORT_SCORES:
            raise ValueError(f"support_score must be one of {SUPPORT_SCORES}, not {self.support_score!r}")

    def to_dict(self) -> dict:
        return asdict(self)

    def digest(self) -> str:
        described = self.to_dict()
        # memories trained before these fields existed stay cached: each is left out at its default
        for section, key, default in FIELDS_ADDED_LATER:
            where = described[section] if section else described
            if where[key] == default:
                del where[key]
        if "reconstruction" not in described["pretrain"]:  # its size means nothing without it
            del described["pretrain"]["reconstruction_size"]
        return hashlib.sha256(json.dumps(described, sort_keys=True).encode()).hexdigest()[:12]


def load_config(name_or_path: str) -> TrainConfig:
    path = Path(name_or_path)
    if not path.suffix:
        path = CONFIG_DIR / f"{name_or_path}.yaml"
    if not path.exists():
        raise FileNotFoundError(f"no training configuration {name_or_path!r} (looked for {path})")
    return config_from_dict({"name": path.stem, **yaml.safe_load(path.read_text())})


def config_from_dict(raw: dict) -> TrainConfig:
    """A TrainConfig from a YAML file's or a checkpoint manifest's mapping; absent keys take the
    defaults (manifests written before a field existed stay loadable)."""
    return TrainConfig(
        name=str(raw["name"]), seed=int(raw.get("seed", 0)), data_source=str(raw.get("data_source", "auto")),
        images_per_leaf=int(raw.get("images_per_leaf", IMAGES_PER_LEAF)),
        workcell_views=float(raw.get("workcell_views", 0.0)),
        sensor_colour=bool(raw.get("sensor_colour", False)),
        memory_support_candidates=int(raw.get("memory_support_candidates", 1)),
        evaluation_support_candidates=int(raw.get("evaluation_support_candidates", 1)),
        support_score=str(raw.get("support_score", "own")),
        encoder=EncoderConfig(**raw.get("encoder", {})), learner=LearnerConfig(**raw.get("learner", {})),
        pretrain=PretrainConfig(**raw.get("pretrain", {})), rounds=RoundsConfig(**raw.get("rounds", {})))


def seed_everything(seed: int) -> np.random.Generator:
    torch.manual_seed(seed)
    return np.random.default_rng(seed)


def augment_batch(images: torch.Tensor, rng: np.random.Generator, max_shift: int = 4) -> torch.Tensor:
    """Label-preserving jitter of six-channel crops: mirror, shift by a few pixels, brightness."""
    out = images.clone()
    for k in range(out.shape[0]):
        if rng.random() < 0.5:
            out[k] = torch.flip(out[k], dims=[2])
        dx, dy = (int(v) for v in rng.integers(-max_shift, max_shift + 1, size=2))
        out[k] = torch.roll(out[k], shifts=(dy, dx), dims=(1, 2))
        out[k] = (out[k] * float(rng.uniform(0.85, 1.15))).clamp(0, 1)
    return out


def recolour_batch(images: torch.Tensor, rng: np.random.Generator) -> tuple[torch.Tensor, torch.Tensor]:
    """Six-channel crops with the object recoloured, and the object's new mean colour (N, 3).

    The object's pixels (non-zero in the masked channels; the context channels hold the same pixels
    there) get their RGB channels permuted and scaled by gains in [0.3, 1.2], a new hue and
    saturation for the same shape and shading."""
    count = images.shape[0]
    mask = (images[:, :3].amax(dim=1, keepdim=True) > 0).float()  # (N, 1, S, S)
    permutation = torch.from_numpy(np.stack([rng.permutation(3) for _ in range(count)]))
    gains = torch.from_numpy(rng.uniform(0.3, 1.2, size=(count, 3, 1, 1)).astype(np.float32))
    obj = images[:, :3][torch.arange(count)[:, None], permutation]
    obj = (obj * gains).clamp(0, 1) * mask
    context = images[:, 3:] * (1 - mask) + obj
    mean_colour = obj.sum(dim=(2, 3)) / mask.sum(dim=(2, 3)).clamp_min(1)
    return torch.cat([obj, context], dim=1), mean_colour


def stage_images(leaves: list[str], train_concepts: list[str], config: TrainConfig) -> tuple[list[int], list[int]]:
    """Indices of the training concepts' images (into `leaves`) for stage 1 and for the rounds.

    With rounds.unseen_images = f > 0, a seeded share f of each training leaf's images (at least
    two, at least one left for stage 1) goes to the rounds only; otherwise both use all of them."""
    train_set = set(train_concepts)
    keep = [i for i, leaf in enumerate(leaves) if leaf in train_set]
    fraction = config.rounds.unseen_images  # in [0, 1): RoundsConfig checks it
    if fraction == 0.0:
        return keep, keep
    rng = np.random.default_rng([config.seed, 41])
    unseen: set[int] = set()
    for leaf in sorted({leaves[i] for i in keep}):
        own = [i for i in keep if leaves[i] == leaf]
        count = min(max(2, round(fraction * len(own))), len(own) - 1)
        if count > 0:
            unseen.update(int(i) for i in rng.choice(own, size=count, replace=False))
    return [i for i in keep if i not in unseen], [i for i in keep if i in unseen]


def descendant_leaf_rows(graph: ConceptGraph, concepts: list[str]) -> dict[int, list[int]]:
    """Row of every non-leaf concept in `concepts` -> rows of the leaves in `concepts` below it
    (non-leaf concepts without such a leaf are left out: they keep a box of their own)."""
    leaf_rows = [(j, graph.ancestors(c)) for j, c in enumerate(concepts) if graph.is_leaf(c)]
    rows = {}
    for i, concept in enumerate(concepts):
        if not graph.is_leaf(concept):
            below = [j for j, ancestors in leaf_rows if concept in ancestors]
            if below:
                rows[i] = below
    return rows


def hull_boxes(boxes: torch.Tensor, hull_rows: dict[int, list[int]], points: torch.Tensor | None = None,
               margin: torch.Tensor | None = None) -> torch.Tensor:
    """(M, 2, D) boxes with each row of `hull_rows` replaced by the hull of the boxes of the rows it
    lists or, with `points` (M, D) and `margin` (D,), by the hull of those rows' points grown by it."""
    if not hull_rows:
        return boxes
    low, high = corners(boxes) if points is None else (points - margin, points + margin)
    rows = list(boxes.unbind(0))
    for row, below in hull_rows.items():
        hull_low, hull_high = low[below].amin(dim=0), high[below].amax(dim=0)
        rows[row] = stack_box((hull_low + hull_high) / 2, (hull_high - hull_low) / 2)
    return torch.stack(rows)


def pretrain_encoder(data: DomainData, fold: Fold, config: TrainConfig, progress: bool = True
                     ) -> tuple[VisualEncoder, dict]:
    """Stage 1: QA pre-training of the encoder on training concepts (test concepts' images excluded,
    and the share kept for the rounds, stage_images)."""
    rng = seed_everything(config.seed)
    if config.pretrain.recolour_backbone and not config.encoder.colour_statistics:
        raise ValueError("pretrain.recolour_backbone needs encoder.colour_statistics: nothing else would carry colour")
    graph = data.graph
    concepts = fold.train_concepts
    keep, _ = stage_images(data.train.leaves, concepts, config)
    images = torch.from_numpy(data.train.images[keep])
    labels = torch.tensor(graph.label_matrix([data.train.leaves[i] for i in keep], concepts))
    encoder = VisualEncoder(config.encoder)
    dim = config.encoder.dim
    centres = torch.nn.Parameter(torch.randn(len(concepts), dim) * 0.5)
    log_offsets = torch.nn.Parameter(torch.full((len(concepts), dim), -0.5))
    side = config.pretrain.reconstruction_size
    # the auxiliaries' heads, discarded with the stage-1 boxes
    decoder = torch.nn.Linear(dim, 3 * side * side) if config.pretrain.reconstruction else None
    colour_head = torch.nn.Linear(dim, 3) if config.pretrain.recolour else None
    extra = [p for head in (decoder, colour_head) if head is not None for p in head.parameters()]
    hulls = config.pretrain.ancestor_hulls
    hull_rows = descendant_leaf_rows(graph, concepts) if hulls != "off" else {}
    bank = hull_log_margin = None
    if hulls == "examples":
        # one embedding per training leaf, refreshed from every batch; a first one from the untrained encoder
        image_rows = torch.tensor([concepts.index(data.train.leaves[i]) for i in keep])
        bank = torch.zeros(len(concepts), dim)
        encoder.eval()
        with torch.no_grad():
            for row in sorted(set(image_rows.tolist())):
                pick = int(rng.choice(np.flatnonzero(image_rows.numpy() == row)))
                bank[row] = encoder(images[pick:pick + 1])[0]
        hull_log_margin = torch.nn.Parameter(torch.full((dim,), float(np.log(0.1))))
        extra.append(hull_log_margin)
    optimizer = torch.optim.Adam([*encoder.parameters(), centres, log_offsets, *extra], lr=config.pretrain.lr,
                                 weight_decay=config.pretrain.weight_decay)
    schedule = (torch.optim.lr_scheduler.CosineAnnealingLR(optimizer, T_max=max(config.pretrain.iterations, 1))
                if config.pretrain.lr_schedule == "cosine" else None)
    average = copy.deepcopy(encoder) if config.pretrain.ema else None
    # positives are rare (a leaf is 1 of ~30 concepts): weight them so the boxes do not collapse
    pos_weight = ((labels.numel() - labels.sum()) / labels.sum().clamp_min(1)).clamp(max=10.0)
    object_config = BoxConfig(dim=dim, object_offset=config.pretrain.object_offset)
    encoder.train()
    history = []
    bar = tqdm(range(config.pretrain.iterations), desc=f"pretrain[{config.name}]", disable=not progress)
    started = time.perf_counter()
    for _ in bar:
        batch = torch.from_numpy(rng.choice(len(keep), size=config.pretrain.batch_size, replace=False))
        inputs = augment_batch(images[batch], rng) if config.pretrain.augment else images[batch]
        if config.pretrain.mirror:
            flipped = torch.from_numpy(rng.random(len(batch)) < 0.5)
            inputs = torch.where(flipped[:, None, None, None], torch.flip(inputs, dims=[3]), inputs)
        embedded = encoder(inputs, recolour_batch(inputs, rng)[0] if config.pretrain.recolour_backbone else None)
        boxes = hull_boxes(stack_box(centres, torch.exp(log_offsets)), hull_rows, bank,
                           None if hull_log_margin is None else torch.exp(hull_log_margin))
        logits = membership_logits(object_box(embedded, object_config), boxes)
        loss = F.binary_cross_entropy_with_logits(logits, labels[batch], pos_weight=pos_weight)
        if decoder is not None:
            target = F.adaptive_avg_pool2d(inputs[:, :3], side).flatten(1)  # the masked object's channels
            loss = loss + config.pretrain.reconstruction * F.mse_loss(decoder(embedded), target)
        if colour_head is not None:
            recoloured, mean_colour = recolour_batch(inputs, rng)
            loss = loss + config.pretrain.recolour * F.mse_loss(colour_head(encoder(recoloured)), mean_colour)
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
        if schedule is not None:
            schedule.step()
        if average is not None:
            update_moving_average(average, encoder, config.pretrain.ema)
        if bank is not None:
            bank[image_rows[batch]] = embedded.detach()
        accuracy = float(((logits > 0).float() == labels[batch]).float().mean())
        history.append((loss.item(), accuracy))
        bar.set_postfix(loss=f"{loss.item():.3f}", acc=f"{accuracy:.3f}")
    if average is not None:
        encoder = average
    encoder.eval()
    tail = history[-20:] if history else [(float("nan"), float("nan"))]
    return encoder, {"seconds": time.perf_counter() - started,
                     "final_loss": float(np.mean([h[0] for h in tail])),
                     "final_accuracy": float(np.mean([h[1] for h in tail]))}


@torch.no_grad()
def update_moving_average(average: torch.nn.Module, model: torch.nn.Module, decay: float) -> None:
    """average <- decay * average + (1 - decay) * model, for every parameter and floating-point
    buffer (BatchNorm's running statistics); integer buffers (batch counters) are copied."""
    for kept, current in zip(average.parameters(), model.parameters()):
        kept.lerp_(current, 1.0 - decay)
    for kept, current in zip(average.buffers(), model.buffers()):
        if kept.dtype.is_floating_point:
            kept.lerp_(current, 1.0 - decay)
        else:
            kept.copy_(current)


@torch.no_grad()
def embed(encoder: VisualEncoder, images: np.ndarray, batch_size: int = 64) -> torch.Tensor:
    encoder.eval()
    out = [encoder(torch.from_numpy(images[i:i + batch_size])) for i in range(0, len(images), batch_size)]
    return torch.cat(out) if out else torch.zeros(0, encoder.config.dim)


@dataclass
class EpisodePool:
    """Frozen-encoder embeddings of the images an insertion phase may use."""
    embeddings: torch.Tensor  # (N, D)
    leaves: list[str]
    graph: ConceptGraph

    def members(self, concept: str) -> np.ndarray:
        return np.array([i for i, leaf in enumerate(self.leaves) if concept in self.graph.positives(leaf)], int)

    def questions(self, concept: str, count: int, exclude: int, rng: np.random.Generator,
                  hard_negatives: bool = False, taught: set[str] | None = None
                  ) -> tuple[torch.Tensor, torch.Tensor]:
        """Balanced yes/no questions about `concept`: count positives and count negatives.

        With `taught` (concepts in the memory), positives are only members of `concept` that some
        taught strict descendant of it holds of; negatives stay every non-member."""
        members = set(self.members(concept).tolist())
        pos = [i for i in sorted(members) if i != exclude]
        if taught is not None:
            below = {c for c in taught if c != concept and concept in self.graph.ancestors(c)}
            pos = [i for i in pos if below & self.graph.positives(self.leaves[i])]
        neg = sorted(set(range(len(self.leaves))) - members)
        # half of the negatives are near misses: objects sharing a related concept (same colour,
        # same use, same parent), so a box cannot pass by covering a whole parent
        related = self.graph.ancestors(concept)
        hard = [i for i in neg if related & self.graph.positives(self.leaves[i])] if hard_negatives else []
        chosen, labels = [], []
        for pool, label, size in ((pos, 1.0, count), (hard, 0.0, count // 2), (neg, 0.0, count - (count // 2 if hard else 0))):
            if pool and size > 0:
                picks = rng.choice(pool, size=size, replace=len(pool) < size)
                chosen.extend(int(p) for p in picks)
                labels.extend([label] * size)
        return torch.tensor(chosen, dtype=torch.long), torch.tensor(labels)


def insert_concept(learner: ConceptLearner, table: dict[str, torch.Tensor], concept: str,
                   graph: ConceptGraph, pool: EpisodePool, rng: np.random.Generator,
                   questions: int = 0, hard: bool = False, support: int | None = None,
                   hard_negatives: bool = False, own_full_weight: bool = False,
                   ancestor_positives: str = "all") -> tuple[torch.Tensor | None, float]:
    """One episode: learn `concept` from one support example, update ancestors (Hi-Viscont).

    Writes the new (and updated) boxes into `table` detached. With questions > 0 it returns the
    validation loss (differentiable w.r.t. the learner) and the question accuracy.
    """
    members = pool.members(concept)
    if support is None:
        support = int(rng.choice(members))
    example = pool.embeddings[support]
    related = [(rel, other) for rel, other in graph.relations.get(concept, []) if other in table]
    box = learner.new_concept(example, [(rel, table[other]) for rel, other in related], hard=hard)
    validated = [(concept, box)]
    for rel, other in related:
        if learner.ancestor_update:
            updated = learner.update_ancestor(example, rel, table[other],
                                              examples_absorbed(other, graph.relations, set(table)))
            validated.append((other, updated))
            table[other] = updated.detach()
    table[concept] = box.detach()
    if questions <= 0:
        return None, float("nan")
    if ancestor_positives not in ("all", "taught"):
        raise ValueError(f"ancestor_positives must be 'all' or 'taught', not {ancestor_positives!r}")
    taught = set(table) if ancestor_positives == "taught" else None
    losses, own_asked, correct, total = [], False, 0, 0
    for name, candidate in validated:
        index, labels = pool.questions(name, questions, support, rng, hard_negatives,
                                       taught=taught if name != concept else None)
        if len(index) == 0:
            continue
        logits = membership_logits(object_box(pool.embeddings[index]), candidate[None])[:, 0]
        losses.append(F.binary_cross_entropy_with_logits(logits, labels))
        own_asked |= name == concept
        correct += int(((logits > 0).float() == labels).sum())
        total += len(labels)
    if not losses:
        return None, float("nan")
    if own_full_weight and own_asked and len(losses) > 1:
        # `validated` lists the new concept first, then its updated ancestors
        return losses[0] + torch.stack(losses[1:]).mean(), correct / max(total, 1)
    return torch.stack(losses).mean(), correct / max(total, 1)


def train_learner(model: str, train_pool: EpisodePool, fold: Fold, config: TrainConfig,
                  progress: bool = True) -> tuple[ConceptLearner, dict]:
    """Stage 2: rounds of continual insertion of the training concepts."""
    rng = seed_everything(config.seed + 1)
    learner = make_learner(model, config.learner)
    optimizer = torch.optim.Adam(learner.parameters(), lr=config.rounds.lr)
    scheduler = torch.optim.lr_scheduler.StepLR(optimizer, step_size=config.rounds.decay_every,
                                                gamma=config.rounds.decay)
    order = train_pool.graph.insertion_order(fold.train_concepts)
    order = [c for c in order if len(train_pool.members(c))]
    round_seconds, history = [], []
    bar = tqdm(range(config.rounds.count), desc=f"rounds[{model}]", disable=not progress)
    for _ in bar:
        started = time.perf_counter()
        table: dict[str, torch.Tensor] = {}  # reset after every round
        losses, accuracies = [], []
        for concept in order:
            loss, accuracy = insert_concept(learner, table, concept, train_pool.graph, train_pool, rng,
                                            questions=config.rounds.questions, hard=config.rounds.hard_inference,
                                            hard_negatives=config.rounds.hard_negatives,
                                            own_full_weight=config.rounds.own_questions_full_weight,
                                            ancestor_positives=config.rounds.ancestor_positives)
            if loss is None:
                continue
            optimizer.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(learner.parameters(), 5.0)
            optimizer.step()
            losses.append(loss.item())
            accuracies.append(accuracy)
        scheduler.step()
        round_seconds.append(time.perf_counter() - started)
        history.append((float(np.mean(losses)), float(np.mean(accuracies))))
        bar.set_postfix(loss=f"{history[-1][0]:.3f}", acc=f"{history[-1][1]:.3f}")
    return learner, {"round_seconds": round_seconds, "history": history}


@torch.no_grad()
def build_concept_table(learner: ConceptLearner, pool: EpisodePool, graph: ConceptGraph,
                        train_concepts: list[str], test_concepts: list[str], seed: int,
                        hard: bool = True, support_candidates: int = 1,
                        candidate_rng: np.random.Generator | None = None,
                        candidate_score: str = "own") -> dict[str, torch.Tensor]:
    """A fresh memory: training concepts (ancestors first), then the test concepts.

    Each concept is learned from one example, as in the evaluation protocol. With
    support_candidates = k > 1 (a deployed memory; an evaluation with
    evaluation_support_candidates), k random examples are tried per training concept and the one
    whose box (after its ancestor updates) best tells the pool's members from the rest is kept: a
    robot's prior knowledge should not hinge on one unlucky view. Test concepts keep a single random
    example. `candidate_rng` draws the candidates (default: the table's own generator, with which
    cached deployed memories were made); an evaluation passes one of its own, so that the test
    concepts' examples do not depend on the number of candidates. `candidate_score`: "own" scores a
    candidate by the concept's box alone; "ancestors" by the mean over it and every ancestor box it
    updated, each ancestor on the members of its children taught so far against its non-members
    (its untaught members left out: no hull holds them yet), so that the example kept is also the
    one that stretches the parents' hulls least beyond their members.
    """
    if candidate_score not in SUPPORT_SCORES:
        raise ValueError(f"candidate_score must be one of {SUPPORT_SCORES}, not {candidate_score!r}")
    rng = np.random.default_rng(seed + 2)
    candidate_rng = rng if candidate_rng is None else candidate_rng
    table: dict[str, torch.Tensor] = {}
    objects = None  # the pool's object boxes, computed once when candidates are scored
    learner.eval()
    for concept in graph.insertion_order(train_concepts):
        members = pool.members(concept)
        if not len(members):
            continue
        if support_candidates <= 1 or len(members) == 1:
            insert_concept(learner, table, concept, graph, pool, rng, questions=0, hard=hard)
            continue
        if objects is None:
            objects = object_box(pool.embeddings)
        supports = candidate_rng.choice(members, size=min(support_candidates, len(members)), replace=False)
        # the ancestors a candidate updates, and the concepts taught once it is in: the same for every candidate
        updated = [other for _, other in graph.relations.get(concept, []) if other in table]
        taught = set(table) | {concept}
        best, best_score = None, -1.0
        for support in supports:
            trial = dict(table)
            insert_concept(learner, trial, concept, graph, pool, rng, questions=0, hard=hard, support=int(support))
            score = _balanced_accuracy(pool, objects, concept, trial[concept])
            if candidate_score == "ancestors":
                scores = [score] + [_balanced_accuracy(pool, objects, other, trial[other], taught=taught)
                                    for other in updated]
                score = float(np.mean(scores))
            if score > best_score:
                best, best_score = trial, score
        table = best
    for concept in graph.insertion_order(test_concepts):
        if len(pool.members(concept)):
            insert_concept(learner, table, concept, graph, pool, rng, questions=0, hard=hard)
    return table


@torch.no_grad()
def _balanced_accuracy(pool: EpisodePool, objects: torch.Tensor, concept: str, box: torch.Tensor,
                       taught: set[str] | None = None) -> float:
    """Mean of the true-positive and true-negative rates of `box` on every pool object (`objects`:
    their boxes, object_box(pool.embeddings)). With `taught`, the positives are only the members
    whose leaf is in it (the other members count neither way)."""
    positive = torch.zeros(len(pool.leaves), dtype=torch.bool)
    positive[torch.from_numpy(pool.members(concept))] = True
    negative = ~positive
    if taught is not None:
        positive &= torch.tensor([leaf in taught for leaf in pool.leaves])
    said = membership_logits(objects, box[None])[:, 0] > 0
    tpr = (said & positive).sum() / positive.sum().clamp(min=1)
    tnr = (~said & negative).sum() / negative.sum().clamp(min=1)
    return float((tpr + tnr) / 2)


def model_state(encoder: VisualEncoder, learner: ConceptLearner) -> dict[str, torch.Tensor]:
    state = {f"encoder.{k}": v.detach().contiguous() for k, v in encoder.state_dict().items()}
    state.update({f"learner.{k}": v.detach().contiguous() for k, v in learner.state_dict().items()})
    return state


MODEL_MANIFEST = "model.json"
MODEL_WEIGHTS = "model.safetensors"


def save_model(directory: Path, encoder: VisualEncoder, learner: ConceptLearner, config: TrainConfig,
               info: dict | None = None) -> None:
    """Checkpoint: safetensors weights + JSON manifest (configs, which learner trained it), atomic."""
    import os

    from safetensors.torch import save_file

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    tmp = directory / (MODEL_WEIGHTS + ".tmp")
    save_file(model_state(encoder, learner), str(tmp))
    os.replace(tmp, directory / MODEL_WEIGHTS)
    manifest = {"format": "hiviscont.concept_model/1", "trained_as": learner.model_name,
                "config": config.to_dict(), "weights": MODEL_WEIGHTS, "info": info or {}}
    tmp_json = directory / (MODEL_MANIFEST + ".tmp")
    tmp_json.write_text(json.dumps(manifest, indent=2) + "\n")
    os.replace(tmp_json, directory / MODEL_MANIFEST)


def load_model(directory: Path, model: str | None = None) -> tuple[VisualEncoder, ConceptLearner, TrainConfig]:
    """Load a checkpoint as `model` (learners.MODEL_NAMES; default: the learner that trained it)."""
    from safetensors.torch import load_file

    directory = Path(directory)
    manifest = json.loads((directory / MODEL_MANIFEST).read_text())
    config = config_from_dict(manifest["config"])
    state = load_file(str(directory / manifest["weights"]))
    encoder = VisualEncoder(config.encoder)
    encoder.load_state_dict({k[len("encoder."):]: v for k, v in state.items() if k.startswith("encoder.")})
    model = model or manifest["trained_as"]
    learner = make_learner(model, config.learner)
    weights = {k[len("learner."):]: v for k, v in state.items() if k.startswith("learner.")}
    missing = sorted(set(learner.state_dict()) - set(weights))
    if missing:  # e.g. a FALCON checkpoint has no ARGNN: it cannot serve as Hi-Viscont
        raise ValueError(f"checkpoint {directory} was trained as {manifest['trained_as']} and lacks the "
                         f"{model} learner's weights {missing[:3]}{' ...' if len(missing) > 3 else ''}; "
                         f"train a {model} memory")
    # a learner with more parts (Hi-Viscont's ARGNN, hull margins) serves as FALCON with its shared parts
    learner.load_state_dict({k: v for k, v in weights.items() if k in learner.state_dict()})
    encoder.eval()
    learner.eval()
    return encoder, learner, config
