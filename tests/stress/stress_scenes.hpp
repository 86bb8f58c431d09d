// SPDX-License-Identifier: MIT
#pragma once
// Stability stress scenes (issue 15, item 1), shared by the fast test subset
// (tests/stress/test_stress.cpp) and the full table (bench/stress_table.cpp): Gray, Monaghan &
// Swift's colliding rubber rings and oscillating plate (CMAME 190 (2001) 6641-6662; the set-ups
// as PySPH reproduces them, shared/reference/physics-notes.md section 5 items 2 and 3), the
// flyer plate of examples/flyer_plate at several velocities and spacings, and a jittered
// lattice. Each run reports what a user of an SPH code fears: the health-check verdict (NaN,
// runaway, step collapse), the energy closure, the closest approach of two particles (tensile
// clumping shows as pairs far closer than the lattice spacing) and the fastest particle against
// the impact velocity. SI units throughout.
#include "flyer.hpp"
#include "plate.hpp"
#include "rings.hpp"
#include "stress_common.hpp"
