// SPDX-License-Identifier: MIT
// A type with contains(x) but no bounds() is not ShapeLike (lattice() could not size its
// grid): must not compile. With SHATTER_COMPILE_CONTROL defined it has bounds() and compiles, so
// the file fails for that reason only.
#include "shatter/scene/shape.hpp"

struct Disc {
  bool contains(const shatter::Vec<2>& x) const { return x.norm() <= 1; }
#ifdef SHATTER_COMPILE_CONTROL
  shatter::scene::Box<2> bounds() const {
    return {shatter::Vec<2>(-1, -1), shatter::Vec<2>(1, 1)};
  }
#endif
};
static_assert(shatter::scene::ShapeLike<Disc>);
