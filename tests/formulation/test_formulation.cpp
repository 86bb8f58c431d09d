// SPDX-License-Identifier: MIT
// Formulations: the axisymmetric (r-z) particles against exact kinematics, exact static stress
// fields of cylindrical elasticity, the energy identity of the semi-discrete equations, axial
// momentum, and the 1D exact pulse on the axis of a disc-on-disc plate impact.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "shatter/analysis/plate_impact.hpp"
#include "shatter/analysis/signal.hpp"
#include "shatter/boundary/rigid_wall.hpp"
#include "shatter/boundary/symmetry_plane.hpp"
#include "shatter/contact/penalty.hpp"
#include "shatter/formulation/axisymmetric.hpp"
#include "shatter/material/strength/elastic.hpp"
#include "shatter/observe/energies.hpp"
#include "shatter/scene/body.hpp"
#include "shatter/solver/simulation.hpp"

using namespace shatter;

namespace {
// SiC of the chapter (section 7.4): rho 3215 kg/m^3, E 449 GPa, nu 0.16.
constexpr double rho_sic = 3215.0, E_sic = 449e9, nu_sic = 0.16;
const auto sic = material::make_elastic(rho_sic, E_sic, nu_sic);
// Longitudinal wave speed of isotropic elasticity, sqrt(E(1-nu)/((1+nu)(1-2nu)rho)), written
// here from E, nu, rho (not taken from the model under test): 12195.2 m/s.
const double cl_sic = std::sqrt(E_sic * (1 - nu_sic) / ((1 + nu_sic) * (1 - 2 * nu_sic) * rho_sic));
const double G_sic = E_sic / (2 * (1 + nu_sic));

using Axi = formulation::Axisymmetric;

/// r-z with the axis as a symmetry plane; no viscosity (the kinematic and static checks want the
/// stress divergence alone).
struct AxiBare : SchemeDefaults<2> {
  using Formulation = Axi;
  using Viscosity = sph::NoViscosity;
  using Boundaries = boundary::SymmetryPlanes<2, double, Axi>;
  using Contact = contact::BasicPenaltyContact<Axi>;
};
/// ... and as a solver runs it: viscosity and penalty contact.
struct AxiFull : SchemeDefaults<2> {
  using Formulation = Axi;
  using Boundaries = boundary::SymmetryPlanes<2, double, Axi>;
  using Contact = contact::BasicPenaltyContact<Axi>;
};

/// A solid cylinder 0 <= r <= R, 0 <= z <= H on the axis (mirror ghosts across r = 0), or a
/// hollow one a <= r <= R (no ghosts), set up and evaluated.
template <class S>
void cylinder(Simulation<S>& sim, double a, double R, double H, double s) {
  if (a == 0.0) sim.boundaries.add({Vec<2>(0, 0), Vec<2>(1, 0)});
  sim.add_body(scene::box_body<2>("cylinder", Vec<2>(a, 0), Vec<2>(R, H), s), sic);
}

/// Sets particle i's stress to the cylindrical components (rr, zz, tt, rz) [Pa] (tension
/// positive): p = -tr/3 and the deviator S.
template <class PS>
void set_stress(PS& ps, std::size_t i, double srr, double szz, double stt, double srz) {
  const double p = -(srr + szz + stt) / 3.0;
  ps.p[i] = p;
  ps.S[i].c = {srr + p, szz + p, stt + p, srz};
}

/// Accelerations of the stress set on the owned particles by hand: ghosts mirrored, stress
/// factors formed again, pair pass 2 and the formulation's source (solver::forces).
template <class S>
void forces_of_set_stress(Simulation<S>& sim) {
  auto& st = sim.state();
  auto& ps = st.particles;
  const auto& C = st.template get<field::Correction>();
  auto& A = st.template get<field::StressFactor>();
  for (std::size_t i = 0; i < st.owned(); ++i)
    A[i] = sph::stress_factor<typename S::Correction>(ps, i, C[i]);
  solver::boundary_exchange_kinematics(st, sim);
  solver::boundary_refresh(st, sim);
  solver::forces(st, sim, 0.0);
}
}  // namespace

TEST_CASE("Axisymmetric: particle masses are per radian and need r > 0", "[formulation]") {
  const Vec<2> x(0.25e-3, 1e-3);
  CHECK(Axi::particle_mass(3215.0, 0.5e-3, x) == Approx(3215.0 * 0.25e-3 * 0.25e-6));
  CHECK_THROWS_WITH(Axi::particle_mass(3215.0, 0.5e-3, Vec<2>(0.0, 1e-3)),
                    Catch::Contains("radius r of a particle"));
  // The whole ring: 2 pi sum m = rho pi R^2 H for a lattice cylinder (midpoint rule in r is
  // exact for the linear weight r).
  Simulation<AxiBare> sim;
  cylinder(sim, 0.0, 2e-3, 1e-3, 0.1e-3);
  double m = 0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) m += sim.particles().m[i];
  CHECK(2 * M_PI * m == Approx(rho_sic * M_PI * 4e-6 * 1e-3).epsilon(1e-12));
}

TEST_CASE("Axisymmetric: a uniformly expanding cylinder has the exact 3D strain rates",
          "[formulation]") {
  // v = (a r, b z): D = diag(a, b, a) in (r, z, theta), the hoop rate v_r / r = a. One step of dt
  // from zero stress drifts the particles to (1 + a dt) r, (1 + b dt) z, where the field is still
  // linear with rates a' = a / (1 + a dt), b' = b / (1 + b dt); the elastic deviator is then
  // 2 G dt dev(D'), at every particle: the axis row (its ghosts across r = 0), the free surfaces
  // (the corrected gradient is exact for linear fields there too) and the interior.
  const double a = 200.0, b = -120.0, dt = 2e-9;
  Simulation<AxiBare> sim;
  cylinder(sim, 0.0, 2e-3, 1.5e-3, 0.1e-3);
  auto& ps = sim.particles();
  for (std::size_t i = 0; i < ps.size(); ++i) ps.v[i] = Vec<2>(a * ps.x[i][0], b * ps.x[i][1]);
  sim.initialise();
  sim.step(dt);
  const double ar = a / (1 + a * dt), bz = b / (1 + b * dt), tr = 2 * ar + bz;
  const double Srr = 2 * G_sic * dt * (ar - tr / 3), Szz = 2 * G_sic * dt * (bz - tr / 3),
               Stt = 2 * G_sic * dt * (ar - tr / 3);
  double worst = 0;
  for (std::size_t i = 0; i < sim.owned(); ++i) {
    const auto& c = ps.S[i].c;
    worst = std::max(
        {worst, std::abs(c[0] - Srr), std::abs(c[1] - Szz), std::abs(c[2] - Stt), std::abs(c[3])});
  }
  // Measured ~1e-9 of |S_zz| (round-off of the correction's inverse).
  CHECK(worst < 1e-6 * std::abs(Szz));
  // Without the hoop rate S_tt would be 2G dt (0 - tr'/3): a third of the scale apart.
  CHECK(std::abs(Stt - 2 * G_sic * dt * (-(ar + bz) / 3)) > 0.3 * std::abs(Szz));
}

TEST_CASE("Axisymmetric: the spinning-disc stress field gives a_r = -omega^2 r everywhere",
          "[formulation]") {
  // A disc of radius R spinning at omega (plane stress, Timoshenko & Goodier 1970, section 32):
  //   s_rr = (3 + nu)/8 rho w^2 (R^2 - r^2),  s_tt = rho w^2/8 [(3 + nu) R^2 - (1 + 3 nu) r^2],
  // s_zz = s_rz = 0, in equilibrium with the centripetal acceleration: the cylindrical
  // divergence (1/rho)[d s_rr/dr + (s_rr - s_tt)/r] = -w^2 r, for every nu. Set on a disc at
  // rest, the momentum equation must give exactly that acceleration: the pair pass supplies
  // d s_rr/dr + s_rr/r and the hoop source -s_tt/r. The surfaces z = 0, H and r = R are
  // traction-free in this field, but SPH's uncorrected divergence is inconsistent within a
  // kernel of a free surface: checked on particles more than 2h from z = 0, H and r = R.
  const double R = 3e-3, H = 3e-3, s = 0.1e-3, w = 2.0e4;  // omega [rad/s]
  Simulation<AxiBare> sim;
  cylinder(sim, 0.0, R, H, s);
  sim.initialise();
  auto& ps = sim.particles();
  const double k = rho_sic * w * w / 8;
  for (std::size_t i = 0; i < sim.owned(); ++i) {
    const double r = ps.x[i][0];
    set_stress(ps, i, k * (3 + nu_sic) * (R * R - r * r), 0.0,
               k * ((3 + nu_sic) * R * R - (1 + 3 * nu_sic) * r * r), 0.0);
  }
  forces_of_set_stress(sim);
  const double h = 1.2 * s, margin = 2 * h;
  double worst = 0, worst_axis = 0, hoop = 0;
  for (std::size_t i = 0; i < sim.owned(); ++i) {
    const double r = ps.x[i][0], z = ps.x[i][1];
    if (r > R - margin || z < margin || z > H - margin) continue;
    const double err = (ps.a[i] - Vec<2>(-w * w * r, 0.0)).norm() / (w * w * R);
    worst = std::max(worst, err);
    if (r < s) worst_axis = std::max(worst_axis, err);
    hoop = std::max(hoop, std::abs(ps.S[i].c[2] - ps.p[i]) / (rho_sic * r) / (w * w * R));
  }
  INFO("worst " << worst << ", on the axis row " << worst_axis << ", hoop term " << hoop);
  // Measured: exact to 4e-14 of w^2 R on the interior, the axis row included (the field is
  // quadratic, the lattice regular); the hoop term alone is 24 w^2 R at r = s/2, so a sign
  // error, a missing term, ghosts of mass +m or the plain mirror R A R of the stress factor
  // (which leave 12-15 w^2 R on the first row) fail by that much.
  CHECK(worst < 1e-9);
  CHECK(hoop > 10.0);
}

TEST_CASE("Axisymmetric: an axial stress gradient accelerates the axis as the rest",
          "[formulation]") {
  // s_zz = k z (H - z) / H (s_rr = s_tt = s_rz = 0; the ends z = 0, H traction-free): the
  // cylindrical divergence is (0, k (H - 2z) / H), so every particle away from the ends
  // accelerates at k (H - 2z) / (rho H) along z, those on the axis rows too. (A ghost stress
  // factor mirrored along z instead of continued, A R, gets the axis rows wrong by half the
  // gradient: the axis column then lags behind a plate-impact front.) Measured 7e-14 of the
  // largest acceleration: the pair forces' axial residual, which the axial-momentum balance
  // would take back from the axis rows, is zero to round-off for this traction-free field.
  const double R = 2e-3, H = 3e-3, s = 0.1e-3, k = 4e8;  // s_zz up to 100 MPa
  Simulation<AxiBare> sim;
  cylinder(sim, 0.0, R, H, s);
  sim.initialise();
  auto& ps = sim.particles();
  for (std::size_t i = 0; i < sim.owned(); ++i) {
    const double z = ps.x[i][1];
    set_stress(ps, i, 0.0, k * z * (H - z) / H, 0.0, 0.0);
  }
  forces_of_set_stress(sim);
  const double margin = 2 * 1.2 * s, scale = k / (rho_sic * H);  // |a_z| <= scale H
  double worst = 0, worst_axis = 0;
  for (std::size_t i = 0; i < sim.owned(); ++i) {
    const double r = ps.x[i][0], z = ps.x[i][1];
    if (r > R - margin || z < margin || z > H - margin) continue;
    const double az = k * (H - 2 * z) / (rho_sic * H);
    const double err = (ps.a[i] - Vec<2>(0.0, az)).norm() / (scale * H);
    worst = std::max(worst, err);
    if (r < s) worst_axis = std::max(worst_axis, err);
  }
  INFO("worst " << worst << ", axis row " << worst_axis);
  CHECK(worst < 1e-9);
}

TEST_CASE("Axisymmetric: a thick tube under the Lame field is in equilibrium", "[formulation]") {
  // Lame (Timoshenko & Goodier 1970, section 28): s_rr = A - B/r^2, s_tt = A + B/r^2, s_zz = 2 nu A
  // (plane strain) has zero cylindrical divergence. Radial and hoop stresses differ by 2B/r^2,
  // so a hoop source that used s_rr, or the plane-strain divergence without the 1/r terms,
  // gives accelerations of order B/(rho r^3).
  const double a = 2e-3, R = 5e-3, H = 3e-3, s = 0.1e-3;
  const double A = 1e8, B = 1e8 * 9e-6;  // B/r^2 = 100 MPa at r = 3 mm
  Simulation<AxiBare> sim;
  cylinder(sim, a, R, H, s);
  sim.initialise();
  auto& ps = sim.particles();
  for (std::size_t i = 0; i < sim.owned(); ++i) {
    const double r = ps.x[i][0];
    set_stress(ps, i, A - B / (r * r), 2 * nu_sic * A, A + B / (r * r), 0.0);
  }
  forces_of_set_stress(sim);
  const double h = 1.2 * s, margin = 2 * h;
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < sim.owned(); ++i) {
    const double r = ps.x[i][0], z = ps.x[i][1];
    if (r < a + margin || r > R - margin || z < margin || z > H - margin) continue;
    const double term = 2 * B / (rho_sic * r * r * r);  // (s_rr - s_tt)/(rho r)
    worst = std::max(worst, ps.a[i].norm() / term);
    scale = std::max(scale, term);
  }
  INFO("worst |a| / (2B / (rho r^3)): " << worst);
  CHECK(scale > 0);
  CHECK(worst < 0.01);  // measured 4.0e-3 (the 1/r^2 field is not quadratic: truncation)
}

TEST_CASE("Axisymmetric: the forces do exactly the work of the stress power, hoop included",
          "[formulation]") {
  // The semi-discrete equations are variational (pair_rates.hpp; axisymmetric.hpp): for any
  // velocities and stresses, sum m v . a = - sum m sigma : D / rho with D the 3x3 rate the
  // material sees, D_tt = v_r / r included. Smooth fields on a tube: exact to round-off. On a
  // solid cylinder the forces across the axis are the consistent ones, not the variational
  // partner (axisymmetric.hpp): the identity holds to the truncation error there.
  // Relative defect |work + power| / |power| of a cylinder (inner radius a_in) at spacing s.
  const auto defect = [](double a_in, double s) {
    Simulation<AxiBare> sim;
    cylinder(sim, a_in, 2e-3, 1.5e-3, s);
    auto& ps = sim.particles();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const double r = ps.x[i][0], z = ps.x[i][1];
      ps.v[i] = Vec<2>(r * (50 + 30 * std::sin(3e3 * z)), 20 * std::cos(2e3 * r));
    }
    sim.initialise();
    for (std::size_t i = 0; i < sim.owned(); ++i) {
      const double r = ps.x[i][0] / 2e-3, z = ps.x[i][1] / 1.5e-3;  // smooth fields (1 mm scale)
      set_stress(ps, i, 1e8 * (1 - r * r + 0.3 * z), 1e8 * (0.5 + z * z), 1e8 * (1 - 0.5 * r * r),
                 5e7 * r * (1 - z));
    }
    forces_of_set_stress(sim);
    const auto& st = sim.state();
    const auto& C = st.template get<field::Correction>();
    double work = 0, power = 0;
    for (std::size_t i = 0; i < sim.owned(); ++i) {
      const Mat<2> L = sph::velocity_gradient_with<kernel::WendlandC2>(ps, st.pairs, &C[i],
                                                                       sph::UnitWeights{}, i);
      const Mat3<double> L3 = Axi::velocity_gradient(L, ps.x[i], ps.v[i]);
      const Mat3<double> sigma = ps.S[i].matrix() - ps.p[i] * Mat3<double>::Identity();
      power += ps.m[i] * sigma.cwiseProduct(0.5 * (L3 + L3.transpose())).sum() / ps.rho[i];
      work += ps.m[i] * ps.v[i].dot(ps.a[i]);
    }
    return std::abs(work + power) / std::abs(power);
  };
  const double tube = defect(1e-3, 0.1e-3);
  const double solid = defect(0.0, 0.1e-3), solid_fine = defect(0.0, 0.05e-3);
  INFO("tube " << tube << "; solid " << solid << " at 0.1 mm, " << solid_fine << " at 0.05 mm");
  CHECK(tube < 1e-12);
  // Measured 5.5e-3 and 4.0e-4: a truncation error of the axis rows, falling with the spacing.
  CHECK(solid < 1e-2);
  CHECK(solid_fine < 0.25 * solid);
}

TEST_CASE(
    "Axisymmetric: the axis meets a wall as a plane of symmetry in equilibrium, not on a "
    "one-sided support",
    "[formulation]") {
  // An isotropic stress -p in a solid cylinder is in equilibrium: its cylindrical divergence is
  // zero and the traction on z = 0 is the wall's. With the wall z = 0 as a plane of symmetry the
  // wall row has an interior row's support, and every particle off the free surfaces r = R and
  // z = H (more than 2h away) must have a = 0, the corner at the axis and the wall included.
  // On a one-sided support instead (the penalty wall's row, a free end), the weight's third
  // moment makes the corner particle's correction nearly singular (formulation/axisymmetric.hpp):
  // measured a_z = +1.9 p / (rho s) into the body and a_r = -0.69 p / (rho s) at r = s/2 (-1.4
  // p / (rho s) out of the body and |a_r| <= 0.15 p / (rho s) from r = 2.5 s), which drove the
  // copper Taylor bar's runaway (issue 33). Measured here: 3e-15 of p / (rho s).
  const double R = 1e-3, H = 1e-3, s = 0.1e-3, p = 1e9;
  Simulation<AxiBare> sim;
  cylinder(sim, 0.0, R, H, s);
  sim.boundaries.add({Vec<2>(0, 0), Vec<2>(0, 1)});  // the wall z = 0
  sim.initialise();
  auto& ps = sim.particles();
  for (std::size_t i = 0; i < sim.owned(); ++i) set_stress(ps, i, -p, -p, -p, 0.0);
  forces_of_set_stress(sim);
  const double scale = p / (rho_sic * s), margin = 2 * 1.2 * s;
  double worst = 0, corner = -1;
  for (std::size_t i = 0; i < sim.owned(); ++i) {
    const double r = ps.x[i][0], z = ps.x[i][1];
    if (r > R - margin || z > H - margin) continue;
    worst = std::max(worst, ps.a[i].norm() / scale);
    if (r < s && z < s) corner = ps.a[i].norm() / scale;
  }
  INFO("worst |a| " << worst << " p/(rho s), the corner particle's " << corner);
  REQUIRE(corner >= 0);
  CHECK(worst < 1e-9);
}

namespace {
/// Mean axial velocity of a body's rear face (largest z) within one spacing of the axis; the
/// particles are chosen at the first call by creation id.
class AxisFaceProbe {
 public:
  explicit AxisFaceProbe(std::size_t body) : body_(body) {}
  template <class Sim>
  void on_start(const Sim& sim) {
    const auto& ps = sim.particles();
    double zmax = -1e300;
    for (std::size_t i = 0; i < sim.owned(); ++i)
      if (ps.body[i] == body_) zmax = std::max(zmax, double(ps.x[i][1]));
    const double s = sim.body_spacing()[body_];
    for (std::size_t i = 0; i < sim.owned(); ++i)
      if (ps.body[i] == body_ && ps.x[i][1] > zmax - 0.5 * s && ps.x[i][0] < s)
        ids_.push_back(ps.id[i]);
    record(sim);
  }
  template <class Sim>
  void on_step(const Sim& sim) {
    record(sim);
  }
  template <class Sim>
  void on_end(const Sim&) {}
  std::vector<double> t, v;
  std::size_t particles() const { return ids_.size(); }

 private:
  template <class Sim>
  void record(const Sim& sim) {
    const auto& ps = sim.particles();
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < sim.owned(); ++i)
      if (std::find(ids_.begin(), ids_.end(), ps.id[i]) != ids_.end()) {
        sum += ps.v[i][1];
        ++n;
      }
    t.push_back(sim.time());
    v.push_back(n ? sum / n : 0.0);
  }
  std::size_t body_;
  std::vector<std::uint32_t> ids_;
};

struct AxiFlyer {
  std::vector<double> t, v;
  std::vector<Vec<2>> momentum;
  double l1 = 0, arrival = 0, p0 = 0;
};

/// A SiC disc flyer (thickness w, radius R) at v0 along z onto a SiC disc target (2w), both on
/// the axis; the target's rear face on the axis against the 1D exact pulse.
AxiFlyer axi_flyer(double s, double w, double R, double v0, double t_end) {
  Simulation<AxiFull> sim;
  sim.boundaries.add({Vec<2>(0, 0), Vec<2>(1, 0)});
  sim.add_body(scene::box_body<2>("flyer", Vec<2>(0, -w), Vec<2>(R, 0), s, Vec<2>(0, v0)), sic);
  const std::size_t tb =
      sim.add_body(scene::box_body<2>("target", Vec<2>(0, 0), Vec<2>(R, 2 * w), s), sic);
  AxisFaceProbe probe(tb);
  observe::EnergyTally<2> tally(5);
  sim.run(t_end, probe, tally);
  AxiFlyer out;
  out.t = probe.t;
  out.v = probe.v;
  out.momentum = tally.momentum();
  const analysis::ElasticPlateImpact ex{v0, w, 2 * w, cl_sic};
  out.l1 = analysis::l1_error(out.t, out.v, ex, 0.0, 6 * w / cl_sic);
  out.arrival = analysis::first_crossing(out.t, out.v, 0.5 * v0);
  return out;
}
}  // namespace

TEST_CASE("Axisymmetric flyer plate: the axis sees the exact 1D pulse, axial momentum exact",
          "[formulation]") {
  // The 2D plane-strain check of tests/verification with discs for plates: w = 1 mm on 2 mm,
  // radius 6 mm, 148 m/s. The edge release reaches the axis at the rear face after
  // sqrt((2w)^2 + (R - s)^2)/C_l = 6.3 w/C_l, past the window 6w/C_l: until then the axis is in
  // uniaxial strain and sees the exact pulse (0 until 2w/C_l, v0 until 4w/C_l, 0 until 6w/C_l).
  const double w = 1e-3, R = 6e-3, v0 = 148.0;
  std::vector<double> l1;
  for (double s : {0.25e-3, 0.125e-3, 0.0625e-3}) {
    const AxiFlyer r = axi_flyer(s, w, R, v0, 0.5e-6);
    INFO("spacing " << s << ": L1 " << r.l1 << ", arrival " << r.arrival);
    const double h = 1.2 * s;
    CHECK(std::abs(r.arrival - 2 * w / cl_sic) < h / cl_sic);
    // Axial momentum (per radian): pair and contact forces are antisymmetric, the hoop source is
    // radial, the axis ghosts mirror: conserved to round-off.
    const double p0 = r.momentum.front()[1];
    for (const auto& p : r.momentum) CHECK(std::abs(p[1] - p0) < 1e-12 * std::abs(p0));
    l1.push_back(r.l1);
  }
  // Measured 0.173, 0.123, 0.087; the 2D test's 0.179, 0.124, 0.086 at the same spacings. Its
  // tolerances.
  CHECK(l1[1] < l1[0] / 1.32);
  CHECK(l1[2] < l1[1] / 1.32);
  CHECK(l1[2] < 0.10);
}

TEST_CASE("Axisymmetric: the wall stiffness scales with the ring's radius", "[formulation]") {
  // The contact and wall stiffnesses scale with the ring's radius, so the penalty pressure and
  // the time scale sqrt(m/k) are those of plane strain at every radius.
  boundary::RigidWalls<2, double, Axi> walls;
  walls.add({Vec<2>(0, 0), Vec<2>(0, 1), 0.0});
  Particles<2> ps;
  ps.resize(2);
  for (std::size_t i = 0; i < 2; ++i) {
    ps.x[i] = Vec<2>(i == 0 ? 0.5e-4 : 20.5e-4, 0.2e-4);
    ps.m[i] = Axi::particle_mass(rho_sic, 1e-4, ps.x[i]);
    ps.rho[i] = rho_sic;
    ps.c[i] = cl_sic;
  }
  const std::vector<double> spacing{1e-4};
  const double t = walls.add_forces(ps, spacing, 0.0);
  // Same acceleration at both radii (force and mass both scale with r), and the wall spring's
  // time scale that of plane strain: sqrt(m2d / (2 k2d)), m2d = rho s^2, k2d = rho c^2.
  CHECK(ps.a[0][1] == Approx(ps.a[1][1]).epsilon(1e-12));
  CHECK(t == Approx(std::sqrt(1e-8 / (2 * cl_sic * cl_sic))).epsilon(1e-12));
}
