"""Box probabilities against hand-computed values."""

import math

import torch

from hiviscont.concepts.box import (log_containment, log_prob_to_logit, membership_logits,
                                    membership_probabilities, object_box, stack_box)


def soft_side(length: float, t: float = 0.2) -> float:
    return t * math.log1p(math.exp(length / t))


def test_containment_matches_hand_computation_in_two_dims():
    # concept [0, 2] x [0, 2]; object near-point box of half-width 0.01 at (1, 3): inside in x, 1 outside in y
    concept = stack_box(torch.tensor([1.0, 1.0]), torch.tensor([1.0, 1.0]))[None]
    obj = object_box(torch.tensor([[1.0, 3.0]]))
    # x: intersection [0.99, 1.01] (0.02); y: [2.99, 2] has length -0.99; object sides 0.02 each
    expected = (math.log(soft_side(0.02)) + math.log(soft_side(-0.99))
                - 2 * math.log(soft_side(0.02)))
    got = float(log_containment(obj, concept)[0, 0])
    assert abs(got - expected) < 1e-5
    assert abs(float(membership_probabilities(obj, concept)[0, 0]) - math.exp(expected)) < 1e-6


def test_object_inside_concept_has_probability_one_and_outside_near_zero():
    concept = stack_box(torch.zeros(100), torch.ones(100))[None]
    inside = object_box(torch.full((1, 100), 0.5))
    outside = object_box(torch.cat([torch.full((1, 1), 3.0), torch.zeros(1, 99)], dim=1))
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
