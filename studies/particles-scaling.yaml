# Particle-world scaling study (issue 23): does Mix-ME's gap over naive MA-ME grow with the
# number of agents when the agents must coordinate? simple_spread (PettingZoo MPE, docs/TASKS.md)
# with N = 3, 6, 12, 24 and 48 agents and continuous actions, plus N = 3 and 12 with discrete
# actions: 7 variants x 3 methods (single, naive, mixme) x 5 seeds = 105 units (N = 48 added
# after the first 90 were recorded; adding a variant changes no other unit).
# Run with: mixme study run --plan studies/particles-scaling.yaml --threads 1 --commit
#
# Every unit gets the same evaluations: an initial batch of 256 and 100 iterations of 256 teams
# -> 25,856 episodes of 25 steps = 646,400 team-steps per unit, whatever the method or N.
# Hyperparameters are configs/quick/simple_spread-mixme.yaml's (iso_sigma 0.005, line_sigma 0.05,
# hidden 64,64, a 1024-cell CVT); the descriptor is landmark_distance, one entry per agent (its
# mean distance to its nearest landmark), so it has N dimensions, as the paper's feet contacts
# have one per foot. Episodes reset to fresh random states (reset_states per_episode, the
# reference's protocol), so an archived fitness is one lucky draw: the final archives are
# re-evaluated (correction, 8 episodes per elite, at most 45% of the training steps).
#
# Budget (4 core-hours at most): the N = 24 Mix-ME unit measured at the budget below with
# checkpoints every 20 iterations took 127.3 s user + 56.1 s sys = 183 core-s (/usr/bin/time,
# 01:17-01:38 UTC, load average 12-13 on 2 cores), peak 7.0 GB before the checkpoint memory fix.
# Policy cost per team-step grows about as N^2 (N MLPs of 6N inputs), so N = 12 ~ 1/3.5,
# N = 6 ~ 1/10, N = 3 ~ 1/20 of it: per method and seed ~ 183 x (1 + 0.29 + 0.1 + 0.05) = 264
# core-s continuous + 66 core-s discrete; with correction (+45% at most) ~ 480 core-s; x 15 =
# 7,200 core-s = 2.0 core-hours, leaving half of the cap for the load the study runs under.
# Measured (summary.json): the 90 units of N <= 24 took 0.84 core-hours; N = 24 units 96-148
# core-s each with correction. N = 48 costs about 4x N = 24 (N MLPs of 6N inputs): ~500 core-s
# a unit, ~2.1 core-hours for 15, so ~2.9 of the 4 in all (measured: 1.73, 2.57 in all). Its archives are 4.3 GB each
# (1024 cells x 48 MLPs of 23k genes), 65 GB for 15 units: keep_checkpoints: false deletes a
# unit's checkpoint.h5 once it is recorded (the results keep what the report reads).
name: particles-scaling
description: simple_spread with 3 to 24 agents, continuous and discrete actions, 3 methods x 5 seeds
robots: [simple_spread]
methods: [single, naive, mixme]
seeds: 5
variants:
  n3: {agents: 3}
  n6: {agents: 6}
  n12: {agents: 12}
  n24: {agents: 24}
  n48: {agents: 48}
  n3d: {agents: 3, particles.actions: discrete}
  n12d: {agents: 12, particles.actions: discrete}
set:
  policy.hidden: [64, 64]
  iso_sigma: 0.005
  line_sigma: 0.05
  archive.type: cvt
  archive.cells: 1024
  particles.descriptor: landmark_distance
  particles.local_ratio: 0.5
  checkpoint_every: 50
budget:
  simple_spread: {iterations: 100, batch_size: 256, episode_length: 25}
correction:
  episodes: 8
  max_step_share: 0.45
generalisation: null
keep_checkpoints: false
