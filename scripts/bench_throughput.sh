#!/usr/bin/env bash
# Throughput of one deformation iteration at 2k, 8k, 32k, 128k and 512k vertices with 1 and 2
# threads, each size timed at the same stage of its approach to the data (see
# bench/bench_deformation.cpp), Google Benchmark medians of REPS repetitions (default 3); builds the
# benchmarks into build/ when needed. Writes out/bench/throughput.{json,md}.
set -euo pipefail
cd "$(dirname "$0")/.."
REPS=${REPS:-3}
bin=build/bin
if [ ! -x "$bin/pcl_simplex_bench_deformation" ]; then
  ./scripts/build.sh -DPCL_SIMPLEX_BUILD_BENCHMARKS=ON
fi
mkdir -p out/bench
"$bin/pcl_simplex_bench_deformation" --benchmark_repetitions="$REPS" --benchmark_report_aggregates_only=true \
  --benchmark_format=json ${FILTER:+--benchmark_filter="$FILTER"} 2> /dev/null > out/bench/throughput.json
python3 - <<'PY'
import json
runs = json.load(open("out/bench/throughput.json"))["benchmarks"]
rows = {}
aggregated = any(r.get("run_type") == "aggregate" for r in runs)
for r in runs:
    if (r.get("aggregate_name") != "median") if aggregated else (r.get("run_type") != "iteration"):
        continue
    args = dict(kv.split(":") for kv in r["run_name"].split("/")[1:] if ":" in kv and not kv.startswith("iterations"))
    key = (args["attraction"], args["near"], int(r["vertices"]))
    rows.setdefault(key, {})[args["threads"]] = r
stage = {"0": "approach (mean distance < 0.05)", "1": "near (mean distance < 0.01)"}
force = {"0": "vertex-to-data force", "1": "+ data-to-mesh pull"}
lines = ["| force | stage | vertices | ns / vertex-iteration, 1 thread | 2 threads | 2 threads speed-up | re-queried share | vs 32k (1 thread) |",
         "|---|---|---|---|---|---|---|---|"]
for key in sorted(rows):
    one, two = rows[key].get("1"), rows[key].get("2")
    if one is None or two is None:
        continue
    base = rows.get((key[0], key[1], 32000), {}).get("1")
    ns1 = one["seconds_per_vertex_iteration"] * 1e9
    ns2 = two["seconds_per_vertex_iteration"] * 1e9
    rel = ns1 / (base["seconds_per_vertex_iteration"] * 1e9) if base else float("nan")
    lines.append("| {} | {} | {:,} | {:.0f} | {:.0f} | {:.2f}x | {:.3f} | {:.2f} |".format(
        force[key[0]], stage[key[1]], key[2], ns1, ns2, ns1 / ns2, one["requeried_share"], rel))
open("out/bench/throughput.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
PY
