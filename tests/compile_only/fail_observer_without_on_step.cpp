// SPDX-License-Identifier: MIT
// An observer handed to Simulation::run must have on_step(sim): one with only on_start is
// refused with the driver's message. Positive control: SHATTER_COMPILE_CONTROL adds on_step.
#include "shatter/scene/body.hpp"
#include "shatter/solver/simulation.hpp"

struct OnlyStart {
  template <class Sim>
  void on_start(const Sim&) {}
#ifdef SHATTER_COMPILE_CONTROL
  template <class Sim>
  void on_step(const Sim&) {}
#endif
};
void run_it(shatter::Simulation<shatter::SchemeDefaults<1>>& sim) {
  OnlyStart o;
  sim.run(1e-6, o);
}
