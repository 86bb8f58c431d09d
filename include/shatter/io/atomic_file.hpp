// SPDX-License-Identifier: MIT
#pragma once
#include <fmt/format.h>

#include <cstdio>
#include <string>
#include <utility>

#include "shatter/core/error.hpp"

#if __has_include(<unistd.h>)
#include <unistd.h>
#define SHATTER_HAS_FSYNC 1
#else
#define SHATTER_HAS_FSYNC 0
#endif

namespace shatter::io {

/// \brief A file written atomically: into `path`.tmp, renamed over `path` by commit(), so a
/// reader, or a run killed mid-write, sees the old file or the whole new one, never half of one.
/// Destroyed without commit() (an exception while writing), it removes the temporary file.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path, const char* mode = "w")
      : path_(std::move(path)), tmp_(path_ + ".tmp") {
    f_ = std::fopen(tmp_.c_str(), mode);
    if (!f_) throw Error(fmt::format("cannot open {} for writing", tmp_));
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() {
    if (!f_) return;
    std::fclose(f_);
    std::remove(tmp_.c_str());
  }

  std::FILE* get() const { return f_; }
  /// Closes the file and renames it into place; `ok` false (a failed write) throws instead.
  /// `durable`: the data reach the disk (fsync) before the rename, so after a power cut the file
  /// is the old one or the whole new one (checkpoints; outputs that are cheap to redo skip it).
  void commit(bool ok = true, bool durable = false) {
    bool synced = true;
#if SHATTER_HAS_FSYNC
    if (durable) synced = std::fflush(f_) == 0 && ::fsync(::fileno(f_)) == 0;
#else
    if (durable) synced = std::fflush(f_) == 0;
#endif
    const bool closed = std::fclose(f_) == 0 && synced;
    f_ = nullptr;
    if (!closed || !ok) {
      std::remove(tmp_.c_str());
      throw Error(fmt::format("error while writing {}", tmp_));
    }
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
      throw Error(fmt::format("cannot rename {} to {}", tmp_, path_));
  }

 private:
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
};

}  // namespace shatter::io
