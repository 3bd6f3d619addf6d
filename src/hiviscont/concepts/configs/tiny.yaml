# Tests: seconds on one core. Not a result configuration.
name: tiny
seed: 0
data_source: synthetic
encoder: {backbone: resnet10_tiny, image_size: 32}
learner: {hidden: 64, particles: 16, gnn_mid: 8, gnn_out: 4}
pretrain: {iterations: 40, batch_size: 10, lr: 0.003}
rounds: {count: 3, lr: 0.001, decay_every: 25, decay: 0.1, questions: 8}
