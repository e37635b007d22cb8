// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// `Law = bilinear`: the linear-elastic, linear-softening traction-separation law
// of most cohesive-zone codes (Camanho & Davila's mixed-mode form, the default of
// Abaqus' cohesive elements and of many FDEM codes), for cross-checks of cfm
// against them and of the CFM law's exponential hardening against a plain law.
// Not the thesis's law: no hardening curve, no Mohr-Coulomb shear strength.
//
// In the normalised jump a = <delta_n>/delta_0n, b = delta_s/delta_0s with
// delta_0n = t_c/k_t and delta_0s = c_c/k_s, lambda = sqrt(a^2 + b^2):
//  - intact, lambda <= 1: T = (k_t delta_n, k_s delta_s). lambda = 1 is the
//    quadratic stress criterion (<T_n>/t_c)^2 + (T_s/c_c)^2 = 1.
//  - softening: along a ray of mixity cos^2 beta = a^2/lambda^2 the traction falls
//    linearly from lambda = 1 to lambda_f = lambda_fI cos^2 beta + lambda_fII
//    sin^2 beta, lambda_fI = 2 G_I k_t/t_c^2 (G_I = t_c delta_f/2), lambda_fII =
//    2 G_II k_s/c_c^2. The point carries the secant (1 - D) of the envelope it
//    reached: D = max(D, 1 - (lambda_f - lambda)/((lambda_f - 1) lambda)), which
//    never decreases (unloading and reloading on the secant, Fig 5-1a's rule).
//    Compression is a penalty k_t that damage does not reduce; shear strength does
//    not depend on pressure.
//  - failed (D = 1, lambda reached lambda_f): the penalty in compression and
//    Coulomb friction tan(phi_c) (the Interface's friction angle) on the pressure,
//    nothing in tension; then contact takes the edge over once its faces separate.
// The intact and damaged response derives from Psi = (1 - D)(k_t <dn>^2 + k_s
// ds^2)/2 + k_t <-dn>^2/2, so the law creates no energy at any k_s/k_t, c_c/t_c.
// Dissipation: the trapezoidal work of a damaging or sliding step (what central
// differences integrate) less the change of Psi, as the potential law books it
// (doc/model-notes.md, "Friction dissipation"); a full pure opening dissipates G_I.
#include <cfm/laws/law_kernel.h>

#include <algorithm>
#include <cmath>

namespace cfm::laws
{
  namespace
  {
    struct BilinearParameters
    {
      CohesiveProperties given;          ///< as the Interface subsection gave them
      double normal_stiffness  = 0;      ///< k_t [Pa/m]
      double shear_stiffness   = 0;      ///< k_s [Pa/m]
      double inv_onset_opening = 0;      ///< 1/delta_0n = k_t/t_c [1/m]
      double inv_onset_slip    = 0;      ///< 1/delta_0s = k_s/c_c [1/m]
      double lambda_f_opening  = 0;      ///< lambda_fI = delta_f/delta_0n (> 1)
      double lambda_f_shear    = 0;      ///< lambda_fII (> 1)
      double friction          = 0;      ///< tan(phi_c) of a failed point
      double mode_one_energy   = 0;      ///< G_I [J/m^2]
    };

    enum Field : unsigned
    {
      previous_opening = 0, ///< delta_n of the last step (the booking's trapezoid)
      previous_slip    = 1, ///< delta_s of the last step (friction's slip increment)
      shear_traction   = 2, ///< T_s the point carries (a failed point's friction state)
      damage_field     = 3, ///< D in [0, 1], never decreasing
    };

    struct Response
    {
      double normal, shear, energy;
    };

    /// Traction and Psi of an unfailed point with damage D at the jump.
    Response unfailed(const BilinearParameters &L, const double dn, const double ds,
                      const double D)
    {
      const double open = dn > 0.0 ? dn : 0.0, closed = dn < 0.0 ? dn : 0.0;
      const double kt = L.normal_stiffness, ks = L.shear_stiffness, r = 1.0 - D;
      return {r * kt * open + kt * closed, r * ks * ds,
              0.5 * r * (kt * open * open + ks * ds * ds) + 0.5 * kt * closed * closed};
    }

    /// A failed point: the penalty and the shear traction its friction carries.
    Response failed(const BilinearParameters &L, const double dn, const double shear)
    {
      const double closed = dn < 0.0 ? dn : 0.0;
      return {L.normal_stiffness * closed, shear,
              0.5 * L.normal_stiffness * closed * closed +
                0.5 * shear * shear / L.shear_stiffness};
    }

    /// What the softening envelope asks of a point at the jump: the damage of
    /// its secant there (<= 0 below the onset) and whether it has failed.
    struct Envelope
    {
      double damage;
      bool   failed;
      bool   opening_dominated;
    };

    Envelope envelope(const BilinearParameters &L, const double dn, const double ds)
    {
      const double a  = (dn > 0.0 ? dn : 0.0) * L.inv_onset_opening, b = ds * L.inv_onset_slip;
      const double l2 = a * a + b * b;
      const double l  = std::sqrt(l2);
      // Selects with safe operands, no branch: the common path runs this too.
      const double cos2 = l2 > 0.0 ? a * a / (l2 > 0.0 ? l2 : 1.0) : 1.0;
      const double lf   = L.lambda_f_opening * cos2 + L.lambda_f_shear * (1.0 - cos2);
      const double ls   = l > 1.0 ? l : 1.0;
      const double D    = l > 1.0 ? 1.0 - (lf - ls) / ((lf - 1.0) * ls) : 0.0;
      return {D, l >= lf, a * a >= b * b};
    }

    struct BilinearLaw
    {
      using Parameters                         = BilinearParameters;
      static constexpr bool     rate_dependent = false;
      static constexpr unsigned n_fields       = 4;
      static constexpr unsigned common_fields  = 3; // D is left as it is there
      static std::vector<HistoryField> fields()
      {
        return {{"previous_opening", "m", "delta_n at the last step (the booking's trapezoid)"},
                {"previous_slip", "m", "delta_s at the last step (friction's slip increment)"},
                {"shear_traction", "Pa", "the shear traction the point carries"},
                {"damage", "1", "D: the secant stiffness is (1 - D) k (never decreases)", "max"}};
      }

      template <class P>
      static void respond(const Parameters &L, P &pt)
      {
        const double   dn = pt.delta_n, ds = pt.delta_s, D = pt.get(damage_field);
        const Envelope e  = envelope(L, dn, ds);
        // Common path: an unfailed point that stays inside its secant (elastic,
        // or unloading and reloading a damaged one).
        const bool ok = (pt.broken() == 0) & (e.damage <= D) & !e.failed;
        if (pt.common(ok))
          {
            const Response t = unfailed(L, dn, ds, D);
            pt.traction(t.normal, t.shear);
            pt.set(previous_opening, dn);
            pt.set(previous_slip, ds);
            pt.set(shear_traction, t.shear);
            return;
          }
        if constexpr (P::full)
          {
            const double   n0 = pt.get(previous_opening), s0 = pt.get(previous_slip);
            const Response before =
              pt.broken() ? failed(L, n0, pt.get(shear_traction)) : unfailed(L, n0, s0, D);
            Response now{};
            if (pt.broken() == 0 && !e.failed && e.damage < 1.0)
              {
                const double grown = std::max(D, e.damage);
                pt.set(damage_field, grown);
                now = unfailed(L, dn, ds, grown);
              }
            else
              {
                if (pt.broken() == 0)
                  {
                    // Fails now: the opening-dominated mode is tension (Mode I),
                    // else shear; its friction starts from zero traction.
                    pt.fail(e.opening_dominated ? failed_in_tension : failed_in_shear);
                    pt.set(damage_field, 1.0);
                    pt.set(shear_traction, 0.0);
                    pt.set(previous_slip, ds);
                  }
                // Coulomb friction by return mapping: the elastic trial k_s on the
                // slip increment, limited to tan(phi_c) times the pressure.
                const double pressure = dn < 0.0 ? -L.normal_stiffness * dn : 0.0;
                const double limit    = L.friction * pressure;
                const double trial =
                  pt.get(shear_traction) + L.shear_stiffness * (ds - pt.get(previous_slip));
                now = failed(L, dn, std::clamp(trial, -limit, limit));
              }
            const double work = 0.5 * ((before.normal + now.normal) * (dn - n0) +
                                       (before.shear + now.shear) * (ds - s0));
            pt.dissipate(std::max(0.0, work - (now.energy - before.energy)));
            pt.traction(now.normal, now.shear);
            pt.set(previous_opening, dn);
            pt.set(previous_slip, ds);
            pt.set(shear_traction, now.shear);
          }
      }

      static double stored_energy(const Parameters &L, const double dn, const double ds,
                                  const PointHistory &h)
      {
        return h.broken ? failed(L, dn, h.field[shear_traction]).energy :
                          unfailed(L, dn, ds, h.field[damage_field]).energy;
      }
      static double damage(const Parameters &, const PointHistory &h)
      {
        return h.broken ? 1.0 : h.field[damage_field];
      }
      static PointHistory initial(const Parameters &, const bool broken)
      {
        PointHistory h;
        if (broken)
          h.broken = failed_in_tension, h.field[damage_field] = 1.0;
        return h;
      }
      static double max_stiffness(const Parameters &L)
      {
        // The secants are <= k, the softening tangent negative, the penalty k_t.
        return std::max(L.normal_stiffness, L.shear_stiffness);
      }
      static double fracture_energy(const Parameters &L) { return L.mode_one_energy; }
      static bool   can_break(const Parameters &) { return true; }
      static std::string        energy_caveat(const Parameters &) { return {}; }
      static CohesiveProperties properties(const Parameters &L) { return L.given; }
    };

    std::shared_ptr<const Law> create(const LawInput &in)
    {
      const CohesiveProperties &c = in.properties;
      if (!(c.normal_stiffness > 0))
        in.fail("Normal stiffness [MPa/mm]", "must be > 0");
      if (!(c.shear_stiffness > 0))
        in.fail("Shear stiffness [MPa/mm]", "must be > 0");
      if (!(c.cohesion > 0))
        in.fail("Cohesion [MPa]", "must be > 0 with 'Law = bilinear' (its shear strength)");
      if (!(c.friction_angle >= 0 && c.friction_angle < 0.5 * M_PI))
        in.fail("Friction angle [deg]", "must be in [0, 90) (a failed point's friction)");
      BilinearParameters L;
      L.normal_stiffness  = c.normal_stiffness;
      L.shear_stiffness   = c.shear_stiffness;
      L.inv_onset_opening = c.normal_stiffness / c.tensile_strength;
      L.inv_onset_slip    = c.shear_stiffness / c.cohesion;
      L.friction          = std::tan(c.friction_angle);
      // G_I as given, or from the final opening: G_I = t_c delta_f / 2.
      L.mode_one_energy =
        c.fracture_energy > 0 ? c.fracture_energy : 0.5 * c.tensile_strength * c.ultimate_opening;
      const double onset_energy = 0.5 * c.tensile_strength * c.tensile_strength / c.normal_stiffness;
      L.lambda_f_opening = L.mode_one_energy / onset_energy;
      if (!(L.lambda_f_opening > 1.0))
        in.fail(c.fracture_energy > 0 ? "Fracture energy [J/m^2]" : "Ultimate opening [um]",
                "with linear softening G_f = t_c delta_f/2 must exceed the elastic energy at "
                "the peak, t_c^2/(2 k_t) = " +
                  std::to_string(onset_energy) + " J/m^2 (delta_f > t_c/k_t)");
      const double shear_energy = in.number("Shear fracture energy [J/m^2]");
      const double shear_onset  = 0.5 * c.cohesion * c.cohesion / c.shear_stiffness;
      // 0: the same lambda_f in shear as in opening (G_II = G_I (c_c^2/k_s)/(t_c^2/k_t)).
      L.lambda_f_shear = shear_energy > 0 ? shear_energy / shear_onset : L.lambda_f_opening;
      if (!(L.lambda_f_shear > 1.0))
        in.fail("Shear fracture energy [J/m^2]",
                "must exceed the elastic energy at the shear peak, c_c^2/(2 k_s) = " +
                  std::to_string(shear_onset) + " J/m^2 (or 0: G_II from G_I)");
      L.given                  = c;
      L.given.ultimate_opening = 2.0 * L.mode_one_energy / c.tensile_strength; // delta_f
      L.given.fracture_energy  = L.mode_one_energy;
      return std::make_shared<LawOf<BilinearLaw>>("bilinear", L);
    }
  } // namespace
} // namespace cfm::laws

CFM_REGISTER_LAW(
  bilinear,
  {"bilinear",
   "linear elastic to the quadratic stress criterion, then linear softening to zero "
   "(Camanho-Davila mixed mode, as Abaqus/FDEM cohesive elements), Coulomb friction once "
   "failed: for cross-checks with other codes",
   {{"Shear fracture energy [J/m^2]", "0", "double >= 0",
     "G_II of 'Law = bilinear': the energy of a full pure-shear failure; mixed modes "
     "interpolate the final normalised jump by the mode mixity. 0: the same final jump "
     "in shear as in opening, G_II = G_f (c_c^2/k_s)/(t_c^2/k_t)."}},
   cfm::laws::create})
