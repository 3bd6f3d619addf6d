# The paper's protocol (appendix "Training Configurations"): ResNet-34, Adam lr 1e-4, batch 10,
# 5000 pre-training iterations; 100 insertion rounds, lr 1e-3 decayed by 0.1 every 25 rounds;
# 15 + 15 validation questions per concept.
# Trade-off, stated openly: crops at 32 px instead of 64. ResNet-34 at 64 px costs ~0.4 s per batch
# of 10 (forward + backward) on one core of this machine, i.e. ~33 min of stage 1 per fold and ~3 h
# for five folds; 32 px is ~4x cheaper and keeps the five-fold protocol near the 90-minute goal.
name: paper
seed: 0
data_source: auto
# 40 renders per leaf as in `fast` (from-scratch encoder; see fast.yaml). Not yet run end to end.
images_per_leaf: 40
encoder: {backbone: resnet34, image_size: 32}
learner: {hidden: 128, particles: 8}
pretrain: {iterations: 5000, batch_size: 10, lr: 0.0001}
rounds: {count: 100, lr: 0.001, decay_every: 25, decay: 0.1, questions: 15}
