#!/usr/bin/env bash
# Bunny benchmark (issue 3): the 10 Stanford scans posed by bun.conf, every 10th point (36,228
# points, no normals for the simplex mesh; per-scan sensor-oriented normals for Poisson).
# Runs pcl_simplex_reconstruct (defaults) and pcl_poisson_reconstruction -depth 8 in turn, RUNS rounds
# (wall-clock medians; the ratio is the median of each round's ratio), evaluates both against
# bun_zipper.ply, writes out/bench/bunny.md.
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${RUNS:-3}
DATA=${DATA:-../shared/data/stanford_bunny}
OUT=out/bench
mkdir -p "$OUT"
bin=build/bin
[ -x "$bin/pcl_simplex_reconstruct" ] || ./scripts/build.sh
"$bin/pcl_simplex_merge_scans" "$DATA/data/bun.conf" "$OUT/bunny_36k.pcd" -every 10 > /dev/null
"$bin/pcl_simplex_merge_scans" "$DATA/data/bun.conf" "$OUT/bunny_36k_normals.pcd" -every 10 -normals > /dev/null
ref="$DATA/reconstruction/bun_zipper.ply"
# Poisson with globally consistent normals (Open3D, as the issue's baseline), when available.
methods="simplex poisson"
if /usr/bin/python3 -c "import open3d" > /dev/null 2>&1 && [ -f ../shared/tools/normals.py ]; then
  /usr/bin/python3 ../shared/tools/normals.py "$OUT/bunny_36k.pcd" "$OUT/bunny_36k_o3d_normals.pcd" > /dev/null 2>&1 && methods="$methods poisson_o3d"
fi

median() { sort -n | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
timeit() { # timeit outfile cmd...
  local t0 t1; t0=$(date +%s.%N); "$@" > /dev/null 2>&1; t1=$(date +%s.%N); echo "$t1 - $t0" | bc -l; }

# The methods run in turn, round by round (simplex, Poisson, Poisson O3D, simplex, ...): the ratios
# are taken within a round, so a machine whose speed drifts between rounds does not move them.
declare -A wall times
ratios_sensor=() ratios_o3d=()
for i in $(seq "$RUNS"); do
  declare -A round=()
  for method in $methods; do
    if [ $method = simplex ]; then
      t=$(timeit "$bin/pcl_simplex_reconstruct" "$OUT/bunny_36k.pcd" "$OUT/simplex.ply" -quiet)
    elif [ $method = poisson ]; then
      t=$(timeit pcl_poisson_reconstruction "$OUT/bunny_36k_normals.pcd" "$OUT/poisson.vtk" -depth 8)
    else
      t=$(timeit pcl_poisson_reconstruction "$OUT/bunny_36k_o3d_normals.pcd" "$OUT/poisson_o3d.vtk" -depth 8)
    fi
    round[$method]=$t
    times[$method]="${times[$method]:-} $t"
  done
  ratios_sensor+=("$(echo "${round[simplex]} / ${round[poisson]}" | bc -l)")
  [ -n "${round[poisson_o3d]:-}" ] && ratios_o3d+=("$(echo "${round[simplex]} / ${round[poisson_o3d]}" | bc -l)")
done
for method in $methods; do
  wall[$method]=$(printf '%s\n' ${times[$method]} | median)
done
ratio_sensor=$(printf '%s\n' "${ratios_sensor[@]}" | median)
ratio_o3d=0
[ ${#ratios_o3d[@]} -gt 0 ] && ratio_o3d=$(printf '%s\n' "${ratios_o3d[@]}" | median)
"$bin/pcl_simplex_evaluate" "$OUT/simplex.ply" "$ref" -json > "$OUT/simplex.json" 2> /dev/null
"$bin/pcl_simplex_evaluate" "$OUT/poisson.vtk" "$ref" -json > "$OUT/poisson.json" 2> /dev/null
[ -n "${wall[poisson_o3d]:-}" ] && "$bin/pcl_simplex_evaluate" "$OUT/poisson_o3d.vtk" "$ref" -json > "$OUT/poisson_o3d.json" 2> /dev/null
python3 - "$OUT" "${wall[simplex]}" "${wall[poisson]}" "$RUNS" "${wall[poisson_o3d]:-0}" "$ratio_sensor" "$ratio_o3d" <<'PY'
import json, sys
out, ts, tp, runs, to = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), sys.argv[4], float(sys.argv[5])
ratio_sensor, ratio_o3d = float(sys.argv[6]), float(sys.argv[7])
rows = []
cases = [("pcl_simplex (defaults, no normals)", ts, "simplex.json"),
         ("PCL Poisson depth 8, per-scan sensor-oriented normals (pcl_simplex_merge_scans -normals)", tp, "poisson.json")]
if to > 0:
    cases.append(("PCL Poisson depth 8, consistently oriented normals (Open3D, shared/tools/normals.py)", to, "poisson_o3d.json"))
for name, t, f in cases:
    j = json.load(open(f"{out}/{f}"))
    topo = j.get("topology", {})
    rows.append((name, j["chamfer_l1"], j["hd95"], j["normal_consistency"], topo.get("referenced_vertices"),
                 topo.get("boundary_edges"), topo.get("nonmanifold_edges"), topo.get("self_intersecting_pairs"), topo.get("watertight"), t))
lines = ["| method | Chamfer-L1 | HD95 | normal consistency | vertices | boundary edges | non-manifold edges | self-intersecting pairs | watertight | wall time (s, median of %s) |" % runs,
         "|---|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    lines.append("| %s | %.3e | %.3e | %.4f | %s | %s | %s | %s | %s | %.2f |" % r)
lines.append("")
lines.append("simplex / Poisson wall-time ratio, median of the %s rounds' ratios (the methods run in turn): %.2f" % (runs, ratio_sensor)
             + ("" if ratio_o3d <= 0 else " (sensor normals), %.2f (Open3D normals)" % ratio_o3d))
open(f"{out}/bunny.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
