// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// `Law = RI`: the rate-independent CFM law (thesis Ch. 5, spec §3; the point
// function is thesis_common_path + evaluate_general in cfm_law.h) and, with
// `Mixed mode = potential`, the mixed-mode potential (mixed_mode_potential.h,
// doc/model-notes.md), registered for the scene's Interface subsections.
#include <cfm/laws/cfm_law.h>
#include <cfm/laws/law_kernel.h>
#include <cfm/laws/mixed_mode_potential.h>

#include <stdexcept>

namespace cfm::laws
{
  namespace
  {
    InterfaceHistory unpack(const PointHistory &h)
    {
      InterfaceHistory x;
      x.max_opening      = h.field[max_opening_field];
      x.shear_traction   = h.field[shear_traction_field];
      x.previous_slip    = h.field[previous_slip_field];
      x.previous_opening = h.field[previous_opening_field];
      x.broken           = h.broken;
      return x;
    }

    /// What both laws share: the parameters, history, energy and the general
    /// step, which books the dissipation of the step: the tensile part as the
    /// change of the path-independent tensile_dissipated_energy (Eq 5-11 at
    /// failure), the shear and friction part as evaluate_general accumulates it.
    struct CfmLawBase
    {
      using Parameters = CfmLawParameters;
      static constexpr bool rate_dependent = false;

      template <class P>
      static void general_step(const Parameters &L, P &pt, const unsigned n_fields)
      {
        PointHistory h0;
        for (unsigned k = 0; k < n_fields; ++k)
          h0.field[k] = pt.get(k);
        h0.broken            = pt.broken();
        InterfaceHistory h   = unpack(h0);
        const double before  = tensile_dissipated_energy(L, h);
        const Traction t     = L.mixed_mode_potential && !h.broken ?
                                 evaluate_mixed_mode_potential(L, pt.delta_n, pt.delta_s, h) :
                                 evaluate_general(L, pt.delta_n, pt.delta_s, h);
        pt.dissipate(h.shear_dissipated + tensile_dissipated_energy(L, h) - before);
        pt.set(max_opening_field, h.max_opening);
        pt.set(shear_traction_field, h.shear_traction);
        pt.set(previous_slip_field, h.previous_slip);
        if (n_fields > previous_opening_field)
          pt.set(previous_opening_field, h.previous_opening);
        pt.fail(h.broken);
        pt.traction(t.normal, t.shear);
      }

      static double stored_energy(const Parameters &L, const double dn, const double ds,
                                  const PointHistory &h)
      {
        return laws::stored_energy(L, dn, ds, unpack(h));
      }
      static double damage(const Parameters &L, const PointHistory &h)
      {
        return laws::damage(L, unpack(h));
      }
      static PointHistory initial(const Parameters &L, const bool broken)
      {
        PointHistory h;
        if (broken)
          h.broken = failed_in_tension, h.field[max_opening_field] = L.ultimate_opening;
        return h;
      }
      static double max_stiffness(const Parameters &L) { return L.max_stiffness(); }
      static double fracture_energy(const Parameters &L) { return laws::fracture_energy(L); }
      static bool   can_break(const Parameters &) { return true; }
      static std::string energy_caveat(const Parameters &L)
      {
        return thesis_law_energy_caveat(L);
      }
      static CohesiveProperties properties(const Parameters &L)
      {
        return {L.normal_stiffness, L.shear_stiffness, L.tensile_strength,
                L.cohesion,         L.friction_angle,  L.ultimate_opening};
      }
    };

    std::vector<HistoryField> thesis_fields()
    {
      return {{"max_opening", "m", "delta_max: the largest effective opening in tension (Eq 5-5)"},
              {"shear_traction", "Pa", "the shear traction a closed point carries (Eq 5-6, 5-8)"},
              {"previous_slip", "m", "delta_s at the last step (friction's slip increment)"}};
    }

    struct ThesisLaw : CfmLawBase
    {
      static constexpr unsigned         n_fields      = 3;
      static constexpr unsigned         common_fields = 3; // thesis_common_path sets all
      static std::vector<HistoryField>  fields() { return thesis_fields(); }

      template <class P>
      static void respond(const Parameters &L, P &pt)
      {
        if (thesis_common_path(L, pt))
          return;
        if constexpr (P::full)
          general_step(L, pt, n_fields);
      }
    };

    struct PotentialLaw : CfmLawBase
    {
      static constexpr unsigned        n_fields      = 4;
      static constexpr unsigned        common_fields = 4; // potential_common_path sets all
      static std::vector<HistoryField> fields()
      {
        auto f = thesis_fields();
        f[0].meaning = "the pure-opening delta_max whose secant the point carries";
        f.push_back({"previous_opening", "m", "delta_n at the last step (the booking's trapezoid)"});
        return f;
      }

      template <class P>
      static void respond(const Parameters &L, P &pt)
      {
        if (potential_common_path(L, pt))
          return;
        if constexpr (P::full)
          general_step(L, pt, n_fields);
      }
    };

    std::shared_ptr<const Law> create(const LawInput &in)
    {
      const auto       &c = in.properties;
      CfmLawParameters  p{};
      p.normal_stiffness = c.normal_stiffness;
      p.shear_stiffness  = c.shear_stiffness;
      p.tensile_strength = c.tensile_strength;
      p.cohesion         = c.cohesion;
      p.friction_angle   = c.friction_angle;
      p.ultimate_opening = c.ultimate_opening;
      const std::string open = in.text("Open shear stiffness"),
                        closure = in.text("Damaged closure"), mode = in.text("Mixed mode");
      p.orthotropic_tension  = open == "k_s";
      p.secant_closure       = closure == "secant";
      p.mixed_mode_potential = mode == "potential";
      if (p.mixed_mode_potential && (open != "k_t" || closure != "secant"))
        in.fail("Mixed mode", "'Mixed mode = potential' has its own open shear and damaged "
                              "closure: remove 'Open shear stiffness' and 'Damaged closure' "
                              "(or use 'Mixed mode = thesis')");
      if (p.mixed_mode_potential && !(p.cohesion > 0))
        in.fail("Cohesion [MPa]", "must be > 0 with 'Mixed mode = potential'");
      try
        {
          p.finalize();
        }
      catch (const std::invalid_argument &x)
        {
          in.fail("", x.what());
        }
      if (p.mixed_mode_potential)
        return std::make_shared<LawOf<PotentialLaw>>("RI", p);
      return std::make_shared<LawOf<ThesisLaw>>("RI", p);
    }
  } // namespace
} // namespace cfm::laws

CFM_REGISTER_LAW(
  rate_independent,
  {"RI",
   "the rate-independent CFM law (thesis Ch. 5): exponential hardening, linear softening to "
   "delta_ut, residual friction; damage never heals",
   {{"Open shear stiffness", "k_t", "selection k_t|k_s",
     "Shear stiffness while the interface is open (delta_n >= 0). k_t: Eq 5-2/5-10 as "
     "printed (open shear strength t_c). k_s: weighted delta_eff, k_s the initial shear "
     "stiffness open and closed, open shear strength sqrt(k_s/k_t) t_c. Either way an intact "
     "point shears on another curve open than closed, and closing at non-zero slip creates "
     "or destroys energy, unless c_c = t_c and k_s = k_t (k_t) or c_c = sqrt(k_s/k_t) t_c "
     "(k_s); 'Mixed mode = potential' has no such jump (doc/model-notes.md)."},
    {"Damaged closure", "secant", "selection secant|scaled cohesion",
     "Shear of a partly damaged bond while closed. secant: on its tension secant, "
     "continuous and energy-consistent; scaled cohesion: Eq 5-6 with c_c(1-D), which "
     "creates energy at every closure (doc/model-notes.md)."},
    {"Mixed mode", "thesis", "selection thesis|potential",
     "How opening and sliding combine. thesis: Eq 5-2..5-10 as printed, with the two "
     "options above. potential: one normalised opening drives both modes from a "
     "potential; the pure-mode curves are the thesis's (Eq 5-3/5-5 in opening, same G_f; "
     "Eq 5-6 then friction in shear), and traction and energy are continuous for any "
     "k_s/k_t and c_c/t_c, so undamped runs with k_s != k_t conserve energy. Needs "
     "Cohesion > 0; the two options above must stay at their defaults "
     "(doc/model-notes.md)."}},
   cfm::laws::create})
