# The paper's protocol (appendix "Training Configurations"): ResNet-34, Adam lr 1e-4, batch 10,
# 5000 pre-training iterations; 100 insertion rounds, lr 1e-3 decayed by 0.1 every 25 rounds;
# 15 + 15 validation questions per concept.
# Trade-off, stated openly: ResNet-34's depth (3-4-6-3 basic blocks) at half its width
# (resnet34_half: 5.4 M parameters instead of 21.3 M), crops at 48 px. The full-width ResNet-34
# costs 0.30 s per batch of 10 at 32 px on one core of this machine (stage 1 alone ~25 min per fold,
# ~2.5 h for five folds); the half-width one 0.09 s at 48 px (five folds in 46-49 min per domain,
# two domains side by side); the quarter-width one (resnet34_narrow, sessions 7-12: 24 min) 0.04 s
# and 1.7 points less house affordance (results/README.md, session 12).
# 80 renders per leaf (fast: 40), half of them work-cell views (from-scratch encoder; see fast.yaml). Stage 1's
# cost is its 5000 iterations, not the pool: more renders cost only their one-time rendering.
name: paper
seed: 0
# rendered on first use (about a minute per domain): `auto` would fall back to the procedural
# stand-in whenever these renders are not cached yet, and a figure of it says little
data_source: rendered
images_per_leaf: 80
workcell_views: 0.5  # as in fast.yaml
# Colour statistics of the masked object (encoder.py) beside the backbone's features, scaled by 1.75:
# a from-scratch backbone trained on five colours puts a sixth among them, an ImageNet-pretrained one
# (the paper's) keeps colour. 1.75 was chosen on house folds 0 and 1 among 1, 1.75, 2.5 and 5
# (src/hiviscont/concepts/results/README.md, session 9): larger weights cost objects.
# Mirror views (session 12): stage 1 sees half of each batch mirrored left-right, and outside
# training an object's box centre is the mean over its crop pair and their mirror image. A mirrored
# crop is the view from the mirrored side; the average takes out what depends on which side the
# camera was on, which the one-shot box of a test concept would otherwise inherit from its one view.
encoder: {backbone: resnet34_half, image_size: 48, colour_statistics: 1.75, mirror_average: true}
# FALCON and Hi-Viscont: FALCON's learner as published (128 particles, two-layer GNNs; learners.py).
# hull only (ours): a root's margin after n examples along has_affordance is 0.15 x (4 / n)^0.5, chosen
# in earlier sessions on fold seed 0's five house folds, i.e. before the wall between development and
# reported partitions: for hull, fold seeds 1 and 2 are the untouched ones.
learner: {relation_margins: {has_affordance: 0.15}, relation_margin_decays: {has_affordance: 0.5}}
pretrain: {iterations: 5000, batch_size: 10, lr: 0.0001, mirror: true}
rounds: {count: 100, lr: 0.001, decay_every: 25, decay: 0.1, questions: 15}
