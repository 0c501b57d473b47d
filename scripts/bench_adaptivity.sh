#!/usr/bin/env bash
# Adaptivity on the bunny benchmark input (issue 4): non-adaptive uniform levels against
# adaptation (gamma) + refinement at the same final vertex count, and the fit within 10,000
# vertices. Writes out/bench/adaptivity.md.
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
  "$bin/pcl_simplex_reconstruct" "$OUT/bunny_36k.pcd" "$OUT/$file.ply" -quiet "$@" > /dev/null
  "$bin/pcl_simplex_evaluate" "$OUT/$file.ply" "$ref" -json -no_selfint > "$OUT/$file.json" 2> /dev/null
  echo "$name|$*|$OUT/$file.json"
}
{
  run "uniform levels, no adaptation" uniform_15680 -vertices 980 -gamma 0 -refine 0
  run "adaptation + refinement" adaptive_15680 -max_vertices 15680
  run "adaptation + refinement" adaptive_10000 -max_vertices 10000
} > "$OUT/adaptivity.runs"
python3 - "$OUT" <<'PY'
import json, sys
out = sys.argv[1]
lines = ["| run | options | simplex vertices | Chamfer-L1 | HD95 |", "|---|---|---|---|---|"]
chamfer = {}
for row in open(f"{out}/adaptivity.runs"):
    name, opts, f = row.strip().split("|")
    j = json.load(open(f))
    t = j["topology"]
    simplex_vertices = t["faces"] // 3  # fan triangulation: 2 E = 3 V triangles
    chamfer[opts] = j["chamfer_l1"]
    lines.append("| %s | `%s` | %d | %.3e | %.3e |" % (name, opts, simplex_vertices, j["chamfer_l1"], j["hd95"]))
keys = list(chamfer)
lines.append("")
lines.append("adaptive / uniform Chamfer-L1 at the same vertex count: %.2f" % (chamfer[keys[1]] / chamfer[keys[0]]))
open(f"{out}/adaptivity.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
