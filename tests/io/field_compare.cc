// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Compares the field frames of two runs of one scene, whatever their format (VTU
// pieces through .pvd/.pvtu, or HDF5 through .xdmf) and rank count: every frame
// of every series (bulk, interfaces), cell by cell matched by the reference
// positions of its vertices (the ranks write cells and their nodes in other
// orders and shared nodes once per piece), every array the two have in common
// (the per-rank "rank" array aside). Also checks that the records (.pvtu pieces,
// .xdmf data items and dimensions) name what the files hold.
// Usage: cfm-field-compare DIR_A DIR_B [SERIES...]   (default: bulk interfaces)
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
  struct Array
  {
    int                components = 1;
    std::vector<float> data;
  };
  struct Mesh
  {
    std::vector<float>           points; // 3 per point
    std::vector<std::int32_t>    cells;
    int                          nodes_per_cell = 0;
    std::map<std::string, Array> point_arrays, cell_arrays;
    std::size_t n_cells() const { return nodes_per_cell ? cells.size() / nodes_per_cell : 0; }

    /// Appends `other`'s points and cells (a piece of the same frame).
    void append(const Mesh &other)
    {
      const auto first = std::int32_t(points.size() / 3);
      points.insert(points.end(), other.points.begin(), other.points.end());
      for (auto c : other.cells)
        cells.push_back(c + first);
      nodes_per_cell = other.nodes_per_cell;
      for (const auto &[name, a] : other.point_arrays)
        {
          auto &mine      = point_arrays[name];
          mine.components = a.components;
          mine.data.insert(mine.data.end(), a.data.begin(), a.data.end());
        }
      for (const auto &[name, a] : other.cell_arrays)
        {
          auto &mine      = cell_arrays[name];
          mine.components = a.components;
          mine.data.insert(mine.data.end(), a.data.begin(), a.data.end());
        }
    }
  };
  struct Frame
  {
    double time;
    Mesh   mesh;
  };

  [[noreturn]] void fail(const std::string &what) { throw std::runtime_error(what); }

  std::string slurp(const std::string &file)
  {
    std::ifstream in(file, std::ios::binary);
    if (!in)
      fail("cannot open " + file);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  std::string attribute(const std::string &tag, const std::string &name)
  {
    std::smatch m;
    if (!std::regex_search(tag, m, std::regex(name + "=\"([^\"]*)\"")))
      fail("no " + name + " in " + tag);
    return m[1];
  }

  /// One of our VTU files (raw appended data, UInt64 headers).
  Mesh read_vtu(const std::string &file)
  {
    const std::string text   = slurp(file);
    const auto        marker = text.find("<AppendedData encoding=\"raw\">");
    if (marker == std::string::npos)
      fail(file + ": no raw appended data");
    const std::size_t data = text.find('_', marker) + 1;
    Mesh              mesh;
    const std::size_t piece   = text.find("<Piece");
    const int         n_cells = std::stoi(attribute(text.substr(piece, text.find('>', piece) - piece), "NumberOfCells"));
    const std::string head = text.substr(0, marker);
    const std::size_t cell_data = head.find("<CellData>"), points = head.find("<Points>");
    std::regex        array_re("<DataArray [^>]*/>");
    for (auto it = std::sregex_iterator(head.begin(), head.end(), array_re); it != std::sregex_iterator(); ++it)
      {
        const std::string tag    = it->str();
        const std::size_t at     = std::size_t(it->position());
        const std::string name   = attribute(tag, "Name");
        const int         comps  = std::stoi(attribute(tag, "NumberOfComponents"));
        const std::size_t offset = std::stoull(attribute(tag, "offset"));
        std::uint64_t     bytes  = 0;
        std::memcpy(&bytes, text.data() + data + offset, sizeof bytes);
        const char *raw = text.data() + data + offset + sizeof bytes;
        if (attribute(tag, "type") == "Float32")
          {
            Array a{comps, std::vector<float>(bytes / 4)};
            std::memcpy(a.data.data(), raw, bytes);
            if (at > points)
              mesh.points = std::move(a.data);
            else if (at > cell_data)
              mesh.cell_arrays[name] = std::move(a);
            else
              mesh.point_arrays[name] = std::move(a);
          }
        else if (name == "connectivity")
          {
            mesh.cells.resize(bytes / 4);
            std::memcpy(mesh.cells.data(), raw, bytes);
          }
      }
    mesh.nodes_per_cell = n_cells > 0 ? int(mesh.cells.size() / n_cells) : 0;
    return mesh;
  }

  /// A .pvd series: each frame's .vtu, or .pvtu and its pieces.
  std::vector<Frame> read_pvd(const std::string &dir, const std::string &series)
  {
    const std::string  text = slurp(dir + "/" + series + ".pvd");
    std::vector<Frame> frames;
    std::regex         set_re("<DataSet [^>]*/>");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), set_re); it != std::sregex_iterator(); ++it)
      {
        const std::string file = attribute(it->str(), "file");
        Frame             f{std::stod(attribute(it->str(), "timestep")), {}};
        if (file.size() > 5 && file.substr(file.size() - 5) == ".pvtu")
          {
            const std::string record = slurp(dir + "/" + file);
            const std::string here   = std::filesystem::path(dir + "/" + file).parent_path().string();
            std::regex        piece_re("<Piece Source=\"([^\"]*)\"/>");
            std::size_t       n      = 0;
            for (auto p = std::sregex_iterator(record.begin(), record.end(), piece_re); p != std::sregex_iterator(); ++p, ++n)
              {
                Mesh piece = read_vtu(here + "/" + (*p)[1].str());
                // The record names every array the piece holds.
                for (const auto &[name, a] : piece.point_arrays)
                  if (record.find("Name=\"" + name + "\"") == std::string::npos)
                    fail(file + " does not name the array " + name);
                f.mesh.append(piece);
              }
            if (n == 0)
              fail(file + " names no pieces");
          }
        else
          f.mesh = read_vtu(dir + "/" + file);
        frames.push_back(std::move(f));
      }
    return frames;
  }

  /// A dataset of an HDF5 file as floats (or int32 cells), with its columns.
  template <typename T>
  std::vector<T> read_dataset(hid_t file, const std::string &path, hid_t type, std::uint64_t rows,
                              int columns)
  {
    const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
    if (set < 0)
      fail("no dataset " + path);
    const hid_t space = H5Dget_space(set);
    hsize_t     dims[2] = {0, 1};
    const int   rank    = H5Sget_simple_extent_dims(space, dims, nullptr);
    H5Sclose(space);
    if (dims[0] != rows || (rank == 2 ? int(dims[1]) : 1) != columns)
      fail(path + ": the record says " + std::to_string(rows) + " x " + std::to_string(columns) +
           ", the file holds " + std::to_string(dims[0]) + " x " + std::to_string(rank == 2 ? dims[1] : 1));
    std::vector<T> out(rows * columns);
    if (!out.empty() && H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
      fail("reading " + path);
    H5Dclose(set);
    return out;
  }

  /// An .xdmf series: each uniform grid's data items from its HDF5 file.
  std::vector<Frame> read_xdmf(const std::string &dir, const std::string &series)
  {
    const std::string  text = slurp(dir + "/" + series + ".xdmf");
    std::vector<Frame> frames;
    std::regex         grid_re("<Grid Name=\"[^\"]*\" GridType=\"Uniform\">([\\s\\S]*?)</Grid>");
    std::regex         item_re("<DataItem Dimensions=\"([0-9]+)(?: ([0-9]+))?\"[^>]*>([^<:]*):([^<]*)</DataItem>");
    for (auto g = std::sregex_iterator(text.begin(), text.end(), grid_re); g != std::sregex_iterator(); ++g)
      {
        const std::string grid = (*g)[1];
        std::smatch       time;
        if (!std::regex_search(grid, time, std::regex("<Time Value=\"([^\"]*)\"/>")))
          fail(series + ".xdmf: a grid without a time");
        Frame       f{std::stod(time[1]), {}};
        hid_t       file = -1;
        std::string open;
        for (auto it = std::sregex_iterator(grid.begin(), grid.end(), item_re); it != std::sregex_iterator(); ++it)
          {
            const std::uint64_t rows    = std::stoull((*it)[1]);
            const int           columns = (*it)[2].matched ? std::stoi((*it)[2]) : 1;
            const std::string   h5 = (*it)[3], path = (*it)[4];
            if (h5 != open)
              {
                if (file >= 0)
                  H5Fclose(file);
                file = H5Fopen((dir + "/" + h5).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
                if (file < 0)
                  fail("cannot open " + dir + "/" + h5);
                open = h5;
              }
            const std::string name = path.substr(path.rfind('/') + 1);
            // Where the item sits: topology, geometry or an attribute's centre.
            const std::string before = grid.substr(0, std::size_t(it->position()));
            const auto        attr   = before.rfind("<Attribute ");
            if (name == "cells")
              {
                f.mesh.cells          = read_dataset<std::int32_t>(file, path, H5T_NATIVE_INT32, rows, columns);
                f.mesh.nodes_per_cell = columns;
              }
            else if (name == "points")
              f.mesh.points = read_dataset<float>(file, path, H5T_NATIVE_FLOAT, rows, columns);
            else if (attr == std::string::npos)
              fail(series + ".xdmf: an unknown data item " + path);
            else
              {
                const std::string tag = before.substr(attr, before.find('>', attr) - attr + 1);
                auto &target = attribute(tag, "Center") == "Cell" ? f.mesh.cell_arrays : f.mesh.point_arrays;
                target[attribute(tag, "Name")] =
                  Array{columns, read_dataset<float>(file, path, H5T_NATIVE_FLOAT, rows, columns)};
              }
          }
        if (file >= 0)
          H5Fclose(file);
        frames.push_back(std::move(f));
      }
    return frames;
  }

  std::vector<Frame> read_series(const std::string &dir, const std::string &series, std::string &format)
  {
    if (std::filesystem::exists(dir + "/" + series + ".pvd"))
      return format = "pvd", read_pvd(dir, series);
    if (std::filesystem::exists(dir + "/" + series + ".xdmf"))
      return format = "xdmf", read_xdmf(dir, series);
    fail(dir + " has neither " + series + ".pvd nor " + series + ".xdmf");
  }

  /// Cells by the reference positions of their vertices, in order.
  std::map<std::vector<float>, std::size_t> cells_by_position(const Mesh &mesh)
  {
    std::map<std::vector<float>, std::size_t> out;
    for (std::size_t c = 0; c < mesh.n_cells(); ++c)
      {
        std::vector<float> key;
        for (int k = 0; k < mesh.nodes_per_cell; ++k)
          for (int d = 0; d < 2; ++d)
            key.push_back(mesh.points[3 * mesh.cells[c * mesh.nodes_per_cell + k] + d]);
        if (!out.emplace(key, c).second)
          fail("two cells at the same place");
      }
    return out;
  }
} // namespace

int main(int argc, char **argv)
{
  if (argc < 3)
    {
      std::cerr << "usage: cfm-field-compare DIR_A DIR_B [--exact] [SERIES...]\n";
      return 2;
    }
  std::vector<std::string> series_names;
  bool                     exact = false; // --exact: equal values (a restart's frames)
  for (int i = 3; i < argc; ++i)
    if (std::string(argv[i]) == "--exact")
      exact = true;
    else
      series_names.push_back(argv[i]);
  if (series_names.empty())
    series_names = {"bulk", "interfaces"};
  // Float32 output of a state that agrees with the other run to round-off (the
  // per-rank state is bitwise that of one rank; the replicated one within 1e-10):
  // two values may round to neighbouring floats, so each must agree to 2 units
  // in the last place of its array's largest magnitude (2^-22 = 2.4e-7). A cell
  // or point written twice, missed or misplaced is O(1) of that scale.
  const double tolerance = exact ? 0.0 : std::ldexp(1.0, -22);
  int          failures  = 0;
  try
    {
      for (const auto &name : series_names)
        {
          std::string format_a, format_b;
          const auto  a = read_series(argv[1], name, format_a);
          const auto  b = read_series(argv[2], name, format_b);
          if (a.size() != b.size() || a.empty())
            fail(name + ": " + std::to_string(a.size()) + " frames against " + std::to_string(b.size()));
          double      worst = 0;
          std::string worst_array;
          for (std::size_t f = 0; f < a.size(); ++f)
            {
              const Mesh &ma = a[f].mesh, &mb = b[f].mesh;
              if (std::abs(a[f].time - b[f].time) > 1e-9 * std::max(1e-30, std::abs(a[f].time)))
                fail(name + " frame " + std::to_string(f) + ": at t = " + std::to_string(a[f].time) +
                     " and " + std::to_string(b[f].time));
              if (ma.n_cells() != mb.n_cells())
                fail(name + " frame " + std::to_string(f) + ": " + std::to_string(ma.n_cells()) +
                     " cells against " + std::to_string(mb.n_cells()));
              const auto ka = cells_by_position(ma), kb = cells_by_position(mb);
              std::vector<std::pair<std::size_t, std::size_t>> pairs;
              for (const auto &[key, ca] : ka)
                {
                  const auto it = kb.find(key);
                  if (it == kb.end())
                    fail(name + " frame " + std::to_string(f) + ": a cell of the first run is not in the second");
                  pairs.emplace_back(ca, it->second);
                }
              auto compare = [&](const std::map<std::string, Array> &xa, const std::map<std::string, Array> &xb,
                                 bool per_point) {
                for (const auto &[array, va] : xa)
                  {
                    if (array == "rank")
                      continue;
                    const auto it = xb.find(array);
                    if (it == xb.end())
                      fail(name + ": the second run has no array " + array);
                    const Array &vb    = it->second;
                    double       scale = 0;
                    for (float x : va.data)
                      scale = std::max(scale, double(std::abs(x)));
                    const int per_cell = per_point ? ma.nodes_per_cell : 1;
                    for (const auto &[ca, cb] : pairs)
                      for (int k = 0; k < per_cell; ++k)
                        {
                          const std::size_t ia = per_point ? std::size_t(ma.cells[ca * per_cell + k]) : ca;
                          const std::size_t ib = per_point ? std::size_t(mb.cells[cb * per_cell + k]) : cb;
                          for (int j = 0; j < va.components; ++j)
                            {
                              const double d = std::abs(double(va.data[ia * va.components + j]) -
                                                        double(vb.data[ib * vb.components + j]));
                              if (d > worst * std::max(scale, 1e-300))
                                worst = d / std::max(scale, 1e-300), worst_array = array;
                              if (d > tolerance * scale)
                                {
                                  if (failures++ < 10)
                                    std::cout << "FAIL: " << name << " frame " << f << ", " << array
                                              << ": " << va.data[ia * va.components + j] << " against "
                                              << vb.data[ib * vb.components + j] << " (scale " << scale << ")\n";
                                }
                            }
                        }
                  }
                for (const auto &[array, vb] : xb)
                  if (array != "rank" && !xa.count(array))
                    fail(name + ": the first run has no array " + array);
              };
              compare(ma.point_arrays, mb.point_arrays, true);
              compare(ma.cell_arrays, mb.cell_arrays, false);
            }
          std::cout << name << ": " << a.size() << " frames (" << format_a << " against " << format_b << "), "
                    << a.back().mesh.n_cells() << " cells in the last, largest difference "
                    << worst << " of its array's scale" << (worst_array.empty() ? "" : " (" + worst_array + ")")
                    << " (tolerance " << tolerance << ")\n";
        }
    }
  catch (const std::exception &e)
    {
      std::cout << "FAIL: " << e.what() << '\n';
      return 1;
    }
  std::cout << (failures ? "FAIL: " + std::to_string(failures) + " values differ\n" : "the frames agree\n");
  return failures ? 1 : 0;
}
