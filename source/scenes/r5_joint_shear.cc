// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// R5 (thesis 7.3; Yang & Chiang 2000): direct shear of the plaster saw-tooth joints
// A (one 15 deg tooth) and AB (a 15 deg and a 30 deg tooth) under 0.39 and 1.47 MPa,
// sheared past 5 mm (where the thesis's UDEC model AB stopped on interpenetration).
// The four runs are prm/joint_shear.prm with the mesh and the normal force set
// over it, run by the calibration driver's queue (parallel, resumable).
//
// The thesis gives the joints' curves as figures only, so what is judged is what
// physics fixes without them: while every tooth is intact, the upper half rides up
// the steepest loaded flank (angle i) and slides on the joint's own friction
// (phi_j = 35 deg), so the shear stress is Patton's sigma_n tan(phi_j + i) and the
// dilation rises at tan i; the run reaches 5 mm of shear with the faces apart
// (penetration) and the energy balance closed. Peak and residual stresses are
// reported for comparison with Yang & Chiang's figures.
#include <cfm/calibration/calibrate.h>
#include <cfm/calibration/design.h>
#include <cfm/io/plot.h>
#include <cfm/scenes/reproduce.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

namespace cfm::scenes
{
  namespace
  {
    constexpr double pi             = 3.14159265358979323846;
    constexpr double joint_friction = 35;  // deg, thesis 7.3.2
    constexpr double joint_area     = 0.01; // m^2: 100 mm x 100 mm (prm/joint_shear.prm)

    struct Joint
    {
      std::string name, mesh;
      double      steepest_tooth; ///< deg: the flank the upper half rides on
    };

    /// The columns of a time_series.csv by name.
    std::map<std::string, std::vector<double>> read_series(const std::string &file)
    {
      std::map<std::string, std::vector<double>> columns;
      std::ifstream                              in(file);
      std::string                                line;
      std::vector<std::string>                   names;
      if (!std::getline(in, line))
        return columns;
      std::stringstream header(line);
      for (std::string name; std::getline(header, name, ',');)
        names.push_back(name);
      while (std::getline(in, line))
        {
          std::vector<double> values;
          std::stringstream   row(line);
          for (std::string cell; std::getline(row, cell, ',');)
            values.push_back(std::strtod(cell.c_str(), nullptr));
          if (values.size() != names.size()) // a row cut short (a run killed mid-write)
            break;
          for (std::size_t i = 0; i < names.size(); ++i)
            columns[names[i]].push_back(values[i]);
        }
      return columns;
    }

    /// The intact-tooth window: from `from` of shear to the first failed tooth
    /// point; its mean shear stress and the least-squares slope of dilation.
    struct Plateau
    {
      double start = 0, end = 0, tau = NAN, dilation_rate = NAN;
      double first_failure = NAN; ///< shear displacement of the first failed tooth point
      std::size_t samples = 0;
    };

    Plateau intact_plateau(const std::map<std::string, std::vector<double>> &c, const double from)
    {
      Plateau    p;
      const auto &s = c.at("shear_displacement_m"), &tau = c.at("shear_stress_Pa"),
                 &dil = c.at("dilation_m"), &ft = c.at("failed_in_tension"),
                 &fs = c.at("failed_in_shear");
      std::vector<double> x, y;
      double              sum_tau = 0;
      p.start = p.end = from;
      for (std::size_t i = 0; i < s.size(); ++i)
        {
          if (ft[i] + fs[i] > 0)
            {
              p.first_failure = s[i];
              break;
            }
          if (s[i] < from)
            continue;
          p.end = s[i];
          x.push_back(s[i]), y.push_back(dil[i]);
          sum_tau += tau[i];
        }
      p.samples = x.size();
      // Half a millimetre of sliding at least, so that the damped stick-slip of the
      // servo-held half (1.5 % scatter) averages out.
      if (p.samples >= 5 && p.end - p.start >= 0.5e-3)
        {
          p.tau           = sum_tau / double(p.samples);
          p.dilation_rate = calibration::least_squares_line(x, y).slope;
        }
      return p;
    }

    std::string fmt(const char *format, double a, double b = 0, double c = 0)
    {
      char buf[256];
      std::snprintf(buf, sizeof buf, format, a, b, c);
      return buf;
    }
  } // namespace

  Report reproduce_r5(const std::string &directory, const std::string &prm_directory, const bool quick)
  {
    Report r;
    r.case_name = "R5";
    r.title     = "Saw-tooth plaster joints A and AB in direct shear (thesis 7.3, Yang & Chiang 2000)";
    const std::string scene = prm_directory + "/joint_shear.prm";
    // The steepest tooth of each mesh is what Patton's rows assume: an edited
    // joint_shear_AB.geo with other teeth needs this table changed too.
    const std::vector<Joint> joints{{"A", "../meshes/joint_shear.geo", 15},
                                    {"AB", "../meshes/joint_shear_AB.geo", 30}};
    if (!std::filesystem::exists(scene))
      throw std::runtime_error("no scene '" + scene + "' (--prm-dir names the folder of joint_shear.prm)");
    for (const auto &j : joints)
      if (!std::filesystem::exists(prm_directory + "/" + j.mesh))
        throw std::runtime_error("no mesh '" + prm_directory + "/" + j.mesh + "' for joint " + j.name);
    const std::vector<double> normal_stresses{0.39e6, 1.47e6};
    // Shear from 10 ms at 100 mm/s (after a 2 ms ramp): 6.9 mm by 80 ms; quick:
    // 1.9 mm by 30 ms (past the AB peak, and 0.9 mm of joint A's plateau after
    // its first millimetre).
    const double end_time = quick ? 0.03 : 0.08;

    std::vector<calibration::LabRun> runs;
    for (const auto &j : joints)
      for (const double sn : normal_stresses)
        {
          calibration::LabRun run;
          run.id    = j.name + "_" + fmt("%.2fMPa", sn / 1e6);
          run.scene = scene;
          run.settings = {
            "Simulation/Title = Joint " + j.name + fmt(", %.2f MPa, plaster", sn / 1e6),
            "Simulation/End time [s] = " + fmt("%g", end_time), "Mesh/File = " + j.mesh,
            "Boundary top/Force y [N] = " +
              fmt("-%g * (t < 5e-3 ? sin(0.5 * pi * t / 5e-3)^2 : 1)", sn * joint_area),
            "Output/Field output interval [s] = 5e-3"};
          runs.push_back(run);
        }
    const unsigned jobs    = std::max(1u, std::thread::hardware_concurrency());
    const auto     results = calibration::run_all(runs, directory + "/runs", jobs, "R5 joint shear");

    r.notes.push_back(
      "Scene prm/joint_shear.prm (joint A) and meshes/joint_shear_AB.geo (joint AB: the 15 deg tooth "
      "centred at 25 mm, the 30 deg tooth at 75 mm; Yang & Chiang's figure does not give the "
      "positions). Teeth meshed at 1 mm (the thesis: 0.2 mm particles), shear at 100 mm/s (the "
      "thesis: 2 mm/s); doc/reproduction/R5.md says what that changes.");
    r.notes.push_back("Patton: while every tooth is intact the upper half rides up the steepest "
                      "loaded flank i (A: 15 deg, AB: 30 deg) and slides with the joint's 35 deg, "
                      "tau = sigma_n tan(35 deg + i), dilation rate tan i; measured from 1 mm of "
                      "shear to the first failed tooth point (needs 0.5 mm of it).");

    std::map<double, std::vector<io::Curve>> tau_curves, dilation_curves;
    const std::array<std::uint8_t, 3>          colours[] = {{31, 119, 180}, {214, 39, 40}};
    for (std::size_t k = 0; k < runs.size(); ++k)
      {
        const auto  &joint = joints[k / normal_stresses.size()];
        const double sn    = normal_stresses[k % normal_stresses.size()];
        const auto  &res   = results[k];
        const std::string id = "joint " + joint.name + fmt(", %.2f MPa: ", sn / 1e6);
        if (!res.completed)
          {
            r.rows.push_back({id + "run completed (1 = yes)", 1, 0, 1e-12, res.status + " (" + res.log + ")"});
            continue;
          }
        const auto series = read_series(directory + "/runs/" + runs[k].id + "/time_series.csv");
        bool readable = !series.empty();
        for (const char *column : {"shear_displacement_m", "shear_stress_Pa", "dilation_m",
                                   "failed_in_tension", "failed_in_shear"})
          readable = readable && series.count(column) && !series.at(column).empty();
        if (!readable)
          {
            r.rows.push_back({id + "time series readable (1 = yes)", 1, 0, 1e-12, runs[k].id});
            continue;
          }
        const double i_rad  = joint.steepest_tooth * pi / 180;
        const double patton = sn * std::tan((joint_friction + joint.steepest_tooth) * pi / 180);
        const auto   p      = intact_plateau(series, 1e-3);
        const std::string window =
          !std::isnan(p.tau) ? fmt("intact from %.2f to %.2f mm of shear", p.start * 1e3, p.end * 1e3) :
          !std::isnan(p.first_failure) ?
                               fmt("the first tooth point failed at %.3g mm of shear", p.first_failure * 1e3) :
                               fmt("the run sheared only %.3g mm past the first millimetre",
                                   std::max(0.0, p.end - p.start) * 1e3);
        // Joint A under 0.39 MPa rides its intact tooth for 3 mm in every mesh tried
        // (1 and 2 mm cells, 30 and 100 mm/s): no plateau there is a fault, and the
        // row fails. Elsewhere a tooth may break before the joint slides (reported).
        const bool plateau_expected = joint.name == "A" && sn < 0.5e6;
        if (std::isnan(p.tau))
          r.rows.push_back({id + "Patton plateau tau [MPa]", patton / 1e6, NAN,
                            plateau_expected ? 0.03 : -1, "no intact sliding: " + window});
        else
          {
            // 3 %: the plateau's stick-slip scatter is 1.5 % (tests/scenes/joint_shear.sh).
            r.rows.push_back({id + "Patton plateau tau [MPa]", patton / 1e6, p.tau / 1e6, 0.03, window});
            // 10 %: the flank's elastic compression and the penalty's overlap lower it
            // (-3 % to -7 % measured for joint A).
            r.rows.push_back({id + "dilation rate on the plateau", std::tan(i_rad), p.dilation_rate, 0.10, ""});
          }
        const double peak = res.number("joint_shear.peak_shear_stress_Pa");
        r.rows.push_back({id + "peak tau / sigma_n tan(phi_j + i)", 1.0, peak / patton, -1,
                          fmt("peak %.4g MPa at %.3g mm of shear", peak / 1e6,
                              res.number("joint_shear.shear_displacement_at_peak_m") * 1e3) +
                            fmt("; tooth points failed in tension / shear: %.0f / %.0f",
                                res.number("failure_modes.failed_in_tension"),
                                res.number("failure_modes.failed_in_shear"))});
        // The residual: the last millimetre, against sliding on the joint's friction.
        const auto &s = series.at("shear_displacement_m"), &tau = series.at("shear_stress_Pa"),
                   &dil = series.at("dilation_m");
        double      sum = 0;
        std::size_t n   = 0;
        for (std::size_t i = 0; i < s.size(); ++i)
          if (s[i] >= s.back() - 1e-3)
            sum += tau[i], ++n;
        r.rows.push_back({id + "tau over the last mm / sigma_n tan(phi_j)", 1.0,
                          n ? sum / double(n) / (sn * std::tan(joint_friction * pi / 180)) : NAN, -1,
                          fmt("%.4g MPa; dilation at the end %.3g mm", n ? sum / double(n) / 1e6 : NAN,
                              res.number("joint_shear.final_dilation_m") * 1e3)});
        const double reached = res.number("joint_shear.final_shear_displacement_m");
        if (!quick)
          r.rows.push_back({id + "sheared past 5 mm (1 = yes)", 1, reached > 5e-3 ? 1.0 : 0.0, 1e-12,
                            fmt("%.3g mm", reached * 1e3)});
        const double pen = res.number("contact.max_penetration_per_edge");
        r.rows.push_back({id + "faces apart: max penetration < 5 % of an edge (1 = yes)", 1,
                          pen < 0.05 ? 1.0 : 0.0, 1e-12, fmt("%.3g %% of an edge", pen * 100)});
        const double balance = res.number("energy_balance_error_max");
        r.rows.push_back({id + "energy balance within 1 % (1 = yes)", 1, balance < 0.01 ? 1.0 : 0.0,
                          1e-12, fmt("max %.3g %%", balance * 100)});
        io::Curve c;
        c.label  = "joint " + joint.name;
        c.colour = colours[k / normal_stresses.size()];
        for (std::size_t i = 0; i < s.size(); ++i)
          if (s[i] >= 0)
            c.x.push_back(s[i] * 1e3), c.y.push_back(tau[i] / 1e6);
        tau_curves[sn].push_back(c);
        c.y.clear();
        for (std::size_t i = 0; i < s.size(); ++i)
          if (s[i] >= 0)
            c.y.push_back(dil[i] * 1e3);
        dilation_curves[sn].push_back(c);
      }
    for (const double sn : normal_stresses)
      {
        const std::string tag = fmt("%.2fMPa", sn / 1e6);
        if (!tau_curves[sn].empty())
          {
            io::write_plot(directory + "/shear_stress_" + tag + ".png",
                           "Joints A and AB: shear stress, sigma_n = " + fmt("%.2f MPa", sn / 1e6),
                           "shear displacement [mm]", "shear stress [MPa]", tau_curves[sn]);
            io::write_plot(directory + "/dilation_" + tag + ".png",
                           "Joints A and AB: dilation, sigma_n = " + fmt("%.2f MPa", sn / 1e6),
                           "shear displacement [mm]", "dilation [mm]", dilation_curves[sn]);
          }
      }
    r.notes.push_back("Curves: shear_stress_0.39MPa.png, shear_stress_1.47MPa.png, dilation_*.png; "
                      "each run's own output (crack picture, time_series.csv) under runs/.");
    return r;
  }
} // namespace cfm::scenes
