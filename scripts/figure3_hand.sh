#!/usr/bin/env bash
# Paper Figure 3 (models from parts, §4.4) on the shared hand: a palm and five fingers fitted apart
# (pcl_simplex_reconstruct -part, one box per finger, the palm is the rest), connected (T4) and
# refitted into one mesh; beside it the default fit of the whole cloud and, when the suite's input
# with normals is there (out/suite/hand/input.pcd, scripts/bench_suite.sh), Poisson depth 8, all in
# this run. Measures each against hand.ply (pcl_simplex_evaluate: Chamfer-L1 and HD95 in units of
# the reference's bounding-box diagonal) and writes bench/results/figure3_hand.{md,png}.
set -euo pipefail
cd "$(dirname "$0")/.."
HAND=${HAND:-../shared/data/hand}
OUT=out/figure3
RES=bench/results
bin=build/bin
mkdir -p "$OUT" "$RES"
[ -x "$bin/pcl_simplex_reconstruct" ] || ./scripts/build.sh

# The fingers, in the hand's frame (fingers along +y, thumb toward -x; the boxes' walls run between
# the fingers and across each finger's base above the webs).
PARTS=(-part -0.40,0.22,-1,-0.13,0.8,1    # index
       -part -0.13,0.24,-1,0.075,0.8,1    # middle
       -part 0.075,0.24,-1,0.30,0.8,1     # ring
       -part 0.30,0.16,-1,0.7,0.8,1       # little
       -part -0.7,-0.5,-1,-0.33,0.05,1)   # thumb

# seconds LOG COMMAND...: runs COMMAND with its output in LOG, prints its wall time.
seconds() {
  local log=$1 t0 t1; shift
  t0=$(date +%s.%N); "$@" > "$log" 2>&1; t1=$(date +%s.%N)
  awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }'
}
t_parts=$(seconds "$OUT/parts.log" "$bin/pcl_simplex_reconstruct" "$HAND/hand_50k.pcd" "$OUT/hand_parts.ply" \
  "${PARTS[@]}" -parts_output "$OUT/hand_apart.ply" -quiet)
t_parts30=$(seconds "$OUT/parts30.log" "$bin/pcl_simplex_reconstruct" "$HAND/hand_50k.pcd" "$OUT/hand_parts30.ply" \
  "${PARTS[@]}" -max_vertices 30000 -quiet)
t_parts40=$(seconds "$OUT/parts40.log" "$bin/pcl_simplex_reconstruct" "$HAND/hand_50k.pcd" "$OUT/hand_parts40.ply" \
  "${PARTS[@]}" -max_vertices 40000 -quiet)
t_single=$(seconds "$OUT/single.log" "$bin/pcl_simplex_reconstruct" "$HAND/hand_50k.pcd" "$OUT/hand_single.ply" -quiet)
rows=("hand_parts|from parts (6 fits, 5 joints)|$t_parts" "hand_parts30|from parts, -max_vertices 30000|$t_parts30"
      "hand_parts40|from parts, -max_vertices 40000|$t_parts40"
      "hand_single|one fit of the whole cloud|$t_single")
if [ -f out/suite/hand/input.pcd ] && command -v pcl_poisson_reconstruction > /dev/null; then
  t_poisson=$(seconds "$OUT/poisson.log" pcl_poisson_reconstruction out/suite/hand/input.pcd \
    "$OUT/hand_poisson.vtk" -depth 8)
  rows+=("hand_poisson|PCL Poisson depth 8 (Open3D normals)|$t_poisson")
fi

{
  echo "# Figure 3: a hand from parts"
  echo
  echo "\`scripts/figure3_hand.sh\` on \`hand/hand_50k.pcd\` (50,000 points), measured against \`hand/hand.ply\`"
  echo "(Chamfer-L1 and HD95 in units of 1e-3 of its bounding-box diagonal); wall time of the whole command."
  echo
  echo "| mesh | Chamfer-L1 | HD95 | components | boundary edges | genus | self-intersecting faces | seconds |"
  echo "|---|---|---|---|---|---|---|---|"
  for row in "${rows[@]}"; do
    IFS='|' read -r name label t <<< "$row"
    mesh="$OUT/$name.ply"; [ -f "$mesh" ] || mesh="$OUT/$name.vtk"
    "$bin/pcl_simplex_evaluate" "$mesh" "$HAND/hand.ply" > "$OUT/$name.eval" 2>&1
    awk -v label="$label" -v t="$t" '
      /chamfer-L1/ { c = $NF * 1000 } /hd95/ { h = $NF * 1000 } /connected components/ { k = $NF }
      /boundary edges/ { b = $(NF - 2) } /^ *genus/ { g = $NF } /self-intersecting pairs/ { s = $NF }
      END { printf "| %s | %.4f | %.3f | %s | %s | %s | %s | %s |\n", label, c, h, k, b, g, s, t }' "$OUT/$name.eval"
  done
  echo
  echo "The joints (from \`$OUT/parts.log\`):"
  echo
  grep -E "meet at|junctions connected" "$OUT/parts.log" | sed 's/^ */- /'
} > "$RES/figure3_hand.md"
cat "$RES/figure3_hand.md"

# The six parts apart, then the joined hand (palm side).
render() { if [ -n "${DISPLAY:-}" ]; then "$@"; else xvfb-run -a "$@"; fi; }
render "$bin/pcl_simplex_render" "$OUT/hand_apart.ply" "$OUT/hand_parts.ply" -o "$RES/figure3_hand.png" \
  -labels "six parts fitted apart,connected and refitted" -view 0,0,1 -size 600,700 > "$OUT/render.log" 2>&1 ||
  echo "no picture (see $OUT/render.log)"
