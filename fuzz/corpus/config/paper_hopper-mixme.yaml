# Mix-ME paper, Hopper, Mix-ME: 1000 iterations x 4096 offspring x 300 steps,
# CVT archive of 1024 cells, hidden 64x64; sigma_iso/sigma_line/eta from the paper's
# appendix table for Hopper at hidden size 64. Run 10 seeds: --seeds 10.
env: hopper
method: mixme
iterations: 1000
batch_size: 4096
episode_length: 300
policy:
  hidden: [64, 64]
iso_sigma: 0.001
line_sigma: 0.1
eta: 16
archive:
  type: cvt
  cells: 1024
checkpoint_every: 50
