task: sphere
memory_limit: 99999999999999T
