#!/usr/bin/env bash
# bspaint's frame against Mesa's llvmpipe z-buffer, alternating, best frame against best
# frame, in one run on this machine: the bunny and city:24 (street camera, an aerial
# view with the whole city in sight, and one over a corner of it as in
# `benches/order.rs`) at 1280x720, both orders of the painter, without anti-aliasing
# (Mesa's frame never has it), and the bunny again with the painter's default
# anti-aliasing.
#
#   cargo build --release && pip install moderngl numpy && benches/mesa-ratio.sh [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
bspaint=target/release/bspaint
rounds=${1:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bspaint" export bunny -o "$work/bunny.obj" > /dev/null
"$bspaint" export city:24 -o "$work/city.obj" > /dev/null

# name, scene, heuristic, the painter's anti-aliasing flags, camera flags (the same for
# both programs)
views=(
  "bunny|bunny|fewest-splits|--no-aa|--eye 0,5,14 --target 0,4.5,0 --near 0.1 --far 100"
  "bunny-aa|bunny|fewest-splits|--aa|--eye 0,5,14 --target 0,4.5,0 --near 0.1 --far 100"
  "city-street|city:24|sampled:8|--no-aa|--eye 630,1.7,6 --target 633,0,162 --near 0.1 --far 3000"
  "city-aerial|city:24|sampled:8|--no-aa|--eye=-150,250,-150 --target 624,0,624 --near 1 --far 3000"
  "city-corner|city:24|sampled:8|--no-aa|--eye 60,90,160 --target 0,0,0 --near 1 --far 3000"
)
best() { tr ' ' '\n' | sed -n 's/^min_ms=//p' | sort -g | head -1; }
for view in "${views[@]}"; do
  IFS='|' read -r name scene heuristic aa camera <<< "$view"
  obj="$work/${scene%%:*}.obj"
  mesa=() front=() back=()
  for _ in $(seq "$rounds"); do
    # shellcheck disable=SC2086
    mesa+=("$(python3 benches/mesa.py "$obj" $camera --size 1280x720 --repeat 30 | best)")
    for order in back-to-front front-to-back; do
      # shellcheck disable=SC2086
      t=$("$bspaint" render "$scene" --heuristic "$heuristic" $camera --size 1280x720 $aa \
            --order "$order" --repeat 30 -o "$work/out.png" | tail -1 | best)
      if [ "$order" = back-to-front ]; then back+=("$t"); else front+=("$t"); fi
    done
  done
  m=$(printf '%s\n' "${mesa[@]}" | sort -g | head -1)
  b=$(printf '%s\n' "${back[@]}" | sort -g | head -1)
  f=$(printf '%s\n' "${front[@]}" | sort -g | head -1)
  awk -v n="$name" -v m="$m" -v b="$b" -v f="$f" 'BEGIN {
    printf "%s: mesa_ms=%.2f back_to_front_ms=%.2f (%.2fx mesa) front_to_back_ms=%.2f (%.2fx mesa, %.1fx faster)\n",
      n, m, b, b / m, f, f / m, b / f }'
done
