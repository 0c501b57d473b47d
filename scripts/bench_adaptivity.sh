#!/usr/bin/env bash
# Adaptivity on the bunny benchmark input (issue 4): non-adaptive uniform levels against
# adaptation (gamma) + refinement at the same final vertex count, and the fit within 10,000
# vertices; paper Figure 2 (metric adaptation on a cube) with its picture. Writes
# out/bench/adaptivity.md and out/bench/figure2_cube.{md,png} (copied to bench/results/).
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${DATA:-../shared/data/stanford_bunny}
OUT=out/bench
mkdir -p "$OUT"
bin=build/bin
[ -x "$bin/pcl_simplex_reconstruct" ] || ./scripts/build.sh
[ -f "$OUT/bunny_36k.pcd" ] || "$bin/pcl_simplex_merge_scans" "$DATA/data/bun.conf" "$OUT/bunny_36k.pcd" -every 10 > /dev/null
ref="$DATA/reconstruction/bun_zipper.ply"
run() { # name file options...
  local name=$1 file=$2; shift 2
  local vertices
  vertices=$("$bin/pcl_simplex_reconstruct" "$OUT/bunny_36k.pcd" "$OUT/$file.ply" -quiet -allow_intersections "$@" |
    sed -n 's/.*: \([0-9]*\) simplex vertices.*/\1/p')
  "$bin/pcl_simplex_evaluate" "$OUT/$file.ply" "$ref" -json -no_selfint > "$OUT/$file.json" 2> /dev/null
  echo "$name|$*|$OUT/$file.json|$vertices"
}
{
  run "uniform levels, no adaptation" uniform_15680 -vertices 980 -gamma 0 -refine 0
  run "adaptation + refinement" adaptive_15680 -max_vertices 15680
  run "adaptation + refinement" adaptive_10000 -max_vertices 10000
  # The same budget from other starts: the schedule is chaotic in its details, so one run says
  # little about the spread.
  run "adaptation + refinement, other start" adaptive_10000_980 -max_vertices 10000 -vertices 980
  run "adaptation + refinement, other start" adaptive_10000_720 -max_vertices 10000 -vertices 720
  run "adaptation + refinement, other start" adaptive_10000_320 -max_vertices 10000 -vertices 320
} > "$OUT/adaptivity.runs"
python3 - "$OUT" <<'PY'
import json, sys
out = sys.argv[1]
lines = ["| run | options | simplex vertices | Chamfer-L1 | HD95 |", "|---|---|---|---|---|"]
chamfer = {}
for row in open(f"{out}/adaptivity.runs"):
    name, opts, f, vertices = row.strip().split("|")
    j = json.load(open(f))
    simplex_vertices = int(vertices)
    chamfer[opts] = j["chamfer_l1"]
    lines.append("| %s | `%s` | %d | %.3e | %.3e |" % (name, opts, simplex_vertices, j["chamfer_l1"], j["hd95"]))
keys = list(chamfer)
lines.append("")
lines.append("adaptive / uniform Chamfer-L1 at the same vertex count: %.2f" % (chamfer[keys[1]] / chamfer[keys[0]]))
at10k = [chamfer[k] for k in keys if "-max_vertices 10000" in k]
lines.append("")
lines.append("adaptive at 10,000 vertices over %d starts: Chamfer-L1 mean %.3e, max %.3e" %
             (len(at10k), sum(at10k) / len(at10k), max(at10k)))
open(f"{out}/adaptivity.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY

# Paper Figure 2: points on a cube, gamma 0 / 0.15 / 0.20; density ratio table and a picture.
"$bin/pcl_simplex_figure2_cube" -out "$OUT" | tee "$OUT/figure2_cube.md"
xrun=()
[ -z "${DISPLAY:-}" ] && command -v xvfb-run > /dev/null && xrun=(xvfb-run -a)
if [ -x "$bin/pcl_simplex_render" ] && "${xrun[@]}" "$bin/pcl_simplex_render" "$OUT/cube_gamma_0.00.ply" \
    "$OUT/cube_gamma_0.15.ply" "$OUT/cube_gamma_0.20.ply" -o "$OUT/figure2_cube.png" -edges -size 600,600 \
    -view 1,0.8,1.2 -labels "gamma 0,gamma 0.15,gamma 0.20" > /dev/null; then
  mkdir -p bench/results && cp "$OUT/figure2_cube.png" bench/results/figure2_cube.png
else
  echo "figure2_cube.png not rendered (pcl_simplex_render needs an X display or xvfb-run)"
fi

# Paper Figure 4: the Cyberware face, 720-vertex sphere, then adapted and refined to ~1,700 vertices.
if [ -x "$bin/pcl_simplex_fit_echo" ]; then
  "$bin/pcl_simplex_fit_echo" 2> /dev/null | grep '^|' > "$OUT/figure4.md" || echo "pcl_simplex_fit_echo failed"
  cat "$OUT/figure4.md"
fi
