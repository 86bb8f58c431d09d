#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (-O1, assertions on), in
# build-asan/. Any report aborts its test (abort_on_error, -fno-sanitize-recover), leaks included.
#
#   scripts/sanitize.sh        the unit tests (CI's set: every tests/<module> binary, the flyer
#                              plate, scene and checkpoint tests among them; no examples,
#                              benchmarks, verification, impact or Taylor tiers)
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

if [ $all = 1 ]; then
  examples=ON exclude="bench|compile_only|package"
else
  examples=OFF exclude="verification|impact|taylor|bench|compile_only|example|package"
fi
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_CXX_FLAGS="$san" \
  -DCMAKE_EXE_LINKER_FLAGS="$san" -DSHATTER_BUILD_EXAMPLES=$examples -DSHATTER_BUILD_BENCH=OFF
cmake --build build-asan -j"$jobs"
# valgrind cannot run binaries built with AddressSanitizer: its tests run in the Release build.
ctest --test-dir build-asan --output-on-failure -j"$jobs" -LE "$exclude" -E "valgrind"
