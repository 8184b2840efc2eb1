#!/usr/bin/env bash
# The linters, each with its checked-in configuration (docs/RELIABILITY.md, "Linters"):
#   flake8        (.flake8)        the Python: python/ tests/ examples/python/ scripts/ bench/
#   clang-format  (.clang-format)  every C++ file: src/ tests/ bench/ fuzz/ examples/ (a dry run)
#   clang-tidy    (.clang-tidy)    src/, with the build's compile_commands.json (headers of src/
#                                  through the translation units that include them)
# Usage: scripts/lint.sh [flake8|format|tidy ...]   (no argument: all three)
# The build folder is $MIXME_BUILD_DIR (default build/; scripts/build.sh configures it); clang-tidy
# runs $MIXME_LINT_JOBS files at a time (default: the CPU count). Exit status 1 if any linter
# reports a finding; each finding is printed as file:line: message.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BUILD="${MIXME_BUILD_DIR:-$ROOT/build}"
JOBS="${MIXME_LINT_JOBS:-$(nproc)}"
LINTERS=("$@")
[ ${#LINTERS[@]} -eq 0 ] && LINTERS=(flake8 format tidy)
for l in "${LINTERS[@]}"; do
  case "$l" in
    flake8|format|tidy) ;;
    *) echo "mixme: error: unknown linter '$l' (valid: flake8, format, tidy)" >&2; exit 2 ;;
  esac
done
"$ROOT/scripts/install-deps.sh"
failed=()

lint_flake8() {
  flake8 python tests examples/python scripts bench
}

lint_format() {
  find src tests bench fuzz examples \( -name '*.cc' -o -name '*.h' \) -print0 | sort -z |
    xargs -0 -P "$JOBS" -n 16 clang-format-14 --dry-run -Werror
}

lint_tidy() {
  if [ ! -f "$BUILD/compile_commands.json" ]; then
    echo "mixme: error: $BUILD/compile_commands.json not found (configure first:" \
      "./scripts/build.sh, or set MIXME_BUILD_DIR)" >&2
    return 1
  fi
  # .clang-tidy sets WarningsAsErrors, so a finding fails its file and so the run.
  local log rc=0
  log="$(mktemp)"
  # The compile commands are gcc's: clang does not know -fno-fat-lto-objects (LTO of the Python
  # module's sources) and warns on pybind11's `{n}` shape arguments, which gcc accepts.
  run-clang-tidy-14 -p "$BUILD" -j "$JOBS" -quiet -extra-arg=-Wno-ignored-optimization-argument \
    -extra-arg=-Wno-braced-scalar-init "$ROOT/src/" >"$log" 2>&1 || rc=$?
  # the findings only, without the per-file command lines and warning counts
  grep -v -E '^(clang-tidy-14 |[0-9]+ warnings? (and [0-9]+ errors? )?(generated|treated)|Suppressed [0-9]+ warnings|Use -header-filter)' "$log" || true
  rm -f "$log"
  return "$rc"
}

for l in "${LINTERS[@]}"; do
  start=$SECONDS
  if "lint_$l"; then
    echo "lint: $l clean ($((SECONDS - start)) s)"
  else
    echo "lint: $l found problems ($((SECONDS - start)) s)"
    failed+=("$l")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "lint: failed: ${failed[*]}" >&2
  exit 1
fi
