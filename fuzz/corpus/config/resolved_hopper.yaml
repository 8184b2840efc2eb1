env: hopper
task: ""
method: mixme
partition: ""
seed: 0
iterations: 1
batch_size: 4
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
  type: cvt
  cells: 4
  grid_shape: []
  low: [0.0]
  high: [1.0]
  cvt_samples: 40
episode_length: 5
policy:
  hidden: [2]
threads: 1
episodes: 1
contact_forces: false
dimension: 0
agents: 0
memory_limit: auto
