// SPDX-License-Identifier: MIT
#pragma once
// Errors raised where bad input enters the library (material, scene, command line) and by the
// run-time health check. Messages name the parameter, its value and the allowed range.
#include <fmt/format.h>

#include <cmath>
#include <csignal>
#include <stdexcept>
#include <string>
#include <string_view>

namespace shatter {

/// \brief Base of every error the library throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief A parameter outside its allowed range, detected when an object is built.
class ParameterError : public Error {
 public:
  using Error::Error;
};

/// \brief The health check stopped a run (NaN/Inf, runaway velocity, collapsing time step).
class HealthError : public Error {
 public:
  using Error::Error;
};

/// \brief A run stopped on request (request_stop(), e.g. from a SIGINT or SIGTERM handler) before
/// its end time; the observers' on_end has run, so what they write is complete.
class Interrupted : public Error {
 public:
  using Error::Error;
};

/// The signal number of a pending stop request, 0 when there is none. A lock-free sig_atomic_t,
/// constant-initialised, so a signal handler may set it.
inline volatile std::sig_atomic_t requested_stop = 0;
/// \brief Asks every running Simulation::run to stop after its current step (it throws
/// Interrupted). Async-signal-safe: call it from a signal handler with the signal's number.
inline void request_stop(int signal) noexcept {
  requested_stop = signal;
}
/// The signal number of the pending stop request, or 0.
inline int stop_requested() noexcept {
  return requested_stop;
}

/// \brief Throws ParameterError unless `ok`; the message names the parameter, its value and
/// the allowed range, e.g. "JH1: shear modulus G = -1 Pa is outside (0, inf)".
inline void require(bool ok, std::string_view where, std::string_view name, double value,
                    std::string_view range, std::string_view unit = "") {
  if (ok && std::isfinite(value)) return;
  throw ParameterError(fmt::format("{}: {} = {:g}{}{} is outside the allowed range {}", where, name,
                                   value, unit.empty() ? "" : " ", unit, range));
}

/// \brief Shorthand for the common "strictly positive and finite" check.
inline void require_positive(std::string_view where, std::string_view name, double value,
                             std::string_view unit = "") {
  require(value > 0.0, where, name, value, "(0, inf)", unit);
}

/// \brief Shorthand for "value in [lo, hi]".
inline void require_in(std::string_view where, std::string_view name, double value, double lo,
                       double hi, std::string_view unit = "") {
  require(value >= lo && value <= hi, where, name, value, fmt::format("[{:g}, {:g}]", lo, hi),
          unit);
}

}  // namespace shatter
