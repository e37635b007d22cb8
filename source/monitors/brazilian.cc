// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Monitor "brazilian": the Brazilian (indirect tensile) test of a disc of diameter
// D and thickness t between two platens. The tensile stress at the disc's centre
// is sigma_t = 2 F/(pi t D) (Eq 6-16) for the platen force F; the Brazilian
// tensile strength BTS is its value at the peak force.
#include <cfm/io/output.h>
#include <cfm/io/plot.h>
#include <cfm/monitors/monitor.h>

#include <cmath>

namespace cfm::monitors
{
  namespace
  {
    class Brazilian : public Monitor
    {
    public:
      explicit Brazilian(const Setup &s)
        : thickness(s.thickness), diameter(s.number("Diameter [m]")), name(s.text("Platen")),
          tool(s.tool("brazilian", "Platen")), stop_fraction(s.number("Stop below peak fraction"))
      {
        if (!(diameter > 0))
          s.fail("brazilian", "Diameter [m]", "must be > 0");
        if (!(stop_fraction >= 0 && stop_fraction < 1))
          s.fail("brazilian", "Stop below peak fraction", "must be in [0, 1) (0: never)");
      }

      std::string finished() const override
      {
        // A peak counts once the platen has moved 1e-4 D (not the noise of the
        // first contact).
        if (stop_fraction > 0 && peak_disp > 1e-4 * diameter && last_force < stop_fraction * peak_force)
          return "the platen force fell below " + std::to_string(stop_fraction).substr(0, 4) +
                 " of its peak ('Monitor brazilian', 'Stop below peak fraction')";
        return {};
      }

      std::vector<std::string> columns() const override
      {
        return {"brazilian_stress_Pa", "platen_displacement_m"};
      }

      void measure(const State &s, std::vector<double> &row) override
      {
        const auto  &m      = s.measurements;
        const double force  = std::hypot(m.tool_force[tool][0], m.tool_force[tool][1]);
        const double stress = 2 * force / (M_PI * thickness * diameter); // Eq 6-16
        const double disp   = std::hypot(m.tool_displacement[tool][0], m.tool_displacement[tool][1]);
        if (force > peak_force)
          {
            peak_force = force, peak_time = m.time, peak_disp = disp;
            // How dynamic the test was where it counts (doc/quasi-static.md).
            const double work = m.external_work + m.initial_energy;
            kinetic_at_peak   = work > 0 ? m.kinetic / work : 0.0;
          }
        last_force = force;
        curve.x.push_back(disp * 1e3);
        curve.y.push_back(stress * 1e-6);
        row.insert(row.end(), {stress, disp});
      }

      void plot(const std::string &directory) const override
      {
        io::write_plot(directory + "/brazilian.png",
                       "Brazilian test: BTS " + std::to_string(2 * peak_force /
                                                               (M_PI * thickness * diameter) * 1e-6)
                                                  .substr(0, 5) + " MPa",
                       "platen displacement [mm]", "2F/(pi t D) [MPa]", {curve});
      }

      void summarize(SummaryEntries &out) const override
      {
        io::JsonObject o;
        o.add("platen", name)
          .add("diameter_m", diameter)
          .add("thickness_m", thickness)
          .add("peak_force_N", peak_force)
          .add("peak_time_s", peak_time)
          .add("platen_displacement_at_peak_m", peak_disp)
          .add("kinetic_to_external_work_at_peak", kinetic_at_peak)
          .add("BTS_Pa", 2 * peak_force / (M_PI * thickness * diameter))
          // The BTS is a strength only once the force has fallen 1 % below its peak.
          .add_raw("peak_reached", last_force < 0.99 * peak_force ? "true" : "false");
        out.emplace_back("brazilian", o.str());
      }

      void checkpoint(io::StateArchive &a) override
      {
        a.value("peak_force", peak_force);
        a.value("peak_time", peak_time);
        a.value("peak_displacement", peak_disp);
        a.value("last_force", last_force);
        a.value("kinetic_at_peak", kinetic_at_peak);
        a.vector("curve/x", curve.x, io::StateArchive::same());
        a.vector("curve/y", curve.y, io::StateArchive::same());
      }

    private:
      double      thickness, diameter;
      std::string name;
      std::size_t tool;
      double      stop_fraction;
      double      peak_force = 0, peak_time = 0, peak_disp = 0, last_force = 0;
      double      kinetic_at_peak = 0;
      io::Curve   curve;
    };
  } // namespace
} // namespace cfm::monitors

CFM_REGISTER_MONITOR(brazilian,
                     {"brazilian",
                      "The Brazilian test of a disc between platens: sigma_t = 2 F/(pi t D) "
                      "(Eq 6-16) from one platen's force; its peak is the BTS.",
                      false,
                      {{"Platen", "", "anything", "The tool whose push is the load F."},
                       {"Diameter [m]", "0", "double >= 0", "The disc's diameter D."},
                       {"Stop below peak fraction", "0", "double >= 0",
                        "End the run (completed) once the force has fallen below this "
                        "fraction of its peak: the test is over. 0: run to the end time."}},
                      [](const cfm::monitors::Setup &s) {
                        return std::make_unique<cfm::monitors::Brazilian>(s);
                      }})
