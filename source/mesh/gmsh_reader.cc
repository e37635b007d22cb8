// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Gmsh 4.1 ASCII reader. Our own, rather than GridIn::read_msh, because cfm needs
// the physical group *names* (prm files address regions by name), per-entity
// orientation checks and error messages that name the file and line; and it keeps
// deal.II headers out of this translation unit.
#include <cstdio>
#include <cfm/mesh/mesh.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <unordered_map>

#include <unistd.h>

namespace cfm::mesh
{
  std::string Mesh::surface_name(const int tag) const
  {
    for (const auto &[name, t] : surface_tags)
      if (t == tag)
        return name;
    return "surface " + std::to_string(tag);
  }

  std::string Mesh::curve_name(const int tag) const
  {
    for (const auto &[name, t] : curve_tags)
      if (t == tag)
        return name;
    return "curve " + std::to_string(tag);
  }

  namespace
  {
    class Reader
    {
    public:
      explicit Reader(const std::string &filename) : filename(filename), in(filename)
      {
        if (!in)
          throw MeshError("cannot open mesh file '" + filename + "'");
      }

      [[noreturn]] void fail(const std::string &what) const { fail_at(line_number, what); }

      [[noreturn]] void fail_at(const std::size_t line, const std::string &what) const
      {
        throw MeshError("mesh file '" + filename + "', line " + std::to_string(line) + ": " + what);
      }

      bool get_line(std::string &line)
      {
        if (!std::getline(in, line))
          return false;
        ++line_number;
        if (!line.empty() && line.back() == '\r')
          line.pop_back();
        // A UTF-8 byte-order mark (written by some editors) is not text.
        if (line_number == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0)
          line.erase(0, 3);
        return true;
      }

      std::string next_line()
      {
        if (!get_line(current))
          fail("unexpected end of file" +
               (section.empty() ? std::string() : " inside $" + section));
        // A section's header announces its counts; "$End..." before they are read
        // means the file holds fewer records than it says.
        if (!current.empty() && current[0] == '$')
          fail("'" + current + "' where a record of $" + section +
               " was expected: the section holds fewer records than its header announces");
        return current;
      }

      bool next_section(std::string &name)
      {
        std::string line;
        while (get_line(line))
          if (!line.empty() && line[0] == '$')
            {
              name = section = line.substr(1);
              return true;
            }
        return false;
      }

      std::istringstream line_stream() { return std::istringstream(next_line()); }

      template <typename... T>
      void read(std::istringstream &s, T &...values)
      {
        ((s >> values), ...);
        if (!s)
          fail("malformed line '" + current + "' in $" + section);
      }

      void expect_end(const std::string &name)
      {
        if (!get_line(current))
          fail("unexpected end of file: $End" + name + " is missing");
        if (current != "$End" + name)
          fail("expected $End" + name + ", found '" + current +
               "': the section holds more records than its header announces");
        section.clear();
      }

      std::string   filename;
      std::ifstream in;
      std::size_t   line_number = 0;
      std::string   section; ///< the one being read, without '$'
      std::string   current; ///< the last line read
    };
  } // namespace

  namespace
  {
    /// cfm is 2-D: every node lies in z = 0. And two triangles that meet must share
    /// their vertices: two distinct nodes at one place (a mesh merged without
    /// Coherence) would cut the body along a hidden crack with no interface on it.
    void check_planar_and_coherent(const Mesh &mesh, const std::vector<std::size_t> &node_line,
                                   const std::pair<double, std::size_t> &max_z,
                                   const double length_unit)
    {
      double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
      std::vector<unsigned char> on_triangle(mesh.vertices.size(), 0);
      for (const auto &t : mesh.triangles)
        for (const unsigned v : t)
          {
            on_triangle[v] = 1;
            for (int d = 0; d < 2; ++d)
              lo[d] = std::min(lo[d], mesh.vertices[v][d]), hi[d] = std::max(hi[d], mesh.vertices[v][d]);
          }
      const double extent = std::max(hi[0] - lo[0], hi[1] - lo[1]);
      auto         at     = [&](const std::size_t v) {
        std::ostringstream s;
        s << "(" << mesh.vertices[v][0] / length_unit << ", " << mesh.vertices[v][1] / length_unit << ")";
        return s.str();
      };
      // Gmsh writes z = 0 exactly for a planar mesh; allow round-off of a rotated plane.
      if (std::abs(max_z.first) * length_unit > 1e-9 * extent)
        throw MeshError("mesh file '" + mesh.source + "', line " +
                        std::to_string(node_line[max_z.second]) + ": a node at " + at(max_z.second) +
                        " has z = " + [&] { std::ostringstream z; z << max_z.first; return z.str(); }() +
                        "; cfm is 2-D and needs every node in the plane z = 0");
      // Coincident nodes: hash the nodes of triangles on a grid of the tolerance.
      const double tolerance = 1e-10 * extent;
      std::unordered_map<std::uint64_t, std::vector<unsigned>> grid;
      auto key = [&](const long i, const long j) {
        return (std::uint64_t(std::uint32_t(i)) << 32) | std::uint32_t(j);
      };
      for (unsigned v = 0; v < mesh.vertices.size(); ++v)
        {
          if (!on_triangle[v])
            continue; // a tool curve's nodes may sit on the body's outline
          const long i = long(std::floor((mesh.vertices[v][0] - lo[0]) / tolerance));
          const long j = long(std::floor((mesh.vertices[v][1] - lo[1]) / tolerance));
          for (long di = -1; di <= 1; ++di)
            for (long dj = -1; dj <= 1; ++dj)
              if (const auto it = grid.find(key(i + di, j + dj)); it != grid.end())
                for (const unsigned w : it->second)
                  if (std::abs(mesh.vertices[w][0] - mesh.vertices[v][0]) <= tolerance &&
                      std::abs(mesh.vertices[w][1] - mesh.vertices[v][1]) <= tolerance)
                    throw MeshError(
                      "mesh file '" + mesh.source + "', lines " + std::to_string(node_line[w]) +
                      " and " + std::to_string(node_line[v]) + ": two distinct nodes at " + at(v) +
                      ", both on triangles: the triangles on either side would not be "
                      "connected (a hidden crack); make the mesh coherent (Gmsh: Coherence Mesh), "
                      "and give a slit as 'Pre-cracked curves' instead");
          grid[key(i, j)].push_back(v);
        }
    }
  } // namespace

  Mesh read_gmsh(const std::string &filename, const double length_unit)
  {
    Reader r(filename);
    Mesh   mesh;
    mesh.source = filename;

    // entity (dim, tag) -> first physical tag, or 0
    std::map<std::pair<int, int>, int>  entity_physical;
    std::unordered_map<std::size_t, unsigned> node_index;
    std::vector<int> cell_entity;
    std::vector<std::size_t> node_line; // where each node was read
    std::pair<double, std::size_t> max_z{0.0, 0};       // the largest |z| and its vertex
    bool             have_format = false, have_nodes = false, have_elements = false;

    std::string section;
    while (r.next_section(section))
      {
        if (section == "MeshFormat")
          {
            auto   s = r.line_stream();
            double version;
            int    file_type, data_size;
            r.read(s, version, file_type, data_size);
            if (version < 4.1 || version >= 5)
              r.fail("Gmsh format " + std::to_string(version) +
                     " is not supported; cfm reads 4.1 (gmsh -format msh41)");
            if (file_type != 0)
              r.fail("binary .msh is not supported; write ASCII (gmsh -format msh41 without -bin)");
            r.expect_end(section);
            have_format = true;
          }
        else if (section == "PhysicalNames")
          {
            auto        s = r.line_stream();
            std::size_t n;
            r.read(s, n);
            for (std::size_t i = 0; i < n; ++i)
              {
                auto line = r.line_stream();
                int  dim, tag;
                r.read(line, dim, tag);
                std::string rest;
                std::getline(line, rest);
                const auto q0 = rest.find('"'), q1 = rest.rfind('"');
                if (q0 == std::string::npos || q1 <= q0)
                  r.fail("physical name must be quoted");
                const std::string name = rest.substr(q0 + 1, q1 - q0 - 1);
                if (dim != 1 && dim != 2)
                  continue; // points and volumes are not addressed by cfm
                // The .prm addresses groups by name: a name must mean one group.
                const char *kind = dim == 2 ? "surface" : "curve";
                auto       &tags = dim == 2 ? mesh.surface_tags : mesh.curve_tags;
                const auto &other = dim == 2 ? mesh.curve_tags : mesh.surface_tags;
                if (const auto it = tags.find(name); it != tags.end())
                  r.fail("two physical " + std::string(kind) + "s are named '" + name + "' (tags " +
                         std::to_string(it->second) + " and " + std::to_string(tag) +
                         "); a parameter file addresses groups by name, so each needs its own "
                         "(in the .geo: one Physical " + (dim == 2 ? "Surface" : "Curve") +
                         "(\"" + name + "\") listing all its entities)");
                if (const auto it = other.find(name); it != other.end())
                  r.fail(std::string("physical ") + kind + " '" + name + "' (tag " +
                         std::to_string(tag) + ") has the name of physical " +
                         (dim == 2 ? "curve" : "surface") + " '" + name + "' (tag " +
                         std::to_string(it->second) + "); surfaces (regions) and curves "
                         "(boundaries) need different names");
                for (const auto &[n, t] : tags)
                  if (t == tag)
                    r.fail("physical " + std::string(kind) + " tag " + std::to_string(tag) +
                           " is named both '" + n + "' and '" + name + "'");
                tags[name] = tag;
              }
            r.expect_end(section);
          }
        else if (section == "Entities")
          {
            auto        s = r.line_stream();
            std::size_t count[4];
            r.read(s, count[0], count[1], count[2], count[3]);
            for (int dim = 0; dim < 4; ++dim)
              for (std::size_t i = 0; i < count[dim]; ++i)
                {
                  auto   line = r.line_stream();
                  int    tag;
                  double box;
                  line >> tag;
                  for (int k = 0; k < (dim == 0 ? 3 : 6); ++k)
                    line >> box;
                  std::size_t n_physical = 0;
                  line >> n_physical;
                  if (!line)
                    r.fail("malformed entity record");
                  int physical = 0;
                  if (n_physical > 0)
                    line >> physical;
                  entity_physical[{dim, tag}] = physical;
                }
            r.expect_end(section);
          }
        else if (section == "Nodes")
          {
            auto        s = r.line_stream();
            std::size_t n_blocks, n_nodes, min_tag, max_tag;
            r.read(s, n_blocks, n_nodes, min_tag, max_tag);
            const std::size_t header_line = r.line_number;
            mesh.vertices.reserve(n_nodes);
            node_line.reserve(n_nodes);
            for (std::size_t b = 0; b < n_blocks; ++b)
              {
                auto        h = r.line_stream();
                int         dim, tag, parametric;
                std::size_t n;
                r.read(h, dim, tag, parametric, n);
                if (parametric)
                  r.fail("parametric node coordinates are not supported");
                std::vector<std::size_t> tags(n);
                for (auto &t : tags)
                  {
                    auto l = r.line_stream();
                    r.read(l, t);
                  }
                for (const auto t : tags)
                  {
                    auto   l = r.line_stream();
                    double x, y, z;
                    r.read(l, x, y, z);
                    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
                      r.fail("node " + std::to_string(t) + " has a non-finite coordinate");
                    if (!node_index.emplace(t, mesh.vertices.size()).second)
                      r.fail("node tag " + std::to_string(t) + " is given twice (first at line " +
                             std::to_string(node_line[node_index[t]]) + ")");
                    mesh.vertices.push_back({x * length_unit, y * length_unit});
                    node_line.push_back(r.line_number);
                    if (std::abs(z) > std::abs(max_z.first))
                      max_z = {z, mesh.vertices.size() - 1};
                  }
              }
            if (mesh.vertices.size() != n_nodes)
              r.fail_at(header_line, "the $Nodes header announces " + std::to_string(n_nodes) +
                     " nodes, its blocks hold " + std::to_string(mesh.vertices.size()));
            r.expect_end(section);
            have_nodes = true;
          }
        else if (section == "Elements")
          {
            if (!have_nodes)
              r.fail("$Elements before $Nodes");
            auto        s = r.line_stream();
            std::size_t n_blocks, n_elements, min_tag, max_tag;
            r.read(s, n_blocks, n_elements, min_tag, max_tag);
            const std::size_t header_line = r.line_number;
            std::size_t       n_read      = 0;
            for (std::size_t b = 0; b < n_blocks; ++b)
              {
                auto        h = r.line_stream();
                int         dim, entity, type;
                std::size_t n;
                r.read(h, dim, entity, type, n);
                const int   physical = entity_physical.count({dim, entity}) ?
                                         entity_physical[{dim, entity}] :
                                         0;
                const int n_vertices = type == 1 ? 2 : type == 2 ? 3 : type == 15 ? 1 : -1;
                if (n_vertices < 0)
                  r.fail("element type " + std::to_string(type) +
                         " is not supported (cfm takes 3-node triangles, 2-node lines, points)");
                n_read += n;
                for (std::size_t i = 0; i < n; ++i)
                  {
                    auto        l = r.line_stream();
                    std::size_t tag, v[3];
                    l >> tag;
                    for (int k = 0; k < n_vertices; ++k)
                      l >> v[k];
                    if (!l)
                      r.fail("malformed element record");
                    unsigned idx[3];
                    for (int k = 0; k < n_vertices; ++k)
                      {
                        const auto it = node_index.find(v[k]);
                        if (it == node_index.end())
                          r.fail("element " + std::to_string(tag) + " refers to unknown node " +
                                 std::to_string(v[k]));
                        idx[k] = it->second;
                      }
                    if (type == 2)
                      {
                        mesh.triangles.push_back({idx[0], idx[1], idx[2]});
                        mesh.cell_region.push_back(physical);
                        cell_entity.push_back(entity);
                      }
                    else if (type == 1 && physical != 0)
                      mesh.boundary_edges.push_back({{idx[0], idx[1]}, physical});
                  }
              }
            if (n_read != n_elements)
              r.fail_at(header_line, "the $Elements header announces " + std::to_string(n_elements) +
                     " elements, its blocks hold " + std::to_string(n_read));
            r.expect_end(section);
            have_elements = true;
          }
      }
    if (!have_format || !have_nodes || !have_elements)
      throw MeshError("mesh file '" + filename +
                      "' is not a complete Gmsh file (needs $MeshFormat, $Nodes, $Elements)");
    if (mesh.triangles.empty())
      throw MeshError("mesh file '" + filename + "' has no triangles");
    check_planar_and_coherent(mesh, node_line, max_z, length_unit);

    // Orientation: per Gmsh surface entity, all triangles must agree; a surface
    // meshed clockwise is flipped as a whole. A lone disagreeing triangle means a
    // tangled (inverted) mesh.
    std::map<int, std::pair<std::size_t, std::size_t>> orientation; // entity -> (ccw, cw)
    std::vector<double> signed_area(mesh.triangles.size());
    for (std::size_t c = 0; c < mesh.triangles.size(); ++c)
      {
        const auto &t = mesh.triangles[c];
        const auto &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &d = mesh.vertices[t[2]];
        signed_area[c] = 0.5 * ((b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1]));
        const double scale = std::max({std::abs(b[0] - a[0]), std::abs(b[1] - a[1]),
                                       std::abs(d[0] - a[0]), std::abs(d[1] - a[1])});
        if (!(std::abs(signed_area[c]) > 1e-12 * scale * scale))
          throw MeshError("mesh file '" + filename + "': triangle #" + std::to_string(c + 1) +
                          " (in file order) near (" + std::to_string(a[0] / length_unit) + ", " +
                          std::to_string(a[1] / length_unit) + ") has zero area");
        auto &o = orientation[cell_entity[c]];
        (signed_area[c] > 0 ? o.first : o.second)++;
      }
    for (std::size_t c = 0; c < mesh.triangles.size(); ++c)
      {
        const auto &o        = orientation[cell_entity[c]];
        const bool  ccw_wins = o.first >= o.second;
        if ((signed_area[c] > 0) != ccw_wins)
          {
            const auto &a = mesh.vertices[mesh.triangles[c][0]];
            throw MeshError("mesh file '" + filename + "': triangle #" + std::to_string(c + 1) +
                            " (in file order) near (" + std::to_string(a[0] / length_unit) + ", " +
                            std::to_string(a[1] / length_unit) +
                            ") is inverted (its orientation disagrees with the rest of its surface)");
          }
        if (!ccw_wins)
          std::swap(mesh.triangles[c][1], mesh.triangles[c][2]);
      }
    return mesh;
  }

  std::string mesh_geo_file(const std::string &geo_file, const std::string &cache_directory,
                            const std::vector<std::pair<std::string, double>> &parameters)
  {
    std::ifstream in(geo_file);
    if (!in)
      throw MeshError("cannot open geometry file '" + geo_file + "'");
    std::stringstream content;
    content << in.rdbuf();
    std::string set_numbers;
    for (const auto &[name, value] : parameters)
      {
        char number[64];
        std::snprintf(number, sizeof number, "%.17g", value);
        set_numbers += " -setnumber " + name + " " + number;
        content << "\n// -setnumber " << name << " " << number; // in the cache key
      }
    const std::size_t hash = std::hash<std::string>()(content.str());
    std::filesystem::create_directories(cache_directory);
    const std::string stem = std::filesystem::path(geo_file).stem().string();
    std::ostringstream name;
    name << cache_directory << '/' << stem << '-' << std::hex << hash << ".msh";
    const std::string msh = name.str();
    if (std::filesystem::exists(msh))
      return msh;
    // Per process: runs started together (cfm calibrate, cfm reproduce) may mesh the
    // same geometry at once; each writes its own file and the last rename wins, with
    // the same content.
    const std::string pid = std::to_string(::getpid());
    const std::string tmp = msh + "." + pid + ".tmp.msh";
    const std::string log = msh + "." + pid + ".log";
    const std::string command = "gmsh -2 -format msh41 -v 2" + set_numbers + " '" + geo_file + "' -o '" + tmp +
                                "' > '" + log + "' 2>&1";
    if (std::system(command.c_str()) != 0 || !std::filesystem::exists(tmp))
      {
        std::ifstream      l(log);
        std::stringstream  text;
        text << l.rdbuf();
        l.close();
        std::filesystem::remove(tmp);
        std::filesystem::remove(log);
        throw MeshError("gmsh failed to mesh '" + geo_file + "':\n" + text.str());
      }
    std::filesystem::rename(tmp, msh);
    std::filesystem::remove(log);
    return msh;
  }

  std::vector<Edge> edges(const Mesh &mesh)
  {
    std::vector<Edge> result;
    result.reserve(mesh.triangles.size() * 2);
    std::unordered_map<std::uint64_t, unsigned> index;
    index.reserve(mesh.triangles.size() * 2);
    for (unsigned c = 0; c < mesh.triangles.size(); ++c)
      for (unsigned j = 0; j < 3; ++j)
        {
          const unsigned a = mesh.triangles[c][j], b = mesh.triangles[c][(j + 1) % 3];
          const std::uint64_t key =
            (std::uint64_t(std::min(a, b)) << 32) | std::uint64_t(std::max(a, b));
          const auto [it, inserted] = index.emplace(key, result.size());
          if (inserted)
            result.push_back({{a, b}, {c, invalid}, {j, invalid}});
          else
            {
              Edge &e = result[it->second];
              if (e.cell[1] != invalid)
                throw MeshError("mesh '" + mesh.source + "': edge shared by more than two triangles");
              e.cell[1]       = c;
              e.local_edge[1] = j;
            }
        }
    return result;
  }

  MeshStatistics statistics(const Mesh &mesh)
  {
    MeshStatistics s;
    s.cells    = mesh.triangles.size();
    s.vertices = mesh.vertices.size();
    const auto all = edges(mesh);
    s.edges        = all.size();
    s.edge_min     = 1e300;
    double sum     = 0;
    for (const auto &e : all)
      {
        const auto &a = mesh.vertices[e.vertex[0]], &b = mesh.vertices[e.vertex[1]];
        const double l = std::hypot(b[0] - a[0], b[1] - a[1]);
        s.edge_min     = std::min(s.edge_min, l);
        s.edge_max     = std::max(s.edge_max, l);
        sum += l;
      }
    s.edge_mean          = sum / all.size();
    s.smallest_angle_deg = 180;
    for (const auto &t : mesh.triangles)
      {
        for (int j = 0; j < 3; ++j)
          {
            const auto &p = mesh.vertices[t[j]], &q = mesh.vertices[t[(j + 1) % 3]],
                       &r = mesh.vertices[t[(j + 2) % 3]];
            const double ux = q[0] - p[0], uy = q[1] - p[1], vx = r[0] - p[0], vy = r[1] - p[1];
            const double angle = std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy);
            s.smallest_angle_deg = std::min(s.smallest_angle_deg, angle * 180 / M_PI);
          }
        const auto &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &d = mesh.vertices[t[2]];
        s.area += 0.5 * ((b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1]));
      }
    return s;
  }
} // namespace cfm::mesh
