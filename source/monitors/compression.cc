// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Monitor "compression": a uniaxial or triaxial compression test of a W x H
// specimen between two platens. Axial stress sigma_a = F/(W t) from the platens'
// mean push, axial strain eps_a = (platens' approach)/H, lateral strain eps_l =
// (mean x displacement of the right side - of the left side)/W; the peak stress
// (UCS, or sigma_1 under confinement), and E and nu by the tangent method between
// the start and 50 % of the peak (Table 6-8's definition): the least-squares slopes
// of sigma_a against eps_a and of -eps_l against eps_a over the samples with
// sigma_a <= peak/2 before the peak (axial strain positive in compression, lateral
// positive in expansion, so nu > 0). In plane strain these are the apparent values
// E' = E/(1 - nu^2) and nu' = nu/(1 - nu) of the specimen; summary.json gives both.
#include <cfm/io/output.h>
#include <cfm/io/plot.h>
#include <cfm/monitors/monitor.h>

#include <cmath>
#include <cstdio>

namespace cfm::monitors
{
  namespace
  {
    class Compression : public Monitor
    {
    public:
      explicit Compression(const Setup &s)
        : plane_strain(s.model.plane_strain), thickness(s.thickness), width(s.number("Width [m]")), height(s.number("Height [m]")),
          confinement(s.number("Confining pressure [Pa]")),
          stop_fraction(s.number("Stop below peak fraction")),
          top(s.tool("compression", "Top platen")), bottom(s.tool("compression", "Bottom platen")),
          left(s.curve("compression", "Left side")), right(s.curve("compression", "Right side"))
      {
        if (!(stop_fraction >= 0 && stop_fraction < 1))
          s.fail("compression", "Stop below peak fraction", "must be in [0, 1) (0: never)");
        if (!(width > 0))
          s.fail("compression", "Width [m]", "must be > 0");
        if (!(height > 0))
          s.fail("compression", "Height [m]", "must be > 0");
      }

      std::vector<std::string> columns() const override
      {
        return {"axial_stress_Pa", "axial_strain", "lateral_strain"};
      }

      std::string finished() const override
      {
        // A peak counts once the specimen is shortened by 1e-4 (not the noise of
        // the platens' first contact).
        if (stop_fraction > 0 && !samples.empty() && samples[peak][1] > 1e-4 &&
            samples.back()[0] < stop_fraction * samples[peak][0])
          return "the axial stress fell below " + std::to_string(stop_fraction).substr(0, 4) +
                 " of its peak ('Monitor compression', 'Stop below peak fraction')";
        return {};
      }

      void measure(const State &s, std::vector<double> &row) override
      {
        const auto  &m = s.measurements;
        // Compression positive: the platens push the specimen together.
        const double force  = 0.5 * (-m.tool_force[top][1] + m.tool_force[bottom][1]);
        const double stress = force / (width * thickness);
        const double strain = (m.tool_displacement[bottom][1] - m.tool_displacement[top][1]) / height;
        const double lateral =
          (m.boundary_displacement[right][0] - m.boundary_displacement[left][0]) / width;
        samples.push_back({stress, strain, lateral});
        if (stress > samples[peak][0] || samples.size() == 1)
          {
            peak = samples.size() - 1;
            // How dynamic the test was where it counts (doc/quasi-static.md).
            const double work = m.external_work + m.initial_energy;
            kinetic_at_peak   = work > 0 ? m.kinetic / work : 0.0;
          }
        row.insert(row.end(), {stress, strain, lateral});
      }

      void summarize(SummaryEntries &out) const override
      {
        // Least squares through the samples up to half the peak, before it.
        double sx = 0, sy = 0, sl = 0, sxx = 0, sxy = 0, sxl = 0, n = 0;
        const double half = 0.5 * (samples.empty() ? 0.0 : samples[peak][0]);
        for (std::size_t i = 0; i <= peak && i < samples.size(); ++i)
          if (samples[i][0] <= half)
            {
              const double x = samples[i][1], y = samples[i][0], l = samples[i][2];
              sx += x, sy += y, sl += l, sxx += x * x, sxy += x * y, sxl += x * l, n += 1;
            }
        const double den = n * sxx - sx * sx;
        const double E_app  = n >= 3 && den > 0 ? (n * sxy - sx * sy) / den : std::nan("");
        const double nu_app = n >= 3 && den > 0 ? (n * sxl - sx * sl) / den : std::nan("");
        // Plane strain: nu = nu'/(1 + nu'), E = E' (1 - nu^2).
        const double nu = plane_strain ? nu_app / (1 + nu_app) : nu_app;
        const double E  = plane_strain ? E_app * (1 - nu * nu) : E_app;
        io::JsonObject o;
        o.add("confining_pressure_Pa", confinement)
          .add("peak_axial_stress_Pa", samples.empty() ? 0.0 : samples[peak][0])
          .add("axial_strain_at_peak", samples.empty() ? 0.0 : samples[peak][1])
          .add("kinetic_to_external_work_at_peak", kinetic_at_peak)
          .add("youngs_modulus_Pa", E)
          .add("poissons_ratio", nu)
          .add("apparent_modulus_Pa", E_app)
          .add("apparent_poissons_ratio", nu_app)
          .add("samples_in_fit", (long long)n)
          // A peak is reached when the stress has fallen 1 % below it since; else
          // the run ended while the specimen was still taking load.
          .add_raw("peak_reached", !samples.empty() && samples.back()[0] < 0.99 * samples[peak][0] ?
                                     "true" : "false");
        out.emplace_back("compression", o.str());
      }

      void plot(const std::string &directory) const override
      {
        // Axial stress against axial strain (right) and lateral strain (left), in
        // per cent, as a rock-mechanics stress-strain figure.
        io::Curve axial, lateral;
        axial.label = "axial", lateral.label = "lateral", lateral.colour = {214, 39, 40};
        for (const auto &s : samples)
          {
            axial.x.push_back(100 * s[1]), axial.y.push_back(s[0] * 1e-6);
            lateral.x.push_back(-100 * s[2]), lateral.y.push_back(s[0] * 1e-6);
          }
        char title[160];
        std::snprintf(title, sizeof title, "Compression, confinement %.3g MPa: peak %.4g MPa",
                      confinement * 1e-6, samples.empty() ? 0.0 : samples[peak][0] * 1e-6);
        io::write_plot(directory + "/stress_strain.png", title,
                       "strain [%] (lateral < 0 < axial)", "axial stress [MPa]", {axial, lateral});
      }

      void checkpoint(io::StateArchive &a) override
      {
        a.value("peak", peak);
        a.value("kinetic_at_peak", kinetic_at_peak);
        a.vector("samples", samples, io::StateArchive::same());
      }

    private:
      bool                               plane_strain;
      double                             thickness, width, height, confinement, stop_fraction;
      std::size_t                        top, bottom, left, right, peak = 0;
      double                             kinetic_at_peak = 0;
      std::vector<std::array<double, 3>> samples; ///< stress, axial strain, lateral strain
    };
  } // namespace
} // namespace cfm::monitors

CFM_REGISTER_MONITOR(compression,
                     {"compression",
                      "Uniaxial/triaxial compression between two platens: axial stress "
                      "F/(W t), axial and lateral strain; peak stress, E and nu by the "
                      "tangent method from the start to 50 % of the peak (Table 6-8).",
                      false,
                      {{"Top platen", "", "anything", "The tool above the specimen."},
                       {"Bottom platen", "", "anything", "The tool below it."},
                       {"Left side", "left", "anything", "Physical curve of the left side."},
                       {"Right side", "right", "anything", "Physical curve of the right side."},
                       {"Width [m]", "0", "double >= 0", "Specimen width W."},
                       {"Height [m]", "0", "double >= 0", "Specimen height H."},
                       {"Confining pressure [Pa]", "0", "double >= 0",
                        "For the summary only: the pressure the scene applies on the sides."},
                       {"Stop below peak fraction", "0", "double >= 0",
                        "End the run (completed) once the axial stress has fallen below this "
                        "fraction of its peak: the test is over. 0: run to the end time."}},
                      [](const cfm::monitors::Setup &s) {
                        return std::make_unique<cfm::monitors::Compression>(s);
                      }})
