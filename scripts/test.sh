#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The README's second command: set up a Debian 12 machine, build everything (Release) and run
# the whole test suite. Exits non-zero on any build or test failure.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup-debian.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
# One OpenMP thread a test: ctest already runs nproc tests at once, and OpenMP threads on top of
# that oversubscribe the cores, where libgomp's spinning barriers slowed the longest tests by
# 1.9-4.1x (ctest -j2 on 2 cores, two threads a test against one: the Taylor bar's 3D check
# 219 -> 116 s, its default spacing 110 -> 42 s, the 35 us conoid 128 -> 31 s; the whole ctest
# 473 -> 292 s). Tests of the thread count itself set it in code; OMP_NUM_THREADS=N overrides.
OMP_NUM_THREADS=${OMP_NUM_THREADS:-1} ctest --test-dir build --output-on-failure -j"$(nproc)"
