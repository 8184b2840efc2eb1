#!/usr/bin/env bash
# The K trade-off of docs/STUDY.md ("Corrected metrics: choosing K"): the corrected metrics of
# one run folder for K = 1, 2, 4, 8 under 4 correction seeds, with the CPU time of each.
#   scripts/correction-k-tradeoff.sh RUN_DIR [OUT_DIR]   (OUT_DIR default: ./k-tradeoff)
set -euo pipefail
RUN="$1"; OUT="${2:-k-tradeoff}"
MIXME="${MIXME:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/build/bin/mixme}"
mkdir -p "$OUT"; cd "$OUT"
for K in 1 2 4 8; do for S in 11 12 13 14; do
  /usr/bin/time -f "%U %S" -o t_${K}_${S}.txt "$MIXME" correct --run "$RUN" --episodes $K --seed $S --threads 1 --out c_${K}_${S}.json > /dev/null
done; done
echo finished
