# The paper's comparison under the paper's own evaluation protocol, with the paper's number
# of seeds: 5 robots x 3 methods x 10 seeds = 150 units (issue 20). Everything but the
# protocol, the seeds and the measurements made after training is studies/cpu-scale.yaml's:
# the same base configs (configs/paper/<robot>-<method>.yaml: the paper's sigma_iso,
# sigma_line, eta, hidden 64x64) and the same per-robot budgets and archives, so the two
# studies differ only in how an offspring is scored.
#
# Protocol (reset_states: per_slot): the paper's code scores batch slot b from a reset state
# drawn once and reused by every iteration of the run; studies/cpu-scale.yaml drew a fresh
# state for every episode (docs/ALGORITHM-NOTES.md, "Reset states", says what each measures).
#
# After training, per unit:
#   correction: the corrected metrics (Flageat and Cully, "Uncertain Quality-Diversity"):
#     every elite re-evaluated K times from fresh states and re-inserted with its median
#     fitness and mean descriptor into an empty archive of the same cells. K is at most 8 and
#     is lowered so the re-evaluation costs at most 45% of the unit's training steps (one
#     pass over every elite is played first; K = floor(0.45 x training steps / its steps)).
#   generalisation: 32 elites spread over the descriptor space (the best one first, then
#     farthest-point), 7 episodes each, under the paper's multipliers plus the unperturbed
#     1.0 for gravity (leg's grid has 1.0 = full strength), so drops are measured from f(1)
#     of the same call.
# Units run seed-major and cheapest robot first (hopper, walker2d, halfcheetah, ant,
# humanoid), so a partial study has whole seeds of the cheap robots.
name: paper-protocol
description: The paper's comparison under the paper's evaluation protocol (reset states per batch slot), 5 robots x 3 methods x 10 seeds
robots: [hopper, walker2d, halfcheetah, ant, humanoid]
methods: [single, naive, mixme]
seeds: 10
base: ../configs/paper/{robot}-{method}.yaml
set:
  checkpoint_every: 10
  reset_states: per_slot
budget:
  halfcheetah: {iterations: 100, batch_size: 256, episode_length: 300, archive.cells: 4096}
  hopper: {iterations: 100, batch_size: 128, episode_length: 300}
  walker2d: {iterations: 80, batch_size: 128, episode_length: 300, archive.cells: 2048}
  ant: {iterations: 70, batch_size: 128, episode_length: 100}
  humanoid: {iterations: 70, batch_size: 128, episode_length: 100}
correction:
  episodes: 8
  max_step_share: 0.45
generalisation:
  perturbations: [gravity, leg]
  multipliers:
    gravity: [0.25, 0.75, 1.0, 1.25, 1.75, 2.25, 2.75, 3.25, 3.75, 4.25, 4.75]
  episodes: 7
  elites: 32
  selection: spread
