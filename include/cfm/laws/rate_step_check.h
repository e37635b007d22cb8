// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Whether an explicit step integrates a rate-dependent law (doc/model-notes.md
// "Which opening rate"). A traction that depends on the step's opening rate acts on
// the two faces as a dashpot c = A dT/d(rate); the central-difference step damps a
// dashpot stably only while c dt / m stays below ~2, and RD-F's strength has an
// unbounded slope dT/d(rate) as the rate goes to 0 (xi < 1) and at its pole, so at
// the stiffness's stable step the rates chatter from step to step and the chatter,
// rectified by the law (a closing point has no rate effect), raises t'_c: measured on
// one point of R6's PMMA, pulled at 0.1 m/s, the peak traction is 565 MPa at 0.8 x the
// stable step and 117.6 MPa once the step is 1/40 of that (tests/laws/rate_step_check_test.cc).
//
// The check drives one interface point the way the mesh does at its lightest node
// (the smallest node mass per unit interface area, model::rate_check_nodes): two faces
// of mass mu per unit area, each held by the bulk's stiffness per unit area at that
// node (its Gershgorin row sum over its interface area: the node's share of the
// stable-step bound) whose far end moves away at V/2, so that the point opens at
// about V; central differences as the solver's. It runs
// the law to failure at the run's step and at a 16 times smaller one, at four opening
// speeds that bring a point to its strength in 2, 20, 200 and 2000 steps, and compares
// the peak traction and the energy dissipated. Differences within `tolerance` are
// the step's own sampling error; above it the step cannot integrate the law.
#pragma once

#include <cfm/laws/law.h>

#include <memory>
#include <string>
#include <vector>

namespace cfm::laws
{
  struct RateStepCase
  {
    double speed;                  ///< the drive's opening speed V [m/s]
    double peak_step, peak_fine;   ///< the largest normal traction [Pa], at dt and dt/16 (refinement)
    double energy_step, energy_fine; ///< dissipated per unit area [J/m^2] by the same time
    double difference;             ///< the larger relative difference of the two
  };

  struct RateStepCheck
  {
    double                    rate_time = 0; ///< the law's tau checked [s]
    unsigned                  refinement = 16; ///< the fine step is dt/refinement
    bool                      passed    = true;
    std::vector<RateStepCase> cases;
    RateStepCase              worst() const;
    /// "peak 565 MPa at the step vs 118 MPa at dt/16 (opening at 0.021 m/s)".
    std::string describe() const;
  };

  /// Where the check drives the point: a face's mass and the bulk's stiffness behind
  /// it, per unit interface area.
  struct RateCheckNode
  {
    double mass_per_area;      ///< [kg/m^2]
    double stiffness_per_area; ///< [Pa/m]
  };

  /// The check of one law at time step dt, against dt/refinement. first_failure:
  /// stop at the first speed that fails (its cases end there), as `auto` does on
  /// the rungs it rejects.
  RateStepCheck check_rate_step(const Law &law, const RateCheckNode &node, double dt,
                                double tolerance = 0.05, unsigned refinement = 16,
                                bool first_failure = false);

  /// For `Opening rate relaxation time = auto`: the law with the smallest tau of
  /// 0, dt, 2 dt, 4 dt, ... 1024 dt that passes the check (the checks in order in
  /// *tried; a rejected one ends at its first failing speed), or null if none does.
  std::shared_ptr<const Law> choose_rate_time(const Law &law, const RateCheckNode &node,
                                              double dt, std::vector<RateStepCheck> *tried);
} // namespace cfm::laws
