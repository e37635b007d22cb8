// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Writers: VTU/PVD fields (bulk and interface line mesh), CSV time series, JSON.
#pragma once

#include <cfm/dynamics/explicit_solver.h>
#include <cfm/model/model.h>

#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace cfm::io
{
  /// One VTU frame of the bulk (deformed-ready: displacement as point data) and
  /// one of the interfaces (a line per edge through its two interface points);
  /// both collected in .pvd files that ParaView opens as time series.
  /// What a field frame holds (`subsection Output`, `Fields`).
  struct FieldSelection
  {
    bool bulk       = true; ///< cells: displacement, velocity, stress, strain
    bool interfaces = true; ///< interface points (lines of two per edge)
    /// Only the edges with a damaged or broken point (a crack study's frames at
    /// 0.5 us: the crack, not the 1e6 intact edges).
    bool damaged_only = false;
  };

  class FieldWriter
  {
  public:
    FieldWriter(std::string directory, const model::Model &model, FieldSelection selection = {});
    void write(const dynamics::ExplicitSolver &solver, double time);
    ~FieldWriter();

    /// Bytes of one frame of `model` at most (every interface point, when only
    /// damaged ones are written), for the size of a run's output before it starts.
    static double frame_bytes(const model::Model &model, FieldSelection selection = {});

  private:
    void close_collections();
    std::string                               directory;
    const model::Model                       &m;
    FieldSelection                            selection;
    std::vector<std::pair<double, std::string>> bulk_frames, interface_frames, tool_frames;
    std::size_t                               frames = 0;
  };

  /// time_series.csv: step, time_s, then the columns of the run's monitors
  /// (source/monitors/).
  class TimeSeriesWriter
  {
  public:
    TimeSeriesWriter(const std::string &file, const std::vector<std::string> &columns);
    /// One row: the step, the time and a value per column.
    void write(std::size_t step, double time, const std::vector<double> &values);

    /// Bytes of one row at most (15 significant digits per number).
    static double row_bytes(std::size_t n_columns);

  private:
    std::ofstream out;
  };

  /// Minimal JSON object writer, enough for summary.json and reports.
  class JsonObject
  {
  public:
    JsonObject &add(const std::string &key, double value);
    JsonObject &add(const std::string &key, long long value);
    JsonObject &add(const std::string &key, const std::string &value);
    JsonObject &add_raw(const std::string &key, const std::string &json);
    std::string str() const;

  private:
    std::vector<std::pair<std::string, std::string>> items;
  };
  std::string json_string(const std::string &s);
} // namespace cfm::io
