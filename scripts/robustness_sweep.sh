#!/usr/bin/env bash
# Robustness sweep (issue 6): perturb an input and run pcl_simplex_compare on every case.
# Inputs: the bunny benchmark input (reference bun_zipper.ply) and an analytic torus (R = 1,
# a = 0.4, reference: a fine triangulation). Cases: Gaussian noise sigma in {0, 0.25, 0.5, 1} % of
# the diagonal; uniform outliers {1, 5, 10} % of the points in the box grown by 10 %; bunny with 3
# of its 10 scans dropped. Fixed seeds. Writes out/sweep/sweep.md.
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${DATA:-../shared/data/stanford_bunny}
METHODS=${METHODS:-simplex,poisson,gp3}
SAMPLES=${SAMPLES:-50000}
OUT=out/sweep
bin=build/bin
mkdir -p "$OUT"
[ -x "$bin/pcl_simplex_compare" ] || ./scripts/build.sh
"$bin/pcl_simplex_merge_scans" "$DATA/data/bun.conf" "$OUT/bunny.pcd" -every 10 > /dev/null
# Missing views: the conf without its last three scans, with absolute scan paths.
conf_dir=$(cd "$DATA/data" && pwd)
grep '^bmesh' "$DATA/data/bun.conf" | head -n 7 | awk -v d="$conf_dir" '{ $2 = d "/" $2; print }' > "$OUT/bun7.conf"
"$bin/pcl_simplex_merge_scans" "$OUT/bun7.conf" "$OUT/bunny_missing3.pcd" -every 10 > /dev/null
"$bin/pcl_simplex_perturb" -torus 20000 "$OUT/torus.pcd" -reference "$OUT/torus_ref.ply" > /dev/null

cases=()
for input in bunny torus; do
  src="$OUT/$input.pcd"
  [ $input = bunny ] && ref="$DATA/reconstruction/bun_zipper.ply" || ref="$OUT/torus_ref.ply"
  for sigma in 0 0.0025 0.005 0.01; do
    name="${input}_noise_$sigma"
    "$bin/pcl_simplex_perturb" "$src" "$OUT/$name.pcd" -noise $sigma -seed 7 > /dev/null
    cases+=("$name|$ref|noise $(awk -v x=$sigma 'BEGIN { printf "%g", 100 * x }') %")
  done
  for frac in 0.01 0.05 0.10; do
    name="${input}_outliers_$frac"
    "$bin/pcl_simplex_perturb" "$src" "$OUT/$name.pcd" -outliers $frac -seed 11 > /dev/null
    cases+=("$name|$ref|outliers $(awk -v x=$frac 'BEGIN { printf "%g", 100 * x }') %")
  done
done
cases+=("bunny_missing3|$DATA/reconstruction/bun_zipper.ply|3 of 10 scans missing")

# The compare tool's pictures (DIR/*.png) need an X display: a virtual one when there is none.
xrun=()
[ -z "${DISPLAY:-}" ] && command -v xvfb-run > /dev/null && xrun=(xvfb-run -a)
[ "${TABLE_ONLY:-0}" = 1 ] || for c in "${cases[@]}"; do
  IFS='|' read -r name ref label <<< "$c"
  "${xrun[@]}" "$bin/pcl_simplex_compare" "$OUT/$name.pcd" -reference "$ref" -out "$OUT/$name" -methods "$METHODS" \
    -samples "$SAMPLES" > "$OUT/$name.log" 2>&1 || echo "compare failed on $name (see $OUT/$name.log)"
done
for c in "${cases[@]}"; do IFS='|' read -r name ref label <<< "$c"; echo "$name|$label"; done > "$OUT/cases.txt"
python3 - "$OUT" <<'PY'
import csv, sys
out = sys.argv[1]
lines = ["| input | case | method | Chamfer-L1 | HD95 | watertight | non-manifold edges | components | time s |",
         "|---|---|---|---|---|---|---|---|---|"]
for row in open(f"{out}/cases.txt"):
    name, label = row.strip().split("|")
    try:
        rows = list(csv.DictReader(open(f"{out}/{name}/results.csv")))
    except OSError:
        lines.append(f"| {name.split('_')[0]} | {label} | (compare failed) | | | | | | |")
        continue
    for r in rows:
        get = lambda *keys: next((r[k] for k in keys if k in r and r[k] != ""), "")
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            name.split("_")[0], label, get("method") + ("" if get("status") in ("ok", "") else " (" + get("status") + ")"), get("chamfer_l1"), get("hd95"), get("watertight"),
            get("nonmanifold_edges", "non_manifold_edges"), get("components"), get("time_s", "seconds", "time")))
open(f"{out}/sweep.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
# Compact summary (one row per case; the README's table): simplex / Poisson / GP3 side by side.
summary = ["| input | case | Chamfer-L1 simplex / Poisson / GP3 | HD95 simplex / Poisson / GP3 | watertight simplex / Poisson / GP3 | components simplex / Poisson / GP3 |",
           "|---|---|---|---|---|---|"]
def fmt(x):
    try:
        return "%.2e" % float(x)
    except ValueError:
        return "-"
for row in open(f"{out}/cases.txt"):
    name, label = row.strip().split("|")
    try:
        rows = {r["method"]: r for r in csv.DictReader(open(f"{out}/{name}/results.csv"))}
    except OSError:
        continue
    pick = lambda key: " / ".join(fmt(rows[m].get(key, "")) if m in rows else "-" for m in ("simplex", "poisson", "gp3"))
    pick_raw = lambda key: " / ".join(rows[m].get(key, "-") if m in rows else "-" for m in ("simplex", "poisson", "gp3"))
    summary.append("| %s | %s | %s | %s | %s | %s |" % (name.split("_")[0], label, pick("chamfer_l1"), pick("hd95"),
                                                    pick_raw("watertight"), pick_raw("components")))
open(f"{out}/summary.md", "w").write("\n".join(summary) + "\n")
PY
