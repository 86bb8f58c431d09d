// SPDX-License-Identifier: MIT
#pragma once
#include <fmt/format.h>

#include <cstdio>
#include <string>
#include <vector>

#include "shatter/core/error.hpp"
#include "shatter/io/atomic_file.hpp"

namespace shatter::io {

/// \brief Writes columns of numbers as CSV with one header line. The header names carry their
/// units (e.g. "time_s,velocity_m_per_s"). Written atomically (AtomicFile). Throws shatter::Error
/// if the file cannot be written.
inline void write_csv(const std::string& path, const std::vector<std::string>& header,
                      const std::vector<std::vector<double>>& columns) {
  if (header.size() != columns.size())
    throw Error(fmt::format("write_csv {}: {} header names for {} columns", path, header.size(),
                            columns.size()));
  const std::size_t rows = columns.empty() ? 0 : columns.front().size();
  for (const auto& c : columns)
    if (c.size() != rows) throw Error(fmt::format("write_csv {}: columns differ in length", path));
  AtomicFile file(path);
  std::FILE* f = file.get();
  for (std::size_t k = 0; k < header.size(); ++k) fmt::print(f, "{}{}", k ? "," : "", header[k]);
  fmt::print(f, "\n");
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t k = 0; k < columns.size(); ++k)
      fmt::print(f, "{}{:.9g}", k ? "," : "", columns[k][r]);
    fmt::print(f, "\n");
  }
  file.commit();
}

}  // namespace shatter::io
