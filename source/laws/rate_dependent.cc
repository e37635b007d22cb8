// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// `Law = RD-P` and `Law = RD-F`: the rate-dependent CFM laws of thesis chapter 8
// (spec cfm-model.md §4, doc/model-notes.md "Rate-dependent laws").
//
// The opening speed of a point is its effective opening's change over the step,
// rate = (delta_eff^{n+1} - delta_eff^n)/dt (a closing or resting point: no rate
// effect), or, with `Opening rate relaxation time` tau > 0, that rate through a
// first-order lag (filtered_rate). The laws modify the thesis's tension law (Eq 5-3, 5-5):
//  - RD-P (Eq 8-13): t_c fixed; while the point softens along its envelope the
//    ultimate opening is delta'_ut = delta_ut M(rate; r_delta, eta) (Eq 8-11).
//  - RD-F (Eq 8-15, 8-16): while hardening, t'_c = t_c M(rate; r_t, xi) (Eq 8-12)
//    and delta'_ct = e t'_c/k_t; when delta_eff passes delta'_ct (loading) the
//    stress and opening at that instant, the peak (t'_c, delta'_ct), are recorded as
//    t_max and delta_cri; then sigma = t_max(1-D), D = (delta_max - delta_cri)/
//    (delta'_ut - delta_cri). (The peak, not the state at the end of the step that
//    passed it: so the law does not depend on the step, and is RI as rates -> 0.)
// Choices where the thesis is silent (doc/model-notes.md):
//  - D never decreases: it moves only while the point loads its envelope
//    (delta_eff > delta_max), as D = max(D, formula); inside the envelope the point
//    unloads and reloads on its secant with D fixed (thesis 5.1.1). A point fails
//    when the formula reaches 1, i.e. delta_eff >= delta'_ut; delta_max then holds
//    delta_fin.
//  - The multiplier is capped (rate_multiplier, the pole guard) and every capped
//    step is counted per point (field rate_cap_hits, summed in summary.json).
//  - Energy: RD-F's raised hardening curve is an overstress over the static one;
//    a point that unloads does so at rate < 0, i.e. on the static curve, so the
//    recoverable energy in hardening is the static curve's and the overstress's
//    work (trapezoid over the step) is dissipated. Entering softening books the
//    static curve's energy at delta_cri less the secant's, 1/2 t_max delta_cri
//    (negative above t'_c ~ 1.6 t_c: the law then creates energy). The envelope
//    part is the thesis law's booking (exact where the envelope is linear), so that
//    RD-P books what RI books as r_delta -> infinity.
//  - Closed intact points, compression-shear and broken points: the thesis's law
//    (Eq 5-6, 5-8) without a rate effect; a damaged point closed shears on its
//    tension secant (the RI law's 'Damaged closure = secant').
#include <cfm/laws/law_kernel.h>
#include <cfm/laws/rate_dependent.h>

#include <cmath>
#include <stdexcept>

namespace cfm::laws
{
  namespace
  {
    constexpr double euler = 2.718281828459045235360287;

    template <bool full>
    struct RateLaw
    {
      using Parameters = RateDependentParameters;
      static constexpr bool rate_dependent = true;
      static constexpr unsigned n_fields      = 9;
      /// RD-P's common path is the thesis law's plus the rate (fields 0..5); RD-F's
      /// sets every field and books the hardening overstress (full_common_path).
      static constexpr unsigned common_fields = full ? 9 : 6;
      static constexpr bool     common_dissipates = full;

      static std::vector<HistoryField> fields()
      {
        std::vector<HistoryField> f = {
          {"max_opening", "m", "delta_max, the largest delta_eff in tension; delta_fin once failed", "max"},
          {"shear_traction", "Pa", "the shear traction a closed point carries (Eq 5-6, 5-8)"},
          {"previous_slip", "m", "delta_s at the last step (friction's slip increment)"},
          {"previous_opening", "m", "delta_eff at the last step (-1: closed intact)"},
          {"damage", "1", "D of Eq 8-13/8-15, never decreasing", "max"},
          {"opening_rate", "m/s", "the last step's rate of delta_eff (Eq 8-11, 8-12)", "max"},
          {"strength", "Pa", "t'_c while hardening (Eq 8-12; RD-P: t_c), t_max once softening",
           "max"},
          {"softening_onset", "m", "delta_cri (0: still hardening)"},
          {"rate_cap_hits", "1", "steps whose rate multiplier was capped (the pole guard)", "sum"}};
        return f;
      }

      /// The static hardening curve's energy, Eq 5-3 from 0 to x [J/m^2].
      static double static_energy(const CfmLawParameters &b, const double x)
      {
        return shear_hardening_energy(b.normal_stiffness, x, b.critical_opening);
      }

      static bool softening(const Parameters &L, const PointHistory &h)
      {
        (void)L;
        return h.field[rd_softening_onset] > 0.0;
      }

      /// The thesis's law for what has no rate effect (broken; closed and intact),
      /// on its own history layout.
      static InterfaceHistory thesis_history(const PointHistory &h)
      {
        InterfaceHistory x;
        x.max_opening    = h.broken ? h.field[rd_max_opening] : 0.0; // intact closed: D = 0
        x.shear_traction = h.field[rd_shear_traction];
        x.previous_slip  = h.field[rd_previous_slip];
        x.broken         = h.broken;
        return x;
      }

      /// sigma / delta_eff of the tension law at delta_eff with history h (not broken).
      static double secant(const Parameters &L, const PointHistory &h, const double deff)
      {
        const auto &b = L.base;
        if (softening(L, h))
          return h.field[rd_strength] * (1.0 - h.field[rd_damage]) / h.field[rd_max_opening];
        const double c = full ? euler * h.field[rd_strength] / b.normal_stiffness :
                                b.critical_opening;
        return b.normal_stiffness * exp_vectorizable(-deff / c);
      }

      /// The rate the law responds to this step (filtered_rate): delta_eff's change
      /// since the last step, none if the point was closed then (prev < 0).
      static double opening_rate(const Parameters &L, const double deff, const double prev,
                                 const double rate_old, const double dt)
      {
        return filtered_rate(rate_old, prev >= 0.0 && dt > 0.0 ? (deff - prev) / dt : 0.0, dt,
                             L.rate_time);
      }

      /// RD-F's hardening traction above the static curve's at x for delta'_ct = cc.
      static double overstress(const CfmLawParameters &b, const double x, const double cc)
      {
        return b.normal_stiffness * x *
               (exp_vectorizable(-x / cc) - exp_vectorizable(-x / b.critical_opening));
      }

      /// RD-F's common path: an intact point still hardening that, open, does not
      /// pass its peak in this step (Eq 8-12, 8-16's hardening part and the
      /// overstress booked as general() books it) or, closed, stays within Eq 5-6's
      /// reversible shear hardening. The same expressions as general(), branch-free,
      /// so that the vector kernel runs them for a block of points (the bracket's
      /// pow is pow_vectorizable in both); false: the point needs general().
      template <class P>
      static bool full_common_path(const Parameters &L, P &pt)
      {
        const CfmLawParameters &b  = L.base;
        const double            dn = pt.delta_n, ds = pt.delta_s, kt = b.normal_stiffness;
        const bool              tension = dn >= 0.0;
        // Open: the tension law in delta_eff, its rate and its raised strength.
        const double deff     = std::sqrt(dn * dn + b.shear_weight * ds * ds);
        const double prev     = pt.get(rd_previous_opening);
        const double rate     = opening_rate(L, deff, prev, pt.get(rd_opening_rate), pt.dt);
        const double multiplier = rate_multiplier(rate, L.strength_reference, L.strength_exponent,
                                                  L.alpha, L.cap);
        const double strength = b.tensile_strength * multiplier;
        const double c        = euler * strength / kt;
        const double hm0      = pt.get(rd_max_opening);
        const double d_old    = prev >= 0.0 ? prev : deff;
        const double c_old    = euler * pt.get(rd_strength) / kt;
        const double booked =
          0.5 * (overstress(b, d_old, c_old) + overstress(b, deff, c)) * (deff - d_old);
        const double s = kt * exp_vectorizable(-deff / c);
        // Closed: Eq 5-6 up to delta_cs (as evaluate_general for an undamaged point).
        const double abs_ds    = std::fabs(ds);
        const double ts_closed = b.shear_stiffness * ds * exp_vectorizable(-abs_ds * b.inv_critical_slip);
        // One double per bound (law_kernel.h: GCC vectorises a select of those).
        const double past_peak = (deff > c) & (deff >= hm0) ? 1.0 : -1.0;
        const double excess    = std::max(tension ? past_peak : abs_ds - b.closed_limit,
                                          pt.get(rd_softening_onset) > 0.0 ? 1.0 : -1.0);
        if (!pt.common((pt.broken() == 0) & (excess <= 0.0)))
          return false;
        const double ts = tension ? s * b.shear_weight * ds : ts_closed;
        pt.traction(tension ? s * dn : kt * dn, ts);
        pt.set(rd_max_opening, tension & (deff > hm0) ? deff : hm0);
        pt.set(rd_shear_traction, tension ? 0.0 : ts);
        pt.set(rd_previous_slip, ds);
        pt.set(rd_previous_opening, tension ? deff : -1.0);
        pt.set(rd_damage, pt.get(rd_damage));
        pt.set(rd_opening_rate, tension ? rate : 0.0);
        pt.set(rd_strength, tension ? strength : pt.get(rd_strength));
        pt.set(rd_softening_onset, pt.get(rd_softening_onset));
        pt.set(rd_cap_hits, pt.get(rd_cap_hits) + (tension & (multiplier >= L.cap) ? 1.0 : 0.0));
        pt.dissipate(tension ? booked : 0.0);
        return true;
      }

      template <class P>
      static void respond(const Parameters &L, P &pt)
      {
        if constexpr (!full)
          {
            // RD-P hardens as RI does: the thesis's common path, plus the rate.
            if (thesis_common_path(L.base, pt))
              {
                const double dn = pt.delta_n, ds = pt.delta_s;
                const double deff    = std::sqrt(dn * dn + L.base.shear_weight * ds * ds);
                const double prev    = pt.get(rd_previous_opening);
                const double inv_dt  = pt.dt > 0.0 ? 1.0 / pt.dt : 0.0;
                const double open    = dn >= 0.0 ? 1.0 : 0.0;
                const double counted = prev >= 0.0 ? open * inv_dt : 0.0;
                pt.set(rd_previous_opening, dn >= 0.0 ? deff : -1.0);
                pt.set(rd_damage, 0.0);
                pt.set(rd_opening_rate, filtered_rate(pt.get(rd_opening_rate),
                                                      (deff - prev) * counted, pt.dt,
                                                      L.rate_time));
                return;
              }
          }
        else if (full_common_path(L, pt))
          return;
        if constexpr (P::full)
          general(L, pt);
      }

      template <class P>
      static void general(const Parameters &L, P &pt)
      {
        const CfmLawParameters &b  = L.base;
        const double            dn = pt.delta_n, ds = pt.delta_s, kt = b.normal_stiffness;
        PointHistory            h0;
        for (unsigned k = 0; k < n_fields; ++k)
          h0.field[k] = pt.get(k);
        h0.broken            = pt.broken();
        const bool was_soft  = softening(L, h0);
        if (h0.broken || (dn < 0.0 && !was_soft))
          {
            InterfaceHistory h = thesis_history(h0);
            const Traction   t = evaluate_general(b, dn, ds, h);
            pt.dissipate(h.shear_dissipated);
            pt.set(rd_shear_traction, h.shear_traction);
            pt.set(rd_previous_slip, h.previous_slip);
            pt.set(rd_previous_opening, -1.0);
            pt.set(rd_opening_rate, 0.0);
            if (h.broken && !h0.broken)
              pt.fail(h.broken), pt.set(rd_damage, 1.0);
            pt.traction(t.normal, t.shear);
            return;
          }

        // The tension law in delta_eff (open, or closed and damaged: shear on the
        // secant, delta_n's part elastic).
        const double open = dn > 0.0 ? dn : 0.0;
        const double deff = std::sqrt(open * open + b.shear_weight * ds * ds);
        const double prev = h0.field[rd_previous_opening];
        const double rate = opening_rate(L, deff, prev, h0.field[rd_opening_rate], pt.dt);
        const double d_old = prev >= 0.0 ? prev : deff; // where the step's booking starts
        const double hm0   = h0.field[rd_max_opening];
        double       hm = hm0, D = h0.field[rd_damage];
        double strength = h0.field[rd_strength], onset = h0.field[rd_softening_onset];
        bool   capped = false, soft = was_soft, failed = false, envelope = false;
        double booked = 0, env_x0 = 0, env_s0 = 0, env_e0 = 0; // where the envelope part starts
        if (!soft)
          {
            double c = b.critical_opening; // delta'_ct (RD-P: delta_ct)
            if constexpr (full)
              {
                const double m = rate_multiplier(rate, L.strength_reference,
                                                 L.strength_exponent, L.alpha, L.cap);
                capped   = m >= L.cap;
                strength = b.tensile_strength * m;
                c = euler * strength / kt;
              }
            const bool loading = deff >= hm0;
            const bool onsets  = deff > c && loading;
            if constexpr (full)
              {
                // The overstress over the static curve does work that unloading (at
                // rate < 0, on the static curve) does not return: dissipated, up to
                // the peak if the point passes it. Booked signed, as the scheme
                // integrates it: the first step of an unloading still carries the
                // raised traction and gives some back (clamping those steps at 0
                // overbooked 13 % of the energy in 80 us of the default scene, where
                // waves load and unload every point).
                const double c_old = euler * h0.field[rd_strength] / kt;
                const double x1    = onsets ? std::max(d_old, c) : deff;
                booked += 0.5 * (overstress(b, d_old, c_old) + overstress(b, x1, c)) * (x1 - d_old);
              }
            hm = std::max(hm0, deff);
            if (onsets)
              {
                // The envelope starts at the peak the point passed in this step, (delta'_ct,
                // t'_c): t_max and delta_cri of Eq 8-15, the stress and opening at the
                // instant softening begins (RD-P: t_c at delta_ct, Eq 8-13).
                soft = true, envelope = true;
                strength = full ? kt * c / euler : b.tensile_strength; // t'_c
                onset    = c;                                          // delta'_ct
                env_x0 = c, env_s0 = strength;
                env_e0 = static_energy(b, c); // what the point holds there (see above)
              }
          }
        else if (deff > hm0)
          {
            envelope = true; // along the secant to delta_max, then the envelope
            env_x0 = hm0, env_s0 = strength * (1.0 - D), env_e0 = 0.5 * env_s0 * hm0;
          }
        if (envelope)
          {
            const double m = rate_multiplier(rate, L.opening_reference, L.opening_exponent,
                                             L.alpha, L.cap);
            capped                = capped || m >= L.cap;
            const double ultimate = b.ultimate_opening * m;
            const double span  = ultimate - onset;
            const double D_new = span > 0.0 ? std::max(D, (deff - onset) / span) : 1.0;
            double       x1 = deff, s1 = 0;
            if (D_new >= 1.0)
              {
                failed = true, D = 1.0;
                x1     = std::min(std::max(ultimate, env_x0), deff);
              }
            else
              D = D_new, s1 = strength * (1.0 - D);
            hm = deff; // delta_fin if it failed
            booked += env_e0 + 0.5 * (env_s0 + s1) * (x1 - env_x0) - 0.5 * s1 * deff;
          }

        pt.set(rd_max_opening, hm);
        pt.set(rd_damage, D);
        pt.set(rd_previous_opening, deff);
        pt.set(rd_opening_rate, rate);
        pt.set(rd_cap_hits, h0.field[rd_cap_hits] + (capped ? 1.0 : 0.0));
        pt.set(rd_strength, strength);
        pt.set(rd_softening_onset, onset);
        pt.dissipate(booked);
        if (failed)
          {
            pt.fail(failed_in_tension);
            pt.set(rd_previous_slip, ds);
            pt.set(rd_shear_traction, 0.0);
            if (dn >= 0.0)
              return pt.traction(0.0, 0.0);
            // Closed: residual friction from this step on, from a spring that
            // carries nothing yet (as the RI law's secant closure).
            InterfaceHistory x;
            x.broken        = failed_in_tension;
            x.previous_slip = h0.field[rd_previous_slip];
            const Traction t = evaluate_general(b, dn, ds, x);
            pt.dissipate(x.shear_dissipated);
            pt.set(rd_shear_traction, x.shear_traction);
            return pt.traction(t.normal, t.shear);
          }
        double s;
        if (soft)
          s = strength * (1.0 - D) / hm;
        else
          s = kt * exp_vectorizable(-deff / (full ? euler * strength / kt : b.critical_opening));
        const double ts = s * b.shear_weight * ds;
        pt.set(rd_shear_traction, dn < 0.0 ? ts : 0.0);
        pt.set(rd_previous_slip, ds);
        pt.traction(dn < 0.0 ? kt * dn : s * dn, ts);
      }

      static Traction current_traction(const Parameters &L, const double dn, const double ds,
                                       const PointHistory &h)
      {
        if (h.broken || (dn < 0.0 && !softening(L, h)))
          {
            InterfaceHistory x = thesis_history(h);
            return evaluate_general(L.base, dn, ds, x);
          }
        const double open = dn > 0.0 ? dn : 0.0;
        const double deff = std::sqrt(open * open + L.base.shear_weight * ds * ds);
        const double s    = secant(L, h, deff);
        return {dn < 0.0 ? L.base.normal_stiffness * dn : s * dn, s * L.base.shear_weight * ds};
      }

      static double stored_energy(const Parameters &L, const double dn, const double ds,
                                  const PointHistory &h)
      {
        if (h.broken || (dn < 0.0 && !softening(L, h)))
          return laws::stored_energy(L.base, dn, ds, thesis_history(h));
        const double open = dn > 0.0 ? dn : 0.0;
        const double deff = std::sqrt(open * open + L.base.shear_weight * ds * ds);
        const double closed = dn < 0.0 ? 0.5 * L.base.normal_stiffness * dn * dn : 0.0;
        if (softening(L, h))
          return closed + 0.5 * secant(L, h, deff) * deff * deff;
        return closed + static_energy(L.base, deff); // what unloading gives back
      }
      static double damage(const Parameters &, const PointHistory &h)
      {
        return h.broken ? 1.0 : h.field[rd_damage];
      }
      static PointHistory initial(const Parameters &L, const bool broken)
      {
        PointHistory h;
        h.field[rd_previous_opening] = -1.0; // the first step measures no rate
        h.field[rd_strength]         = L.base.tensile_strength;
        if (broken)
          h.broken = failed_in_tension, h.field[rd_damage] = 1.0,
          h.field[rd_max_opening] = L.base.ultimate_opening,
          h.field[rd_softening_onset] = L.base.critical_opening;
        return h;
      }
      /// The hardening curve's tangent is at most k_t for any t'_c (its largest
      /// slope is at delta = 0), the secants at most t_max/delta_cri <= k_t: the
      /// static law's bound holds whatever the rate raises.
      static double max_stiffness(const Parameters &L) { return L.base.max_stiffness(); }
      static double fracture_energy(const Parameters &L) { return laws::fracture_energy(L.base); }
      static double rate_time(const Parameters &L) { return L.rate_time; }
      static void   set_rate_time(Parameters &L, const double tau) { L.rate_time = tau; }
      static bool   can_break(const Parameters &) { return true; }
      static std::string energy_caveat(const Parameters &L)
      {
        return thesis_law_energy_caveat(L.base);
      }
      static CohesiveProperties properties(const Parameters &L)
      {
        const auto &b = L.base;
        return {b.normal_stiffness, b.shear_stiffness, b.tensile_strength,
                b.cohesion,         b.friction_angle,  b.ultimate_opening};
      }
    };

    template <bool full>
    std::shared_ptr<const Law> create(const LawInput &in)
    {
      RateDependentParameters p;
      const auto             &c = in.properties;
      p.base                    = CfmLawParameters{};
      p.base.normal_stiffness   = c.normal_stiffness;
      p.base.shear_stiffness    = c.shear_stiffness;
      p.base.tensile_strength   = c.tensile_strength;
      p.base.cohesion           = c.cohesion;
      p.base.friction_angle     = c.friction_angle;
      p.base.ultimate_opening   = c.ultimate_opening;
      p.base.orthotropic_tension = in.text("Open shear stiffness") == "k_s";
      try
        {
          p.base.finalize();
        }
      catch (const std::invalid_argument &x)
        {
          in.fail("", x.what());
        }
      p.full_rate_dependence = full;
      p.opening_reference    = in.number("Opening rate reference r_delta [m/s]");
      p.opening_exponent     = in.number("Opening rate exponent eta");
      p.alpha                = in.number("Limiting speed ratio alpha");
      p.cap                  = in.number("Rate multiplier cap");
      if (in.text("Opening rate relaxation time [s]") == "auto")
        p.rate_time = -1; // the run chooses it (rate_step_check.h)
      else
        {
          try
            {
              p.rate_time = in.number("Opening rate relaxation time [s]");
            }
          catch (const std::invalid_argument &)
            {
              p.rate_time = std::nan(""); // not a number: refused below, with the choices
            }
          if (!(p.rate_time >= 0))
            in.fail("Opening rate relaxation time [s]",
                    "must be 'auto' or a time >= 0 [s] (0: the step's own rate)");
        }
      if (!(p.opening_reference > 0))
        in.fail("Opening rate reference r_delta [m/s]", "must be > 0");
      if (!(p.opening_exponent > 0))
        in.fail("Opening rate exponent eta", "must be > 0");
      if (!(p.alpha >= 0 && p.alpha <= 1))
        in.fail("Limiting speed ratio alpha", "must be in [0, 1] (v_L/c_R; PMMA 0.75)");
      if (!(p.cap > 1))
        in.fail("Rate multiplier cap", "must be > 1");
      if (full)
        {
          p.strength_reference = in.number("Strength rate reference r_t [m/s]");
          p.strength_exponent  = in.number("Strength rate exponent xi");
          if (!(p.strength_reference > 0))
            in.fail("Strength rate reference r_t [m/s]", "must be > 0");
          if (!(p.strength_exponent > 0))
            in.fail("Strength rate exponent xi", "must be > 0");
        }
      return std::make_shared<LawOf<RateLaw<full>>>(full ? "RD-F" : "RD-P", p);
    }

    LawEntry open_shear_entry()
    {
      return {"Open shear stiffness", "k_t", "selection k_t|k_s",
              "Shear stiffness while the interface is open (delta_n >= 0), as for Law = RI."};
    }

    std::vector<LawEntry> opening_entries()
    {
      return {
        open_shear_entry(),
        {"Opening rate reference r_delta [m/s]", "9", "double > 0",
         "r_delta of Eq 8-11: delta'_ut = delta_ut [1 + (rate/(r_delta - (1-alpha) rate))^eta]. "
         "The default is the thesis's RD-P4/RD-F1 value for PMMA (Tables 8-2, 8-3)."},
        {"Opening rate exponent eta", "1.5", "double > 0", "eta of Eq 8-11 (PMMA: 1.5)."},
        {"Limiting speed ratio alpha", "0.75", "double >= 0",
         "alpha = v_L/c_R of Eq 8-11/8-12, the measured limiting crack speed over the Rayleigh "
         "speed (PMMA 0.75). The bracket has a pole at rate = r/(1-alpha)."},
        {"Rate multiplier cap", "100", "double > 0",
         "The largest value either multiplier may take (near and past the pole the formula "
         "has no meaning); capped steps are counted per point (rate_cap_hits, in "
         "summary.json)."},
        {"Opening rate relaxation time [s]", "auto", "auto|double >= 0",
         "tau > 0: the laws respond to the step's rate (delta_eff^{n+1} - delta_eff^n)/dt seen "
         "through a first-order lag, tau r' + r = step rate (a response time of the rate "
         "effect; a constant rate is kept, a transient shorter than tau is smoothed). 0: to "
         "each step's own rate, Eq 8-3 as the thesis writes it; an explicit step integrates "
         "that only far below the stable bound (the rate acts as a dashpot). auto: the "
         "smallest tau (in steps of 2) at which the run's step gives the law's converged "
         "response, measured before the run (printed, and in summary.json). Every run checks "
         "its tau so and warns with the numbers if the step cannot integrate it. "
         "doc/model-notes.md \"Which opening rate\"."}};
    }
  } // namespace
} // namespace cfm::laws

CFM_REGISTER_LAW(rate_dependent_partial,
                 {"RD-P",
                  "the partial rate-dependent CFM law (thesis 8.4.2): t_c fixed, the ultimate "
                  "opening grows with the opening speed (Eq 8-11, 8-13)",
                  cfm::laws::opening_entries(), cfm::laws::create<false>})

CFM_REGISTER_LAW(
  rate_dependent_full,
  {"RD-F",
   "the full rate-dependent CFM law (thesis 8.4.3): tensile strength (Eq 8-12) and ultimate "
   "opening (Eq 8-11) grow with the opening speed, Eq 8-15, 8-16",
   [] {
     auto e = cfm::laws::opening_entries();
     e.push_back({"Strength rate reference r_t [m/s]", "2", "double > 0",
                  "r_t of Eq 8-12: t'_c = t_c [1 + (rate/(r_t - (1-alpha) rate))^xi] while the "
                  "point hardens. Default: the thesis's RD-F1 for PMMA (Table 8-3)."});
     e.push_back({"Strength rate exponent xi", "0.2", "double > 0", "xi of Eq 8-12 (RD-F1: 0.2)."});
     return e;
   }(),
   cfm::laws::create<true>})
