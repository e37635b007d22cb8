// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The mixed-mode potential: the CFM law (thesis Ch. 5) with its pure-mode curves,
// written so that the elastic range derives from one potential and nothing jumps
// at delta_n = 0 or at the onset of damage, for any k_s/k_t and c_c/t_c
// (doc/model-notes.md, "The mixed-mode potential").
//
// In the normalised jump a = <delta_n>/delta_ct, b = delta_s/delta_cs,
// lambda = sqrt(a^2 + b^2):
//   intact (lambda never above 1):  Psi = psi(lambda) Q + k_t <-delta_n>^2 / 2,
//     Q = k_t <delta_n>^2 + k_s delta_s^2, psi = phi/lambda^2,
//     phi = 1 - (1 + lambda) e^-lambda.
//     Pure opening: T_n = k_t delta_n exp(-delta_n/delta_ct) (Eq 5-3); closed or
//     pure shear: T_s = k_s delta_s exp(-|delta_s|/delta_cs) (Eq 5-6).
//   damaged: Psi = r Q / 2 + k_t <-delta_n>^2 / 2, a secant factor r <= 1/e that
//     never grows (secant unload/reload, Fig 5-1a). Along a ray of mixity
//     cos^2 beta = a^2/lambda^2 the envelope softens linearly from lambda = 1 to
//     lambda_u = 1 + (delta_ut/delta_ct - 1) cos^2 beta: the thesis's Eq 5-5 in
//     pure opening (same G_f), its brittle loss of cohesion at delta_cs in shear.
//   broken (lambda reached lambda_u): the thesis's penalty and residual friction.
// History: max_opening holds the pure-opening delta_max whose secant is r
// (r = t_c (1 - D)/(k_t delta_max), Eq 5-5), so D and "damaged" read as in the
// thesis's law; shear_dissipated books every dissipation; previous_opening and
// previous_slip give the previous jump for the trapezoidal booking.
#include <cfm/laws/cfm_law.h>
#include <cfm/laws/mixed_mode_potential.h>

#include <algorithm>
#include <cmath>

namespace cfm::laws
{
  namespace
  {
    constexpr double e = 2.718281828459045235360287;

    /// The secant factor r of a damaged point from its pure-opening delta_max.
    double secant_factor(const CfmLawParameters &p, const double max_opening)
    {
      return p.tensile_strength * (p.ultimate_opening - max_opening) * p.inv_softening_length /
             (p.normal_stiffness * max_opening);
    }

    /// Its inverse: the pure-opening delta_max with secant factor r.
    double equivalent_max_opening(const CfmLawParameters &p, const double r)
    {
      return p.tensile_strength * p.ultimate_opening /
             ((p.ultimate_opening - p.critical_opening) * r * p.normal_stiffness +
              p.tensile_strength);
    }

    struct Response
    {
      Traction t;
      double   energy;
    };

    /// Traction and stored energy at the jump for a given damage state
    /// (damaged false: the intact potential; true: the secant factor r).
    Response response(const CfmLawParameters &p, const double dn, const double ds,
                      const bool damaged, const double r)
    {
      Response     out{{0.0, 0.0}, 0.0};
      const double kt = p.normal_stiffness, ks = p.shear_stiffness;
      if (dn < 0.0)
        out.t.normal = kt * dn, out.energy = 0.5 * kt * dn * dn; // penalty (Eq 5-9)
      const double open = dn > 0.0 ? dn : 0.0;
      const double Q    = kt * open * open + ks * ds * ds;
      if (damaged)
        {
          out.t.normal += r * kt * open;
          out.t.shear = r * ks * ds;
          out.energy += 0.5 * r * Q;
          return out;
        }
      const PotentialResponse intact =
        potential_intact(kt, ks, p.inv_critical_opening, p.inv_critical_slip, dn, ds);
      out.t   = {intact.normal, intact.shear};
      out.energy = intact.energy;
      return out;
    }

    bool is_damaged(const CfmLawParameters &p, const InterfaceHistory &h)
    {
      return h.max_opening > p.critical_opening;
    }
  } // namespace

  Traction evaluate_mixed_mode_potential(const CfmLawParameters &p,
                                         const double            dn,
                                         const double            ds,
                                         InterfaceHistory       &h)
  {
    const InterfaceHistory before = h;
    const bool   was_damaged = is_damaged(p, h);
    const double r_old       = was_damaged ? secant_factor(p, h.max_opening) : 0.0;

    const double a = (dn > 0.0 ? dn : 0.0) * p.inv_critical_opening;
    const double b = ds * p.inv_critical_slip;
    const double l = std::sqrt(a * a + b * b);

    bool   damaged = was_damaged, grows = false, breaks = false;
    double r       = r_old;
    if (l > 1.0)
      {
        const double cos2   = a * a / (l * l);
        const double l_u    = 1.0 + (p.ultimate_opening * p.inv_critical_opening - 1.0) * cos2;
        if (l >= l_u)
          breaks = true;
        else
          {
            // The envelope's secant at lambda on this ray: (1 - D) C/e radially,
            // D = (lambda - 1)/(lambda_u - 1).
            const double r_envelope = (l_u - l) / ((l_u - 1.0) * e * l);
            if (!was_damaged || r_envelope < r_old)
              damaged = true, grows = true, r = r_envelope;
          }
      }
    else if (!was_damaged)
      h.max_opening = std::max(h.max_opening, l * p.critical_opening); // as delta_max

    // Dissipation of a step that damages: the trapezoidal work of the traction
    // (what central differences integrate) less the change of the stored energy,
    // as for friction (doc/model-notes.md, "Friction dissipation"); a negative
    // amount is the scheme's creation and is left for the balance to show.
    // r0: the response at the previous jump with the previous state.
    const auto before_step = [&] {
      return response(p, before.previous_opening, before.previous_slip, was_damaged, r_old);
    };
    const auto book = [&](const Response &r0, const Traction &t1, const double energy1) {
      const double work = 0.5 * ((r0.t.normal + t1.normal) * (dn - before.previous_opening) +
                                 (r0.t.shear + t1.shear) * (ds - before.previous_slip));
      h.shear_dissipated += std::max(0.0, work - (energy1 - r0.energy));
    };

    if (breaks)
      {
        // Failed: from now on the thesis's broken point (penalty + friction from
        // the shear traction carried, or nothing while open).
        const Response r0 = before_step();
        h.broken         = (dn > 0.0 && a * a >= b * b) ? 1 : 2;
        h.max_opening    = p.ultimate_opening;
        h.shear_traction = dn < 0.0 ? r0.t.shear : 0.0;
        h.previous_slip  = before.previous_slip;
        const double dissipated = h.shear_dissipated;
        const Traction t        = evaluate(p, dn, ds, h); // broken: thesis path
        h.shear_dissipated      = dissipated;
        h.previous_opening      = dn;
        book(r0, t, stored_energy(p, dn, ds, h));
        return t;
      }

    const Response now = response(p, dn, ds, damaged, r);
    if (grows)
      {
        h.max_opening = equivalent_max_opening(p, r);
        book(before_step(), now.t, now.energy);
      }
    h.previous_opening = dn;
    h.previous_slip    = ds;
    h.shear_traction   = now.t.shear;
    return now.t;
  }

  double mixed_mode_stored_energy(const CfmLawParameters &p,
                                  const double            dn,
                                  const double            ds,
                                  const InterfaceHistory &h)
  {
    const bool damaged = is_damaged(p, h);
    return response(p, dn, ds, damaged, damaged ? secant_factor(p, h.max_opening) : 0.0)
      .energy;
  }

  double mixed_mode_stiffness_bound(const CfmLawParameters &p)
  {
    // The largest eigenvalue of the tangent over the intact range lambda <= 1 (the
    // damaged secant is at most k/e, the penalty k_t, the softening tangent
    // negative along the ray), on a polar grid with central differences; 2 %
    // margin for the grid (the tangent is smooth: grid error ~ (1/64)^2).
    constexpr int n = 64;
    double        bound = 0.0;
    for (int i = 1; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        {
          const double l = double(i) / n, beta = 0.5 * M_PI * j / n;
          const double dn = l * std::cos(beta) * p.critical_opening;
          const double ds = l * std::sin(beta) * p.critical_slip;
          const double hn = 1e-5 * p.critical_opening, hs = 1e-5 * p.critical_slip;
          const auto   T  = [&](const double x, const double y) {
            return response(p, x, y, false, 0.0).t;
          };
          const Traction n_plus = T(dn + hn, ds), n_minus = T(dn - hn, ds);
          const Traction s_plus = T(dn, ds + hs), s_minus = T(dn, ds - hs);
          const double   knn    = (n_plus.normal - n_minus.normal) / (2 * hn);
          const double   kss    = (s_plus.shear - s_minus.shear) / (2 * hs);
          const double   kns    = 0.5 * ((n_plus.shear - n_minus.shear) / (2 * hn) +
                                    (s_plus.normal - s_minus.normal) / (2 * hs));
          const double   mean = 0.5 * (knn + kss), half = 0.5 * (knn - kss);
          bound = std::max(bound, mean + std::sqrt(half * half + kns * kns));
        }
    return 1.02 * bound;
  }
} // namespace cfm::laws
