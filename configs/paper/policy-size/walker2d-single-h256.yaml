# Mix-ME paper, policy-size study: Walker2d, SA-ME (single-agent baseline), hidden 256x256, batch 1024;
# sigma_iso/sigma_line/eta from the paper's appendix table for Walker2d at hidden 256.
env: walker2d
method: single
iterations: 1000
batch_size: 1024
episode_length: 300
policy:
  hidden: [256, 256]
iso_sigma: 0.01
line_sigma: 0.01
eta: 8
archive:
  type: cvt
  cells: 1024
checkpoint_every: 50
