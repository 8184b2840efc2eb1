# Quick version of configs/paper/halfcheetah-naive.yaml (HalfCheetah, naive MA-ME): the same
# operators, archive and hyperparameters, scaled to minutes on 2 cores
# (40 iterations x 192 offspring x 100 steps instead of 1000 x 4096 x 300).
env: halfcheetah
method: naive
iterations: 40
batch_size: 192
episode_length: 100
policy:
  hidden: [64, 64]
iso_sigma: 0.001
line_sigma: 0.1
eta: 128
archive:
  type: cvt
  cells: 1024
checkpoint_every: 10
