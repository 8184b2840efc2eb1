# The paper's policy-size study at CPU scale: hidden sizes 16, 64 and 128 (two layers) for the
# three methods on HalfCheetah (6 agents) and Hopper (3 agents), 4 seeds: 2 x 3 x 3 x 4 = 72
# units within ~2 core-hours. 4 seeds, not the issue's minimum of 3: with 3 vs 3 seeds the
# exact rank test cannot go below p = 0.1, and RESULTS.md decides no comparison (not even
# "matches") from fewer seeds than reaching p < 0.05 needs (4 vs 4: p >= 0.029).
# Cost estimate from the cpu-scale units' measured core-seconds per evaluation (HalfCheetah
# ~0.0137, Hopper ~0.0062 core-s at hidden 64): per seed 9 x 107 + 9 x 48 = ~1,400 core-s,
# so 4 seeds ~1.55 core-hours. Each variant takes the paper's tuned sigma_iso, sigma_line and
# eta for that size (configs/paper/policy-size/<robot>-<method>-h<size>.yaml); the paper's
# batch of 1024 x 1000 iterations becomes the budget below, the same for every method and size:
#   halfcheetah 128 x 60 iterations x 300 steps = 7.8k evaluations, <= 2.3M steps
#   hopper      128 x 60 iterations x 300 steps = 7.8k evaluations, <= 2.3M steps
# No generalisation (the paper's policy-size figure reports QD score only).
name: cpu-scale-policy-size
description: Policy size (hidden 16, 64, 128) at CPU scale on HalfCheetah and Hopper
robots: [halfcheetah, hopper]
methods: [single, naive, mixme]
seeds: 4
variants:
  h16: {base: "../configs/paper/policy-size/{robot}-{method}-h16.yaml"}
  h64: {base: "../configs/paper/policy-size/{robot}-{method}-h64.yaml"}
  h128: {base: "../configs/paper/policy-size/{robot}-{method}-h128.yaml"}
set:
  checkpoint_every: 10
budget:
  halfcheetah: {iterations: 60, batch_size: 128, episode_length: 300}
  hopper: {iterations: 60, batch_size: 128, episode_length: 300}
