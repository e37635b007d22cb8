// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// `Law = elastic` (or `Unbreakable = true`): linear springs k_t, k_s that never
// damage (R1's interfaces; a glued joint).
#include <cfm/laws/law_kernel.h>

namespace cfm::laws
{
  namespace
  {
    struct ElasticLaw
    {
      using Parameters = CohesiveProperties;
      static constexpr bool rate_dependent = false;
      static constexpr unsigned        n_fields      = 0;
      static constexpr unsigned        common_fields = 0;
      static std::vector<HistoryField> fields() { return {}; }

      template <class P>
      static void respond(const Parameters &L, P &pt)
      {
        if (pt.common(pt.broken() == 0)) // intact: springs, on the vector path
          return pt.traction(L.normal_stiffness * pt.delta_n, L.shear_stiffness * pt.delta_s);
        // A pre-cracked point: its faces only push on each other (no friction: the
        // law has no sliding state), until contact takes the edge over.
        if constexpr (P::full)
          pt.traction(pt.delta_n < 0.0 ? L.normal_stiffness * pt.delta_n : 0.0, 0.0);
      }
      static double stored_energy(const Parameters &L, const double dn, const double ds,
                                  const PointHistory &h)
      {
        if (h.broken)
          return dn < 0.0 ? 0.5 * L.normal_stiffness * dn * dn : 0.0;
        return 0.5 * (L.normal_stiffness * dn * dn + L.shear_stiffness * ds * ds);
      }
      static double       damage(const Parameters &, const PointHistory &) { return 0.0; }
      static PointHistory initial(const Parameters &, const bool broken)
      {
        PointHistory h;
        h.broken = broken ? failed_in_tension : intact;
        return h;
      }
      static double max_stiffness(const Parameters &L)
      {
        return std::max(L.normal_stiffness, L.shear_stiffness);
      }
      static double             fracture_energy(const Parameters &) { return 0.0; }
      static bool               can_break(const Parameters &) { return false; }
      static std::string        energy_caveat(const Parameters &) { return {}; }
      static CohesiveProperties properties(const Parameters &L) { return L; }
    };

    std::shared_ptr<const Law> create(const LawInput &in)
    {
      if (!(in.properties.normal_stiffness > 0))
        in.fail("Normal stiffness [MPa/mm]", "must be > 0");
      if (!(in.properties.shear_stiffness > 0))
        in.fail("Shear stiffness [MPa/mm]", "must be > 0");
      return std::make_shared<LawOf<ElasticLaw>>("elastic", in.properties);
    }
  } // namespace
} // namespace cfm::laws

CFM_REGISTER_LAW(elastic,
                 {"elastic",
                  "linear springs k_t, k_s that never damage (R1; what 'Unbreakable = "
                  "true' selects)",
                  {},
                  cfm::laws::create,
                  false})
