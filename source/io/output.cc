// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Our own VTU writer (raw appended binary): the discontinuous nodes of breakable
// regions map one-to-one onto VTU points, and the interface line mesh has no
// deal.II counterpart; writing both directly is short, fast, and keeps deal.II
// headers out of this translation unit. The HDF5 frames: hdf5_output.cc.
#include <cfm/io/output.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <cstdio>

namespace cfm::io
{
  namespace
  {
    /// A piece as a VTU file (raw appended binary).
    void write_vtu(const std::string &file, const FieldPiece &piece, std::uint8_t cell_type)
    {
      const std::size_t n_points = piece.n_points(), n_cells = piece.n_cells();
      std::vector<std::int32_t> offsets(n_cells);
      for (std::size_t c = 0; c < n_cells; ++c)
        offsets[c] = std::int32_t((c + 1) * piece.nodes_per_cell);
      std::vector<std::uint8_t> types(n_cells, cell_type);

      std::ofstream      out(file, std::ios::binary);
      std::uint64_t      offset = 0;
      std::ostringstream head;
      auto array_header = [&](const std::string &type, const std::string &name, int components,
                              std::size_t bytes) {
        head << "<DataArray type=\"" << type << "\" Name=\"" << name
             << "\" NumberOfComponents=\"" << components << "\" format=\"appended\" offset=\""
             << offset << "\"/>\n";
        offset += sizeof(std::uint64_t) + bytes;
      };
      head << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
              "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n"
           << "<Piece NumberOfPoints=\"" << n_points << "\" NumberOfCells=\"" << n_cells << "\">\n";
      head << "<PointData>\n";
      for (const auto &a : piece.point_arrays)
        array_header("Float32", a.name, a.components, a.data.size() * 4);
      head << "</PointData>\n<CellData>\n";
      for (const auto &a : piece.cell_arrays)
        array_header("Float32", a.name, a.components, a.data.size() * 4);
      head << "</CellData>\n<Points>\n";
      array_header("Float32", "Points", 3, piece.points.size() * 4);
      head << "</Points>\n<Cells>\n";
      array_header("Int32", "connectivity", 1, piece.connectivity.size() * 4);
      array_header("Int32", "offsets", 1, offsets.size() * 4);
      array_header("UInt8", "types", 1, types.size());
      head << "</Cells>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
      out << head.str();
      auto raw = [&](const void *data, std::size_t bytes) {
        const std::uint64_t n = bytes;
        out.write(reinterpret_cast<const char *>(&n), sizeof n);
        out.write(static_cast<const char *>(data), std::streamsize(bytes));
      };
      for (const auto &a : piece.point_arrays)
        raw(a.data.data(), a.data.size() * 4);
      for (const auto &a : piece.cell_arrays)
        raw(a.data.data(), a.data.size() * 4);
      raw(piece.points.data(), piece.points.size() * 4);
      raw(piece.connectivity.data(), piece.connectivity.size() * 4);
      raw(offsets.data(), offsets.size() * 4);
      raw(types.data(), types.size());
      out << "\n</AppendedData>\n</VTKFile>\n";
      if (!out.flush())
        throw std::runtime_error("cannot write " + file);
    }

    /// The .pvtu record of `pieces` (file names relative to the record) of the
    /// layout of `piece`.
    void write_pvtu(const std::string &file, const FieldPiece &piece,
                    const std::vector<std::string> &pieces)
    {
      std::ofstream out(file);
      out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" "
             "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
             "<PUnstructuredGrid GhostLevel=\"0\">\n<PPointData>\n";
      auto arrays = [&](const std::vector<FieldPiece::Array> &list) {
        for (const auto &a : list)
          out << "<PDataArray type=\"Float32\" Name=\"" << a.name << "\" NumberOfComponents=\""
              << a.components << "\"/>\n";
      };
      arrays(piece.point_arrays);
      out << "</PPointData>\n<PCellData>\n";
      arrays(piece.cell_arrays);
      out << "</PCellData>\n<PPoints>\n<PDataArray type=\"Float32\" NumberOfComponents=\"3\"/>\n"
             "</PPoints>\n";
      for (const auto &p : pieces)
        out << "<Piece Source=\"" << p << "\"/>\n";
      out << "</PUnstructuredGrid>\n</VTKFile>\n";
      if (!out.flush())
        throw std::runtime_error("cannot write " + file);
    }

    void write_pvd(const std::string &file, const std::vector<std::pair<double, std::string>> &frames)
    {
      std::ofstream out(file);
      out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
      out << std::setprecision(10);
      for (const auto &[t, name] : frames)
        out << "<DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << name << "\"/>\n";
      out << "</Collection>\n</VTKFile>\n";
    }

    /// A piece's arrays without their data: what the records (.pvtu, .xdmf) name.
    FieldPiece layout_of(const FieldPiece &piece)
    {
      FieldPiece layout;
      layout.name           = piece.name;
      layout.nodes_per_cell = piece.nodes_per_cell;
      for (const auto &a : piece.point_arrays)
        layout.point_arrays.push_back({a.name, a.components, {}});
      for (const auto &a : piece.cell_arrays)
        layout.cell_arrays.push_back({a.name, a.components, {}});
      return layout;
    }
  } // namespace

  FieldWriter::FieldWriter(std::string dir, const model::Model &model, FieldSelection chosen,
                           FieldFormat file_format, MPI_Comm communicator)
    : directory(std::move(dir))
    , m(model)
    , selection(chosen)
    , format(file_format)
    , comm(communicator)
  {
    if (comm != MPI_COMM_NULL)
      {
        MPI_Comm_rank(comm, &rank);
        MPI_Comm_size(comm, &ranks);
      }
    pieces_per_rank = m.partitioned && ranks > 1;
    writes          = pieces_per_rank || rank == 0;
    if (format == FieldFormat::hdf5 && comm == MPI_COMM_NULL)
      throw std::invalid_argument("FieldWriter: HDF5 frames need the ranks' communicator");
  }

  FieldWriter::~FieldWriter() = default;

  FieldPiece FieldWriter::bulk_piece(const dynamics::ExplicitSolver &solver) const
  {
    // This rank's cells (none if another rank writes the whole) and the nodes they
    // use, in node order (all of them, as they are, for a whole model).
    const std::size_t   n_cells = !writes ? 0 : m.partitioned ? m.owned_cells : m.n_cells;
    std::vector<std::int32_t> written(m.n_nodes, -1);
    for (std::size_t k = 0; k < 3 * n_cells; ++k)
      written[m.cell_nodes[k]] = 0;
    std::vector<unsigned> nodes;
    for (std::size_t n = 0; n < m.n_nodes; ++n)
      if (written[n] == 0)
        written[n] = std::int32_t(nodes.size()), nodes.push_back(unsigned(n));

    FieldPiece piece;
    piece.name           = "bulk";
    piece.nodes_per_cell = 3;
    const std::size_t  np = nodes.size();
    std::vector<float> disp(3 * np), vel(3 * np);
    piece.points.assign(3 * np, 0.0f);
    const auto &u = solver.displacement();
    const auto &v = solver.velocity();
    for (std::size_t i = 0; i < np; ++i)
      for (int d = 0; d < 2; ++d)
        {
          const std::size_t dof = 2 * nodes[i] + d;
          piece.points[3 * i + d] = float(m.reference_position[dof]);
          disp[3 * i + d]         = float(u[dof]);
          vel[3 * i + d]          = float(v[dof]);
        }
    std::vector<double> strain, stress;
    if (n_cells > 0)
      solver.cell_fields(strain, stress);
    std::vector<float> s(3 * n_cells), e(3 * n_cells), region(n_cells);
    piece.connectivity.resize(3 * n_cells);
    for (std::size_t c = 0; c < n_cells; ++c)
      {
        for (int k = 0; k < 3; ++k)
          {
            s[3 * c + k]                  = float(stress[3 * c + k]);
            e[3 * c + k]                  = float(strain[3 * c + k]);
            piece.connectivity[3 * c + k] = written[m.cell_nodes[3 * c + k]];
          }
        region[c] = float(m.cell_region[c]);
      }
    piece.point_arrays.push_back({"displacement", 3, std::move(disp)});
    piece.point_arrays.push_back({"velocity", 3, std::move(vel)});
    piece.cell_arrays.push_back({"stress_xx_yy_xy", 3, std::move(s)});
    piece.cell_arrays.push_back({"strain_xx_yy_gxy", 3, std::move(e)});
    piece.cell_arrays.push_back({"region", 1, std::move(region)});
    // Which rank computed the cell: the partition, as ParaView users colour by.
    if (m.partitioned)
      piece.cell_arrays.push_back({"rank", 1, std::vector<float>(n_cells, float(m.rank))});
    return piece;
  }

  FieldPiece FieldWriter::interface_piece(const dynamics::ExplicitSolver &solver) const
  {
    // One point per interface point at the middle of its node pair; points 2k and
    // 2k+1 belong to the same edge (model.cc) and form a line. This rank's: its
    // owned points (an edge's two points have one owner, its side-A cell's rank).
    const std::size_t n_points = !writes ? 0 : m.partitioned ? m.owned_points : m.n_interface_points;
    // The points written: all, or those of the edges with a damaged or broken
    // point (both points of such an edge, so that it draws as a line).
    std::vector<std::size_t> kept;
    for (std::size_t e = 0; e < n_points / 2; ++e)
      {
        bool keep = !selection.damaged_only;
        for (std::size_t p = 2 * e; p < 2 * e + 2 && !keep; ++p)
          {
            const auto h = solver.history(p);
            keep         = h.broken || m.laws[m.point_law[p]]->damage(h) > 0;
          }
        if (keep)
          kept.insert(kept.end(), {2 * e, 2 * e + 1});
      }
    const std::size_t   np = kept.size();
    std::vector<double> jump, traction;
    if (np > 0)
      solver.interface_fields(jump, traction);
    const auto        &u = solver.displacement();
    std::vector<float> disp(3 * np), opening(np), slip(np), tn(np), ts(np), damage(np),
      broken(np), dissipated(np), damaged_at(np, -1.0f), failed_at(np, -1.0f);
    const auto &damage_times  = solver.first_damage_times();
    const auto &failure_times = solver.failure_times();
    // The history fields the laws of the run declare, by name (a point whose law
    // has no such field shows 0).
    std::vector<std::string>           field_names;
    std::vector<std::vector<unsigned>> field_slot(m.laws.size());
    for (std::size_t l = 0; l < m.laws.size(); ++l)
      for (const auto &f : m.laws[l]->history_fields())
        {
          const auto it = std::find(field_names.begin(), field_names.end(), f.name);
          field_slot[l].push_back(unsigned(it - field_names.begin()));
          if (it == field_names.end())
            field_names.push_back(f.name);
        }
    std::vector<std::vector<float>> fields(field_names.size(), std::vector<float>(np, 0.0f));
    FieldPiece piece;
    piece.name           = "interfaces";
    piece.nodes_per_cell = 2;
    piece.points.assign(3 * np, 0.0f);
    for (std::size_t i = 0; i < np; ++i)
      {
        const std::size_t p = kept[i];
        const unsigned    a = m.point_nodes[2 * p], b = m.point_nodes[2 * p + 1];
        for (int d = 0; d < 2; ++d)
          {
            piece.points[3 * i + d] = float(m.reference_position[2 * a + d]);
            disp[3 * i + d]         = float(0.5 * (u[2 * a + d] + u[2 * b + d]));
          }
        const auto  h   = solver.history(p);
        const auto &law = *m.laws[m.point_law[p]];
        opening[i]      = float(jump[2 * p]);
        slip[i]         = float(jump[2 * p + 1]);
        tn[i]           = float(traction[2 * p]);
        ts[i]           = float(traction[2 * p + 1]);
        damage[i]       = float(law.damage(h));
        broken[i]       = float(h.broken);
        dissipated[i]   = float(h.dissipated);
        if (!damage_times.empty())
          damaged_at[i] = float(damage_times[p]), failed_at[i] = float(failure_times[p]);
        for (std::size_t k = 0; k < field_slot[m.point_law[p]].size(); ++k)
          fields[field_slot[m.point_law[p]][k]][i] = float(h.field[k]);
      }
    piece.connectivity.resize(np);
    for (std::size_t p = 0; p < np; ++p)
      piece.connectivity[p] = std::int32_t(p);
    piece.point_arrays.push_back({"displacement", 3, std::move(disp)});
    piece.point_arrays.push_back({"opening", 1, std::move(opening)});
    piece.point_arrays.push_back({"slip", 1, std::move(slip)});
    piece.point_arrays.push_back({"normal_traction", 1, std::move(tn)});
    piece.point_arrays.push_back({"shear_traction", 1, std::move(ts)});
    piece.point_arrays.push_back({"damage", 1, std::move(damage)});
    // 0 intact, 1 failed in tension, 2 failed in compression-shear.
    piece.point_arrays.push_back({"broken", 1, std::move(broken)});
    piece.point_arrays.push_back({"dissipated_energy", 1, std::move(dissipated)});
    // When the point was first damaged and when it failed [s] (the time series'
    // sampling; -1 not yet, 0 pre-cracked): a crack's history in one frame,
    // coloured by failure time.
    piece.point_arrays.push_back({"first_damage_time", 1, std::move(damaged_at)});
    piece.point_arrays.push_back({"failure_time", 1, std::move(failed_at)});
    // "history_" + the law's name: a field may share its name with an output above
    // (the thesis law's shear_traction is its friction memory).
    for (std::size_t k = 0; k < field_names.size(); ++k)
      piece.point_arrays.push_back({"history_" + field_names[k], 1, std::move(fields[k])});
    return piece;
  }

  FieldPiece FieldWriter::tool_piece(const dynamics::ExplicitSolver &solver) const
  {
    // Rigid tools: their outlines where they are, as lines, so that a scene's
    // platens and pins show beside the bulk (written by rank 0: every rank moves
    // the same tools).
    FieldPiece piece;
    piece.name           = "tools";
    piece.nodes_per_cell = 2;
    std::vector<float> tool_id;
    for (std::size_t t = 0; t < solver.n_tools() && rank == 0; ++t)
      {
        const auto        outline = solver.tool_outline(t);
        const auto        first   = std::int32_t(piece.n_points());
        const std::size_t n       = outline.size();
        for (const auto &p : outline)
          {
            piece.points.insert(piece.points.end(), {float(p[0]), float(p[1]), 0.0f});
            tool_id.push_back(float(t));
          }
        const std::size_t n_lines = solver.tool_closed(t) ? n : n - 1;
        for (std::size_t j = 0; j < n_lines; ++j)
          piece.connectivity.insert(piece.connectivity.end(),
                                    {first + std::int32_t(j), first + std::int32_t((j + 1) % n)});
      }
    piece.point_arrays.push_back({"tool", 1, std::move(tool_id)});
    return piece;
  }

  FieldWriter::Series &FieldWriter::series(const FieldPiece &piece)
  {
    for (auto &s : all_series)
      if (s.name == piece.name)
        return s;
    all_series.push_back({piece.name, {}, layout_of(piece)});
    return all_series.back();
  }

  void FieldWriter::write_vtu_frame(const FieldPiece &piece, const std::string &frame_name,
                                    const double time)
  {
    const std::uint8_t cell_type = piece.nodes_per_cell == 3 ? 5 /* VTK_TRIANGLE */ : 3 /* VTK_LINE */;
    auto              &s         = series(piece);
    if (!pieces_per_rank)
      {
        const std::string file = "fields/" + frame_name + ".vtu";
        write_vtu(directory + "/" + file, piece, cell_type);
        s.frames.push_back({time, file});
        return;
      }
    // deal.II's naming (DataOutInterface::write_vtu_with_pvtu_record): frame.rank.vtu
    // beside frame.pvtu.
    auto piece_name = [&](int r) {
      char text[32];
      std::snprintf(text, sizeof text, ".%04d.vtu", r);
      return frame_name + text;
    };
    write_vtu(directory + "/fields/" + piece_name(rank), piece, cell_type);
    if (rank == 0)
      {
        std::vector<std::string> pieces;
        for (int r = 0; r < ranks; ++r)
          pieces.push_back(piece_name(r));
        write_pvtu(directory + "/fields/" + frame_name + ".pvtu", piece, pieces);
      }
    s.frames.push_back({time, "fields/" + frame_name + ".pvtu"});
  }

  void FieldWriter::write(const dynamics::ExplicitSolver &solver, const double time)
  {
    if (frames == 0 && writes) // (here, so that a failure is the write's, with its reason)
      std::filesystem::create_directories(directory + "/fields");
    const std::size_t frame = frames++;
    char              number[16];
    std::snprintf(number, sizeof number, "%05zu", frame);

    std::vector<FieldPiece> pieces;
    if (selection.bulk)
      pieces.push_back(bulk_piece(solver));
    if (selection.interfaces && m.n_interface_points > 0)
      pieces.push_back(interface_piece(solver));
    if (solver.n_tools() > 0)
      pieces.push_back(tool_piece(solver));

    if (format == FieldFormat::vtu)
      {
        if (writes)
          for (const auto &piece : pieces)
            write_vtu_frame(piece, piece.name + "_" + number, time);
      }
    else
      {
        // One file per frame holding every mesh; every rank writes its rows.
        const std::string file = std::string("fields/frame_") + number + ".h5";
        std::vector<const FieldPiece *> list;
        for (const auto &piece : pieces)
          list.push_back(&piece);
        const auto sizes = write_hdf5_pieces(directory + "/" + file, list, comm);
        for (std::size_t k = 0; k < pieces.size(); ++k)
          series(pieces[k]).frames.push_back({time, file, sizes[k].first, sizes[k].second});
      }
    if (rank == 0)
      close_collections();
  }

  namespace
  {
    /// Strings as one text item, a line each (names and file names hold no newline).
    void checkpoint_lines(StateArchive &a, const std::string &name, std::vector<std::string> &lines)
    {
      std::string joined;
      for (const auto &l : lines)
        joined += l + '\n';
      a.text(name, joined, StateArchive::root());
      if (a.saving())
        return;
      lines.clear();
      std::istringstream in(joined);
      for (std::string l; std::getline(in, l);)
        lines.push_back(l);
    }
  } // namespace

  void FieldWriter::checkpoint(StateArchive &a)
  {
    a.enter("fields");
    std::uint64_t written = frames;
    a.value("frames", written, StateArchive::root()); // (the records are rank 0's)
    frames = std::size_t(written);
    // Every rank saves the same items (a replicated model's other ranks hold no
    // series): the three series by name, present or not.
    std::vector<Series> loaded;
    for (const char *name : {"bulk", "interfaces", "tools"})
      {
        a.enter(name);
        Series *s = nullptr;
        for (auto &candidate : all_series)
          if (candidate.name == name)
            s = &candidate;
        Series empty{name, {}, {}};
        Series &series = s ? *s : empty;
        std::uint8_t present = s ? 1 : 0;
        a.value("present", present, StateArchive::root());
        std::vector<double>        times;
        std::vector<std::string>   files;
        std::vector<std::uint64_t> points, cells;
        for (const auto &f : series.frames)
          times.push_back(f.time), files.push_back(f.file), points.push_back(f.n_points),
            cells.push_back(f.n_cells);
        a.vector("times", times, StateArchive::root());
        checkpoint_lines(a, "files", files);
        a.vector("points", points, StateArchive::root());
        a.vector("cells", cells, StateArchive::root());
        auto &layout = series.layout;
        std::int32_t nodes_per_cell = layout.nodes_per_cell;
        a.value("nodes_per_cell", nodes_per_cell, StateArchive::root());
        for (auto *arrays : {&layout.point_arrays, &layout.cell_arrays})
          {
            const std::string      kind = arrays == &layout.point_arrays ? "point_arrays" : "cell_arrays";
            std::vector<std::string>  names;
            std::vector<std::int32_t> components;
            for (const auto &array : *arrays)
              names.push_back(array.name), components.push_back(array.components);
            checkpoint_lines(a, kind + "/names", names);
            a.vector(kind + "/components", components, StateArchive::root());
            if (!a.saving())
              {
                arrays->clear();
                for (std::size_t i = 0; i < names.size() && i < components.size(); ++i)
                  arrays->push_back({names[i], components[i], {}});
              }
          }
        a.leave();
        if (a.saving() || !present)
          continue;
        if (files.size() != times.size() || points.size() != times.size() || cells.size() != times.size())
          throw std::runtime_error("the checkpoint's field series '" + std::string(name) + "' is inconsistent");
        Series restored{name, {}, layout};
        restored.layout.name           = name;
        restored.layout.nodes_per_cell = nodes_per_cell;
        for (std::size_t i = 0; i < times.size(); ++i)
          restored.frames.push_back({times[i], files[i], points[i], cells[i]});
        loaded.push_back(std::move(restored));
      }
    a.leave();
    if (a.saving())
      return;
    all_series = std::move(loaded);
    // The earlier run's frames after the checkpoint: gone, and the records
    // name only the frames kept (the restarted run writes the next ones).
    if (rank == 0)
      {
        const std::filesystem::path fields_directory = directory + "/fields";
        std::error_code             error;
        if (std::filesystem::is_directory(fields_directory, error))
          for (const auto &entry : std::filesystem::directory_iterator(fields_directory))
            {
              // <name>_NNNNN.vtu/.pvtu/.RRRR.vtu and frame_NNNNN.h5
              const std::string file = entry.path().filename().string();
              const auto        at   = file.find('_');
              if (at == std::string::npos || at + 6 > file.size())
                continue;
              const std::string number = file.substr(at + 1, 5);
              if (number.find_first_not_of("0123456789") == std::string::npos &&
                  std::stoul(number) >= frames)
                std::filesystem::remove(entry.path());
            }
        close_collections();
      }
  }

  void FieldWriter::write_xdmf(const Series &s) const
  {
    // XDMF 3 (ParaView's "Xdmf3 Reader"): a temporal collection of the frames,
    // each a uniform grid whose data items point into the frame's HDF5 file.
    std::ofstream out(directory + "/" + s.name + ".xdmf");
    out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n<Grid Name=\"" << s.name
        << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n"
        << std::setprecision(10);
    const bool triangles = s.layout.nodes_per_cell == 3;
    for (const auto &f : s.frames)
      {
        auto item = [&](std::uint64_t rows, int components, const char *type,
                        const std::string &dataset) {
          out << "<DataItem Dimensions=\"" << rows;
          if (components > 1)
            out << ' ' << components;
          out << "\" NumberType=\"" << type << "\" Precision=\"4\" Format=\"HDF\">" << f.file
              << ":/" << s.name << '/' << dataset << "</DataItem>\n";
        };
        out << "<Grid Name=\"" << s.name << "\" GridType=\"Uniform\">\n<Time Value=\"" << f.time
            << "\"/>\n";
        out << "<Topology TopologyType=\"" << (triangles ? "Triangle" : "Polyline") << "\"";
        if (!triangles)
          out << " NodesPerElement=\"2\"";
        out << " NumberOfElements=\"" << f.n_cells << "\">\n";
        item(f.n_cells, s.layout.nodes_per_cell, "Int", "cells");
        out << "</Topology>\n<Geometry GeometryType=\"XYZ\">\n";
        item(f.n_points, 3, "Float", "points");
        out << "</Geometry>\n";
        auto attributes = [&](const std::vector<FieldPiece::Array> &arrays, const char *center,
                              std::uint64_t rows) {
          for (const auto &a : arrays)
            {
              out << "<Attribute Name=\"" << a.name << "\" AttributeType=\""
                  << (a.components == 1 ? "Scalar" : "Vector") << "\" Center=\"" << center
                  << "\">\n";
              item(rows, a.components, "Float", a.name);
              out << "</Attribute>\n";
            }
        };
        attributes(s.layout.point_arrays, "Node", f.n_points);
        attributes(s.layout.cell_arrays, "Cell", f.n_cells);
        out << "</Grid>\n";
      }
    out << "</Grid>\n</Domain>\n</Xdmf>\n";
  }

  double FieldWriter::frame_bytes(const model::Model &model, const FieldSelection selection)
  {
    // Float32 arrays as written above: bulk points, displacement, velocity (3 each)
    // per node; stress, strain (3), region per cell and 3 + 1 + 1 connectivity,
    // offset and type words; interfaces: point, displacement and 8 scalars per
    // point, a line per 2 points. A per-rank model's part: its share of the whole.
    const double scale = model.partitioned ? double(model.total_cells) /
                                               double(std::max<std::size_t>(model.owned_cells, 1)) :
                                             1.0;
    const double bulk      = 36.0 * model.n_nodes + 4.0 * (3 + 3 + 1 + 3 + 1) * model.n_cells +
                        1.0 * model.n_cells;
    const double interface = 56.0 * model.n_interface_points + 6.5 * model.n_interface_points;
    return scale * ((selection.bulk ? bulk : 0.0) + (selection.interfaces ? interface : 0.0)) +
           2500; // + XML headers
  }

  void FieldWriter::close_collections()
  {
    for (const auto &s : all_series)
      if (format == FieldFormat::hdf5)
        write_xdmf(s);
      else
        {
          std::vector<std::pair<double, std::string>> list;
          for (const auto &f : s.frames)
            list.emplace_back(f.time, f.file);
          write_pvd(directory + "/" + s.name + ".pvd", list);
        }
  }

  TimeSeriesWriter::TimeSeriesWriter(const std::string &file,
                                     const std::vector<std::string> &columns)
    : out(file)
  {
    out << "step,time_s";
    for (const auto &c : columns)
      out << ',' << c;
    out << '\n' << std::setprecision(15);
  }

  void continue_file(std::ofstream &out, const std::string &file, const std::uint64_t bytes)
  {
    std::error_code error;
    const auto      size = std::filesystem::file_size(file, error);
    if (error || size < bytes)
      throw std::runtime_error(
        "'" + file + "' " +
        (error ? "cannot be read (" + error.message() + ")" :
                 "holds " + std::to_string(size) + " bytes, " + std::to_string(bytes) +
                   " at the checkpoint") +
        ": it is not the file of the run the checkpoint belongs to");
    std::filesystem::resize_file(file, bytes);
    out.open(file, std::ios::in | std::ios::out | std::ios::binary);
    out.seekp(0, std::ios::end);
    if (!out)
      throw std::runtime_error("cannot write '" + file + "'");
  }

  TimeSeriesWriter::TimeSeriesWriter(const std::string &file, const std::uint64_t bytes)
  {
    continue_file(out, file, bytes);
    out << std::setprecision(15);
  }

  double TimeSeriesWriter::row_bytes(const std::size_t n_columns)
  {
    // "-1.23456789012345e-05," per number.
    return 22.0 * (2 + n_columns);
  }

  void TimeSeriesWriter::write(const std::size_t step, const double time,
                               const std::vector<double> &values)
  {
    out << step << ',' << time;
    for (const double v : values)
      out << ',' << v;
    out << '\n';
    out.flush();
  }

  std::string json_string(const std::string &s)
  {
    std::string out = "\"";
    for (const char c : s)
      {
        if (c == '"' || c == '\\')
          out += '\\', out += c;
        else if (c == '\n')
          out += "\\n";
        else if (static_cast<unsigned char>(c) < 0x20)
          out += ' ';
        else
          out += c;
      }
    return out + "\"";
  }

  JsonObject &JsonObject::add(const std::string &key, const double value)
  {
    std::ostringstream s;
    if (std::isfinite(value))
      s << std::setprecision(12) << value;
    else
      s << "null";
    items.emplace_back(key, s.str());
    return *this;
  }
  JsonObject &JsonObject::add(const std::string &key, const long long value)
  {
    items.emplace_back(key, std::to_string(value));
    return *this;
  }
  JsonObject &JsonObject::add(const std::string &key, const std::string &value)
  {
    items.emplace_back(key, json_string(value));
    return *this;
  }
  JsonObject &JsonObject::add_raw(const std::string &key, const std::string &json)
  {
    items.emplace_back(key, json);
    return *this;
  }
  std::string JsonObject::str() const
  {
    std::string out = "{";
    for (std::size_t i = 0; i < items.size(); ++i)
      out += (i ? ", " : "") + json_string(items[i].first) + ": " + items[i].second;
    return out + "}";
  }
} // namespace cfm::io
