// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Monitor "tool forces": per rigid tool its push on the bodies, its displacement
// and the work it did; final and peak values in summary.json.
#include <cfm/io/output.h>
#include <cfm/monitors/monitor.h>

#include <cmath>

namespace cfm::monitors
{
  namespace
  {
    class ToolForces : public Monitor
    {
    public:
      explicit ToolForces(const Setup &s) : names(s.tool_names), peak(names.size()) {}

      std::vector<std::string> columns() const override
      {
        std::vector<std::string> c;
        for (const auto &n : names)
          for (const char *q :
               {"tool_force_x_N", "tool_force_y_N", "tool_disp_x_m", "tool_disp_y_m", "tool_work_J"})
            c.push_back(std::string(q) + "[" + n + "]");
        return c;
      }

      void measure(const State &s, std::vector<double> &row) override
      {
        last = s.measurements;
        for (std::size_t t = 0; t < names.size(); ++t)
          {
            row.insert(row.end(), {last.tool_force[t][0], last.tool_force[t][1],
                                   last.tool_displacement[t][0], last.tool_displacement[t][1],
                                   last.tool_work[t]});
            for (int d = 0; d < 2; ++d)
              peak[t][d].update(last.tool_force[t][d], last.time);
          }
      }

      void summarize(SummaryEntries &out) const override
      {
        if (names.empty())
          return;
        std::string json = "{";
        for (std::size_t t = 0; t < names.size(); ++t)
          {
            io::JsonObject o;
            if (t < last.tool_force.size())
              o.add("final_force_x_N", last.tool_force[t][0])
                .add("final_force_y_N", last.tool_force[t][1])
                .add("peak_force_x_N", peak[t][0].value)
                .add("peak_force_x_time_s", peak[t][0].time)
                .add("peak_force_y_N", peak[t][1].value)
                .add("peak_force_y_time_s", peak[t][1].time)
                .add("final_displacement_x_m", last.tool_displacement[t][0])
                .add("final_displacement_y_m", last.tool_displacement[t][1])
                .add("work_J", last.tool_work[t]);
            json += (t ? ", " : "") + io::json_string(names[t]) + ": " + o.str();
          }
        out.emplace_back("tools", json + "}");
      }

      void checkpoint(io::StateArchive &a) override
      {
        a.vector("peak", peak, io::StateArchive::same());
        dynamics::checkpoint_measurements(a, "last", last);
      }

    private:
      std::vector<std::string>                          names;
      std::vector<std::array<Peak, 2>> peak; ///< [tool][direction]
      dynamics::Measurements                            last;
    };
  } // namespace
} // namespace cfm::monitors

CFM_REGISTER_MONITOR(tool_forces,
                     {"tool forces",
                      "Per rigid tool: its push on the bodies [N], its displacement [m] and "
                      "the work it did [J]; final and peak values in summary.json.",
                      true,
                      {},
                      [](const cfm::monitors::Setup &s) {
                        return std::make_unique<cfm::monitors::ToolForces>(s);
                      }})
