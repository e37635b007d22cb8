// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Monitor "failure modes": how many interface points have failed in tension and
// how many in shear since the start (pre-cracked points excluded), the counts a
// laboratory test's crack pattern is described by (thesis chapters 6, 7).
#include <cfm/io/output.h>
#include <cfm/monitors/monitor.h>

namespace cfm::monitors
{
  namespace
  {
    class FailureModes : public Monitor
    {
    public:
      explicit FailureModes(const Setup &) {}

      std::vector<std::string> columns() const override
      {
        return {"failed_in_tension", "failed_in_shear"};
      }

      void measure(const State &s, std::vector<double> &row) override
      {
        const auto &m = s.measurements;
        if (!started)
          initial_tension = m.broken_in_tension, initial_shear = m.broken_in_shear, started = true;
        tension = m.broken_in_tension - initial_tension;
        shear   = m.broken_in_shear - initial_shear;
        row.insert(row.end(), {double(tension), double(shear)});
      }

      void summarize(SummaryEntries &out) const override
      {
        io::JsonObject o;
        o.add("failed_in_tension", (long long)tension)
          .add("failed_in_shear", (long long)shear)
          .add("broken_at_start", (long long)(initial_tension + initial_shear));
        out.emplace_back("failure_modes", o.str());
      }

      void checkpoint(io::StateArchive &a) override
      {
        a.value("started", started);
        a.value("initial_tension", initial_tension);
        a.value("initial_shear", initial_shear);
        a.value("tension", tension);
        a.value("shear", shear);
      }

    private:
      bool        started = false;
      std::size_t initial_tension = 0, initial_shear = 0, tension = 0, shear = 0;
    };
  } // namespace
} // namespace cfm::monitors

CFM_REGISTER_MONITOR(failure_modes,
                     {"failure modes",
                      "Interface points failed in tension and in shear since the start "
                      "(pre-cracked ones excluded).",
                      false,
                      {},
                      [](const cfm::monitors::Setup &s) {
                        return std::make_unique<cfm::monitors::FailureModes>(s);
                      }})
