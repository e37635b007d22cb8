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
