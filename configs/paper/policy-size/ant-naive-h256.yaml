# Mix-ME paper, policy-size study: Ant, naive MA-ME, hidden 256x256, batch 1024;
# sigma_iso/sigma_line/eta from the paper's appendix table for Ant at hidden 256.
env: ant
method: naive
iterations: 1000
batch_size: 1024
episode_length: 300
policy:
  hidden: [256, 256]
iso_sigma: 0.001
line_sigma: 1.0
eta: 128
archive:
  type: cvt
  cells: 1024
checkpoint_every: 50
