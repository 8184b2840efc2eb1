#!/usr/bin/env bash
# Fuzzes the readers that take user files with libFuzzer + ASan + UBSan (clang):
#   scripts/fuzz.sh [--time SECONDS] [--merge] [config|checkpoint|metrics ...]
# Builds build-fuzz/ (or $MIXME_FUZZ_BUILD_DIR) with -DMIXME_FUZZ=ON, then runs each fuzzer
# for SECONDS (default 180) on a scratch copy of fuzz/corpus/<reader>, in libFuzzer's fork mode
# (one worker; crashes, timeouts > 5 s and OOMs are recorded and fuzzing goes on for the whole
# budget). Inputs that failed land in <build>/fuzz/crashes/<reader>/ (crash-*, timeout-*,
# oom-*): once fixed, add each as fuzz/regressions/<reader>/<name>, which the test suite
# replays (FuzzRegression.*). --merge folds the inputs that add coverage into fuzz/corpus.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MIXME_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
SECONDS_EACH=180
MERGE=0
READERS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --time) SECONDS_EACH="$2"; shift 2 ;;
    --merge) MERGE=1; shift ;;
    config|checkpoint|metrics) READERS+=("$1"); shift ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "fuzz.sh: unknown argument '$1' (readers: config, checkpoint, metrics)" >&2; exit 2 ;;
  esac
done
[ ${#READERS[@]} -gt 0 ] || READERS=(config checkpoint metrics)

"$ROOT/scripts/install-deps.sh"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DMIXME_FUZZ=ON -DMIXME_BUILD_TESTS=OFF -DMIXME_BUILD_BENCH=OFF \
  -DMIXME_WITH_MPI=OFF -DMIXME_WITH_RENDER=OFF >/dev/null
targets=()
for r in "${READERS[@]}"; do targets+=("mixme_fuzz_$r"); done
cmake --build "$BUILD" -j"$(nproc)" --target "${targets[@]}"

# allocator_may_return_null: a huge malloc returns NULL as in a release build (HDF5 checks it)
# instead of aborting the process.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}"
# HDF5 leaks on some of its error paths (damaged files): not ours to fix.
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$ROOT/scripts/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
for r in "${READERS[@]}"; do
  work="$BUILD/fuzz/work/$r"; crashes="$BUILD/fuzz/crashes/$r"
  rm -rf "$work"; mkdir -p "$work" "$crashes"
  cp "$ROOT/fuzz/corpus/$r"/* "$work"/
  echo "== fuzzing $r for ${SECONDS_EACH}s (seeds: $(ls "$ROOT/fuzz/corpus/$r" | wc -l))"
  log="$BUILD/fuzz/$r.log"
  before="$(ls "$crashes" | wc -l)"
  (cd "$BUILD/fuzz" && "./mixme_fuzz_$r" "$work" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 \
      -ignore_ooms=1 -max_total_time="$SECONDS_EACH" -timeout=5 -rss_limit_mb=2048 \
      -max_len=65536 -artifact_prefix="$crashes/" >"$log" 2>&1) || true
  after="$(ls "$crashes" | wc -l)"
  # The last status line: executions, coverage, corpus, oom/timeout/crash counts.
  grep -E "^#[0-9]+: cov:" "$log" | tail -1 | sed 's/^/   /' || true
  echo "   corpus after: $(ls "$work" | wc -l) inputs; new failing inputs: $((after - before))" \
       "(in $crashes)"
  [ "$after" = "$before" ] || status=1
  if [ "$MERGE" = 1 ]; then
    merged="$BUILD/fuzz/merged/$r"; rm -rf "$merged"; mkdir -p "$merged"
    "$BUILD/fuzz/mixme_fuzz_$r" -merge=1 "$merged" "$ROOT/fuzz/corpus/$r" "$work" >/dev/null 2>&1
    rm -f "$ROOT/fuzz/corpus/$r"/*; cp "$merged"/* "$ROOT/fuzz/corpus/$r"/
    echo "   merged corpus: $(ls "$ROOT/fuzz/corpus/$r" | wc -l) inputs"
  fi
done
exit $status
