# The rerun's budget point (issue 20, item 4, the first follow-up of studies/paper-protocol.yaml):
# Hopper at 4x its budget, 10 seeds, the 3 methods: 30 units. The question: does any ordering
# of the methods move with budget?
#
# Everything but `iterations` is studies/paper-protocol.yaml's Hopper: the same base configs,
# protocol (reset_states: per_slot), batch, episode length, archive, seeds 1-10 and
# correction. So a unit here is its paper-protocol unit of the same method and seed run on
# for 300 more iterations: its first 100 iterations are that unit's, bit for bit (the report
# checks it on the recorded metrics rows), and the 1x values it is compared with (corrected
# metrics included) are the paper-protocol unit's summary.json. The report pairs the two
# budgets by seed: the change of a method from 1x to 4x is one number per run, and "the gap
# between A and B moves" is A's change against B's (RESULTS.md, "Budget point").
#
# Why 4x and not the issue's 8x (docs/STUDY.md, "The rerun's follow-ups"): one 8x unit
# measured 896 core-seconds of training (hopper/mixme/seed1, iterations 800), 13.2x the 1x
# unit, as the hoppers learn to stay up and the episodes lengthen; 30 such units would take
# about 10.4 core-hours, over what the 18 of the issue leave after the rerun (about 12.1).
# No generalisation: the question is about the ordering of QD score, coverage and max
# fitness.
#
# Cost estimate: training ~370 core-s per unit (4 x the 1x unit's ~66 core-s x ~1.4 for the
# longer episodes, between the 1x and 8x measurements), correction ~100 (at most 45% of the
# unit's training steps): ~470 x 30 = ~14,100 core-s = ~3.9 core-hours.
name: paper-protocol-hopper-4x
description: Budget point of the paper-protocol rerun, Hopper at 4x its budget (400 iterations), 3 methods x 10 seeds
robots: [hopper]
methods: [single, naive, mixme]
seeds: 10
base: ../configs/paper/{robot}-{method}.yaml
set:
  checkpoint_every: 10
  reset_states: per_slot
budget:
  hopper: {iterations: 400, batch_size: 128, episode_length: 300}
correction:
  episodes: 8
  max_step_share: 0.45
