# Mix-ME paper, policy-size study: Hopper, Mix-ME, hidden 16x16, batch 1024;
# sigma_iso/sigma_line/eta from the paper's appendix table for Hopper at hidden 16.
env: hopper
method: mixme
iterations: 1000
batch_size: 1024
episode_length: 300
policy:
  hidden: [16, 16]
iso_sigma: 0.001
line_sigma: 0.1
eta: 8
archive:
  type: cvt
  cells: 1024
checkpoint_every: 50
