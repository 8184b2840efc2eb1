# The paper's policy-size study under the paper's evaluation protocol (issue 20, item 4: the
# second follow-up of the paper-protocol rerun, run after it as budget allows). The plan is
# studies/cpu-scale-policy-size.yaml's (hidden 16, 64 and 128, two layers, for the three
# methods on HalfCheetah and Hopper, each size with the paper's tuned sigma_iso, sigma_line and
# eta: configs/paper/policy-size/<robot>-<method>-h<size>.yaml; the same budget of 128 x 60
# iterations x 300 steps for every method and size), with three changes:
#   - reset_states: per_slot, the protocol of studies/paper-protocol.yaml;
#   - seeds 101-104, not 1-4: with seeds 1-4 the h64 units would replay the first 60
#     iterations of the paper-protocol units of the same robot, method and seed bit for bit
#     (the same config), so they would not be independent data (the review's item 8 found
#     this of cpu-scale-policy-size's Hopper h64 units);
#   - corrected metrics, as every unit of the rerun (8 episodes per elite, at most 45% of
#     the unit's training steps).
# No generalisation (the paper's policy-size figure reports QD score only).
#
# Cost estimate: the cpu-scale-policy-size units measured 1.83 core-hours for the same 72
# trainings (summary.json core_seconds, RESULTS.md "Protocol and cost"); the correction adds
# what the paper-protocol units measured for it, 25-40% of their training core-seconds
# (hopper ~24 of ~66, halfcheetah ~95 of ~305): about 1.83 x 1.35 = 2.5 core-hours.
#
# The cut (fixed before any unit runs, so it cannot depend on results): with the rerun at
# about 11.5 core-hours (94 of 150 units recorded) and the budget point at about 3.9, about
# 2.6 of issue 20's 18 remain, about what 72 units cost. When the budget point has finished,
# its seeds list is cut (if it must be) to the largest count whose estimate (this plan's
# per-unit estimate x 18 units per seed) fits in what RESULTS.md's "Under the paper's
# protocol" line leaves of the 18; robots, methods and sizes stay whole (claim 9 compares sizes within a method, so every size needs every seed).
# The cut and the numbers it came from are written here in the same commit.
name: paper-protocol-policy-size
description: Policy size (hidden 16, 64, 128) on HalfCheetah and Hopper under the paper's evaluation protocol (reset states per batch slot)
robots: [halfcheetah, hopper]
methods: [single, naive, mixme]
seeds: [101, 102, 103, 104]
variants:
  h16: {base: "../configs/paper/policy-size/{robot}-{method}-h16.yaml"}
  h64: {base: "../configs/paper/policy-size/{robot}-{method}-h64.yaml"}
  h128: {base: "../configs/paper/policy-size/{robot}-{method}-h128.yaml"}
set:
  checkpoint_every: 10
  reset_states: per_slot
budget:
  halfcheetah: {iterations: 60, batch_size: 128, episode_length: 300}
  hopper: {iterations: 60, batch_size: 128, episode_length: 300}
correction:
  episodes: 8
  max_step_share: 0.45
