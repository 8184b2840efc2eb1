#!/usr/bin/env bash
# The archive explorer in a real browser: trains a small run, writes its page with `mixme view`,
# opens it from disk in headless Chromium (software WebGL, docs/FIGURES.md "Archive explorer")
# with the page's test hook (?autotest=1: hover and click a cell through the map's own event
# handlers, play two frames of its replay, compare the canvas's pixels), fails on any console
# message or page error, and saves a screenshot into the build tree.
# Usage: browser_test.sh MIXME BUILD_OUT CASE   (CASE: hopper | halfcheetah4096 | particles | study)
set -euo pipefail
MIXME="$1"
OUT="$2"
CASE="$3"
CHROMIUM="${MIXME_CHROMIUM:-chromium}"
if ! command -v "$CHROMIUM" >/dev/null; then
  echo "SKIP: $CHROMIUM not found (apt-get install chromium; scripts/install-deps.sh)"
  exit 77
fi
mkdir -p "$OUT"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/mixme_view_${CASE}_XXXXXX")"
trap 'rm -rf "$WORK"' EXIT

case "$CASE" in
  hopper)
    "$MIXME" train --env hopper --method mixme --seed 1 --out "$WORK/run" --set iterations=3 \
      --set batch_size=32 --set episode_length=80 --set archive.cells=64 \
      --set archive.cvt_samples=4000 --set 'policy.hidden=[8]' --set threads=2 >/dev/null 2>&1
    "$MIXME" generalise --run "$WORK/run" --perturbation gravity --episodes 1 --elites 4 \
      --multipliers 0.5,1,2 >/dev/null  # the page's generalisation curves
    "$MIXME" view --run "$WORK/run" --out "$WORK/page.html" --replays 8
    LIMIT_MS=""
    ;;
  halfcheetah4096)
    # a 4096-cell CVT archive: the map must draw and answer a click within a second
    "$MIXME" train --env halfcheetah --method mixme --seed 1 --out "$WORK/run" --set iterations=2 \
      --set batch_size=1024 --set episode_length=40 --set archive.cells=4096 \
      --set archive.cvt_samples=20000 --set 'policy.hidden=[8]' --set threads=2 >/dev/null 2>&1
    "$MIXME" view --run "$WORK/run" --out "$WORK/page.html" --replays 16
    LIMIT_MS=1000
    ;;
  particles)
    # the particle world: agents and landmarks drawn as spheres, seen from above
    "$MIXME" train --env simple_spread --set agents=4 --method mixme --seed 1 --out "$WORK/run" \
      --set iterations=3 --set batch_size=32 --set archive.cells=32 \
      --set archive.cvt_samples=2000 --set 'policy.hidden=[8]' --set threads=2 >/dev/null 2>&1
    "$MIXME" view --run "$WORK/run" --out "$WORK/page.html" --replays 4
    LIMIT_MS=""
    ;;
  study)
    # `mixme study view`: a 2-robot x 2-method plan, one unit's run folder removed (its tab
    # entry comes from its recorded results only); the hook clicks two methods' maps
    mkdir -p "$WORK/studies"
    cat > "$WORK/studies/tiny.yaml" <<'PLAN'
name: tiny
robots: [hopper, walker2d]
methods: [naive, mixme]
seeds: 1
set: {iterations: 2, batch_size: 16, episode_length: 40, checkpoint_every: 1, threads: 2,
      policy.hidden: [8], archive: {cells: 32, cvt_samples: 1000}}
generalisation: {episodes: 1, elites: 2, multipliers: {gravity: [0.5, 1.5]}}
PLAN
    (cd "$WORK" && "$MIXME" study run --plan studies/tiny.yaml --quiet >/dev/null)
    rm -rf "$WORK/runs/tiny/walker2d/mixme"
    (cd "$WORK" && "$MIXME" study view --plan studies/tiny.yaml --out "$WORK/page.html" \
      --replays 3) | tee "$WORK/view.txt"
    grep -q "3 runs with archives and replays, 1 from recorded results only, 0 missing" \
      "$WORK/view.txt" || { echo "FAIL: study view counts"; exit 1; }
    LIMIT_MS=""
    ;;
  *) echo "unknown case $CASE"; exit 2 ;;
esac

FLAGS=(--headless=new --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader
       --no-first-run --no-default-browser-check --disable-gpu-shader-disk-cache
       --user-data-dir="$WORK/profile" --window-size=1400,1150 --virtual-time-budget=20000)
URL="file://$WORK/page.html?autotest=1"
# one run: the DOM (the hook's result in its title) and a screenshot, both after the hook ran
"$CHROMIUM" "${FLAGS[@]}" --enable-logging=stderr --v=0 --screenshot="$WORK/shot.png" \
  --dump-dom "$URL" >"$WORK/dom.html" 2>"$WORK/chromium.log" || true
TITLE="$(grep -o '<title>[^<]*</title>' "$WORK/dom.html" | head -1 | sed 's/<[^>]*>//g')"
echo "page: $(stat -c %s "$WORK/page.html") bytes; $TITLE"
# every console message of the page (console.log of the hook's own result excepted)
CONSOLE="$(grep 'CONSOLE' "$WORK/chromium.log" | grep -v '"MIXME-AUTOTEST ' || true)"
if [ -n "$CONSOLE" ]; then
  echo "FAIL: console messages:"
  echo "$CONSOLE"
  exit 1
fi
case "$TITLE" in
  "MIXME-AUTOTEST PASS "*) ;;
  *) echo "FAIL: the page's test hook did not pass"; tail -20 "$WORK/chromium.log"; exit 1 ;;
esac
if [ -n "$LIMIT_MS" ]; then
  MAP_MS="$(sed 's/.*map_ms=\([0-9.]*\).*/\1/' <<<"$TITLE")"
  CLICK_MS="$(sed 's/.*click_ms=\([0-9.]*\).*/\1/' <<<"$TITLE")"
  if ! awk -v m="$MAP_MS" -v c="$CLICK_MS" -v l="$LIMIT_MS" 'BEGIN { exit !(m < l && c < l) }'; then
    echo "FAIL: map drawn in $MAP_MS ms, click answered in $CLICK_MS ms (limit $LIMIT_MS ms each)"
    exit 1
  fi
fi
if [ ! -s "$WORK/shot.png" ]; then echo "FAIL: no screenshot"; exit 1; fi
cp "$WORK/shot.png" "$OUT/$CASE.png"
cp "$WORK/page.html" "$OUT/$CASE.html"
echo "PASS: screenshot $OUT/$CASE.png"
