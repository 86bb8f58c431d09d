// SPDX-License-Identifier: MIT
#pragma once
#include "shatter/material/point.hpp"
#include "shatter/material/strength/concepts.hpp"

namespace shatter::material {

/// \brief Longitudinal wave speed sqrt((K + 4G/3)/rho0) [m/s] of a model at rest at its reference
/// density, as the model itself reports it (the sound speed the solver's time step uses).
template <StrengthModel Model>
double longitudinal_speed(const Model& model) {
  Point<typename Model::Real> pt;
  pt.rho = model.reference_density();
  typename Model::State st{};
  model.update(pt, st);
  return double(pt.c);
}

}  // namespace shatter::material
