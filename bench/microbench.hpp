// SPDX-License-Identifier: MIT
#pragma once
// What the Google Benchmark programs (kernel_eval, neighbour_build, pair_pass, material_update)
// share: their few flags of their own beside benchmark's (--smoke, --particles=a,b, ...), taken
// out of argv before benchmark::ReportUnrecognizedArguments sees it, and a "min" statistic (the
// fastest repetition, what the hand-timed versions reported) next to mean, median and stddev.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace bench {

/// \brief Whether `flag` (e.g. "--smoke") is among the arguments; removes it. Call after
/// benchmark::Initialize.
inline bool take_flag(int& argc, char** argv, const char* flag) {
  bool found = false;
  int kept = 1;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], flag) == 0)
      found = true;
    else
      argv[kept++] = argv[k];
  }
  argc = kept;
  return found;
}

/// \brief The numbers of `--name=a,b,c` (e.g. --particles=1e4,1e5), removed from the arguments;
/// `fallback` when the flag is absent. Anything that is not a whole number in [1, 1e9] throws
/// std::invalid_argument naming the flag.
inline std::vector<long> take_list(int& argc, char** argv, const std::string& name,
                                   std::vector<long> fallback) {
  const std::string prefix = name + "=";
  int kept = 1;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a.rfind(prefix, 0) != 0) {
      argv[kept++] = argv[k];
      continue;
    }
    fallback.clear();
    std::stringstream items(a.substr(prefix.size()));
    for (std::string item; std::getline(items, item, ',');) {
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != item.size() || !(v >= 1 && v <= 1e9) || v != std::round(v))
        throw std::invalid_argument(name + ": '" + item + "' is not a whole number in [1, 1e9]");
      fallback.push_back(std::lround(v));
    }
  }
  argc = kept;
  return fallback;
}

/// \brief The sweep of a pair-loop microbenchmark: --particles, --threads, --dim.
struct Sweep {
  std::vector<long> particles, threads, dims;
};

/// \brief Takes --particles (`smoke_particles` with --smoke, else 1e4, 1e5, 1e6), --threads
/// (1, 2) and --dim (2, 3) from the arguments; prints the error naming `program` and returns
/// false on a malformed list.
inline bool take_sweep(int& argc, char** argv, const char* program, bool smoke,
                       long smoke_particles, Sweep& s) {
  try {
    s.particles = take_list(
        argc, argv, "--particles",
        smoke ? std::vector<long>{smoke_particles} : std::vector<long>{10'000, 100'000, 1'000'000});
    s.threads = take_list(argc, argv, "--threads", {1, 2});
    s.dims = take_list(argc, argv, "--dim", {2, 3});
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return false;
  }
  return true;
}

/// \brief Adds the "min" statistic (with --benchmark_repetitions): the fastest repetition.
inline benchmark::internal::Benchmark* with_min(benchmark::internal::Benchmark* b) {
  return b->ComputeStatistics("min", [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
  });
}

}  // namespace bench
