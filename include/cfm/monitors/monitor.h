// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Measurements as an extension point (as ASPECT's postprocessors): a monitor
// declares its parameters, its time_series.csv columns and its summary.json
// entries, and is fed a read-only view of the state at every measurement step.
// A scene lists the monitors it wants (`subsection Output`, `Monitors`); each
// monitor is one file in source/monitors/ that registers itself with
// CFM_REGISTER_MONITOR. No deal.II type here: the files compile fast.
#pragma once

#include <cfm/dynamics/explicit_solver.h>
#include <cfm/model/model.h>

#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace cfm::monitors
{
  /// One parameter, declared in the scene's `subsection Monitor <name>`.
  /// pattern: "double", "double >= 0", "integer", "bool", "anything" or
  /// "selection a|b|c" (what ParameterHandler checks and --help-parameters shows).
  struct Parameter
  {
    std::string name, default_value, pattern, documentation;
  };

  /// What a monitor is built from: the model, the scene's tools, its parameters
  /// (every declared one, as given or by default) and the file, for messages.
  struct Setup
  {
    const model::Model                       &model;
    const std::vector<std::string>           &tool_names;
    double                                    thickness; ///< out of plane [m]
    std::map<std::string, std::string>        values;
    std::string                               prm_file;

    double      number(const std::string &name) const;
    std::string text(const std::string &name) const { return values.at(name); }
    /// An InputError naming the file, `subsection 'Monitor <monitor>'` and the entry.
    [[noreturn]] void fail(const std::string &monitor, const std::string &entry,
                           const std::string &what) const;
    /// The index of the tool (in tool_names) or the physical curve (in
    /// model.boundaries) that the entry names; fail() if there is none.
    std::size_t tool(const std::string &monitor, const std::string &entry) const;
    std::size_t curve(const std::string &monitor, const std::string &entry) const;
  };

  /// The signed value of largest magnitude seen so far, and when.
  struct Peak
  {
    double value = 0, time = 0;
    void   update(const double v, const double t)
    {
      if (std::abs(v) > std::abs(value))
        value = v, time = t;
    }
  };

  /// The state at a measurement step, read only.
  struct State
  {
    const model::Model             &model;
    const dynamics::ExplicitSolver &solver;
    const dynamics::Measurements   &measurements;
  };

  /// summary.json entries: a top-level key and its JSON value.
  using SummaryEntries = std::vector<std::pair<std::string, std::string>>;

  class Monitor
  {
  public:
    virtual ~Monitor() = default;
    /// Its time_series.csv columns, with their units in the name ("force_y_N[top]").
    virtual std::vector<std::string> columns() const = 0;
    /// Appends one value per column for this measurement step.
    virtual void measure(const State &state, std::vector<double> &row) = 0;
    /// At the end of the run, on every rank (collective), before summarize() and
    /// plot() on rank 0: a monitor whose records are spread over the ranks' parts
    /// (per interface point, per boundary node) brings them to rank 0 here.
    virtual void gather(const State &) {}
    /// Adds its entries to summary.json at the end of the run (every rank calls
    /// measure; only rank 0 writes).
    virtual void summarize(SummaryEntries &) const {}
    /// Writes its pictures (PNG curves, io/plot.h) into the output directory at the
    /// end of the run (rank 0).
    virtual void plot(const std::string & /*directory*/) const {}
    /// Non-empty: the run has what it came for and ends now, as completed, with
    /// this reason in summary.json (a specimen past its peak). Asked after every
    /// measurement; every rank measures the same values, so all stop together.
    virtual std::string finished() const { return {}; }
    /// Saves or loads everything measure() changes (a checkpoint; the one list
    /// serves both, io/state_archive.h), so that a restarted run writes the rows,
    /// summary entries and pictures of the run it continues. Item names are the
    /// monitor's own (the run puts them under "monitor/<name>/"). Pure virtual: a
    /// monitor without state says so with an empty body.
    virtual void checkpoint(io::StateArchive &archive) = 0;
  };

  struct Registration
  {
    std::string            name;        ///< as listed in `Monitors`
    std::string            description; ///< for --help-parameters
    bool                   by_default;  ///< in the default `Monitors` list
    std::vector<Parameter> parameters;
    std::function<std::unique_ptr<Monitor>(const Setup &)> create;
  };

  /// Adds a monitor to the registry (at static initialisation); returns true.
  bool register_monitor(Registration registration);
  /// Every registered monitor, in name order.
  std::vector<const Registration *> registered_monitors();
  const Registration *find_monitor(const std::string &name);
  /// "a, b, c": the registered names, for messages; and the default list.
  std::string monitor_names();
  std::string default_monitor_list();
} // namespace cfm::monitors

/// In a monitor's .cc file: CFM_REGISTER_MONITOR(unique_id, {"name", "...", ...});
#define CFM_REGISTER_MONITOR(id, ...)                                                    \
  namespace                                                                              \
  {                                                                                      \
    [[maybe_unused]] const bool cfm_monitor_registered_##id =                            \
      ::cfm::monitors::register_monitor(__VA_ARGS__);                                    \
  }
