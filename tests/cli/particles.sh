#!/usr/bin/env bash
# End-to-end checks of the mixme command on the particle world (simple_spread):
# particles.sh <mixme binary> <source dir> <scratch dir> <case>.
set -uo pipefail
MIXME="$1"; SRC="$2"; CASE="$4"; TAG="particles $CASE"
source "$(dirname "$0")/lib.sh"
scratch "$3" "$4"
SMALL=(--set iterations=3 --set batch_size=16 --set policy.hidden=8 --set archive.cells=32
       --set archive.cvt_samples=2000 --set threads=1)
# The gradient methods' learner, small: a 2,000-row buffer, a 16-wide critic, few steps.
SMALL_PGA=(--set td3.buffer=2000 --set td3.hidden=16 --set td3.critic_steps=4 --set td3.batch=32
           --set pg.steps=2 --set pg.batch=32)

case "$CASE" in
  envs)
    expect_exit 0 "$MIXME" envs
    grep -q 'simple_spread' out.txt || fail "envs does not list simple_spread"
    grep -qE '^ +N=3 +18 +5 ' out.txt || fail "envs: simple_spread N=3 is not 18 obs, 5 actions"
    grep -qE '^ +N=48 ' out.txt || fail "envs: no N=48 row"
    ;;
  train_every_method)
    # The issue's command, then every method x action type.
    expect_exit 0 "$MIXME" train --env simple_spread --set agents=12 --method mixme "${SMALL[@]}" \
      --seed 1 --out run12 --quiet
    [ "$(lines run12/metrics.csv)" = 5 ] || fail "run12: expected a header and 4 rows"
    grep -q '^episode_length: 25$' run12/config.yaml || fail "simple_spread's default is 25 steps"
    grep -q '^agents: 12$' run12/config.yaml || fail "config.yaml does not record agents: 12"
    for actions in continuous discrete; do
      for method in single naive mixme; do
        expect_exit 0 "$MIXME" train --env simple_spread --method "$method" --set agents=6 \
          --set "particles.actions=$actions" "${SMALL[@]}" --seed 2 --out "r_${actions}_$method" --quiet
        awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) if ($i == "coverage") c = i}
                 NR > 1 && $c <= 0 {bad = 1} END {exit bad}' "r_${actions}_$method/metrics.csv" ||
          fail "$actions $method: an empty archive"
      done
    done
    # The gradient methods (continuous actions), each from its name.
    for method in pga-single pga-naive pga-mixme; do
      expect_exit 0 "$MIXME" train --env simple_spread --method "$method" --set agents=6 \
        "${SMALL[@]}" "${SMALL_PGA[@]}" --seed 2 --out "r_$method" --quiet
      head -1 "r_$method/metrics.csv" | grep -q 'emitted_pg' || fail "$method: no pg column"
    done
    # The team-level descriptor: a 2-D archive at 24 agents.
    expect_exit 0 "$MIXME" train --env simple_spread --set agents=24 \
      --set particles.descriptor=spread_collisions "${SMALL[@]}" --seed 1 --out r24 --quiet
    ;;
  config_file)
    cfg="$SRC/configs/quick/simple_spread-mixme.yaml"
    expect_exit 0 "$MIXME" train --config "$cfg" "${SMALL[@]}" --seed 1 --out quick --quiet
    grep -q '^env: simple_spread$' quick/config.yaml || fail "config file run is not simple_spread"
    grep -q '^agents: 6$' quick/config.yaml || fail "config file's agents: 6 lost"
    # A sweep over it.
    expect_exit 0 "$MIXME" sweep --config "$cfg" --grid particles.local_ratio=0.25,0.75 \
      "${SMALL[@]}" --seeds 1 --out sweep
    [ "$(find sweep -name metrics.csv | wc -l)" = 2 ] || fail "sweep: expected 2 runs"
    # The shipped gradient config.
    expect_exit 0 "$MIXME" train --config "$SRC/configs/quick/simple_spread-pga-mixme.yaml" \
      "${SMALL[@]}" "${SMALL_PGA[@]}" --seed 1 --out quick_pga --quiet
    grep -q '^method: pga-mixme$' quick_pga/config.yaml || fail "pga config: method lost"
    ;;
  eval_resume)
    expect_exit 0 "$MIXME" train --env simple_spread --set agents=3 "${SMALL[@]}" --seed 4 \
      --out run --quiet
    expect_exit 0 "$MIXME" eval --run run --best --episodes 5
    grep -q 'archived' out.txt || fail "eval printed no archived/mean fitness table"
    expect_exit 0 "$MIXME" train --resume run --set iterations=6 --quiet
    [ "$(lines run/metrics.csv)" = 8 ] || fail "resume: expected 7 rows"
    # A resumed run equals an uninterrupted one.
    expect_exit 0 "$MIXME" train --env simple_spread --set agents=3 "${SMALL[@]}" \
      --set iterations=6 --seed 4 --out straight --quiet
    cmp -s <(cut -d, -f1-3,5- run/metrics.csv) <(cut -d, -f1-3,5- straight/metrics.csv) ||
      fail "resumed and uninterrupted runs differ"
    expect_exit 2 "$MIXME" generalise --run run --perturbation gravity
    expect_exit 2 "$MIXME" render --run run --best --out run/x.mp4
    grep -qE 'robots only|built without offscreen' err.txt || fail "render: $(cat err.txt)"
    ;;
  reset_states)
    expect_exit 0 "$MIXME" train --env simple_spread --set reset_states=per_slot "${SMALL[@]}" \
      --seed 1 --out slot --quiet
    grep -q '^reset_states: per_slot$' slot/config.yaml || fail "per_slot not recorded"
    expect_exit 0 "$MIXME" train --env simple_spread "${SMALL[@]}" --seed 1 --out fresh --quiet
    if cmp -s <(cut -d, -f1-3,5- slot/metrics.csv) <(cut -d, -f1-3,5- fresh/metrics.csv); then
      fail "per_slot and per_episode runs should differ after iteration 0"
    fi
    # Iteration 0 draws the same states either way.
    [ "$(sed -n 2p slot/metrics.csv | cut -d, -f5)" = "$(sed -n 2p fresh/metrics.csv | cut -d, -f5)" ] ||
      fail "iteration 0 should be the same under per_slot and per_episode"
    ;;
  bad_inputs)
    expect_exit 2 "$MIXME" train --env simple_spread --set agents=1 --out x --quiet
    grep -q "agents" err.txt || fail "agents=1: $(cat err.txt)"
    expect_exit 2 "$MIXME" train --env simple_spread --set particles.actions=grid --out x --quiet
    grep -q "continuous, discrete" err.txt || fail "actions: $(cat err.txt)"
    expect_exit 2 "$MIXME" train --env hopper --set particles.actions=discrete --out x --quiet
    expect_exit 2 "$MIXME" train --env simple_spread --set partition=2x1 --out x --quiet
    expect_exit 2 "$MIXME" train --env simple_spread --method pga-mixme \
      --set particles.actions=discrete --out x --quiet
    grep -q "particles.actions: continuous" err.txt || fail "pga + discrete: $(cat err.txt)"
    ;;
  determinism)
    # The same seeded run at 1 and 2 threads: identical metrics (wall time aside) and archives.
    for t in 1 2; do
      expect_exit 0 "$MIXME" train --env simple_spread --set agents=6 --method mixme \
        "${SMALL[@]}" --set "threads=$t" --set particles.actions=discrete --seed 9 --out "t$t" --quiet
    done
    cmp -s <(cut -d, -f1-3,5- t1/metrics.csv) <(cut -d, -f1-3,5- t2/metrics.csv) ||
      fail "1 and 2 threads give different runs"
    ;;
  study)
    # A study plan over simple_spread (agents as the variant), its status and report.
    cat >plan.yaml <<'YAML'
name: spread-tiny
robots: [simple_spread]
methods: [single, naive, mixme]
seeds: [1]
variants:
  n3: {agents: 3}
  n6d: {agents: 6, particles.actions: discrete}
set: {policy.hidden: [8], archive.cells: 32, archive.cvt_samples: 2000, threads: 1}
budget:
  simple_spread: {iterations: 2, batch_size: 16, episode_length: 25}
generalisation: null
YAML
    expect_exit 0 "$MIXME" study run --plan plan.yaml --results res
    expect_exit 0 "$MIXME" study status --plan plan.yaml --results res
    grep -q '6 of 6 units recorded' out.txt || fail "study status: $(cat out.txt)"
    # The gradient methods in a plan.
    cat >plan-pga.yaml <<'YAML'
name: spread-tiny-pga
robots: [simple_spread]
methods: [pga-single, pga-mixme]
seeds: [1]
variants:
  n3: {agents: 3}
set: {policy.hidden: [8], archive.cells: 32, archive.cvt_samples: 2000, threads: 1,
      td3.buffer: 2000, td3.hidden: 16, td3.critic_steps: 4, td3.batch: 32, pg.steps: 2,
      pg.batch: 32}
budget:
  simple_spread: {iterations: 2, batch_size: 16, episode_length: 25}
generalisation: null
YAML
    expect_exit 0 "$MIXME" study run --plan plan-pga.yaml --results res-pga
    expect_exit 0 "$MIXME" study status --plan plan-pga.yaml --results res-pga
    grep -q '2 of 2 units recorded' out.txt || fail "pga study status: $(cat out.txt)"
    ;;
  bench)
    expect_exit 0 "$MIXME" bench --robot simple_spread --agents 3 --seconds 0.05 --rounds 1 \
      --threads 2
    grep -q 'simple_spread' out.txt || fail "bench printed no simple_spread row"
    ;;
  *) fail "unknown case" ;;
esac
