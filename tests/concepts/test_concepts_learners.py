"""FALCON, Hi-Viscont and hull learners: FALCON's particle choice, the ARGNN's gradient, the hull rule."""

import json
from pathlib import Path

import torch
import torch.nn.functional as F

from hiviscont.concepts.box import membership_logits, membership_probabilities, object_box, stack_box
from hiviscont.concepts.learners import LearnerConfig, make_learner

SNAPSHOT = Path(__file__).parent / "data" / "hull_rule_snapshot.json"
TINY_DIGEST = "aa6e56ca10ba"


def falcon_entailment_log(x: torch.Tensor, y: torch.Tensor, temperature: float = 0.2) -> torch.Tensor:
    """FALCON-Release's Measure.entailment as log probability, boxes as (..., 2D) centre | offset."""
    dim = x.shape[-1] // 2
    xc, xo, yc, yo = x[..., :dim], x[..., dim:], y[..., :dim], y[..., dim:]
    maxima, minima = torch.minimum(xc + xo, yc + yo), torch.maximum(xc - xo, yc - yo)
    inter = F.softplus((maxima - minima) / 2, beta=1 / temperature)
    volume = F.softplus(xo, beta=1 / temperature)
    return torch.log(inter / volume).sum(-1)


def test_hull_update_moves_parent_box_to_contain_the_new_childs_example():
    torch.manual_seed(0)
    learner = make_learner("hull", LearnerConfig(particles=4))
    parent = stack_box(torch.zeros(100), torch.full((100,), 0.5))  # the known concept "green"
    example = torch.zeros(100)
    example[:10] = 2.0  # the new child's object lies outside the parent box in ten dimensions
    before = float(membership_probabilities(object_box(example[None]), parent[None])[0, 0])
    updated = learner.update_ancestor(example, "has_color", parent)
    after = float(membership_probabilities(object_box(example[None]), updated.detach()[None])[0, 0])
    assert before < 1e-6
    assert after > 0.99
    old_member = object_box(torch.full((1, 100), 0.3))  # old members stay members
    assert float(membership_probabilities(old_member, updated[None])[0, 0]) > 0.99
    loss = -torch.log(membership_probabilities(object_box(example[None]), updated[None])[0, 0] + 1e-9)
    loss.backward()
    assert learner.relation_log_margin.grad is not None


def test_hull_rule_reproduces_the_boxes_of_the_rule_as_it_was_first_published_here():
    """Seeded inputs and boxes recorded from the hull rule before it was renamed `hull`: the root box,
    three count-dependent affordance updates and three plain colour updates."""
    snapshot = json.loads(SNAPSHOT.read_text())
    examples = [torch.tensor(e) for e in snapshot["examples"]]
    learner = make_learner("hull", LearnerConfig(dim=6, relation_margins={"has_affordance": 0.15},
                                                 relation_margin_decays={"has_affordance": 0.5}))
    with torch.no_grad():
        root = learner.new_concept(examples[0], [])
        assert torch.allclose(root, torch.tensor(snapshot["root"]), atol=1e-6)
        box = root
        for k, example in enumerate(examples[1:], start=1):
            box = learner.update_ancestor(example, "has_affordance", box, absorbed=k)
            assert torch.allclose(box, torch.tensor(snapshot[f"aff{k}"]), atol=1e-6)
        box = root
        for example in examples[1:]:
            box = learner.update_ancestor(example, "has_color", box)
        assert torch.allclose(box, torch.tensor(snapshot["colour"]), atol=1e-6)


def test_falcon_and_hiviscont_start_a_root_concept_by_falcons_method():
    torch.manual_seed(0)
    example = torch.randn(100) * 0.5
    for model in ("falcon", "hiviscont"):
        box = make_learner(model, LearnerConfig(particles=16)).new_concept(example, [])
        assert box.shape == (2, 100) and float(box[1].min()) > 0
        assert not torch.allclose(box[1], torch.full((100,), 0.15))
    hull = make_learner("hull", LearnerConfig(hull_margin=0.1)).new_concept(example, [])
    assert torch.allclose(hull[0], example) and torch.allclose(hull[1], torch.full((100,), 0.1))


def test_falcon_never_changes_related_concepts():
    learner = make_learner("falcon", LearnerConfig(particles=4))
    parent = stack_box(torch.zeros(100), torch.full((100,), 0.5))
    assert torch.equal(learner.update_ancestor(torch.full((100,), 2.0), "has_color", parent), parent)


def test_falcons_prior_is_a_three_way_dirichlet_per_dimension():
    torch.manual_seed(0)
    learner = make_learner("falcon")
    assert learner.config.particles == 128
    boxes = learner.prior.sample(4000)  # (K, 2, D)
    # centre 0.5 (b - a), offset 0.5 c with (a, b, c) ~ Dir(21.85, 21.86, 3.96)
    total = 21.85 + 21.86 + 3.96
    assert abs(float(boxes[:, 1].mean()) - 0.5 * 3.96 / total) < 2e-3
    assert abs(float(boxes[:, 0].mean()) - 0.5 * (21.86 - 21.85) / total) < 2e-3
    assert float(boxes[:, 0].std()) > 0.01
    assert not torch.allclose(boxes[0, 1, :5], boxes[0, 1, 5:10])  # each dimension drawn apart


def test_falcon_keeps_the_particle_falcons_rule_picks():
    """The chosen box is the particle with the highest entailment of the particle by the example
    under FALCON's own formula (not the one that best contains the example)."""
    related = [("has_color", stack_box(torch.zeros(100), torch.full((100,), 0.5))),
               ("has_affordance", stack_box(torch.ones(100), torch.full((100,), 0.2)))]
    for seed in range(5):
        torch.manual_seed(seed)
        learner = make_learner("falcon", LearnerConfig(particles=32))
        example = torch.randn(100) * 0.5
        with torch.no_grad():
            torch.manual_seed(100 + seed)
            boxes = learner.particles(example, related)
            flat = torch.cat([boxes[:, 0], boxes[:, 1]], dim=-1)
            ex = torch.cat([example, torch.full((100,), 1e-4)])
            log_p = falcon_entailment_log(flat, ex[None].expand_as(flat)).clamp(max=-1e-6)
            expected = boxes[int(torch.argmax(log_p))]
            torch.manual_seed(100 + seed)
            chosen = learner.new_concept(example, related)
        assert torch.equal(chosen, expected)
        containment = membership_logits(object_box(example[None]), boxes)[0]
        assert log_p.shape == containment.shape


def test_falcon_gnn_aggregates_typed_messages_by_their_maximum():
    from hiviscont.concepts.learners import BoxGNNLayer

    torch.manual_seed(0)
    layer = BoxGNNLayer(mid=20, out=10, edge_types=3)
    target = stack_box(torch.randn(2, 4), torch.rand(2, 4))  # (P, 2, D)
    sources = stack_box(torch.randn(2, 3, 4), torch.rand(2, 3, 4))  # (P, E, 2, D)
    edges = torch.tensor([0, 2, 1])
    to = target.transpose(-1, -2)
    by_hand = []
    for e in range(3):
        pair = torch.cat([sources[:, e].transpose(-1, -2), to], dim=-1)
        by_hand.append(layer.message(pair).view(2, 4, 3, 10)[:, :, int(edges[e])])
    aggregated = torch.stack(by_hand).max(dim=0).values
    gate, value = layer.updater(torch.cat([to, aggregated], dim=-1)).chunk(2, dim=-1)
    expected = (to + torch.sigmoid(gate) * value).transpose(-1, -2)
    assert torch.allclose(layer(target, sources, edges), expected, atol=1e-6)
    assert not torch.allclose(layer(target, sources, torch.tensor([1, 2, 0])), expected)


def test_argnn_learns_from_a_validation_question_on_the_ancestor():
    """One training step on "is the new child's example a <parent>?" (yes) moves the ARGNN's
    update of the parent toward containing the example."""
    torch.manual_seed(0)
    learner = make_learner("hiviscont", LearnerConfig(particles=8))
    parent = stack_box(torch.zeros(100), torch.full((100,), 0.3))
    example = torch.zeros(100)
    example[:20] = 0.6  # outside the parent in twenty dimensions
    optimizer = torch.optim.Adam(learner.argnn.parameters(), lr=1e-2)

    def question_logit() -> torch.Tensor:
        updated = learner.update_ancestor(example, "has_color", parent)
        return membership_logits(object_box(example[None]), updated[None])[0, 0]

    before = question_logit()
    loss = F.binary_cross_entropy_with_logits(before, torch.tensor(1.0))
    loss.backward()
    assert all(p.grad is not None and float(p.grad.abs().sum()) > 0 for p in learner.argnn.parameters())
    optimizer.step()
    with torch.no_grad():
        assert float(question_logit()) > float(before)
    assert not torch.equal(learner.update_ancestor(example, "has_affordance", parent),
                           learner.update_ancestor(example, "has_color", parent))  # typed by relation


def _two_colour_pool():
    from hiviscont.concepts.graph import ConceptGraph
    from hiviscont.concepts.training import EpisodePool

    graph = ConceptGraph("toy", ["green", "blue", "green_block", "blue_block"],
                         {"green_block": [("has_color", "green")], "blue_block": [("has_color", "blue")]},
                         ["green_block", "blue_block"],
                         {"green": "color", "blue": "color", "green_block": "object", "blue_block": "object"})
    generator = torch.Generator().manual_seed(0)
    embeddings = torch.cat([torch.randn(6, 100, generator=generator) * 0.1 + 1.0,
                            torch.randn(6, 100, generator=generator) * 0.1 - 1.0])
    return graph, EpisodePool(embeddings, ["green_block"] * 6 + ["blue_block"] * 6, graph)


def test_hiviscont_episode_keeps_the_new_concepts_questions_at_full_weight():
    """With own_full_weight the episode loss is the concept's own question loss plus the mean of its
    ancestors' (not one mean over all), so the shared one-shot learner trains as FALCON's does."""
    import numpy as np

    from hiviscont.concepts.training import insert_concept

    graph, pool = _two_colour_pool()
    learner = make_learner("hiviscont", LearnerConfig(particles=4))
    losses = {}
    for full in (False, True):
        torch.manual_seed(0)
        table = {"green": stack_box(torch.full((100,), 1.0), torch.full((100,), 0.3))}
        loss, _ = insert_concept(learner, table, "green_block", graph, pool, np.random.default_rng(3),
                                 questions=4, own_full_weight=full)
        losses[full] = float(loss)
    # one ancestor: mean = (own + parent) / 2, full weight = own + parent
    assert abs(losses[True] - 2 * losses[False]) < 1e-5


def test_best_of_k_supports_avoids_an_unrepresentative_example():
    """A deployed memory tries several examples per concept and keeps the box that best separates
    the pool's members: one green block seen like the blue ones must not become the concept."""
    import numpy as np

    from hiviscont.concepts.graph import ConceptGraph
    from hiviscont.concepts.training import EpisodePool, _balanced_accuracy, build_concept_table, insert_concept

    graph = ConceptGraph("toy", ["green_block", "blue_block"], {}, ["green_block", "blue_block"],
                         {"green_block": "object", "blue_block": "object"})
    generator = torch.Generator().manual_seed(0)
    green = torch.randn(6, 100, generator=generator) * 0.01 + 1.0
    green[0] = torch.randn(100, generator=generator) * 0.01 - 1.0  # the unrepresentative view
    blue = torch.randn(6, 100, generator=generator) * 0.01 - 1.0
    pool = EpisodePool(torch.cat([green, blue]), ["green_block"] * 6 + ["blue_block"] * 6, graph)
    torch.manual_seed(0)
    learner = make_learner("hull", LearnerConfig(particles=4)).eval()
    with torch.no_grad():
        outlier_table: dict = {}
        insert_concept(learner, outlier_table, "green_block", graph, pool, np.random.default_rng(0), support=0, hard=True)
        chosen = build_concept_table(learner, pool, graph, ["green_block", "blue_block"], [], seed=0,
                                     support_candidates=6)
    objects = object_box(pool.embeddings)
    outlier_score = _balanced_accuracy(pool, objects, "green_block", outlier_table["green_block"])
    chosen_score = _balanced_accuracy(pool, objects, "green_block", chosen["green_block"])
    assert chosen_score >= 0.9 > outlier_score, (chosen_score, outlier_score)


def test_a_candidate_scored_with_its_ancestors_counts_only_their_taught_members():
    """support_score "ancestors": a parent is scored on the members of the children taught so far
    (the others count neither way), so a hull holding exactly those scores 1, not 0.75."""
    import numpy as np
    import pytest

    from hiviscont.concepts.box import stack_box
    from hiviscont.concepts.graph import ConceptGraph
    from hiviscont.concepts.training import EpisodePool, TrainConfig, _balanced_accuracy, build_concept_table

    graph = ConceptGraph("toy", ["green", "green_block", "green_tile", "blue_block"],
                         {"green_block": [("has_color", "green")], "green_tile": [("has_color", "green")]},
                         ["green_block", "green_tile", "blue_block"],
                         {"green": "color", "green_block": "object", "green_tile": "object", "blue_block": "object"})
    embeddings = torch.cat([torch.full((4, 100), 1.0), torch.full((4, 100), 0.5), torch.full((4, 100), -1.0)])
    pool = EpisodePool(embeddings, ["green_block"] * 4 + ["green_tile"] * 4 + ["blue_block"] * 4, graph)
    objects = object_box(pool.embeddings)
    around_blocks = stack_box(torch.full((100,), 1.0), torch.full((100,), 0.05))
    assert _balanced_accuracy(pool, objects, "green", around_blocks) == pytest.approx(0.75)  # tiles missed
    assert _balanced_accuracy(pool, objects, "green", around_blocks, taught={"green", "green_block"}) == 1.0
    torch.manual_seed(0)
    learner = make_learner("hull", LearnerConfig(particles=4)).eval()
    table = build_concept_table(learner, pool, graph, graph.concepts, [], seed=0, support_candidates=3,
                                candidate_rng=np.random.default_rng(1), candidate_score="ancestors")
    assert set(table) == set(graph.concepts)
    with pytest.raises(ValueError, match="candidate_score"):
        build_concept_table(learner, pool, graph, graph.concepts, [], seed=0, candidate_score="parents")
    with pytest.raises(ValueError, match="support_score"):
        TrainConfig(support_score="parents")


def test_taught_ancestor_questions_ask_only_about_members_of_children_already_taught():
    """ancestor_positives="taught": an updated parent's positives are members of its children in the
    memory, never of a child the round has not inserted yet; its negatives stay every non-member."""
    import numpy as np

    from hiviscont.concepts.graph import ConceptGraph
    from hiviscont.concepts.training import EpisodePool

    graph = ConceptGraph("toy", ["green", "green_block", "green_tile", "blue_block"],
                         {"green_block": [("has_color", "green")], "green_tile": [("has_color", "green")]},
                         ["green_block", "green_tile", "blue_block"],
                         {"green": "color", "green_block": "object", "green_tile": "object", "blue_block": "object"})
    leaves = ["green_block"] * 4 + ["green_tile"] * 4 + ["blue_block"] * 4
    pool = EpisodePool(torch.zeros(12, 100), leaves, graph)
    index, labels = pool.questions("green", 20, exclude=0, rng=np.random.default_rng(0),
                                   taught={"green", "green_block"})
    positives = {leaves[i] for i in index[labels == 1].tolist()}
    negatives = {leaves[i] for i in index[labels == 0].tolist()}
    assert positives == {"green_block"} and negatives == {"blue_block"}
    assert 0 not in index[labels == 1].tolist()  # the support example is never asked about
    index, labels = pool.questions("green", 20, exclude=0, rng=np.random.default_rng(0))
    assert {leaves[i] for i in index[labels == 1].tolist()} == {"green_block", "green_tile"}


def test_unseen_images_split_each_training_leaf_between_stage_one_and_the_rounds():
    from dataclasses import replace

    import pytest

    from hiviscont.concepts.training import RoundsConfig, TrainConfig, stage_images

    leaves = ["a"] * 10 + ["b"] * 3 + ["held_out"] * 5
    config = TrainConfig(rounds=RoundsConfig(unseen_images=0.3))
    first, rounds = stage_images(leaves, ["a", "b"], config)
    assert not set(first) & set(rounds)
    assert sorted(first + rounds) == list(range(13))  # test concepts' images go to neither
    assert sum(leaves[i] == "a" for i in rounds) == 3 and sum(leaves[i] == "b" for i in rounds) == 2
    assert stage_images(leaves, ["a", "b"], config) == (first, rounds)  # seeded
    everything = list(range(13))
    assert stage_images(leaves, ["a", "b"], TrainConfig()) == (everything, everything)
    with pytest.raises(ValueError, match="unseen_images"):
        stage_images(leaves, ["a"], replace(config, rounds=RoundsConfig(unseen_images=1.0)))


def test_recolour_changes_only_the_objects_pixels_and_reports_their_new_mean_colour():
    import numpy as np

    from hiviscont.concepts.training import recolour_batch

    images = torch.rand(6, 6, 8, 8) * 0.9 + 0.05
    images[:, :3, :, :3] = 0.0  # left three columns: background of the masked object channels
    recoloured, mean_colour = recolour_batch(images, np.random.default_rng(3))
    assert recoloured.shape == images.shape and mean_colour.shape == (6, 3)
    assert torch.all(recoloured[:, :3, :, :3] == 0)  # the background stays black
    assert torch.equal(recoloured[:, 3:, :, :3], images[:, 3:, :, :3])  # context around the object kept
    assert torch.equal(recoloured[:, 3:, :, 3:], recoloured[:, :3, :, 3:])  # context shows the new object
    assert not torch.allclose(recoloured[:, :3, :, 3:], images[:, :3, :, 3:])
    assert torch.allclose(mean_colour, recoloured[:, :3, :, 3:].mean(dim=(2, 3)), atol=1e-6)
    assert recoloured.min() >= 0 and recoloured.max() <= 1


def test_stage_one_auxiliaries_are_validated_and_leave_older_digests_alone():
    import pytest

    from hiviscont.concepts.training import PretrainConfig, TrainConfig, load_config

    assert TrainConfig().digest() != TrainConfig(pretrain=PretrainConfig(recolour=1.0)).digest()
    # cached renders, encoders and memories are keyed by digest: options off must not change it
    # (the tiny configuration's digest since the learners are FALCON's as published)
    assert load_config("tiny").digest() == TINY_DIGEST
    with pytest.raises(ValueError, match="recolour"):
        PretrainConfig(recolour=-1.0)
    with pytest.raises(ValueError, match="reconstruction"):
        PretrainConfig(reconstruction=-0.5)
    assert TrainConfig().digest() != TrainConfig(evaluation_support_candidates=8).digest()
    with pytest.raises(ValueError, match="evaluation_support_candidates"):
        TrainConfig(evaluation_support_candidates=0)


def test_stage_one_with_the_colour_auxiliary_trains_and_stays_seeded():
    from dataclasses import replace

    from hiviscont.concepts.data import load_domain_data
    from hiviscont.concepts.training import load_config, pretrain_encoder

    torch.set_num_threads(1)
    base = replace(load_config("tiny"), data_source="synthetic")
    config = replace(base, pretrain=replace(base.pretrain, iterations=20, recolour=5.0, reconstruction=1.0))
    data = load_domain_data("house", config.encoder.image_size, config.seed, "synthetic")
    first, info = pretrain_encoder(data, data.folds[0], config, progress=False)
    second, _ = pretrain_encoder(data, data.folds[0], config, progress=False)
    assert info["final_loss"] == info["final_loss"]  # finite, not NaN
    for a, b in zip(first.state_dict().values(), second.state_dict().values()):
        assert torch.equal(a, b)


def test_partial_ancestor_move_goes_that_share_of_the_way_to_the_hull():
    import pytest

    parent = stack_box(torch.zeros(100), torch.full((100,), 0.1))
    example = torch.zeros(100)
    example[0] = 1.0  # far outside the parent in dimension 0 only
    hull = make_learner("hull", LearnerConfig(hull_margin=0.05))
    half = make_learner("hull", LearnerConfig(hull_margin=0.05, argnn_move=0.5))
    assert not any("move" in name for name in hull.state_dict())  # older checkpoints still load
    with torch.no_grad():
        full_box = hull.update_ancestor(example, "has_affordance", parent)
        half_box = half.update_ancestor(example, "has_affordance", parent)
    full_high, half_high = full_box[0] + full_box[1], half_box[0] + half_box[1]
    assert torch.isclose(full_high[0], torch.tensor(1.05))
    assert torch.isclose(half_high[0], torch.tensor(0.1 + 0.5 * 0.95))
    half_low = half_box[0] - half_box[1]
    assert torch.all(half_low <= -0.1 + 1e-6) and torch.all(half_high >= 0.1 - 1e-6)  # never shrinks
    with pytest.raises(ValueError, match="argnn_move"):
        make_learner("hull", LearnerConfig(argnn_move=0.0))


def test_object_colour_statistics_match_hand_computed_values():
    from hiviscont.concepts.encoder import COLOUR_STATISTICS, EncoderConfig, VisualEncoder, object_colour_statistics

    crop = torch.zeros(1, 6, 2, 2)
    crop[0, :3, 0, 0] = torch.tensor([1.0, 0.0, 0.0])  # two object pixels; the other two are background
    crop[0, :3, 1, 1] = torch.tensor([0.5, 0.5, 0.0])
    crop[0, 3:] = 0.3  # the context channels never count
    stats = object_colour_statistics(crop)[0]
    assert stats.shape == (COLOUR_STATISTICS,)
    assert torch.allclose(stats[0:3], torch.tensor([0.75, 0.25, 0.0]))  # mean RGB
    assert torch.allclose(stats[3:6], torch.tensor([0.25, 0.25, 0.0]))  # standard deviation
    assert torch.allclose(stats[6:9], torch.tensor([0.75, 0.25, 0.0]))  # mean chromaticity
    histogram = stats[9:]
    # (1, 0, 0) falls in cell (2, 0, 0) = 18, (0.5, 0.5, 0) in (1, 1, 0) = 12 of the 3x3x3 grid
    assert torch.isclose(histogram[18], torch.tensor(0.5)) and torch.isclose(histogram[12], torch.tensor(0.5))
    assert torch.isclose(histogram.sum(), torch.tensor(1.0))
    assert torch.equal(object_colour_statistics(torch.zeros(1, 6, 2, 2)), torch.zeros(1, COLOUR_STATISTICS))
    encoder = VisualEncoder(EncoderConfig(backbone="resnet10_tiny", image_size=16, colour_statistics=1.0))
    assert encoder(torch.rand(2, 6, 16, 16)).shape == (2, 100)
    plain = VisualEncoder(EncoderConfig(backbone="resnet10_tiny", image_size=16))
    assert plain.head.in_features + COLOUR_STATISTICS == encoder.head.in_features


def test_object_shape_statistics_match_hand_computed_values():
    import pytest

    from hiviscont.concepts.encoder import SHAPE_STATISTICS, EncoderConfig, VisualEncoder, object_shape_statistics

    # a uniform 2 x 4 bar in an 8 x 8 crop: no interior left after erosion, so no gradient
    bar = torch.zeros(1, 6, 8, 8)
    bar[0, :3, 2:6, 3:5] = 0.5
    bar[0, 3:] = 0.9  # the context channels never count
    stats = object_shape_statistics(bar)[0]
    assert stats.shape == (SHAPE_STATISTICS,)
    # fill 8/64, extent 1; coordinate variances (x: 2 values, y: 4) 0.25/64 and 1.25/64
    expected = [8 / 64, 1.0, (0.25 / 1.25) ** 0.5, 4 * 1.5 / 64, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0]
    assert torch.allclose(stats, torch.tensor(expected), atol=1e-6)
    # a 6 x 6 square whose brightness ramps by 0.1 a row from 0.2: relative brightness (mean 0.45)
    # rises 0.1 / 0.45 a row, linearly (no Laplacian), along y alone (coherence 1)
    ramp = torch.zeros(1, 6, 10, 10)
    ramp[0, :3, 2:8, 2:8] = (0.2 + 0.1 * torch.arange(6.0))[:, None]
    stats = object_shape_statistics(ramp)[0]
    assert torch.isclose(stats[4], torch.tensor(5.0 * 0.1 / 0.45), atol=1e-5)  # GRADIENT_SCALE x gradient
    assert torch.isclose(stats[5], torch.tensor(0.0), atol=1e-5)
    assert torch.isclose(stats[6], torch.tensor(1.0), atol=1e-5)
    # rows at 0.44, 0.67, 0.89, 1.11, 1.33, 1.56 of the mean: one, one, two, one, one in the five bins
    assert torch.allclose(stats[7:], torch.tensor([1, 1, 2, 1, 1]) / 6.0, atol=1e-6)
    assert torch.equal(object_shape_statistics(torch.zeros(1, 6, 4, 4)), torch.zeros(1, SHAPE_STATISTICS))
    encoder = VisualEncoder(EncoderConfig(backbone="resnet10_tiny", image_size=16, shape_statistics=1.0))
    plain = VisualEncoder(EncoderConfig(backbone="resnet10_tiny", image_size=16))
    assert plain.head.in_features + SHAPE_STATISTICS == encoder.head.in_features
    assert encoder(torch.rand(2, 6, 16, 16)).shape == (2, 100)
    with pytest.raises(ValueError, match="shape_statistics"):
        VisualEncoder(EncoderConfig(backbone="resnet10_tiny", image_size=16, shape_statistics=-1.0))


def test_colour_dimensions_read_the_statistics_alone():
    import pytest

    from hiviscont.concepts.encoder import EncoderConfig, VisualEncoder

    torch.manual_seed(0)
    encoder = VisualEncoder(EncoderConfig(backbone="resnet10_tiny", image_size=16, colour_statistics=1.0,
                                          colour_dims=20)).eval()
    crops = torch.rand(2, 6, 16, 16)
    other_context = crops.clone()
    other_context[:, 3:] = torch.rand(2, 3, 16, 16)  # the statistics read only the masked object
    with torch.no_grad():
        first, second = encoder(crops), encoder(other_context)
    assert first.shape == (2, 100)
    assert torch.allclose(first[:, 80:], second[:, 80:])  # colour dimensions: statistics alone
    assert not torch.allclose(first[:, :80], second[:, :80])  # the rest: the backbone, context included
    with pytest.raises(ValueError, match="colour_dims"):
        VisualEncoder(EncoderConfig(backbone="resnet10_tiny", image_size=16, colour_dims=20))


def test_stage_one_with_a_recoloured_backbone_needs_and_uses_the_colour_statistics():
    from dataclasses import replace

    import pytest

    from hiviscont.concepts.data import load_domain_data
    from hiviscont.concepts.training import load_config, pretrain_encoder

    torch.set_num_threads(1)
    base = replace(load_config("tiny"), data_source="synthetic")
    data = load_domain_data("house", base.encoder.image_size, base.seed, "synthetic")
    alone = replace(base, pretrain=replace(base.pretrain, iterations=5, recolour_backbone=True))
    with pytest.raises(ValueError, match="colour_statistics"):
        pretrain_encoder(data, data.folds[0], alone, progress=False)
    config = replace(alone, encoder=replace(base.encoder, colour_statistics=1.0))
    encoder, info = pretrain_encoder(data, data.folds[0], config, progress=False)
    assert info["final_loss"] == info["final_loss"]
    assert config.digest() not in (base.digest(), replace(base, encoder=config.encoder).digest())


def test_stage_one_ancestor_hulls_span_exactly_the_training_leaves_below_each_concept():
    """pretrain.ancestor_hulls: a non-leaf concept's stage-1 box is the hull of the boxes of the
    training leaves below it (through every level of is_a); leaves and childless concepts keep theirs."""
    from hiviscont.concepts.box import corners
    from hiviscont.concepts.graph import ConceptGraph
    from hiviscont.concepts.training import descendant_leaf_rows, hull_boxes

    graph = ConceptGraph("toy", ["animal", "cat", "dog", "bird", "stone"],
                         {"animal": [], "bird": [("is_a", "animal")], "cat": [("is_a", "animal")],
                          "dog": [("is_a", "animal")], "stone": []},
                         ["cat", "dog", "stone"], {})
    graph.relations["cat"].append(("is_a", "bird"))  # a second level: cat -> bird -> animal
    concepts = ["animal", "cat", "dog", "stone", "bird"]
    rows = descendant_leaf_rows(graph, concepts)
    assert rows == {0: [1, 2], 4: [1]}
    assert descendant_leaf_rows(graph, ["animal", "stone"]) == {}  # no training leaf below: its own box
    boxes = stack_box(torch.tensor([[9.0, 9.0], [0.0, 1.0], [2.0, -1.0], [3.0, 3.0], [5.0, 5.0]]),
                      torch.tensor([[0.1, 0.1], [0.5, 0.2], [0.3, 0.4], [0.2, 0.2], [0.1, 0.1]]))
    out = hull_boxes(boxes, rows)
    low, high = corners(out)
    assert torch.allclose(low[0], torch.tensor([-0.5, -1.4])) and torch.allclose(high[0], torch.tensor([2.3, 1.2]))
    assert torch.allclose(out[4], boxes[1])  # a hull of one leaf is that leaf's box
    assert torch.equal(out[1:4], boxes[1:4])
    centres = boxes[:, 0].clone().requires_grad_(True)
    hull_boxes(stack_box(centres, boxes[:, 1]), rows)[0].sum().backward()
    assert centres.grad[1].abs().sum() > 0 and centres.grad[0].abs().sum() == 0  # gradient reaches the leaves
    points = torch.tensor([[0.0, 0.0], [1.0, -2.0], [3.0, 0.5], [0.0, 0.0], [0.0, 0.0]])
    low, high = corners(hull_boxes(boxes, rows, points, torch.tensor([0.1, 0.2])))
    assert torch.allclose(low[0], torch.tensor([0.9, -2.2])) and torch.allclose(high[0], torch.tensor([3.1, 0.7]))


def test_stage_one_with_example_hulls_trains_stays_seeded_and_validates_its_mode():
    from dataclasses import replace

    import pytest

    from hiviscont.concepts.data import load_domain_data
    from hiviscont.concepts.training import PretrainConfig, load_config, pretrain_encoder

    with pytest.raises(ValueError, match="ancestor_hulls"):
        PretrainConfig(ancestor_hulls="yes")
    with pytest.raises(ValueError, match="object_offset"):
        PretrainConfig(object_offset=0.0)
    torch.set_num_threads(1)
    base = replace(load_config("tiny"), data_source="synthetic")
    config = replace(base, pretrain=replace(base.pretrain, iterations=15, ancestor_hulls="examples"))
    assert config.digest() != base.digest()
    data = load_domain_data("house", config.encoder.image_size, config.seed, "synthetic")
    first, info = pretrain_encoder(data, data.folds[0], config, progress=False)
    second, _ = pretrain_encoder(data, data.folds[0], config, progress=False)
    assert info["final_loss"] == info["final_loss"]
    for a, b in zip(first.state_dict().values(), second.state_dict().values()):
        assert torch.equal(a, b)


def test_moving_average_of_weights_and_batch_norm_statistics_matches_hand_computed_values():
    from hiviscont.concepts.training import update_moving_average

    model = torch.nn.Sequential(torch.nn.Linear(2, 1), torch.nn.BatchNorm1d(1))
    average = torch.nn.Sequential(torch.nn.Linear(2, 1), torch.nn.BatchNorm1d(1))
    with torch.no_grad():
        average[0].weight.copy_(torch.tensor([[1.0, -1.0]]))
        model[0].weight.copy_(torch.tensor([[3.0, 1.0]]))
        average[1].running_mean.fill_(0.0)
        model[1].running_mean.fill_(2.0)
        model[1].num_batches_tracked.fill_(7)
    update_moving_average(average, model, 0.75)
    # 0.75 * old + 0.25 * new
    assert torch.allclose(average[0].weight, torch.tensor([[1.5, -0.5]]))
    assert torch.allclose(average[1].running_mean, torch.tensor([0.5]))
    assert int(average[1].num_batches_tracked) == 7  # counters are copied, not averaged


def test_stage_one_moving_average_cosine_schedule_and_mirrored_views_train_stay_seeded():
    from dataclasses import replace

    import pytest

    from hiviscont.concepts.data import load_domain_data
    from hiviscont.concepts.training import PretrainConfig, load_config, pretrain_encoder

    with pytest.raises(ValueError, match="ema"):
        PretrainConfig(ema=1.0)
    with pytest.raises(ValueError, match="lr_schedule"):
        PretrainConfig(lr_schedule="step")
    torch.set_num_threads(1)
    base = replace(load_config("tiny"), data_source="synthetic")
    plain = replace(base, pretrain=replace(base.pretrain, iterations=12))
    config = replace(plain, pretrain=replace(plain.pretrain, ema=0.9, lr_schedule="cosine", mirror=True))
    assert len({base.digest(), plain.digest(), config.digest()}) == 3
    data = load_domain_data("house", config.encoder.image_size, config.seed, "synthetic")
    last, _ = pretrain_encoder(data, data.folds[0], plain, progress=False)
    first, info = pretrain_encoder(data, data.folds[0], config, progress=False)
    second, _ = pretrain_encoder(data, data.folds[0], config, progress=False)
    assert info["final_loss"] == info["final_loss"]
    for a, b in zip(first.state_dict().values(), second.state_dict().values()):
        assert torch.equal(a, b)
    # the average is not the last iterate
    assert not all(torch.equal(a, b) for a, b in zip(first.parameters(), last.parameters()))


def test_mirror_average_is_the_mean_over_the_crop_and_its_mirror_image_outside_training():
    from dataclasses import replace

    from hiviscont.concepts.encoder import EncoderConfig, VisualEncoder

    torch.manual_seed(0)
    plain_config = EncoderConfig(backbone="resnet10_tiny", image_size=16, colour_statistics=1.0)
    plain = VisualEncoder(plain_config).eval()
    mirrored = VisualEncoder(replace(plain_config, mirror_average=True))
    mirrored.load_state_dict(plain.state_dict())
    mirrored.eval()
    images = torch.rand(3, 6, 16, 16)
    with torch.no_grad():
        expected = 0.5 * (plain(images) + plain(torch.flip(images, dims=[3])))
        assert torch.allclose(mirrored(images), expected, atol=1e-6)
        assert not torch.allclose(mirrored(images), plain(images), atol=1e-4)
        # a crop that is its own mirror image keeps its centre
        symmetric = torch.cat([images[..., :8], torch.flip(images[..., :8], dims=[3])], dim=3)
        assert torch.allclose(mirrored(symmetric), plain(symmetric), atol=1e-6)
    # training sees each crop as it is (BatchNorm in train mode: compare on one batch, same state)
    plain.train()
    mirrored.train()
    assert torch.allclose(mirrored(images), plain(images), atol=1e-6)


def test_count_dependent_ancestor_margin_rederives_the_hull_of_the_examples():
    """relation_margin_decays: a root concept's box is the hull of its examples grown by the relation's
    margin x (4 / n)^g; each update takes the old margin off before adding the new one."""
    import pytest

    from hiviscont.concepts.box import corners
    from hiviscont.concepts.learners import examples_absorbed

    relations = {"green": [], "green_block": [("has_color", "green")], "green_tile": [("has_color", "green")],
                 "blue_block": [("has_color", "blue")]}
    assert examples_absorbed("green", relations, {"green"}) == 1
    assert examples_absorbed("green", relations, {"green", "green_block", "blue_block"}) == 2
    assert examples_absorbed("green_block", relations, {"green", "green_block"}) == 0  # not a root

    config = LearnerConfig(dim=2, relation_margins={"has_color": 0.1}, relation_margin_decays={"has_color": 1.0})
    learner = make_learner("hull", config)
    x0, x1, x2 = torch.tensor([0.0, 0.0]), torch.tensor([1.0, -0.5]), torch.tensor([0.5, 0.5])
    with torch.no_grad():
        root = learner.new_concept(x0, [])
        assert torch.allclose(root[1], torch.full((2,), 0.15))  # the root margin (hull_margin)
        two = learner.update_ancestor(x1, "has_color", root, absorbed=1)
        low, high = corners(two)  # hull of x0, x1 grown by 0.1 * 4 / 2
        assert torch.allclose(low, torch.tensor([-0.2, -0.7])) and torch.allclose(high, torch.tensor([1.2, 0.2]))
        three = learner.update_ancestor(x2, "has_color", two, absorbed=2)
        low, high = corners(three)  # hull of x0, x1, x2 grown by 0.1 * 4 / 3: tighter than `two` where x2 is inside
        m = 0.1 * 4 / 3
        assert torch.allclose(low, torch.tensor([-m, -0.5 - m])) and torch.allclose(high, torch.tensor([1 + m, 0.5 + m]))
        plain = make_learner("hull", LearnerConfig(dim=2, relation_margins={"has_color": 0.1}))
        low, high = corners(plain.update_ancestor(x2, "has_color", two, absorbed=2))  # off: the box only grows
        assert torch.allclose(low, torch.tensor([-0.2, -0.7])) and torch.allclose(high, torch.tensor([1.2, 0.6]))
        low, high = corners(learner.update_ancestor(x2, "has_affordance", two, absorbed=2))  # no decay named
        assert torch.allclose(low, corners(two)[0])
    with pytest.raises(ValueError, match="relation_margin_decays"):
        make_learner("hull", LearnerConfig(relation_margin_decays={"has_colour": 0.5}))
