#!/usr/bin/env bash
# Fits of millions of points: SIZES points (default 1, 3 and 10 million) sampled uniformly by area
# on shared igea.ply at run time (out/large/, not committed; scripts/suite_inputs.py sample, with
# the triangles' normals for the peers), reconstructed by pcl_simplex with its defaults and, up to
# POISSON_MAX points (default 3 million; 0 for none), by PCL's Poisson at depth 10 given the exact
# normals, through pcl_simplex_compare (each method in a child process: wall time, peak memory);
# Chamfer-L1 and HD95 against igea.ply on SAMPLES surface samples. Writes out/bench/large.md.
set -euo pipefail
cd "$(dirname "$0")/.."
SIZES=${SIZES:-"1000000 3000000 10000000"}
POISSON_MAX=${POISSON_MAX:-3000000}
SAMPLES=${SAMPLES:-1000000}
REF=${REF:-../shared/data/igea/igea.ply}
PY=/usr/bin/python3
bin=build/bin
[ -x "$bin/pcl_simplex_compare" ] || ./scripts/build.sh
[ -f "$REF" ] || { echo "missing $REF (the shared data)" >&2; exit 1; }
OUT=out/large
mkdir -p "$OUT" out/bench
for n in $SIZES; do
  input=$OUT/igea_$n.pcd
  [ -f "$input" ] || "$PY" scripts/suite_inputs.py sample "$REF" "$input" --points "$n" --normals
  methods=simplex
  [ "$n" -le "$POISSON_MAX" ] && methods=simplex,poisson
  echo "== $n points: $methods"
  code=0
  "$bin/pcl_simplex_compare" "$input" -reference "$REF" -out "$OUT/$n" -methods "$methods" -depth 10 \
    -samples "$SAMPLES" -no_png > "$OUT/$n.log" 2>&1 || code=$?
  echo "  exit $code"
done
"$PY" - "$OUT" $SIZES <<'PY'
import csv, os, sys
out, sizes = sys.argv[1], sys.argv[2:]
lines = ["| points | method | Chamfer-L1 | HD95 | vertices | boundary edges | wall time (s) | peak memory (MB) |",
         "|---|---|---|---|---|---|---|---|"]
for n in sizes:
    path = os.path.join(out, n, "results.csv")
    if not os.path.exists(path):
        lines.append("| {:,} | (no result: see {}/{}.log) | | | | | | |".format(int(n), out, n))
        continue
    for r in csv.DictReader(open(path)):
        name = {"simplex": "pcl_simplex (defaults)", "poisson": "PCL Poisson depth 10 (exact normals)"}.get(r["method"], r["method"])
        def f(key, fmt):
            try:
                return fmt.format(float(r[key]))
            except (KeyError, ValueError):
                return r.get(key, "") or "failed"
        lines.append("| {:,} | {} | {} | {} | {} | {} | {} | {} |".format(
            int(n), name, f("chamfer_l1", "{:.3e}"), f("hd95", "{:.3e}"), f("vertices", "{:,.0f}"),
            f("boundary_edges", "{:,.0f}"), f("time_s", "{:.1f}"), f("peak_mb", "{:,.0f}")))
open("out/bench/large.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
