# simple_spread (PettingZoo's MPE particle world, docs/TASKS.md) with Mix-ME: 6 agents,
# continuous actions, the per-agent landmark_distance descriptor (6-D CVT), 25-step episodes.
# 22 s on the 2-core VM under load (`mixme train --config configs/quick/simple_spread-mixme.yaml
# --seed 1`; coverage 0.998 of the 1024 cells at the end).
env: simple_spread
method: mixme
agents: 6
iterations: 100
batch_size: 256
episode_length: 25
policy:
  hidden: [64, 64]
iso_sigma: 0.005
line_sigma: 0.05
archive:
  type: cvt
  cells: 1024
particles:
  actions: continuous
  local_ratio: 0.5
  descriptor: landmark_distance
checkpoint_every: 20
