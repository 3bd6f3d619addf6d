"""FALCON box embeddings: concepts are axis-aligned boxes, objects are near-point boxes.

A box is stored as (centre, offset) with offset >= 0; it spans [centre - offset, centre + offset].
The measure is FALCON's (models/nn/measure.py of FALCON-Release): per dimension, the soft volume of
a half-width h is T * log(1 + exp(h / T)) with T = 0.2 (MODEL.TEMPERATURE), so disjoint boxes still
have a gradient. P(object is concept) = Vol(object ∩ concept) / Vol(object), FALCON's entailment of
the concept by the object, computed in log space; the classifier logit is log p - log(1 - p).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F

EMBEDDING_DIM = 100
TEMPERATURE = 0.2
# An object box is a point with this half-width (FALCON: EPS); its soft volume stays > 0.
OBJECT_OFFSET = 1e-4
# Clamps that keep boxes valid and finite: centres in [-CENTRE_LIMIT, CENTRE_LIMIT],
# offsets in [MIN_OFFSET, MAX_OFFSET].
CENTRE_LIMIT = 4.0
MIN_OFFSET = 1e-4
MAX_OFFSET = 4.0
LOG_PROB_CEILING = -1e-6  # keeps log(1 - p) finite when an object is fully inside a concept


@dataclass(frozen=True)
class BoxConfig:
    dim: int = EMBEDDING_DIM
    temperature: float = TEMPERATURE
    object_offset: float = OBJECT_OFFSET


def clamp_box(centre: torch.Tensor, offset: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Project (centre, offset) onto valid boxes (differentiable almost everywhere)."""
    return centre.clamp(-CENTRE_LIMIT, CENTRE_LIMIT), offset.clamp(MIN_OFFSET, MAX_OFFSET)


def stack_box(centre: torch.Tensor, offset: torch.Tensor) -> torch.Tensor:
    """(..., D) centre and offset -> (..., 2, D) box tensor (the storage format of the memory)."""
    centre, offset = clamp_box(centre, offset)
    return torch.stack([centre, offset], dim=-2)


def object_box(centre: torch.Tensor, config: BoxConfig = BoxConfig()) -> torch.Tensor:
    """(..., D) encoder output -> (..., 2, D) near-point box."""
    return stack_box(centre, torch.full_like(centre, config.object_offset))


def log_soft_volume(low: torch.Tensor, high: torch.Tensor, temperature: float = TEMPERATURE) -> torch.Tensor:
    """sum_d log(T * softplus(h_d / T)) over the last dimension, h_d = (high_d - low_d) / 2."""
    side = temperature * F.softplus((high - low) / (2 * temperature))
    return torch.log(side.clamp_min(1e-30)).sum(dim=-1)


def corners(box: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    centre, offset = box[..., 0, :], box[..., 1, :]
    return centre - offset, centre + offset


def log_containment(objects: torch.Tensor, concepts: torch.Tensor,
                    temperature: float = TEMPERATURE) -> torch.Tensor:
    """log Vol(o ∩ c) / Vol(o) for every pair: objects (N, 2, D), concepts (M, 2, D) -> (N, M)."""
    o_low, o_high = corners(objects)
    c_low, c_high = corners(concepts)
    low = torch.maximum(o_low[:, None, :], c_low[None, :, :])
    high = torch.minimum(o_high[:, None, :], c_high[None, :, :])
    log_inter = log_soft_volume(low, high, temperature)
    log_obj = log_soft_volume(o_low, o_high, temperature)[:, None]
    return (log_inter - log_obj).clamp(max=LOG_PROB_CEILING)


def log_prob_to_logit(log_p: torch.Tensor) -> torch.Tensor:
    """log p -> log p - log(1 - p), numerically stable for p near 0 and 1."""
    log_p = log_p.clamp(max=LOG_PROB_CEILING)
    log_not_p = torch.where(log_p > -0.693, torch.log(-torch.expm1(log_p)), torch.log1p(-torch.exp(log_p)))
    return log_p - log_not_p


def membership_logits(objects: torch.Tensor, concepts: torch.Tensor,
                      temperature: float = TEMPERATURE) -> torch.Tensor:
    """Logit of P(object is concept), (N, M)."""
    return log_prob_to_logit(log_containment(objects, concepts, temperature))


def membership_probabilities(objects: torch.Tensor, concepts: torch.Tensor,
                             temperature: float = TEMPERATURE) -> torch.Tensor:
    return torch.exp(log_containment(objects, concepts, temperature))
