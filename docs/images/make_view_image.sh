#!/bin/bash
# Makes docs/images/view_hopper.png (docs/FIGURES.md "Archive explorer"): the quickstart's
# Hopper run (configs/quick/hopper-mixme.yaml, seed 1), its gravity generalisation and corrected
# metrics, its `mixme view` page with 64 replays, and a headless-Chromium screenshot of the page
# showing replay CELL at frame FRAME. Usage: make_view_image.sh [MIXME] [WORK_DIR] [CELL] [FRAME]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
mixme=${1:-$here/../../build/bin/mixme}
work=${2:-$(mktemp -d /tmp/mixme_view_image_XXXXXX)}
run=$work/quick-hopper
[ -f "$run/checkpoint.h5" ] || "$mixme" train --config "$here/../../configs/quick/hopper-mixme.yaml" \
  --seed 1 --out "$run" --quiet > /dev/null
[ -f "$run/generalise_gravity.csv" ] || "$mixme" generalise --run "$run" --perturbation gravity \
  --multipliers 0.5,0.75,1,1.25,1.5,2 --episodes 3 --elites 64 > /dev/null
[ -f "$run/corrected.json" ] || "$mixme" correct --run "$run" --episodes 4 > /dev/null
"$mixme" view --run "$run" --out "$work/view.html" --replays 64 --force
query=""
[ $# -ge 4 ] && query="?cell=$3&frame=$4"
chromium --headless=new --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader \
  --user-data-dir="$work/profile" --window-size=1400,1240 --virtual-time-budget=20000 \
  --screenshot="$here/view_hopper.png" "file://$work/view.html$query" 2> /dev/null
echo "wrote $here/view_hopper.png from $work/view.html"
