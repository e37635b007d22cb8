// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// A scene: everything a run needs, read from a .prm file and validated. Holds no
// deal.II type so that the rest of the code can include it cheaply.
#pragma once

#include <cfm/dynamics/explicit_solver.h>
#include <cfm/dynamics/prestress.h>
#include <cfm/io/output.h>
#include <cfm/io/probes.h>
#include <cfm/laws/micro_parameters.h>
#include <cfm/model/model.h>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace cfm::io
{
  /// Bad input: the message names the file, the entry and what is allowed.
  struct InputError : std::runtime_error
  {
    using std::runtime_error::runtime_error;
  };

  struct OutputSettings
  {
    std::string directory;          ///< where the run writes
    double      series_interval = 0;///< [s] time-series sampling; 0 = end time / 200
    double      field_interval  = 0;///< [s] field frames; 0 = end time / 20
    double      checkpoint_interval = 0; ///< [s] between checkpoints; 0 = none
    bool        write_fields    = true;
    FieldSelection fields;          ///< what a frame holds (`Fields`)
    FieldFormat    field_format = FieldFormat::vtu; ///< `Field format`
  };

  /// A monitor the scene lists (`subsection Output`, `Monitors`) with its
  /// parameters (`subsection Monitor <name>`), every declared one by value.
  struct MonitorRequest
  {
    std::string                        name;
    std::map<std::string, std::string> values;
  };

  struct Scene
  {
    std::string prm_file;
    std::string title;
    std::string mesh_file;    ///< .msh or .geo, resolved relative to the prm file
    /// `Geometry parameters`: numbers a .geo reads (gmsh -setnumber).
    std::vector<std::pair<std::string, double>> geometry_parameters;
    double      length_unit = 1;
    double      particle_spacing = 0; ///< > 0: the particle generator (d_l, mesh units)
    unsigned long mesh_seed     = 1;
    model::ModelSpec          model;
    dynamics::SolverSettings  solver;
    OutputSettings            output;
    std::string               used_parameters; ///< the full parameter file as used
    std::vector<std::string>  warnings;        ///< legal but doubtful choices, printed
    std::vector<MonitorRequest> monitors;      ///< in the order listed
    std::vector<ProbeSpec>      probes;        ///< `subsection Probe <name>`
    /// Local damping, mass scaling or staged loading: the kinetic-energy guard
    /// watches the run (a fraction of the external work; 0: no guard).
    bool                      quasi_static = false;
    double                    kinetic_energy_limit = 0.01;
    double                    damping_work_limit   = 0.05; ///< continuous loading only
    /// `subsection Initial state`: rest, static or damped relaxation (dynamics/prestress.h).
    std::string                     initial_state = "rest";
    dynamics::RelaxationSettings    relaxation;
    /// `Linear solver` of a static start: "auto" (CHOLMOD on one process, MUMPS
    /// on a per-rank model on several ranks), cholmod, amesos-klu, amesos-mumps
    /// or cg-ml.
    std::string                     static_solver = "auto";
    /// `Simulation/MPI model`: auto, per rank or replicated.
    std::string                     mpi_model = "auto";
    /// Each rank builds the model of its METIS part (mesh::MeshPiece) instead of
    /// the whole one: `per rank`, or `auto` on several ranks (set by the run).
    bool                            per_rank_model = false;
  };

  /// One entry set from outside the file (`cfm run --set "Path/Entry = value"`,
  /// the calibration's runs): the subsection path, the entry and its value.
  struct Setting
  {
    std::vector<std::string> path;
    std::string              entry, value;
  };

  /// "Interface rock-rock/Cohesion [MPa] = 50" -> {{"Interface rock-rock"},
  /// "Cohesion [MPa]", "50"}; '/' inside a unit's brackets is not a separator.
  /// Throws InputError naming the form expected.
  Setting parse_setting(const std::string &text);

  /// The parameter text with each setting applied: the file's own `set` line
  /// replaced where it has one, else the entry added to its subsection, else a
  /// new subsection block at the end. The result is what the run reads (and
  /// writes to used.prm), so line numbers in messages refer to it.
  std::string apply_settings(const std::string &content, const std::vector<Setting> &settings);

  /// The value of `entry` in the subsection `path` of a parameter text, as
  /// ParameterHandler reads it (the last one given); empty if the text has none.
  std::string entry_value(const std::string &content, const std::vector<std::string> &path,
                          const std::string &entry);

  /// Reads and validates a scene, `settings` applied over the file; throws
  /// InputError.
  Scene read_scene(const std::string &prm_file, const std::string &output_override = "",
                   const std::vector<Setting> &settings = {});

  /// A rock's laboratory properties, for `cfm params` (subsection Rock).
  struct RockInput
  {
    std::string          prm_file;
    laws::RockProperties rock;
    double               beta = 0.25;           ///< Eq 5-26, Table 5-2
    double               interface_tensile_strength = 0; ///< t_c [Pa], 0: not given
    double               interface_cohesion         = 0; ///< c_c [Pa], 0: not given
  };

  /// Reads subsection Rock of a parameter file; throws InputError.
  RockInput read_rock(const std::string &prm_file);

  /// The whole documented parameter file, with example Region/Interface/Boundary
  /// subsections.
  std::string documented_parameters();

  /// The entries whose values differ between two parameter listings as
  /// Scene::used_parameters holds them (deal.II's PRM format), each as
  /// "subsection 'A/B', entry 'E': 'old' here 'new'", leaving out the paths in
  /// `allowed` ("Simulation/End time [s]"): what a restart must refuse.
  std::vector<std::string> parameter_differences(const std::string &before, const std::string &now,
                                                 const std::vector<std::string> &allowed);
} // namespace cfm::io
