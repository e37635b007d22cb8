// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/mesh/packing.h>

#include <cmath>

namespace cfm::mesh
{
  Mesh equilateral_packing(const double x0, const double y0, const unsigned nx,
                           const unsigned ny, const double d)
  {
    Mesh         m;
    const double h = d * std::sqrt(3.0) / 2;
    m.source       = "equilateral packing";
    // Vertex rows: even rows at x0 + i d (nx + 1 points); odd rows at x0 + (i + 1/2) d
    // plus both ends (nx + 2 points).
    std::vector<std::vector<unsigned>> rows(ny + 1);
    for (unsigned j = 0; j <= ny; ++j)
      {
        const double y = y0 + j * h;
        auto         add = [&](double x) {
          rows[j].push_back(m.vertices.size());
          m.vertices.push_back({x, y});
        };
        if (j % 2 == 0)
          for (unsigned i = 0; i <= nx; ++i)
            add(x0 + i * d);
        else
          {
            add(x0);
            for (unsigned i = 0; i < nx; ++i)
              add(x0 + (i + 0.5) * d);
            add(x0 + nx * d);
          }
      }
    m.surface_tags["body"] = 1;
    // Each strip between two vertex rows: advance along both rows, always closing
    // the triangle towards the row whose next vertex lies further left.
    for (unsigned j = 0; j < ny; ++j)
      {
        const auto &lo = rows[j], &hi = rows[j + 1];
        std::size_t a = 0, b = 0;
        while (a + 1 < lo.size() || b + 1 < hi.size())
          {
            const bool advance_low =
              b + 1 >= hi.size() ||
              (a + 1 < lo.size() && m.vertices[lo[a + 1]][0] < m.vertices[hi[b + 1]][0] - 1e-12 * d) ||
              (a + 1 < lo.size() && std::abs(m.vertices[lo[a + 1]][0] - m.vertices[hi[b + 1]][0]) <= 1e-12 * d &&
               a <= b);
            if (advance_low)
              {
                m.triangles.push_back({lo[a], lo[a + 1], hi[b]});
                ++a;
              }
            else
              {
                m.triangles.push_back({lo[a], hi[b + 1], hi[b]});
                ++b;
              }
            m.cell_region.push_back(1);
          }
      }
    m.curve_tags = {{"bottom", 101}, {"right", 102}, {"top", 103}, {"left", 104}};
    for (std::size_t i = 0; i + 1 < rows[0].size(); ++i)
      m.boundary_edges.push_back({{rows[0][i], rows[0][i + 1]}, 101});
    for (std::size_t i = 0; i + 1 < rows[ny].size(); ++i)
      m.boundary_edges.push_back({{rows[ny][i], rows[ny][i + 1]}, 103});
    for (unsigned j = 0; j < ny; ++j)
      {
        m.boundary_edges.push_back({{rows[j].back(), rows[j + 1].back()}, 102});
        m.boundary_edges.push_back({{rows[j].front(), rows[j + 1].front()}, 104});
      }
    return m;
  }

  void mark_horizontal_edges(Mesh &m, const std::string &name, const double y_line,
                             const double x_begin, const double x_end)
  {
    int tag = 200;
    for (const auto &[n, t] : m.curve_tags)
      tag = std::max(tag, t + 1);
    m.curve_tags[name] = tag;
    const double tol = 1e-9 * std::max(std::abs(x_end - x_begin), 1.0);
    for (const auto &e : edges(m))
      {
        const auto &p = m.vertices[e.vertex[0]], &q = m.vertices[e.vertex[1]];
        if (std::abs(p[1] - y_line) < tol && std::abs(q[1] - y_line) < tol &&
            std::min(p[0], q[0]) >= x_begin - tol && std::max(p[0], q[0]) <= x_end + tol)
          m.boundary_edges.push_back({{e.vertex[0], e.vertex[1]}, tag});
      }
  }
} // namespace cfm::mesh
