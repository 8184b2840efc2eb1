#!/usr/bin/env bash
# End-to-end checks of the mixme command: e2e.sh <mixme binary> <source dir> <scratch dir> <case>.
set -uo pipefail
MIXME="$1"; SRC="$2"; CASE="$4"; TAG="$CASE"
source "$(dirname "$0")/lib.sh"
scratch "$3" "$4"

case "$CASE" in
  every_robot)
    # Every robot and partition `mixme envs` lists, every method: two iterations from the CLI
    # and the same from a config file (the memory check once built its own task and refused
    # many-agent partitions; issue 24).
    expect_exit 0 "$MIXME" envs
    # Table rows (robot, partition) and the footer's partition lists of the fixed robots.
    awk 'NR > 1 && NF > 5 && $1 ~ /^[a-z0-9_]+$/ && $2 != "partitions:" {print $1, $2}' out.txt >pairs.txt
    grep -E '^[a-z0-9_]+ partitions: ' out.txt | grep -v ' any ' |
      while IFS= read -r line; do
        robot="${line%% partitions:*}"; list="${line#*partitions: }"
        for p in ${list//,/ }; do echo "$robot $p"; done
      done >>pairs.txt
    sort -u pairs.txt -o pairs.txt
    [ "$(lines pairs.txt)" -ge 15 ] || fail "too few robot/partition pairs: $(cat pairs.txt)"
    n=0
    while read -r robot partition; do
      for method in single naive mixme; do
        tag="${robot}_${partition//|/-}_${method}"
        set_args=(--set "partition=$partition" --set iterations=2 --set batch_size=4
                  --set episode_length=5 --set policy.hidden=4 --set archive.cells=8
                  --set archive.cvt_samples=100 --set threads=1)
        "$MIXME" train --env "$robot" --method "$method" "${set_args[@]}" --seed 1 \
          --out "cli_$tag" --quiet >out.txt 2>err.txt ||
          { cat err.txt >&2; fail "CLI: $robot $partition $method: $(cat err.txt)"; }
        cat >"$tag.yaml" <<YAML
env: $robot
method: $method
partition: "$partition"
iterations: 2
batch_size: 4
episode_length: 5
policy: {hidden: [4]}
archive: {cells: 8, cvt_samples: 100}
threads: 1
YAML
        "$MIXME" train --config "$tag.yaml" --seed 1 --out "cfg_$tag" --quiet >out.txt 2>err.txt ||
          { cat err.txt >&2; fail "config: $robot $partition $method: $(cat err.txt)"; }
        # Both routes give the same run (wall time aside).
        cmp -s <(cut -d, -f1-3,5- "cli_$tag/metrics.csv") <(cut -d, -f1-3,5- "cfg_$tag/metrics.csv") ||
          fail "$robot $partition $method: CLI and config runs differ"
        rm -rf "cli_$tag" "cfg_$tag"
        n=$((n + 1))
      done
    done <pairs.txt
    echo "trained $n robot/partition/method combinations twice"
    ;;
  reset_states)
    # The paper's protocol: recorded in config.yaml, resumable bit for bit; a bad value is
    # refused with the choices, and a benchmark refuses it.
    common=(--env hopper --method mixme --set reset_states=per_slot --set batch_size=8
            --set episode_length=30 --set policy.hidden=8 --set archive.cells=16
            --set archive.cvt_samples=400 --set threads=2 --seed 3)
    expect_exit 0 "$MIXME" train "${common[@]}" --set iterations=4 --out whole --quiet
    grep -q '^reset_states: per_slot' whole/config.yaml || fail "config.yaml lacks reset_states"
    expect_exit 0 "$MIXME" train "${common[@]}" --set iterations=2 --out part --quiet
    expect_exit 0 "$MIXME" train --resume part --set iterations=4 --quiet
    cmp -s <(cut -d, -f1-3,5- whole/metrics.csv) <(cut -d, -f1-3,5- part/metrics.csv) ||
      fail "per_slot: resumed run differs from the uninterrupted one"
    expect_exit 0 "$MIXME" train "${common[@]}" --set iterations=4 --set reset_states=per_episode \
      --out fresh --quiet
    ! cmp -s <(cut -d, -f1-3,5- whole/metrics.csv) <(cut -d, -f1-3,5- fresh/metrics.csv) ||
      fail "per_slot and per_episode gave the same run"
    expect_exit 2 "$MIXME" train --env hopper --set reset_states=sometimes --out bad
    grep -q "per_episode, per_slot" err.txt || fail "bad reset_states: $(cat err.txt)"
    expect_exit 2 "$MIXME" train --task sphere --set reset_states=per_slot --out bad
    grep -q "robots (env) only" err.txt || fail "benchmark reset_states: $(cat err.txt)"
    ;;
  correct)
    # Corrected metrics: a deterministic benchmark corrects to itself; a robot run writes
    # corrected.json with archived >= corrected max fitness reported side by side.
    expect_exit 0 "$MIXME" train --task sphere --set iterations=3 --set batch_size=16 --out s --quiet
    expect_exit 0 "$MIXME" correct --run s --episodes 3
    python3 - s <<'PY' || fail "sphere did not correct to itself"
import json, sys
c = json.load(open(sys.argv[1] + "/corrected.json"))
rows = {l.split(",")[0]: l.rstrip().split(",") for l in open(sys.argv[1] + "/metrics.csv")}
head = rows["iteration"]; last = list(rows.values())[-1]
m = dict(zip(head, last))
for k in ("qd_score", "coverage", "max_fitness"):
    assert abs(c[k] - float(m[k])) <= 1e-9 * max(1.0, abs(c[k])), (k, c[k], m[k])
assert c["num_elites"] == c["archived_elites"] == int(m["num_elites"])
PY
    expect_exit 0 "$MIXME" train --env hopper --set iterations=3 --set batch_size=16 \
      --set episode_length=40 --set policy.hidden=8 --set archive.cells=32 \
      --set archive.cvt_samples=400 --set threads=2 --out h --quiet
    expect_exit 0 "$MIXME" correct --run h --episodes 4 --max-step-share 100
    grep -q 'corrected' out.txt || fail "no table printed"
    python3 -c "import json; c = json.load(open('h/corrected.json')); assert c['episodes'] == 4 and 0 < c['num_elites'] <= c['archived_elites'], c" ||
      fail "corrected.json: $(cat h/corrected.json)"
    # A small step share lowers K to what it affords (at least 1).
    expect_exit 0 "$MIXME" correct --run h --episodes 8 --max-step-share 0.001 --out low.json
    python3 -c "import json; c = json.load(open('low.json')); assert c['episodes'] == 1 and c['max_episodes'] == 8, c" ||
      fail "max-step-share: $(cat low.json)"
    expect_exit 2 "$MIXME" correct --run h --episodes 0
    ;;
  train_sphere)
    expect_exit 0 "$MIXME" train --task sphere --set iterations=6 --set batch_size=32 \
      --set checkpoint_every=2 --seed 1 --out run --quiet
    header="$(grep -m1 '^iteration,evaluations' "$SRC/docs/FORMATS.md")"
    [ "$(head -1 run/metrics.csv)" = "$header" ] || fail "metrics.csv header differs from docs/FORMATS.md"
    [ "$(lines run/metrics.csv)" = 8 ] || fail "expected header + 7 rows (iterations 0..6)"
    [ "$(cat run/status)" = finished ] || fail "status is not finished"
    for f in config.yaml checkpoint.h5 log.txt; do [ -s "run/$f" ] || fail "run/$f missing"; done
    grep -q '^task: sphere' run/config.yaml || fail "config.yaml lacks the task"
    grep -q 'qd_score' out.txt || fail "no summary printed"
    ;;
  paper_example)
    # The README's example, verbatim apart from the folder.
    expect_exit 0 "$MIXME" train --task sphere --set iterations=10000 --set batch_size=555 \
      --set mix.isoline=1 --set mix.mutation=0 --set iso_sigma=0.1 --set line_sigma=0.2 \
      --seed 1 --out runs/sphere --quiet
    [ "$(lines runs/sphere/metrics.csv)" = 10002 ] || fail "expected 10001 rows"
    tail -1 runs/sphere/metrics.csv | grep -q '^10000,5550555,0,' || fail "last row: $(tail -1 runs/sphere/metrics.csv)"
    ;;
  no_clobber)
    mkdir run && echo precious >run/notes.txt
    expect_exit 2 "$MIXME" train --task sphere --set iterations=2 --out run --quiet
    grep -q 'mixme: error: .*--resume' err.txt || fail "message does not point to --resume: $(cat err.txt)"
    [ "$(cat run/notes.txt)" = precious ] || fail "notes.txt changed"
    [ "$(ls run)" = notes.txt ] || fail "files were added to the folder"
    ;;
  unknown_env)
    expect_exit 2 "$MIXME" train --env spider --out run
    for r in ant halfcheetah hopper walker2d humanoid; do
      grep -q "$r" err.txt || fail "error does not list $r: $(cat err.txt)"
    done
    [ ! -e run ] || fail "a run folder was created for a bad config"
    expect_exit 2 "$MIXME" train --task sphere --set batchsize=3 --out run
    grep -q "unknown config key 'batchsize'.*batch_size" err.txt || fail "unknown key: $(cat err.txt)"
    expect_exit 2 "$MIXME" train --task sphere --method greedy --out run
    grep -q "single, naive, mixme" err.txt || fail "unknown method: $(cat err.txt)"
    ;;
  envs)
    expect_exit 0 "$MIXME" envs
    for r in ant halfcheetah hopper walker2d humanoid; do
      grep -q "$r" out.txt || fail "envs does not show $r"
    done
    ;;
  resume)
    expect_exit 0 "$MIXME" train --task rastrigin --set iterations=3 --set batch_size=16 --out run --quiet
    expect_exit 2 "$MIXME" train --resume run --set batch_size=4
    grep -q "batch_size" err.txt || fail "resume error does not name the key"
    expect_exit 0 "$MIXME" train --resume run --set iterations=6 --quiet
    [ "$(lines run/metrics.csv)" = 8 ] || fail "expected header + 7 rows after resume"
    grep -q '^iterations: 6' run/config.yaml || fail "config.yaml not updated to 6 iterations"
    # A truncated checkpoint: a clear error, nothing changed.
    cp run/metrics.csv before.csv
    truncate -s 100 run/checkpoint.h5
    expect_exit 2 "$MIXME" train --resume run --set iterations=9
    grep -q "checkpoint" err.txt || fail "truncated checkpoint: $(cat err.txt)"
    cmp -s before.csv run/metrics.csv || fail "metrics.csv changed"
    ;;
  interrupt)
    "$MIXME" train --task sphere --set iterations=1000000 --set batch_size=64 --out run \
      --quiet >out.txt 2>err.txt &
    pid=$!
    for _ in $(seq 200); do
      [ -f run/metrics.csv ] && [ "$(lines run/metrics.csv)" -ge 3 ] && break
      sleep 0.05
    done
    kill -INT "$pid"; wait "$pid"; code=$?
    [ "$code" = 130 ] || fail "SIGINT exit code $code, expected 130"
    [ "$(cat run/status)" = interrupted ] || fail "status: $(cat run/status)"
    grep -q -- "--resume" err.txt || fail "no resume hint"
    expect_exit 0 "$MIXME" train --resume run --set iterations=3 --quiet
    ;;
  eval)
    expect_exit 0 "$MIXME" train --task arm --set iterations=3 --set batch_size=32 --out run --quiet
    expect_exit 0 "$MIXME" eval --run run --best --episodes 3 --csv best.csv
    grep -q 'median' out.txt || fail "eval prints no statistics"
    [ "$(lines best.csv)" = 2 ] || fail "eval csv rows"
    expect_exit 2 "$MIXME" eval --run nowhere
    ;;
  robot)
    expect_exit 0 "$MIXME" train --env hopper --method mixme --set iterations=2 --set batch_size=8 \
      --set episode_length=20 --set policy.hidden=8 --set archive.cells=16 \
      --set archive.cvt_samples=400 --set threads=2 --out run --quiet
    expect_exit 0 "$MIXME" eval --run run --all --episodes 2
    # Re-evaluation under another integrator: the same elites, other returns; a bad name is
    # refused with the valid choices.
    expect_exit 0 "$MIXME" eval --run run --best --episodes 2 --csv rk4.csv
    expect_exit 0 "$MIXME" eval --run run --best --episodes 2 --integrator euler --csv euler.csv
    grep -q 'integrator euler' out.txt || fail "eval --integrator not reported"
    cmp -s <(cut -d, -f1-2 rk4.csv) <(cut -d, -f1-2 euler.csv) || fail "--integrator changed the elite"
    ! cmp -s rk4.csv euler.csv || fail "--integrator euler gave the RK4 returns"
    expect_exit 2 "$MIXME" eval --run run --integrator leapfrog
    grep -q "euler" err.txt || fail "bad --integrator does not list the choices: $(cat err.txt)"
    expect_exit 0 "$MIXME" generalise --run run --perturbation gravity --multipliers 0.5,1 \
      --episodes 2 --out gen.csv
    [ "$(lines gen.csv)" = 3 ] || fail "generalise csv: $(cat gen.csv)"
    head -1 gen.csv | grep -q '^perturbation,multiplier,max_median_fitness,best_cell' || fail "header"
    expect_exit 0 "$MIXME" generalise --run run --perturbation leg --multipliers 0 --episodes 1
    [ -s run/generalise_leg.csv ] || fail "default generalise output missing"
    ;;
  pga)
    # The three PGA-ME methods on hopper with a tiny critic: train from the CLI, from a config
    # file, a resume, eval; a bad pga key is refused with its range.
    tiny=(--set iterations=2 --set batch_size=8 --set episode_length=20 --set policy.hidden=8
          --set archive.cells=16 --set archive.cvt_samples=400 --set threads=2
          --set td3.critic_steps=4 --set td3.hidden=16 --set td3.batch=16 --set td3.buffer=500
          --set pg.steps=2 --set pg.batch=16)
    for method in pga-single pga-naive pga-mixme; do
      expect_exit 0 "$MIXME" train --env hopper --method "$method" "${tiny[@]}" --out "run_$method" --quiet
      [ "$(lines "run_$method/metrics.csv")" = 4 ] || fail "$method: metrics rows: $(cat "run_$method/metrics.csv")"
      head -1 "run_$method/metrics.csv" | grep -q 'emitted_pg' || fail "$method: no emitted_pg column"
      grep -q "method: $method" "run_$method/config.yaml" || fail "$method: config.yaml"
      grep -q 'td3.critic_steps: 4\|critic_steps: 4' "run_$method/config.yaml" || fail "$method: td3 keys not in config.yaml"
    done
    printf 'env: hopper\nmethod: pga-naive\npg:\n  steps: 2\n  batch: 16\n  agents: 1\ntd3:\n  critic_steps: 4\n  hidden: 16\n  batch: 16\n  buffer: 500\n' >pga.yaml
    expect_exit 0 "$MIXME" train --config pga.yaml --set iterations=1 --set batch_size=8 \
      --set episode_length=20 --set policy.hidden=8 --set archive.cells=16 \
      --set archive.cvt_samples=400 --set threads=1 --out run_file --quiet
    expect_exit 0 "$MIXME" train --resume run_file --set iterations=2 --quiet
    [ "$(lines run_file/metrics.csv)" = 4 ] || fail "resumed pga run: $(cat run_file/metrics.csv)"
    expect_exit 0 "$MIXME" eval --run run_pga-mixme --best --episodes 1
    expect_exit 2 "$MIXME" train --env hopper --method pga-mixme --set td3.tau=2 --out bad --quiet
    grep -q 'td3.tau' err.txt || fail "bad td3.tau not named: $(cat err.txt)"
    expect_exit 2 "$MIXME" train --task sphere --method pga-naive --out bad2 --quiet
    grep -q 'mix.pg' err.txt || fail "pga on a benchmark not refused clearly: $(cat err.txt)"
    ;;
  omni)
    # Ant omni (QDax's ant_omni): final x-y descriptor, reward without the forward term.
    expect_exit 0 "$MIXME" train --env ant --method mixme --set descriptor=final_xy \
      --set reward=omni --set iterations=2 --set batch_size=8 --set episode_length=20 \
      --set policy.hidden=8 --set archive.cells=16 --set archive.cvt_samples=400 --set threads=2 \
      --out run --quiet
    grep -q '^descriptor: final_xy' run/config.yaml || fail "descriptor not recorded"
    grep -q '^reward: omni' run/config.yaml || fail "reward not recorded"
    grep -q 'low: \[-30.0, -30.0\]' run/config.yaml || fail "archive bounds not [-30, 30]"
    expect_exit 0 "$MIXME" eval --run run --best --episodes 2
    grep -q 'env ant' out.txt || fail "eval output: $(cat out.txt)"
    expect_exit 0 "$MIXME" envs
    grep -q 'final_xy' out.txt || fail "envs does not list final_xy"
    # render: the best elite's episode through the library (skipped in a build without OSMesa).
    "$MIXME" render --run run --frames-dir frames --length 4 --width 32 --height 24 >out.txt 2>err.txt
    if ! grep -q 'built without offscreen rendering' err.txt; then
      grep -q '^ant mixme cell [0-9]* (archived fitness' out.txt || fail "render: $(cat out.txt err.txt)"
      [ "$(ls frames | wc -l)" -ge 2 ] || fail "render frames: $(ls frames)"
      expect_exit 2 "$MIXME" render --run run --frames-dir f2 --cell 100000
      grep -q 'holds no elite' err.txt || fail "render bad cell: $(cat err.txt)"
      expect_exit 2 "$MIXME" render --run nowhere --frames-dir f2
    fi
    expect_exit 2 "$MIXME" train --env ant --set descriptor=feet --out bad
    grep -q 'feet_contact, final_xy' err.txt || fail "descriptor choices: $(cat err.txt)"
    expect_exit 2 "$MIXME" train --env ant --set reward=fast --out bad
    grep -q 'forward, omni' err.txt || fail "reward choices: $(cat err.txt)"
    expect_exit 2 "$MIXME" train --env hopper --set descriptor=final_xy --out bad
    grep -q 'x-y plane' err.txt || fail "planar robot: $(cat err.txt)"
    expect_exit 2 "$MIXME" train --task sphere --set reward=omni --out bad
    grep -q 'robots (env) only' err.txt || fail "benchmark: $(cat err.txt)"
    [ ! -e bad ] || fail "a refused run left a folder"
    ;;
  sweep)
    expect_exit 0 "$MIXME" sweep --task sphere --set iterations=2 --set batch_size=16 \
      --grid iso_sigma=0.01,0.1 --grid eta=8,128 --seeds 2 --out sw
    [ "$(lines sw/sweep.csv)" = 5 ] || fail "sweep.csv: $(cat sw/sweep.csv)"
    head -1 sw/sweep.csv | grep -q '^rank,iso_sigma,eta,mean_qd_score' || fail "sweep header"
    [ -f sw/iso_sigma_0.1-eta_128/seed_2/checkpoint.h5 ] || fail "run folder layout"
    # Running it again reuses the finished runs.
    expect_exit 0 "$MIXME" sweep --task sphere --set iterations=2 --set batch_size=16 \
      --grid iso_sigma=0.01,0.1 --grid eta=8,128 --seeds 2 --out sw
    ;;
  seeds)
    expect_exit 0 "$MIXME" train --task sphere --set iterations=2 --set batch_size=16 --seeds 1,5 \
      --out multi --quiet
    [ -f multi/seed_1/metrics.csv ] && [ -f multi/seed_5/metrics.csv ] || fail "seed folders"
    grep -q '^seed: 5' multi/seed_5/config.yaml || fail "seed not applied"
    ;;
  mpi_train)
    # 2 ranks (MIXME_MPIEXEC) give the same run as one process; only rank 0 writes.
    args=(train --env walker2d --method mixme --set iterations=3 --set batch_size=12
          --set episode_length=30 --set policy.hidden=8 --set archive.cells=32
          --set archive.cvt_samples=800 --set threads=1 --seed 4 --quiet)
    expect_exit 0 "$MIXME" "${args[@]}" --out one
    expect_exit 0 $MIXME_MPIEXEC -n 2 --allow-run-as-root --oversubscribe "$MIXME" "${args[@]}" --out two
    [ "$(cat two/status)" = finished ] || fail "mpi run status"
    cut -d, -f1-3,5- one/metrics.csv >one.csv; cut -d, -f1-3,5- two/metrics.csv >two.csv
    cmp -s one.csv two.csv || { diff one.csv two.csv >&2; fail "metrics differ between 1 and 2 ranks"; }
    expect_exit 0 "$MIXME" eval --run one --all --episodes 1 --csv one_elites.csv
    expect_exit 0 "$MIXME" eval --run two --all --episodes 1 --csv two_elites.csv
    cmp -s one_elites.csv two_elites.csv || fail "archives differ between 1 and 2 ranks"
    # Resume under MPI continues the same run.
    expect_exit 0 $MIXME_MPIEXEC -n 2 --allow-run-as-root --oversubscribe "$MIXME" train --resume two \
      --set iterations=4 --quiet
    expect_exit 0 "$MIXME" train --resume one --set iterations=4 --quiet
    cut -d, -f1-3,5- one/metrics.csv >one.csv; cut -d, -f1-3,5- two/metrics.csv >two.csv
    cmp -s one.csv two.csv || fail "metrics differ after resume"
    # A PGA-ME method over 2 ranks: the run of one process (transitions travel to rank 0).
    pga=(train --env hopper --method pga-naive --set iterations=2 --set batch_size=4
         --set episode_length=5 --set policy.hidden=4 --set archive.cells=8
         --set archive.cvt_samples=100 --set threads=1 --seed 2 --quiet)
    expect_exit 0 "$MIXME" "${pga[@]}" --out pga_one
    expect_exit 0 $MIXME_MPIEXEC -n 2 --allow-run-as-root --oversubscribe "$MIXME" "${pga[@]}" --out pga_two
    cut -d, -f1-3,5- pga_one/metrics.csv >one.csv; cut -d, -f1-3,5- pga_two/metrics.csv >two.csv
    cmp -s one.csv two.csv || { diff one.csv two.csv >&2; fail "pga-naive differs between 1 and 2 ranks"; }
    ;;
  bad_inputs)
    # expect_error PATTERN cmd...: exit 2 with "mixme: error:" and PATTERN on stderr.
    expect_error() {
      local pattern="$1"; shift
      expect_exit 2 "$@"
      grep -q '^mixme: error: ' err.txt || fail "'$*': no 'mixme: error:' line: $(cat err.txt)"
      grep -q -- "$pattern" err.txt || fail "'$*': no '$pattern' in: $(cat err.txt)"
    }
    # Numbers are range-checked, never cut to 32 bits or wrapped (issue 26).
    expect_error "episode_length' = 4294967297 is out of range (valid: 1 .. 1000000)" \
      "$MIXME" train --env hopper --set episode_length=4294967297 --out r
    expect_error "episodes' = 4294967297 is out of range" \
      "$MIXME" train --env hopper --set episodes=4294967297 --out r
    expect_error "episode_length' = 2147483648 is out of range" \
      "$MIXME" train --env hopper --set episode_length=2147483648 --out r
    expect_error "iterations' = 18446744073709551615 is out of range" \
      "$MIXME" train --task sphere --set iterations=18446744073709551615 --out r
    expect_error "mix.mutation' = 1e+308 is out of range" \
      "$MIXME" train --task sphere --set mix.mutation=1e308 --set mix.isoline=1e308 --out r
    # Keys that do not apply are refused instead of recorded silently.
    expect_error "contact_forces' applies to env ant only" \
      "$MIXME" train --env hopper --set contact_forces=true --out r
    expect_error "dimension' applies to benchmark tasks only" \
      "$MIXME" train --env hopper --set dimension=5 --out r
    # Unbounded inputs are refused with their limit (issue 26).
    expect_error "at most 10000 seeds" "$MIXME" train --task sphere --seeds 1000000000 --out r
    expect_error "more than 16 MiB" "$MIXME" train --config /dev/zero --out r
    expect_exit 0 "$MIXME" train --task sphere --set iterations=1 --set batch_size=8 --out dirck --quiet
    cp -r dirck edited && sed -i 's/^seed: .*/seed: 77/' edited/config.yaml
    expect_error "config.yaml no longer matches" "$MIXME" eval --run edited
    rm dirck/checkpoint.h5 && mkdir dirck/checkpoint.h5
    expect_error "is a folder, not a checkpoint file" "$MIXME" eval --run dirck
    printf 'task: sphere\n---\niterations: 3\n' >two.yaml
    expect_error "more than one YAML document" "$MIXME" train --config two.yaml --out r
    [ ! -e r ] || fail "a refused config created the run folder"
    # Absurd policy sizes: refused with the figure before anything is allocated.
    expect_error "needs about" "$MIXME" train --env hopper --set policy.hidden=100000,100000 --out r
    expect_error "needs about" "$MIXME" train --env hopper --set policy.hidden=5000,5000 --out r
    expect_error "memory_limit = 1M" "$MIXME" train --env hopper --set memory_limit=1M --out r
    MIXME_MEMORY_LIMIT=1M expect_error "MIXME_MEMORY_LIMIT" "$MIXME" train --env hopper --out r
    [ ! -e r ] || fail "a refused run left a folder"
    # A report script's own message keeps one "mixme: error: " prefix.
    mkdir -p noplan/results/cpu-scale/hopper/single/seed1
    printf '{not json' >noplan/results/cpu-scale/hopper/single/seed1/summary.json
    expect_error "summary.json is not valid JSON" "$MIXME" study report \
      --plan "$SRC/studies/cpu-scale.yaml" --results noplan/results/cpu-scale --out noplan/R.md
    [ -s noplan/results/cpu-scale/units.json ] || fail "study report wrote no units.json"
    ! grep -q 'mixme: error: mixme: error' err.txt || fail "doubled prefix: $(cat err.txt)"
    # --config DIR, duplicate keys.
    mkdir cfgdir
    expect_error "is a folder" "$MIXME" train --config cfgdir --out r
    printf 'task: sphere\narchive: {type: cvt}\narchive.type: grid\n' >dup.yaml
    expect_error "given twice" "$MIXME" train --config dup.yaml --out r
    # Negative numbers never wrap.
    expect_error "got '-1'" "$MIXME" train --task sphere --seed -1 --out r
    expect_error "got '-1'" "$MIXME" envs --episode-length -1
    expect_error "got '-2'" "$MIXME" bench --threads -2
    expect_exit 0 "$MIXME" train --task arm --set iterations=2 --set batch_size=16 --out run --quiet
    for opt in "--seed -1" "--episodes -1" "--episodes 0" "--threads -1"; do
      expect_error "expects a whole number" "$MIXME" eval --run run $opt
      expect_error "expects a whole number" "$MIXME" generalise --run run --perturbation leg $opt
    done
    expect_error "expects a whole number" "$MIXME" eval --run run --cell -4
    for opt in "--length -3" "--fps -1" "--width 0" "--episode -1" "--cell -1"; do
      expect_error "expects a" "$MIXME" render --run run --out v.mp4 $opt
    done
    # Output files: a folder is refused without leaving DIR.tmp; an existing file needs --force.
    mkdir csvdir
    expect_error "is a folder" "$MIXME" eval --run run --csv csvdir
    [ ! -e csvdir.tmp ] || fail "eval left csvdir.tmp"
    expect_exit 0 "$MIXME" eval --run run --csv e.csv
    expect_error "already exists" "$MIXME" eval --run run --csv e.csv
    expect_exit 0 "$MIXME" eval --run run --csv e.csv --force
    ;;
  *) fail "unknown case" ;;
esac
echo "ok $CASE"
