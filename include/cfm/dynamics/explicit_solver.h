// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Central-difference time integration on the flat arrays of a Model (thesis Ch. 4).
#pragma once

#include <cfm/io/state_archive.h>

#include <cfm/dynamics/contact.h>
#include <cfm/dynamics/expression.h>
#include <cfm/dynamics/interface_state.h>
#include <cfm/dynamics/parallel.h>
#include <cfm/model/model.h>

#include <array>
#include <map>
#include <memory>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cfm::dynamics
{
  enum class BoundaryKind
  {
    free,
    fixed,
    displacement, ///< u = g(x, y, t) per given component [m]
    velocity,     ///< v = h(x, y, t) per given component [m/s]
    traction,     ///< t = f(x, y, t) per component [Pa], on the outer edges, fixed directions
    pressure,     ///< p(x, y, t) [Pa] normal to the current edges, pushing in (a follower load)
    rigid,        ///< the nodes move as one rigid body without rotation: per direction at a
                  ///< prescribed velocity v(t), or free under a force F(t) (servo / dead load)
    absorbing     ///< non-reflecting: viscous dashpots rho c_P (normal), rho c_S (tangential)
                  ///< on the outer edges (Lysmer & Kuhlemeyer 1969), their work booked
  };

  struct BoundaryCondition
  {
    std::string                               boundary;
    BoundaryKind                              kind = BoundaryKind::free;
    std::array<std::optional<Expression>, 2> component; ///< empty: not prescribed
    std::optional<Expression>                pressure;  ///< for BoundaryKind::pressure
    /// For BoundaryKind::rigid: the force F(t) [N] on the body in a direction whose
    /// component (velocity) is not given (empty: no force).
    std::array<std::optional<Expression>, 2> force;
    /// Fixed, displacement, velocity: the dofs are free from this time on [s]
    /// (< 0: never).
    double release_time = -1;
  };

  enum class Kinematics
  {
    corotational, ///< finite rotations: co-rotational CSTs, interface frames on the current edge
    small_strain  ///< linearised: reference frames (for comparison; wrong once bodies rotate)
  };

  enum class ToolMotion
  {
    fixed,    ///< does not move
    velocity, ///< prescribed velocity v(t)
    force     ///< a rigid body of given mass pushed by a prescribed force F(t) (a servo /
              ///< dead load through a platen)
  };

  /// A rigid loading tool (platen, bar, pin): a polygon that translates.
  struct ToolSettings
  {
    std::string                              name;
    std::vector<std::array<double, 2>>       vertices; ///< counter-clockwise [m]
    ToolMotion                               motion = ToolMotion::fixed;
    std::array<std::optional<Expression>, 2> velocity; ///< [m/s], functions of t (velocity mode)
    std::array<std::optional<Expression>, 2> force;    ///< [N] applied to the tool (force mode)
    double                                   mass = 0; ///< [kg], force mode; 0 = the mesh's mass
    double                                   friction_angle = 0; ///< against every region [rad]
    /// Per region name, an angle that replaces friction_angle against it [rad].
    std::vector<std::pair<std::string, double>> region_friction;
    /// The physical curve of the mesh the outline came from ("" if from Vertices).
    std::string                              curve;
    bool closed = true; ///< a polygon; false: an open wall (2 vertices, or an open curve)
  };

  struct SolverSettings
  {
    Kinematics kinematics = Kinematics::corotational;
    double end_time      = 0;   ///< [s]
    double time_step     = 0;   ///< [s]; 0 = safety_factor * stable bound
    /// Fraction of the stable bound; 0 = automatic: 0.4 where an interface can
    /// break (the law's stiffness kinks at delta_n = 0 create energy at large
    /// omega dt, doc/model-notes.md), 0.8 where none can.
    double safety_factor = 0;
    bool   force_time_step = false; ///< accept a time_step above the bound (tests only)
    double local_damping = 0;   ///< Cundall alpha (Eq 4-23), quasi-static runs only
    std::array<double, 2> body_force{0, 0}; ///< [m/s^2]
    std::array<std::optional<Expression>, 2> initial_velocity; ///< [m/s]
    /// The displacement at t = 0, 2 per node [m] (a pre-stressed start,
    /// dynamics/prestress.h); empty: zero. The energy balance counts what the
    /// state holds at t = 0 as its initial energy.
    std::vector<double> initial_displacement;
    /// The loading clock stays at 0: every load, support motion and tool is held
    /// at its t = 0 value (a damped relaxation to the state at t = 0).
    bool hold_loads = false;
    std::vector<BoundaryCondition> boundary_conditions;
    /// Penalty contact between free (outer) edges; 0 stiffness = automatic
    /// (E x thickness of the stiffest region, per node). One rank for now.
    bool   contact            = false;
    double contact_stiffness  = 0;   ///< [N/m] per node
    double contact_skin       = 0;   ///< [m]; 0 = a quarter of the mean edge
    double contact_friction_angle = 0; ///< Coulomb friction between contacting edges [rad]
    double contact_damping    = 0;   ///< normal damper, ratio of critical (0: elastic)
    std::vector<ToolSettings> tools; ///< rigid tools (need contact)
    /// Staged loading (a quasi-static control): the scene's loads follow a loading
    /// clock that advances with time for stage_duration, then stops while the
    /// bodies relax (local damping) until the unbalanced-force ratio falls below
    /// the tolerance; then the next stage. Off (stage_duration 0): the clock is the
    /// time.
    struct Staged
    {
      double      stage_duration = 0;   ///< loading time per stage [s]; 0: continuous
      double      tolerance = 1e-3;     ///< unbalanced-force ratio that ends a relaxation
      std::size_t max_relaxation_steps = 20000; ///< a stage that needs more moves on
    } staged;
  };

  /// Counters of staged loading.
  struct StagedStatistics
  {
    std::size_t stages = 0;               ///< relaxations begun
    std::size_t relaxation_steps = 0;     ///< steps with the loading clock stopped
    std::size_t most_relaxation_steps = 0;///< the longest relaxation
    std::size_t unconverged = 0;          ///< relaxations ended by max_relaxation_steps
    double      worst_final_ratio = 0;    ///< of the unconverged ones
  };

  /// Integrated quantities at one instant: the energy balance (spec §6) and counts.
  struct Measurements
  {
    std::size_t step = 0;
    double      time = 0;
    double      external_work = 0;         ///< work of tractions, body force, supports [J]
    double      initial_energy = 0;        ///< energy held at t = 0 (kinetic; strain if pre-stressed) [J]
    double      bulk_elastic = 0;          ///< [J]
    double      interface_elastic = 0;     ///< [J]
    double      contact_elastic = 0;       ///< energy in the contact penalty springs [J]
    double      kinetic = 0;               ///< [J]
    double      interface_dissipated = 0;  ///< damage + friction [J]
    double      damping_dissipated = 0;    ///< [J]
    double      absorbed = 0;              ///< taken out by absorbing boundaries [J]
    double      energy_error = 0;          ///< |in - stored - dissipated| / the largest of |in|, stored + dissipated so far
    std::size_t damaged = 0, broken = 0;   ///< interface points
    /// Broken points by the mode they failed in: tension (D reached 1) or shear
    /// (slip past delta_cs, in compression or, with the mixed-mode potential, in a
    /// shear-dominated opening). Pre-cracked points count as tension.
    std::size_t broken_in_tension = 0, broken_in_shear = 0;
    std::vector<std::array<double, 2>> boundary_force;        ///< per boundary [N]
    std::vector<std::array<double, 2>> boundary_displacement; ///< mean, per boundary [m]
    std::vector<std::array<double, 2>> tool_force;        ///< the tool's push on the bodies [N]
    std::vector<std::array<double, 2>> tool_displacement; ///< [m]
    std::vector<double>                tool_work;         ///< work done on the bodies [J]
    /// The time the loads are evaluated at: the time itself, or the staged-loading
    /// clock [s].
    double loading_time = 0;
    /// Root mean square of the unbalanced force over the free dofs (and free
    /// rigid-body and tool directions) over that of the cells' nodal forces: 0 in
    /// static equilibrium, of order 1 in free vibration.
    double unbalanced_force_ratio = 0;
    /// The history fields the laws declare a summary for (laws::HistoryField::
    /// summary), in ExplicitSolver::law_summaries() order: the sum or the largest
    /// value over the points of that material.
    std::vector<double> law_field_summary;
  };

  /// The entities a checkpoint's per-entity state is indexed by (io::StateArchive::
  /// Index): "node", "point", "cell" and "edge" (points 2e and 2e + 1), each by
  /// its key in the whole mesh (Model::node_key, point_key), the same on any rank
  /// count and for the whole model. ExplicitSolver::checkpoint declares them.
  std::map<std::string, io::StateArchive::Index> checkpoint_indices(const model::Model &m);
  /// Saves or loads `m` as the items under `name` (a checkpoint: io/state_archive.h).
  void checkpoint_measurements(io::StateArchive &archive, const std::string &name, Measurements &m);

  /// One entry of Measurements::law_field_summary: interface material, field.
  struct LawFieldSummary
  {
    unsigned    material, field;
    bool        largest; ///< "max" (else "sum")
    std::string name;    ///< "sum_<field>[<law> <a>-<b>]" for the CSV header
  };
  /// The summarised fields of a model's laws, in the order the solver reports them.
  std::vector<LawFieldSummary> law_field_summaries(const model::Model &model);

  /// A prescribed time step above the stable bound (the message gives the bound).
  struct TimeStepAboveBound : std::invalid_argument
  {
    using std::invalid_argument::invalid_argument;
  };

  class ExplicitSolver
  {
  public:
    /// Throws std::invalid_argument for settings that do not fit the model
    /// (unknown boundary, a time step above the stable bound).
    ExplicitSolver(const model::Model &model, SolverSettings settings);

    double stable_time_step() const { return dt_bound; }
    /// The fraction of the stable bound in use (the automatic choice resolved).
    double safety_factor() const { return safety; }

    /// A cell turned inside out (signed area <= 0 in the current configuration):
    /// nothing in the model holds it there, and its energy is meaningless.
    struct InvertedCell
    {
      std::size_t           mesh_triangle = 0; ///< its index in the mesh
      double                area_ratio = 1;    ///< current signed area / reference area
      std::array<double, 2> centroid{};        ///< in the reference configuration [m]
      int                   region = 0;        ///< index into the model's regions
    };
    /// An inverted cell, if any: the lowest rank's first (collective: every rank calls it).
    std::optional<InvertedCell> first_inverted_cell() const;
    /// The smallest energy the balance error is measured against [J]: 1e-3 of the
    /// energy the scene's loads can put in (estimated at setup from the prescribed
    /// displacements, velocities, tractions, body force, tools and initial
    /// velocity over the end time), so that the error means something from the
    /// first step, when every energy is still round-off.
    double energy_floor() const { return floor_energy; }
    double time_step() const { return dt; }
    std::size_t steps_done() const { return step_count; }
    double time() const { return step_count * dt; }
    /// Steps the loading clock has advanced (all steps unless loading is staged).
    std::size_t loading_steps_done() const { return loading_steps; }
    double      loading_time() const { return loading_steps * dt; }
    /// Staged loading: the loads are held while the bodies relax.
    bool        relaxing() const { return relaxation_count != no_relaxation; }
    const StagedStatistics &staged_statistics() const { return staged_stats; }

    /// Advances one step; with measure = true also fills `last` for the state at
    /// the start of the step.
    void step(bool measure);
    const Measurements &measurements() const { return last; }
    /// What Measurements::law_field_summary holds, entry by entry.
    const std::vector<LawFieldSummary> &law_summaries() const { return law_summary_list; }
    /// Contact counters (null without contact).
    /// (Across ranks: of the whole model at the last measured step.)
    const ContactStatistics *contact_statistics() const
    {
      return !contact ? nullptr : contact->distributed() ? &contact_totals : &contact->statistics();
    }
    /// Energy the law still held in interface edges when they were handed to
    /// contact, booked as dissipated [J] (across ranks: of the whole model at the
    /// last measured step).
    double released_interface_energy() const
    {
      return contact && contact->distributed() ? released_energy_overall : released_energy;
    }
    std::size_t n_tools() const { return tool_state.size(); }
    /// Tool t's outline where it is now [m] (closed: the last vertex joins the first).
    std::vector<std::array<double, 2>> tool_outline(std::size_t t) const
    {
      auto outline = settings.tools[t].vertices;
      for (auto &p : outline)
        p[0] += tool_state[t].d[0], p[1] += tool_state[t].d[1];
      return outline;
    }
    bool tool_closed(std::size_t t) const { return settings.tools[t].closed; }

    /// Saves or loads this rank's state (io/state_archive.h): everything a step
    /// changes (fields, interface history and release, frames, contact, tools,
    /// rigid bodies, released constraints, energy accumulators, the clocks and the
    /// last measurement), so that a solver built from the same model and settings
    /// and loaded continues bit for bit as the one saved. Loading throws
    /// std::runtime_error for a checkpoint of another model or time step.
    void checkpoint(io::StateArchive &archive);

    /// Collective: makes u, v and the history complete on every rank (each rank
    /// advances only its own nodes and points); on a per-rank model, u and v of
    /// the owned and ghost nodes. Call before reading the state.
    void gather_state();

    // State for output: displacement and velocity (2 per node), per-point history.
    const std::vector<double> &displacement() const { return u; }
    const std::vector<double> &velocity() const { return v; }
    laws::PointHistory history(std::size_t point) const { return state.get(point); }
    /// Per interface point, when it was first seen damaged and broken [s] (at the
    /// measured steps, the time series' sampling; -1: not yet; 0: pre-cracked).
    /// This rank's points, every rank's after gather_state. Empty before the
    /// first measured step.
    const std::vector<double> &first_damage_times() const { return damage_time; }
    const std::vector<double> &failure_times() const { return failure_time; }
    /// Per interface point, 1 if broken: on a replicated model every rank's
    /// points (collective on several ranks, one reduction); on a part its owned
    /// points (the others 0; not collective).
    std::vector<unsigned char> broken_points() const;
    /// This rank's interface points (their history is current without
    /// gather_state), and the partition for reductions over ranks.
    Range owned_points() const { return partition.points; }
    const Partition &ranks() const { return partition; }
    /// Cell strain (xx, yy, gamma_xy) and stress (xx, yy, xy) of the current u.
    void cell_fields(std::vector<double> &strain, std::vector<double> &stress) const;
    /// One cell's strain and stress, as cell_fields (its nodes' u must be current:
    /// a cell of this rank, or after gather_state).
    void cell_state(std::size_t c, double strain[3], double stress[3]) const;
    /// The problem at t = 0 as a static solve sees it: nodal loads (tractions and
    /// pressures on the current edges, body force) and every prescribed dof's
    /// value (displacement at t = 0; velocity or fixed: 0). Throws
    /// std::invalid_argument for what a static solve cannot hold: rigid boundaries,
    /// tools. One rank.
    void loads_at_start(std::vector<double>                      &load,
                        std::vector<std::pair<unsigned, double>> &prescribed);
    /// Per interface point: opening, slip (local frame), tractions of the current u.
    void interface_fields(std::vector<double> &jump, std::vector<double> &traction) const;

  private:
    template <bool measure>
    void advance();
    void apply_tractions(double t);
    /// The dashpots of an absorbing boundary (BoundaryKind::absorbing).
    void add_dashpots(const model::Model::Boundary &boundary);
    /// After the nodes have advanced: the dashpots' implicit correction of the
    /// absorbing nodes (their power to absorbed_power).
    void apply_dashpots(bool first, double dt_v, bool measure, double &power,
                        double &absorbed_power, double &kinetic);
    /// +1 if (dy, -dx) of the outer edge n0 -> n1 points out of the body, else -1.
    double outward_sign(unsigned n0, unsigned n1) const;
    /// The interface points [points): forces and new history, block by block,
    /// each run of points of one law type by its kernel (laws/law_kernel.h): the
    /// vector kernel for points on the law's common path and the scalar law for
    /// the others, or (general) the scalar law for every point, adding area x
    /// stored energy to *stored (a measured step).
    void interface_pass(Range points, bool general, double *stored);
    /// Unit normal of point p's edge, A to B, in the current configuration.
    void current_normal(std::size_t p, double &nx, double &ny) const;
    /// Unit normal of edge e's base tangent in the current configuration: the
    /// faces' mid-plane, or (hinged) face A's own tangent (edge_frames).
    void base_normal(std::size_t e, bool hinged, double &nx, double &ny) const;
    /// Keeps each edge's frame across a change of its base (update at step start).
    void update_frame_turns();
    /// Edges [edge0, edge0 + count): each point's jump (delta_n, delta_s) in its
    /// edge's frame (2 per point), and co-rotational the frame itself: the
    /// current unit normals (2 per edge) and what the frame's couple needs (4 per
    /// edge): 1 / |tau| of the base tangent tau, the share of face A's nodes in
    /// tau (1/2: the mid-plane, 1: face A's own tangent; face B's nodes have the
    /// rest), and the base's unit normal (the frame is the base turned by
    /// frame_turn). Without co-rotation the frame is the reference normal.
    /// turned = false: no edge of the range has ever left its mid-plane
    /// (any_turned), and the frame buffer holds 1 / |tau| alone (1 per edge).
    template <bool corotational, bool turned>
    void edge_frames(std::size_t edge0, std::size_t count, double *normals, double *frame,
                     double *jump) const;
    /// Each face's force of the points of edges [edge0, edge0 + count) into
    /// point_force, from the law's tractions and, co-rotational, the couple of the
    /// frame's turn (interface_pass).
    template <bool corotational, bool turned>
    void write_point_forces(std::size_t edge0, std::size_t count, const double *traction,
                            const double *jump, const double *normals, const double *frame);

    const model::Model &m;
    SolverSettings      settings;
    Partition           partition;
    double              dt = 0, dt_bound = 0, safety = 0;
    std::size_t         step_count = 0;
    // The loading clock: steps it has advanced; during a relaxation the steps spent
    // in it, else no_relaxation.
    static constexpr std::size_t no_relaxation = std::size_t(-1);
    std::size_t         loading_steps = 0, relaxation_count = no_relaxation;
    std::size_t         stage_steps = 0; ///< loading steps per stage (0: continuous)
    StagedStatistics    staged_stats;
    /// How often a relaxation measures its unbalanced-force ratio [steps].
    static constexpr std::size_t ratio_check_interval = 20;

    /// point_force: per point the force on face A (x, y), on face B (x, y) (laws/
    /// law.h PointBlock), then one extra, always zero, point: the target of unused
    /// gather slots.
    std::vector<double> u, v, force, external, point_force;
    std::optional<Contact> contact;
    std::vector<double>    contact_force; ///< 2 per node, nonzero on free-edge nodes only
    std::vector<unsigned char> kernel_node; ///< with contact: advanced by the plain-cell kernel
    /// With contact, per interface point: 0 intact or not yet seen broken, 1 broken
    /// (its faces are contact surfaces for other faces; the law pairs them), 2
    /// released (contact alone acts between its faces).
    std::vector<unsigned char> released;
    std::vector<std::size_t>   contact_handle; ///< per edge, from add_broken_interface_edge
    std::vector<std::size_t>   paired_edges;   ///< broken edges with released == 1
    /// Co-rotational, per edge: the turn (cos, sin) from its base tangent to its
    /// frame, and the base it had last step (1: face A, a hinge; 0: mid-plane).
    std::vector<double>        frame_turn;
    std::vector<unsigned char> frame_kind;
    /// Edges whose frame has left the bare mid-plane (a hinge's base, or a turn
    /// kept from one): 1 per edge, and their count per chunk of turn_chunk edges,
    /// so that a block of plain edges skips the turn (edge_frames).
    static constexpr std::size_t turn_chunk = 64;
    std::vector<unsigned char>   edge_turned;
    std::vector<unsigned>        turned_per_chunk;
    void                         mark_turned(std::size_t e);
    bool                         any_turned(std::size_t edge0, std::size_t count) const;
    struct ToolState
    {
      std::array<double, 2> d{0, 0}, v{0, 0}; ///< displacement, velocity at t - dt/2
      double                mass = 0;
      double                power_previous = 0, work = 0;
    };
    std::vector<ToolState> tool_state;
    /// Absorbing boundaries: per node on one, its lumped dashpot matrix C (xx, xy,
    /// yy) [N s/m]; absorbing_slot[n] indexes it (-1: none). Their power -v.C.v
    /// is integrated as the damping's.
    std::vector<std::array<double, 3>> dashpot;
    std::vector<int>                   absorbing_slot;
    std::vector<unsigned>              dashpot_node;  ///< the node of each dashpot
    std::vector<double>                dashpot_v_old; ///< 2 per dashpot: v at the step's start
    double absorbed_work = 0, absorbed_power_previous = 0;
    double                     released_energy = 0; ///< stored in them when released [J]
    double            released_energy_overall = 0; ///< over the ranks, last measured step
    ContactStatistics contact_totals;              ///< over the ranks, last measured step
    std::vector<double>        damage_time, failure_time; ///< per point [s], -1: not yet
    void rebuild_contact_surfaces(); ///< after a checkpoint of another rank count
    void release_separated_interfaces();
    InterfaceState      state;
    std::vector<LawFieldSummary> law_summary_list;

    /// One compiled kernel per law type of the run, and which one each point
    /// takes (filled only when there are several).
    std::vector<std::unique_ptr<laws::LawKernel>> law_kernels;
    std::vector<unsigned char>                    point_kernel;
    /// This rank's cells in runs of plain cells (private consecutive nodes, none
    /// constrained or loaded by a traction) for the vector kernel, and the others.
    std::vector<Range>    plain_runs;
    std::vector<Range>    waiting_runs; ///< plain, but gathering another rank's points
    std::vector<double>   cell_mass, cell_inverse_mass; ///< of each node of a breakable cell
    std::array<std::vector<double>, 6> kernel_gradient; ///< cell_gradients, one array per entry
    std::vector<int>      cell_first_dof; ///< 2 x the cell's first node
    /// Per plain cell, the (at most two) interface points each of its three nodes
    /// gathers: (point + 1) * sign, sign +1 on face B; unused slots point to the
    /// zero point. Other nodes use the model's CSR.
    std::array<std::vector<int>, 6> kernel_slot;
    bool                  one_material = false; ///< all cells have the same elasticity
    std::vector<double>   edge_normal, edge_area;  ///< per edge (points 2e, 2e + 1)
    std::vector<double>   edge_length; ///< reference length of each edge [m]
    bool                  corotational = true;
    std::vector<int>      point_dof; ///< 2 per point: x dof of the node on face A, on B
    std::vector<unsigned> irregular_cells;
    /// The cell pass of an ordinary step goes block by block (cache reuse of the
    /// block's point forces and displacements): its points, then its plain runs.
    struct Block
    {
      Range points; ///< the points whose first cell is in the block
      Range runs;   ///< indices into plain_runs
    };
    std::vector<Block>           blocks;
    static constexpr std::size_t cells_per_block = 512;

    struct Constraint
    {
      unsigned          dof;
      const Expression *value;
      bool              is_velocity;
      unsigned          boundary;
      double            x, y;
      double            release_time; ///< < 0: never
    };
    std::vector<Constraint>    constraints;
    /// The earliest release time of a constraint still held (infinity: none).
    double                     next_release = std::numeric_limits<double>::infinity();
    void                       release_constraints(double tau);
    /// A rigid boundary: its nodes' dofs per direction (this rank's), the body's
    /// mass (all ranks) and velocity at t - dt/2.
    struct RigidBody
    {
      const BoundaryCondition *bc;
      unsigned                 boundary;
      std::array<std::vector<unsigned>, 2> dofs;
      double                   mass = 0;
      std::array<double, 2>    v{0, 0};
    };
    std::vector<RigidBody>     rigid_bodies;
    void advance_rigid_bodies(double t, double rate, bool first, double dt_v, double &power,
                              double &damping_power, double &kinetic, double &unbalanced,
                              double &n_unbalanced);
    std::vector<unsigned char> constrained; ///< per dof
    struct TractionEdge
    {
      unsigned                                 node[2];
      double                                   x, y, length;
      const BoundaryCondition                 *bc;
      double                                   outward = 1; ///< (dy, -dx) of node 0 -> 1 points out: +1
      unsigned                                 boundary;
      double                                   force[2] = {0, 0}; ///< last applied [N]
    };
    std::vector<TractionEdge> traction_edges;
    std::vector<unsigned>     traction_dofs;
    bool                      exchange_loads = false; ///< a per-rank model's, see the constructor
    bool                      has_body_force = false;

    double energy_scale = 0; ///< largest |input| or stored + lost measured so far [J]
    double floor_energy = 0; ///< see energy_floor()
    void   estimate_energy_floor();
    double power_previous = 0, external_work = 0;
    double damping_power_previous = 0, damping_work = 0;
    std::vector<std::array<double, 2>> reaction;
    Measurements last;
  };
} // namespace cfm::dynamics
