# Demo / study memories: a few minutes on the 2-core machine. Deviations from the paper, openly:
# small ResNet-10 backbone at 48 px, 2000 pre-training iterations at lr 1e-3 (paper 5000 at 1e-4),
# 30 insertion rounds with decay every 8 (paper 100, decay every 25).
name: fast
seed: 0
data_source: auto
encoder: {backbone: resnet10_small, image_size: 48}
learner: {hidden: 128, particles: 8}
pretrain: {iterations: 2000, batch_size: 10, lr: 0.001}
rounds: {count: 30, lr: 0.001, decay_every: 8, decay: 0.1, questions: 15}
