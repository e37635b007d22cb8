// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Point probes (`subsection Probe <name>`): displacement, velocity and stress at
// given points, or at every vertex of a physical curve, sampled at exact times
// (every `Interval`, interpolated between the steps around it) into their own
// CSV, probe_<name>.csv. For wave studies: arrival times, a wave's shape at a
// gauge, the strain history a Hopkinson bar's gauges record.
#pragma once

#include <cfm/dynamics/explicit_solver.h>
#include <cfm/model/model.h>

#include <array>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace cfm::io
{
  struct ProbeSpec
  {
    std::string                        name;
    std::vector<std::array<double, 2>> points; ///< [m]; or
    std::string                        curve;  ///< a physical curve: its vertices in order
    double interval     = 0;    ///< [s] between samples (> 0)
    bool   displacement = true, velocity = true, stress = true;
    std::string where;          ///< "'file', subsection 'Probe <name>'", for messages
  };

  class ProbeRecorder
  {
  public:
    /// Locates every probe point in the model's cells (an io::InputError naming
    /// the probe for a point outside the mesh or an unknown curve). Every rank
    /// builds it; rank 0 (root) writes.
    ProbeRecorder(const model::Model &model, const std::vector<ProbeSpec> &probes, bool root);
    ~ProbeRecorder();

    /// Opens probe_<name>.csv in the directory and writes the sample at t = 0
    /// (before the first step).
    void start(const dynamics::ExplicitSolver &solver, const std::string &directory);

    /// After each step: writes the samples whose times the step passed.
    /// Collective on several ranks (each sample is a sum over the ranks' parts).
    void after_step(const dynamics::ExplicitSolver &solver);
    /// Saves or loads the probes' clocks and snapshots (a checkpoint). Loading
    /// continues probe_<name>.csv in `directory` after the rows of the checkpoint
    /// (instead of start()).
    void checkpoint(StateArchive &archive, const std::string &directory);
    /// For summary.json: per probe its file, point count and samples written.
    std::string summary_json() const;

  private:
    static constexpr unsigned no_cell = ~0u; ///< the point lies on other ranks' cells
    struct Located
    {
      double   x, y;
      unsigned cell; ///< or no_cell
      double   w[3]; ///< barycentric weights of the cell's nodes
    };
    struct Snapshot
    {
      std::size_t         step = std::size_t(-1);
      double              t_u = 0, t_v = 0; ///< when u (and stress) and v hold
      std::vector<double> values;           ///< 7 per point: u, v, stress (this rank's parts)
    };
    struct Probe
    {
      ProbeSpec            spec;
      std::vector<Located> points;
      double               next = 0; ///< the next sample time [s]
      std::size_t          samples = 0;
      Snapshot             previous, current;
      std::unique_ptr<std::ofstream> file;
      std::string          file_name;
    };

    void take(const dynamics::ExplicitSolver &solver, Probe &probe, Snapshot &into) const;

    const model::Model &m;
    std::vector<Probe>  probes;
    bool                root;
  };
} // namespace cfm::io
