// SPDX-License-Identifier: MIT
#pragma once
// The examples' processes: one, or the ranks of mpirun in a build configured with -DSHATTER_MPI=ON
// (SHATTER_WITH_MPI, solver/mpi.hpp). The communication policy the examples' schemes run on, MPI
// set up for the program's lifetime, this process's rank, and the exit status that ends every
// rank: rank 0 writes the outputs, every rank its VTK pieces and checkpoint files.
#ifdef SHATTER_WITH_MPI
#include <shatter/solver/mpi.hpp>
#else
#include <shatter/solver/communication.hpp>
#endif

namespace cases {

#ifdef SHATTER_WITH_MPI
using Comm = shatter::solver::Mpi;
#else
using Comm = shatter::solver::Serial;
#endif

/// \brief This program's processes: construct it first in main (it sets MPI up and ends it).
class Processes {
 public:
  Processes(int& argc, char**& argv)
#ifdef SHATTER_WITH_MPI
      : env_(argc, argv),
        rank(Comm{}.rank()),
        ranks(Comm{}.ranks())
#endif
  {
    (void)argc, (void)argv;
  }
  Processes(const Processes&) = delete;
  Processes& operator=(const Processes&) = delete;

  /// The exit status `status` of main: under mpirun an error one rank may have met alone aborts
  /// every rank with it (solver::MpiEnvironment::end); otherwise `status` itself.
  int end(int status) const {
#ifdef SHATTER_WITH_MPI
    return shatter::solver::MpiEnvironment::end(status);
#else
    return status;
#endif
  }

 private:
#ifdef SHATTER_WITH_MPI
  shatter::solver::MpiEnvironment env_;
#endif

 public:
  const int rank = 0, ranks = 1;  ///< this process's rank, and how many there are
};

}  // namespace cases
