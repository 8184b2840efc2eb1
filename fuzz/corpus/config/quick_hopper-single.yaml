# Quick version of configs/paper/hopper-single.yaml (Hopper, SA-ME (single-agent baseline)): the same
# operators, archive and hyperparameters, scaled to minutes on 2 cores
# (50 iterations x 256 offspring x 150 steps instead of 1000 x 4096 x 300).
env: hopper
method: single
iterations: 50
batch_size: 256
episode_length: 150
policy:
  hidden: [64, 64]
iso_sigma: 0.001
line_sigma: 0.1
eta: 16
archive:
  type: cvt
  cells: 1024
checkpoint_every: 10
