# Mix-ME paper, policy-size study: Humanoid, Mix-ME, hidden 64x64, batch 1024;
# sigma_iso/sigma_line/eta from the paper's appendix table for Humanoid at hidden 64.
env: humanoid
method: mixme
iterations: 1000
batch_size: 1024
episode_length: 300
policy:
  hidden: [64, 64]
iso_sigma: 0.001
line_sigma: 1.0
eta: 128
archive:
  type: cvt
  cells: 1024
checkpoint_every: 50
