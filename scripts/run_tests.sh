#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: packages, build, unit and tool tests (ctest),
# the core-PCL separation check, the core tests under ASan + UBSan, and a bounded fuzzing run.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
./scripts/setup.sh

echo "== core must not include PCL"
if grep -rnE '#\s*include\s*[<"]pcl/' include/pcl_simplex/core src/core; then
  echo "FAIL: the PCL-free core includes a PCL header"; exit 1
fi

echo "== build (Release)"
./scripts/build.sh

echo "== ctest"
ctest_log=$(mktemp)
set +e
(cd build && ctest --output-on-failure -j "$(nproc)" --timeout 900) 2>&1 | tee "$ctest_log"
ctest_rc=${PIPESTATUS[0]}
set -e
passed=$(grep -oE '[0-9]+% tests passed, [0-9]+ tests failed out of [0-9]+' "$ctest_log" | tail -1 || true)
[ "$ctest_rc" -eq 0 ] || { echo "FAIL: ctest"; exit 1; }

echo "== core tests with AddressSanitizer + UndefinedBehaviorSanitizer"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DPCL_SIMPLEX_WITH_PCL=OFF -DPCL_SIMPLEX_BUILD_TOOLS=OFF \
      -DPCL_SIMPLEX_SANITIZE=ON > build-asan.configure.log 2>&1 || { cat build-asan.configure.log; exit 1; }
cmake --build build-asan -j "$(nproc)" --target test_core
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ./build-asan/bin/test_core --gtest_brief=1

echo "== fuzzing the Cyberware echo parser (${FUZZ_SECONDS:-60} s)"
FUZZ_REQUIRE=1 FUZZ_SECONDS=${FUZZ_SECONDS:-60} ./scripts/run_fuzz.sh

total=$(echo "$passed" | grep -oE 'out of [0-9]+' | grep -oE '[0-9]+' || echo 0)
failed=$(echo "$passed" | grep -oE 'passed, [0-9]+' | grep -oE '[0-9]+' || echo 0)
echo "== done in $(( $(date +%s) - start )) s"
echo "ctest: $passed (plus the sanitizer run of the core tests and the fuzzing run)"
echo "tests: $(( total - failed )) passed, $failed failed"
