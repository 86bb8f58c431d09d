#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (-Og -g1, assertions on), in
# build-asan/: every test binary and every example program. Any report aborts its test
# (abort_on_error, -fno-sanitize-recover), leaks included.
#
#   scripts/sanitize.sh        CI's set: every test but the long physics runs named in `long`
#                              below (each over a minute under the sanitizers; their code paths
#                              are run by the shorter cases of the same scenes), the benchmarks,
#                              the compile-only and packaging checks and valgrind's (valgrind
#                              cannot run an ASan binary: its tests run in the Release build)
#   scripts/sanitize.sh --all  the same build, every test: the long runs too (about 1.5 h on 2
#                              cores, most of it the two Taylor-bar convergence runs and the
#                              35 us conoid)
#
# -Og -g1, not -O1 -g: measured on tests/bond, it compiles 2.6x faster (37 against 96 s) and runs
# 1.26x slower (49 against 39 s); -O0 compiles no faster than -Og and runs over 10x slower (Eigen
# relies on inlining). -g1 keeps the line tables the reports' stack traces need.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

all=0
[ "${1:-}" = "--all" ] && all=1
jobs=${JOBS:-$(nproc)}
san="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1

# The long physics runs (ctest names; each took 60-2500 s under the sanitizers at -O1 on 2
# cores): CI leaves them to --all.
long=(
  "Conoid at 0.5 mm to 35 us"
  "Conoid, plane-wave variant"
  "Oscillating plate"
  "Deep target, axisymmetric: a rod on a cylinder"
  "Deep target at 1 mm"
  "Jittered lattice"
  "Rubber rings"
  "Flyer plate at 2000 m/s"
  "Flyer-plate spall in 2D plane strain"
  "Taylor bar: friction on the wall"
  "Taylor bar, axisymmetric, default spacing"
  "Taylor bar: axisymmetric and 3D agree"
)
skip="valgrind|_NOT_BUILT"
if [ $all = 0 ]; then
  for t in "${long[@]}"; do skip+="|^${t}"; done
fi
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-Og -g1" -DCMAKE_CXX_FLAGS="$san" \
  -DCMAKE_EXE_LINKER_FLAGS="$san" -DSHATTER_BUILD_EXAMPLES=ON -DSHATTER_BUILD_BENCH=OFF
cmake --build build-asan -j"$jobs"
ctest --test-dir build-asan --output-on-failure -j"$jobs" -LE "bench|compile_only|package|mutants" \
  -E "$skip"
