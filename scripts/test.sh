#!/usr/bin/env bash
# Builds, then runs the whole test suite with ctest. MIXME_LONG_TESTS=1 adds the long checks.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MIXME_BUILD_DIR:-$ROOT/build}"
"$ROOT/scripts/build.sh"
cd "$BUILD"
ctest --output-on-failure -j"$(nproc)" --timeout 600 "$@"
