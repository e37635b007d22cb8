// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/laws/cfm_law.h>

#include <cstdio>
#include <stdexcept>

namespace cfm::laws
{
  namespace
  {
    constexpr double e = 2.718281828459045235360287; // spec §3: e is exp(1)

    void require(const bool ok, const std::string &what)
    {
      if (!ok)
        throw std::invalid_argument(what);
    }
  } // namespace

  void CfmLawParameters::finalize()
  {
    require(normal_stiffness > 0, "normal stiffness k_t must be > 0");
    require(shear_stiffness > 0, "shear stiffness k_s must be > 0");
    friction_coefficient = std::tan(friction_angle);
    shear_weight         = orthotropic_tension ? shear_stiffness / normal_stiffness : 1.0;
    stiffness_bound      = std::max(normal_stiffness, shear_stiffness);
    if (unbreakable)
      return;
    require(tensile_strength > 0, "tensile strength t_c must be > 0");
    require(cohesion >= 0, "cohesion c_c must be >= 0");
    require(friction_angle >= 0 && friction_angle < 1.5707963267948966,
            "friction angle phi_c must be in [0, 90) degrees");
    critical_opening     = e * tensile_strength / normal_stiffness;
    critical_slip        = e * cohesion / shear_stiffness;
    inv_critical_opening = 1.0 / critical_opening;
    require(ultimate_opening > critical_opening,
            "ultimate opening delta_ut (" + std::to_string(ultimate_opening) +
              " m) must exceed delta_ct = e t_c/k_t (" + std::to_string(critical_opening) +
              " m); raise the fracture energy or the stiffness");
    inv_softening_length = 1.0 / (ultimate_opening - critical_opening);
    inv_critical_slip    = cohesion > 0 ? 1.0 / critical_slip : 0.0;
    common_limit         = critical_opening;
    closed_limit         = cohesion > 0 ? critical_slip : -1.0;
    if (mixed_mode_potential)
      {
        require(!orthotropic_tension && secant_closure,
                "the mixed-mode potential has its own open shear and damaged closure: "
                "leave 'Open shear stiffness' and 'Damaged closure' at their defaults");
        require(cohesion > 0, "the mixed-mode potential needs a cohesion c_c > 0");
        stiffness_bound = std::max(stiffness_bound, mixed_mode_stiffness_bound(*this));
      }
  }

  namespace
  {
    /// The point function's view of an InterfaceHistory (evaluate() below).
    struct HistoryPoint
    {
      static constexpr bool full = true;
      double                delta_n, delta_s;
      InterfaceHistory     &h;
      double                tn = 0, ts = 0;

      bool          common(const bool ok) const { return ok; }
      unsigned char broken() const { return h.broken; }
      void          traction(const double n, const double s) { tn = n, ts = s; }
      double        get(const unsigned k) const
      {
        return k == max_opening_field    ? h.max_opening :
               k == shear_traction_field ? h.shear_traction :
               k == previous_slip_field  ? h.previous_slip :
                                           h.previous_opening;
      }
      void set(const unsigned k, const double x)
      {
        (k == max_opening_field    ? h.max_opening :
         k == shear_traction_field ? h.shear_traction :
         k == previous_slip_field  ? h.previous_slip :
                                     h.previous_opening) = x;
      }
    };
  } // namespace

  Traction evaluate(const CfmLawParameters &p, const double delta_n, const double delta_s,
                    InterfaceHistory &h)
  {
    if (p.unbreakable)
      {
        // R1-type interfaces: linear elastic springs that never damage.
        h.previous_slip = delta_s;
        return {p.normal_stiffness * delta_n, p.shear_stiffness * delta_s};
      }
    if (p.mixed_mode_potential && !h.broken)
      return evaluate_mixed_mode_potential(p, delta_n, delta_s, h);
    HistoryPoint pt{delta_n, delta_s, h};
    if (thesis_common_path(p, pt))
      return {pt.tn, pt.ts};
    return evaluate_general(p, delta_n, delta_s, h);
  }

  double ultimate_opening_from_fracture_energy(const double fracture_energy,
                                               const double tensile_strength,
                                               const double normal_stiffness)
  {
    const double delta_ct = e * tensile_strength / normal_stiffness;
    return delta_ct + 2.0 * (fracture_energy - tensile_strength * delta_ct * (e - 2.0)) /
                        tensile_strength;
  }

  double fracture_energy(const CfmLawParameters &p)
  {
    return p.tensile_strength * p.critical_opening * (e - 2.0) +
           0.5 * p.tensile_strength * (p.ultimate_opening - p.critical_opening);
  }

  double tensile_dissipated_energy(const CfmLawParameters &p, const InterfaceHistory &h)
  {
    if (p.unbreakable || p.mixed_mode_potential)
      return 0.0; // the potential books all its dissipation step by step
    if (h.broken == 1 || h.max_opening >= p.ultimate_opening)
      return fracture_energy(p);
    if (h.max_opening <= p.critical_opening)
      return 0.0; // the hardening branch is reversible
    const double excess = h.max_opening - p.critical_opening;
    const double d      = excess * p.inv_softening_length;
    const double work_to_max =
      p.tensile_strength * p.critical_opening * (e - 2.0) +
      p.tensile_strength * (excess - 0.5 * excess * excess * p.inv_softening_length);
    const double secant_recoverable = 0.5 * p.tensile_strength * (1.0 - d) * h.max_opening;
    return work_to_max - secant_recoverable;
  }

  double stored_energy(const CfmLawParameters &p,
                       const double            delta_n,
                       const double            delta_s,
                       const InterfaceHistory &h)
  {
    if (p.unbreakable)
      return 0.5 * (p.normal_stiffness * delta_n * delta_n +
                    p.shear_stiffness * delta_s * delta_s);
    if (p.mixed_mode_potential && !h.broken)
      return mixed_mode_stored_energy(p, delta_n, delta_s, h);
    if (delta_n >= 0.0)
      {
        if (h.broken)
          return 0.0;
        const double delta_eff =
          std::sqrt(delta_n * delta_n + p.shear_weight * delta_s * delta_s);
        if (h.max_opening <= p.critical_opening)
          return shear_hardening_energy(p.normal_stiffness, delta_eff, p.critical_opening);
        const double d = damage(p, h);
        return 0.5 * p.tensile_strength * (1.0 - d) / h.max_opening * delta_eff * delta_eff;
      }
    double energy = 0.5 * p.normal_stiffness * delta_n * delta_n;
    if (!h.broken && p.secant_closure && h.max_opening > p.critical_opening)
      energy += stored_energy(p, 0.0, delta_s, h); // the tension secant, see evaluate()
    else if (h.broken)
      energy += 0.5 * h.shear_traction * h.shear_traction / p.shear_stiffness;
    else
      energy += shear_hardening_energy(p.shear_stiffness,
                                       std::abs(delta_s),
                                       p.critical_slip * (1.0 - damage(p, h)));
    return energy;
  }

  /// The thesis's law shears an intact point on one curve open (Eq 5-3 in
  /// delta_eff: k_t and delta_ct, or weighted by k_s/k_t) and on another
  /// closed (Eq 5-6: k_s and delta_cs); they meet at delta_n = 0 only if
  /// c_c = sqrt(k_s/k_t) t_c (open shear on k_s) or k_s = k_t and c_c = t_c
  /// (on k_t). Otherwise every closure with slip creates or destroys energy;
  /// so does Eq 5-6's scaled cohesion on a damaged closure (doc/model-notes.md).
  std::string thesis_law_energy_caveat(const CfmLawParameters &L)
  {
    if (L.mixed_mode_potential)
      return {};
    const double kt = L.normal_stiffness, ks = L.shear_stiffness, tc = L.tensile_strength;
    const bool   stiffness = L.orthotropic_tension || std::abs(ks - kt) <= 1e-6 * kt;
    const double matching  = L.orthotropic_tension ? std::sqrt(ks / kt) * tc : tc;
    if (!L.secant_closure)
      return "'Damaged closure = scaled cohesion' (Eq 5-6 with c_c(1-D)) creates energy "
             "at every closure of a damaged point (doc/model-notes.md); use 'Damaged "
             "closure = secant' or 'Mixed mode = potential', or damping.";
    if (stiffness && std::abs(L.cohesion - matching) <= 1e-6 * matching)
      return {};
    // Name what differs here, with the values.
    char here[160];
    if (L.orthotropic_tension)
      std::snprintf(here, sizeof here, "here c_c = %.4g MPa, sqrt(k_s/k_t) t_c = %.4g MPa",
                    L.cohesion * 1e-6, matching * 1e-6);
    else if (!stiffness)
      std::snprintf(here, sizeof here, "here k_s = %.3g k_t%s", ks / kt,
                    std::abs(L.cohesion - tc) <= 1e-6 * tc ? "" : " and c_c != t_c");
    else
      std::snprintf(here, sizeof here, "here k_s = k_t but c_c = %.4g MPa, t_c = %.4g MPa",
                    L.cohesion * 1e-6, tc * 1e-6);
    return std::string("With 'Mixed mode = thesis' an intact point shears on another curve "
                       "open than closed unless ") +
           (L.orthotropic_tension ? "c_c = sqrt(k_s/k_t) t_c" : "k_s = k_t and c_c = t_c") +
           " (" + here + "): closing at non-zero slip creates or destroys energy "
           "(doc/model-notes.md); use " +
           (L.orthotropic_tension ? std::string() :
                                    "'Open shear stiffness = k_s' (no switch of shear stiffness "
                                    "between open and closed: on an all-breakable pre-strained "
                                    "strip it cut the error 100-fold), ") +
           "'Mixed mode = potential' (Law = RI), or damping.";
  }
} // namespace cfm::laws
