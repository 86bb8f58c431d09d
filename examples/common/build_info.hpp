// SPDX-License-Identifier: MIT
#pragma once
// How the example programs were built, for their run.json (run_record.hpp): defined in the
// small library shatter_build_info, which CMake generates from build_info.cpp.in at configure
// time, so a new commit recompiles that one file and not every example.

namespace cases {

/// \brief The build of this program: what CMake knew when it configured the build tree.
struct BuildInfo {
  const char* git_commit;  ///< full hash of the checkout's HEAD, or "unknown" (no checkout)
  int git_dirty;           ///< tracked files modified at configure time: 1, 0, or -1 (unknown)
  const char* compiler;    ///< CMake's compiler id and version, e.g. "GNU 12.2.0"
  const char* build_type;  ///< CMAKE_BUILD_TYPE, e.g. "Release"
  const char* cxx_flags;   ///< CMAKE_CXX_FLAGS and the build type's flags
  bool native;             ///< built with -march=native (SHATTER_NATIVE)
};

/// \brief This program's build.
const BuildInfo& build_info();

}  // namespace cases
