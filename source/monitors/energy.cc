// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Monitor "energy": the energy balance (external work, stored and dissipated
// energies, the balance error) and the counts of damaged and broken interface
// points. The run's watchdog (dynamics::EnergyMonitor) judges the same numbers
// whether or not this monitor is listed.
#include <cfm/io/output.h>
#include <cfm/monitors/monitor.h>

namespace cfm::monitors
{
  namespace
  {
    class Energy : public Monitor
    {
    public:
      explicit Energy(const Setup &setup) : n_points(setup.model.total_points) {}

      std::vector<std::string> columns() const override
      {
        return {"external_work_J", "bulk_elastic_J", "interface_elastic_J", "kinetic_J",
                "interface_dissipated_J", "damping_dissipated_J", "energy_error", "damaged",
                "broken", "contact_elastic_J", "absorbed_J"};
      }

      void measure(const State &s, std::vector<double> &row) override
      {
        last = s.measurements;
        const auto &m = last;
        row.insert(row.end(), {m.external_work + m.initial_energy, m.bulk_elastic,
                               m.interface_elastic, m.kinetic, m.interface_dissipated,
                               m.damping_dissipated, m.energy_error, double(m.damaged),
                               double(m.broken), m.contact_elastic, m.absorbed});
      }

      void summarize(SummaryEntries &out) const override
      {
        const auto    &m = last;
        io::JsonObject energy;
        energy.add("external_work_J", m.external_work + m.initial_energy)
          .add("bulk_elastic_J", m.bulk_elastic)
          .add("interface_elastic_J", m.interface_elastic)
          .add("kinetic_J", m.kinetic)
          .add("contact_elastic_J", m.contact_elastic)
          .add("interface_dissipated_J", m.interface_dissipated)
          .add("damping_dissipated_J", m.damping_dissipated)
          .add("absorbed_J", m.absorbed);
        io::JsonObject interfaces;
        interfaces.add("total", (long long)n_points)
          .add("damaged", (long long)m.damaged)
          .add("broken", (long long)m.broken);
        out.emplace_back("energy", energy.str());
        out.emplace_back("interfaces", interfaces.str());
      }

      void checkpoint(io::StateArchive &a) override { dynamics::checkpoint_measurements(a, "last", last); }

    private:
      std::size_t            n_points;
      dynamics::Measurements last;
    };
  } // namespace
} // namespace cfm::monitors

CFM_REGISTER_MONITOR(energy,
                     {"energy",
                      "External work, bulk/interface/contact elastic, kinetic and dissipated "
                      "energies [J], the energy-balance error, damaged and broken points.",
                      true,
                      {},
                      [](const cfm::monitors::Setup &s) {
                        return std::make_unique<cfm::monitors::Energy>(s);
                      }})
