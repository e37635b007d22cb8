// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The history of all interface points as a structure of arrays: the time loop's
// vector kernel reads and writes each field with unit stride, and a point on the
// common path (intact, hardening) touches only the fields it needs.
#pragma once

#include <cfm/laws/cfm_law.h>

#include <vector>

namespace cfm::dynamics
{
  struct InterfaceState
  {
    std::vector<double>        max_opening;      ///< delta_max [m]
    std::vector<double>        shear_traction;   ///< friction memory T_s [Pa]
    std::vector<double>        previous_slip;    ///< delta_s of the last evaluation [m]
    std::vector<double>        shear_dissipated; ///< [J/m^2]
    std::vector<double>        previous_opening; ///< delta_n of the last evaluation [m]
    std::vector<unsigned char> broken;           ///< 0, 1 (tension), 2 (shear)

    explicit InterfaceState(const std::vector<laws::InterfaceHistory> &initial = {})
    {
      const std::size_t n = initial.size();
      max_opening.resize(n), shear_traction.resize(n), previous_slip.resize(n);
      shear_dissipated.resize(n), previous_opening.resize(n), broken.resize(n);
      for (std::size_t p = 0; p < n; ++p)
        set(p, initial[p]);
    }

    std::size_t size() const { return broken.size(); }

    laws::InterfaceHistory get(const std::size_t p) const
    {
      laws::InterfaceHistory h;
      h.max_opening      = max_opening[p];
      h.shear_traction   = shear_traction[p];
      h.previous_slip    = previous_slip[p];
      h.shear_dissipated = shear_dissipated[p];
      h.previous_opening = previous_opening[p];
      h.broken           = broken[p];
      return h;
    }

    void set(const std::size_t p, const laws::InterfaceHistory &h)
    {
      max_opening[p]      = h.max_opening;
      shear_traction[p]   = h.shear_traction;
      previous_slip[p]    = h.previous_slip;
      shear_dissipated[p] = h.shear_dissipated;
      previous_opening[p] = h.previous_opening;
      broken[p]           = h.broken;
    }
  };
} // namespace cfm::dynamics
