// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The intact response of the mixed-mode potential (doc/model-notes.md, "The
// mixed-mode potential"), one definition for the scalar law
// (source/laws/mixed_mode_potential.cc) and the explicit solver's vector kernel.
// Branch-free (selects only, the branch-free exp) so that a loop over points that
// calls it vectorises, and so that both paths give the same numbers.
#pragma once

#include <cfm/laws/cfm_law.h>
#include <cfm/laws/vector_exp.h>

#include <cmath>

namespace cfm::laws
{
  /// The intact potential at jump (dn, ds): Psi = psi(lambda) Q + k_t <-dn>^2/2,
  /// Q = k_t <dn>^2 + k_s ds^2, psi = phi/lambda^2, phi = 1 - (1 + lambda) e^-lambda,
  /// lambda = sqrt((<dn>/d_ct)^2 + (ds/d_cs)^2). Gives the traction grad Psi, the
  /// energy Psi and lambda.
  struct PotentialResponse
  {
    double normal, shear, energy, lambda;
  };

  inline PotentialResponse potential_intact(const double kt, const double ks,
                                            const double inv_dct, const double inv_dcs,
                                            const double dn, const double ds)
  {
    const double open = dn > 0.0 ? dn : 0.0, closed = dn < 0.0 ? dn : 0.0;
    const double a = open * inv_dct, b = ds * inv_dcs;
    const double l = std::sqrt(a * a + b * b);
    // psi and psi': the series below 0.1, where the closed form loses digits to
    // cancellation; both evaluated, one selected (relative error < 1e-13 either way).
    // psi = sum_{n>=2} (-1)^n (n-1) l^(n-2)/n!
    const double psi_series =
      0.5 + l * (-1.0 / 3 + l * (1.0 / 8 + l * (-1.0 / 30 + l * (1.0 / 144 +
      l * (-1.0 / 840 + l * (1.0 / 5760 + l * (-1.0 / 45360)))))));
    const double dpsi_series =
      -1.0 / 3 + l * (1.0 / 4 + l * (-1.0 / 10 + l * (1.0 / 36 + l * (-1.0 / 168 +
      l * (1.0 / 960 + l * (-1.0 / 6480 + l * (1.0 / 50400)))))));
    const bool   small = l < 0.1;
    const double ls    = small ? 1.0 : l; // keeps the unused closed form finite
    const double x     = exp_vectorizable(-ls);
    const double phi   = (1.0 - x) - ls * x;
    const double psi   = small ? psi_series : phi / (ls * ls);
    const double dpsi  = small ? dpsi_series : x / ls - 2.0 * phi / (ls * ls * ls);
    const double Q     = kt * open * open + ks * ds * ds;
    // T = 2 psi (k_t <dn>, k_s ds) + psi' Q grad(lambda), grad(lambda) = (a/d_ct,
    // b/d_cs)/lambda; psi' Q/lambda -> 0 as lambda -> 0 (Q ~ lambda^2).
    const double g = l > 0.0 ? dpsi * Q / (l > 0.0 ? l : 1.0) : 0.0;
    return {kt * closed + 2.0 * psi * kt * open + g * a * inv_dct,
            2.0 * psi * ks * ds + g * b * inv_dcs, 0.5 * kt * closed * closed + psi * Q, l};
  }

  /// The potential's common path: an intact point that stays in the reversible
  /// range (lambda <= 1, never damaged, not broken), the traction grad Psi above.
  /// Reversible; branch-free for the vector kernel (law_kernel.h); false: the
  /// point needs evaluate_mixed_mode_potential.
  template <class P>
  inline bool potential_common_path(const CfmLawParameters &L, P &pt)
  {
    const auto   t  = potential_intact(L.normal_stiffness, L.shear_stiffness,
                                       L.inv_critical_opening, L.inv_critical_slip,
                                       pt.delta_n, pt.delta_s);
    const double hm = pt.get(max_opening_field);
    const bool   ok = (pt.broken() == 0) & (hm <= L.common_limit) & (t.lambda <= 1.0);
    if (!pt.common(ok))
      return false;
    const double reached = t.lambda * L.common_limit; // lambda as a pure-opening delta_max
    pt.traction(t.normal, t.shear);
    pt.set(max_opening_field, reached > hm ? reached : hm);
    pt.set(shear_traction_field, t.shear);
    pt.set(previous_slip_field, pt.delta_s);
    pt.set(previous_opening_field, pt.delta_n);
    return true;
  }
} // namespace cfm::laws
