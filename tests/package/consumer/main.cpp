// SPDX-License-Identifier: MIT
// A downstream program composing its own scheme: a 1D elastic SiC flyer hits a SiC target at
// rest (uniaxial strain). Exits 0 when momentum is conserved and the target has taken up the
// momentum of the exact solution. The README shows this file; the package tests compile it.
#include <cmath>
#include <cstdio>

#include <shatter/shatter.hpp>

// Override only the policies that change; the others come from SchemeDefaults.
struct MyScheme : shatter::SchemeDefaults<1> {
  using Kernel = shatter::kernel::CubicSpline;
  using Viscosity = shatter::sph::NoViscosity;
};

int main() {
  using V = shatter::Vec<1>;
  const double dx = 0.1e-3, w = 2e-3, v0 = 100.0;  // spacing [m], flyer thickness [m], [m/s]
  const auto sic = shatter::material::make_elastic(3215.0, 449e9, 0.16);  // rho, E [Pa], nu

  shatter::scene::Body<1> flyer, target;
  flyer.name = "flyer";
  flyer.box = {V::Constant(-w), V::Constant(0.0)};
  flyer.spacing = dx;
  flyer.velocity = V::Constant(v0);
  target.name = "target";
  target.box = {V::Constant(0.0), V::Constant(2 * w)};
  target.spacing = dx;

  shatter::Simulation<MyScheme> sim;
  sim.add_body(flyer, sic);
  const auto tb = sim.add_body(target, sic);
  shatter::observe::EnergyTally<1> tally(1);
  shatter::observe::BodyMeanVelocity target_v(tb);
  const double t_end = 0.1e-6;  // [s]: before any wave meets a free surface (w / C_l = 0.16 us)
  sim.run(t_end, tally, target_v);

  // Exact 1D solution for equal materials: the contact moves at v0/2 and the compressed part
  // of the target grows at C_l = sqrt((K + 4G/3) / rho).
  const double K = sic.eos().bulk_modulus(), G = sic.shear_modulus();          // [Pa]
  const double cl = std::sqrt((K + 4.0 / 3.0 * G) / sic.reference_density());  // [m/s]
  const double exact = 0.5 * v0 * cl * t_end / (2 * w);
  const double p0 = tally.momentum().front()[0], p1 = tally.momentum().back()[0];
  const double vt = target_v.velocity().back();
  std::printf("steps %zu  momentum drift %.2e  target velocity %.3f m/s (exact %.3f)\n",
              sim.step_count(), std::abs(p1 - p0) / p0, vt, exact);
  // Momentum: pair and contact forces are equal and opposite, so only round-off remains.
  // Velocity: 5% leaves room for the front smeared over a smoothing length (0.4% observed).
  const bool ok = std::abs(p1 - p0) <= 1e-12 * p0 && std::abs(vt - exact) <= 0.05 * exact;
  return ok ? 0 : 1;
}
