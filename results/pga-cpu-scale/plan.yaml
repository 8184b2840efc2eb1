# Issue 21, item 7: PGA-ME for teams at CPU scale. Mix-ME against Mix-PGA-ME (pga-mixme),
# multi-agent PGA-ME (pga-naive) and single-agent PGA-ME (pga-single, QDax's algorithm) on
# Hopper, Walker2d and HalfCheetah, 5 seeds: 3 x 4 x 5 = 60 units. NOT RUN YET (this file
# is the plan; RESULTS.md or docs/PGA.md will report it).
#
# Each unit: defaults < configs/paper/<robot>-mixme.yaml (the robot's tuned iso_sigma,
# line_sigma, eta, hidden 64x64; every method of a robot shares them, so the GA half of the
# PGA methods is tuned as Mix-ME's) < set < budget < the unit's method and seed.
# Budget = studies/cpu-scale.yaml's, the same evaluations for every method of a robot:
#   hopper      128 x 100 iterations x 300 steps = 12.9k evaluations
#   walker2d    128 x  80 iterations x 300 steps = 10.4k evaluations (2048 cells)
#   halfcheetah 256 x 100 iterations x 300 steps = 25.9k evaluations (4096 cells)
# PGA settings: the CPU-scale defaults of the pg.* / td3.* keys (docs/ALGORITHM-NOTES.md,
# "PGA-ME at CPU scale"): pg.steps 10, pg.batch 64, td3.critic_steps 100, td3.batch 128,
# critic (256, 256), td3.buffer 1e6, half of each batch policy gradients (one slot the
# greedy actor team).
#
# Estimated cost (training), from measured rates (docs/PERFORMANCE.md, "PGA-ME iterations"):
# Mix-ME units' measured training core-seconds (results/cpu-scale, mean of 5 seeds):
# hopper 83.0, walker2d 107.0, halfcheetah 341.9; PGA learning per iteration
# (mixme_bench_pga_iteration, core-seconds): hopper 0.53-0.58, walker2d 0.55-0.58,
# halfcheetah 0.93-1.25. A PGA unit = the Mix-ME unit's evaluations + iterations x that:
#   hopper      83.0 + 101 x 0.58 = 142 core-s (1.7x)
#   walker2d   107.0 +  81 x 0.58 = 154 core-s (1.4x)
#   halfcheetah 341.9 + 101 x 1.25 = 468 core-s (1.4x)
# per seed: Mix-ME 532 + three PGA methods ~2,254 = ~2,790 core-s; 5 seeds ~13,900 core-s
# = 3.9 core-hours, plus the correction below (at most 45% of each unit's training steps,
# about 0.45 x the evaluation cost: ~1.3 core-hours): ~5.2 core-hours <= 8. If the PGA
# methods' episodes all ran to full length (no falls) the evaluations would cost at most
# hopper 250, walker2d 264 core-s per unit, and the study ~7.9 core-hours.
# Disk: a PGA unit's checkpoint holds its replay buffer (1e6 rows of 312-588 bytes), so the
# run folders under runs/pga-cpu-scale/ would take up to ~18 GB (docs/PERFORMANCE.md);
# keep_checkpoints: false deletes each unit's checkpoint.h5 once the unit is recorded (its
# results keep what docs/PGA.md reads), so at most one unit's buffer is on disk at a time.
name: pga-cpu-scale
description: PGA-ME for teams at CPU scale, Mix-ME vs Mix-PGA-ME vs multi-agent PGA-ME vs single-agent PGA-ME, 3 robots x 4 methods x 5 seeds
robots: [hopper, walker2d, halfcheetah]
methods: [mixme, pga-mixme, pga-naive, pga-single]
seeds: 5
base: ../configs/paper/{robot}-mixme.yaml
set:
  checkpoint_every: 10
budget:
  hopper: {iterations: 100, batch_size: 128, episode_length: 300}
  walker2d: {iterations: 80, batch_size: 128, episode_length: 300, archive.cells: 2048}
  halfcheetah: {iterations: 100, batch_size: 256, episode_length: 300, archive.cells: 4096}
correction:
  episodes: 8
  max_step_share: 0.45
keep_checkpoints: false
