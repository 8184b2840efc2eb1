#!/bin/bash
# Makes the example pictures of docs/FIGURES.md from small real runs (a few minutes on two
# cores). Usage: docs/images/make_images.sh [MIXME_BINARY] [WORK_DIR]
# The runs are tiny (30 iterations of 64 offspring, Ant/HalfCheetah 15 of 32, 100-step episodes,
# 64 CVT cells), so the
# pictures show what each figure looks like, not the paper's results.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
mixme=${1:-$here/../../build/release/bin/mixme}
work=${2:-$(mktemp -d /tmp/mixme_figures_XXXXXX)}
runs=$work/runs
mkdir -p "$runs"

small=(--set iterations=30 --set batch_size=64 --set episode_length=100
       --set archive.cells=64 --set archive.cvt_samples=5000 --quiet)

train() {  # env method seed hidden [extra --set ...]
  local env=$1 method=$2 seed=$3 hidden=$4
  shift 4
  local dir=$runs/$env-$method-h$hidden-s$seed
  [ -f "$dir/checkpoint.h5" ] && return
  rm -rf "$dir"  # an unfinished run
  "$mixme" train --env "$env" --method "$method" --seed "$seed" \
    --set policy.hidden="$hidden,$hidden" "${small[@]}" "$@" --out "$dir" > /dev/null
}

# Ant and HalfCheetah never stop early: fewer, smaller iterations keep them quick.
quick=(--set iterations=15 --set batch_size=32)
for env in hopper walker2d ant halfcheetah; do
  for method in single naive mixme; do
    for seed in 1 2; do
      case $env in
        ant | halfcheetah) train "$env" "$method" "$seed" 16 "${quick[@]}" ;;
        *) train "$env" "$method" "$seed" 16 ;;
      esac
    done
  done
done
for method in single naive mixme; do
  for seed in 1 2; do
    for hidden in 8 32; do train hopper "$method" "$seed" "$hidden"; done
  done
done
grid=$work/walker2d-grid  # outside runs/: a grid archive for the heatmap picture
[ -f "$grid/checkpoint.h5" ] || "$mixme" train --env walker2d --method mixme --seed 1 \
  --set policy.hidden=16,16 "${small[@]}" --set archive.type=grid \
  --set archive.grid_shape=10,10 --out "$grid" > /dev/null

for method in single naive mixme; do
  for seed in 1 2; do
    for pert in gravity leg; do
      dir=$runs/hopper-$method-h16-s$seed
      [ -f "$dir/generalise_$pert.csv" ] || "$mixme" generalise --run "$dir" --perturbation "$pert" \
        --multipliers 0.25,0.5,0.75,1,1.25,1.5,2 --episodes 5 > /dev/null
    done
  done
done

out=$work/figures
plot() { "$mixme" plot --formats png --out "$out" "$@" > /dev/null; }
plot --kind curves --name curves --runs "$runs"/hopper-*-h16-s* "$runs"/ant-*-h16-s*
plot --kind archive --name archive --runs "$runs/hopper-mixme-h16-s1" \
  "$runs/walker2d-mixme-h16-s2" "$runs/ant-mixme-h16-s1"
plot --kind archive --name archive_grid --runs "$work/walker2d-grid"
plot --kind relative --name relative --runs "$runs"/*-h16-s*
plot --kind generalisation --name generalisation --runs "$runs"/hopper-*-h16-s*
plot --kind policy-size --name policy_size --runs "$runs"/hopper-*

# Replay of the best Ant elite: three frames side by side.
"$mixme" render --run "$runs/ant-mixme-h16-s1" --best --out "$work/ant.mp4" \
  --frames-dir "$work/ant_frames" --width 320 --height 240 > /dev/null
frames=("$work"/ant_frames/frame_*.png)
n=${#frames[@]}
ffmpeg -loglevel error -y -i "${frames[0]}" -i "${frames[n / 2]}" -i "${frames[n - 1]}" \
  -filter_complex hstack=inputs=3 "$out/render_ant.png"

for f in curves archive archive_grid relative generalisation policy_size render_ant; do
  cp "$out/$f.png" "$here/$f.png"
done
echo "runs in $runs; pictures copied to $here"
