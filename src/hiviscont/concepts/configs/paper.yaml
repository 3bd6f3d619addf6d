# The paper's protocol (appendix "Training Configurations"): ResNet-34, Adam lr 1e-4, batch 10,
# 5000 pre-training iterations; 100 insertion rounds, lr 1e-3 decayed by 0.1 every 25 rounds;
# 15 + 15 validation questions per concept.
# Trade-off, stated openly: ResNet-34's depth (3-4-6-3 basic blocks) at a quarter of its width
# (1.3 M parameters instead of 21.3 M), crops at 48 px. The full-width ResNet-34 costs 0.30 s per
# batch of 10 at 32 px on one core of this machine (stage 1 alone ~25 min per fold, ~2.5 h for five
# folds); the narrow one ~0.1 s at 48 px, which keeps the five-fold protocol near the 90-minute goal.
# 80 renders per leaf (fast: 40), half of them work-cell views (from-scratch encoder; see fast.yaml). Stage 1's
# cost is its 5000 iterations, not the pool: more renders cost only their one-time rendering.
name: paper
seed: 0
# rendered on first use (about a minute per domain): `auto` would fall back to the procedural
# stand-in whenever these renders are not cached yet, and a figure of it says little
data_source: rendered
images_per_leaf: 80
workcell_views: 0.5  # as in fast.yaml
encoder: {backbone: resnet34_narrow, image_size: 48}
# Session 8, on house folds 0 and 1 with one cached encoder each (tools/learner_variants.py):
# - recolour: stage 1 also regresses the mean colour of recoloured copies of its crops (training.py);
#   the encoder had never seen a test colour (fold 0: wood), so wood objects fell inside the orange and
#   yellow boxes even of an oracle box fit on every training image (F1 ceiling about 93); with it the
#   oracle reaches 99-100 and Hi-Viscont's colour F1 on fold 0 goes 93.3 -> 96.6, leaves 88.9 -> 91.5.
# - the ARGNN's learned residual around the hull, trained on questions about taught children only
#   (rounds.ancestor_positives: taught): fold 0 affordance 87.7 -> 91.6 (precision 82 -> 90).
learner: {hidden: 128, particles: 8, relation_margins: {has_affordance: 0.10}, argnn_residual: true}
pretrain: {iterations: 5000, batch_size: 10, lr: 0.0001, recolour: 10.0}
rounds: {count: 100, lr: 0.001, decay_every: 25, decay: 0.1, questions: 15, ancestor_positives: taught}
