// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Checks of a scene that need more than the parameter file: the output directory,
// the expressions on the mesh, and whether the numbers look like real materials
// and a run that fits a machine.
#pragma once

#include <cfm/dynamics/explicit_solver.h>
#include <cfm/io/scene.h>
#include <cfm/mesh/mesh.h>
#include <cfm/model/model.h>

#include <string>
#include <vector>

namespace cfm::io
{
  /// Throws InputError unless `directory` is (or can be made) a writable folder;
  /// writes nothing (a probe it creates is removed). `given_by` names where the
  /// path came from ("'scene.prm', --output", or the file and its entry).
  void check_output_directory(const std::string &directory, const std::string &given_by);

  /// Evaluates every expression of the settings where the solver will evaluate
  /// it, at t = 0: initial velocities at every node, boundary values at the nodes
  /// and edge midpoints of their boundary, tool motions. Throws InputError naming
  /// the entry for a NaN or infinite value (1/t, sqrt(x - 0.5)).
  void check_expressions(const model::Model &model, const dynamics::SolverSettings &settings,
                         double length_unit);

  /// An expression the time loop watches for a NaN or infinite value: the status
  /// lives in the expression (valid after the settings are moved into the solver).
  struct WatchedExpression
  {
    std::string                            entry, text;
    bool                                   uniform; ///< of t alone
    const dynamics::Expression::NonFinite *status;
  };
  std::vector<WatchedExpression> watched_expressions(const dynamics::SolverSettings &settings);

  /// What the plausibility checks look at, all in SI units.
  struct PlausibilityInput
  {
    const Scene        &scene;
    const model::Model &model;
    double              end_time, time_step;
    std::size_t         n_series_columns; ///< time_series.csv columns (the monitors')
  };

  /// Legal values that are probably a mistake (a unit off by 1000, a mesh in the
  /// wrong length unit, a run that would not end or fill the disk), each naming
  /// the file and the entry: moduli, densities, strengths and fracture energies
  /// more than 10x outside those of real rocks, concretes, glasses, ceramics and
  /// metals; interface springs that make a region more than 10x softer than its
  /// E, or 10^4 times stiffer (the time step pays for it); a mesh smaller than
  /// 0.1 mm or larger than 10 km; more than 1e8 steps; more than 10 GB of output.
  std::vector<std::string> plausibility_warnings(const PlausibilityInput &input);

  /// Interface springs in series with the bulk: a breakable region of modulus E
  /// whose interfaces have stiffness k per unit area [Pa/m] behaves as
  /// 1/E_eff = 1/E + 1/(k d), d = spacing_per_edge * h, h its mean edge length
  /// (measured on Delaunay meshes: d = 0.59 h).
  constexpr double spacing_per_edge = 0.59;
  double           effective_modulus(double youngs_modulus, double stiffness, double mean_edge);
} // namespace cfm::io
