#!/usr/bin/env bash
# ITK's DeformableSimplexMesh3DFilter and pcl_simplex's Deformer in the same run, one thread, from
# the same initial meshes at 512 to 524,288 vertices (bench/bench_itk_simplex.cpp says how).
# Needs Debian's libinsighttoolkit5-dev (ITK is found only for the benchmarks, never by the
# library); configures build/ with the benchmarks on when the peer is missing.
# Writes out/bench/itk.md. MAX_RESOLUTION=7 stops at 131,072 vertices.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/bin
if [ ! -x "$bin/pcl_simplex_bench_itk" ]; then
  if ! dpkg -s libinsighttoolkit5-dev > /dev/null 2>&1; then
    echo "ITK is not installed: apt-get install libinsighttoolkit5-dev" >&2
    exit 1
  fi
  ./scripts/build.sh -DPCL_SIMPLEX_BUILD_BENCHMARKS=ON
fi
mkdir -p out/bench
OMP_NUM_THREADS=1 "$bin/pcl_simplex_bench_itk" "${MAX_RESOLUTION:-8}" | tee out/bench/itk.md
