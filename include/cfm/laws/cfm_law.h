// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The rate-independent CFM cohesive law (thesis Ch. 5, spec cfm-model.md §3).
#pragma once

#include <cfm/laws/law.h>
#include <cfm/laws/vector_exp.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace cfm::laws
{
  /// Parameters of one interface material, SI units (Pa/m, Pa, rad, m).
  /// Constructed from its parameters alone; derived constants are computed once.
  struct CfmLawParameters
  {
    double normal_stiffness;     ///< k_t [Pa/m]
    double shear_stiffness;      ///< k_s [Pa/m]
    double tensile_strength;     ///< t_c [Pa]
    double cohesion;             ///< c_c [Pa]
    double friction_angle;       ///< phi_c [rad]
    double ultimate_opening;     ///< delta_ut [m]
    bool   unbreakable = false;  ///< an interface that never damages (R1)
    /// How a point with partial tensile damage (delta_ct < delta_max < delta_ut)
    /// carries shear while closed (delta_n < 0). true (default): on the tension
    /// law's secant at delta_eff = |delta_s|, so that traction and stored energy
    /// are continuous at delta_n = 0 (doc/model-notes.md); false: the spec's
    /// Eq 5-6 curve with cohesion c_c(1-D), which creates energy on every closure.
    bool   secant_closure = true;
    /// Shear stiffness of the open (tension) branch. false (default, the thesis):
    /// Eq 5-2/5-10 as printed, shear on k_t with strength t_c when open. true:
    /// k_s, via the weighted effective opening delta_eff = sqrt(delta_n^2 +
    /// (k_s/k_t) delta_s^2) and T_s = (k_s/k_t) sigma delta_s/delta_eff, so that
    /// k_s is the initial shear stiffness on both sides of delta_n = 0 and closure
    /// creates no energy; the open shear strength becomes sqrt(k_s/k_t) t_c.
    /// Pure opening and k_s = k_t are the same in both (doc/model-notes.md).
    bool   orthotropic_tension = false;
    /// The mixed-mode potential (`Mixed mode = potential`, doc/model-notes.md):
    /// one normalised opening lambda = sqrt((<delta_n>/delta_ct)^2 + (delta_s/delta_cs)^2)
    /// drives both modes, the elastic range derives from a potential, and traction
    /// and stored energy are continuous at delta_n = 0 and at the onset of damage
    /// for any k_s/k_t and c_c/t_c. Pure opening is Eq 5-3/5-5 (same G_f), closed
    /// or pure shear is Eq 5-6 then residual friction (Eq 5-8), as the thesis.
    /// The two options above do not apply to it. Needs c_c > 0.
    bool   mixed_mode_potential = false;

    // Derived, filled by finalize().
    double critical_opening     = 0; ///< delta_ct = e t_c / k_t       (Eq 5-4)
    double critical_slip        = 0; ///< delta_cs = e c_c / k_s       (Eq 5-7)
    double inv_critical_opening = 0;
    double inv_softening_length = 0; ///< 1 / (delta_ut - delta_ct)
    double friction_coefficient = 0; ///< tan(phi_c)
    double shear_weight         = 1; ///< k_s/k_t if orthotropic_tension, else 1
    double inv_critical_slip    = 0; ///< 1 / delta_cs (0 without cohesion)
    double stiffness_bound      = 0; ///< see max_stiffness()
    /// The common path's bounds (doubles: GCC does not vectorise a kernel that
    /// reads a bool member): delta_max and delta_eff at most common_limit =
    /// delta_ct in tension, |delta_s| at most closed_limit = delta_cs closed (-1:
    /// no closed common path, without cohesion a closed point fails at once).
    double common_limit         = -1;
    double closed_limit         = -1;

    /// Computes the derived constants and throws std::invalid_argument with a
    /// message naming the offending quantity if the set is inconsistent.
    void finalize();

    /// The largest tangent stiffness the law can show in any state [Pa/m], used by
    /// the stable time step bound. For the thesis's law every branch has a secant
    /// and tangent bounded by k_t (tension, compression normal) or k_s
    /// (compression shear). The mixed-mode potential couples the modes: where
    /// k_t delta_ct^2 and k_s delta_cs^2 differ much, opening lowers the shear
    /// energy fast and the normal tangent exceeds k_t (1.2 k_t for Augig
    /// granite's k_s = 0.1 k_t, c_c = 3.1 t_c); finalize() finds it by a scan.
    double max_stiffness() const { return stiffness_bound; }
  };

  /// delta_ut from the fracture energy by Eq 5-11 (with the erratum delta_ca = delta_ct):
  /// G_f = t_c delta_ct (e-2) + t_c (delta_ut - delta_ct)/2.
  double ultimate_opening_from_fracture_energy(double fracture_energy,
                                               double tensile_strength,
                                               double normal_stiffness);

  /// Eq 5-11: the energy dissipated per unit area by a full pure opening.
  double fracture_energy(const CfmLawParameters &p);

  /// Where the thesis's law and the mixed-mode potential keep their history in a
  /// PointHistory (previous_opening: the potential only).
  enum CfmHistoryField : unsigned
  {
    max_opening_field      = 0,
    shear_traction_field   = 1,
    previous_slip_field    = 2,
    previous_opening_field = 3,
  };

  /// History of one interface point for the thesis's law as the tests and the
  /// scalar code use it: a plain struct owned by the caller.
  struct InterfaceHistory
  {
    double max_opening      = 0; ///< delta_max: largest delta_eff in tension so far
    double shear_traction   = 0; ///< T_s carried by residual friction (Eq 5-8)
    double previous_slip    = 0; ///< delta_s of the previous evaluation
    /// Energy/area dissipated in compression-shear [J/m^2]; under the mixed-mode
    /// potential, in every mode (its damage depends on the path's mixity).
    double shear_dissipated = 0;
    double previous_opening = 0; ///< delta_n of the previous evaluation (potential only)
    unsigned char broken    = 0; ///< 1: failed in tension (D=1), 2: failed in shear
  };

  /// Integral of the Eq 5-6 hardening curve k x exp(-x/x_c) from 0 to x [J/m^2]
  /// (also the tension hardening curve with k_t, delta_ct).
  inline double shear_hardening_energy(const double k, const double x, const double x_c)
  {
    if (x_c <= 0.0)
      return 0.0;
    const double r = x / x_c;
    return k * x_c * x_c * (1.0 - (1.0 + r) * std::exp(-r));
  }

  /// Damage of Eq 5-5 for a given history, in [0,1].
  inline double damage(const CfmLawParameters &p, const InterfaceHistory &h)
  {
    if (h.broken)
      return 1.0;
    if (h.max_opening <= p.critical_opening)
      return 0.0;
    const double d = (h.max_opening - p.critical_opening) * p.inv_softening_length;
    return d < 1.0 ? d : 1.0;
  }

  /// Eq 5-3 in delta_eff (Eq 5-2, weighted by k_s/k_t, see orthotropic_tension)
  /// with the traction of Eq 5-9, 5-10: T = sigma/delta_eff (delta_n, w delta_s).
  inline Traction tension_branch(const CfmLawParameters &p,
                                 const double            delta_n,
                                 const double            delta_s,
                                 InterfaceHistory       &h)
  {
    if (h.broken)
      return Traction{0.0, 0.0};
    const double w         = p.shear_weight;
    const double delta_eff = std::sqrt(delta_n * delta_n + w * delta_s * delta_s);
    if (delta_eff > h.max_opening)
      h.max_opening = delta_eff;
    double secant; // sigma / delta_eff
    if (h.max_opening <= p.critical_opening)
      secant = p.normal_stiffness * exp_vectorizable(-delta_eff * p.inv_critical_opening);
    else
      {
        const double d = (h.max_opening - p.critical_opening) * p.inv_softening_length;
        if (d >= 1.0)
          {
            h.broken      = 1;
            h.max_opening = p.ultimate_opening;
            return Traction{0.0, 0.0};
          }
        // On the envelope (delta_eff = delta_max) this is t_c(1-D)/delta_eff;
        // inside it is the secant unload/reload stiffness k_red (Fig 5-1a).
        secant = p.tensile_strength * (1.0 - d) / h.max_opening;
      }
    return Traction{secant * delta_n, secant * w * delta_s};
  }

  /// The mixed-mode potential's law for a point that is not broken (the broken
  /// point's penalty and friction are the thesis's, in evaluate()).
  /// source/laws/mixed_mode_potential.cc.
  Traction evaluate_mixed_mode_potential(const CfmLawParameters &p,
                                         double                  delta_n,
                                         double                  delta_s,
                                         InterfaceHistory       &h);

  /// Its stored energy per unit area for a point that is not broken [J/m^2].
  double mixed_mode_stored_energy(const CfmLawParameters &p,
                                  double                  delta_n,
                                  double                  delta_s,
                                  const InterfaceHistory &h);

  /// Its largest tangent stiffness over the reversible range [Pa/m] (a scan).
  double mixed_mode_stiffness_bound(const CfmLawParameters &p);

  /// The thesis law's common path (spec §3): an intact point that has never
  /// passed delta_ct, hardening in tension (Eq 5-3, traction along the jump, Eq
  /// 5-9, 5-10) or, closed, the penalty k_t delta_n and the shear hardening of Eq
  /// 5-6 up to delta_cs. Reversible: nothing is dissipated. Branch-free, so that
  /// the vector kernel (law_kernel.h) runs it for a block of points; false: the
  /// point needs the general law (evaluate_general).
  template <class P>
  inline bool thesis_common_path(const CfmLawParameters &L, P &pt)
  {
    const double dn = pt.delta_n, ds = pt.delta_s;
    const double w = L.shear_weight, kt = L.normal_stiffness;
    const double deff    = std::sqrt(dn * dn + w * ds * ds);
    const double abs_ds  = std::fabs(ds);
    const bool   tension = dn >= 0.0;
    const double e       = exp_vectorizable(tension ? -deff * L.inv_critical_opening :
                                                      -abs_ds * L.inv_critical_slip);
    const double hm      = pt.get(max_opening_field);
    // One comparison of a double (the larger excess over the bounds): GCC does not
    // vectorise the select of two comparisons it makes of the plainer form.
    const double excess  = std::max(tension ? deff - L.common_limit : abs_ds - L.closed_limit,
                                    hm - L.common_limit);
    const bool   ok      = (pt.broken() == 0) & (excess <= 0.0);
    if (!pt.common(ok))
      return false;
    const double ts = tension ? kt * e * w * ds : L.shear_stiffness * ds * e;
    pt.traction(tension ? kt * e * dn : kt * dn, ts);
    pt.set(max_opening_field, tension & (deff > hm) ? deff : hm);
    pt.set(shear_traction_field, tension ? 0.0 : ts);
    pt.set(previous_slip_field, ds);
    return true;
  }

  /// The thesis's law for a point off the common path (damaged, broken, past
  /// delta_ct or delta_cs), advancing the history; also correct on the common
  /// path. Branches (spec §3):
  ///  tension (delta_n >= 0): exponential hardening up to delta_ct (reversible),
  ///    linear softening of the envelope (Eq 5-3, 5-5), secant unload/reload,
  ///    failure at delta_ut; traction along the jump (Eq 5-9, 5-10).
  ///  compression (delta_n < 0): normal penalty k_t delta_n; shear exponential
  ///    hardening with cohesion c_c(1-D) up to delta_cs (Eq 5-6), then residual
  ///    Coulomb friction by elastic-slip return mapping (Eq 5-8).
  /// Choices where the thesis is silent: a point that has failed in either mode is
  /// broken for good (no tension, only penalty + friction); partial tensile damage
  /// scales the cohesion by (1-D).
  inline Traction evaluate_general(const CfmLawParameters &p,
                                   const double            delta_n,
                                   const double            delta_s,
                                   InterfaceHistory       &h)
  {
    Traction t;
    if (delta_n >= 0.0)
      {
        // The faces separate: a broken point's friction spring lets go of its
        // traction, and what it stored is dissipated (the pressure that held it is
        // gone). Booked as the trapezoidal work of this step less the change of the
        // stored energy, as for sliding below, so that the books match what the
        // explicit scheme integrates.
        // A step that reverses the slip across the whole spring would book a negative
        // amount: the scheme created that energy, and the books keep showing it as
        // an error rather than as negative dissipation.
        if (h.broken && h.shear_traction != 0.0)
          h.shear_dissipated +=
            std::max(0.0, 0.5 * h.shear_traction * (delta_s - h.previous_slip) +
                            0.5 * h.shear_traction * h.shear_traction / p.shear_stiffness);
        h.shear_traction = 0.0; // friction memory is lost once the faces separate
        h.previous_slip  = delta_s;
        return tension_branch(p, delta_n, delta_s, h);
      }

    // Compression: the normal penalty is always elastic (Eq 5-9).
    t.normal = p.normal_stiffness * delta_n;
    const double slip_increment = delta_s - h.previous_slip;
    const double abs_slip       = std::abs(delta_s);

    if (!h.broken && p.secant_closure && h.max_opening > p.critical_opening)
      {
        // A damaged bond, closed: shear on its tension secant (delta_n = 0 in
        // Eq 5-3), continuous with the open state; it may soften further to failure.
        t.shear          = tension_branch(p, 0.0, delta_s, h).shear;
        h.shear_traction = h.broken ? 0.0 : t.shear;
        h.previous_slip  = delta_s;
        if (!h.broken)
          return t;
      }
    if (!h.broken)
      {
        const double d        = damage(p, h);
        const double cohesion = p.cohesion * (1.0 - d);
        const double delta_cs = p.critical_slip * (1.0 - d);
        if (cohesion > 0.0 && abs_slip <= delta_cs)
          {
            // Eq 5-6: reversible exponential hardening up to c_c at delta_cs.
            t.shear = p.shear_stiffness * delta_s * exp_vectorizable(-abs_slip / delta_cs);
            h.shear_traction = t.shear;
            h.previous_slip  = delta_s;
            return t;
          }
        // First time past delta_cs: the bond is gone, residual friction from now on.
        // The bond's stored energy, less what a friction spring carrying the same
        // traction stores, is released here.
        h.shear_dissipated +=
          shear_hardening_energy(p.shear_stiffness, std::abs(h.previous_slip), delta_cs) -
          0.5 * h.shear_traction * h.shear_traction / p.shear_stiffness;
        h.broken = 2;
      }

    // Residual Coulomb friction, elastic predictor / slip corrector (Eq 5-8).
    const double limit = -t.normal * p.friction_coefficient;
    const double trial = h.shear_traction + p.shear_stiffness * slip_increment;
    const double shear = std::abs(trial) > limit ? (trial > 0 ? limit : -limit) : trial;
    if (shear != trial)
      {
        // Sliding at the limit. Dissipated in the step: the trapezoidal work of the
        // traction over the slip increment less the change of the spring's energy,
        // (T_old + T)/2 (Delta delta_s - (T - T_old)/k_s), i.e. the mean traction
        // times the plastic slip. The explicit scheme integrates the work of every
        // force by this trapezoid (up to end terms), so the books close exactly; the
        // old booking limit x plastic slip was off by (T - T_old)/2 x plastic slip
        // per step whenever the pressure changed (doc/model-notes.md). Sticking
        // dissipates nothing.
        // (Negative only when one step reverses the traction through the whole
        // elastic range: not booked, as above.)
        const double t_old = h.shear_traction;
        h.shear_dissipated += std::max(
          0.0, 0.5 * (t_old + shear) * (slip_increment - (shear - t_old) / p.shear_stiffness));
      }
    h.shear_traction = shear;
    h.previous_slip  = delta_s;
    t.shear          = shear;
    return t;
  }

  /// The whole law for the tests and tools: a point of an unbreakable interface
  /// (linear springs), the mixed-mode potential's if it is one, else the common
  /// path where it holds and the general law elsewhere -- what the solver runs.
  /// Tensile dissipation is left to tensile_dissipated_energy(), the rest is
  /// accumulated in h.shear_dissipated.
  Traction evaluate(const CfmLawParameters &p, double delta_n, double delta_s,
                    InterfaceHistory &h);

  /// Energy per unit area stored (recoverable) in the interface point [J/m^2].
  double stored_energy(const CfmLawParameters &p,
                       double                  delta_n,
                       double                  delta_s,
                       const InterfaceHistory &h);

  /// Non-empty: why the thesis's law as configured creates or destroys energy in
  /// an undamped run (open and closed shear curves that differ at delta_n = 0,
  /// Eq 5-6's scaled cohesion); empty for the mixed-mode potential.
  std::string thesis_law_energy_caveat(const CfmLawParameters &p);

  /// Energy per unit area dissipated in tension so far: work along the envelope up
  /// to delta_max minus the energy the secant unloading gives back. A function of
  /// delta_max alone (path independent), equal to G_f at delta_ut (Eq 5-11).
  double tensile_dissipated_energy(const CfmLawParameters &p, const InterfaceHistory &h);

} // namespace cfm::laws
