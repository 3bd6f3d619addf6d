"""Box probabilities against hand-computed values."""

import math

import torch

from hiviscont.concepts.box import (log_containment, log_prob_to_logit, membership_logits,
                                    membership_probabilities, object_box, stack_box)


def soft_side(half_width: float, t: float = 0.2) -> float:
    """FALCON's soft measure of one side: T log(1 + exp(h / T)) of the half-width h."""
    return t * math.log1p(math.exp(half_width / t))


def test_containment_matches_hand_computation_in_two_dims():
    # concept [0, 2] x [0, 2]; object near-point box of half-width 1e-4 at (1, 3): inside in x, 1 outside in y
    concept = stack_box(torch.tensor([1.0, 1.0]), torch.tensor([1.0, 1.0]))[None]
    obj = object_box(torch.tensor([[1.0, 3.0]]))
    # x: the intersection is the object (half-width 1e-4); y: [3 - 1e-4, 2], half-width -0.49995
    expected = math.log(soft_side(1e-4)) + math.log(soft_side(-0.49995)) - 2 * math.log(soft_side(1e-4))
    got = float(log_containment(obj, concept)[0, 0])
    assert abs(got - expected) < 1e-5
    assert abs(float(membership_probabilities(obj, concept)[0, 0]) - math.exp(expected)) < 1e-6


def test_measure_is_falcons_entailment_at_falcons_temperature_on_random_boxes():
    """FALCON-Release Measure.entailment(x, y) = sum_d log softplus_b(inter_d / 2) / softplus_b(x_offset_d)
    with b = 1 / T, T = MODEL.TEMPERATURE = 0.2, boxes as centre | half-width offset."""
    generator = torch.Generator().manual_seed(0)
    objects = stack_box(torch.randn(100, 100, generator=generator, dtype=torch.float64),
                        torch.rand(100, 100, generator=generator, dtype=torch.float64) * 0.5)
    concepts = stack_box(torch.randn(100, 100, generator=generator, dtype=torch.float64) * 0.3,
                         torch.rand(100, 100, generator=generator, dtype=torch.float64) + 0.2)
    xc, xo = objects[:, 0], objects[:, 1]
    yc, yo = concepts[:, 0], concepts[:, 1]
    maxima, minima = torch.minimum(xc + xo, yc + yo), torch.maximum(xc - xo, yc - yo)
    inter = torch.nn.functional.softplus((maxima - minima) / 2, beta=1 / 0.2)
    falcon = torch.log(inter / torch.nn.functional.softplus(xo, beta=1 / 0.2)).sum(-1).clamp(max=-1e-6)
    ours = torch.stack([log_containment(objects[i:i + 1], concepts[i:i + 1])[0, 0] for i in range(100)])
    assert torch.allclose(ours, falcon, atol=1e-6, rtol=0)
    # FALCON's logit: log p - log(1 - p)
    assert torch.allclose(log_prob_to_logit(ours), falcon - torch.log(1 - torch.exp(falcon)), atol=1e-6, rtol=0)


def test_object_inside_concept_has_probability_one_and_outside_near_zero():
    concept = stack_box(torch.zeros(100), torch.ones(100))[None]
    inside = object_box(torch.full((1, 100), 0.5))
    outside = object_box(torch.cat([torch.full((1, 1), 4.0), torch.zeros(1, 99)], dim=1))
    assert float(membership_probabilities(inside, concept)[0, 0]) > 0.999
    p_out = float(membership_probabilities(outside, concept)[0, 0])
    assert p_out < 1e-3
    # logit = log p - log(1 - p)
    logit = float(membership_logits(outside, concept)[0, 0])
    assert abs(logit - (math.log(p_out) - math.log(1 - p_out))) < 1e-3


def test_logit_is_monotone_and_finite():
    log_p = torch.linspace(-30, -1e-7, 200)
    logits = log_prob_to_logit(log_p)
    assert torch.isfinite(logits).all()
    assert (logits[1:] >= logits[:-1]).all()
    assert abs(float(log_prob_to_logit(torch.tensor(math.log(0.5))))) < 1e-5


def test_clamps_keep_boxes_valid():
    box = stack_box(torch.tensor([100.0, -100.0]), torch.tensor([-1.0, 50.0]))
    assert float(box[1].min()) > 0
    assert float(box[0].abs().max()) <= 4.0
