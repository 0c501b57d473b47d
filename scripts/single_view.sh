#!/usr/bin/env bash
# Single views (issue: tools and inputs that never surprise): pcl_simplex_reconstruct with its
# defaults on PCL's single-frame clouds (an unorganized one-sided scan, a Kinect frame and a stereo
# frame of a table scene, both organized pinhole range images), then pcl_simplex_evaluate -cloud:
# distance from every input point to the result (fractions of the cloud's bounding-box diagonal),
# crossings, boundary loops, exit code and wall time. BEFORE=path/to/another/pcl_simplex_reconstruct
# adds its rows (e.g. an older build) on the same inputs in the same run.
# Writes bench/results/single_view.md and, with xvfb-run, bench/results/single_view.png (the table
# scene, next to BEFORE's).
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${DATA:-../shared/data}
OUT=out/single_view
RESULTS=bench/results
mkdir -p "$OUT" "$RESULTS"
bin=build/bin
[ -x "$bin/pcl_simplex_reconstruct" ] || ./scripts/build.sh
inputs=(milk frame_20121214T142255.814212 table_scene_mug_stereo_textured)

# run LABEL BINARY NAME: fit NAME with BINARY, then its metrics as JSON next to the log.
run() {
  local label=$1 exe=$2 name=$3 t0 t1 code=0
  t0=$(date +%s.%N)
  "$exe" "$DATA/pcl_test/$name.pcd" "$OUT/$label.$name.ply" -quiet > "$OUT/$label.$name.log" 2>&1 || code=$?
  t1=$(date +%s.%N)
  echo "$code $(echo "$t1 - $t0" | bc -l)" > "$OUT/$label.$name.run"
  if [ -f "$OUT/$label.$name.ply" ]; then
    "$bin/pcl_simplex_evaluate" "$OUT/$label.$name.ply" -cloud "$DATA/pcl_test/$name.pcd" -json 2> /dev/null \
      > "$OUT/$label.$name.json" || true
  fi
}
labels=(current)
for name in "${inputs[@]}"; do
  rm -f "$OUT/current.$name.ply" "$OUT/before.$name.ply"
  run current "$bin/pcl_simplex_reconstruct" "$name"
  if [ -n "${BEFORE:-}" ]; then
    run before "$BEFORE" "$name"
  fi
done
[ -n "${BEFORE:-}" ] && labels+=(before)

python3 - "$OUT" "$RESULTS/single_view.md" "${labels[@]}" -- "${inputs[@]}" <<'PY'
import json, os, re, sys
out, md = sys.argv[1], sys.argv[2]
rest = sys.argv[3:]
labels, names = rest[:rest.index("--")], rest[rest.index("--") + 1:]
lines = ["| input | build | start | cloud -> mesh mean / median / p95 (x 1e-3 diagonal) | self-intersecting pairs | boundary loops | output vertices | exit | wall (s) |",
         "|---|---|---|---|---|---|---|---|---|"]
for name in names:
    for label in labels:
        code, wall = open(f"{out}/{label}.{name}.run").read().split()
        log = open(f"{out}/{label}.{name}.log").read()
        m = re.search(r"started from (an? [a-z ]+?)(?: over| draped|:|\n)", log)
        start = m.group(1) if m else "?"
        if "fitted along them" in log:
            start += ", fitted along the rays"
        j = f"{out}/{label}.{name}.json"
        if os.path.exists(j) and os.path.getsize(j) > 0:
            e = json.load(open(j))
            t = e.get("topology", {})
            d = f"{1e3 * e['mean']:.2f} / {1e3 * e['median']:.2f} / {1e3 * e['p95']:.2f}"
            row = [d, str(t.get("self_intersecting_pairs", "?")), str(t.get("boundary_loops", "?")), str(t.get("vertices", "?"))]
        else:
            row = ["no output", "", "", ""]
        lines.append(f"| {name} | {label} | {start} | " + " | ".join(row) + f" | {code} | {float(wall):.2f} |")
open(md, "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY

# The table scene from near its camera (at the origin, looking along +z, image y down), next to the
# BEFORE build's result when there is one.
table=table_scene_mug_stereo_textured
if command -v xvfb-run > /dev/null && [ -f "$OUT/current.$table.ply" ]; then
  meshes=("$OUT/current.$table.ply") labels="table scene (this build)"
  if [ -f "$OUT/before.$table.ply" ]; then
    meshes+=("$OUT/before.$table.ply")
    labels="$labels,table scene (BEFORE)"
  fi
  xvfb-run -a "$bin/pcl_simplex_render" "${meshes[@]}" -o "$RESULTS/single_view.png" -view 0.35,-0.3,-1 -up 0,-1,0 \
    -size 640,520 -labels "$labels" > /dev/null 2>&1 || echo "no picture (pcl_simplex_render failed)" >&2
fi
