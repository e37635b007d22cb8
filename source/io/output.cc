// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Our own VTU writer (raw appended binary): the discontinuous nodes of breakable
// regions map one-to-one onto VTU points, and the interface line mesh has no
// deal.II counterpart; writing both directly is short, fast, and keeps deal.II
// headers out of this translation unit.
#include <cfm/io/output.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>

namespace cfm::io
{
  namespace
  {
    class VtuFile
    {
    public:
      void add_point_array(const std::string &name, int components, std::vector<float> data)
      {
        point_arrays.push_back({name, components, std::move(data)});
      }
      void add_cell_array(const std::string &name, int components, std::vector<float> data)
      {
        cell_arrays.push_back({name, components, std::move(data)});
      }

      void write(const std::string &file, const std::vector<float> &points,
                 const std::vector<std::int32_t> &connectivity, int nodes_per_cell,
                 std::uint8_t cell_type) const
      {
        const std::size_t n_points = points.size() / 3;
        const std::size_t n_cells  = connectivity.size() / nodes_per_cell;
        std::vector<std::int32_t> offsets(n_cells);
        for (std::size_t c = 0; c < n_cells; ++c)
          offsets[c] = std::int32_t((c + 1) * nodes_per_cell);
        std::vector<std::uint8_t> types(n_cells, cell_type);

        std::ofstream out(file, std::ios::binary);
        std::uint64_t offset = 0;
        std::ostringstream head;
        auto array_header = [&](const std::string &type, const std::string &name,
                                int components, std::size_t bytes) {
          head << "<DataArray type=\"" << type << "\" Name=\"" << name
               << "\" NumberOfComponents=\"" << components
               << "\" format=\"appended\" offset=\"" << offset << "\"/>\n";
          offset += sizeof(std::uint64_t) + bytes;
        };
        head << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<UnstructuredGrid>\n"
             << "<Piece NumberOfPoints=\"" << n_points << "\" NumberOfCells=\"" << n_cells << "\">\n";
        head << "<PointData>\n";
        for (const auto &a : point_arrays)
          array_header("Float32", a.name, a.components, a.data.size() * 4);
        head << "</PointData>\n<CellData>\n";
        for (const auto &a : cell_arrays)
          array_header("Float32", a.name, a.components, a.data.size() * 4);
        head << "</CellData>\n<Points>\n";
        array_header("Float32", "Points", 3, points.size() * 4);
        head << "</Points>\n<Cells>\n";
        array_header("Int32", "connectivity", 1, connectivity.size() * 4);
        array_header("Int32", "offsets", 1, offsets.size() * 4);
        array_header("UInt8", "types", 1, types.size());
        head << "</Cells>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_";
        out << head.str();
        auto raw = [&](const void *data, std::size_t bytes) {
          const std::uint64_t n = bytes;
          out.write(reinterpret_cast<const char *>(&n), sizeof n);
          out.write(static_cast<const char *>(data), std::streamsize(bytes));
        };
        for (const auto &a : point_arrays)
          raw(a.data.data(), a.data.size() * 4);
        for (const auto &a : cell_arrays)
          raw(a.data.data(), a.data.size() * 4);
        raw(points.data(), points.size() * 4);
        raw(connectivity.data(), connectivity.size() * 4);
        raw(offsets.data(), offsets.size() * 4);
        raw(types.data(), types.size());
        out << "\n</AppendedData>\n</VTKFile>\n";
      }

    private:
      struct Array
      {
        std::string        name;
        int                components;
        std::vector<float> data;
      };
      std::vector<Array> point_arrays, cell_arrays;
    };

    void write_pvd(const std::string &file, const std::vector<std::pair<double, std::string>> &frames)
    {
      std::ofstream out(file);
      out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
      out << std::setprecision(10);
      for (const auto &[t, name] : frames)
        out << "<DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << name << "\"/>\n";
      out << "</Collection>\n</VTKFile>\n";
    }
  } // namespace

  FieldWriter::FieldWriter(std::string dir, const model::Model &model, FieldSelection chosen)
    : directory(std::move(dir)), m(model), selection(chosen)
  {
    std::filesystem::create_directories(directory + "/fields");
  }

  FieldWriter::~FieldWriter() = default;

  void FieldWriter::write(const dynamics::ExplicitSolver &solver, const double time)
  {
    const std::size_t frame = frames++;
    char              suffix[32];
    std::snprintf(suffix, sizeof suffix, "%05zu.vtu", frame);

    // Bulk: points = nodes.
    if (selection.bulk)
    {
      std::vector<float> points(3 * m.n_nodes), disp(3 * m.n_nodes), vel(3 * m.n_nodes);
      const auto        &u = solver.displacement();
      const auto        &v = solver.velocity();
      for (std::size_t n = 0; n < m.n_nodes; ++n)
        for (int d = 0; d < 2; ++d)
          {
            points[3 * n + d] = float(m.reference_position[2 * n + d]);
            disp[3 * n + d]   = float(u[2 * n + d]);
            vel[3 * n + d]    = float(v[2 * n + d]);
          }
      std::vector<double> strain, stress;
      solver.cell_fields(strain, stress);
      std::vector<float> s(3 * m.n_cells), e(3 * m.n_cells), region(m.n_cells);
      for (std::size_t c = 0; c < m.n_cells; ++c)
        {
          for (int k = 0; k < 3; ++k)
            s[3 * c + k] = float(stress[3 * c + k]), e[3 * c + k] = float(strain[3 * c + k]);
          region[c] = float(m.cell_region[c]);
        }
      std::vector<std::int32_t> conn(m.cell_nodes.begin(), m.cell_nodes.end());
      VtuFile f;
      f.add_point_array("displacement", 3, std::move(disp));
      f.add_point_array("velocity", 3, std::move(vel));
      f.add_cell_array("stress_xx_yy_xy", 3, std::move(s));
      f.add_cell_array("strain_xx_yy_gxy", 3, std::move(e));
      f.add_cell_array("region", 1, std::move(region));
      const std::string name = std::string("fields/bulk_") + suffix;
      f.write(directory + "/" + name, points, conn, 3, 5 /* VTK_TRIANGLE */);
      bulk_frames.emplace_back(time, name);
    }

    // Interfaces: one VTU point per interface point at the middle of its node pair;
    // points 2k and 2k+1 belong to the same edge (model.cc) and form a line.
    if (selection.interfaces && m.n_interface_points > 0)
      {
        // The points written: all, or those of the edges with a damaged or broken
        // point (both points of such an edge, so that it draws as a line).
        std::vector<std::size_t> kept;
        for (std::size_t e = 0; e < m.n_interface_points / 2; ++e)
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
        solver.interface_fields(jump, traction);
        const auto        &u = solver.displacement();
        std::vector<float> points(3 * np), disp(3 * np), opening(np), slip(np), tn(np), ts(np),
          damage(np), broken(np), dissipated(np), damaged_at(np, -1.0f), failed_at(np, -1.0f);
        const auto &damage_times = solver.first_damage_times();
        const auto &failure_times = solver.failure_times();
        // The history fields the laws of the run declare, by name (a point whose
        // law has no such field shows 0).
        std::vector<std::string>                     field_names;
        std::vector<std::vector<unsigned>>           field_slot(m.laws.size());
        for (std::size_t l = 0; l < m.laws.size(); ++l)
          for (const auto &f : m.laws[l]->history_fields())
            {
              const auto it = std::find(field_names.begin(), field_names.end(), f.name);
              field_slot[l].push_back(unsigned(it - field_names.begin()));
              if (it == field_names.end())
                field_names.push_back(f.name);
            }
        std::vector<std::vector<float>> fields(field_names.size(), std::vector<float>(np, 0.0f));
        for (std::size_t i = 0; i < np; ++i)
          {
            const std::size_t p = kept[i];
            const unsigned a = m.point_nodes[2 * p], b = m.point_nodes[2 * p + 1];
            for (int d = 0; d < 2; ++d)
              {
                points[3 * i + d] = float(m.reference_position[2 * a + d]);
                disp[3 * i + d]   = float(0.5 * (u[2 * a + d] + u[2 * b + d]));
              }
            const auto h = solver.history(p);
            const auto &law = *m.laws[m.point_law[p]];
            opening[i]    = float(jump[2 * p]);
            slip[i]       = float(jump[2 * p + 1]);
            tn[i]         = float(traction[2 * p]);
            ts[i]         = float(traction[2 * p + 1]);
            damage[i]     = float(law.damage(h));
            broken[i]     = float(h.broken);
            dissipated[i] = float(h.dissipated);
            if (!damage_times.empty())
              damaged_at[i] = float(damage_times[p]), failed_at[i] = float(failure_times[p]);
            for (std::size_t k = 0; k < field_slot[m.point_law[p]].size(); ++k)
              fields[field_slot[m.point_law[p]][k]][i] = float(h.field[k]);
          }
        std::vector<std::int32_t> conn(np);
        for (std::size_t p = 0; p < np; ++p)
          conn[p] = std::int32_t(p);
        VtuFile f;
        f.add_point_array("displacement", 3, std::move(disp));
        f.add_point_array("opening", 1, std::move(opening));
        f.add_point_array("slip", 1, std::move(slip));
        f.add_point_array("normal_traction", 1, std::move(tn));
        f.add_point_array("shear_traction", 1, std::move(ts));
        f.add_point_array("damage", 1, std::move(damage));
        // 0 intact, 1 failed in tension, 2 failed in compression-shear.
        f.add_point_array("broken", 1, std::move(broken));
        f.add_point_array("dissipated_energy", 1, std::move(dissipated));
        // When the point was first damaged and when it failed [s] (the time
        // series' sampling; -1 not yet, 0 pre-cracked): a crack's history in one
        // frame, coloured by failure time.
        f.add_point_array("first_damage_time", 1, std::move(damaged_at));
        f.add_point_array("failure_time", 1, std::move(failed_at));
        // "history_" + the law's name: a field may share its name with an output
        // above (the thesis law's shear_traction is its friction memory).
        for (std::size_t k = 0; k < field_names.size(); ++k)
          f.add_point_array("history_" + field_names[k], 1, std::move(fields[k]));
        const std::string name = std::string("fields/interfaces_") + suffix;
        f.write(directory + "/" + name, points, conn, 2, 3 /* VTK_LINE */);
        interface_frames.emplace_back(time, name);
      }

    // Rigid tools: their outlines where they are, as lines (tools.pvd), so that a
    // scene's platens and pins show beside the bulk.
    if (solver.n_tools() > 0)
      {
        std::vector<float>        points, tool_id;
        std::vector<std::int32_t> conn;
        for (std::size_t t = 0; t < solver.n_tools(); ++t)
          {
            const auto     outline = solver.tool_outline(t);
            const auto     first   = std::int32_t(points.size() / 3);
            const std::size_t n    = outline.size();
            for (const auto &p : outline)
              {
                points.insert(points.end(), {float(p[0]), float(p[1]), 0.0f});
                tool_id.push_back(float(t));
              }
            const std::size_t n_lines = solver.tool_closed(t) ? n : n - 1;
            for (std::size_t j = 0; j < n_lines; ++j)
              conn.insert(conn.end(), {first + std::int32_t(j), first + std::int32_t((j + 1) % n)});
          }
        VtuFile f;
        f.add_point_array("tool", 1, std::move(tool_id));
        const std::string name = std::string("fields/tools_") + suffix;
        f.write(directory + "/" + name, points, conn, 2, 3 /* VTK_LINE */);
        tool_frames.emplace_back(time, name);
      }
    close_collections();
  }

  double FieldWriter::frame_bytes(const model::Model &model, const FieldSelection selection)
  {
    // Float32 arrays as written above: bulk points, displacement, velocity (3 each)
    // per node; stress, strain (3), region per cell and 3 + 1 + 1 connectivity,
    // offset and type words; interfaces: point, displacement and 8 scalars per
    // point, a line per 2 points.
    const double bulk      = 36.0 * model.n_nodes + 4.0 * (3 + 3 + 1 + 3 + 1) * model.n_cells +
                        1.0 * model.n_cells;
    const double interface = 56.0 * model.n_interface_points + 6.5 * model.n_interface_points;
    return (selection.bulk ? bulk : 0.0) + (selection.interfaces ? interface : 0.0) +
           2500; // + XML headers
  }

  void FieldWriter::close_collections()
  {
    if (!bulk_frames.empty())
      write_pvd(directory + "/bulk.pvd", bulk_frames);
    if (!interface_frames.empty())
      write_pvd(directory + "/interfaces.pvd", interface_frames);
    if (!tool_frames.empty())
      write_pvd(directory + "/tools.pvd", tool_frames);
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
