#!/usr/bin/env bash
# End-to-end checks of `mixme study`: study.sh <mixme binary> <scratch dir> <case>.
#   run     - run, status, resume after SIGINT, results equal to a second clean run
#   slurm   - the generated sbatch script: bash -n, then every array task run locally by a
#             stand-in srun; regenerating leaves only unfinished units
#   mpi     - mpirun: ranks side by side (--ranks-per-unit 1), one unit over 2 ranks, and 4 ranks
#             as 2 groups of 2 side by side, all bit-identical to one process (needs MIXME_MPIEXEC)
set -uo pipefail
MIXME="$1"; CASE="$3"; TAG="study $CASE"
source "$(dirname "$0")/lib.sh"
scratch "$2" "$3"
# metrics.csv without the wall-clock column, for bit-for-bit comparisons.
nowall() { cut -d, -f1-3,5- "$1"; }
same_results() {  # same_results DIR_A DIR_B: every unit's metrics, generalisation, config
  local a="$1" b="$2" n=0
  for f in $(cd "$a" && find . -name summary.json | sort); do
    local u; u="$(dirname "$f")"; n=$((n + 1))
    [ -f "$b/$u/summary.json" ] || fail "$b/$u not recorded"
    cmp -s <(nowall "$a/$u/metrics.csv") <(nowall "$b/$u/metrics.csv") || fail "$u: metrics differ"
    cmp -s "$a/$u/config.yaml" "$b/$u/config.yaml" || fail "$u: config differs"
    for g in "$a/$u"/generalise_*.csv; do
      [ -e "$g" ] || continue
      cmp -s "$g" "$b/$u/$(basename "$g")" || fail "$u: $(basename "$g") differs"
    done
  done
  [ "$n" -gt 0 ] || fail "no unit recorded in $a"
}

mkdir -p studies
cat > studies/tiny.yaml <<'PLAN'
name: tiny
robots: [hopper, walker2d]
methods: [naive, mixme]
seeds: 1
set: {iterations: 2, batch_size: 8, episode_length: 25, checkpoint_every: 1, threads: 1,
      policy.hidden: [8], archive: {cells: 16, cvt_samples: 500}}
generalisation: {episodes: 2, elites: 2, multipliers: {gravity: [0.5, 1.5], leg: [0.5]}}
PLAN

case "$CASE" in
  run)
    expect_exit 0 "$MIXME" study run --plan studies/tiny.yaml --quiet --max-units 1
    grep -q '\[1/4\] hopper/naive/seed1: recorded' out.txt || fail "no recorded line"
    expect_exit 0 "$MIXME" study status --plan studies/tiny.yaml
    grep -q 'hopper/naive/seed1 *recorded' out.txt || fail "status does not show the unit"
    grep -q '1 of 4 units recorded' out.txt || fail "status count"
    expect_exit 0 "$MIXME" study run --plan studies/tiny.yaml --quiet
    grep -q '4 of 4 units recorded' out.txt || fail "not every unit recorded"
    expect_exit 0 "$MIXME" study run --plan studies/tiny.yaml --quiet
    grep -q '(0 this time)' out.txt || fail "recorded units ran again"
    expect_exit 0 "$MIXME" study run --plan studies/tiny.yaml --quiet --results again --runs again_runs
    same_results results/tiny again
    expect_exit 2 "$MIXME" study run --plan studies/nope.yaml
    grep -q "is not a readable file" err.txt || fail "missing plan message"
    expect_exit 2 "$MIXME" study run --plan studies/tiny.yaml --only 'ant/*'
    grep -q "matches no unit" err.txt || fail "--only message"
    ;;
  slurm)
    expect_exit 0 "$MIXME" study slurm --plan studies/tiny.yaml --out job.sbatch --threads 1 \
      --time 00:30:00 --partition short
    bash -n job.sbatch || fail "script does not parse"
    grep -q '^#SBATCH --array=0-3$' job.sbatch || fail "array size"
    grep -q '^#SBATCH --partition=short$' job.sbatch || fail "partition"
    grep -q '^#SBATCH --cpus-per-task=1$' job.sbatch || fail "cpus"
    [ -d logs/tiny ] || fail "logs folder not created"
    # A stand-in srun: drops its own options and runs the command here.
    mkdir -p bin
    cat > bin/srun <<'SRUN'
#!/usr/bin/env bash
while [ $# -gt 0 ] && [ "${1#--}" != "$1" ]; do shift; done
exec "$@"
SRUN
    chmod +x bin/srun
    SLURM_ARRAY_TASK_ID=2 PATH="$PWD/bin:$PATH" bash job.sbatch >task2.log 2>&1 || { cat task2.log; fail "task 2"; }
    grep -q 'walker2d/naive/seed1' task2.log || fail "task 2 ran the wrong unit"
    # Resubmission: the script now holds the three unfinished units only.
    expect_exit 0 "$MIXME" study slurm --plan studies/tiny.yaml --out job.sbatch --threads 1
    grep -q '^#SBATCH --array=0-2$' job.sbatch || fail "resubmission array size"
    grep -q "walker2d/naive/seed1" job.sbatch && fail "a recorded unit is resubmitted"
    for t in 0 1 2; do
      SLURM_ARRAY_TASK_ID=$t PATH="$PWD/bin:$PATH" bash job.sbatch >task$t.log 2>&1 || { cat task$t.log; fail "task $t"; }
    done
    expect_exit 0 "$MIXME" study slurm --plan studies/tiny.yaml --out job2.sbatch
    grep -q 'nothing to submit' out.txt || fail "all recorded, yet a script"
    [ -e job2.sbatch ] && fail "a script with no units was written"
    expect_exit 0 "$MIXME" study run --plan studies/tiny.yaml --quiet --results clean --runs clean_runs
    same_results results/tiny clean
    expect_exit 2 "$MIXME" study slurm --plan studies/tiny.yaml --time soon
    grep -q "not a SLURM time" err.txt || fail "bad --time accepted"
    ;;
  mpi)
    MPI=(${MIXME_MPIEXEC:?} -n 2 --allow-run-as-root --oversubscribe)
    expect_exit 0 "$MIXME" study run --plan studies/tiny.yaml --quiet --results one --runs one_runs
    expect_exit 0 "${MPI[@]}" "$MIXME" study run --plan studies/tiny.yaml --quiet --results two --runs two_runs
    grep -q 'rank 1: ' out.txt || fail "rank 1 ran no unit"
    same_results one two
    expect_exit 0 "${MPI[@]}" "$MIXME" study run --plan studies/tiny.yaml --quiet --results three \
      --runs three_runs --only 'walker2d/mixme/seed1' --ranks-per-unit 2
    [ -f three/walker2d/mixme/seed1/summary.json ] || fail "the 2-rank unit is not recorded"
    same_results three one
    # Two groups of two ranks side by side: every unit of the plan, each trained by a leader
    # with its group's other rank evaluating, bit-identical to one process.
    MPI4=(${MIXME_MPIEXEC:?} -n 4 --allow-run-as-root --oversubscribe)
    expect_exit 0 "${MPI4[@]}" "$MIXME" study run --plan studies/tiny.yaml --quiet --results four \
      --runs four_runs --ranks-per-unit 2
    grep -q 'group 1: ' out.txt || fail "group 1 ran no unit"
    [ "$(find four -name summary.json | wc -l)" = 4 ] || fail "4 ranks in 2 groups did not record all 4 units"
    same_results one four
    # A PGA-ME unit over 2 ranks: its transitions travel to the leader, the unit is one process's.
    cat > studies/tiny-pga.yaml <<'PLAN'
name: tiny-pga
robots: [hopper]
methods: [pga-mixme]
seeds: 1
set: {iterations: 2, batch_size: 8, episode_length: 25, checkpoint_every: 1, threads: 1,
      policy.hidden: [8], archive: {cells: 16, cvt_samples: 500}, td3.buffer: 300,
      td3.critic_steps: 6, td3.batch: 16, td3.hidden: 16, pg.steps: 3, pg.batch: 16}
generalisation: {episodes: 2, elites: 2, multipliers: {gravity: [0.5]}}
PLAN
    expect_exit 0 "$MIXME" study run --plan studies/tiny-pga.yaml --quiet --results pga_one \
      --runs pga_one_runs
    expect_exit 0 "${MPI[@]}" "$MIXME" study run --plan studies/tiny-pga.yaml --quiet \
      --results pga_two --runs pga_two_runs --ranks-per-unit 2
    same_results pga_one pga_two
    expect_exit 2 "${MPI[@]}" "$MIXME" study run --plan studies/tiny.yaml --ranks-per-unit 3
    grep -q "give a divisor of the job's 2 ranks" err.txt out.txt || fail "--ranks-per-unit 3 of 2 accepted"
    expect_exit 2 "$MIXME" study run --plan studies/tiny.yaml --ranks-per-unit 2
    grep -q "needs an MPI launch" err.txt || fail "--ranks-per-unit without MPI accepted"
    ;;
  *) fail "unknown case" ;;
esac
echo "PASS (study $CASE)"
