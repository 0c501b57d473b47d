#!/usr/bin/env bash
# Builds the libFuzzer target of the Cyberware echo parser with clang and runs it for a
# bounded time over the regression corpus test/fuzz/corpus_cyberware.
#
#   FUZZ_SECONDS=60 scripts/run_fuzz.sh
#
# Environment:
#   FUZZ_SECONDS    run time in seconds (default 60)
#   FUZZ_CXX        compiler (default clang++); must support -fsanitize=fuzzer
#   FUZZ_BUILD_DIR  build folder (default <repo>/build-fuzz)
#   FUZZ_REQUIRE    if 1, a missing libFuzzer is an error instead of a skip (exit 0)
# Exit status: 0 = no finding (or skipped), 1 = crash/leak/timeout found, 2 = build error.
# New inputs found during the run go to $FUZZ_BUILD_DIR/corpus_work (the repository corpus
# is only read); crashing inputs go to $FUZZ_BUILD_DIR/artifacts/ -- copy a fixed one into
# test/fuzz/corpus_cyberware/ so that ctest (io.fuzz_corpus_replay) keeps replaying it.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FUZZ_SECONDS="${FUZZ_SECONDS:-60}"
FUZZ_CXX="${FUZZ_CXX:-clang++}"
BUILD_DIR="${FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
CORPUS="$ROOT/test/fuzz/corpus_cyberware"
DICT="$ROOT/test/fuzz/cyberware_echo.dict"

if ! [[ "$FUZZ_SECONDS" =~ ^[0-9]+$ ]] || [ "$FUZZ_SECONDS" -lt 1 ]; then
  echo "run_fuzz.sh: FUZZ_SECONDS='$FUZZ_SECONDS' (expected a positive integer)" >&2
  exit 2
fi

skip() {
  echo "run_fuzz.sh: SKIPPED: $1" >&2
  if [ "${FUZZ_REQUIRE:-0}" = "1" ]; then exit 2; fi
  exit 0
}

# --- does the compiler support libFuzzer? ---------------------------------------------------
command -v "$FUZZ_CXX" >/dev/null 2>&1 || skip "$FUZZ_CXX not found"
probe_dir="$(mktemp -d)"
trap 'rm -rf "$probe_dir"' EXIT
printf '#include <cstddef>\n#include <cstdint>\nextern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n' \
  > "$probe_dir/probe.cpp"
"$FUZZ_CXX" -fsanitize=fuzzer "$probe_dir/probe.cpp" -o "$probe_dir/probe" >/dev/null 2>&1 ||
  skip "$FUZZ_CXX cannot link with -fsanitize=fuzzer"

# --- build (separate project, the main g++ build is untouched) -------------------------------
echo "run_fuzz.sh: building in $BUILD_DIR with $FUZZ_CXX"
if ! cmake -S "$ROOT/test/fuzz" -B "$BUILD_DIR" -DCMAKE_CXX_COMPILER="$FUZZ_CXX" \
       -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$probe_dir/configure.log" 2>&1; then
  cat "$probe_dir/configure.log" >&2
  echo "run_fuzz.sh: configure failed" >&2
  exit 2
fi
if ! cmake --build "$BUILD_DIR" -j2; then
  echo "run_fuzz.sh: build failed" >&2
  exit 2
fi

# --- run --------------------------------------------------------------------------------------
WORK="$BUILD_DIR/corpus_work"
ARTIFACTS="$BUILD_DIR/artifacts"
rm -rf "$WORK"
mkdir -p "$WORK" "$ARTIFACTS"
LOG="$BUILD_DIR/fuzz.log"
echo "run_fuzz.sh: fuzzing for ${FUZZ_SECONDS}s over $CORPUS"
set +e
ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}" \
UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
"$BUILD_DIR/fuzz_cyberware_echo" \
  -max_total_time="$FUZZ_SECONDS" \
  -max_len=8192 \
  -timeout=10 \
  -rss_limit_mb=2048 \
  -dict="$DICT" \
  -artifact_prefix="$ARTIFACTS/" \
  -print_final_stats=1 \
  "$WORK" "$CORPUS" >"$LOG" 2>&1
status=$?
set -e

tail -n 25 "$LOG"
runs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$LOG" | tail -n 1)"
if [ "$status" -ne 0 ]; then
  echo "run_fuzz.sh: FAILURE (libFuzzer exit $status); reproducer(s) in $ARTIFACTS:" >&2
  ls -l "$ARTIFACTS" >&2 || true
  echo "  reproduce: $BUILD_DIR/fuzz_cyberware_echo <file>" >&2
  exit 1
fi
echo "run_fuzz.sh: OK, ${runs:-?} executions in ${FUZZ_SECONDS}s, no crash (log: $LOG)"
