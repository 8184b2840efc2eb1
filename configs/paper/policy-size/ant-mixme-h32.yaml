# Mix-ME paper, policy-size study: Ant, Mix-ME, hidden 32x32, batch 1024;
# sigma_iso/sigma_line/eta from the paper's appendix table for Ant at hidden 32.
env: ant
method: mixme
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
