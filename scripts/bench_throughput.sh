#!/usr/bin/env bash
# Throughput of one deformation iteration (issue 3) at 2k, 8k, 32k and 128k vertices, Google
# Benchmark medians of 3 repetitions; builds the benchmarks into build/ when needed.
# Writes out/bench/throughput.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/bin
if [ ! -x "$bin/pcl_simplex_bench_deformation" ]; then
  ./scripts/build.sh -DPCL_SIMPLEX_BUILD_BENCHMARKS=ON
fi
mkdir -p out/bench
"$bin/pcl_simplex_bench_deformation" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true \
  --benchmark_format=csv 2> /dev/null > out/bench/throughput.csv
python3 - <<'PY'
import csv
rows = {}
for r in csv.reader(open("out/bench/throughput.csv")):
    if not r or not r[0].startswith("BM_DeformationStep") or not r[0].endswith("_median"):
        continue
    name = r[0]
    n = int(name.split("n:")[1].split("/")[0])
    attraction = name.split("attraction:")[1].split("/")[0]
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[r[4]]
    rows.setdefault(20 * n * n, {})[attraction] = float(r[2]) * scale
lines = ["| vertices | ms per iteration (vertex-to-data force) | ms per iteration (+ data-to-mesh pull) |", "|---|---|---|"]
for v in sorted(rows):
    lines.append("| {:,} | {:.3g} | {:.3g} |".format(v, rows[v].get("0", float("nan")), rows[v].get("1", float("nan"))))
open("out/bench/throughput.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
