#!/usr/bin/env bash
# Builds, then runs the test suite with ctest. MIXME_LONG_TESTS=1 adds the long checks (label
# "long": whole golden runs under the narrower SIMD copies, the installed-package consumer, every
# robot x partition x method end to end); CI sets it.
#   scripts/test.sh [ctest args]             Release build in build/ (or $MIXME_BUILD_DIR), all tests
#   scripts/test.sh --sanitize [ctest args]  ASan + UBSan build in build-asan/, all tests
#   scripts/test.sh --tsan [ctest args]      TSan build in build-tsan/ without MPI: the rollout
#                                            tests (the evaluator's thread pool, label "rollout")
# The sanitized builds use $MIXME_SANITIZE_BUILD_DIR if set; a sanitizer report fails the test.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
MODE=release
case "${1:-}" in
  --sanitize) MODE=asan; shift ;;
  --tsan) MODE=tsan; shift ;;
esac
JOBS="$(nproc)"
if [ "$MODE" = release ]; then
  BUILD="${MIXME_BUILD_DIR:-$ROOT/build}"
  "$ROOT/scripts/build.sh"
  cd "$BUILD"
  LONG=(-LE long)
  [ "${MIXME_LONG_TESTS:-0}" = 1 ] && LONG=()
  exec ctest --output-on-failure -j"$JOBS" --timeout 600 "${LONG[@]}" "$@"
fi

"$ROOT/scripts/install-deps.sh"
if [ "$MODE" = asan ]; then
  BUILD="${MIXME_SANITIZE_BUILD_DIR:-$ROOT/build-asan}"
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMIXME_SANITIZE=address,undefined \
    -DMIXME_BUILD_BENCH=OFF >/dev/null
  cmake --build "$BUILD" -j"$JOBS"
  # Leaks are checked except in the MPI jobs (Open MPI keeps its allocations until exit).
  # allocator_may_return_null: a huge malloc (e.g. HDF5 on a damaged checkpoint, replayed by
  # FuzzRegression) returns NULL as in a release build instead of aborting.
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}"
  export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$ROOT/scripts/lsan.supp:print_suppressions=0}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
  cd "$BUILD"
  exec ctest --output-on-failure -j"$JOBS" --timeout 1800 "$@"
fi

BUILD="${MIXME_SANITIZE_BUILD_DIR:-$ROOT/build-tsan}"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMIXME_SANITIZE=thread \
  -DMIXME_WITH_MPI=OFF -DMIXME_BUILD_BENCH=OFF >/dev/null
cmake --build "$BUILD" -j"$JOBS" --target mixme_rollout_tests
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$ROOT/scripts/tsan.supp}"
cd "$BUILD"
# The CLI bench test needs the mixme binary, which this build does not make.
exec ctest --output-on-failure -j"$JOBS" --timeout 1800 -L rollout -E bench_command "$@"
