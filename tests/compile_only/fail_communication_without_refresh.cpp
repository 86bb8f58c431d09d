// SPDX-License-Identifier: MIT
// A communication policy must serve both exchange points of the step: one without refresh() (the
// ghosts' stress after the material update) is refused. Positive control: SHATTER_COMPILE_CONTROL.
#include "shatter/solver/communication.hpp"

struct Dummy {};
struct OneExchange {
  static constexpr bool enabled = true;
  static constexpr const char* name = "one-exchange";
  void exchange_kinematics(Dummy&) const {}
#ifdef SHATTER_COMPILE_CONTROL
  void refresh(Dummy&) const {}
#endif
  double min(double x) const {
    return x;
  }
  double sum(double x) const {
    return x;
  }
  bool any(bool b) const {
    return b;
  }
  int rank() const {
    return 0;
  }
  int ranks() const {
    return 1;
  }
};
static_assert(shatter::solver::Communication<OneExchange, Dummy>);
