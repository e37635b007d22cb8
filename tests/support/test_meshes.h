// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Meshes built in code for the tests, with Gmsh-like physical groups.
#pragma once

#include <cfm/mesh/mesh.h>

#include <functional>
#include <string>

namespace cfm::test
{
  /// A rectangle [0,Lx] x [0,Ly] of nx x ny squares, each cut into two triangles
  /// (alternating diagonals when `crossed`). Surface "body" (or the name returned by
  /// region_of(centroid_x, centroid_y)); curves "left", "right", "bottom", "top".
  inline mesh::Mesh rectangle(const unsigned nx, const unsigned ny, const double Lx,
                              const double Ly, const bool crossed = true,
                              std::function<std::string(double, double)> region_of = {})
  {
    mesh::Mesh m;
    m.source = "rectangle";
    for (unsigned j = 0; j <= ny; ++j)
      for (unsigned i = 0; i <= nx; ++i)
        m.vertices.push_back({Lx * i / nx, Ly * j / ny});
    auto v = [&](unsigned i, unsigned j) { return j * (nx + 1) + i; };
    int  next_tag = 1;
    auto tag_of   = [&](const std::string &name) {
      auto it = m.surface_tags.find(name);
      if (it != m.surface_tags.end())
        return it->second;
      return m.surface_tags[name] = next_tag++;
    };
    for (unsigned j = 0; j < ny; ++j)
      for (unsigned i = 0; i < nx; ++i)
        {
          const unsigned a = v(i, j), b = v(i + 1, j), c = v(i + 1, j + 1), d = v(i, j + 1);
          const double   cx = Lx * (i + 0.5) / nx, cy = Ly * (j + 0.5) / ny;
          const int      tag = tag_of(region_of ? region_of(cx, cy) : "body");
          if (!crossed || (i + j) % 2 == 0)
            {
              m.triangles.push_back({a, b, c});
              m.triangles.push_back({a, c, d});
            }
          else
            {
              m.triangles.push_back({a, b, d});
              m.triangles.push_back({b, c, d});
            }
          m.cell_region.push_back(tag);
          m.cell_region.push_back(tag);
        }
    m.curve_tags = {{"bottom", 101}, {"right", 102}, {"top", 103}, {"left", 104}};
    for (unsigned i = 0; i < nx; ++i)
      {
        m.boundary_edges.push_back({{v(i, 0), v(i + 1, 0)}, 101});
        m.boundary_edges.push_back({{v(i, ny), v(i + 1, ny)}, 103});
      }
    for (unsigned j = 0; j < ny; ++j)
      {
        m.boundary_edges.push_back({{v(nx, j), v(nx, j + 1)}, 102});
        m.boundary_edges.push_back({{v(0, j), v(0, j + 1)}, 104});
      }
    return m;
  }
} // namespace cfm::test
