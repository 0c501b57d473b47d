#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install the packages, build, reconstruct the bundled
# Stanford bunny sample (36,228 points, no normals) and measure the result.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build.sh
mkdir -p out
./build/bin/pcl_simplex_reconstruct data/bunny_36k.pcd out/bunny_simplex.ply
reference=../shared/data/stanford_bunny/reconstruction/bun_zipper.ply
if [ -f "$reference" ]; then
  ./build/bin/pcl_simplex_evaluate out/bunny_simplex.ply "$reference"
else
  echo "(reference mesh $reference not found: measuring the distance from the input points instead)"
  ./build/bin/pcl_simplex_evaluate out/bunny_simplex.ply -cloud data/bunny_36k.pcd
fi
echo "Result: out/bunny_simplex.ply"
