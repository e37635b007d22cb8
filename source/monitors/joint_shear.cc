// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Monitor "joint shear": the direct shear test of a rock joint (thesis 7.3, Yang &
// Chiang 2000). One half is sheared by a boundary moved in x (the shear box), the
// other is held by a boundary that carries the normal load (a rigid body free in y).
// Shear stress tau = F_x/A and normal stress sigma_n = -F_y/A from the held
// boundary's reaction, A the joint's nominal area (length x thickness); shear
// displacement and dilation are the two boxes' displacements counted from the
// start of shearing.
#include <cfm/io/output.h>
#include <cfm/io/plot.h>
#include <cfm/monitors/monitor.h>

#include <algorithm>
#include <cmath>

namespace cfm::monitors
{
  namespace
  {
    class JointShear : public Monitor
    {
    public:
      explicit JointShear(const Setup &s)
        : shearing(s.curve("joint shear", "Shearing boundary")),
          held(s.curve("joint shear", "Normal boundary")),
          area(s.number("Joint length [m]") * s.thickness),
          shear_start(s.number("Shear start [s]")),
          residual_from(s.number("Residual from [m]")),
          names{s.text("Shearing boundary"), s.text("Normal boundary")}
      {
        if (!(area > 0))
          s.fail("joint shear", "Joint length [m]", "must be > 0");
        if (shearing == held)
          s.fail("joint shear", "Normal boundary", "must differ from 'Shearing boundary'");
        stress.label   = "shear stress";
        dilation.label = "dilation";
        dilation.colour = {214, 39, 40};
      }

      std::vector<std::string> columns() const override
      {
        return {"shear_displacement_m", "shear_stress_Pa", "normal_stress_Pa", "dilation_m"};
      }

      void measure(const State &s, std::vector<double> &row) override
      {
        const auto &m = s.measurements;
        // The joint's shear force is what holds the other half in x; its sign is
        // that of the shear direction.
        const double tau   = -m.boundary_force[held][0] / area;
        const double sigma = -m.boundary_force[held][1] / area;
        if (m.time < shear_start || !started)
          {
            x0 = m.boundary_displacement[shearing][0];
            y0 = m.boundary_displacement[held][1];
            started = m.time >= shear_start;
          }
        const double slip = m.boundary_displacement[shearing][0] - x0;
        const double dil  = m.boundary_displacement[held][1] - y0;
        row.insert(row.end(), {slip, tau, sigma, dil});
        if (m.time < shear_start)
          return;
        const double direction = slip >= 0 ? 1.0 : -1.0;
        if (direction * tau > peak_tau)
          peak_tau = direction * tau, peak_slip = slip, peak_time = m.time;
        max_dilation = std::max(max_dilation, dil);
        if (std::abs(slip) >= residual_from)
          residual_sum += direction * tau, residual_count += 1;
        final_slip = slip, final_dilation = dil, final_sigma = sigma;
        stress.x.push_back(slip * 1e3);
        stress.y.push_back(tau * 1e-6);
        dilation.x.push_back(slip * 1e3);
        dilation.y.push_back(dil * 1e3);
      }

      void plot(const std::string &directory) const override
      {
        io::write_plot(directory + "/shear_stress.png", "Joint shear: shear stress",
                       "shear displacement [mm]", "shear stress [MPa]", {stress});
        io::write_plot(directory + "/dilation.png", "Joint shear: dilation",
                       "shear displacement [mm]", "dilation [mm]", {dilation});
      }

      void summarize(SummaryEntries &out) const override
      {
        io::JsonObject o;
        o.add("shearing_boundary", names[0])
          .add("normal_boundary", names[1])
          .add("joint_area_m2", area)
          .add("peak_shear_stress_Pa", peak_tau)
          .add("shear_displacement_at_peak_m", peak_slip)
          .add("peak_time_s", peak_time)
          .add("residual_from_m", residual_from)
          .add("residual_shear_stress_Pa",
               residual_count > 0 ? residual_sum / residual_count : 0.0)
          .add("residual_samples", residual_count)
          .add("max_dilation_m", max_dilation)
          .add("final_shear_displacement_m", final_slip)
          .add("final_dilation_m", final_dilation)
          .add("final_normal_stress_Pa", final_sigma);
        out.emplace_back("joint_shear", o.str());
      }

      void checkpoint(io::StateArchive &a) override
      {
        a.value("started", started);
        const std::pair<const char *, double *> values[] = {
          {"x0", &x0}, {"y0", &y0}, {"peak_tau", &peak_tau}, {"peak_slip", &peak_slip},
          {"peak_time", &peak_time}, {"max_dilation", &max_dilation},
          {"residual_sum", &residual_sum}, {"residual_count", &residual_count},
          {"final_slip", &final_slip}, {"final_dilation", &final_dilation},
          {"final_sigma", &final_sigma}};
        for (const auto &[name, x] : values)
          a.value(name, *x);
        a.vector("stress/x", stress.x, io::StateArchive::same());
        a.vector("stress/y", stress.y, io::StateArchive::same());
        a.vector("dilation/x", dilation.x, io::StateArchive::same());
        a.vector("dilation/y", dilation.y, io::StateArchive::same());
      }

    private:
      std::size_t shearing, held;
      double      area, shear_start, residual_from;
      std::string names[2];
      bool        started = false;
      double      x0 = 0, y0 = 0;
      double      peak_tau = 0, peak_slip = 0, peak_time = 0, max_dilation = 0;
      double      residual_sum = 0, residual_count = 0;
      double      final_slip = 0, final_dilation = 0, final_sigma = 0;
      io::Curve   stress, dilation;
    };
  } // namespace
} // namespace cfm::monitors

CFM_REGISTER_MONITOR(joint_shear,
                     {"joint shear",
                      "Direct shear of a joint: shear and normal stress from the held "
                      "boundary's reaction over the joint area, shear displacement of the "
                      "sheared boundary and dilation of the held one from 'Shear start'; "
                      "peak and residual shear stress; shear_stress.png, dilation.png.",
                      false,
                      {{"Shearing boundary", "", "anything",
                        "The physical curve moved in x (a Type = rigid shear box)."},
                       {"Normal boundary", "", "anything",
                        "The physical curve that holds the other half in x and carries the "
                        "normal load (Type = rigid, free in y under 'Force y [N]')."},
                       {"Joint length [m]", "0", "double >= 0",
                        "The joint's nominal length; area = length x thickness."},
                       {"Shear start [s]", "0", "double >= 0",
                        "When shearing starts (after the normal load is on): displacement "
                        "and dilation count from here, peaks only after it."},
                       {"Residual from [m]", "1e30", "double >= 0",
                        "Shear displacement after which tau is averaged as the residual "
                        "strength."}},
                      [](const cfm::monitors::Setup &s) {
                        return std::make_unique<cfm::monitors::JointShear>(s);
                      }})
