#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (-O1, assertions on), in
# build-asan/. Any report aborts its test (abort_on_error, -fno-sanitize-recover), leaks included.
#
#   scripts/sanitize.sh        the unit tests (CI's set: every tests/<module> binary but the slow
#                              tiers, the flyer-plate scene and checkpoint tests among them; no
#                              examples, benchmarks, verification, impact, Taylor or stress tiers)
#   scripts/sanitize.sh --all  the whole suite: the examples too (their CLI, scene and material
#                              readers, kill and restart tests) and the verification, impact and
#                              Taylor tiers; on 2 cores this takes about an hour
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

all=0
[ "${1:-}" = "--all" ] && all=1
jobs=${JOBS:-$(nproc)}
san="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1

# The slow tiers (and the stress scenes, which the Release suite runs) are left out of the CI set,
# their binaries not even built: they are most of the sanitised build's time.
slow="verification|impact|taylor|stress"
if [ $all = 1 ]; then
  examples=ON exclude="bench|compile_only|package"
else
  examples=OFF exclude="$slow|bench|compile_only|example|package|mutants"
fi
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS="$san" \
  -DCMAKE_EXE_LINKER_FLAGS="$san" -DSHATTER_BUILD_EXAMPLES=$examples -DSHATTER_BUILD_BENCH=OFF
if [ $all = 1 ]; then
  cmake --build build-asan -j"$jobs"
else
  targets=()
  for t in tests/*/test_*.cpp; do
    module=$(basename "$(dirname "$t")")
    [[ $module =~ ^($slow)$ ]] || targets+=("$(basename "$t" .cpp)")
  done
  echo "sanitize: building ${targets[*]}"
  cmake --build build-asan -j"$jobs" --target "${targets[@]}"
fi
# valgrind cannot run binaries built with AddressSanitizer: its tests run in the Release build.
# A test binary left unbuilt (the slow tiers) appears as a <name>_NOT_BUILT placeholder: skipped.
ctest --test-dir build-asan --output-on-failure -j"$jobs" -LE "$exclude" -E "valgrind|_NOT_BUILT"
