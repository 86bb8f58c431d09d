// SPDX-License-Identifier: MIT
// The two pair passes of a step alone -- sph::velocity_gradient_pass (correction matrices and
// velocity gradients) and sph::force_pass (stress divergence and artificial viscosity) -- on a
// square (2D) or cubic (3D) lattice block, with fixed connectivity or with all neighbours in the
// kernel support, gradient correction on and off.
//
//   pair_pass [--dim 2|3 ...] [--particles N ...] [--threads T ...] [--interaction fixed|all ...]
//             [--order cell|random ...] [--repeats R] [--smoke]
//
// The lattice has spacing s = 0.1 mm and h = 1.2 s (Wendland C2, support 2h = 2.4 s). "fixed"
// keeps the pairs within (sqrt(Dim) + 0.05) s -- the driver's FixedConnectivity default, 8 or 26
// neighbours -- and "all" those within 2h (20 or 56 on the exact lattice). Particles are in
// lattice order, which is cell order (as the driver sorts them), or with --order random in a
// random permutation: the memory locality that the driver's re-sorting by cell restores. The pair
// list is built with neighbour::CellList outside the timed region. "pairs" are CSR entries (each
// pair stored from both sides, as the gather loops visit them): pairs/s = entries / pass time,
// ns/pair its inverse. Best of R repeats; the two passes alternate so both see the same machine
// load.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "shatter/core/parallel.hpp"
#include "shatter/core/particles.hpp"
#include "shatter/kernel/wendland_c2.hpp"
#include "shatter/neighbour/cell_list.hpp"
#include "shatter/sph/correction.hpp"
#include "shatter/sph/pair_rates.hpp"
#include "shatter/sph/viscosity.hpp"

namespace {

using Kernel = shatter::kernel::WendlandC2;
constexpr double spacing = 1e-4;  // [m]
constexpr double h_ratio = 1.2;
constexpr double rho0 = 3215.0;  // SiC [kg/m^3]

/// A block of side round(N^(1/Dim)) lattice points with SiC-like state: a smooth velocity field
/// (so about half the pairs take the viscosity branch), a small density and stress variation (so
/// nothing is a compile-time or cache-friendly constant), the sound speed of SiC.
template <int Dim>
shatter::Particles<Dim> make_block(long n_target) {
  const long side = std::max(2L, std::lround(std::pow(double(n_target), 1.0 / Dim)));
  long n = 1;
  for (int d = 0; d < Dim; ++d) n *= side;
  const double L = side * spacing;
  shatter::Particles<Dim> ps;
  ps.resize(static_cast<std::size_t>(n));
  for (long k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    long rest = k;
    for (int d = 0; d < Dim; ++d) {
      ps.x[i][d] = (double(rest % side) + 0.5) * spacing;
      rest /= side;
    }
    const double phase = ps.x[i].sum() / L;
    ps.v[i] = bench::velocity_field<Dim, double>(ps.x[i], L);
    ps.m[i] = rho0 * std::pow(spacing, Dim);
    ps.rho[i] = rho0 * (1.0 + 1e-3 * std::sin(6.0 * phase));
    ps.h[i] = h_ratio * spacing;
    ps.c[i] = 11800.0;
    ps.p[i] = 1e8 * std::cos(5.0 * phase);
    shatter::Mat3<double> S = shatter::Mat3<double>::Zero();
    S.diagonal() << 2e7 * phase, -1e7 * phase, -1e7 * phase;
    S(0, 1) = S(1, 0) = 3e6;
    ps.S[i] = shatter::Particles<Dim>::Stress::from(S);
    ps.id[i] = static_cast<std::uint32_t>(k);
  }
  return ps;
}

/// Sorts the block by cell (the driver's layout) unless `keep_order`, and returns its pair list
/// within r spacings.
template <int Dim>
shatter::neighbour::PairList pairs_within(shatter::Particles<Dim>& ps, double r_spacings,
                                          bool keep_order) {
  const double r = r_spacings * spacing, r2 = r * r;
  shatter::neighbour::CellList<Dim> cells;
  cells.build(std::span<const shatter::Vec<Dim>>(ps.x), r);
  if (!keep_order) {
    ps.permute(cells.cell_order());
    cells.build(std::span<const shatter::Vec<Dim>>(ps.x), r);
  }
  shatter::neighbour::PairList pairs;
  cells.find(std::span<const shatter::Vec<Dim>>(ps.x), r, pairs,
             [&](std::uint32_t, std::uint32_t, double d2) { return d2 < r2; });
  return pairs;
}

struct PassTimes {
  double grad_s = 1e300, force_s = 1e300;
};

template <class Corr, int Dim>
PassTimes time_passes(shatter::Particles<Dim>& ps, const shatter::neighbour::PairList& pairs,
                      int repeats) {
  const Corr corr{};
  const shatter::sph::MonaghanViscosity visc{};
  std::vector<shatter::SymMat<Dim>> C;
  std::vector<shatter::Mat<Dim>> L, A;
  std::vector<double> de(ps.size());
  const shatter::sph::StoreHeating<double> heat{de.data()};
  // Untimed warm-up: allocates C and touches every page once.
  shatter::sph::velocity_gradient_pass<Kernel>(ps, pairs, corr, C, L);
  shatter::sph::force_pass<Kernel>(ps, pairs, corr, C, visc, A, heat);
  PassTimes best;
  for (int k = 0; k < repeats; ++k) {
    const bench::Stopwatch t0;
    shatter::sph::velocity_gradient_pass<Kernel>(ps, pairs, corr, C, L);
    best.grad_s = std::min(best.grad_s, t0.seconds());
    const bench::Stopwatch t1;
    shatter::sph::force_pass<Kernel>(ps, pairs, corr, C, visc, A, heat);
    best.force_s = std::min(best.force_s, t1.seconds());
  }
  return best;
}

void print_row(int dim, std::size_t n, const std::string& inter, const std::string& order,
               const char* corr, int threads, std::size_t entries, const char* pass, double s) {
  fmt::print(
      "{:>3} {:>9} {:>6} {:>6} {:>5} {:>7} {:>11} {:>7.1f} {:>6} {:>10.2f} {:>10.3g} {:>8.2f}\n",
      dim, n, inter, order, corr, threads, entries, double(entries) / double(n), pass, s * 1e3,
      double(entries) / s, s * 1e9 / double(entries));
}

template <int Dim>
void bench_dim(const std::vector<long>& particles, const std::vector<int>& threads,
               const std::vector<std::string>& interactions, const std::vector<std::string>& orders,
               int repeats) {
  for (const long n : particles) {
    for (const auto& inter : interactions) {
      for (const auto& order : orders) {
        auto ps = make_block<Dim>(n);
        if (order == "random") {
          std::vector<std::uint32_t> perm(ps.size());
          std::iota(perm.begin(), perm.end(), 0u);
          std::shuffle(perm.begin(), perm.end(), std::mt19937(12345));
          ps.permute(perm);
        }
        // Fixed connectivity: the driver's FixedConnectivity radius; all: the kernel support 2h.
        const double r =
            inter == "fixed" ? std::sqrt(double(Dim)) + 0.05 : Kernel::support * h_ratio;
        const auto pairs = pairs_within<Dim>(ps, r, order == "random");
        for (const int t : threads) {
          shatter::set_thread_count(t);
          const int tc = shatter::thread_count();
          const auto on = time_passes<shatter::sph::RandlesLibersky>(ps, pairs, repeats);
          const auto off = time_passes<shatter::sph::NoCorrection>(ps, pairs, repeats);
          print_row(Dim, ps.size(), inter, order, "on", tc, pairs.entries(), "grad", on.grad_s);
          print_row(Dim, ps.size(), inter, order, "on", tc, pairs.entries(), "force", on.force_s);
          print_row(Dim, ps.size(), inter, order, "off", tc, pairs.entries(), "grad", off.grad_s);
          print_row(Dim, ps.size(), inter, order, "off", tc, pairs.entries(), "force", off.force_s);
        }
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"SPH pair passes alone: velocity gradient (+ correction) and force, per pair"};
  std::vector<int> dims{2, 3};
  std::vector<long> particles{10'000, 100'000, 1'000'000};
  std::vector<int> threads{1, 2};
  std::vector<std::string> interactions{"fixed", "all"};
  std::vector<std::string> orders{"cell"};
  int repeats = 3;
  bool smoke = false;
  app.add_option("--dim", dims, "dimensions to run")->check(CLI::IsMember({2, 3}));
  app.add_option("--particles", particles, "particle counts (rounded to a full lattice)")
      ->check(CLI::Range(8L, 20'000'000L));
  app.add_option("--threads", threads, "thread counts")->check(CLI::Range(1, 1024));
  app.add_option("--interaction", interactions,
                 "fixed: neighbours within (sqrt(dim) + 0.05) spacings; all: within 2h")
      ->check(CLI::IsMember({"fixed", "all"}));
  app.add_option("--order", orders,
                 "cell: lattice order, as the driver sorts by cell; random: a random permutation")
      ->check(CLI::IsMember({"cell", "random"}));
  app.add_option("--repeats", repeats, "timed repeats; the best is reported")
      ->check(CLI::Range(1, 1000));
  app.add_flag("--smoke", smoke, "tiny run for CI (no timing meaning)");
  CLI11_PARSE(app, argc, argv);
  if (smoke) {
    particles = {1'000};
    orders = {"cell", "random"};
    repeats = 1;
  }

  const int before = shatter::thread_count();
  fmt::print(
      "pair passes, lattice block, Wendland C2, h = {} spacings, Monaghan viscosity, "
      "best of {}\n",
      h_ratio, repeats);
  fmt::print("{:>3} {:>9} {:>6} {:>6} {:>5} {:>7} {:>11} {:>7} {:>6} {:>10} {:>10} {:>8}\n", "dim",
             "particles", "inter", "order", "corr", "threads", "pairs", "pairs/i", "pass",
             "time [ms]", "pairs/s", "ns/pair");
  for (const int d : dims) {
    if (d == 2) bench_dim<2>(particles, threads, interactions, orders, repeats);
    if (d == 3) bench_dim<3>(particles, threads, interactions, orders, repeats);
  }
  shatter::set_thread_count(before);
  return 0;
}
