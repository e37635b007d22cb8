// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// R6 (thesis chapter 8; Shioya & Zhou 1995): the pre-strained PMMA strip,
// prm/pmma_strip.prm, run with RI, RD-P1..3 and RD-F1 at the thesis's loads and
// compared with its numbers (Table 8-4, Fig 8-8, 8-9) and the experiment's fit
// G_f = G_0 v_L/(v_L - v_cr) (Eq 8-1). The runs go through the calibration
// driver's queue (parallel, resumable).
//
// Judged from physics (any mesh): a rate-independent Mode-I crack runs below the
// Rayleigh speed and near it (LEFM's limit; the thesis's RI: 916 m/s against its
// c_R = 906), and the interface of a rate-dependent crack dissipates about W per
// unit crack area and never more (Eq 8-2: what the strip releases).
// The rate laws' speeds, strengths and final openings are the thesis's own
// numbers for its mesh (hypotenuse 0.1 mm: N = 14 here): reported beside them,
// not judged, in the quick run at N = 4 where the rate parameters do not apply
// (they scale with the mesh, Eq 8-10).
#include <cfm/calibration/calibrate.h>
#include <cfm/scenes/reproduce.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

namespace cfm::scenes
{
  namespace
  {
    constexpr double E = 3.09e9, h = 0.016, L = 0.032, thickness = 0.001;

    std::string fmt(const char *format, const double a = 0, const double b = 0, const double c = 0)
    {
      char buffer[256];
      std::snprintf(buffer, sizeof buffer, format, a, b, c);
      return buffer;
    }

    /// The plane-stress Rayleigh speed of E, nu, rho: the root of the Rayleigh
    /// equation by bisection.
    double rayleigh_speed(const double nu, const double rho)
    {
      const double cL = std::sqrt(E / (rho * (1 - nu * nu))), cS = std::sqrt(E / (2 * (1 + nu) * rho));
      const double k  = (cS / cL) * (cS / cL);
      auto f = [&](const double x) { return (2 - x) * (2 - x) - 4 * std::sqrt(1 - x) * std::sqrt(1 - k * x); };
      double lo = 0.5, hi = 0.999;
      for (int i = 0; i < 200; ++i)
        {
          const double mid = 0.5 * (lo + hi);
          (f(lo) * f(mid) > 0 ? lo : hi) = mid;
        }
      return cS * std::sqrt(0.5 * (lo + hi));
    }

    struct Case
    {
      std::string id, law;
      double      delta;        ///< [m]
      double      r_delta, eta, r_t, xi;
      double      thesis_speed; ///< [m/s], < 0: none
      double      thesis_t_max = -1, thesis_delta_fin = -1, thesis_G = -1;
      bool        branching = false;
    };
  } // namespace

  Report reproduce_r6(const std::string &directory, const std::string &prm_directory, const bool quick)
  {
    Report r;
    r.case_name = "R6";
    r.title     = std::string("Dynamic crack speed in pre-strained PMMA strips (thesis chapter 8)") +
              (quick ? ", quick (N = 4 squares per mm)" : "");
    const double cR = rayleigh_speed(0.35, 1180);
    // Table 8-4 (RD-F1) and the RD-P runs at W = 7571 N/m (Fig 8-8, 8-9).
    std::vector<Case> cases = {{"RI_0.14", "RI", 0.14e-3, 9, 1.5, 2, 0.2, 916}};
    if (!quick)
      {
        cases.push_back({"RD-P1_0.14", "RD-P", 0.14e-3, 2.5, 1.0, 2, 0.2, 654});
        cases.push_back({"RD-P2_0.14", "RD-P", 0.14e-3, 5.0, 1.5, 2, 0.2, 654});
        cases.push_back({"RD-P3_0.14", "RD-P", 0.14e-3, 10.0, 2.5, 2, 0.2, 654});
        const double table[6][5] = {{0.06, 295, 78.41, 0.037, 1387}, {0.08, 463, 85.74, 0.068, 2855},
                                    {0.10, 601, 79.27, 0.100, 4022}, {0.12, 654, 89.60, 0.140, 5883},
                                    {0.14, 670, 104.28, 0.160, 8094}, {0.16, 684, 106.49, 0.195, 10180}};
        for (const auto &row : table)
          {
            Case c{fmt("RD-F1_%.2f", row[0]), "RD-F", row[0] * 1e-3, 9, 1.5, 2, 0.2, row[1]};
            c.thesis_t_max = row[2] * 1e6, c.thesis_delta_fin = row[3] * 1e-3, c.thesis_G = row[4];
            cases.push_back(c);
          }
        Case branching = cases.back();
        branching.id += "_branching", branching.branching = true;
        cases.push_back(branching);
      }
    else
      cases.push_back({"RD-F1_0.14", "RD-F", 0.14e-3, 9, 1.5, 2, 0.2, 670, 104.28e6, 0.160e-3, 8094});

    const std::string scene = prm_directory + "/pmma_strip.prm";
    const int         N     = quick ? 4 : 14;
    std::vector<calibration::LabRun> runs;
    for (const auto &c : cases)
      {
        calibration::LabRun run;
        run.id    = c.id;
        run.scene = scene;
        run.settings = {
          "Simulation/Title = R6 " + c.id,
          "Mesh/Geometry parameters = " + fmt("N = %.0f, Structured = 1", N),
          "Boundary top/y = " + fmt("%.6g", c.delta), "Boundary bottom/y = " + fmt("%.6g", -c.delta),
          "Interface upper-lower/Law = " + c.law,
          "Interface upper-lower/Opening rate reference r_delta [m/s] = " + fmt("%g", c.r_delta),
          "Interface upper-lower/Opening rate exponent eta = " + fmt("%g", c.eta),
          "Output/Field output interval [s] = 10e-6"};
        if (c.branching)
          {
            // Every edge breakable: the edges across the pull (vertical, sigma_xx ~ 0)
            // open and close at every wave, and with the thesis's open shear on k_t
            // (2 k_s here) each such switch at non-zero slip creates energy: 11 % of
            // the strip's in 10 us with RI, 3 % with RD-F (N = 4, measured). Shear
            // on k_s open and closed keeps the books (1.6e-5): doc/reproduction/R6.md.
            // Fragments may break off near the tip: contact on.
            run.settings.push_back("Simulation/Contact = true");
            run.settings.push_back("Interface upper-lower/Open shear stiffness = k_s");
          }
        if (c.branching)
          for (const char *region : {"upper", "lower"})
            {
              run.settings.push_back(std::string("Region ") + region + "/Type = breakable");
              for (const char *entry :
                   {"Law = RD-F", "Normal stiffness [MPa/mm] = 5.83e5", "Shear stiffness [MPa/mm] = 2.89e5",
                    "Tensile strength [MPa] = 75", "Cohesion [MPa] = 75", "Friction angle [deg] = 0",
                    "Ultimate opening [um] = 7.54", "Open shear stiffness = k_s"})
                run.settings.push_back(std::string("Interface ") + region + "-" + region + "/" + entry);
            }
        runs.push_back(run);
      }
    const unsigned jobs    = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
    const auto     results = calibration::run_all(runs, directory + "/runs", jobs, "R6 PMMA strip");

    r.notes.push_back(fmt("Scene prm/pmma_strip.prm: 32 x 16 mm, 4 mm slit, structured mesh of %.0f "
                          "squares per mm split into right isosceles triangles (hypotenuse %.3f mm; "
                          "the thesis: 0.1 mm), static start with the centre line held, released at t = 0.",
                          N, std::sqrt(2.0) / N));
    r.notes.push_back(fmt("c_R = %.1f m/s from the Rayleigh equation for plane stress (E 3090 MPa, nu "
                          "0.35, rho 1180 kg/m^3); the thesis quotes 906.", cR));
    r.notes.push_back("Speed: least-squares slope of the crack length over the part of the run in which it "
                      "grows from 20 % to 80 % of its final value (monitor 'crack tip'); scatter: the "
                      "standard deviation of the slopes over the window's quarters.");
    for (std::size_t k = 0; k < cases.size(); ++k)
      {
        const auto &c   = cases[k];
        const auto &res = results[k];
        const std::string id = c.id + fmt(" (W = %.0f N/m): ", 2 * E * c.delta * c.delta / h);
        if (!res.completed)
          {
            r.rows.push_back({id + "run completed (1 = yes)", 1, 0, 1e-12, res.status + " (" + res.log + ")"});
            continue;
          }
        const double v      = res.number("crack.steady_speed_m_s");
        const double length = res.number("crack.final_length_m");
        const double G      = res.number("crack.dissipated_per_crack_area_J_m2");
        const double W      = 2 * E * c.delta * c.delta / h;
        const std::string detail =
          fmt("%.0f +- %.0f m/s; crack %.2f mm long", v, res.number("crack.speed_scatter_m_s"), length * 1e3);
        if (c.law == "RI")
          {
            r.rows.push_back({id + "v_cr / c_R (<= 1, >= 0.95)", 0.975, v / cR, 0.026, detail});
            r.rows.push_back({id + "v_cr [m/s] (thesis: its RI run)", c.thesis_speed, v, -1, detail});
            continue;
          }
        r.rows.push_back({id + "v_cr [m/s]", c.thesis_speed, v, -1, detail});
        if (c.branching)
          {
            // The thesis: branching at this load only (Fig 8-18); crack fronts are
            // the interior ends of the failed-edge network (monitor 'crack tip').
            r.rows.push_back({id + "crack fronts, most at once (thesis: branches)", 2,
                              res.number("crack.crack_fronts_max"), -1,
                              fmt("%.0f at the start; %.0f points failed (%.0f in shear)",
                                  res.number("crack.crack_fronts_at_start"),
                                  res.number("crack.points_failed"),
                                  res.number("crack.failed_in_shear"))});
            r.rows.push_back({id + "crack junctions (forks), most at once", 1,
                              res.number("crack.crack_junctions_max"), -1,
                              "vertices where 3 or more failed edges meet"});
          }
        if (c.law == "RD-F" && !c.branching)
          r.rows.push_back({id + "v_cr [m/s] against the experiment fit", 675 * (1 - 1000 / W), v, -1,
                            "Eq 8-1 with G_f = W"});
        r.rows.push_back({id + "v_cr below c_R (1 = yes)", 1, v < cR ? 1.0 : 0.0, 1e-12, detail});
        const std::string law_key = "[" + c.law + " upper-lower]";
        const double caps = res.number("law_fields.sum_rate_cap_hits" + law_key);
        // The strip releases W per unit crack area (Eq 8-2: the grips are held, the
        // strip behind a steady tip is at rest), so the interface dissipates W less
        // what the run's transients leave as waves: 8 % of the released energy at
        // N = 4 (measured, kinetic energy at the end), hence 1 - 0.15. More than W
        // would be energy the law creates. The thesis's G_f column (1.07 W here) is
        // the contacts' fracture energy, within 6 % of t_max delta_fin / 2 in every
        // row of Table 8-4, not a dissipation per crack area: reported beside.
        r.rows.push_back({id + "dissipated per crack area / W (Eq 8-2: released)", 1.0, G / W,
                          quick ? 0.15 : -1,
                          fmt("%.0f J/m^2 over %.2f mm of crack; rate cap hit in %.0f steps", G, length * 1e3, caps)});
        if (c.thesis_G > 0)
          r.rows.push_back({id + "dissipated per crack area / W against Table 8-4's G_f / W",
                            c.thesis_G / W, G / W, -1, "the thesis's G_f: the contacts' fracture energy"});
        if (c.thesis_t_max > 0)
          {
            r.rows.push_back({id + "t_max [MPa] (largest strength)", c.thesis_t_max / 1e6,
                              res.number("law_fields.max_strength" + law_key) / 1e6, -1,
                              "the largest t'_c or t_max of any point (capped points included)"});
            r.rows.push_back({id + "delta_fin [mm] (largest)", c.thesis_delta_fin * 1e3,
                              res.number("law_fields.max_max_opening" + law_key) * 1e3, -1, ""});
          }
      }
    r.notes.push_back("The experiment (Eq 8-1 with G_f = W, G_0 = 1000 N/m, v_L = 675 m/s): v_cr = v_L "
                      "(1 - G_0/W), in the rows 'experiment fit'; the thesis reads 654 m/s at 7570 N/m "
                      "off its plotted fit, where the formula gives 586.");
    return r;
  }
} // namespace cfm::scenes
