// SPDX-License-Identifier: MIT
// A scheme must name every policy the driver uses: one that hides Materials (here by naming it
// something else) is not a Scheme. Positive control: SHATTER_COMPILE_CONTROL keeps Materials.
#include "shatter/solver/scheme.hpp"

struct Base : shatter::SchemeDefaults<2> {};
struct NoMaterials {
  static constexpr int dim = 2;
  using Real = double;
  using Kernel = Base::Kernel;
  using NeighbourSearch = Base::NeighbourSearch;
  using Interaction = Base::Interaction;
  using Correction = Base::Correction;
  using Viscosity = Base::Viscosity;
  using Hourglass = Base::Hourglass;
  using ArtificialStress = Base::ArtificialStress;
  using Contact = Base::Contact;
  using Bonds = Base::Bonds;
  using Boundaries = Base::Boundaries;
  using Integrator = Base::Integrator;
  using Formulation = Base::Formulation;
  using Communication = Base::Communication;
#ifdef SHATTER_COMPILE_CONTROL
  using Materials = Base::Materials;
#else
  using Material = Base::Materials;
#endif
};
static_assert(shatter::Scheme<NoMaterials>);
