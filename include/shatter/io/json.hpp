// SPDX-License-Identifier: MIT
#pragma once
// A minimal writer for JSON summaries (numbers, strings, booleans, null, nested objects, arrays).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "shatter/core/error.hpp"

namespace shatter::io {

/// \brief An ordered JSON object built key by key. Non-finite numbers are written as null.
class JsonObject {
 public:
  JsonObject& set(const std::string& key, double v) {
    return raw(key, std::isfinite(v) ? fmt::format("{:.10g}", v) : "null");
  }
  JsonObject& set(const std::string& key, int v) { return raw(key, fmt::format("{}", v)); }
  JsonObject& set(const std::string& key, long v) { return raw(key, fmt::format("{}", v)); }
  JsonObject& set(const std::string& key, std::size_t v) { return raw(key, fmt::format("{}", v)); }
  JsonObject& set(const std::string& key, bool v) { return raw(key, v ? "true" : "false"); }
  JsonObject& set(const std::string& key, const char* v) { return set(key, std::string(v)); }
  JsonObject& set(const std::string& key, const std::string& v) { return raw(key, quote(v)); }
  JsonObject& set(const std::string& key, const JsonObject& o) { return raw(key, o.str(1)); }
  JsonObject& set_null(const std::string& key) { return raw(key, "null"); }
  /// An array of numbers (non-finite ones as null).
  JsonObject& set(const std::string& key, const std::vector<double>& v) {
    std::string a = "[";
    for (std::size_t k = 0; k < v.size(); ++k)
      a += fmt::format("{}{}", k ? ", " : "",
                       std::isfinite(v[k]) ? fmt::format("{:.10g}", v[k]) : "null");
    return raw(key, a + "]");
  }
  /// An array of strings.
  JsonObject& set(const std::string& key, const std::vector<std::string>& v) {
    std::string a = "[";
    for (std::size_t k = 0; k < v.size(); ++k) a += (k ? ", " : "") + quote(v[k]);
    return raw(key, a + "]");
  }
  /// An array of objects.
  JsonObject& set(const std::string& key, const std::vector<JsonObject>& v) {
    std::string a = "[";
    for (std::size_t k = 0; k < v.size(); ++k) a += (k ? ", " : "") + v[k].str(2);
    return raw(key, a + "]");
  }

  std::string str(int indent = 0) const {
    if (items_.empty()) return "{}";
    const std::string pad(2 * (indent + 1), ' '), end_pad(2 * indent, ' ');
    std::string s = "{\n";
    for (std::size_t k = 0; k < items_.size(); ++k)
      s += fmt::format("{}{}: {}{}\n", pad, quote(items_[k].first), items_[k].second,
                       k + 1 < items_.size() ? "," : "");
    return s + end_pad + "}";
  }
  /// \brief Writes the object to `path` atomically: into `path`.tmp, then renamed over `path`,
  /// so a reader (or a run killed mid-write) never sees half a file.
  void write(const std::string& path) const {
    const std::string tmp = path + ".tmp";
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) throw Error(fmt::format("cannot open {} for writing", tmp));
    fmt::print(f, "{}\n", str());
    if (std::fclose(f) != 0) throw Error(fmt::format("error while writing {}", tmp));
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw Error(fmt::format("cannot rename {} to {}", tmp, path));
  }

 private:
  JsonObject& raw(const std::string& key, std::string v) {
    items_.emplace_back(key, std::move(v));
    return *this;
  }
  // JSON string escapes: quote, backslash and every control character.
  static std::string quote(const std::string& s) {
    std::string q = "\"";
    for (char c : s) {
      switch (c) {
        case '"':
          q += "\\\"";
          break;
        case '\\':
          q += "\\\\";
          break;
        case '\n':
          q += "\\n";
          break;
        case '\t':
          q += "\\t";
          break;
        case '\r':
          q += "\\r";
          break;
        default:
          if (static_cast<unsigned char>(c) < 0x20)
            q += fmt::format("\\u{:04x}", static_cast<unsigned char>(c));
          else
            q += c;
      }
    }
    return q + "\"";
  }
  std::vector<std::pair<std::string, std::string>> items_;
};

}  // namespace shatter::io
