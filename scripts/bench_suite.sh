#!/usr/bin/env bash
# Benchmark suite (issue 13): on every shared data set with a reference mesh, and on two synthetic
# shapes with exact references, pcl_simplex (defaults, no normals) against PCL's Poisson (depth 8)
# and greedy projection (GP3) on the same input in the same run of pcl_simplex_compare.
#
# Protocol: the peers get normals estimated and consistently oriented by Open3D
# (../shared/tools/normals.py, k = 20) as the input's normal fields; pcl_simplex reads the same
# file and uses its x, y, z only. Every mesh is measured by the repository's evaluator (inside
# pcl_simplex_compare: point-to-triangle, SAMPLES samples per surface, distances divided by the
# reference's bounding-box diagonal); Open3D only estimates the peers' normals.
#
# Writes out/suite/<input>/ (inputs, meshes, results.csv, JSON; not committed) and
# bench/results/suite.md (tables) and bench/results/suite_<input>.png (simplex | Poisson | GP3).
# A step that fails on an input (input preparation, normals, a method, the pictures) is reported
# in the tables; the script goes on with the next input.
#
# Options (environment):
#   SUITE="bunny_10 hand ..."  inputs to run (default: all, in the order below); the tables are
#                              rebuilt from every input that has results under out/suite
#   RUNS=n                     runs of every method (median wall time, largest peak memory; 3)
#   THREADS=t                  threads for every method and the metrics (0 = all cores)
#   SAMPLES=n                  samples per surface for the metrics (200000)
#   TIMEOUT=s                  limit of one input's pcl_simplex_compare run (7200 s)
#   SINGLE_THREAD=0|1          also time every method on one thread (1, default): a second
#                              pcl_simplex_compare run with -threads 1 and 2,000 samples (the
#                              metrics are those of the first run), into out/suite/<input>/threads1;
#                              on a loaded machine OpenMP threads spin while they wait for a core,
#                              so the CPU time of a one-thread run is the steadier measure of work
#   SINGLE_THREAD_ONLY=1       only that timing pass, on the inputs of an earlier run
#   TABLE_ONLY=1               only rebuild the tables and pictures' links from out/suite
set -euo pipefail
cd "$(dirname "$0")/.."
ALL="bunny_10 bunny_full hand igea 3holes fertility fran block comb"
SUITE=${SUITE:-$ALL}
RUNS=${RUNS:-3}
THREADS=${THREADS:-0}
SAMPLES=${SAMPLES:-200000}
SINGLE_THREAD=${SINGLE_THREAD:-1}
TIMEOUT=${TIMEOUT:-7200}
DATA=${DATA:-../shared/data}
TOOLS=${TOOLS:-../shared/tools}
PY=${PY:-/usr/bin/python3} # Debian's Python: numpy and Open3D
OUT=out/suite
RESULTS=bench/results
bin=build/bin
mkdir -p "$OUT" "$RESULTS"
if [ ! -x "$bin/pcl_simplex_compare" ] || [ ! -x "$bin/pcl_simplex_render" ]; then ./scripts/build.sh; fi

# The pictures need an X display: a virtual one when there is none.
xrun=()
[ -z "${DISPLAY:-}" ] && command -v xvfb-run > /dev/null && xrun=(xvfb-run -a)

for name in $SUITE; do
  case " $ALL " in *" $name "*) ;; *) echo "unknown input '$name' (expected one of: $ALL)" >&2; exit 1 ;; esac
done

# prepare NAME DIR: writes DIR/points.pcd (x, y, z) and DIR/reference (the reference's path);
# returns non-zero when the input cannot be made.
prepare() {
  local name=$1 dir=$2
  case $name in
    bunny_10)
      "$bin/pcl_simplex_merge_scans" "$DATA/stanford_bunny/data/bun.conf" "$dir/points.pcd" -every 10 > /dev/null &&
        echo "$DATA/stanford_bunny/reconstruction/bun_zipper.ply" > "$dir/reference" ;;
    bunny_full)
      "$bin/pcl_simplex_merge_scans" "$DATA/stanford_bunny/data/bun.conf" "$dir/points.pcd" > /dev/null &&
        echo "$DATA/stanford_bunny/reconstruction/bun_zipper.ply" > "$dir/reference" ;;
    hand)
      cp "$DATA/hand/hand_50k.pcd" "$dir/points.pcd" && echo "$DATA/hand/hand.ply" > "$dir/reference" ;;
    igea)
      cp "$DATA/igea/igea_50k.pcd" "$dir/points.pcd" && echo "$DATA/igea/igea.ply" > "$dir/reference" ;;
    3holes | fertility)
      cp "$DATA/topology/${name}_50k.pcd" "$dir/points.pcd" && echo "$DATA/topology/$name.off" > "$dir/reference" ;;
    fran)
      # The data window of the organized range image (the 26,460 samples VTK triangulated into
      # fran.g) -> its finite samples, unorganized.
      "$bin/pcl_cyberware2pcd" "$DATA/cyberware_fran/fran_cut" "$dir/organized.pcd" -window > /dev/null &&
        "$PY" scripts/suite_inputs.py finite "$dir/organized.pcd" "$dir/points.pcd" > /dev/null &&
        echo "$DATA/cyberware_fran/fran.g" > "$dir/reference" ;;
    block | comb)
      "$PY" scripts/suite_inputs.py synthetic "$name" "$dir/points.pcd" "$dir/reference.ply" --points 50000 --seed 7 \
        > "$dir/synthetic.txt" && echo "$dir/reference.ply" > "$dir/reference" ;;
  esac
}

# Camera of the pictures (pcl_simplex_render -view/-up): the side each object is best seen from.
view_of() {
  case $1 in
    bunny_10 | bunny_full) echo "-view 0.6,0.35,1 -up 0,1,0" ;;
    hand) echo "-view 0.3,-0.2,1 -up 0,1,0" ;;
    igea) echo "-view 0.4,0.15,1 -up 0,1,0" ;;
    3holes) echo "-view 0.3,0.5,1 -up 0,1,0" ;;
    fertility) echo "-view 0.4,0.3,1 -up 0,1,0" ;;
    fran) echo "-view 0.35,0.1,-1 -up 0,1,0" ;;
    block) echo "-view 0.7,0.5,1 -up 0,1,0" ;;
    comb) echo "-view 0.5,0.6,1 -up 0,1,0" ;;
  esac
}

# record_commit FILE: the commit measured, and the tracked files that differ from it (none for a
# clean measurement; the pictures this run writes to bench/results do not count).
record_commit() {
  { git rev-parse --short HEAD; git diff --name-only HEAD -- . ':!bench/results' | paste -sd' ' | sed 's/^./(uncommitted: &/; s/.$/&)/'; } \
    2> /dev/null | paste -sd' ' | sed 's/ *$//' > "$1" || true
}

# single_thread NAME: the one-thread timing pass (its own folder; failures only cost its columns).
single_thread() {
  local dir=$OUT/$1 code=0
  [ -f "$dir/input.pcd" ] && [ -f "$dir/reference" ] || return 0
  rm -rf "$dir/threads1"
  record_commit "$dir/threads1.commit.txt"
  timeout "$TIMEOUT" "$bin/pcl_simplex_compare" "$dir/input.pcd" -reference "$(cat "$dir/reference")" \
    -out "$dir/threads1" -methods simplex,poisson,gp3 -depth 8 -samples 2000 -threads 1 -runs "$RUNS" -no_png \
    > "$dir/threads1.log" 2>&1 || code=$?
  echo "  one thread: exit $code"
  if [ $code != 0 ] && [ $code != 2 ]; then
    echo "one-thread timing: exit code $code (see $dir/threads1.log)" >> "$dir/steps.txt"
  fi
}

if [ "${SINGLE_THREAD_ONLY:-0}" = 1 ]; then
  for name in $SUITE; do
    echo "== $name (one thread)"
    sed -i '/^one-thread timing:/d' "$OUT/$name/steps.txt" 2> /dev/null || true
    single_thread "$name"
  done
  TABLE_ONLY=1
fi

[ "${TABLE_ONLY:-0}" = 1 ] || for name in $SUITE; do
  dir=$OUT/$name
  echo "== $name"
  rm -rf "$dir" "$RESULTS/suite_$name.png" # nothing of an earlier run stands beside this one's
  mkdir -p "$dir"
  : > "$dir/steps.txt" # one "step: status" line per step that did not succeed
  record_commit "$dir/commit.txt"
  if ! prepare "$name" "$dir" > "$dir/prepare.log" 2>&1; then
    echo "input: preparation failed (see $dir/prepare.log)" | tee -a "$dir/steps.txt"
    continue
  fi
  ref=$(cat "$dir/reference")
  # The reference's own topology and the input's distance to it (the same evaluator).
  "$bin/pcl_simplex_evaluate" "$ref" -cloud "$dir/points.pcd" -json -threads "$THREADS" \
    > "$dir/reference.json" 2> "$dir/reference.log" || echo "reference: evaluation failed (exit $?)" >> "$dir/steps.txt"
  if ! "$PY" "$TOOLS/normals.py" "$dir/points.pcd" "$dir/input.pcd" --knn 20 > "$dir/normals.log" 2>&1; then
    echo "normals: Open3D normals failed (see $dir/normals.log)" | tee -a "$dir/steps.txt"
    continue
  fi
  t0=$(date +%s)
  code=0
  timeout "$TIMEOUT" "$bin/pcl_simplex_compare" "$dir/input.pcd" -reference "$ref" -out "$dir" \
    -methods simplex,poisson,gp3 -depth 8 -samples "$SAMPLES" -threads "$THREADS" -runs "$RUNS" -no_png \
    > "$dir/compare.log" 2>&1 || code=$?
  echo "  compare: exit $code, $(( $(date +%s) - t0 )) s"
  # 0: compared; 2: every method failed (the table is written); else no table (1, 124 timeout, ...).
  if [ $code != 0 ] && [ $code != 2 ]; then
    echo "compare: exit code $code$([ $code = 124 ] && echo " (stopped after TIMEOUT=$TIMEOUT s)") (see $dir/compare.log)" |
      tee -a "$dir/steps.txt"
    continue
  fi
  # Picture: simplex | Poisson | GP3, 400 x 400 per panel, framing the input's bounding box; a
  # method without a mesh is left out of it (its row in the table says why).
  meshes=() labels=()
  for m in simplex poisson gp3; do
    if [ -f "$dir/$m.ply" ]; then
      meshes+=("$dir/$m.ply")
      labels+=("$("$PY" - "$dir/results.csv" "$m" <<'PY'
import csv, sys
rows = {r["method"]: r for r in csv.DictReader(open(sys.argv[1]))}
r = rows.get(sys.argv[2], {})
name = {"simplex": "pcl_simplex", "poisson": "Poisson d8", "gp3": "GP3"}[sys.argv[2]]
try:
    print("%s   Chamfer-L1 %.2e" % (name, float(r["chamfer_l1"])))
except (KeyError, ValueError):
    print(name)
PY
)")
    fi
  done
  if [ ${#meshes[@]} -gt 0 ]; then
    box=$("$PY" scripts/suite_inputs.py box "$dir/points.pcd")
    label_list=$(IFS=,; echo "${labels[*]}")
    # shellcheck disable=SC2046 # the view options are words
    if ! "${xrun[@]}" "$bin/pcl_simplex_render" "${meshes[@]}" -o "$RESULTS/suite_$name.png" -size 400,400 \
      -labels "$label_list" -box "$box" $(view_of "$name") > "$dir/render.log" 2>&1; then
      echo "picture: pcl_simplex_render failed (see $dir/render.log)" | tee -a "$dir/steps.txt"
      rm -f "$RESULTS/suite_$name.png"
    fi
  fi
  if [ "$SINGLE_THREAD" = 1 ]; then single_thread "$name"; fi
done

# shellcheck disable=SC2086 # the inputs are words
python3 scripts/suite_table.py "$OUT" "$RESULTS" $ALL
