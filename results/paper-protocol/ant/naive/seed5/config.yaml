env: ant
task: ""
method: naive
partition: ""
seed: 5
iterations: 70
batch_size: 128
initial_batch_size: 0
checkpoint_every: 10
checkpoint_seconds: 60.0
eta: 128.0
mutation_rate: 0.1
gene_low: -0.5
gene_high: 0.5
iso_sigma: 0.001
line_sigma: 1.0
gaussian:
  sigma: 0.005
sbx:
  eta: 15.0
  rate: 0.5
mix:
  mutation: 0.5
  isoline: 0.5
  crossover: 0.0
  gaussian: 0.0
  sbx: 0.0
archive:
  type: cvt
  cells: 1024
  grid_shape: []
  low: [0.0, 0.0, 0.0, 0.0]
  high: [1.0, 1.0, 1.0, 1.0]
  cvt_samples: 50000
episode_length: 100
policy:
  hidden: [64, 64]
threads: 1
episodes: 1
contact_forces: false
robot:
  integrator: default
descriptor: feet_contact
reward: forward
reset_states: per_slot
dimension: 0
agents: 0
memory_limit: auto
