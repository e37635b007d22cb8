// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/dynamics/energy_locator.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace cfm::dynamics
{
  KineticHotSpot locate_kinetic_energy(const model::Model &m, const ExplicitSolver &solver,
                                       const double radius)
  {
    const auto    &v = solver.velocity(), &u = solver.displacement();
    KineticHotSpot h;
    double         v2_max = -1;
    for (std::size_t n = 0; n < m.n_nodes; ++n)
      {
        const double v2 = v[2 * n] * v[2 * n] + v[2 * n + 1] * v[2 * n + 1];
        h.total += 0.5 * m.mass[n] * v2;
        if (v2 > v2_max)
          v2_max = v2, h.node = n;
      }
    if (!(h.total > 0))
      return h;
    h.speed = std::sqrt(v2_max);
    h.x     = m.reference_position[2 * h.node] + u[2 * h.node];
    h.y     = m.reference_position[2 * h.node + 1] + u[2 * h.node + 1];
    double near = 0;
    for (std::size_t n = 0; n < m.n_nodes; ++n)
      {
        const double dx = m.reference_position[2 * n] + u[2 * n] - h.x,
                     dy = m.reference_position[2 * n + 1] + u[2 * n + 1] - h.y;
        if (dx * dx + dy * dy <= radius * radius)
          near += 0.5 * m.mass[n] * (v[2 * n] * v[2 * n] + v[2 * n + 1] * v[2 * n + 1]);
      }
    h.share             = near / h.total;
    const auto &failure = solver.failure_times();
    for (unsigned k = m.node_point_offset[h.node]; k < m.node_point_offset[h.node + 1]; ++k)
      {
        const auto p = std::size_t(std::abs(m.node_point_signed[k]) - 1);
        ++h.points;
        h.failed += p < failure.size() && failure[p] >= 0 ? 1 : 0;
        const unsigned l = m.point_law[p];
        const std::string name =
          (l < m.law_names.size() ? m.law_names[l] : std::to_string(l)) + " (" + m.laws[l]->name() + ")";
        if (h.interfaces.find(name) == std::string::npos)
          h.interfaces += (h.interfaces.empty() ? "" : ", ") + name;
      }
    return h;
  }

  std::string KineticHotSpot::describe() const
  {
    if (!(total > 0))
      return "no kinetic energy";
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "the fastest node (%.3g m/s) is at (%.6g, %.6g) m, and %.0f %% of the kinetic "
                  "energy (%.3g J) lies within five mean edges of it; its %zu interface points%s%s: "
                  "%zu failed",
                  speed, x, y, 100 * share, total, points, interfaces.empty() ? "" : " on ",
                  interfaces.c_str(), failed);
    return buf;
  }
} // namespace cfm::dynamics
