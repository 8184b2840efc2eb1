# Mix-ME paper, policy-size study: Humanoid, SA-ME (single-agent baseline), hidden 32x32, batch 1024;
# sigma_iso/sigma_line/eta from the paper's appendix table for Humanoid at hidden 32.
env: humanoid
method: single
iterations: 1000
batch_size: 1024
episode_length: 300
policy:
  hidden: [32, 32]
iso_sigma: 0.001
line_sigma: 1.0
eta: 64
archive:
  type: cvt
  cells: 1024
checkpoint_every: 50
