// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// `cfm calibrate`: the thesis's calibration procedure (Ch. 6, 7; spec §7) as one
// command. A calibration parameter file names the rock's targets, the laboratory
// scenes (a Brazilian disc, a compression specimen) and the factors' ranges; the
// driver runs the scenes as separate processes (up to the cores, resumable), then
//   1. t_c: Brazilian runs over a t_c sweep, a linear fit, t_c for the rock's BTS;
//   2. a central composite design in the factors (2 or 3 of t_c, c_c, phi_c), each
//      point a set of compression runs at the confinements (and a Brazilian run
//      when t_c is a factor); Mohr-Coulomb C, phi per point;
//   3. quadratic response surfaces, Newton for the targets (design.h);
//   4. verification on fresh random assemblages: mean, std and relative error of
//      E, nu, BTS, UCS, C, phi (Table 6-8's layout), with the strength envelope.
// With no factors and no sweep only step 4 runs: that is `cfm reproduce R3`
// (Table 6-7's micro-parameters against Table 6-8).
#pragma once

#include <map>
#include <string>
#include <vector>

namespace cfm::calibration
{
  /// One laboratory run: a scene with entries set over it (`cfm run --set`).
  struct LabRun
  {
    std::string              id;       ///< its directory under runs/, unique
    std::string              scene;    ///< the scene's parameter file
    std::vector<std::string> settings; ///< "Path/Entry = value"
  };

  /// What a finished run reported: its summary.json flattened to numbers
  /// ("compression.peak_axial_stress_Pa"; true/false as 1/0).
  struct LabResult
  {
    bool                          completed = false;
    std::string                   status;  ///< summary's status, or why there is none
    std::string                   log;     ///< the run's log file
    double                        seconds = 0;
    std::map<std::string, double> values;
    double number(const std::string &key) const; ///< NaN when absent
  };

  /// Runs `runs` as `cfm-solver run SCENE --output RUNS_DIR/ID --quiet --set ...`,
  /// `jobs` at a time. A run whose directory holds a completed summary.json and
  /// the same settings (settings.txt) is not run again: an interrupted calibration
  /// resumes where it stopped. Prints one progress line per finished run with the
  /// ETA. Stops launching on SIGINT/SIGTERM (the running ones finish their step
  /// and write their summary) and then throws Interrupted.
  std::vector<LabResult> run_all(const std::vector<LabRun> &runs, const std::string &runs_dir,
                                 unsigned jobs, const std::string &stage);

  struct Interrupted : std::exception
  {
    const char *what() const noexcept override { return "interrupted"; }
  };

  /// A factor of the design: an entry of the interface's subsection and its
  /// range (coded -1 and +1, Tables 6-3, 6-11, 7-2).
  struct FactorSpec
  {
    std::string name;  ///< "tensile strength", "cohesion", "friction angle"
    std::string entry; ///< "Tensile strength [MPa]", ...
    double      lower = 0, upper = 0;
  };

  /// Targets and reported properties in the units the report prints (MPa, GPa,
  /// deg); NaN: not given.
  struct Targets
  {
    double tensile_strength, uniaxial_strength, cohesion, friction_angle, youngs_modulus,
      poissons_ratio;
  };

  /// A calibration parameter file, read and checked (plan.cc, deal.II's
  /// ParameterHandler). Paths are absolute.
  struct CalibrationPlan
  {
    std::string              prm_file, title, output_directory, interface_name, target_source;
    unsigned                 jobs = 0; ///< 0: the cores
    unsigned long            seed = 1; ///< the design's assemblage; others count from it
    Targets                  targets{};
    std::string              brazilian_scene;          ///< empty: no Brazilian test
    std::vector<double>      tensile_strength_sweep;   ///< [MPa] step 1; empty: none
    std::string              compression_scene;        ///< empty: no compression test
    std::vector<double>      confinements;             ///< [MPa]
    std::vector<std::string> confining_boundaries;
    double                   confinement_ramp = 2e-4;  ///< [s]
    std::vector<FactorSpec>  factors;                  ///< 0, 2 or 3
    unsigned                 centre_runs = 5;
    unsigned                 assemblages = 5;          ///< verification
    std::vector<std::string> settings;                 ///< over every run
  };

  /// Reads and checks a calibration file; throws io::InputError naming the file,
  /// the entry and what is allowed.
  CalibrationPlan read_calibration(const std::string &prm_file, const std::string &output_override);

  /// The documented calibration file (every entry, its default and meaning).
  std::string documented_calibration_parameters();

  /// Runs a calibration; writes OUTPUT/calibration.json, report.md, calibrated.prm
  /// (the interface subsection to paste), tc_sweep.png, envelope.png. Returns the
  /// process exit code (0 done, 1 a stage failed or a target is out of reach, 2
  /// bad input, 130 interrupted).
  int calibrate(const CalibrationPlan &plan);
} // namespace cfm::calibration
