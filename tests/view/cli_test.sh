#!/usr/bin/env bash
# `mixme view` and `mixme study view` on bad input: exit 2 with a message naming the problem,
# nothing written; --force overwrites. Usage: cli_test.sh MIXME
set -uo pipefail
MIXME="$1"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/mixme_view_cli_XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
cd "$WORK"
fail() { echo "FAIL: $*" >&2; exit 1; }
expect() {  # expect EXIT PATTERN command...: the exit code, and PATTERN in its stderr
  local want="$1" pattern="$2"; shift 2
  "$@" >out.txt 2>err.txt; local got=$?
  [ "$got" = "$want" ] || { cat out.txt err.txt >&2; fail "'$*' exited $got, expected $want"; }
  [ -z "$pattern" ] || grep -q -- "$pattern" err.txt || { cat err.txt >&2; fail "'$*': no '$pattern'"; }
}
"$MIXME" train --env hopper --method naive --seed 3 --out run --set iterations=1 --set batch_size=16 \
  --set episode_length=20 --set archive.cells=16 --set archive.cvt_samples=500 \
  --set 'policy.hidden=[8]' --set threads=1 >/dev/null 2>&1 || fail "training"
"$MIXME" train --task sphere --seed 1 --out sphere --set iterations=1 >/dev/null 2>&1 || fail "sphere"

expect 0 "" "$MIXME" view --run run --out page.html --replays 2
grep -q "wrote page.html: .* 2 replays" out.txt || fail "no size line: $(cat out.txt)"
expect 2 "exists" "$MIXME" view --run run --out page.html
expect 0 "" "$MIXME" view --run run --out page.html --force --replays 1
expect 2 "benchmark task 'sphere'" "$MIXME" view --run sphere --out sphere.html
[ ! -e sphere.html ] || fail "a page was written for a benchmark run"
expect 2 "outside the archive" "$MIXME" view --run run --out bad.html --cells 16
expect 2 "" "$MIXME" view --run nowhere --out bad.html
expect 2 "" "$MIXME" view --run run --out bad.html --replays 0
[ ! -e bad.html ] || fail "a page was written on bad input"
expect 2 "" "$MIXME" study view --plan missing.yaml --out study.html
[ ! -e study.html ] || fail "a study page was written for a missing plan"
echo PASS
