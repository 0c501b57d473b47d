#!/usr/bin/env bash
# Volumes (issue 15): the paper's Figure 5, the CT head's bone at 1150 from a 2,000-vertex sphere,
# adapted and refined; the skin at 500; the MR head. Each fit (pcl_simplex_volume) is measured
# against VTK's vtkFlyingEdges3D at the same iso-value (pcl_simplex_flying_edges) with
# pcl_simplex_evaluate. Writes out/bench/volume/*, bench/results/volume.md and the pictures
# bench/results/volume_{bone,skin,mr}.png (our model | flying edges, one camera).
#   RUNS=3: fit runs per case (the median wall time is reported); THREADS="1 2": thread counts timed.
# Waiting OpenMP threads sleep (OMP_WAIT_POLICY=passive unless set): on this shared 2-core machine
# spinning waiters that lose their core to another job turned a 0.75 s fit into 7 s.
set -euo pipefail
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
cd "$(dirname "$0")/.."
DATA=${DATA:-../shared/data}
OUT=out/bench/volume
RUNS=${RUNS:-3}
THREADS=${THREADS:-"1 2"}
mkdir -p "$OUT" bench/results
bin=build/bin
[ -x "$bin/pcl_simplex_volume" ] && [ -x "$bin/pcl_simplex_flying_edges" ] || ./scripts/build.sh
ct="$DATA/ct_headsq_quarter/quarter.nhdr"
mr="$DATA/mr_head_small/HeadMRVolume.mhd"
[ -f "$ct" ] && [ -f "$mr" ] || { echo "shared data not found in $DATA"; exit 1; }

# name | input | iso | fit options. Vertex budgets: the output triangle mesh has the simplex vertices
# plus one point per kept face (about 1.5 x), so max_vertices ~ flying edges' points / 6.5 keeps it
# under a quarter of theirs. The skin is kept closed (-open_missing 0) except where the image cuts
# the head (-open_cuts, on by default); the bone keeps the default opening of faces away from any
# iso point (orbits, foramina). The MR head's iso-value 15 is just above its air: 0-15 holds 61 % of
# the voxels (the background), and 15 is the lowest value at which the head surface is one piece
# with few holes in flying edges' output (20 and above break the thin skin of this 4 mm scan apart).
cases=(
  "bone|$ct|1150|-vertices 2000 -max_vertices 6000"
  "skin|$ct|500|-vertices 2000 -max_vertices 4800 -open_missing 0"
  "mr|$mr|15|-vertices 2000 -max_vertices 4000 -open_missing 0"
  "bone_edge|$ct|1150|-vertices 2000 -max_vertices 6000 -edge"
)
uptime > "$OUT/load.txt"
: > "$OUT/runs.txt"
for c in "${cases[@]}"; do
  IFS='|' read -r name input iso opts <<< "$c"
  fe="$OUT/fe_${name%_edge}.ply"
  if [ ! -f "$OUT/fe_${name%_edge}.txt" ]; then
    "$bin/pcl_simplex_flying_edges" "$input" "$fe" -iso "$iso" > "$OUT/fe_${name%_edge}.txt"
    "$bin/pcl_simplex_evaluate" "$fe" "$fe" -json -samples 20000 > "$OUT/fe_${name%_edge}.json" 2> /dev/null
  fi
  for t in $THREADS; do
    for r in $(seq "$RUNS"); do
      # shellcheck disable=SC2086
      log=$("$bin/pcl_simplex_volume" "$input" "$OUT/$name.ply" -iso "$iso" $opts -threads "$t" -quiet 2>&1)
      echo "$log" > "$OUT/$name.log"
      ms=$(echo "$log" | sed -n 's/.*fit \([0-9]*\) ms (processor time of all threads \([0-9]*\) ms).*/\1|\2/p')
      echo "$name|$t|$ms" >> "$OUT/runs.txt"
    done
  done
  "$bin/pcl_simplex_evaluate" "$OUT/$name.ply" "$fe" -json > "$OUT/$name.json" 2> /dev/null
  echo "$name|$input|$iso|$opts" >> "$OUT/cases.txt.new"
done
mv "$OUT/cases.txt.new" "$OUT/cases.txt"

python3 - "$OUT" "$THREADS" <<'PY'
import json, re, statistics, sys
out, threads = sys.argv[1], sys.argv[2].split()
runs, cpu = {}, {}
for line in open(f"{out}/runs.txt"):
    name, t, ms, cpu_ms = line.strip().split("|")
    runs.setdefault(name, {}).setdefault(t, []).append(float(ms) / 1000.0)
    cpu.setdefault(name, {}).setdefault(t, []).append(float(cpu_ms) / 1000.0)
labels = {"bone": "CT head, bone at 1150 (paper Figure 5)", "skin": "CT head, skin at 500",
          "mr": "MR head at 15", "bone_edge": "CT head, bone at 1150, -edge"}
head = ("| surface | method | output vertices (/ flying edges') | simplex vertices | faces | mean distance to flying edges (mm) | "
        "flying edges to model (mm) | p95 to flying edges (mm) | components | boundary loops | non-manifold edges / vertices | "
        "self-intersecting pairs | time (s, median of " + str(len(next(iter(runs.values()))[threads[0]])) + " runs: " +
        ", ".join(f"{t} thread{'s' if t != '1' else ''}" for t in threads) + ") | processor time (s, " + threads[0] +
        " thread" + ("s" if threads[0] != "1" else "") + ") |")
lines = [head, "|" + "---|" * 14]
fe_points = {}
fe_done = set()
for row in open(f"{out}/cases.txt"):
    name, _, iso, opts = row.strip().split("|")
    base = name.replace("_edge", "")
    if base not in fe_done:
        fe_done.add(base)
        m = re.search(r"points (\d+) triangles (\d+) pieces (\d+) largest (\d+) time_ms ([0-9.]+)",
                      open(f"{out}/fe_{base}.txt").read())
        fe_topo = json.load(open(f"{out}/fe_{base}.json")).get("topology", {})
        fe_points[base] = int(m.group(1))
        lines.append("| %s | vtkFlyingEdges3D | %s | | %s triangles | | | | %s (largest: %d %% of the triangles) | %s | %s / %s | %s | %.3f (filter only, best of 3) |" % (
            labels[base], m.group(1), m.group(2), m.group(3), round(100 * int(m.group(4)) / int(m.group(2))),
            fe_topo.get("boundary_loops", "?"), fe_topo.get("nonmanifold_edges", "?"),
            fe_topo.get("nonmanifold_vertices", "?"), fe_topo.get("self_intersecting_pairs", "?"),
            float(m.group(5)) / 1000.0) + " |")
    j = json.load(open(f"{out}/{name}.json"))
    d, topo = j["diagonal"], j["topology"]
    log = open(f"{out}/{name}.log").read()
    simplex = re.search(r": (\d+) simplex vertices, (\d+) faces", log)
    times = " / ".join("%.2f" % statistics.median(runs[name][t]) for t in threads)
    lines.append("| %s | pcl_simplex_volume `%s` | %d (%.2f) | %s | %s | %.3f | %.3f | %.3f | %d | %d | %d / %d | %d | %s (the fit) | %.2f |" % (
        labels[name], opts, topo["vertices"], topo["vertices"] / fe_points[base], simplex.group(1), simplex.group(2),
        j["accuracy"] * d, j["completeness"] * d, j["reconstruction_to_reference"]["p95"] * d, topo["components"],
        topo["boundary_loops"], topo["nonmanifold_edges"], topo["nonmanifold_vertices"],
        topo["self_intersecting_pairs"], times, statistics.median(cpu[name][threads[0]])))
load = open(f"{out}/load.txt").read().strip()
import os
lines += ["", "Load when measured: `" + load + "` (2 cores, shared with other jobs; OMP_WAIT_POLICY=" +
          os.environ.get("OMP_WAIT_POLICY", "") + ")."]
open(f"{out}/volume.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
cp "$OUT/volume.md" bench/results/volume.md

# Pictures: our model | flying edges, the same camera.
xrun=()
[ -z "${DISPLAY:-}" ] && command -v xvfb-run > /dev/null && xrun=(xvfb-run -a)
render() { # name fe view up
  local v
  v=$(python3 -c "import json; print(json.load(open('$OUT/$1.json'))['topology']['vertices'])")
  "${xrun[@]}" "$bin/pcl_simplex_render" "$OUT/$1.ply" "$2" -o "bench/results/volume_$1.png" -size 600,600 \
    -view "$3" -up "$4" -labels "pcl_simplex ($v vertices),flying edges" > /dev/null
}
# The CT head's slices run from the top of the skull (z = 0) down to the neck: z points down.
if [ -x "$bin/pcl_simplex_render" ] && render bone "$OUT/fe_bone.ply" 0.6,1,-0.25 0,0,-1; then
  render skin "$OUT/fe_skin.ply" 0.6,1,-0.25 0,0,-1
  render mr "$OUT/fe_mr.ply" 0.5,-1,0.3 0,0,1
else
  echo "volume pictures not rendered (pcl_simplex_render needs an X display or xvfb-run)"
fi
