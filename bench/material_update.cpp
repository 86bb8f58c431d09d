// SPDX-License-Identifier: MIT
// Nanoseconds per constitutive update for each model (Google Benchmark), at a state inside the
// yield surface (elastic step) and outside it (radial return, damage, bulking). One iteration is
// one update of a point that starts from the same (rho, S) and state every time, so every update
// sees the same regime; one thread.
//
//   material_update [--smoke] [--benchmark_filter=REGEX] [--benchmark_repetitions=R]
//                   [--benchmark_format=json] ...  (material_update --help: benchmark's flags)
//
// Benchmarks: <model>/<inside|outside>; the time per iteration is the time per update, and the
// counter updates_per_s its inverse. --smoke: each benchmark runs briefly (a CI run).
#include <benchmark/benchmark.h>

#include <string>

#include "microbench.hpp"
#include "shatter/material/presets.hpp"
#include "shatter/material/strength/elastic.hpp"
#include "shatter/material/strength/von_mises.hpp"

namespace mat = shatter::material;

namespace {

// The start state: sigma_eq of the start deviator is `seq`; the strain increment is tiny, so seq
// below the strength keeps the step elastic and above it forces a return.
template <class M>
void material_update(benchmark::State& state, const M& m, double compression, double seq) {
  mat::Point<double> start;
  start.rho = m.reference_density() * (1 + compression);
  start.S = shatter::Mat3<double>(Eigen::Vector3d(-2.0 / 3, 1.0 / 3, 1.0 / 3).asDiagonal()) * seq;
  start.D(0, 0) = -1e4;
  start.D(0, 1) = start.D(1, 0) = 2e3;
  start.W(0, 1) = 1e3, start.W(1, 0) = -1e3;
  start.dt = 1e-8;
  const typename M::State s0{};
  long i = 0;
  for (auto _ : state) {
    mat::Point<double> pt = start;
    typename M::State s = s0;
    pt.S(0, 0) += 1e-9 * static_cast<double>(i++ & 7);  // defeat hoisting out of the loop
    m.update(pt, s);
    benchmark::DoNotOptimize(pt.S(0, 0) + pt.p + m.damage(s));
  }
  state.counters["updates_per_s"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

template <class M>
void register_model(const std::string& label, const M& m, double compression, double inside,
                    double outside) {
  for (const bool out : {false, true}) {
    const double seq = out ? outside : inside;
    const auto run = [m, compression, seq](benchmark::State& st) {
      material_update(st, m, compression, seq);
    };
    bench::with_min(
        benchmark::RegisterBenchmark((label + (out ? "/outside" : "/inside")).c_str(), run))
        ->UseRealTime();
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  bench::take_flag(argc, argv, "--smoke");  // the sizes do not change; --benchmark_min_time does
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  constexpr double GPa = 1e9, MPa = 1e6;
  // Outside states: ceramics at 1 % compression have sigma_i of a few GPa; 20 GPa is far out.
  register_model("elastic", mat::make_elastic(3215.0, 449 * GPa, 0.16), 0.01, 1 * GPa, 20 * GPa);
  register_model("von-mises-linear",
                 mat::VonMises<mat::Linear<double>>(mat::Linear<double>(2700, 70 * GPa),
                                                    {26 * GPa, 300 * MPa, 1 * GPa}),
                 0.001, 100 * MPa, 1 * GPa);
  register_model("johnson-cook-4340", mat::presets::steel4340_jc(), 0.001, 300 * MPa, 2 * GPa);
  register_model("jh1-sic", mat::presets::sic_jh1(), 0.01, 1 * GPa, 20 * GPa);
  register_model("jh2-b4c", mat::presets::b4c_jh2(), 0.01, 1 * GPa, 20 * GPa);
  register_model("jhb-aln-illustrative", mat::presets::aln_jhb_illustrative(), 0.01, 1 * GPa,
                 20 * GPa);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
