#!/usr/bin/env bash
# All four PCL-facing methods on the bunny benchmark input (issue 6): pcl_simplex_compare with the
# per-scan sensor normals for the peers (the simplex method ignores them), bun_zipper.ply as the
# reference. Writes out/compare_bunny/ (results.md, results.csv, meshes, PNGs) and copies the
# table and the side-by-side picture to bench/results/.
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${DATA:-../shared/data/stanford_bunny}
OUT=out/compare_bunny
bin=build/bin
[ -x "$bin/pcl_simplex_compare" ] || ./scripts/build.sh
mkdir -p out/bench bench/results
[ -f out/bench/bunny_36k_normals.pcd ] ||
  "$bin/pcl_simplex_merge_scans" "$DATA/data/bun.conf" out/bench/bunny_36k_normals.pcd -every 10 -normals > /dev/null
xrun=()
[ -z "${DISPLAY:-}" ] && command -v xvfb-run > /dev/null && xrun=(xvfb-run -a)
"${xrun[@]}" "$bin/pcl_simplex_compare" out/bench/bunny_36k_normals.pcd -reference "$DATA/reconstruction/bun_zipper.ply" \
  -out "$OUT" -methods simplex,poisson,gp3,mc
# The copy links the copied picture; the per-method pictures stay in $OUT.
sed -e 's/(side_by_side.png)/(bunny_side_by_side.png)/' -e '/^!\[simplex\](simplex.png)/d' "$OUT/results.md" > bench/results/bunny_compare.md
[ -f "$OUT/side_by_side.png" ] && cp "$OUT/side_by_side.png" bench/results/bunny_side_by_side.png
cat bench/results/bunny_compare.md
