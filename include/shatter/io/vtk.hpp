// SPDX-License-Identifier: MIT
#pragma once
// VTK XML PolyData (.vtp) particle snapshots and the .pvd series ParaView opens as an animation.
//
// Binary files are VTK XML format version 1.0 with every array in one raw appended block:
// `<AppendedData encoding="raw">`, an underscore, then per array a UInt64 byte count
// (header_type="UInt64") followed by the values, little-endian whatever the host; each
// DataArray's `offset` counts bytes from the first byte after the underscore to its header.
// ASCII files carry the same arrays inline, each number in the shortest text that reads back to
// the same double, so both forms hold identical values.
#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "shatter/core/error.hpp"
#include "shatter/io/atomic_file.hpp"

namespace shatter::io {

/// \brief A named per-point field: 1 component (scalar), 3 (vector), 6 (symmetric tensor in
/// VTK's order xx, yy, zz, xy, yz, xz) or any other count. Floating-point data go in `values`
/// (written as Float64); integer data (ids, indices) in `integers` with `integer` set (written
/// as Int64, so ids above 2^53 stay exact). Optional component names (ParaView shows them in
/// place of 0, 1, 2, ...).
struct PointField {
  PointField() = default;
  PointField(std::string name_, int components_, std::vector<double> values_ = {})
      : name(std::move(name_)), components(components_), values(std::move(values_)) {}
  /// \brief An integer field (written as Int64).
  static PointField integral(std::string name, int components,
                             std::vector<std::int64_t> values = {}) {
    PointField f(std::move(name), components);
    f.integer = true;
    f.integers = std::move(values);
    return f;
  }

  std::string name;
  int components = 1;
  std::vector<double> values;  ///< size = points * components, unless `integer`
  bool integer = false;
  std::vector<std::int64_t> integers;        ///< size = points * components, if `integer`
  std::vector<std::string> component_names;  ///< empty, or one per component

  std::size_t size() const { return integer ? integers.size() : values.size(); }
};

/// \brief Binary (raw appended, the default: compact, exact, fast to read) or ASCII (readable).
enum class VtkFormat { binary, ascii };

namespace detail {
/// Appends `v` to `out` little-endian, byte by byte on a big-endian host.
template <class T>
void put_le(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if constexpr (std::endian::native == std::endian::big)
    for (std::size_t k = 0; k < sizeof(T) / 2; ++k) std::swap(b[k], b[sizeof(T) - 1 - k]);
  out.append(b, sizeof(T));
}

/// One array of a .vtp file: its XML attributes and its numbers.
struct VtpArray {
  std::string attributes;  ///< type, Name, NumberOfComponents, component names
  int components = 1;
  const std::vector<double>* reals = nullptr;
  const std::vector<std::int64_t>* ints = nullptr;
};

inline std::string array_attributes(const PointField& f) {
  std::string a = fmt::format("type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"",
                              f.integer ? "Int64" : "Float64", f.name, f.components);
  for (std::size_t k = 0; k < f.component_names.size(); ++k)
    a += fmt::format(" ComponentName{}=\"{}\"", k, f.component_names[k]);
  return a;
}
}  // namespace detail

/// \brief Writes points (x, y, z; pad lower dimensions with 0) and fields as a .vtp file with
/// one vertex cell per point: binary appended (default) or ASCII. Throws shatter::Error if a
/// field's size does not match the points or the file cannot be written.
inline void write_vtp(const std::string& path, const std::vector<double>& xyz,
                      const std::vector<PointField>& fields, VtkFormat format = VtkFormat::binary) {
  const std::size_t n = xyz.size() / 3;
  for (const auto& f : fields) {
    if (f.components < 1 || f.size() != n * std::size_t(f.components))
      throw Error(fmt::format("write_vtp {}: field {} has {} values for {} points of {} components",
                              path, f.name, f.size(), n, f.components));
    if (!f.component_names.empty() && f.component_names.size() != std::size_t(f.components))
      throw Error(fmt::format("write_vtp {}: field {} has {} component names for {} components",
                              path, f.name, f.component_names.size(), f.components));
  }
  std::vector<std::int64_t> connectivity(n), offsets(n);
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = std::int64_t(i);
    offsets[i] = std::int64_t(i + 1);  // end of each vertex cell (format 1.0: no leading 0)
  }
  // In file order: the point fields, the points, the vertex cells.
  std::vector<detail::VtpArray> arrays;
  for (const auto& f : fields)
    arrays.push_back({detail::array_attributes(f), f.components, f.integer ? nullptr : &f.values,
                      f.integer ? &f.integers : nullptr});
  const std::size_t first_cell_array = arrays.size() + 1;
  arrays.push_back({"type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"", 3, &xyz, nullptr});
  arrays.push_back({"type=\"Int64\" Name=\"connectivity\"", 1, nullptr, &connectivity});
  arrays.push_back({"type=\"Int64\" Name=\"offsets\"", 1, nullptr, &offsets});

  const bool binary = format == VtkFormat::binary;
  const auto count = [&](const detail::VtpArray& a) {
    return a.reals ? a.reals->size() : a.ints->size();
  };
  std::uint64_t offset = 0;  // of the next array in the appended block
  const auto element = [&](std::size_t k) {
    const auto& a = arrays[k];
    if (binary) {
      std::string e =
          fmt::format("<DataArray {} format=\"appended\" offset=\"{}\"/>\n", a.attributes, offset);
      offset += 8 + 8 * std::uint64_t(count(a));  // header, then 8-byte values
      return e;
    }
    std::string s = fmt::format("<DataArray {} format=\"ascii\">\n", a.attributes);
    for (std::size_t i = 0; i < count(a); ++i) {
      if (a.reals)
        fmt::format_to(std::back_inserter(s), "{}", (*a.reals)[i]);
      else
        fmt::format_to(std::back_inserter(s), "{}", (*a.ints)[i]);
      s += (i + 1) % a.components ? ' ' : '\n';  // one point per line
    }
    return s + "</DataArray>\n";
  };
  std::string xml = fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n<Piece "
      "NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
      "NumberOfPolys=\"0\">\n<PointData>\n",
      n, n);
  for (std::size_t k = 0; k + 1 < first_cell_array; ++k) xml += element(k);
  xml += "</PointData>\n<Points>\n" + element(first_cell_array - 1) + "</Points>\n<Verts>\n";
  xml += element(first_cell_array);  // one call per statement: the calls number the offsets
  xml += element(first_cell_array + 1);
  xml += "</Verts>\n</Piece>\n</PolyData>\n";
  if (binary) xml += "<AppendedData encoding=\"raw\">\n_";

  AtomicFile file(path, "wb");
  std::FILE* out = file.get();
  bool ok = std::fwrite(xml.data(), 1, xml.size(), out) == xml.size();
  if (binary) {
    // One array at a time, so a large snapshot needs no second copy of all its data.
    std::string block;
    for (const auto& a : arrays) {
      block.clear();
      detail::put_le(block, std::uint64_t(8 * count(a)));
      if (a.reals)
        for (double v : *a.reals) detail::put_le(block, v);
      else
        for (std::int64_t v : *a.ints) detail::put_le(block, v);
      ok = ok && std::fwrite(block.data(), 1, block.size(), out) == block.size();
    }
    ok = ok && std::fputs("\n</AppendedData>\n", out) >= 0;
  }
  ok = ok && std::fputs("</VTKFile>\n", out) >= 0;
  file.commit(ok);
}

/// \brief The kind of a .vtp file's cells (write_vtp_cells): VTK's Verts, Lines or Polys.
enum class VtkCells { verts, lines, polys };

/// \brief Writes a .vtp of points (x, y, z) and cells of one kind: cell c joins the points
/// connectivity[offsets[c - 1] .. offsets[c]) (offsets holds each cell's end, VTK format 1.0),
/// with per-cell fields (`cell_fields`, sized cells * components, as PointField holds them),
/// binary appended (default) or ASCII as write_vtp writes them. Throws shatter::Error if a
/// field's size does not match the cells, a cell points past the points, or the file cannot be
/// written.
inline void write_vtp_cells(const std::string& path, const std::vector<double>& xyz, VtkCells kind,
                            const std::vector<std::int64_t>& connectivity,
                            const std::vector<std::int64_t>& offsets,
                            const std::vector<PointField>& cell_fields,
                            VtkFormat format = VtkFormat::binary) {
  const std::size_t n = xyz.size() / 3, cells = offsets.size();
  for (const auto& f : cell_fields)
    if (f.components < 1 || f.size() != cells * std::size_t(f.components))
      throw Error(
          fmt::format("write_vtp_cells {}: field {} has {} values for {} cells of {} "
                      "components",
                      path, f.name, f.size(), cells, f.components));
  std::int64_t last = 0;
  for (std::int64_t o : offsets) {
    if (o < last || std::size_t(o) > connectivity.size())
      throw Error(
          fmt::format("write_vtp_cells {}: cell offsets not rising within the {} "
                      "connectivity entries",
                      path, connectivity.size()));
    last = o;
  }
  for (std::int64_t p : connectivity)
    if (p < 0 || std::size_t(p) >= n)
      throw Error(fmt::format("write_vtp_cells {}: a cell names point {} of {}", path, p, n));
  // In file order: the cell fields, the points, the cells.
  std::vector<detail::VtpArray> arrays;
  for (const auto& f : cell_fields)
    arrays.push_back({detail::array_attributes(f), f.components, f.integer ? nullptr : &f.values,
                      f.integer ? &f.integers : nullptr});
  const std::size_t first = arrays.size();
  arrays.push_back({"type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"", 3, &xyz, nullptr});
  arrays.push_back({"type=\"Int64\" Name=\"connectivity\"", 1, nullptr, &connectivity});
  arrays.push_back({"type=\"Int64\" Name=\"offsets\"", 1, nullptr, &offsets});
  const char* tag = kind == VtkCells::verts ? "Verts" : kind == VtkCells::lines ? "Lines" : "Polys";
  const bool binary = format == VtkFormat::binary;
  std::uint64_t offset = 0;
  std::string body;
  for (std::size_t k = 0; k < arrays.size(); ++k) {
    const auto& a = arrays[k];
    const std::size_t count = a.reals ? a.reals->size() : a.ints->size();
    if (k == first) body += "</CellData>\n<Points>\n";
    if (k == first + 1) body += fmt::format("</Points>\n<{}>\n", tag);
    if (binary) {
      body +=
          fmt::format("<DataArray {} format=\"appended\" offset=\"{}\"/>\n", a.attributes, offset);
      offset += 8 + 8 * std::uint64_t(count);
      continue;
    }
    body += fmt::format("<DataArray {} format=\"ascii\">\n", a.attributes);
    for (std::size_t i = 0; i < count; ++i) {
      if (a.reals)
        fmt::format_to(std::back_inserter(body), "{}", (*a.reals)[i]);
      else
        fmt::format_to(std::back_inserter(body), "{}", (*a.ints)[i]);
      body += (i + 1) % a.components ? ' ' : '\n';
    }
    body += "</DataArray>\n";
  }
  std::string xml = fmt::format(
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n<Piece "
      "NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" "
      "NumberOfPolys=\"{}\">\n<CellData>\n",
      n, kind == VtkCells::verts ? cells : 0, kind == VtkCells::lines ? cells : 0,
      kind == VtkCells::polys ? cells : 0);
  xml += body + fmt::format("</{}>\n</Piece>\n</PolyData>\n", tag);
  if (binary) xml += "<AppendedData encoding=\"raw\">\n_";
  AtomicFile file(path, "wb");
  std::FILE* out = file.get();
  bool ok = std::fwrite(xml.data(), 1, xml.size(), out) == xml.size();
  if (binary) {
    std::string block;
    for (const auto& a : arrays) {
      block.clear();
      const std::size_t count = a.reals ? a.reals->size() : a.ints->size();
      detail::put_le(block, std::uint64_t(8 * count));
      if (a.reals)
        for (double v : *a.reals) detail::put_le(block, v);
      else
        for (std::int64_t v : *a.ints) detail::put_le(block, v);
      ok = ok && std::fwrite(block.data(), 1, block.size(), out) == block.size();
    }
    ok = ok && std::fputs("\n</AppendedData>\n", out) >= 0;
  }
  ok = ok && std::fputs("</VTKFile>\n", out) >= 0;
  file.commit(ok);
}

/// \brief A .pvd collection: (time, file) pairs, written (atomically) once at the end.
/// \brief The parallel file of one frame written in pieces (a run over MPI ranks, each writing
/// its own particles with write_vtp): the arrays every piece holds (`fields` as write_vtp took
/// them; only names, components and types are read) and the pieces' file names, relative to
/// the .pvtp. ParaView opens it as one dataset.
inline void write_pvtp(const std::string& path, const std::vector<PointField>& fields,
                       const std::vector<std::string>& pieces) {
  AtomicFile file(path);
  std::FILE* out = file.get();
  fmt::print(out,
             "<?xml version=\"1.0\"?>\n<VTKFile type=\"PPolyData\" version=\"1.0\" "
             "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PPolyData "
             "GhostLevel=\"0\">\n<PPointData>\n");
  for (const auto& f : fields) {
    std::string names;
    for (std::size_t c = 0; c < f.component_names.size(); ++c)
      names += fmt::format(" ComponentName{}=\"{}\"", c, f.component_names[c]);
    fmt::print(out, "<PDataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"{}/>\n",
               f.integer ? "Int64" : "Float64", f.name, f.components, names);
  }
  fmt::print(out,
             "</PPointData>\n<PPoints>\n<PDataArray type=\"Float64\" Name=\"Points\" "
             "NumberOfComponents=\"3\"/>\n</PPoints>\n");
  for (const auto& p : pieces) fmt::print(out, "<Piece Source=\"{}\"/>\n", p);
  fmt::print(out, "</PPolyData>\n</VTKFile>\n");
  file.commit();
}

class PvdSeries {
 public:
  void add(double time, std::string file) { items_.emplace_back(time, std::move(file)); }
  /// \brief Writes the collection: one dataset a frame (a .vtp, or the .pvtp of a run over MPI
  /// ranks, write_pvtp).
  void write(const std::string& path) const {
    AtomicFile file(path);
    std::FILE* out = file.get();
    fmt::print(out,
               "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n"
               "<Collection>\n");
    for (const auto& [t, f] : items_)
      fmt::print(out, "<DataSet timestep=\"{:.9g}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, f);
    fmt::print(out, "</Collection>\n</VTKFile>\n");
    file.commit();
  }
  std::size_t size() const { return items_.size(); }
  template <class Ar>
  void serialize(Ar& ar) {
    ar(items_);
  }

 private:
  std::vector<std::pair<double, std::string>> items_;
};

}  // namespace shatter::io
