# simple_spread (docs/TASKS.md) with Mix-PGA-ME (docs/ALGORITHM-NOTES.md, "PGA-ME for teams"):
# configs/quick/simple_spread-mixme.yaml with half of each batch made by policy gradients of a
# TD3 critic over the global state (positions, velocities, landmarks) and the joint action.
# Continuous actions only (discrete ones are an argmax: no gradient). The buffer holds 100,000
# rows of 537 floats (about 16 iterations of episodes; 0.2 GB, 0.6 GB while a checkpoint is
# written); the critic is 64 wide for its 66 inputs.
env: simple_spread
method: pga-mixme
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
td3:
  buffer: 100000
  hidden: 64
checkpoint_every: 20
