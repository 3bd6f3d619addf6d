# Demo / study memories: a few minutes on the 2-core machine. Deviations from the paper, openly:
# small ResNet-10 backbone at 64 px (the crops perception cuts; 48 px gave the study inventories'
# leaves top-1 0.75 against 0.85 at 64 px, tools/recognition_probe.py, for 217 s of stage 1 instead
# of 124 s); 40 renders per leaf instead of 10 (our encoder learns from
# scratch, the paper's starts from ImageNet: with 10 renders per leaf the test-image 1-NN leaf
# accuracy of the embedding was 0.69 / 0.47 on seen / unseen leaves, with 40 it is 0.85 / 0.82);
# 30 insertion rounds with decay every 8 (paper 100, decay every 25). Stage 1 keeps the paper's
# Adam lr 1e-4 and 5000 iterations: lr 1e-3 (the earlier fast setting) diverged on 40 renders per
# leaf (final QA loss 2.6 against 0.25).
# Half of the renders are work-cell views (the pick camera's angle and scale, the object square to
# it, as the study's inventory lies): on the study inventories (tools/recognition_probe.py, 16
# sessions) the embedding's 1-NN leaf accuracy went from 0.82 to 0.90, the memory's inventory choice
# accuracy from 0.87 to 0.93. Deployed memories try 8 examples per known concept and keep the
# best-separating box (0.94); evaluations keep the paper's one random example.
name: fast
seed: 0
# rendered on first use (about a minute per domain): `auto` would fall back to the procedural
# stand-in whenever these renders are not cached yet, and a figure of it says little
data_source: rendered
images_per_leaf: 40
workcell_views: 0.5
memory_support_candidates: 8
encoder: {backbone: resnet10_small, image_size: 64}
learner: {relation_margins: {has_affordance: 0.10}}  # margins: hull only
pretrain: {iterations: 5000, batch_size: 10, lr: 0.0001}
rounds: {count: 30, lr: 0.001, decay_every: 8, decay: 0.1, questions: 15}
