#!/usr/bin/env bash
# The refinement's noise stop (RefinementParams::noise_stop, tool -refine_noise): on the suite's
# inputs, pcl_simplex with its default budget and with a budget of BIG vertices (a bound the data
# does not need), each with the stop (default) and without it (-refine_noise 0). Reports the
# vertices, whether refinement stopped at the noise, the data's noise deviation, Chamfer-L1 and
# HD95 against the reference (pcl_simplex_evaluate, x 1e-3 of its diagonal) and the wall time of
# one run.
#
# Needs the suite's inputs (out/suite/<input>/points.pcd and reference): run
# `SUITE="<input>" ./scripts/bench_suite.sh` first for those missing.
# Options (environment): INPUTS="bunny_full bunny_10 hand igea", BIG=80000.
# Writes bench/results/noise_stop.md.
set -euo pipefail
cd "$(dirname "$0")/.."
INPUTS=${INPUTS:-"bunny_full bunny_10 hand igea"}
BIG=${BIG:-80000}
bin=build/bin
[ -x "$bin/pcl_simplex_reconstruct" ] && [ -x "$bin/pcl_simplex_evaluate" ] || ./scripts/build.sh
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out=bench/results/noise_stop.md
rows=()
# The commit of the code measured: the last one that changed the library or the tools (+ "plus
# changes" when they have uncommitted changes).
code=$(git log -1 --format=%h -- src include tools CMakeLists.txt)
git diff --quiet HEAD -- src include tools CMakeLists.txt || code="$code plus uncommitted changes"
for name in $INPUTS; do
  dir=out/suite/$name
  if [ ! -f "$dir/points.pcd" ] || [ ! -f "$dir/reference" ]; then
    echo "skipping $name: no $dir/points.pcd (run SUITE=\"$name\" ./scripts/bench_suite.sh)" >&2
    continue
  fi
  reference=$(cat "$dir/reference")
  for budget in 0 "$BIG"; do
    for stop in default 0; do
      args=(-max_vertices "$budget")
      [ "$stop" = 0 ] && args+=(-refine_noise 0)
      log=$tmp/run.log
      start=$(date +%s.%N)
      if ! "$bin/pcl_simplex_reconstruct" "$dir/points.pcd" "$tmp/mesh.ply" "${args[@]}" > "$log" 2>&1; then
        rows+=("| $name | ${budget/#0/default} | ${stop/#0/off} | failed | | | | | |")
        continue
      fi
      end=$(date +%s.%N)
      vertices=$(sed -n 's/.*ply: \([0-9]*\) simplex vertices.*/\1/p' "$log")
      sigma=$(sed -n 's/.*noise deviation of the data \([0-9.e+-]*\) .*/\1/p' "$log")
      stopped=$(grep -q "refinement stopped below the budget" "$log" && echo yes || echo no)
      ev=$("$bin/pcl_simplex_evaluate" "$tmp/mesh.ply" "$reference" -no_selfint 2>&1)
      chamfer=$(echo "$ev" | awk '/chamfer-L1/ {printf "%.4g", $2 * 1000}')
      hd95=$(echo "$ev" | awk '$1 == "hd95" {printf "%.4g", $2 * 1000}')
      seconds=$(echo "$end - $start" | bc | awk '{printf "%.2f", $1}')
      label_budget=$budget; [ "$budget" = 0 ] && label_budget="from the data"
      label_stop=$stop; [ "$stop" = 0 ] && label_stop="off (-refine_noise 0)"
      rows+=("| $name | $label_budget | $label_stop | $vertices | $stopped | $sigma | $chamfer | $hd95 | $seconds |")
      echo "${rows[-1]}"
    done
  done
done
{
  echo "# Refinement's noise stop"
  echo
  echo "Measured with the code of $code by \`scripts/bench_noise_stop.sh\` (one run each)."
  echo
  echo "| input | -max_vertices | noise stop | simplex vertices | stopped at the noise | noise deviation | Chamfer-L1 (1e-3 diag) | HD95 (1e-3 diag) | wall s |"
  echo "|---|---|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
} > "$out.tmp"
mv "$out.tmp" "$out"
echo "wrote $out"
