// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The calibration procedure of thesis Ch. 6 and 7 (spec §7) over laboratory runs:
// which runs, in which order, and what each stage concludes. The mathematics is
// in design.cc, the running of the scenes in run_queue.cc.
#include <cfm/calibration/calibrate.h>
#include <cfm/calibration/design.h>
#include <cfm/io/output.h>
#include <cfm/io/plot.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <numeric>
#include <set>
#include <sstream>

namespace cfm::calibration
{
  namespace
  {
    namespace fs          = std::filesystem;
    constexpr double nan_ = std::numeric_limits<double>::quiet_NaN();

    /// The shortest text that reads back to exactly v (what a run is given).
    std::string exact(const double v)
    {
      char       b[64];
      const auto r = std::to_chars(b, b + sizeof b, v);
      return std::string(b, r.ptr);
    }

    std::string number(const double v, const int digits = 4)
    {
      if (!std::isfinite(v))
        return "—";
      char b[48];
      std::snprintf(b, sizeof b, "%.*g", digits, v);
      return b;
    }

    /// A calibration that cannot go on: what went wrong, for the report.
    struct StageFailure : std::runtime_error
    {
      using std::runtime_error::runtime_error;
    };

    /// The micro-parameters a run is given: t_c, c_c, phi_c in MPa and deg (NaN:
    /// the scene's own value).
    struct Micro
    {
      double tensile = nan_, cohesion = nan_, friction = nan_;
    };

    /// One specimen set's measurements: the Brazilian test and the compression
    /// tests at the confinements, all on one assemblage and one Micro.
    struct Specimen
    {
      double              bts = nan_;                      ///< [MPa]
      std::vector<double> sigma3, sigma1;                  ///< [MPa]
      double              modulus = nan_, poisson = nan_;  ///< from the lowest confinement
      double              ucs = nan_;                      ///< sigma_1 at sigma_3 = 0
      double              cohesion = nan_, friction = nan_, hb_strength = nan_, hb_m = nan_;
      std::vector<std::string> doubts;                     ///< e.g. no peak reached
    };

    class Driver
    {
    public:
      explicit Driver(const CalibrationPlan &plan) : plan(plan), runs_dir(plan.output_directory + "/runs") {}

      int run()
      {
        fs::create_directories(runs_dir);
        print_plan();
        try
          {
            if (!plan.tensile_strength_sweep.empty())
              sweep_tensile_strength();
            if (!plan.factors.empty())
              design_and_solve();
            verify();
          }
        catch (const Interrupted &)
          {
            write_report("interrupted");
            std::cout << "calibrate: interrupted. Finished runs are kept; the same command "
                         "resumes from them.\n";
            return 130;
          }
        catch (const StageFailure &e)
          {
            failure = e.what();
            write_report("failed");
            std::cerr << "cfm calibrate: " << e.what() << "\n(report: " << plan.output_directory
                      << "/report.md)\n";
            return 1;
          }
        write_report("completed");
        std::ifstream md(plan.output_directory + "/report.md");
        std::cout << '\n' << md.rdbuf() << "\nwritten: " << plan.output_directory
                  << "/report.md, calibration.json, calibrated.prm, envelope.png\n";
        return 0;
      }

    private:
      const CalibrationPlan &plan;
      const std::string      runs_dir;
      Micro                  micro; ///< the calibrated values so far
      std::string            failure;
      std::ostringstream     md;    ///< the report's stage sections
      io::JsonObject         json;

      // --- the runs ----------------------------------------------------------

      std::vector<std::string> common(const Micro &m, const unsigned long seed) const
      {
        std::vector<std::string> s = plan.settings;
        s.push_back("Mesh/Mesh seed = " + std::to_string(seed));
        const std::string I = "Interface " + plan.interface_name + "/";
        if (std::isfinite(m.tensile))
          s.push_back(I + "Tensile strength [MPa] = " + exact(m.tensile));
        if (std::isfinite(m.cohesion))
          s.push_back(I + "Cohesion [MPa] = " + exact(m.cohesion));
        if (std::isfinite(m.friction))
          s.push_back(I + "Friction angle [deg] = " + exact(m.friction));
        return s;
      }

      LabRun brazilian_run(const std::string &id, const Micro &m, const unsigned long seed) const
      {
        return {id, plan.brazilian_scene, common(m, seed)};
      }

      LabRun compression_run(const std::string &id, const Micro &m, const unsigned long seed,
                             const double sigma3) const
      {
        auto s = common(m, seed);
        if (sigma3 > 0)
          {
            const std::string p = exact(sigma3 * 1e6) + " * min(t / " +
                                  exact(std::max(plan.confinement_ramp, 1e-30)) + ", 1)";
            for (const auto &b : plan.confining_boundaries)
              {
                s.push_back("Boundary " + b + "/Type = pressure");
                s.push_back("Boundary " + b + "/Pressure [Pa] = " + p);
              }
            s.push_back("Monitor compression/Confining pressure [Pa] = " + exact(sigma3 * 1e6));
          }
        return {id + "_s" + number(sigma3), plan.compression_scene, s};
      }

      /// The runs of one specimen set (`with_brazilian`, compression at every
      /// confinement), appended to `runs`.
      void add_specimen(std::vector<LabRun> &runs, const std::string &id, const Micro &m,
                        const unsigned long seed, const bool with_brazilian) const
      {
        if (with_brazilian)
          runs.push_back(brazilian_run(id + "_bts", m, seed));
        if (!plan.compression_scene.empty())
          for (const double s3 : plan.confinements)
            runs.push_back(compression_run(id, m, seed, s3));
      }

      static void require_completed(const LabRun &run, const LabResult &r)
      {
        if (!r.completed)
          throw StageFailure("run '" + run.id + "' did not complete (" + r.status + "); its log: " + r.log);
      }

      /// Reads a specimen set's results back (the runs add_specimen made, from
      /// position `first` on).
      Specimen specimen(const std::vector<LabRun> &runs, const std::vector<LabResult> &results,
                        std::size_t first, const bool with_brazilian,
                        const bool with_compression = true) const
      {
        Specimen s;
        if (with_brazilian)
          {
            require_completed(runs[first], results[first]);
            s.bts = results[first].number("brazilian.BTS_Pa") * 1e-6;
            if (std::isnan(s.bts))
              throw StageFailure("run '" + runs[first].id + "': no 'brazilian' monitor in its summary "
                                 "(add it to the scene's Monitors)");
            if (results[first].number("brazilian.peak_reached") == 0)
              s.doubts.push_back(runs[first].id + ": the force had not fallen from its peak at the end "
                                 "(BTS may be low: lengthen the run)");
            ++first;
          }
        if (plan.compression_scene.empty() || !with_compression)
          return s;
        double lowest = 1e300;
        for (std::size_t c = 0; c < plan.confinements.size(); ++c)
          {
            const auto &run = runs[first + c];
            const auto &r   = results[first + c];
            require_completed(run, r);
            const double peak = r.number("compression.peak_axial_stress_Pa") * 1e-6;
            if (std::isnan(peak))
              throw StageFailure("run '" + run.id + "': no 'compression' monitor in its summary "
                                 "(add it to the scene's Monitors)");
            if (r.number("compression.peak_reached") == 0)
              s.doubts.push_back(run.id + ": no peak, the stress still rose at the end (sigma_1 is a "
                                 "lower bound: lengthen the run)");
            s.sigma3.push_back(plan.confinements[c]);
            s.sigma1.push_back(peak);
            if (plan.confinements[c] == 0)
              s.ucs = peak;
            if (plan.confinements[c] < lowest)
              {
                lowest    = plan.confinements[c];
                s.modulus = r.number("compression.youngs_modulus_Pa") * 1e-9;
                s.poisson = r.number("compression.poissons_ratio");
              }
          }
        if (s.sigma3.size() >= 2)
          {
            try
              {
                const auto mc = mohr_coulomb_fit(s.sigma3, s.sigma1);
                s.cohesion    = mc.cohesion;
                s.friction    = mc.friction_angle_degrees();
              }
            catch (const std::invalid_argument &e)
              {
                // q <= 1: the strength does not rise with confinement. As a
                // response of the design the line still counts (phi < 0 or = 0 is
                // where the surface goes, and leaving the point out would bias
                // it); as a rock property it is doubtful.
                const auto   line = least_squares_line(s.sigma3, s.sigma1);
                const double q    = line.slope;
                if (q > 0)
                  {
                    s.cohesion = line.intercept / (2 * std::sqrt(q));
                    s.friction = degrees(std::asin((q - 1) / (q + 1)));
                  }
                s.doubts.push_back(std::string("Mohr-Coulomb: ") + e.what() + "; taken as phi = " +
                                   number(s.friction, 3) + " deg");
              }
            try
              {
                const auto hb  = hoek_brown_fit(s.sigma3, s.sigma1);
                s.hb_strength = hb.intact_strength;
                s.hb_m        = hb.m_i;
              }
            catch (const std::invalid_argument &)
              {
              }
          }
        return s;
      }

      // --- the stages --------------------------------------------------------

      void print_plan() const
      {
        const std::size_t per_specimen = plan.confinements.size() * !plan.compression_scene.empty();
        const std::size_t k            = plan.factors.size();
        const std::size_t sweep        = plan.tensile_strength_sweep.size() +
                                  (k == 2 && !plan.tensile_strength_sweep.empty() ? 2 : 0);
        const std::size_t points       = k == 0 ? 0 : (1u << k) + 2 * k + plan.centre_runs;
        const std::size_t design       = points * (per_specimen + (k == 3));
        const std::size_t verify       = plan.assemblages * (per_specimen + !plan.brazilian_scene.empty());
        std::cout << "calibrate: " << (plan.title.empty() ? plan.prm_file : plan.title) << "\n"
                  << "calibrate: " << sweep << " t_c sweep + " << design << " design + " << verify
                  << " verification runs = " << sweep + design + verify << " laboratory runs, in "
                  << plan.output_directory << "\n"
                  << std::flush;
      }

      void sweep_tensile_strength()
      {
        std::vector<LabRun> runs;
        for (const double t : plan.tensile_strength_sweep)
          runs.push_back(brazilian_run("sweep_tc" + number(t, 6), Micro{t, nan_, nan_}, plan.seed));
        // The thesis fixes t_c before the design because its BTS does not depend
        // on c_c and phi_c (6.2.4). Whether that holds here: two more discs at the
        // middle t_c with c_c and phi_c at the design's lower and upper bounds.
        const double t_mid = 0.5 * (*std::min_element(plan.tensile_strength_sweep.begin(), plan.tensile_strength_sweep.end()) +
                                    *std::max_element(plan.tensile_strength_sweep.begin(), plan.tensile_strength_sweep.end()));
        const std::size_t n_sweep = runs.size();
        if (plan.factors.size() == 2)
          for (const bool upper : {false, true})
            {
              Micro m{t_mid, nan_, nan_};
              m.cohesion = upper ? plan.factors[0].upper : plan.factors[0].lower;
              m.friction = upper ? plan.factors[1].upper : plan.factors[1].lower;
              runs.push_back(brazilian_run(std::string("sweep_coupling_") + (upper ? "upper" : "lower"), m, plan.seed));
            }
        const auto results = run_all(runs, runs_dir, plan.jobs, "step 1, t_c sweep");
        std::vector<double> t = plan.tensile_strength_sweep, bts;
        for (std::size_t i = 0; i < n_sweep; ++i)
          bts.push_back(specimen(runs, results, i, true, false).bts);
        // BTS = a + b t_c by least squares (Fig 6-6: linear).
        const auto   fit = least_squares_line(t, bts);
        const double a = fit.intercept, b = fit.slope, r2 = fit.r_squared;
        md << "## Step 1: t_c from the Brazilian test (Fig 6-6)\n\n| t_c [MPa] | BTS [MPa] |\n| --- | --- |\n";
        for (std::size_t i = 0; i < t.size(); ++i)
          md << "| " << number(t[i]) << " | " << number(bts[i]) << " |\n";
        md << "\nLeast squares: BTS = " << number(a) << " + " << number(b) << " t_c (R² = " << number(r2)
           << ").\n";
        io::Curve points, line, target;
        points.x = t, points.y = bts, points.line = false, points.markers = true, points.label = "runs";
        const double lo = *std::min_element(t.begin(), t.end()), hi = *std::max_element(t.begin(), t.end());
        line.x = {lo, hi}, line.y = {a + b * lo, a + b * hi}, line.label = "least squares";
        line.colour = {214, 39, 40};
        target.x = {lo, hi}, target.y = {plan.targets.tensile_strength, plan.targets.tensile_strength};
        target.label = "target BTS", target.colour = {44, 160, 44};
        io::write_plot(plan.output_directory + "/tc_sweep.png", "Brazilian strength against t_c",
                       "interface tensile strength t_c [MPa]", "BTS [MPa]", {points, line, target});
        json.add_raw("tc_sweep", io::JsonObject().add("intercept_MPa", a).add("slope", b).add("r_squared", r2).str());
        if (!(b > 0))
          throw StageFailure("step 1: the BTS does not rise with t_c (slope " + number(b) +
                             "): the sweep cannot set t_c; see tc_sweep.png");
        micro.tensile = (plan.targets.tensile_strength - a) / b;
        md << "For the target BTS " << number(plan.targets.tensile_strength) << " MPa: **t_c = "
           << number(micro.tensile) << " MPa**";
        if (micro.tensile < lo || micro.tensile > hi)
          md << " (outside the sweep " << number(lo) << "–" << number(hi)
             << " MPa: an extrapolation; widen the sweep to confirm it)";
        md << ".\n\n";
        if (!(micro.tensile > 0))
          throw StageFailure("step 1: the line gives t_c = " + number(micro.tensile) +
                             " MPa <= 0 for the target BTS; see tc_sweep.png");
        if (runs.size() > n_sweep)
          {
            const double at_mid = a + b * t_mid;
            const double low    = specimen(runs, results, n_sweep, true, false).bts;
            const double high   = specimen(runs, results, n_sweep + 1, true, false).bts;
            const double change = std::max(std::abs(low - at_mid), std::abs(high - at_mid)) / at_mid;
            md << "Does the BTS depend on c_c and φ_c (the thesis's premise for fixing t_c first)? At t_c = "
               << number(t_mid) << " MPa the line gives " << number(at_mid) << " MPa; with c_c, φ_c at the design's "
               << "lower bounds " << number(low) << " MPa, at its upper bounds " << number(high) << " MPa: "
               << number(100 * change, 2) << " %.\n\n";
            json.add_raw("tc_coupling", io::JsonObject().add("bts_on_line_MPa", at_mid).add("bts_lower_bounds_MPa", low)
                                          .add("bts_upper_bounds_MPa", high).add("relative_change", change).str());
            if (change > 0.05)
              {
                const std::string w = "the BTS moves by " + number(100 * change, 2) +
                                      " % over the design's c_c, phi_c range: t_c fixed first will miss the "
                                      "BTS once c_c, phi_c move. Calibrate all three ('Factors = tensile "
                                      "strength, cohesion, friction angle') instead";
                md << "**Warning:** " << w << ".\n\n";
                std::cerr << "cfm calibrate: warning: " << w << "\n";
              }
          }
        std::cout << "calibrate: step 1: t_c = " << number(micro.tensile) << " MPa (BTS = " << number(a)
                  << " + " << number(b) << " t_c, R^2 " << number(r2) << ")\n";
      }

      void design_and_solve()
      {
        const unsigned k      = unsigned(plan.factors.size());
        const auto     design = central_composite_design(k, plan.centre_runs);
        std::vector<CodedFactor> coded;
        for (const auto &f : plan.factors)
          coded.push_back(CodedFactor::from_bounds(f.lower, f.upper));
        const bool          with_bts = k == 3;
        std::vector<LabRun> runs;
        std::vector<std::size_t> first;
        std::vector<Micro>  micros;
        unsigned            centre = 0;
        for (std::size_t j = 0; j < design.size(); ++j)
          {
            const auto x = to_physical(coded, design[j].coded);
            Micro      m = micro;
            for (unsigned i = 0; i < k; ++i)
              (plan.factors[i].name == "tensile strength" ? m.tensile :
               plan.factors[i].name == "cohesion"         ? m.cohesion : m.friction) = x[i];
            // Each centre repeat on another assemblage (estimates the scatter).
            const unsigned long seed = plan.seed + (design[j].kind == PointKind::centre ? centre++ : 0);
            first.push_back(runs.size());
            micros.push_back(m);
            char id[32];
            std::snprintf(id, sizeof id, "design_%02zu", j + 1);
            add_specimen(runs, id, m, seed, with_bts);
          }
        const auto results = run_all(runs, runs_dir, plan.jobs, "step 2, design");
        std::vector<Specimen> specimens;
        for (std::size_t j = 0; j < design.size(); ++j)
          specimens.push_back(specimen(runs, results, first[j], with_bts));

        // The table of the design (Table 6-6's layout).
        md << "## Step 2: central composite design (Table 6-5, 6-6)\n\n| run | type |";
        for (const auto &f : plan.factors)
          md << " " << f.entry << " |";
        if (with_bts)
          md << " BTS [MPa] |";
        for (const double s3 : plan.confinements)
          md << " σ1 at σ3 = " << number(s3) << " [MPa] |";
        md << " C [MPa] | φ [deg] |\n|";
        for (std::size_t c = 0; c < 4 + k + with_bts + plan.confinements.size(); ++c)
          md << " --- |";
        md << "\n";
        std::vector<double> C, phi, bts;
        std::string         json_points = "[";
        for (std::size_t j = 0; j < design.size(); ++j)
          {
            const auto &s = specimens[j];
            const auto  x = to_physical(coded, design[j].coded);
            md << "| " << j + 1 << " | " << to_string(design[j].kind) << " |";
            for (unsigned i = 0; i < k; ++i)
              md << " " << number(x[i]) << " (" << number(design[j].coded[i], 3) << ") |";
            if (with_bts)
              md << " " << number(s.bts) << " |";
            for (const double v : s.sigma1)
              md << " " << number(v) << " |";
            md << " " << number(s.cohesion) << " | " << number(s.friction) << " |\n";
            if (std::isnan(s.cohesion))
              throw StageFailure("step 2: design run " + std::to_string(j + 1) +
                                 " gives no Mohr-Coulomb envelope (" +
                                 (s.doubts.empty() ? std::string("?") : s.doubts.back()) + ")");
            C.push_back(s.cohesion), phi.push_back(s.friction), bts.push_back(s.bts);
            io::JsonObject o;
            o.add("type", std::string(to_string(design[j].kind))).add("cohesion_MPa", s.cohesion)
              .add("friction_angle_deg", s.friction).add("bts_MPa", s.bts);
            json_points += (j ? "," : "") + o.str();
          }
        json.add_raw("design", json_points + "]");
        add_doubts(specimens);

        std::vector<QuadraticSurface> surfaces;
        std::vector<double>           targets;
        if (with_bts)
          surfaces.push_back(fit_quadratic(design, bts, "BTS")), targets.push_back(plan.targets.tensile_strength);
        surfaces.push_back(fit_quadratic(design, C, "C")), targets.push_back(plan.targets.cohesion);
        surfaces.push_back(fit_quadratic(design, phi, "phi")), targets.push_back(plan.targets.friction_angle);
        md << "\n## Step 3: response surfaces (Eq 6-17) and Newton for the targets\n\n| response | ";
        const auto terms = term_names(k);
        for (const auto &t : terms)
          md << t << " | ";
        md << "R² | residual std |\n|";
        for (std::size_t c = 0; c < terms.size() + 3; ++c)
          md << " --- |";
        md << "\n";
        for (const auto &s : surfaces)
          {
            md << "| " << s.name() << " |";
            for (const double c : s.coefficients())
              md << " " << number(c) << " |";
            md << " " << number(s.r_squared(), 3) << " | " << number(s.residual_standard_deviation(), 3) << " |\n";
          }
        const auto solution = solve_targets_from_design_points(surfaces, targets);
        if (!solution.ok())
          throw StageFailure("step 3: " + solution.message);
        const auto x = to_physical(coded, solution.coded);
        if (solution.start.empty())
          md << "\nNewton from the design centre: ";
        else
          {
            // The centre's Newton met a local minimum of |F|; say where it started.
            md << "\nNewton from the design point (";
            for (unsigned i = 0; i < k; ++i)
              md << (i ? ", " : "") << number(solution.start[i]);
            md << ") (from the centre it found no root): ";
          }
        md << solution.iterations << " iterations, coded x = (";
        for (unsigned i = 0; i < k; ++i)
          md << (i ? ", " : "") << number(solution.coded[i]);
        md << ").\n\n| factor | calibrated |\n| --- | --- |\n";
        std::string coded_json = "[";
        for (unsigned i = 0; i < k; ++i)
          {
            (plan.factors[i].name == "tensile strength" ? micro.tensile :
             plan.factors[i].name == "cohesion"         ? micro.cohesion : micro.friction) = x[i];
            md << "| " << plan.factors[i].entry << " | **" << number(x[i]) << "** |\n";
            coded_json += (i ? "," : "") + number(solution.coded[i], 17);
          }
        json.add_raw("solution_coded", coded_json + "]");
        md << "\n";
        std::cout << "calibrate: step 3: the surfaces' root at coded (";
        for (unsigned i = 0; i < k; ++i)
          std::cout << (i ? ", " : "") << number(solution.coded[i]);
        std::cout << ")\n";
      }

      void verify()
      {
        std::vector<LabRun>      runs;
        std::vector<std::size_t> first;
        const bool               with_bts = !plan.brazilian_scene.empty();
        for (unsigned a = 0; a < plan.assemblages; ++a)
          {
            first.push_back(runs.size());
            add_specimen(runs, "verify_" + std::to_string(a + 1), micro, plan.seed + 1000 + a, with_bts);
          }
        const auto results = run_all(runs, runs_dir, plan.jobs, "step 4, verification");
        std::vector<Specimen> specimens;
        for (unsigned a = 0; a < plan.assemblages; ++a)
          specimens.push_back(specimen(runs, results, first[a], with_bts));

        struct Property
        {
          const char *name, *unit;
          double      target;
          double Specimen::*value;
          bool        calibrated; ///< a response the procedure set (else compared only)
        };
        // Without a design or a sweep every property is a comparison (cfm
        // reproduce); otherwise the responses are the calibrated ones.
        const bool compare_all = plan.factors.empty() && plan.tensile_strength_sweep.empty();
        const bool bts_set     = !plan.tensile_strength_sweep.empty() || plan.factors.size() == 3;
        const bool envelope_set = !plan.factors.empty();
        const std::vector<Property> properties{
          {"E", "GPa", plan.targets.youngs_modulus, &Specimen::modulus, compare_all},
          {"ν", "", plan.targets.poissons_ratio, &Specimen::poisson, compare_all},
          {"BTS", "MPa", plan.targets.tensile_strength, &Specimen::bts, compare_all || bts_set},
          {"UCS", "MPa", plan.targets.uniaxial_strength, &Specimen::ucs, compare_all},
          {"C", "MPa", plan.targets.cohesion, &Specimen::cohesion, compare_all || envelope_set},
          {"φ", "deg", plan.targets.friction_angle, &Specimen::friction, compare_all || envelope_set},
          {"Hoek-Brown σ_ci", "MPa", nan_, &Specimen::hb_strength, false},
          {"Hoek-Brown m_i", "", nan_, &Specimen::hb_m, false}};
        md << "## Verification on " << plan.assemblages << " fresh assemblages (Table 6-8's layout)\n\n"
           << "Micro-parameters: t_c " << (std::isfinite(micro.tensile) ? number(micro.tensile) + " MPa" : "the scenes'")
           << ", c_c " << (std::isfinite(micro.cohesion) ? number(micro.cohesion) + " MPa" : "the scenes'")
           << ", φ_c " << (std::isfinite(micro.friction) ? number(micro.friction) + "°" : "the scenes'") << ".\n\n"
           << "| property | " << plan.target_source << " | cfm mean | std | relative error | verdict | ";
        for (unsigned a = 0; a < plan.assemblages; ++a)
          md << "seed " << plan.seed + 1000 + a << " | ";
        md << "\n|";
        for (unsigned c = 0; c < 6 + plan.assemblages; ++c)
          md << " --- |";
        md << "\n";
        io::JsonObject verification;
        for (const auto &p : properties)
          {
            std::vector<double> v;
            for (const auto &s : specimens)
              if (std::isfinite(s.*p.value))
                v.push_back(s.*p.value);
            if (v.empty())
              continue;
            const double mean = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
            double       ss   = 0;
            for (const double x : v)
              ss += (x - mean) * (x - mean);
            const double std_ = v.size() > 1 ? std::sqrt(ss / double(v.size() - 1)) : nan_;
            const double rel  = std::isfinite(p.target) ? (mean - p.target) / p.target : nan_;
            md << "| " << p.name << (*p.unit ? std::string(" [") + p.unit + "]" : "") << " | " << number(p.target)
               << " | " << number(mean) << " | " << number(std_, 2) << " | "
               << (std::isfinite(rel) ? number(100 * rel, 2) + " %" : "—") << " | "
               // Within the scatter: no further than two standard deviations of
               // one assemblage from the target.
               << (!std::isfinite(rel) ? "" :
                   !p.calibrated         ? "not calibrated" :
                   std::abs(mean - p.target) <= 2 * (std::isfinite(std_) ? std_ : 0.0) ? "within scatter" :
                                                                                         "**missed**")
               << " | ";
            for (const auto &s : specimens)
              md << number(s.*p.value) << " | ";
            md << "\n";
            verification.add_raw(p.name, io::JsonObject().add("target", p.target).add("mean", mean)
                                           .add("std", std_).add("relative_error", rel).str());
          }
        json.add_raw("verification", verification.str());
        add_doubts(specimens);
        envelope(specimens);
        std::ofstream prm(plan.output_directory + "/calibrated.prm");
        prm << "# Written by cfm calibrate from " << plan.prm_file << "\nsubsection Interface "
            << plan.interface_name << "\n";
        if (std::isfinite(micro.tensile))
          prm << "  set Tensile strength [MPa] = " << number(micro.tensile, 6) << "\n";
        if (std::isfinite(micro.cohesion))
          prm << "  set Cohesion [MPa]         = " << number(micro.cohesion, 6) << "\n";
        if (std::isfinite(micro.friction))
          prm << "  set Friction angle [deg]   = " << number(micro.friction, 6) << "\n";
        prm << "end\n";
      }

      /// envelope.png: every verification specimen's (sigma_3, sigma_1) points, the
      /// Mohr-Coulomb line and the Hoek-Brown curve fitted to all of them.
      void envelope(const std::vector<Specimen> &specimens)
      {
        std::vector<double> s3, s1;
        for (const auto &s : specimens)
          s3.insert(s3.end(), s.sigma3.begin(), s.sigma3.end()), s1.insert(s1.end(), s.sigma1.begin(), s.sigma1.end());
        if (std::set<double>(s3.begin(), s3.end()).size() < 2)
          return;
        io::Curve points, mc_line, hb_curve;
        points.x = s3, points.y = s1, points.line = false, points.markers = true, points.label = "runs";
        const double hi = *std::max_element(s3.begin(), s3.end()) * 1.25;
        std::string  caption;
        try
          {
            const auto mc = mohr_coulomb_fit(s3, s1);
            mc_line.x = {0, hi}, mc_line.y = {mc.uniaxial_strength, mc.uniaxial_strength + mc.slope * hi};
            mc_line.colour = {214, 39, 40};
            mc_line.label  = "Mohr-Coulomb C " + number(mc.cohesion, 3) + " MPa, phi " +
                            number(mc.friction_angle_degrees(), 3) + " deg";
            json.add_raw("envelope_mohr_coulomb", io::JsonObject().add("cohesion_MPa", mc.cohesion)
                                                    .add("friction_angle_deg", mc.friction_angle_degrees())
                                                    .add("uniaxial_strength_MPa", mc.uniaxial_strength)
                                                    .add("r_squared", mc.r_squared).str());
          }
        catch (const std::invalid_argument &)
          {
          }
        try
          {
            const auto hb = hoek_brown_fit(s3, s1);
            for (int i = 0; i <= 40; ++i)
              {
                const double x = hi * i / 40.0;
                hb_curve.x.push_back(x);
                hb_curve.y.push_back(x + hb.intact_strength * std::sqrt(std::max(0.0, hb.m_i * x / hb.intact_strength + 1)));
              }
            hb_curve.colour = {44, 160, 44};
            hb_curve.label  = "Hoek-Brown sigma_ci " + number(hb.intact_strength, 3) + " MPa, m_i " + number(hb.m_i, 3);
            json.add_raw("envelope_hoek_brown", io::JsonObject().add("intact_strength_MPa", hb.intact_strength)
                                                  .add("m_i", hb.m_i).add("r_squared", hb.r_squared).str());
          }
        catch (const std::invalid_argument &)
          {
          }
        io::write_plot(plan.output_directory + "/envelope.png", "Strength envelope (verification runs)",
                       "confining stress sigma_3 [MPa]", "peak axial stress sigma_1 [MPa]",
                       {points, mc_line, hb_curve});
        md << "\n![strength envelope](envelope.png)\n";
      }

      void add_doubts(const std::vector<Specimen> &specimens)
      {
        bool any = false;
        for (const auto &s : specimens)
          for (const auto &d : s.doubts)
            {
              md << (any ? "" : "\nDoubts:\n") << "- " << d << "\n";
              std::cerr << "cfm calibrate: warning: " << d << "\n";
              any = true;
            }
        md << "\n";
      }

      void write_report(const std::string &status)
      {
        std::ofstream out(plan.output_directory + "/report.md");
        out << "# Calibration: " << (plan.title.empty() ? plan.prm_file : plan.title) << "\n\n"
            << "From `" << plan.prm_file << "`; status: **" << status << "**"
            << (failure.empty() ? "" : " — " + failure) << ". Each run's files are in runs/.\n\n"
            << md.str();
        io::JsonObject j;
        j.add("calibration", plan.prm_file).add("status", status);
        if (!failure.empty())
          j.add("message", failure);
        j.add("tensile_strength_MPa", micro.tensile).add("cohesion_MPa", micro.cohesion)
          .add("friction_angle_deg", micro.friction);
        std::ofstream(plan.output_directory + "/calibration.json")
          << j.str().substr(0, j.str().rfind('}')) << (json.str().size() > 2 ? "," + json.str().substr(1) : "}")
          << "\n";
      }
    };
  } // namespace

  int calibrate(const CalibrationPlan &plan)
  {
    try
      {
        return Driver(plan).run();
      }
    catch (const std::exception &e)
      {
        std::cerr << "cfm calibrate: error: " << e.what() << "\n";
        return 1;
      }
  }
} // namespace cfm::calibration
