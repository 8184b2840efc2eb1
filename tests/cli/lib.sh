# Shared by the end-to-end scripts of the mixme command (sourced by e2e.sh, particles.sh,
# study.sh after they set CASE and TAG, the name their failures carry).

# scratch ROOT NAME: cd into a fresh folder ROOT/NAME.XXXXXX (mktemp -d, so concurrent runs never
# share a file), removed when the script succeeds; the CVT cache lives inside it.
scratch() {
  mkdir -p "$1"; WORK="$(mktemp -d "$1/$2.XXXXXX")"; cd "$WORK" || exit 1
  export MIXME_CACHE_DIR="$WORK/cvt_cache"  # not the user's ~/.cache
  trap 'status=$?; cd /; [ "$status" = 0 ] && rm -rf "$WORK"' EXIT
}

fail() { echo "FAIL ($TAG): $*" >&2; exit 1; }
# expect_exit CODE cmd...: runs cmd, stdout -> out.txt, stderr -> err.txt, checks its exit code.
expect_exit() {
  local want="$1"; shift
  "$@" >out.txt 2>err.txt; local got=$?
  [ "$got" = "$want" ] || { cat out.txt err.txt >&2; fail "'$*' exited $got, expected $want"; }
}
lines() { wc -l <"$1" | tr -d ' '; }
