# The paper's comparison (single-agent ME, naive MA-ME, Mix-ME) on all five robots at CPU
# scale: 5 robots x 3 methods x 5 seeds = 75 units, each one training run on all threads
# followed by the generalisation of its final archive. Target: at most 8 core-hours in all on
# a 2-core machine (RESULTS.md reports the measured cost).
#
# Each unit layers, lowest first: defaults < configs/paper/<robot>-<method>.yaml (the paper's
# per-robot sigma_iso, sigma_line, eta, hidden 64x64, CVT of 1024 cells) < `set` < `budget`.
# Only the budget changes (docs/STUDY.md lists every reduction and why):
#   paper: 1000 iterations x 4096 offspring x 300 steps = 4.1M evaluations per run.
#   here:  the same number of evaluations for every method within a robot, sized so a unit's
#          training costs at most ~200-270 core-seconds at the one-core rates of
#          docs/PERFORMANCE.md (control steps/s: HalfCheetah ~34k, Hopper ~15.5k,
#          Walker2d ~11.8k, Ant ~4.6k, Humanoid ~3.4k), counting every episode at full length
#          (falls make most episodes shorter, so the real cost is lower):
#     halfcheetah 256 x 100 iterations x 300 steps = 25.9k evaluations, <= 7.7M steps
#     hopper      128 x 100 iterations x 300 steps = 12.9k evaluations, <= 3.9M steps
#     walker2d    128 x  80 iterations x 300 steps = 10.4k evaluations, <= 3.1M steps
#     ant         128 x  70 iterations x 100 steps =  9.1k evaluations, <= 0.9M steps
#     humanoid    128 x  70 iterations x 100 steps =  9.1k evaluations, <= 0.9M steps
#   Ant and Humanoid are 3-10x dearer per step, so their episodes are cut to 100 steps to
#   keep enough iterations for MAP-Elites to act (a 300-step episode would leave ~25).
#   Archive: the paper's 1024 CVT cells, except where they fill up within the budget, which
#   would leave coverage and QD score unable to separate the methods: HalfCheetah's 2-D
#   descriptor filled 0.89 of 1024 cells within 40 of 100 iterations (single-agent ME,
#   seed 1, a first try of this plan), so it gets 4096 cells; Walker2d's 2-D descriptor is
#   known to fill 256 cells within 100 small iterations, so it gets 2048. Hopper (1-D, at
#   most ~300 reachable values at 300 steps), Ant (4-D) and Humanoid keep 1024.
# Generalisation (paper: every elite x 100 episodes x 10 multipliers x 2 perturbations):
#   here the 8 elites of highest archived fitness x 7 episodes x the paper's 10 multipliers
#   x 2 perturbations; the statistic is the paper's (median per elite, max over elites).
name: cpu-scale
description: The paper's comparison at CPU scale, 5 robots x 3 methods x 5 seeds
robots: [halfcheetah, hopper, walker2d, ant, humanoid]
methods: [single, naive, mixme]
seeds: 5
base: ../configs/paper/{robot}-{method}.yaml
set:
  checkpoint_every: 10
budget:
  halfcheetah: {iterations: 100, batch_size: 256, episode_length: 300, archive.cells: 4096}
  hopper: {iterations: 100, batch_size: 128, episode_length: 300}
  walker2d: {iterations: 80, batch_size: 128, episode_length: 300, archive.cells: 2048}
  ant: {iterations: 70, batch_size: 128, episode_length: 100}
  humanoid: {iterations: 70, batch_size: 128, episode_length: 100}
generalisation:
  perturbations: [gravity, leg]
  episodes: 7
  elites: 8
