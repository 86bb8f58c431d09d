// SPDX-License-Identifier: MIT
#pragma once
// Output observer of the crack view (observe/cracks.hpp): a .vtp of crack facets at each
// snapshot time, their .pvd series, each body's crack length at each, and a CSV of the last.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "shatter/core/error.hpp"
#include "shatter/io/csv.hpp"
#include "shatter/io/json.hpp"
#include "shatter/io/vtk.hpp"
#include "shatter/observe/cracks.hpp"
#include "shatter/observe/global.hpp"

namespace shatter::observe {

/// \brief The crack measure of one frame: per body (CrackView::bodies), debonds, facet count.
struct CrackRecord {
  double time_s = 0;
  std::vector<double> bodies;  ///< 2D [m], 3D [m^2], 1D [-] (see CrackView)
  double debonded = 0;
  std::size_t facets = 0;
  template <class Ar>
  void serialize(Ar& ar) {
    ar(time_s, bodies, debonded, facets);
  }
};

/// \brief Writes DIR/PREFIX_NNNN.vtp, the crack facets (cracks_of) at the start, at the first
/// step at or after each of `times` [s] (or every `interval`) and at the end, and DIR/PREFIX.pvd
/// listing them: the same schedule and frame numbers as a VtkSnapshots given the same times, so
/// each crack frame lies beside its particles' frame. Cells: points (1D), lines (2D, the facet
/// segments) or quadrilaterals (3D); cell data `body` (Int64), `status` (Int64, CrackStatus: 1
/// open, 2 separated, 3 broken, 4 debonded), `opening` [m] (r - r0), `measure` (the facet's length
/// [m] in 2D, area [m^2] in 3D) and `normal` (unit, padded to 3). Keeps each frame's CrackRecord
/// and every frame's facets for write_csv. Under MPI every rank computes the view (collective) and
/// rank 0 writes one whole file a frame. The view is computed at frames only.
class CrackSnapshots {
 public:
  CrackSnapshots(std::string dir, std::vector<double> times, std::string prefix = "cracks",
                 io::VtkFormat format = io::VtkFormat::binary)
      : dir_(std::move(dir)),
        prefix_(std::move(prefix)),
        format_(format),
        times_(std::move(times)) {
    std::sort(times_.begin(), times_.end());
    next_ = times_.empty() ? std::numeric_limits<double>::infinity() : times_.front();
  }

  /// \brief ... or every `interval` seconds of simulated time (and at the start and end), as a
  /// VtkSnapshots with that interval.
  CrackSnapshots(std::string dir, double interval, std::string prefix = "cracks",
                 io::VtkFormat format = io::VtkFormat::binary)
      : dir_(std::move(dir)), prefix_(std::move(prefix)), format_(format), interval_(interval) {
    require_positive("CrackSnapshots", "interval", interval, "s");
  }

  template <class Sim>
  void on_start(const Sim& sim) {
    write(sim);
  }
  template <class Sim>
  void on_step(const Sim& sim) {
    if (double(sim.time()) >= next_ * (1 - 1e-12)) write(sim);
  }
  template <class Sim>
  void on_end(const Sim& sim) {
    if (last_ != double(sim.time())) write(sim);
    if (rank_of(sim) == 0) series_.write(dir_ + "/" + prefix_ + ".pvd");
  }

  const std::vector<CrackRecord>& records() const { return records_; }
  std::size_t written() const { return series_.size(); }

  /// \brief Frame `frame`'s facets (the last by default) as CSV: 2D x0_m,y0_m,x1_m,y1_m (the
  /// segment's ends), body, opening_m, status, length_m; 1D x_m, body, opening_m, status; 3D
  /// centre x_m,y_m,z_m, normal nx,ny,nz, area_m2, body, opening_m, status.
  void write_csv(const std::string& path, std::size_t frame = npos) const {
    require(!tables_.empty(), "CrackSnapshots::write_csv", "frames written", 0, "at least one");
    const std::size_t f = frame == npos ? tables_.size() - 1 : frame;
    require(f < tables_.size(), "CrackSnapshots::write_csv", "frame", double(f),
            fmt::format("[0, {})", tables_.size()));
    io::write_csv(path, header_, tables_[f]);
  }
  /// \brief The frame nearest the time t [s] (npos before the first).
  std::size_t frame_at(double t) const {
    std::size_t best = npos;
    for (std::size_t k = 0; k < records_.size(); ++k)
      if (best == npos || std::abs(records_[k].time_s - t) < std::abs(records_[best].time_s - t))
        best = k;
    return best;
  }
  static constexpr std::size_t npos = std::size_t(-1);

  /// \brief The crack measure of every frame: {"unit", "time_s": [...], "<body name>": [...] for
  /// each body with springs, "debonded": [...]} (body names as the scene gives them).
  io::JsonObject json() const {
    io::JsonObject o;
    o.set("unit", unit_);
    std::vector<double> t, deb;
    for (const auto& r : records_) {
      t.push_back(r.time_s);
      deb.push_back(r.debonded);
    }
    o.set("time_s", t);
    for (std::size_t b = 0; b < names_.size(); ++b) {
      if (!springs_[b]) continue;
      std::vector<double> v;
      for (const auto& r : records_) v.push_back(b < r.bodies.size() ? r.bodies[b] : 0.0);
      o.set(names_[b], v);
    }
    o.set("debonded", deb);
    return o;
  }

  template <class Ar>
  void serialize(Ar& ar) {
    ar(next_, last_, next_time_, series_, records_, header_, tables_, names_, springs_, unit_);
  }

 private:
  template <class Sim>
  void write(const Sim& sim) {
    constexpr int dim = Sim::dim;
    using S = typename Sim::StateT::SchemeT;
    const CrackView<dim> view = cracks_of(sim);
    names_.clear();
    springs_.clear();
    for (const auto& b : sim.bodies()) {
      names_.push_back(b.name);
      springs_.push_back(S::Bonds::enabled && !b.rebuilt);
    }
    unit_ = dim == 1 ? "cracks per unit cross-section [-] (uniaxial strain)"
            : dim == 2
                ? "m: crack length in the plane (plane strain: per metre of depth; r-z: in the "
                  "meridian plane)"
                : "m^2: crack area";
    const std::string name = fmt::format("{}_{:04d}.vtp", prefix_, series_.size());
    if (rank_of(sim) == 0) write_vtp(dir_ + "/" + name, view);
    tables_.push_back(table(view));
    records_.push_back({double(sim.time()), view.bodies, view.debonded, view.facets.size()});
    series_.add(double(sim.time()), name);
    last_ = double(sim.time());
    if (interval_ > 0) {
      while (next_ <= last_ * (1 + 1e-12)) next_ += interval_;
      return;
    }
    while (next_time_ < times_.size() && times_[next_time_] <= last_ * (1 + 1e-12)) ++next_time_;
    next_ =
        next_time_ < times_.size() ? times_[next_time_] : std::numeric_limits<double>::infinity();
  }

  template <int Dim>
  void write_vtp(const std::string& path, const CrackView<Dim>& view) const {
    std::vector<double> xyz;
    std::vector<std::int64_t> conn, offsets;
    auto body = io::PointField::integral("body", 1), status = io::PointField::integral("status", 1);
    io::PointField opening("opening", 1), measure("measure", 1), normal("normal", 3);
    for (const auto& f : view.facets) {
      for (const auto& c : facet_corners(f)) {
        conn.push_back(std::int64_t(xyz.size() / 3));
        xyz.insert(xyz.end(), c.begin(), c.end());
      }
      offsets.push_back(std::int64_t(conn.size()));
      body.integers.push_back(f.body);
      status.integers.push_back(f.status);
      opening.values.push_back(f.opening);
      measure.values.push_back(f.measure);
      for (int c = 0; c < 3; ++c) normal.values.push_back(c < Dim ? f.normal[c] : 0.0);
    }
    const io::VtkCells kind = Dim == 1   ? io::VtkCells::verts
                              : Dim == 2 ? io::VtkCells::lines
                                         : io::VtkCells::polys;
    io::write_vtp_cells(path, xyz, kind, conn, offsets, {body, status, opening, measure, normal},
                        format_);
  }

  template <int Dim>
  std::vector<std::vector<double>> table(const CrackView<Dim>& view) {
    if constexpr (Dim == 1)
      header_ = {"x_m", "body", "opening_m", "status"};
    else if constexpr (Dim == 2)
      header_ = {"x0_m", "y0_m", "x1_m", "y1_m", "body", "opening_m", "status", "length_m"};
    else
      header_ = {"x_m", "y_m", "z_m", "nx", "ny", "nz", "area_m2", "body", "opening_m", "status"};
    std::vector<std::vector<double>> columns(header_.size());
    for (const auto& f : view.facets) {
      std::vector<double> row;
      if constexpr (Dim == 2) {
        const auto c = facet_corners(f);
        row = {c[0][0], c[0][1], c[1][0], c[1][1]};
      } else {
        row.assign(f.centre.begin(), f.centre.end());
        if constexpr (Dim == 3) {
          row.insert(row.end(), f.normal.begin(), f.normal.end());
          row.push_back(f.measure);
        }
      }
      row.insert(row.end(), {double(f.body), f.opening, double(f.status)});
      if constexpr (Dim == 2) row.push_back(f.measure);
      for (std::size_t k = 0; k < row.size(); ++k) columns[k].push_back(row[k]);
    }
    return columns;
  }

  std::string dir_, prefix_;
  io::VtkFormat format_;
  std::vector<double> times_;
  double interval_ = 0;  ///< > 0: frames on this interval instead of at times_ [s]
  double next_ = 0, last_ = -1;
  std::size_t next_time_ = 0;
  io::PvdSeries series_;
  std::vector<CrackRecord> records_;
  std::vector<std::string> header_, names_;
  std::vector<std::vector<std::vector<double>>> tables_;  // each frame's CSV columns
  std::vector<std::uint8_t> springs_;                     // whether each body has springs
  std::string unit_;
};

}  // namespace shatter::observe
