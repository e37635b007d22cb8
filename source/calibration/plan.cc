// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The calibration parameter file (deal.II's ParameterHandler): read, checked
// against what the procedure needs, and every scene it names read once as a
// scene, so that a mistake is found before hours of runs and not after.
#include <cfm/calibration/calibrate.h>
#include <cfm/io/scene.h>

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace cfm::calibration
{
  namespace
  {
    using dealii::ParameterHandler;
    using dealii::Patterns::Anything;
    using dealii::Patterns::Double;
    using dealii::Patterns::Integer;
    namespace fs = std::filesystem;

    constexpr double nan = std::numeric_limits<double>::quiet_NaN();

    struct Raw
    {
      std::string title, output, interface_name, source, settings;
      int         jobs = 0, seed = 1;
      std::string bts, ucs, cohesion, friction, modulus, poisson;
      std::string brazilian, sweep;
      std::string compression, confinements = "0", boundaries = "left, right";
      double      ramp = 2e-4;
      std::string factors, tensile_range, cohesion_range, friction_range;
      int         centre_runs = 5, assemblages = 5;
    };

    void declare(ParameterHandler &prm, Raw &r)
    {
      prm.enter_subsection("Calibration");
      prm.add_parameter("Title", r.title, "A line for the report.", Anything());
      prm.add_parameter("Output directory", r.output,
                        "Where the calibration writes (relative to this file); empty: "
                        "output/calibrate/<this file's name> in the working directory. Each "
                        "run has its directory under runs/; runs done there before are kept.", Anything());
      prm.add_parameter("Parallel runs", r.jobs,
                        "How many laboratory runs at a time; 0: one per core.", Integer(0));
      prm.add_parameter("Interface", r.interface_name,
                        "The scenes' interface whose t_c, c_c and phi_c are calibrated (the "
                        "<name> of their 'subsection Interface <name>').", Anything());
      prm.add_parameter("Mesh seed", r.seed,
                        "The design runs' random assemblage ('Mesh seed' of the scenes). "
                        "Repeated centre runs take the next seeds, the verification seeds "
                        "from 1000 + this one on.", Integer(1));
      prm.add_parameter("Target source", r.source,
                        "Where the targets come from, for the report (e.g. 'Table 6-1').", Anything());
      prm.add_parameter("Settings", r.settings,
                        "Entries set over every run, separated by ';': 'Path/Entry = "
                        "value; ...' as cfm run --set takes them.", Anything());
      prm.leave_subsection();
      prm.enter_subsection("Targets");
      const char *unset = "Empty: not given.";
      prm.add_parameter("Tensile strength [MPa]", r.bts,
                        std::string("The rock's BTS: the target of the t_c sweep, or a "
                                    "response when t_c is a factor. ") + unset, Anything());
      prm.add_parameter("Uniaxial strength [MPa]", r.ucs, std::string("Reported only. ") + unset, Anything());
      prm.add_parameter("Cohesion [MPa]", r.cohesion,
                        std::string("C of the Mohr-Coulomb envelope: a response. ") + unset, Anything());
      prm.add_parameter("Friction angle [deg]", r.friction,
                        std::string("phi of the envelope: a response. ") + unset, Anything());
      prm.add_parameter("Young's modulus [GPa]", r.modulus, std::string("Reported only. ") + unset, Anything());
      prm.add_parameter("Poisson's ratio", r.poisson, std::string("Reported only. ") + unset, Anything());
      prm.leave_subsection();
      prm.enter_subsection("Brazilian test");
      prm.add_parameter("Scene", r.brazilian,
                        "A Brazilian-disc scene with the 'brazilian' monitor (relative to this "
                        "file); empty: none.", Anything());
      prm.add_parameter("Tensile strength sweep [MPa]", r.sweep,
                        "The interface t_c values of step 1 (the thesis: 1x..4x the BTS); "
                        "empty: t_c is not swept.", Anything());
      prm.leave_subsection();
      prm.enter_subsection("Compression test");
      prm.add_parameter("Scene", r.compression,
                        "A compression scene with the 'compression' monitor (relative to this "
                        "file); empty: none. Its platens should start after the "
                        "confinement ramp.", Anything());
      prm.add_parameter("Confining pressures [MPa]", r.confinements,
                        "sigma_3 of the runs at each design point (0: uniaxial).", Anything());
      prm.add_parameter("Confining boundaries", r.boundaries,
                        "The scene's boundaries that take the confining pressure.", Anything());
      prm.add_parameter("Confinement ramp [s]", r.ramp,
                        "The confining pressure rises linearly to sigma_3 over this time.", Double(0));
      prm.leave_subsection();
      prm.enter_subsection("Design");
      prm.add_parameter("Factors", r.factors,
                        "Empty (no design: verification only), 'cohesion, friction angle' "
                        "(responses C, phi; thesis 6.2.4) or 'tensile strength, cohesion, "
                        "friction angle' (responses BTS, C, phi; thesis 7.2.2).", Anything());
      prm.add_parameter("Tensile strength range [MPa]", r.tensile_range,
                        "t_c at coded -1 and +1: 'lower, upper'.", Anything());
      prm.add_parameter("Cohesion range [MPa]", r.cohesion_range,
                        "c_c at coded -1 and +1 (Table 6-3: 30.5, 91.5).", Anything());
      prm.add_parameter("Friction angle range [deg]", r.friction_range,
                        "phi_c at coded -1 and +1.", Anything());
      prm.add_parameter("Centre runs", r.centre_runs,
                        "Repeats of the design centre, each on another assemblage (Table "
                        "6-5: 5).", Integer(1));
      prm.leave_subsection();
      prm.enter_subsection("Verification");
      prm.add_parameter("Assemblages", r.assemblages,
                        "Fresh random assemblages the result is verified on (Table 6-8: 5).", Integer(1));
      prm.leave_subsection();
    }

    std::vector<std::string> split(const std::string &s, const char separator)
    {
      std::vector<std::string> out;
      std::stringstream        in(s);
      for (std::string item; std::getline(in, item, separator);)
        {
          const auto b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
          if (b != std::string::npos)
            out.push_back(item.substr(b, e - b + 1));
        }
      return out;
    }
  } // namespace

  std::string documented_calibration_parameters()
  {
    ParameterHandler prm;
    Raw              r;
    declare(prm, r);
    std::ostringstream out;
    prm.print_parameters(out, ParameterHandler::PRM);
    return out.str();
  }

  CalibrationPlan read_calibration(const std::string &prm_file, const std::string &output_override)
  {
    auto fail = [&](const std::string &where, const std::string &what) {
      return io::InputError("'" + prm_file + "'" + (where.empty() ? "" : ", " + where) + ": " + what);
    };
    if (!fs::is_regular_file(prm_file))
      throw io::InputError("cannot open calibration file '" + prm_file + "'");
    ParameterHandler prm;
    Raw              r;
    declare(prm, r);
    try
      {
        std::ifstream in(prm_file);
        prm.parse_input(in, prm_file, "", false);
      }
    catch (const dealii::ExceptionBase &e)
      {
        std::ostringstream text;
        e.print_info(text);
        std::string what = text.str();
        what.erase(0, what.find_first_not_of(" \n"));
        what.erase(what.find_last_not_of(" \n") + 1);
        throw io::InputError("'" + prm_file + "': " + what +
                             " (run './cfm calibrate --help-parameters' for every entry)");
      }
    const fs::path base = fs::absolute(prm_file).parent_path();
    auto resolve = [&](const std::string &p) {
      return p.empty() ? p : (fs::path(p).is_absolute() ? fs::path(p) : base / p).lexically_normal().string();
    };
    auto number = [&](const std::string &text, const std::string &where) {
      if (text.empty())
        return nan;
      try
        {
          std::size_t used = 0;
          const double v   = std::stod(text, &used);
          if (used == text.size() && std::isfinite(v))
            return v;
        }
      catch (const std::exception &)
        {
        }
      throw fail(where, "'" + text + "' is not a number (leave it empty if not given)");
    };
    auto numbers = [&](const std::string &text, const std::string &where) {
      std::vector<double> out;
      for (const auto &item : split(text, ','))
        out.push_back(number(item, where));
      return out;
    };

    CalibrationPlan p;
    p.prm_file       = prm_file;
    p.title          = r.title;
    p.interface_name = r.interface_name;
    p.target_source  = r.source.empty() ? "the rock's laboratory values" : r.source;
    p.jobs           = unsigned(r.jobs);
    p.seed           = (unsigned long)r.seed;
    p.centre_runs    = unsigned(r.centre_runs);
    p.assemblages    = unsigned(r.assemblages);
    p.settings       = split(r.settings, ';');
    for (const auto &s : p.settings)
      try
        {
          io::parse_setting(s);
        }
      catch (const io::InputError &e)
        {
          throw fail("subsection 'Calibration', entry 'Settings'", e.what());
        }
    p.output_directory =
      !output_override.empty() ? fs::absolute(output_override).lexically_normal().string() :
      r.output.empty()         ? (fs::current_path() / "output" / "calibrate" / fs::path(prm_file).stem()).string() :
                                 resolve(r.output);
    const std::string T = "subsection 'Targets', entry ";
    p.targets = {number(r.bts, T + "'Tensile strength [MPa]'"),
                 number(r.ucs, T + "'Uniaxial strength [MPa]'"),
                 number(r.cohesion, T + "'Cohesion [MPa]'"),
                 number(r.friction, T + "'Friction angle [deg]'"),
                 number(r.modulus, T + "'Young's modulus [GPa]'"),
                 number(r.poisson, T + "'Poisson's ratio'")};
    p.brazilian_scene   = resolve(r.brazilian);
    p.compression_scene = resolve(r.compression);
    p.tensile_strength_sweep = numbers(r.sweep, "subsection 'Brazilian test', entry 'Tensile strength sweep [MPa]'");
    p.confinements = numbers(r.confinements, "subsection 'Compression test', entry 'Confining pressures [MPa]'");
    p.confining_boundaries = split(r.boundaries, ',');
    p.confinement_ramp     = r.ramp;

    if (p.interface_name.empty())
      throw fail("subsection 'Calibration', entry 'Interface'",
                 "name the scenes' interface to calibrate (e.g. 'rock-rock')");
    if (p.brazilian_scene.empty() && p.compression_scene.empty())
      throw fail("", "give a 'Scene' in subsection 'Brazilian test' or 'Compression test' (or both)");
    for (const auto &[scene, section] :
         {std::pair{p.brazilian_scene, "Brazilian test"}, std::pair{p.compression_scene, "Compression test"}})
      if (!scene.empty() && !fs::is_regular_file(scene))
        throw fail(std::string("subsection '") + section + "', entry 'Scene'",
                   "'" + scene + "' does not exist");

    // Step 1: the t_c sweep.
    const std::string sweep_entry = "subsection 'Brazilian test', entry 'Tensile strength sweep [MPa]'";
    if (!p.tensile_strength_sweep.empty())
      {
        if (p.brazilian_scene.empty())
          throw fail(sweep_entry, "a sweep needs the Brazilian test's 'Scene'");
        if (std::isnan(p.targets.tensile_strength))
          throw fail(sweep_entry, "a sweep needs the target 'Tensile strength [MPa]' in subsection 'Targets'");
        if (std::set<double>(p.tensile_strength_sweep.begin(), p.tensile_strength_sweep.end()).size() < 2 ||
            *std::min_element(p.tensile_strength_sweep.begin(), p.tensile_strength_sweep.end()) <= 0)
          throw fail(sweep_entry, "needs at least 2 distinct values > 0 for the line BTS(t_c)");
      }

    // Step 2: the design.
    const std::string D = "subsection 'Design', entry ";
    const auto        names = split(r.factors, ',');
    const std::vector<std::vector<std::string>> allowed{
      {}, {"cohesion", "friction angle"}, {"tensile strength", "cohesion", "friction angle"}};
    if (std::find(allowed.begin(), allowed.end(), names) == allowed.end())
      throw fail(D + "'Factors'", "'" + r.factors +
                                    "' is not one of: empty, 'cohesion, friction angle', "
                                    "'tensile strength, cohesion, friction angle'");
    for (const auto &n : names)
      {
        FactorSpec f;
        f.name               = n;
        const bool tensile   = n == "tensile strength", cohesion = n == "cohesion";
        f.entry              = tensile ? "Tensile strength [MPa]" : cohesion ? "Cohesion [MPa]" : "Friction angle [deg]";
        const std::string re = tensile ? "'Tensile strength range [MPa]'" :
                               cohesion ? "'Cohesion range [MPa]'" : "'Friction angle range [deg]'";
        const auto range = numbers(tensile ? r.tensile_range : cohesion ? r.cohesion_range : r.friction_range, D + re);
        if (range.size() != 2 || !(range[0] < range[1]) || range[0] <= 0)
          throw fail(D + re, "needs 'lower, upper' with 0 < lower < upper (the factor at coded -1 and +1)");
        f.lower = range[0], f.upper = range[1];
        // The star points reach alpha = (2^k)^(1/4) steps from the centre.
        const double alpha = std::pow(std::pow(2.0, double(names.size())), 0.25);
        const double centre = 0.5 * (f.lower + f.upper), step = 0.5 * (f.upper - f.lower);
        if (centre - alpha * step <= 0)
          throw fail(D + re, "the star point centre - alpha step = " + std::to_string(centre - alpha * step) +
                               " is not > 0 (alpha = " + std::to_string(alpha) + "): narrow the range");
        if (!tensile && !cohesion && centre + alpha * step >= 90)
          throw fail(D + re, "the star point centre + alpha step reaches 90 deg: narrow the range");
        p.factors.push_back(f);
      }
    const bool swept = !p.tensile_strength_sweep.empty();
    if (!p.factors.empty())
      {
        if (p.compression_scene.empty())
          throw fail(D + "'Factors'", "the responses C and phi need the compression test's 'Scene'");
        if (std::isnan(p.targets.cohesion) || std::isnan(p.targets.friction_angle))
          throw fail(D + "'Factors'", "the design needs the targets 'Cohesion [MPa]' and "
                                      "'Friction angle [deg]' in subsection 'Targets'");
        if (p.factors.size() == 3)
          {
            if (p.brazilian_scene.empty() || std::isnan(p.targets.tensile_strength))
              throw fail(D + "'Factors'", "with t_c a factor, BTS is a response: give the Brazilian "
                                          "test's 'Scene' and the target 'Tensile strength [MPa]'");
            if (swept)
              throw fail(sweep_entry, "t_c is a design factor: leave the sweep empty");
          }
      }
    if (!p.compression_scene.empty())
      {
        const std::set<double> distinct(p.confinements.begin(), p.confinements.end());
        const std::string      C = "subsection 'Compression test', entry 'Confining pressures [MPa]'";
        if (p.confinements.empty() || *distinct.begin() < 0)
          throw fail(C, "needs one or more pressures >= 0");
        if (distinct.size() != p.confinements.size())
          throw fail(C, "a pressure is listed twice");
        if ((!std::isnan(p.targets.cohesion) || !std::isnan(p.targets.friction_angle)) && distinct.size() < 2)
          throw fail(C, "C and phi need at least 2 confinements (a line sigma_1(sigma_3))");
        if (*distinct.rbegin() > 0 && p.confining_boundaries.empty())
          throw fail("subsection 'Compression test', entry 'Confining boundaries'",
                     "name the boundaries that take the confining pressure");
      }

    // Every scene read once as it will run (the design's first settings), so that
    // a wrong name fails now: the interface and each boundary must be the
    // scene's own subsections, not new ones.
    auto check_scene = [&](const std::string &scene, const std::string &section, const bool confined) {
      std::ifstream     in(scene);
      std::stringstream text;
      text << in.rdbuf();
      const std::string where = "subsection '" + section + "', entry 'Scene'";
      if (text.str().find("subsection Interface " + p.interface_name) == std::string::npos)
        throw fail("subsection 'Calibration', entry 'Interface'",
                   "'" + scene + "' has no 'subsection Interface " + p.interface_name + "'");
      if (confined)
        for (const auto &b : p.confining_boundaries)
          if (text.str().find("subsection Boundary " + b) == std::string::npos)
            throw fail("subsection 'Compression test', entry 'Confining boundaries'",
                       "'" + scene + "' has no 'subsection Boundary " + b + "'");
      std::vector<io::Setting> settings;
      for (const auto &s : p.settings)
        settings.push_back(io::parse_setting(s));
      try
        {
          (void)io::read_scene(scene, (fs::temp_directory_path() / "cfm-calibrate-check").string(), settings);
        }
      catch (const io::InputError &e)
        {
          throw fail(where, std::string("the scene does not read: ") + e.what());
        }
    };
    if (!p.brazilian_scene.empty())
      check_scene(p.brazilian_scene, "Brazilian test", false);
    if (!p.compression_scene.empty())
      check_scene(p.compression_scene, "Compression test", *std::max_element(p.confinements.begin(), p.confinements.end()) > 0);
    return p;
  }
} // namespace cfm::calibration
