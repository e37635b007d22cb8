// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Monitor "boundary forces": per named boundary (physical curve) the reaction or
// applied force and the mean displacement; final and peak values in summary.json.
#include <cfm/io/output.h>
#include <cfm/monitors/monitor.h>

#include <cmath>

namespace cfm::monitors
{
  namespace
  {
    class BoundaryForces : public Monitor
    {
    public:
      explicit BoundaryForces(const Setup &s)
      {
        for (const auto &b : s.model.boundaries)
          names.push_back(b.name);
        peak.resize(names.size());
      }

      std::vector<std::string> columns() const override
      {
        std::vector<std::string> c;
        for (const auto &n : names)
          for (const char *q : {"force_x_N", "force_y_N", "disp_x_m", "disp_y_m"})
            c.push_back(std::string(q) + "[" + n + "]");
        return c;
      }

      void measure(const State &s, std::vector<double> &row) override
      {
        const auto &m = s.measurements;
        final_force   = m.boundary_force;
        final_disp    = m.boundary_displacement;
        for (std::size_t b = 0; b < names.size(); ++b)
          {
            row.insert(row.end(), {m.boundary_force[b][0], m.boundary_force[b][1],
                                   m.boundary_displacement[b][0], m.boundary_displacement[b][1]});
            for (int d = 0; d < 2; ++d)
              peak[b][d].update(m.boundary_force[b][d], m.time);
          }
      }

      void summarize(SummaryEntries &out) const override
      {
        std::string json = "{";
        for (std::size_t b = 0; b < names.size(); ++b)
          {
            io::JsonObject o;
            if (b < final_force.size())
              o.add("final_force_x_N", final_force[b][0])
                .add("final_force_y_N", final_force[b][1])
                .add("peak_force_x_N", peak[b][0].value)
                .add("peak_force_x_time_s", peak[b][0].time)
                .add("peak_force_y_N", peak[b][1].value)
                .add("peak_force_y_time_s", peak[b][1].time)
                .add("final_displacement_x_m", final_disp[b][0])
                .add("final_displacement_y_m", final_disp[b][1]);
            json += (b ? ", " : "") + io::json_string(names[b]) + ": " + o.str();
          }
        out.emplace_back("boundaries", json + "}");
      }

      void checkpoint(io::StateArchive &a) override
      {
        a.vector("peak", peak, io::StateArchive::same());
        a.vector("final_force", final_force, io::StateArchive::same());
        a.vector("final_displacement", final_disp, io::StateArchive::same());
      }

    private:
      std::vector<std::string>           names;
      std::vector<std::array<Peak, 2>>   peak;
      std::vector<std::array<double, 2>> final_force, final_disp;
    };
  } // namespace
} // namespace cfm::monitors

CFM_REGISTER_MONITOR(boundary_forces,
                     {"boundary forces",
                      "Per named boundary: the force on it (the reaction of a support, the "
                      "resultant of a traction) [N] and its mean displacement [m]; final and "
                      "peak (largest magnitude, signed, with its time) in summary.json.",
                      true,
                      {},
                      [](const cfm::monitors::Setup &s) {
                        return std::make_unique<cfm::monitors::BoundaryForces>(s);
                      }})
