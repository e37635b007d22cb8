// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Gmsh 4.1 ASCII reader. Our own, rather than GridIn::read_msh, because cfm needs
// the physical group *names* (prm files address regions by name), per-entity
// orientation checks and error messages that name the file and line; and it keeps
// deal.II headers out of this translation unit.
#include <cfm/mesh/mesh.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <unordered_map>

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

      [[noreturn]] void fail(const std::string &what) const
      {
        throw MeshError("mesh file '" + filename + "', line " + std::to_string(line_number) +
                        ": " + what);
      }

      std::string next_line()
      {
        std::string line;
        if (!std::getline(in, line))
          fail("unexpected end of file");
        ++line_number;
        if (!line.empty() && line.back() == '\r')
          line.pop_back();
        return line;
      }

      bool next_section(std::string &name)
      {
        std::string line;
        while (std::getline(in, line))
          {
            ++line_number;
            if (!line.empty() && line.back() == '\r')
              line.pop_back();
            if (!line.empty() && line[0] == '$')
              {
                name = line.substr(1);
                return true;
              }
          }
        return false;
      }

      std::istringstream line_stream() { return std::istringstream(next_line()); }

      template <typename... T>
      void read(std::istringstream &s, T &...values)
      {
        ((s >> values), ...);
        if (!s)
          fail("malformed line");
      }

      void expect_end(const std::string &section)
      {
        if (next_line() != "$End" + section)
          fail("expected $End" + section);
      }

      std::string   filename;
      std::ifstream in;
      std::size_t   line_number = 0;
    };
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
                if (dim == 2)
                  mesh.surface_tags[name] = tag;
                else if (dim == 1)
                  mesh.curve_tags[name] = tag;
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
            mesh.vertices.reserve(n_nodes);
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
                    if (!std::isfinite(x) || !std::isfinite(y))
                      r.fail("node " + std::to_string(t) + " has a non-finite coordinate");
                    node_index[t] = mesh.vertices.size();
                    mesh.vertices.push_back({x * length_unit, y * length_unit});
                  }
              }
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
            r.expect_end(section);
            have_elements = true;
          }
      }
    if (!have_format || !have_nodes || !have_elements)
      throw MeshError("mesh file '" + filename +
                      "' is not a complete Gmsh file (needs $MeshFormat, $Nodes, $Elements)");
    if (mesh.triangles.empty())
      throw MeshError("mesh file '" + filename + "' has no triangles");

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

  std::string mesh_geo_file(const std::string &geo_file, const std::string &cache_directory)
  {
    std::ifstream in(geo_file);
    if (!in)
      throw MeshError("cannot open geometry file '" + geo_file + "'");
    std::stringstream content;
    content << in.rdbuf();
    const std::size_t hash = std::hash<std::string>()(content.str());
    std::filesystem::create_directories(cache_directory);
    const std::string stem = std::filesystem::path(geo_file).stem().string();
    std::ostringstream name;
    name << cache_directory << '/' << stem << '-' << std::hex << hash << ".msh";
    const std::string msh = name.str();
    if (std::filesystem::exists(msh))
      return msh;
    const std::string tmp = msh + ".tmp.msh";
    const std::string log = msh + ".log";
    const std::string command = "gmsh -2 -format msh41 -v 2 '" + geo_file + "' -o '" + tmp +
                                "' > '" + log + "' 2>&1";
    if (std::system(command.c_str()) != 0 || !std::filesystem::exists(tmp))
      {
        std::ifstream      l(log);
        std::stringstream  text;
        text << l.rdbuf();
        throw MeshError("gmsh failed to mesh '" + geo_file + "':\n" + text.str());
      }
    std::filesystem::rename(tmp, msh);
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
