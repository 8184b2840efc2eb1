env: halfcheetah
task: ""
method: mixme
partition: ""
seed: 6
iterations: 100
batch_size: 256
initial_batch_size: 0
checkpoint_every: 10
checkpoint_seconds: 60.0
eta: 128.0
mutation_rate: 0.1
gene_low: -0.5
gene_high: 0.5
iso_sigma: 0.001
line_sigma: 0.1
gaussian:
  sigma: 0.005
sbx:
  eta: 15.0
  rate: 0.5
mix:
  mutation: 0.3333333333333333
  isoline: 0.3333333333333333
  crossover: 0.3333333333333333
  gaussian: 0.0
  sbx: 0.0
archive:
  type: cvt
  cells: 4096
  grid_shape: []
  low: [0.0, 0.0]
  high: [1.0, 1.0]
  cvt_samples: 50000
episode_length: 300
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
