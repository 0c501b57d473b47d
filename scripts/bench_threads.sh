#!/usr/bin/env bash
# Threads in a pipeline: pcl_simplex_reconstruct on the bundled 36k-point bunny with the default
# thread choice (0: one thread or all, chosen by timing the steps), -threads 1 and -threads 2, on an
# idle machine and with another process keeping one core busy (a shell loop pinned to CPU 0).
# Median wall time of RUNS runs each; writes out/bench/threads.md.
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${RUNS:-3}
OUT=out/bench
mkdir -p "$OUT"
bin=build/bin
[ -x "$bin/pcl_simplex_reconstruct" ] || ./scripts/build.sh
input=data/bunny_36k.pcd

median() { sort -n | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
wall() { # wall seconds of one reconstruction with the given thread option
  local t0 t1
  t0=$(date +%s.%N)
  "$bin/pcl_simplex_reconstruct" "$input" "$OUT/threads.ply" -quiet -allow_intersections -threads "$1" > /dev/null 2>&1
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
measure() { # prints the medians for threads 0, 1, 2
  local row=""
  for t in 0 1 2; do
    local times=()
    for _ in $(seq "$RUNS"); do times+=("$(wall "$t")"); done
    row="$row $(printf '%s\n' "${times[@]}" | median)"
  done
  echo "$row"
}

read -r idle0 idle1 idle2 <<< "$(measure)"
hog_pid=""
cleanup() { [ -n "$hog_pid" ] && kill "$hog_pid" 2> /dev/null || true; }
trap cleanup EXIT
if command -v taskset > /dev/null; then
  taskset -c 0 sh -c 'while :; do :; done' &
else
  sh -c 'while :; do :; done' &
fi
hog_pid=$!
sleep 1
read -r busy0 busy1 busy2 <<< "$(measure)"
cleanup
hog_pid=""

{
  echo "| machine | default (tuned) | -threads 1 | -threads 2 | default / 1 thread |"
  echo "|---|---|---|---|---|"
  printf "| idle | %.2f s | %.2f s | %.2f s | %.2f |\n" "$idle0" "$idle1" "$idle2" "$(echo "$idle0 / $idle1" | bc -l)"
  printf "| one core busy | %.2f s | %.2f s | %.2f s | %.2f |\n" "$busy0" "$busy1" "$busy2" "$(echo "$busy0 / $busy1" | bc -l)"
} | tee "$OUT/threads.md"
