env: ""
task: sphere
method: mixme
partition: ""
seed: 0
iterations: 2
batch_size: 8
initial_batch_size: 0
checkpoint_every: 50
iso_sigma: 0.005
line_sigma: 0.05
eta: 10.0
mutation_rate: 0.1
gene_low: -0.5
gene_high: 0.5
mix:
  mutation: 0.3333333333333333
  isoline: 0.3333333333333333
  crossover: 0.3333333333333333
archive:
  type: grid
  cells: 1024
  grid_shape: [4, 4]
  low: [-10.24, -10.24]
  high: [10.24, 10.24]
  cvt_samples: 50000
episode_length: 300
policy:
  hidden: [64, 64]
threads: 0
episodes: 1
contact_forces: false
dimension: 4
agents: 2
memory_limit: auto
