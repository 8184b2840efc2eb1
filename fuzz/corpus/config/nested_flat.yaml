task: sphere
archive: {type: grid, grid_shape: [4, 4]}
policy.hidden: [8]
mix: {mutation: 0.5, isoline: auto}
