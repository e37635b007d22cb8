// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Monitor "quasi-static": how far a quasi-static run is from equilibrium, per
// measurement -- the kinetic energy and local damping's work over the external work
// (what the run's guard judges), the unbalanced-force ratio (what ends a
// relaxation under staged loading) and the loading clock the loads follow
// (doc/quasi-static.md). The run's summary.json "quasi_static" entry is written
// whether or not this monitor is listed.
#include <cfm/monitors/monitor.h>

namespace cfm::monitors
{
  namespace
  {
    class QuasiStatic : public Monitor
    {
    public:
      explicit QuasiStatic(const Setup &) {}

      std::vector<std::string> columns() const override
      {
        return {"kinetic_to_external_work", "damping_to_external_work", "unbalanced_force_ratio",
                "loading_time_s"};
      }

      void measure(const State &s, std::vector<double> &row) override
      {
        const auto  &m    = s.measurements;
        const double work = m.external_work + m.initial_energy;
        row.insert(row.end(), {work > 0 ? m.kinetic / work : 0.0,
                               work > 0 ? m.damping_dissipated / work : 0.0,
                               m.unbalanced_force_ratio, m.loading_time});
      }

      void checkpoint(io::StateArchive &) override {} // no state: every row is the sample's

    };
  } // namespace
} // namespace cfm::monitors

CFM_REGISTER_MONITOR(quasi_static,
                     {"quasi-static",
                      "Kinetic energy and damping work over external work, the "
                      "unbalanced-force ratio (rms "
                      "unbalanced nodal force over rms cell nodal force) and the loading "
                      "clock of staged loading.",
                      false,
                      {},
                      [](const cfm::monitors::Setup &s) {
                        return std::make_unique<cfm::monitors::QuasiStatic>(s);
                      }})
