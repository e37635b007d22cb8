// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/model/fields.h>

namespace cfm::model
{
  void cell_strain_stress(const Model &m, const std::vector<double> &u,
                          std::vector<double> &strain, std::vector<double> &stress)
  {
    strain.resize(3 * m.n_cells);
    stress.resize(3 * m.n_cells);
    for (std::size_t c = 0; c < m.n_cells; ++c)
      {
        const unsigned *n = &m.cell_nodes[3 * c];
        const double   *g = &m.cell_gradients[6 * c];
        double          e[3] = {0, 0, 0};
        for (int j = 0; j < 3; ++j)
          {
            e[0] += g[j] * u[2 * n[j]];
            e[1] += g[3 + j] * u[2 * n[j] + 1];
            e[2] += g[3 + j] * u[2 * n[j]] + g[j] * u[2 * n[j] + 1];
          }
        const double *C   = &m.cell_elasticity[3 * c];
        strain[3 * c]     = e[0];
        strain[3 * c + 1] = e[1];
        strain[3 * c + 2] = e[2];
        stress[3 * c]     = C[0] * e[0] + C[1] * e[1];
        stress[3 * c + 1] = C[1] * e[0] + C[0] * e[1];
        stress[3 * c + 2] = C[2] * e[2];
      }
  }

  void interface_jumps(const Model &m, const std::vector<double> &u, std::vector<double> &jump)
  {
    jump.resize(2 * m.n_interface_points);
    for (std::size_t p = 0; p < m.n_interface_points; ++p)
      {
        const unsigned a = m.point_nodes[2 * p], b = m.point_nodes[2 * p + 1];
        const double   jx = u[2 * b] - u[2 * a], jy = u[2 * b + 1] - u[2 * a + 1];
        const double   nx = m.point_normal[2 * p], ny = m.point_normal[2 * p + 1];
        jump[2 * p]       = jx * nx + jy * ny;   // delta_n
        jump[2 * p + 1]   = -jx * ny + jy * nx;  // delta_s, tangent s = (-n_y, n_x)
      }
  }
} // namespace cfm::model

namespace cfm::model
{
  std::vector<unsigned> node_pieces(const Model &m, const std::vector<unsigned char> &broken,
                                    const std::size_t points)
  {
    // Union-find over nodes: a cell joins its three nodes, an intact point its
    // two faces' nodes; the lower root wins, so a root is its piece's lowest node.
    std::vector<unsigned> parent(m.n_nodes);
    for (unsigned n = 0; n < m.n_nodes; ++n)
      parent[n] = n;
    const auto find = [&](unsigned n) {
      while (parent[n] != n)
        n = parent[n] = parent[parent[n]];
      return n;
    };
    const auto join = [&](const unsigned a, const unsigned b) {
      const unsigned ra = find(a), rb = find(b);
      if (ra != rb)
        parent[std::max(ra, rb)] = std::min(ra, rb);
    };
    for (std::size_t c = 0; c < m.n_cells; ++c)
      join(m.cell_nodes[3 * c], m.cell_nodes[3 * c + 1]),
        join(m.cell_nodes[3 * c], m.cell_nodes[3 * c + 2]);
    for (std::size_t p = 0; p < points; ++p)
      if (!broken[p])
        join(m.point_nodes[2 * p], m.point_nodes[2 * p + 1]);
    for (unsigned n = 0; n < m.n_nodes; ++n)
      parent[n] = find(n);
    return parent;
  }

  Bodies bodies(const Model &m, const std::vector<unsigned char> &broken)
  {
    const auto piece = node_pieces(m, broken, m.n_interface_points);
    Bodies                out;
    std::vector<unsigned> index(m.n_nodes, unsigned(-1));
    out.of_cell.resize(m.n_cells);
    for (std::size_t c = 0; c < m.n_cells; ++c)
      {
        unsigned &k = index[piece[m.cell_nodes[3 * c]]];
        if (k == unsigned(-1))
          k = unsigned(out.count++);
        out.of_cell[c] = k;
      }
    return out;
  }
} // namespace cfm::model
