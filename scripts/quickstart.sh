#!/usr/bin/env bash
# Builds Mix-ME, then trains one quick experiment (Hopper, Mix-ME, 3 agents; a few minutes
# on 2 cores) into runs/quickstart-<date>, re-evaluates its best team, plots its curves and
# writes its archive explorer (view.html).
#   scripts/quickstart.sh [CONFIG]   (default configs/quick/hopper-mixme.yaml)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MIXME_BUILD_DIR:-$ROOT/build}"
CONFIG="${1:-$ROOT/configs/quick/hopper-mixme.yaml}"
OUT="$ROOT/runs/quickstart-$(date +%Y%m%d-%H%M%S)"

echo "== building (scripts/build.sh): the CLI and the Python module"
# mixme_python is the `import mixme` extension: the README's Python block works right after.
"$ROOT/scripts/build.sh" --target mixme_cli mixme_python
MIXME="$BUILD/bin/mixme"

echo "== training: $CONFIG -> $OUT"
"$MIXME" train --config "$CONFIG" --seed 1 --out "$OUT"

echo "== re-evaluating the best team over 10 fresh episodes"
"$MIXME" eval --run "$OUT" --best --episodes 10

echo "== plotting learning curves"
if "$MIXME" plot --kind curves --runs "$OUT" --out "$OUT/figures"; then
  PLOTTED="figures:     $OUT/figures"
else
  PLOTTED="(plotting failed; needs Debian's python3 with matplotlib, pandas, h5py)"
fi

echo "== writing the archive explorer (mixme view): open it in a browser, click a cell"
"$MIXME" view --run "$OUT" --out "$OUT/view.html"

cat <<MSG

Done. The run folder $OUT holds
  config.yaml     the resolved configuration
  metrics.csv     one row per iteration (QD score, coverage, max fitness, ...)
  checkpoint.h5   the archive (h5py: h5py.File("$OUT/checkpoint.h5")["fitness"][...])
  log.txt, status
  $PLOTTED
  view.html       the archive explorer: file://$OUT/view.html (archive map, 3D replays, curves)
Next:
  $MIXME plot --kind archive --runs $OUT --out $OUT/figures
  $MIXME generalise --run $OUT --perturbation gravity --episodes 10
  $MIXME render --run $OUT --best --out $OUT/best.mp4
  $MIXME correct --run $OUT --episodes 8              # corrected (re-evaluated) metrics
  $MIXME train --resume $OUT --set iterations=100     # continue the same run
  PYTHONPATH=$BUILD/python /usr/bin/python3 -c "import mixme; print(mixme.load_run('$OUT').metrics.tail())"
Guide: docs/USAGE.md, Python: docs/PYTHON.md
MSG
