// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Writers: field frames (bulk and interface line mesh; VTU/PVTU/PVD or HDF5/XDMF),
// CSV time series, JSON.
#pragma once

#include <cfm/dynamics/explicit_solver.h>
#include <cfm/model/model.h>

#include <mpi.h>

#include <cstdint>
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

  /// The file format of field frames (`subsection Output`, `Field format`).
  enum class FieldFormat
  {
    vtu, ///< a .vtu per frame and rank (.pvtu records on several ranks), .pvd series
    hdf5 ///< one HDF5 file per frame written by every rank at once, .xdmf series
  };

  /// One mesh of a frame (bulk, interfaces or tools) as this rank writes it:
  /// points, cells of one kind and their arrays (float32, as ParaView reads them).
  struct FieldPiece
  {
    struct Array
    {
      std::string        name;
      int                components;
      std::vector<float> data;
    };
    std::string               name;           ///< "bulk", "interfaces", "tools"
    std::vector<float>        points;         ///< 3 per point
    std::vector<std::int32_t> connectivity;   ///< nodes_per_cell per cell, into points
    int                       nodes_per_cell = 3;
    std::vector<Array>        point_arrays, cell_arrays;

    std::size_t n_points() const { return points.size() / 3; }
    std::size_t n_cells() const { return connectivity.size() / nodes_per_cell; }
  };

  /// Every rank constructs it and calls write() at the same steps (collective).
  /// A per-rank model's ranks each write their owned cells and interface points
  /// (VTU: one piece per rank and a .pvtu record by rank 0; HDF5: their rows of
  /// the frame's datasets); a replicated model's rank 0 writes the whole (after
  /// gather_state). Rank 0 alone writes the small records (.pvd, .xdmf).
  class FieldWriter
  {
  public:
    FieldWriter(std::string directory, const model::Model &model, FieldSelection selection = {},
                FieldFormat format = FieldFormat::vtu, MPI_Comm comm = MPI_COMM_NULL);
    void write(const dynamics::ExplicitSolver &solver, double time);
    ~FieldWriter();
    /// Saves or loads the frames written so far (a checkpoint). Loading, rank 0
    /// removes the frames the earlier run wrote after the checkpoint and rewrites
    /// the series records (.pvd, .xdmf) to the frames kept.
    void checkpoint(StateArchive &archive);

    /// Bytes of one frame of `model` at most (every interface point, when only
    /// damaged ones are written), for the size of a run's output before it starts.
    static double frame_bytes(const model::Model &model, FieldSelection selection = {});

  private:
    FieldPiece bulk_piece(const dynamics::ExplicitSolver &solver) const;
    FieldPiece interface_piece(const dynamics::ExplicitSolver &solver) const;
    FieldPiece tool_piece(const dynamics::ExplicitSolver &solver) const;
    /// Writes `piece` as VTU: this rank's piece, and rank 0 a .pvtu of all.
    void write_vtu_frame(const FieldPiece &piece, const std::string &frame_name, double time);
    void close_collections();

    struct Frame
    {
      double        time;
      std::string   file;                   ///< relative to the output directory
      std::uint64_t n_points = 0, n_cells = 0; ///< over all ranks (HDF5)
    };
    struct Series // one mesh's frames
    {
      std::string        name;
      std::vector<Frame> frames;
      FieldPiece         layout; ///< its arrays' names and sizes (no data)
    };
    Series &series(const FieldPiece &piece);
    void    write_xdmf(const Series &s) const;

    std::string         directory;
    const model::Model &m;
    FieldSelection      selection;
    FieldFormat         format;
    MPI_Comm            comm;
    int                 rank = 0, ranks = 1;
    bool                pieces_per_rank; ///< a per-rank model: every rank writes its part
    bool                writes;          ///< this rank writes (all on a per-rank model, else rank 0)
    std::vector<Series> all_series;
    std::size_t         frames = 0;
  };

  /// HDF5 (source/io/hdf5_output.cc): writes `pieces` into one new file, each
  /// under a group of its name (points, cells, then every array), every rank
  /// its rows after those of the lower ranks (collective over comm; a rank may
  /// have no rows). Returns per piece the global number of points and cells.
  std::vector<std::pair<std::uint64_t, std::uint64_t>>
  write_hdf5_pieces(const std::string &file, const std::vector<const FieldPiece *> &pieces,
                    MPI_Comm comm);

  /// time_series.csv: step, time_s, then the columns of the run's monitors
  /// (source/monitors/).
  class TimeSeriesWriter
  {
  public:
    TimeSeriesWriter(const std::string &file, const std::vector<std::string> &columns);
    /// Continues `file` after its first `bytes` bytes (a restart drops the rows
    /// the earlier run wrote after its checkpoint; continue_file).
    TimeSeriesWriter(const std::string &file, std::uint64_t bytes);
    /// The bytes written so far (every row is flushed).
    std::uint64_t bytes() { return std::uint64_t(out.tellp()); }
    /// One row: the step, the time and a value per column.
    void write(std::size_t step, double time, const std::vector<double> &values);

    /// Bytes of one row at most (15 significant digits per number).
    static double row_bytes(std::size_t n_columns);

  private:
    std::ofstream out;
  };

  /// Opens `file` to write on after its first `bytes` bytes, cutting off the rest
  /// (a restart continues a CSV where its checkpoint was taken). Throws
  /// std::runtime_error naming the file if it is missing or shorter: not the file
  /// the checkpoint's run wrote.
  void continue_file(std::ofstream &out, const std::string &file, std::uint64_t bytes);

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
