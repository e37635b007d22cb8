// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Small helpers to set up models and solvers in the verification tests.
#pragma once

#include <cfm/dynamics/explicit_solver.h>
#include <cfm/laws/cfm_law.h>
#include <cfm/model/model.h>

#include <cstdio>
#include <map>
#include <string>

namespace cfm::test
{
  inline model::RegionSpec region(const std::string &name, model::RegionType type, double E,
                                  double nu, double rho)
  {
    return {name, type, {E, nu, rho}};
  }

  /// Linear springs k_t, k_s that never break (`Law = elastic`).
  inline std::shared_ptr<const laws::Law> springs(double k_t, double k_s)
  {
    laws::CohesiveProperties p;
    p.normal_stiffness = k_t;
    p.shear_stiffness  = k_s;
    return laws::make_law("elastic", p);
  }

  /// The CFM law `Law = RI` with the given entries (e.g. {{"Mixed mode", "potential"}}).
  inline std::shared_ptr<const laws::Law>
  cfm_law(double k_t, double k_s, double t_c, double c_c, double phi_deg, double G_f,
          const std::map<std::string, std::string> &entries = {})
  {
    laws::CohesiveProperties p;
    p.normal_stiffness = k_t;
    p.shear_stiffness  = k_s;
    p.tensile_strength = t_c;
    p.cohesion         = c_c;
    p.friction_angle   = phi_deg * M_PI / 180;
    p.ultimate_opening = laws::ultimate_opening_from_fracture_energy(G_f, t_c, k_t);
    return laws::make_law("RI", p, entries);
  }

  inline dynamics::BoundaryCondition condition(const std::string &boundary,
                                               dynamics::BoundaryKind kind,
                                               const std::string &x = "",
                                               const std::string &y = "")
  {
    dynamics::BoundaryCondition bc;
    bc.boundary = boundary;
    bc.kind     = kind;
    if (!x.empty())
      bc.component[0].emplace(x);
    if (!y.empty())
      bc.component[1].emplace(y);
    return bc;
  }

  /// Prints one line of a result table into the test log.
  template <typename... T>
  void report(const char *format, T... values)
  {
    std::printf(format, values...);
    std::printf("\n");
    std::fflush(stdout);
  }
} // namespace cfm::test
