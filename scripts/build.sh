#!/usr/bin/env bash
# Installs dependencies (first use only) and builds Release into build/ (or $MIXME_BUILD_DIR).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MIXME_BUILD_DIR:-$ROOT/build}"
"$ROOT/scripts/install-deps.sh"
# MIXME_WERROR=ON (CI) makes any compiler warning of the library, CLI or module an error.
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DMIXME_WERROR="${MIXME_WERROR:-OFF}" >/dev/null
cmake --build "$BUILD" -j"$(nproc)" "$@"
