# Demo and study memories: minutes on the 2-core machine, shared by every model. Knobs chosen on the
# public study sessions in earlier sessions (tools/recognition_probe.py) are marked "(public study)".
name: fast
seed: 0
data_source: rendered  # `auto` would fall back to procedural stand-ins when renders are not cached
images_per_leaf: 40  # from scratch, 10 views per leaf left unseen leaves at 1-NN accuracy 0.47
workcell_views: 0.5  # (public study) half the renders as the pick camera sees its inventory
memory_support_candidates: 8  # (public study) deployed memories keep the best of 8 examples per known concept
encoder: {backbone: resnet10_small, image_size: 64}  # 64 px: 23 of 24 builds of our own layout sessions, 48 px 21 (recognition probe)
learner: {relation_margins: {has_affordance: 0.10}}  # hull only
pretrain: {iterations: 5000, batch_size: 10, lr: 0.0001}  # the paper's stage 1; lr 1e-3 diverged
rounds: {count: 30, lr: 0.001, decay_every: 8, decay: 0.1, questions: 15}  # paper: 100 rounds, decay every 25
