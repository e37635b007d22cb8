// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Gmsh meshes through the Gmsh C++ API: any file Gmsh reads (.msh 2.2 and 4.x,
// ASCII or binary) and any .geo it meshes, in this process. The API gives the
// physical group names (prm files address regions by name) and every physical
// group of an entity; cfm's own checks follow (2-D, coherent, oriented,
// supported elements) with messages that name the file and the node, triangle
// or group. (Until issue 11 cfm parsed ASCII 4.1 itself and ran the gmsh
// executable for a .geo.)
#include <cfm/mesh/gmsh_session.h>
#include <cfm/mesh/mesh.h>

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <tuple>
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
    /// cfm is 2-D: every node lies in z = 0. And two triangles that meet must share
    /// their vertices: two distinct nodes at one place (a mesh merged without
    /// Coherence) would cut the body along a hidden crack with no interface on it.
    void check_planar_and_coherent(const Mesh &mesh, const std::vector<std::size_t> &node_tag,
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
        throw MeshError("mesh file '" + mesh.source + "', node " +
                        std::to_string(node_tag[max_z.second]) + ": a node at " + at(max_z.second) +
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
                      "mesh file '" + mesh.source + "', nodes " + std::to_string(node_tag[w]) +
                      " and " + std::to_string(node_tag[v]) + ": two distinct nodes at " + at(v) +
                      ", both on triangles: the triangles on either side would not be "
                      "connected (a hidden crack); make the mesh coherent (Gmsh: Coherence Mesh), "
                      "and give a slit as 'Pre-cracked curves' instead");
          grid[key(i, j)].push_back(v);
        }
    }
  } // namespace

  namespace
  {
    Mesh read_through_gmsh(const std::string &filename, const double length_unit)
    {
    if (!std::ifstream(filename))
      throw MeshError("cannot open mesh file '" + filename + "'");
    Mesh mesh;
    mesh.source = filename;
    const auto fail = [&](const std::string &what) {
      return MeshError("mesh file '" + filename + "': " + what);
    };
    GmshSession session;
    try
      {
        gmsh::open(filename);
      }
    catch (...)
      {
        const std::string why = session.errors();
        throw fail("Gmsh cannot read it" + (why.empty() ? std::string() : ": " + why));
      }

    // Physical groups: the .prm addresses them by name, so a name means one group.
    gmsh::vectorpair groups;
    gmsh::model::getPhysicalGroups(groups);
    for (const auto &[dim, tag] : groups)
      {
        if (dim != 1 && dim != 2)
          continue; // points and volumes are not addressed by cfm
        std::string name;
        gmsh::model::getPhysicalName(dim, tag, name);
        if (name.empty())
          continue; // addressed as "surface N" / "curve N"
        const char *kind  = dim == 2 ? "surface" : "curve";
        auto       &tags  = dim == 2 ? mesh.surface_tags : mesh.curve_tags;
        const auto &other = dim == 2 ? mesh.curve_tags : mesh.surface_tags;
        if (const auto it = tags.find(name); it != tags.end())
          throw fail("two physical " + std::string(kind) + "s are named '" + name + "' (tags " +
                     std::to_string(it->second) + " and " + std::to_string(tag) +
                     "); a parameter file addresses groups by name, so each needs its own "
                     "(in the .geo: one Physical " + (dim == 2 ? "Surface" : "Curve") + "(\"" +
                     name + "\") listing all its entities)");
        if (const auto it = other.find(name); it != other.end())
          throw fail(std::string("physical ") + kind + " '" + name + "' (tag " + std::to_string(tag) +
                     ") has the name of physical " + (dim == 2 ? "curve" : "surface") + " '" + name +
                     "' (tag " + std::to_string(it->second) +
                     "); surfaces (regions) and curves (boundaries) need different names");
        tags[name] = tag;
      }

    // Nodes, in Gmsh's order (the file's, for a .msh 4).
    std::vector<std::size_t> node_tag;
    std::vector<double>      xyz, parametric;
    gmsh::model::mesh::getNodes(node_tag, xyz, parametric, -1, -1, false, false);
    std::unordered_map<std::size_t, unsigned> node_index;
    node_index.reserve(node_tag.size());
    std::pair<double, std::size_t> max_z{0.0, 0}; // the largest |z| and its vertex
    mesh.vertices.reserve(node_tag.size());
    for (std::size_t k = 0; k < node_tag.size(); ++k)
      {
        const double x = xyz[3 * k], y = xyz[3 * k + 1], z = xyz[3 * k + 2];
        if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
          throw fail("node " + std::to_string(node_tag[k]) + " has a non-finite coordinate");
        if (!node_index.emplace(node_tag[k], unsigned(k)).second)
          throw fail("node tag " + std::to_string(node_tag[k]) + " is given twice");
        mesh.vertices.push_back({x * length_unit, y * length_unit});
        if (std::abs(z) > std::abs(max_z.first))
          max_z = {z, k};
      }

    // Elements per entity, with every physical group of the entity: a curve may
    // bound in several groups ("top" and "load"); a surface is one region.
    const auto named = [&](const int dim, const int tag) {
      return dim == 2 ? mesh.surface_name(tag) : mesh.curve_name(tag);
    };
    std::vector<int> cell_entity;
    std::set<std::tuple<unsigned, unsigned, int>> seen_edges;
    gmsh::vectorpair entities;
    gmsh::model::getEntities(entities);
    for (const auto &[dim, entity] : entities)
      {
        std::vector<int>                      types;
        std::vector<std::vector<std::size_t>> element_tags, element_nodes;
        gmsh::model::mesh::getElements(types, element_tags, element_nodes, dim, entity);
        std::vector<int> physical;
        gmsh::model::getPhysicalGroupsForEntity(dim, entity, physical);
        if (dim == 2 && physical.size() > 1)
          throw fail("surface entity " + std::to_string(entity) + " is in two physical surfaces, '" +
                     named(2, physical[0]) + "' and '" + named(2, physical[1]) +
                     "': each triangle belongs to one region");
        for (std::size_t b = 0; b < types.size(); ++b)
          {
            const int type = types[b];
            if (type == 15)
              continue; // a point element
            if (type != 1 && type != 2)
              {
                std::string name;
                int         d, order, n_nodes, n_primary;
                std::vector<double> local;
                gmsh::model::mesh::getElementProperties(type, name, d, order, n_nodes, local,
                                                        n_primary);
                throw fail("element type " + std::to_string(type) + " (" + name + ", in entity (" +
                           std::to_string(dim) + ", " + std::to_string(entity) +
                           ")) is not supported: cfm takes 3-node triangles, 2-node lines, points");
              }
            const std::size_t n_vertices = type == 1 ? 2 : 3;
            const auto       &nodes      = element_nodes[b];
            for (std::size_t i = 0; i < element_tags[b].size(); ++i)
              {
                unsigned idx[3];
                for (std::size_t k = 0; k < n_vertices; ++k)
                  {
                    const auto it = node_index.find(nodes[n_vertices * i + k]);
                    if (it == node_index.end())
                      throw fail("element " + std::to_string(element_tags[b][i]) +
                                 " refers to unknown node " + std::to_string(nodes[n_vertices * i + k]));
                    idx[k] = it->second;
                  }
                if (type == 2)
                  {
                    mesh.triangles.push_back({idx[0], idx[1], idx[2]});
                    mesh.cell_region.push_back(physical.empty() ? 0 : physical[0]);
                    cell_entity.push_back(entity);
                  }
                else
                  for (const int tag : physical)
                    {
                      // A .msh 2.2 file holds a line once per physical group it is
                      // in, and Gmsh reads each copy back as an element: one edge
                      // per (vertex pair, group).
                      const auto key = std::make_tuple(std::min(idx[0], idx[1]),
                                                       std::max(idx[0], idx[1]), tag);
                      if (seen_edges.insert(key).second)
                        mesh.boundary_edges.push_back({{idx[0], idx[1]}, tag});
                    }
              }
          }
      }
    if (mesh.triangles.empty())
      throw fail("it has no triangles");
    check_planar_and_coherent(mesh, node_tag, max_z, length_unit);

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
                          " (in Gmsh's element order, the file's for a .msh 4) near (" + std::to_string(a[0] / length_unit) + ", " +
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
                            " (in Gmsh's element order, the file's for a .msh 4) near (" + std::to_string(a[0] / length_unit) + ", " +
                            std::to_string(a[1] / length_unit) +
                            ") is inverted (its orientation disagrees with the rest of its surface)");
          }
        if (!ccw_wins)
          std::swap(mesh.triangles[c][1], mesh.triangles[c][2]);
      }
    return mesh;
    }
  } // namespace

  Mesh read_gmsh(const std::string &filename, const double length_unit)
  {
    try
      {
        return read_through_gmsh(filename, length_unit);
      }
    catch (const MeshError &)
      {
        throw;
      }
    catch (const std::exception &e)
      {
        throw MeshError("mesh file '" + filename + "': " + e.what());
      }
    catch (...) // the Gmsh API's own exceptions past gmsh::open
      {
        throw MeshError("mesh file '" + filename + "': Gmsh failed while cfm read its mesh");
      }
  }

  std::string mesh_geo_file(const std::string &geo_file, const std::string &cache_directory,
                            const std::vector<std::pair<std::string, double>> &parameters)
  {
    std::ifstream in(geo_file);
    if (!in)
      throw MeshError("cannot open geometry file '" + geo_file + "'");
    std::stringstream content;
    content << in.rdbuf();
    for (const auto &[name, value] : parameters)
      {
        char number[64];
        std::snprintf(number, sizeof number, "%.17g", value);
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
    const std::string tmp = msh + "." + std::to_string(::getpid()) + ".tmp.msh";
    // Parameters as definitions ahead of the file (DefineConstant keeps a value
    // already defined, as with gmsh -setnumber): Gmsh keeps -setnumber values for
    // the rest of the process, so a later .geo would read them too.
    std::string source = geo_file;
    if (!parameters.empty())
      {
        source = msh + "." + std::to_string(::getpid()) + ".parameters.geo";
        std::ofstream wrapper(source);
        for (const auto &[name, value] : parameters)
          {
            char number[64];
            std::snprintf(number, sizeof number, "%.17g", value);
            wrapper << name << " = " << number << ";\n";
          }
        wrapper << "Include \"" << std::filesystem::absolute(geo_file).string() << "\";\n";
      }
    {
      GmshSession session;
      try
        {
          gmsh::open(source);
          gmsh::model::mesh::generate(2);
          gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
          gmsh::option::setNumber("Mesh.Binary", 0);
          gmsh::write(tmp);
        }
      catch (...)
        {
          const std::string why = session.errors();
          std::filesystem::remove(tmp);
          if (source != geo_file)
            std::filesystem::remove(source);
          throw MeshError("gmsh failed to mesh '" + geo_file + "'" +
                          (why.empty() ? std::string() : ":\n" + why));
        }
    }
    if (source != geo_file)
      std::filesystem::remove(source);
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
