# Quick version of configs/paper/humanoid-single.yaml (Humanoid, SA-ME (single-agent baseline)): the same
# operators, archive and hyperparameters, scaled to minutes on 2 cores
# (30 iterations x 128 offspring x 100 steps instead of 1000 x 4096 x 300).
env: humanoid
method: single
iterations: 30
batch_size: 128
episode_length: 100
policy:
  hidden: [64, 64]
iso_sigma: 0.001
line_sigma: 1.0
eta: 128
archive:
  type: cvt
  cells: 1024
checkpoint_every: 10
