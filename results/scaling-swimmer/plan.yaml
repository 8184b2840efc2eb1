# Scaling study (issue 13, the paper's first item of future work): final QD score of single,
# naive and mixme against the number of agents, on ManyAgent Swimmer with 2, 4, 8 and 16
# agents of 2 segments each (bodies of 4, 8, 16 and 32 segments; docs/ROBOTS.md,
# "Many-agent robots"). 3 seeds each: 4 variants x 3 methods x 3 seeds = 36 units.
# Run with: mixme study run --plan studies/scaling-swimmer.yaml
#
# Every unit of one variant gets the same evaluations: batch_size 64, 60 iterations after the
# initial batch of 64 -> 61 x 64 = 3904 episodes of 100 control steps = 390,400 control steps
# per unit, whatever the method. Hyperparameters are the paper's Ant/Walker values at hidden
# size 64 (configs/paper/ant-*.yaml: iso_sigma 0.001, line_sigma 1.0, eta 128), CVT archive of
# 1024 cells; only the budget is scaled down (CPU scale, as configs/quick).
# The descriptor is one entry per agent (the fraction of steps each agent's section bends
# left), so it has 2, 4, 8, 16 dimensions across the variants; QD scores compare methods
# within a variant, and the study reports how their gaps change with the number of agents.
#
# Budget (2 core-hours in total), from two short units measured with mixme train:
#   build/bin/mixme train --env manyagent_swimmer --method mixme --set partition=16x2 \
#     --set iterations=12 --set batch_size=32 --set episode_length=100 --set threads=1 \
#     --set checkpoint_every=0 --set archive.cells=1024 --seed 1 --out /tmp/ma/unit_16x2 --quiet
#   -> 416 episodes = 41,600 control steps in 28.67 s user + 3.83 s sys = 32.5 core-s,
#      781 us per control step (16x2, 32 segments); 15:36-15:39 UTC, load average 11.9-13.7.
#   the same with partition=2x2 -> 3.44 s user + 0.44 s sys = 3.88 core-s, 93 us per control
#      step (4 segments); same time and load.
#   (Both include process start-up and the archive set-up; the 16-D CVT centroids had been
#   computed by an earlier 4-iteration unit, which took 36.3 core-s in all, and are cached.)
#   Physics dominates and grows with the segment count; interpolating linearly in segments,
#   (781 - 93) / (32 - 4) = 24.6 us per segment: 4x2 (8 segments) ~ 93 + 24.6 x 4 = 191 us,
#   8x2 (16 segments) ~ 93 + 24.6 x 12 = 388 us.
#   Per method and seed, one unit of each variant: 390,400 x (93 + 191 + 388 + 781) us
#     = 390,400 x 1453 us = 567 core-s;
#   x 3 methods x 3 seeds = 5,103 core-s = 1.42 core-hours, plus about 25 core-s per new CVT
#   (2-, 4-, 8-, 16-D, computed once and cached) = about 1.45 core-hours, leaving 0.55 core-hours
#   (27%) for the load the measurements ran under and for single's slightly different policy cost.
#   The measurements ran on a machine loaded 6-7x over its 2 cores, so on a quiet machine the
#   study should take less.
name: scaling-swimmer
robots: [manyagent_swimmer]
methods: [single, naive, mixme]
seeds: [1, 2, 3]
variants:                  # the partition sizes the body: A agents x 2 segments
  a2: {partition: 2x2}
  a4: {partition: 4x2}
  a8: {partition: 8x2}
  a16: {partition: 16x2}
set:
  policy.hidden: [64, 64]
  iso_sigma: 0.001
  line_sigma: 1.0
  eta: 128
  archive.type: cvt
  archive.cells: 1024
  checkpoint_every: 20
budget:
  manyagent_swimmer: {iterations: 60, batch_size: 64, episode_length: 100}
generalisation: null
