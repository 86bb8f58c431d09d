// SPDX-License-Identifier: MIT
#pragma once

namespace shatter {
/// \brief Library version, kept in step with the CMake project version.
inline constexpr int version_major = 0;
inline constexpr int version_minor = 1;
inline constexpr int version_patch = 0;
/// \brief "major.minor.patch", for summaries.
inline constexpr const char* version_string = "0.1.0";
}  // namespace shatter
