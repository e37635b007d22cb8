// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// A 2-D triangle mesh with Gmsh physical groups, as plain arrays.
#pragma once

#include <array>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cfm::mesh
{
  /// Thrown for a mesh that cannot be used; the message names the file and the fault.
  struct MeshError : std::runtime_error
  {
    using std::runtime_error::runtime_error;
  };

  struct BoundaryEdge
  {
    unsigned vertex[2];
    int      physical_tag;
  };

  struct Mesh
  {
    std::vector<std::array<double, 2>>   vertices;      ///< [m] after unit scaling
    std::vector<std::array<unsigned, 3>> triangles;     ///< counter-clockwise
    std::vector<int>                     cell_region;   ///< physical surface tag per triangle
    std::vector<BoundaryEdge>            boundary_edges;///< line elements of physical curves
    std::map<std::string, int>           surface_tags;  ///< physical surface name -> tag
    std::map<std::string, int>           curve_tags;    ///< physical curve name -> tag
    std::string                          source;        ///< file it was read from

    std::string surface_name(int tag) const;
    std::string curve_name(int tag) const;
  };

  /// Reads an ASCII Gmsh 4.1 file. Scales coordinates by length_unit (e.g. 1e-3 for
  /// mm). Triangles of a surface meshed clockwise are reordered; a triangle whose
  /// orientation disagrees with the rest of its surface, or of zero area, is an error.
  Mesh read_gmsh(const std::string &filename, double length_unit);

  /// Meshes a .geo file with the gmsh executable into cache_directory (reused while
  /// the .geo is unchanged) and returns the .msh path.
  /// parameters: (name, value) pairs passed to gmsh as -setnumber (a .geo reads
  /// them with DefineConstant[name = {default}]); they are part of the cache key.
  std::string mesh_geo_file(const std::string &geo_file, const std::string &cache_directory,
                            const std::vector<std::pair<std::string, double>> &parameters = {});

  struct MeshStatistics
  {
    std::size_t cells = 0, vertices = 0, edges = 0;
    double      edge_min = 0, edge_mean = 0, edge_max = 0; ///< [m]
    double      smallest_angle_deg = 0;
    double      area = 0; ///< [m^2]
  };
  MeshStatistics statistics(const Mesh &mesh);

  /// Undirected edges of the mesh with the one or two triangles on them.
  struct Edge
  {
    unsigned vertex[2];
    unsigned cell[2];       ///< cell[1] == invalid for a boundary edge
    unsigned local_edge[2]; ///< edge index j in cell: vertices j, (j+1)%3
  };
  constexpr unsigned invalid = static_cast<unsigned>(-1);
  std::vector<Edge> edges(const Mesh &mesh);
} // namespace cfm::mesh
