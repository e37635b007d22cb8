// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Interface laws as an extension point (doc/design.md, "Interface laws"). A law is
// one header with its parameters, its history fields and one point function, and
// one source file that registers it by name (CFM_REGISTER_LAW): the solver, the
// output, the energy books and the static solver read what the law declares here,
// never a law's own members. include/cfm/laws/law_kernel.h turns a law's point
// function into the two forms the solver runs: a branch-free loop over a block of
// points (the law's common path, vectorised) and the scalar law for the rest.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace cfm::laws
{
  /// The most history fields a law may declare (doubles per point).
  constexpr unsigned max_history_fields = 10;

  /// Whether and how a point has failed; the solver hands a broken edge to contact
  /// once its faces separate, and summary.json counts the modes.
  enum FailureMode : unsigned char
  {
    intact            = 0,
    failed_in_tension = 1,
    failed_in_shear   = 2, ///< compression-shear (Eq 5-6 past delta_cs)
  };

  /// One point's state as a local copy (tests, tools, the scalar path): the
  /// law's history fields, what it has dissipated and whether it has failed.
  struct PointHistory
  {
    double        field[max_history_fields] = {};
    double        dissipated = 0; ///< energy per unit area dissipated so far [J/m^2]
    unsigned char broken     = intact;
  };

  struct Traction
  {
    double normal; ///< T_n [Pa], positive in tension
    double shear;  ///< T_s [Pa], along the edge tangent
  };

  /// A history field as the output names it. summary: "sum" or "max" puts the
  /// field's sum or largest value over the law's points into time_series.csv and
  /// summary.json (monitor "law fields"), "" does not.
  struct HistoryField
  {
    std::string name, unit, meaning, summary = {};
  };

  /// An entry a law adds to `subsection Interface <a>-<b>`. pattern: "double",
  /// "double >= 0", "double > 0", "bool", "selection a|b|c" (as monitors').
  struct LawEntry
  {
    std::string name, default_value, pattern, documentation;
  };

  /// The entries every CFM law is built from (the Interface subsection's common
  /// part, SI units): initial stiffnesses, strengths, friction and delta_ut.
  struct CohesiveProperties
  {
    double normal_stiffness = 0; ///< k_t [Pa/m]
    double shear_stiffness  = 0; ///< k_s [Pa/m]
    double tensile_strength = 0; ///< t_c [Pa]
    double cohesion         = 0; ///< c_c [Pa]
    double friction_angle   = 0; ///< phi_c [rad]
    double ultimate_opening = 0; ///< delta_ut [m]
    /// G_f as the Interface subsection gave it [J/m^2], 0 when it gave the
    /// ultimate opening. The CFM laws read delta_ut (Eq 5-11 made it from G_f); a
    /// law whose softening is another curve (bilinear) reads G_f itself.
    double fracture_energy = 0;
  };

  /// What the law's own entries read as, for its create(): the text of each
  /// declared entry (given or default), and where to point an error.
  struct LawInput
  {
    CohesiveProperties                 properties;
    std::map<std::string, std::string> values;
    std::string                        where; ///< "'file', subsection 'Interface a-b'"
    double      number(const std::string &entry) const;
    bool        flag(const std::string &entry) const;
    std::string text(const std::string &entry) const;
    /// std::invalid_argument naming `where` and the entry.
    [[noreturn]] void fail(const std::string &entry, const std::string &what) const;
  };

  /// Per-point arrays of every interface point of a rank, field-major: the block
  /// kernels read and write each field with unit stride.
  struct StateArrays
  {
    double               *field[max_history_fields]; ///< field[k][p]
    unsigned char        *broken;     ///< FailureMode
    double               *dissipated; ///< [J/m^2]
  };

  /// The most points a PointBlock holds (the kernels' stack buffers).
  constexpr std::size_t kernel_block = 512;

  /// A block of points as the solver gives it to a law's kernel.
  struct PointBlock
  {
    std::size_t          begin, end;  ///< points [begin, end), all of this kernel's law
    const unsigned      *point_law;   ///< material index per point
    /// Per point, indexed p - begin: the jump (delta_n, delta_s) in its edge's
    /// frame, s = (-n_y, n_x) (spec §2). The solver forms it with the frame it
    /// turns (explicit_solver.cc edge_frames): the law sees only local jumps.
    const double        *jump;
    const double        *area;        ///< tributary area per edge (= per point), by edge
    const unsigned char *released;    ///< per point (2: its faces are in contact), or null
    double               dt;
    StateArrays          state;
    /// Per point, indexed p - begin: the traction (T_n, T_s) [Pa] (Eq 5-9, 5-10).
    /// The solver turns it into each face's force and the frame's couple
    /// (explicit_solver.cc write_point_forces).
    double              *traction;
  };

  class Law;

  /// The compiled form of one registered law for the materials of a run that use
  /// it (law_kernel.h implements it for every law).
  class LawKernel
  {
  public:
    virtual ~LawKernel() = default;
    /// Forces and new history of every point of the block; general = true
    /// evaluates every point by the scalar law (a measured step) and adds each
    /// point's area x stored energy to *stored.
    virtual void run(const PointBlock &block, bool general, double *stored) const = 0;
  };

  /// One interface material's law, parameters fixed.
  class Law
  {
  public:
    virtual ~Law() = default;
    /// Its registered name ("RI", "elastic", ...).
    virtual const std::string &name() const = 0;
    virtual const std::vector<HistoryField> &history_fields() const = 0;
    virtual CohesiveProperties properties() const = 0;
    /// The largest tangent stiffness the law can show [Pa/m]: the stable step.
    virtual double max_stiffness() const = 0;
    virtual bool   can_break() const = 0;
    /// The traction depends on the opening rate (the step's dt matters; dt = 0
    /// evaluates the law statically, without a rate effect).
    virtual bool   rate_dependent() const = 0;
    /// Eq 5-11 or the law's equivalent: dissipated by a full pure opening [J/m^2].
    virtual double fracture_energy() const = 0;
    /// The state of a point that starts intact, or broken (a pre-cracked edge).
    virtual PointHistory initial(bool broken) const = 0;
    /// The scalar law: traction at the jump, h advanced (dissipation included).
    virtual Traction evaluate(double delta_n, double delta_s, double dt,
                              PointHistory &h) const = 0;
    /// The traction the point carries at the jump with the history its last step
    /// left (output; a rate law's traction depends on the step's opening rate,
    /// which the history holds, so re-running the law would not give it).
    virtual Traction traction(double delta_n, double delta_s, const PointHistory &h) const = 0;
    /// Recoverable energy per unit area at the jump [J/m^2].
    virtual double stored_energy(double delta_n, double delta_s,
                                 const PointHistory &h) const = 0;
    /// Non-empty: why this law, as configured, creates energy in an undamped run
    /// (what an instability message names).
    virtual std::string energy_caveat() const = 0;
    /// A rate law's response time of its opening rate [s] (`Opening rate relaxation
    /// time`): 0 the step's own rate, < 0 `auto` (the run chooses it from its step,
    /// laws/rate_step_check.h); 0 for laws without one.
    virtual double rate_time() const { return 0; }
    /// This law with another response time, or null if it has none.
    virtual std::shared_ptr<const Law> with_rate_time(double) const { return nullptr; }
    /// Damage in [0, 1] (1 once broken); > 0 counts as damaged.
    virtual double damage(const PointHistory &h) const = 0;
    /// The kernel for the materials that use this law's type: laws[material] is
    /// that material's law (of this type) or null.
    virtual std::unique_ptr<LawKernel>
    kernel(const std::vector<const Law *> &laws) const = 0;
  };

  struct LawRegistration
  {
    std::string           name;        ///< `Law = <name>`
    std::string           description; ///< for --help-parameters and messages
    std::vector<LawEntry> entries;     ///< the law's own Interface entries
    std::function<std::shared_ptr<const Law>(const LawInput &)> create;
    /// Needs t_c and G_f (or delta_ut) from the Interface subsection.
    bool cohesive = true;
  };

  /// Adds a law to the registry (at static initialisation); returns true.
  bool register_law(LawRegistration registration);
  std::vector<const LawRegistration *> registered_laws();
  const LawRegistration *find_law(const std::string &name);
  /// "RI|potential|..." for a selection pattern; "RI, potential, ..." for messages.
  std::string law_names(const std::string &separator);

  /// The law `name` with the given properties and entries (defaults for those not
  /// given): for tests, tools and models built in code. Throws
  /// std::invalid_argument with the reason.
  std::shared_ptr<const Law> make_law(const std::string &name, const CohesiveProperties &,
                                      const std::map<std::string, std::string> &values = {});
} // namespace cfm::laws

/// In a law's .cc file: CFM_REGISTER_LAW(unique_id, {"name", "description", {...}, create});
#define CFM_REGISTER_LAW(id, ...)                                                        \
  namespace                                                                              \
  {                                                                                      \
    [[maybe_unused]] const bool cfm_law_registered_##id =                                \
      ::cfm::laws::register_law(__VA_ARGS__);                                            \
  }
