// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The rate-dependent CFM laws of thesis chapter 8 (spec cfm-model.md §4):
// `Law = RD-P` (the ultimate opening grows with the opening speed, Eq 8-11, 8-13)
// and `Law = RD-F` (the tensile strength too, Eq 8-12, 8-15, 8-16). Their point
// function is in source/laws/rate_dependent.cc; this header gives what the tests
// and tools check them by.
#pragma once

#include <cfm/laws/cfm_law.h>
#include <cfm/laws/vector_exp.h>

namespace cfm::laws
{
  /// One material's constants. base is the rate-independent law the rates modify
  /// (thesis mixed mode, secant damaged closure; finalize()d).
  struct RateDependentParameters
  {
    CfmLawParameters base;
    bool   full_rate_dependence = false; ///< RD-F (else RD-P)
    double opening_reference    = 0;     ///< r_delta [m/s]     (Eq 8-11)
    double opening_exponent     = 1;     ///< eta
    double strength_reference   = 0;     ///< r_t [m/s]         (Eq 8-12, RD-F)
    double strength_exponent    = 1;     ///< xi
    double alpha                = 0.75;  ///< v_L / c_R
    double cap                  = 100;   ///< the largest multiplier (the pole guard)
    double rate_time            = 0;     ///< the rate's relaxation time [s] (0: the step's)
  };

  /// The opening rate a law responds to: the step's own rate (Eq 8-3 taken
  /// literally, rate_time = 0), or that rate seen through a first-order lag of
  /// time constant rate_time, tau r' + r = rate of the step, integrated backward
  /// (unconditionally stable, exact at both ends: tau -> 0 gives the step's rate,
  /// a constant rate is kept exactly). doc/model-notes.md "Which opening rate".
  inline double filtered_rate(const double previous, const double step_rate, const double dt,
                              const double rate_time)
  {
    return rate_time > 0.0 ? (rate_time * previous + dt * step_rate) / (rate_time + dt) :
                             step_rate;
  }

  /// The bracket of Eq 8-11 / 8-12: 1 + (rate/(reference - (1 - alpha) rate))^exponent
  /// for an opening rate > 0, 1 for a closing or resting point (spec §4). At and
  /// above the pole rate = reference/(1 - alpha) the formula has no meaning, and
  /// near it the multiplier grows without bound: the result is limited to cap (> 1),
  /// so that the result equals cap exactly where the limit acted (the law counts
  /// those steps per point). Branch-free, with pow_vectorizable, so that the vector
  /// kernel and the scalar law run the same expression.
  inline double rate_multiplier(const double rate, const double reference,
                                const double exponent, const double alpha, const double cap)
  {
    const double denominator = reference - (1.0 - alpha) * rate;
    const double raw =
      denominator > 0.0 ? 1.0 + pow_vectorizable(rate / denominator, exponent) : cap;
    return rate > 0.0 ? (raw < cap ? raw : cap) : 1.0;
  }

  /// Where RD-P and RD-F keep their history (the same layout: RD-P's strength and
  /// onset are t_c and delta_ct once it softens).
  enum RateDependentField : unsigned
  {
    rd_max_opening      = 0, ///< delta_max; at failure delta_fin
    rd_shear_traction   = 1, ///< as the thesis law's (Eq 5-6, 5-8)
    rd_previous_slip    = 2,
    rd_previous_opening = 3, ///< delta_eff of the last step (-1: it was closed intact)
    rd_damage           = 4, ///< D, never decreasing (Eq 8-13, 8-15)
    rd_opening_rate     = 5, ///< the rate the law used last step (filtered_rate) [m/s]
    rd_strength         = 6, ///< t'_c while hardening (RD-P: t_c), t_max once softening
    rd_softening_onset  = 7, ///< delta_cri (0: still hardening)
    rd_cap_hits         = 8, ///< steps the multiplier was capped
  };
} // namespace cfm::laws
