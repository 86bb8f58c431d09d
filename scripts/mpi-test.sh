#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The MPI build (-DSHATTER_MPI=ON: the MPI communication policy, solver/mpi.hpp) and its tests,
# each under mpirun: the policy against one process on 1, 2 and 3 ranks (tests/mpi), and the
# flyer_plate, deep_target, taylor_bar and conoid examples on 2 ranks against 1. Builds only what they
# need (flyer_plate with its default kernel and --dim 2 only), in build-mpi.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup-debian.sh
cmake -S . -B build-mpi -DCMAKE_BUILD_TYPE=Release -DSHATTER_MPI=ON -DSHATTER_BUILD_BENCH=OFF \
  -DSHATTER_FLYER_ALL_KERNELS=OFF \
  -DSHATTER_FLYER_ALL_DIMS=OFF
# shatter_mpi_checks: mpi_flyer_plate and the four examples, built side by side.
cmake --build build-mpi -j"$(nproc)" --target shatter_mpi_checks
# Label exactly "mpi" (a bare regex would match compile_only too). One OpenMP thread a rank.
OMP_NUM_THREADS=1 ctest --test-dir build-mpi -L '^mpi$' --output-on-failure
