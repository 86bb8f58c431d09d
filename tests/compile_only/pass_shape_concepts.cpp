// SPDX-License-Identifier: MIT
// Shape and a user type with contains(x) and bounds() model ShapeLike; Box does not (it has
// its own lattice overload). lattice() takes any ShapeLike.
#include <type_traits>

#include "shatter/scene/shape.hpp"

namespace {
struct HalfPlane {
  bool contains(const shatter::Vec<2>& x) const { return x[0] < 0; }
  shatter::scene::Box<2> bounds() const { return {shatter::Vec<2>(-1, -1), shatter::Vec<2>(0, 1)}; }
};
}  // namespace

static_assert(shatter::scene::ShapeLike<shatter::scene::Shape<1>>);
static_assert(shatter::scene::ShapeLike<shatter::scene::Shape<2>>);
static_assert(shatter::scene::ShapeLike<shatter::scene::Shape<3, float>>);
static_assert(shatter::scene::ShapeLike<HalfPlane>);
static_assert(shatter::scene::shape_dim_v<HalfPlane> == 2);
static_assert(std::is_same_v<shatter::scene::shape_real_t<shatter::scene::Shape<3, float>>, float>);
static_assert(!shatter::scene::ShapeLike<shatter::scene::Box<2>>);
static_assert(std::is_copy_constructible_v<shatter::scene::Shape<2>>);

[[maybe_unused]] static auto lattice_of_user_shape() {
  return shatter::scene::lattice(HalfPlane{}, 0.1);
}
