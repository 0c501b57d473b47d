#!/usr/bin/env bash
# The paper's Figure 4 completed (issue 12): holes opened where there is no data, their contours
# fitted to the border of the data.
#  - the Cyberware face fran_cut (its data window, decoded by pcl_cyberware2pcd -window), fitted from
#    the sheet along the scanner's rays (-start sheet) and from the default start;
#  - the 36k bunny (bench_bunny.sh's input, defaults), open under its base like its reference.
# For each fit: Chamfer-L1 against the reference and, from pcl_simplex_evaluate -cloud -border, the
# distance from the mesh's boundary vertices to the data's border points and back (fractions of the
# data's diagonal, and in point spacings). Writes bench/results/figure4_contours.md and
# bench/results/figure4_contours.png (needs xvfb-run or a display for the picture).
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${DATA:-../shared/data}
OUT=out/figure4
RESULTS=bench/results
bin=build/bin
mkdir -p "$OUT" "$RESULTS"
[ -x "$bin/pcl_simplex_reconstruct" ] || ./scripts/build.sh

"$bin/pcl_cyberware2pcd" "$DATA/cyberware_fran/fran_cut" "$OUT/fran.pcd" -window > /dev/null
[ -f out/bench/bunny_36k.pcd ] ||
  "$bin/pcl_simplex_merge_scans" "$DATA/stanford_bunny/data/bun.conf" out/bench/bunny_36k.pcd -every 10 > /dev/null

# run NAME CLOUD REFERENCE ARGS...: fit, then the metrics as JSON.
run() {
  local name=$1 cloud=$2 ref=$3
  shift 3
  "$bin/pcl_simplex_reconstruct" "$cloud" "$OUT/$name.ply" -quiet "$@" > "$OUT/$name.log" 2>&1 || true
  "$bin/pcl_simplex_evaluate" "$OUT/$name.ply" "$ref" -json -no_topology 2> /dev/null > "$OUT/$name.reference.json"
  "$bin/pcl_simplex_evaluate" "$OUT/$name.ply" -cloud "$cloud" -border -json 2> /dev/null > "$OUT/$name.border.json"
}
run fran_sheet "$OUT/fran.pcd" "$DATA/cyberware_fran/fran.g" -start sheet
run fran_default "$OUT/fran.pcd" "$DATA/cyberware_fran/fran.g"
run bunny out/bench/bunny_36k.pcd "$DATA/stanford_bunny/reconstruction/bun_zipper.ply"

python3 - "$OUT" "$RESULTS/figure4_contours.md" <<'PY'
import json, re, sys
out, md = sys.argv[1], sys.argv[2]
rows = [("Cyberware face, sheet along the scanner's rays (-start sheet)", "fran_sheet"),
        ("Cyberware face, default start (the scan encloses no volume: the sheet along the viewpoint's rays)", "fran_default"),
        ("bunny, 36k points, defaults (envelope; open under the base)", "bunny")]
lines = ["| fit | Chamfer-L1 | self-intersecting pairs | holes | boundary vertices | data border points | boundary -> border mean / p95 | border -> boundary mean / p95 | exit |",
         "|---|---|---|---|---|---|---|---|---|"]
for label, name in rows:
    ref = json.load(open(f"{out}/{name}.reference.json"))
    b = json.load(open(f"{out}/{name}.border.json"))
    log = open(f"{out}/{name}.log").read()
    topo = b.get("topology", {})
    holes = re.search(r"(\d+) holes opened", log)
    code = re.search(r"exit code (\d+)", log)
    border = b["border"]
    sp = border["spacing"]
    def pair(s):
        return "%.2e / %.2e (%.1f / %.1f spacings)" % (s["mean"], s["p95"], s["mean"] / sp, s["p95"] / sp)
    if border["valid"]:
        there, back = pair(border["boundary_to_border"]), pair(border["border_to_boundary"])
    else:
        there = back = border.get("error", "n/a")
    lines.append("| %s | %.3e | %s | %s | %d | %d | %s | %s | %s |" % (
        label, ref["chamfer_l1"], topo.get("self_intersecting_pairs", "n/a"), holes.group(1) if holes else "0",
        border["boundary_vertices"], border["border_points"], there, back, code.group(1) if code else "0"))
note = ("Distances are fractions of the data's bounding-box diagonal (point spacing: %.2e for the face, "
        "%.2e for the bunny); the data's border points are those whose 32 neighbours leave a gap on one "
        "side (findBorderPoints()). Written by scripts/figure4_contours.sh.") % (
    json.load(open(f"{out}/fran_sheet.border.json"))["border"]["spacing"],
    json.load(open(f"{out}/bunny.border.json"))["border"]["spacing"])
open(md, "w").write("\n".join(lines) + "\n\n" + note + "\n")
print("\n".join(lines))
PY

xrun=()
[ -z "${DISPLAY:-}" ] && command -v xvfb-run > /dev/null && xrun=(xvfb-run -a)
if [ -n "${DISPLAY:-}" ] || [ ${#xrun[@]} -gt 0 ]; then
  "${xrun[@]}" "$bin/pcl_simplex_render" "$OUT/fran_sheet.ply" "$OUT/fran_default.ply" \
    -labels "sheet start","default start" -view -1,0,0.3 -size 450,450 \
    -o "$RESULTS/figure4_contours.png" > /dev/null
fi
