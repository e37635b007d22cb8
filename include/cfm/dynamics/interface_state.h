// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The history of all interface points as a structure of arrays: each law field
// (what the point's law declares, laws/law.h) one array with unit stride, so the
// vector kernels read and write it contiguously, plus the law-independent failure
// mode and dissipated energy of every point.
#pragma once

#include <cfm/laws/law.h>

#include <vector>

namespace cfm::dynamics
{
  struct InterfaceState
  {
    std::size_t                n_points = 0;
    unsigned                   n_fields = 0; ///< the most any law of the run declares
    std::vector<double>        values;       ///< field k of point p at k n_points + p
    std::vector<unsigned char> broken;       ///< laws::FailureMode
    std::vector<double>        dissipated;   ///< [J/m^2]

    InterfaceState() = default;

    /// Every point in its law's initial state (broken where initially_broken).
    InterfaceState(const std::vector<std::shared_ptr<const laws::Law>> &laws,
                   const std::vector<unsigned>                         &point_law,
                   const std::vector<unsigned char>                    &initially_broken)
      : n_points(point_law.size())
    {
      for (const auto &law : laws)
        n_fields = std::max<unsigned>(n_fields, unsigned(law->history_fields().size()));
      values.assign(std::size_t(n_fields) * n_points, 0.0);
      broken.assign(n_points, 0);
      dissipated.assign(n_points, 0.0);
      for (std::size_t p = 0; p < n_points; ++p)
        set(p, laws[point_law[p]]->initial(p < initially_broken.size() && initially_broken[p]));
    }

    std::size_t size() const { return n_points; }

    double       *field(const unsigned k) { return values.data() + k * n_points; }
    const double *field(const unsigned k) const { return values.data() + k * n_points; }

    laws::StateArrays arrays()
    {
      laws::StateArrays a{};
      for (unsigned k = 0; k < n_fields; ++k)
        a.field[k] = field(k);
      a.broken     = broken.data();
      a.dissipated = dissipated.data();
      return a;
    }

    laws::PointHistory get(const std::size_t p) const
    {
      laws::PointHistory h;
      for (unsigned k = 0; k < n_fields; ++k)
        h.field[k] = values[k * n_points + p];
      h.broken     = broken[p];
      h.dissipated = dissipated[p];
      return h;
    }

    void set(const std::size_t p, const laws::PointHistory &h)
    {
      for (unsigned k = 0; k < n_fields; ++k)
        values[k * n_points + p] = h.field[k];
      broken[p]     = h.broken;
      dissipated[p] = h.dissipated;
    }
  };
} // namespace cfm::dynamics
