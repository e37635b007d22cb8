// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The parameter file, through deal.II's ParameterHandler. Entries are bound to the
// members they fill (add_parameter), so name, default, unit and documentation sit
// in one place. Region, Interface and Boundary subsections are named by the user
// after Gmsh physical groups; the file is scanned for them before it is parsed so
// that every entry is still declared and checked.
#include <cfm/io/scene.h>
#include <cfm/laws/cfm_law.h>
#include <cfm/laws/law.h>
#include <cfm/monitors/monitor.h>

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <regex>
#include <set>
#include <sstream>

namespace cfm::io
{
  namespace
  {
    using dealii::ParameterHandler;
    namespace Patterns = dealii::Patterns;

    const double max_double = std::numeric_limits<double>::max();

    struct RegionEntries
    {
      std::string name;
      std::string type = "breakable";
      double      youngs_modulus_GPa = 0;
      double      poissons_ratio     = 0.25;
      double      density            = 2650;
    };

    std::unique_ptr<Patterns::PatternBase> monitor_pattern(const std::string &p);

    struct InterfaceEntries
    {
      std::string name;
      double      normal_stiffness_MPa_per_mm = 0;
      double      shear_stiffness_MPa_per_mm  = 0;
      double      tensile_strength_MPa        = 0;
      double      cohesion_MPa                = 0;
      double      friction_angle_deg          = 0;
      double      fracture_energy             = 0;
      double      ultimate_opening_um         = 0;
      bool        unbreakable                 = false;
      std::string law                         = "RI";
      /// Every registered law's own entries (laws/law.h), as given or by default.
      std::map<std::string, std::string> law_values;
      std::string micro_parameters            = "given";
      double      rock_tensile_strength_MPa   = 0;
      double      mode_I_toughness            = 0;
      double      mode_II_toughness           = 0;
      double      beta                        = 0.25;
    };

    struct BoundaryEntries
    {
      std::string name;
      std::string type = "free";
      std::string x, y;
      std::string pressure;
      std::string force[2]; ///< Type = rigid: F(t) in a free direction
      double      release_time = -1; ///< fixed, displacement, velocity: free from then on
    };

    struct ToolEntries
    {
      std::string name;
      std::string vertices;
      std::string motion = "fixed";
      std::string velocity[2];
      std::string force[2];
      double      mass           = 0;
      double      friction_angle = 0; // [deg]
      std::string region_friction;    // "region: deg, ..."
      std::string curve;
    };

    struct ProbeEntries
    {
      std::string name;
      std::string points;
      std::string curve;
      double      interval   = 0;
      std::string quantities = "displacement, velocity, stress";
    };

    struct Entries
    {
      std::string title          = "";
      std::string monitors       = monitors::default_monitor_list();
      std::string plane          = "plane stress";
      double      thickness      = 1;
      double      end_time       = 0;
      double      time_step      = 0;
      double      safety_factor  = 0;
      double      local_damping  = 0;
      double      mass_scaling   = 1;
      std::string loading        = "continuous";
      double      stage_duration = 0;
      double      force_tolerance = 1e-3;
      long        max_relaxation_steps = 20000;
      double      kinetic_limit  = 0.01;
      double      damping_limit  = 0.05;
      std::string kinematics     = "corotational";
      bool        contact        = false;
      double      contact_stiffness = 0;
      double      contact_friction_angle = 0; // [deg]
      double      contact_damping = 0;
      double      body_force[2]  = {0, 0};
      std::string initial_velocity[2] = {"0", "0"};
      std::string initial_state  = "rest";
      std::string mpi_model      = "auto";
      double      relaxation_tolerance = 1e-6;
      double      relaxation_damping   = 0.8;
      long        relaxation_steps     = 2000000;
      std::string static_solver        = "auto";
      std::string mesh_file;
      std::string geometry_parameters;
      std::string length_unit    = "m";
      std::string generator      = "gmsh";
      double      minimum_spacing = 0;
      long        mesh_seed      = 1;
      std::string precracked;
      std::string output_directory;
      double      series_interval = 0;
      double      field_interval  = 0;
      double      checkpoint_interval = 0;
      bool        write_fields    = true;
      std::string fields          = "bulk, interfaces";
      std::string field_format    = "vtu";
      std::vector<RegionEntries>    regions;
      std::vector<InterfaceEntries> interfaces;
      std::vector<BoundaryEntries>  boundaries;
      std::vector<ToolEntries>      tools;
      std::vector<ProbeEntries>     probes;
    };

    void declare(ParameterHandler &prm, Entries &e)
    {
      prm.enter_subsection("Simulation");
      prm.add_parameter("Title", e.title, "A one-line description of the scene.");
      prm.add_parameter("Plane state", e.plane,
                        "2-D idealisation of the bulk (Eq 4-12..4-15).",
                        Patterns::Selection("plane stress|plane strain"));
      prm.add_parameter("Thickness [m]", e.thickness,
                        "Out-of-plane thickness; scales masses, forces and energies.",
                        Patterns::Double(0, max_double));
      prm.add_parameter("End time [s]", e.end_time, "Simulated time.",
                        Patterns::Double(0, max_double), true);
      prm.add_parameter("Time step [s]", e.time_step,
                        "0: safety factor x the stable bound. A value above the bound is "
                        "refused with the bound in the message.",
                        Patterns::Double(0, max_double));
      prm.add_parameter("Safety factor", e.safety_factor,
                        "Fraction of the stable bound used when Time step is 0. 0 (default): "
                        "automatic, 0.4 where interfaces can break, 0.8 where none can. The "
                        "law's stiffness changes at delta_n = 0 (damaged: secant open, k_t "
                        "closed; broken: 0 open, k_t closed) create energy under central "
                        "differences at a rate that grows steeply with omega dt; 0.4 keeps a "
                        "fragmenting plate's energy balance within 0.3 % (doc/model-notes.md).",
                        Patterns::Double(0, 1));
      prm.add_parameter("Local damping", e.local_damping,
                        "Cundall local damping alpha (Eq 4-23), for quasi-static runs only; "
                        "0 in dynamics. Its work is booked in the energy balance.",
                        Patterns::Double(0, 1));
      prm.add_parameter("Kinematics", e.kinematics,
                        "corotational: finite rotations -- each triangle's strain is measured "
                        "in its own rotated frame (polar decomposition) and each interface's "
                        "frame follows its current edge, so a rigid rotation of any size "
                        "creates no stress. small strain: linearised kinematics, exact only "
                        "for small rotations (kept for comparison).",
                        Patterns::Selection("corotational|small strain"));
      prm.add_parameter("Contact", e.contact,
                        "Penalty contact with Coulomb friction between free edges: the outer "
                        "edges of the mesh and the faces of interfaces that have separated "
                        "(node to edge, both ways; on several MPI ranks with the per-rank model). "
                        "Off: no search at all.");
      prm.add_parameter("Contact stiffness [N/m]", e.contact_stiffness,
                        "Penalty per node; 0: E x thickness of the stiffest region.",
                        Patterns::Double(0, max_double));
      prm.add_parameter("Contact friction angle [deg]", e.contact_friction_angle,
                        "Coulomb friction between contacting edges, with an elastic slip of "
                        "mu F / k before sliding (the thesis uses 5 deg steel on rock).",
                        Patterns::Double(0, 89.9));
      prm.add_parameter("Contact damping ratio", e.contact_damping,
                        "Normal damper of each contact pair, fraction of critical: 0 is an "
                        "elastic contact; 0.05-0.2 calms resting contacts of undamped bodies.",
                        Patterns::Double(0, 1));
      prm.add_parameter("MPI model", e.mpi_model,
                        "How a run on several MPI ranks holds the model. per rank: each "
                        "rank holds only its METIS part of the mesh and one ghost layer, so "
                        "that memory per rank falls with the ranks; contact, probes, "
                        "absorbing boundaries, every monitor and a damped-relaxation start "
                        "run across the ranks (a static start solves on the ranks with "
                        "Trilinos), and a checkpoint restarts on any rank count. "
                        "replicated: every rank holds the whole model and computes its share "
                        "(no contact on several ranks; a checkpoint restarts on as many "
                        "ranks). auto: the whole model on one rank, per rank on several. "
                        "All give the answers of one rank to round-off.",
                        Patterns::Selection("auto|per rank|replicated"));
      prm.add_parameter("Body force x [m/s^2]", e.body_force[0], "Acceleration of gravity, x.");
      prm.add_parameter("Body force y [m/s^2]", e.body_force[1], "Acceleration of gravity, y.");
      prm.add_parameter("Initial velocity x [m/s]", e.initial_velocity[0],
                        "Function of x, y (in m) in muParser syntax.");
      prm.add_parameter("Initial velocity y [m/s]", e.initial_velocity[1],
                        "Function of x, y (in m) in muParser syntax.");
      prm.leave_subsection();

      prm.enter_subsection("Quasi-static");
      prm.add_parameter(
        "Mass scaling", e.mass_scaling,
        "Every mass times this factor (>= 1): the stable step grows by its square root and "
        "a loading at speed v costs what v x sqrt(factor) costs unscaled. The inertia is then "
        "that of the faster test: the kinetic-energy guard and doc/quasi-static.md say when "
        "this changes the answer. Gravity keeps the physical weight.",
        Patterns::Double(1, max_double));
      prm.add_parameter(
        "Loading", e.loading,
        "continuous: the loads follow their curves in time (with local damping, the "
        "thesis's way). staged: the curves follow a loading clock that runs for 'Stage "
        "duration', then stops while the bodies relax under local damping until the "
        "unbalanced-force ratio is below 'Unbalanced force tolerance'; the run ends when "
        "the clock reaches the End time.",
        Patterns::Selection("continuous|staged"));
      prm.add_parameter("Stage duration [s]", e.stage_duration,
                        "Staged loading: loading time per stage (a platen at speed v moves "
                        "v x this per stage).",
                        Patterns::Double(0, max_double));
      prm.add_parameter("Unbalanced force tolerance", e.force_tolerance,
                        "Staged loading: a relaxation ends when the root mean square of the "
                        "unbalanced nodal force falls below this fraction of that of the "
                        "cells' nodal forces (checked every 20 steps).",
                        Patterns::Double(0, 1));
      prm.add_parameter("Maximum relaxation steps", e.max_relaxation_steps,
                        "Staged loading: a relaxation that has not reached the tolerance "
                        "after this many steps ends anyway (counted in summary.json).",
                        Patterns::Integer(1));
      prm.add_parameter(
        "Kinetic energy limit", e.kinetic_limit,
        "In a quasi-static run (local damping, mass scaling or staged loading): a warning, "
        "and quasi_static.within_limits = false in summary.json, if the kinetic energy "
        "exceeds this fraction of the external work while the bodies are being loaded "
        "(their stored elastic energy at its largest so far; the dynamics of failure after "
        "the peak do not count). 0: no guard.",
        Patterns::Double(0, 1));
      prm.add_parameter(
        "Damping work limit", e.damping_limit,
        "Continuous loading with local damping: a warning, and quasi_static.within_limits = "
        "false, if local damping has taken more than this fraction of the external work "
        "while the bodies are being loaded. Damping that holds back the growth of cracks "
        "makes a specimen stronger the faster it is loaded, with little kinetic energy: the "
        "Augig BTS at 100 mm/s has 0.010 (+1.6 % against 10 mm/s), at 300 mm/s 0.052 "
        "(+10.6 %), the UCS at 300 mm/s 0.19 (+72 %) (doc/quasi-static.md). The default 0.05 "
        "catches the gross cases without flagging the start of a shear box (a joint "
        "accelerated to its shear speed: 0.036); 0.01-0.02 for a strength within ~2 %. "
        "0: no check.",
        Patterns::Double(0, 1));
      prm.leave_subsection();

      prm.enter_subsection("Initial state");
      prm.add_parameter(
        "Type", e.initial_state,
        "rest: the bodies start undeformed (with the Initial velocity, if any). static: "
        "they start from the elastic equilibrium under the loads and prescribed "
        "displacements at t = 0 with every intact interface held intact (linear springs k_t, "
        "k_s; pre-cracked edges carry nothing), solved implicitly (one sparse Cholesky "
        "solve); then every interface law takes over (a pre-strained strip released, thesis "
        "8.3). damped relaxation: the same state reached the thesis's way, by explicit steps "
        "with local damping and the loads held at t = 0, until the unbalanced-force ratio is "
        "below 'Relaxation tolerance'; the velocities are then dropped. summary.json "
        "(initial_state) has the wall time, stored energy and the kinetic energy dropped, "
        "to compare the two.",
        Patterns::Selection("rest|static|damped relaxation"));
      prm.add_parameter("Linear solver", e.static_solver,
                        "static: the solver of K u = f. auto: cholmod on one process (or a "
                        "replicated model), amesos-mumps on a per-rank model on several ranks. "
                        "cholmod: supernodal Cholesky (one process; fastest, exact). "
                        "amesos-klu: Trilinos's direct KLU (serial: on a per-rank model each "
                        "rank assembles its rows, one rank factors). amesos-mumps: MUMPS's "
                        "distributed direct LU through Trilinos (each rank factors its share). "
                        "cg-ml: Trilinos CG with ML's algebraic multigrid "
                        "(to a relative residual of 1e-10; it breaks down when the interface "
                        "springs are ~1000x stiffer than the bulk, R1: doc/performance.md).",
                        Patterns::Selection("auto|cholmod|amesos-klu|amesos-mumps|cg-ml"));
      prm.add_parameter("Relaxation tolerance", e.relaxation_tolerance,
                        "damped relaxation: it ends when the root mean square of the "
                        "unbalanced nodal force is below this fraction of that of the cells' "
                        "nodal forces.",
                        Patterns::Double(0, 1));
      prm.add_parameter("Relaxation damping", e.relaxation_damping,
                        "damped relaxation: Cundall's local damping alpha (Eq 4-23).",
                        Patterns::Double(0, 1));
      prm.add_parameter("Maximum relaxation steps", e.relaxation_steps,
                        "damped relaxation: it stops after this many steps even if not "
                        "converged (a warning; initial_state.converged = false).",
                        Patterns::Integer(1));
      prm.leave_subsection();

      prm.enter_subsection("Mesh");
      prm.add_parameter("File", e.mesh_file,
                        "Gmsh .msh (format 4.1, ASCII) or .geo (meshed by gmsh, cached in "
                        "the output's parent folder), relative to this parameter file. "
                        "Physical surfaces are regions, physical curves are boundaries.",
                        Patterns::Anything(), true);
      prm.add_parameter("Geometry parameters", e.geometry_parameters,
                        "For a .geo File: numbers it reads, as 'name = value, name = value' "
                        "(gmsh -setnumber; the .geo declares them with DefineConstant[name = "
                        "{default}], e.g. the mesh density of the R6 strip).",
                        Patterns::Anything());
      prm.add_parameter("Length unit", e.length_unit, "Unit of the mesh coordinates.",
                        Patterns::Selection("m|cm|mm|um"));
      prm.add_parameter("Generator", e.generator,
                        "gmsh: the File as it is (.msh), or meshed by Gmsh (.geo). particles: "
                        "the thesis's particle generator (4.4.1) fills the surfaces of the .geo "
                        "with random points at least 'Minimum spacing' apart and "
                        "Delaunay-triangulates them (mean edge about 1.35 d_l; d_l = 0.75 d_p "
                        "for a mean particle edge d_p). './cfm mesh-stats FILE.geo --particles "
                        "D_L' shows what it makes.",
                        Patterns::Selection("gmsh|particles"));
      prm.add_parameter("Minimum spacing", e.minimum_spacing,
                        "d_l of the particle generator, in the Length unit.",
                        Patterns::Double(0, max_double));
      prm.add_parameter("Mesh seed", e.mesh_seed,
                        "Seed of the particle generator: the same seed, the same mesh; "
                        "another seed, another assemblage of the same statistics.",
                        Patterns::Integer(0));
      prm.add_parameter("Pre-cracked curves", e.precracked,
                        "Comma-separated physical curves whose interfaces start broken "
                        "(slits, notches, the zero-strength crack of R1).");
      prm.leave_subsection();

      prm.enter_subsection("Output");
      prm.add_parameter("Directory", e.output_directory,
                        "Output folder; empty: output/<name of this file>. "
                        "The command line's --output wins.");
      prm.add_parameter("Time series interval [s]", e.series_interval,
                        "Sampling of time_series.csv and the energy balance; 0: End time/200.",
                        Patterns::Double(0, max_double));
      prm.add_parameter("Field output interval [s]", e.field_interval,
                        "Interval of field frames; 0: End time/20.",
                        Patterns::Double(0, max_double));
      prm.add_parameter("Checkpoint interval [s]", e.checkpoint_interval,
                        "Simulated time between checkpoints (checkpoint.h5 in the output "
                        "directory: the whole state, parallel HDF5), taken at the first "
                        "time-series sample at or after each multiple; each replaces the last "
                        "once complete, and an interrupted run (Ctrl-C, SIGTERM of a batch "
                        "system) writes one where it stops. './cfm run SCENE.prm --restart "
                        "DIR' continues from it, bit for bit. 0: none.",
                        Patterns::Double(0, max_double));
      prm.add_parameter("Write fields", e.write_fields, "Write field frames (Field format: VTU or HDF5).");
      prm.add_parameter("Fields", e.fields,
                        "What a field frame holds: bulk (cells: displacement, velocity, "
                        "stress, strain; bulk.pvd), interfaces (every interface point; "
                        "interfaces.pvd) or damaged interfaces (only the edges with a "
                        "damaged or broken point: a crack study's frames every 0.5 us hold "
                        "the crack, not the intact edges).",
                        Patterns::MultipleSelection("bulk|interfaces|damaged interfaces"));
      prm.add_parameter("Field format", e.field_format,
                        "vtu: a .vtu per frame (bulk_NNNNN.vtu; on a per-rank model a piece per "
                        "rank, bulk_NNNNN.RRRR.vtu, and a .pvtu record), in series bulk.pvd, "
                        "interfaces.pvd. hdf5: one HDF5 file per frame (fields/frame_NNNNN.h5, "
                        "groups bulk, interfaces, tools) written by every rank at once through "
                        "MPI-IO, in series bulk.xdmf, interfaces.xdmf, tools.xdmf (ParaView's "
                        "Xdmf3 reader). Both hold the same arrays.",
                        Patterns::Selection("vtu|hdf5"));
      prm.add_parameter("Monitors", e.monitors,
                        "The measurements written to time_series.csv and summary.json, "
                        "comma-separated, in column order: any of " + monitors::monitor_names() +
                          " (each described in its 'subsection Monitor <name>').",
                        Patterns::Anything());
      prm.leave_subsection();

      for (auto &r : e.regions)
        {
          prm.enter_subsection("Region " + r.name);
          prm.add_parameter("Type", r.type,
                            "breakable: every triangle is a fragment with a CFM interface on "
                            "each edge; elastic: continuous elements, no interfaces.",
                            Patterns::Selection("breakable|elastic"));
          prm.add_parameter("Young's modulus [GPa]", r.youngs_modulus_GPa,
                            "E of the fragments (E_p = E, Eq 5-33).",
                            Patterns::Double(0, max_double), true);
          prm.add_parameter("Poisson's ratio", r.poissons_ratio, "nu of the fragments.",
                            Patterns::Double(-1, 0.5));
          prm.add_parameter("Density [kg/m^3]", r.density, "Mass density.",
                            Patterns::Double(0, max_double));
          prm.leave_subsection();
        }
      for (auto &i : e.interfaces)
        {
          prm.enter_subsection("Interface " + i.name);
          prm.add_parameter("Normal stiffness [MPa/mm]", i.normal_stiffness_MPa_per_mm,
                            "k_t: initial normal stiffness (Eq 5-3), a spring per unit "
                            "interface area: traction [MPa] = k_t x opening [mm] (1 MPa/mm = "
                            "1e9 Pa/m); from the rock by Eq 5-30 (plane stress) or 5-31 (plane "
                            "strain). The springs act in series with the fragments: a "
                            "breakable region of modulus E behaves as 1/E_eff = 1/E + 1/(k_t d), "
                            "d = 0.59 h the interface spacing, h the mean edge length (measured "
                            "on Delaunay meshes; './cfm mesh-stats' prints h). k_t d >= 10 E "
                            "keeps E_eff within 10 % of E; the same k_t on a finer mesh makes "
                            "the region softer. Required unless Micro-parameters = from rock.",
                            Patterns::Double(0, max_double));
          prm.add_parameter("Shear stiffness [MPa/mm]", i.shear_stiffness_MPa_per_mm,
                            "k_s: initial shear stiffness (Eq 5-6), a spring per unit interface "
                            "area like k_t (shear traction = k_s x slip); Eq 5-30/5-31. It "
                            "softens the region's shear response in series over the same "
                            "spacing d. Required unless Micro-parameters = from rock.",
                            Patterns::Double(0, max_double));
          prm.add_parameter("Tensile strength [MPa]", i.tensile_strength_MPa, "t_c: peak normal traction, reached at delta_ct = e t_c/k_t "
                            "(Eq 5-3, 5-4).",
                            Patterns::Double(0, max_double));
          prm.add_parameter("Cohesion [MPa]", i.cohesion_MPa, "c_c: peak shear traction of an intact closed interface, at "
                            "delta_cs = e c_c/k_s (Eq 5-6, 5-7).",
                            Patterns::Double(0, max_double));
          prm.add_parameter("Friction angle [deg]", i.friction_angle_deg,
                            "phi_c: residual Coulomb friction once the bond is broken "
                            "(Eq 5-6, 5-8).",
                            Patterns::Double(0, 89.999));
          prm.add_parameter("Fracture energy [J/m^2]", i.fracture_energy,
                            "G_f; gives delta_ut by Eq 5-11. Give this or Ultimate opening.",
                            Patterns::Double(0, max_double));
          prm.add_parameter("Ultimate opening [um]", i.ultimate_opening_um,
                            "delta_ut directly (the thesis's PMMA uses 7.54 um). Give this "
                            "or Fracture energy.",
                            Patterns::Double(0, max_double));
          prm.add_parameter("Unbreakable", i.unbreakable,
                            "Linear springs k_t, k_s that never damage (R1).");
          prm.add_parameter("Law", i.law,
                            "The interface law (laws/law.h registers them): " +
                              [] {
                                std::string d;
                                for (const auto *r : laws::registered_laws())
                                  d += "\n  " + r->name + ": " + r->description + ".";
                                return d;
                              }() +
                              "\nThe entries marked (Law = <name>) belong to that law only.",
                            Patterns::Selection(laws::law_names("|")));
          for (const auto *r : laws::registered_laws())
            for (const auto &entry : r->entries)
              if (i.law_values.emplace(entry.name, entry.default_value).second)
                prm.add_parameter(entry.name, i.law_values[entry.name],
                                  "(Law = " + r->name + ") " + entry.documentation,
                                  *monitor_pattern(entry.pattern));
          prm.add_parameter("Micro-parameters", i.micro_parameters,
                            "given: k_t, k_s and G_f (or delta_ut) as entered. from rock: "
                            "computed from the regions' E and nu, the scene's Plane state "
                            "and the rock's sigma_t, K_IC, K_IIC below: k_t, k_s by Eq 5-30 "
                            "(plane stress) or 5-31 (plane strain), G_f = (K_IC^2 + "
                            "K_IIC^2)/E_bar (Eq 5-27); written into used.prm. './cfm params' "
                            "prints the same for a rock file.",
                            Patterns::Selection("given|from rock"));
          prm.add_parameter("Rock tensile strength [MPa]", i.rock_tensile_strength_MPa,
                            "sigma_t of the rock in Eq 5-25/5-30 (the thesis uses its "
                            "Brazilian strength); with Micro-parameters = from rock.",
                            Patterns::Double(0, max_double));
          prm.add_parameter("Mode I toughness [MPa m^0.5]", i.mode_I_toughness,
                            "K_IC of the rock; with Micro-parameters = from rock.",
                            Patterns::Double(0, max_double));
          prm.add_parameter("Mode II toughness [MPa m^0.5]", i.mode_II_toughness,
                            "K_IIC of the rock; with Micro-parameters = from rock.",
                            Patterns::Double(0, max_double));
          prm.add_parameter("Beta", i.beta,
                            "beta of Eq 5-25/5-26 (Table 5-2; 0.25 as the thesis); with "
                            "Micro-parameters = from rock.",
                            Patterns::Double(0, max_double));
          prm.leave_subsection();
        }
      for (auto &b : e.boundaries)
        {
          prm.enter_subsection("Boundary " + b.name);
          prm.add_parameter("Type", b.type,
                            "free | fixed | displacement [m] | velocity [m/s] | traction [Pa] "
                            "(fixed directions) | pressure [Pa] (normal to the current edge, "
                            "pushing in: confinement that follows the body as it deforms "
                            "and turns) | rigid (the nodes move as one rigid body that does "
                            "not rotate, bonded to the body: x, y its velocity v(t) [m/s] "
                            "where given, free under 'Force x/y [N]' where not: a shear box, "
                            "a servo-loaded platen) | absorbing (non-reflecting: viscous "
                            "dashpots rho c_P normal and rho c_S tangential to the edge, "
                            "Lysmer-Kuhlemeyer, the speeds of the region on the edge; a plane "
                            "wave at normal incidence leaves without reflection, obliquely a "
                            "few per cent return; their work is the energy balance's "
                            "'absorbed').",
                            Patterns::Selection("free|fixed|displacement|velocity|traction|pressure|rigid|absorbing"));
          prm.add_parameter("Force x [N]", b.force[0],
                            "For Type = rigid with x empty: the force F_x(t) on the body "
                            "(muParser, t [s]); empty: none.");
          prm.add_parameter("Force y [N]", b.force[1], "For Type = rigid with y empty: F_y(t).");
          prm.add_parameter("Pressure [Pa]", b.pressure,
                            "For Type = pressure: p as a function of x, y [m] and t [s] "
                            "(muParser), positive pushing on the surface.");
          prm.add_parameter("x", b.x,
                            "x component as a function of x, y [m] and t [s] (muParser); "
                            "empty: not prescribed.");
          prm.add_parameter("y", b.y, "y component, as x.");
          prm.add_parameter("Release time [s]", b.release_time,
                            "For Type = fixed, displacement or velocity: from this time on the "
                            "boundary is free (an impact that ends, a support let go); < 0: "
                            "never.",
                            Patterns::Double(-1, max_double));
          prm.leave_subsection();
        }
    }

    void declare_probes(ParameterHandler &prm, Entries &e)
    {
      for (auto &p : e.probes)
        {
          prm.enter_subsection("Probe " + p.name);
          prm.add_parameter("Points", p.points,
                            "Where to sample: 'x1, y1; x2, y2; ...' in the mesh's length unit "
                            "(each inside the mesh). Or give a Curve.");
          prm.add_parameter("Curve", p.curve,
                            "A physical curve of the mesh: sample at each of its vertices, in "
                            "order along it (instead of Points).");
          prm.add_parameter("Interval [s]", p.interval,
                            "Time between samples; each sample is at its exact time, "
                            "interpolated between the two steps around it. 0: the time "
                            "series' interval.",
                            Patterns::Double(0, max_double));
          prm.add_parameter("Quantities", p.quantities,
                            "What to write to probe_<name>.csv: displacement [m] and velocity "
                            "[m/s] (P1 interpolation in the cell holding the point), stress "
                            "[Pa] (the cell's; co-rotational runs: in the global axes).",
                            Patterns::MultipleSelection("displacement|velocity|stress"));
          prm.leave_subsection();
        }
    }

    /// "x1, y1; x2, y2; ..." as points [mesh units]; throws what `bad` makes of
    /// the first item that is not "x, y".
    template <class Fail>
    std::vector<std::array<double, 2>> parse_points(const std::string &text, const Fail &bad)
    {
      std::vector<std::array<double, 2>> out;
      std::stringstream                  items(text);
      std::string                        point;
      while (std::getline(items, point, ';'))
        {
          if (std::regex_match(point, std::regex(R"(\s*)")))
            continue;
          double             x, y;
          char               comma, rest;
          std::istringstream p(point);
          if (!(p >> x >> comma >> y) || comma != ',' || (p >> rest))
            throw bad("'" + point + "' is not 'x, y' (points are 'x1, y1; x2, y2; ...')");
          out.push_back({x, y});
        }
      return out;
    }

    void declare_tools(ParameterHandler &prm, Entries &e)
    {
      for (auto &t : e.tools)
        {
          prm.enter_subsection("Tool " + t.name);
          prm.add_parameter("Vertices", t.vertices,
                            "The tool's outline: 'x1, y1; x2, y2; ...' in the mesh's length "
                            "unit, counter-clockwise (a platen: its 4 corners; a pin: a "
                            "polygon around its circle). Two points make a wall that pushes "
                            "to the right of the first-to-second direction.");
          prm.add_parameter("Motion", t.motion,
                            "fixed | velocity (prescribed) | force (a rigid body of its mass "
                            "pushed by a prescribed force: a servo / dead load).",
                            Patterns::Selection("fixed|velocity|force"));
          prm.add_parameter("Velocity x [m/s]", t.velocity[0], "For Motion = velocity: v_x(t) (muParser).");
          prm.add_parameter("Velocity y [m/s]", t.velocity[1], "For Motion = velocity: v_y(t).");
          prm.add_parameter("Force x [N]", t.force[0], "For Motion = force: F_x(t) applied to the tool.");
          prm.add_parameter("Force y [N]", t.force[1], "For Motion = force: F_y(t).");
          prm.add_parameter("Mass [kg]", t.mass, "For Motion = force; 0: the mass of the mesh.",
                            Patterns::Double(0, max_double));
          prm.add_parameter("Friction angle [deg]", t.friction_angle,
                            "Coulomb friction between the tool and every region (the thesis "
                            "uses 5 deg steel on rock).",
                            Patterns::Double(0, 89.9));
          prm.add_parameter("Friction angles by region [deg]", t.region_friction,
                            "Per tool-material pair: 'region: angle, region: angle'; replaces "
                            "Friction angle against the regions named.");
          prm.add_parameter("Curve", t.curve,
                            "A physical curve of the mesh, not on any triangle, that is the "
                            "tool's outline (instead of Vertices): a closed loop is a polygon "
                            "(made counter-clockwise), an open one a wall pushing to the "
                            "right of its direction.");
          prm.leave_subsection();
        }
    }

    std::string trim(const std::string &s)
    {
      const auto first = s.find_first_not_of(" \t\r\n\f\v");
      if (first == std::string::npos)
        return "";
      return s.substr(first, s.find_last_not_of(" \t\r\n\f\v") - first + 1);
    }

    std::string join_path(const std::vector<std::string> &path)
    {
      std::string out;
      for (const auto &p : path)
        out += (out.empty() ? "" : " / ") + p;
      return out;
    }

    /// The statements of a parameter file as deal.II's ParameterHandler reads
    /// them (comments cut at '#', lines ending in '\' joined, whitespace made
    /// blanks, 'subsection'/'end'/'set'/'include' in lower or upper case), each
    /// with its line and the subsections around it. ParameterHandler itself lets
    /// a repeated entry or subsection override the first silently and forgets
    /// where an entry was; this scan is what finds the repeats, the named
    /// subsections to declare, and the context of an error.
    struct PrmStatement
    {
      enum Kind
      {
        set,
        subsection,
        end,
        include,
        other
      } kind;
      std::size_t              line;  ///< 1-based, first line of a joined statement
      std::string              name;  ///< entry or subsection name
      std::string              value; ///< of a set
      std::vector<std::string> path;  ///< enclosing subsections
    };

    std::vector<PrmStatement> scan_statements(const std::string &text)
    {
      std::vector<PrmStatement> out;
      std::istringstream        in(text);
      std::string               raw, joined;
      std::size_t               line = 0, first_line = 0;
      std::vector<std::string>  path;
      auto starts = [](const std::string &s, const char *lower, const char *upper) {
        const std::size_t n = std::strlen(lower);
        return s.compare(0, n, lower) == 0 || s.compare(0, n, upper) == 0;
      };
      while (std::getline(in, raw))
        {
          ++line;
          raw = trim(raw);
          if (joined.empty())
            first_line = line;
          if (!raw.empty() && raw.back() == '\\')
            {
              joined += raw.substr(0, raw.size() - 1);
              continue;
            }
          std::string s = joined + raw;
          joined.clear();
          const auto hash = s.find('#');
          if (hash != std::string::npos)
            s.erase(hash);
          std::replace_if(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c); }, ' ');
          s = trim(s);
          if (s.empty())
            continue;
          PrmStatement st{PrmStatement::other, first_line, "", "", path};
          if (starts(s, "subsection ", "SUBSECTION "))
            {
              st.kind = PrmStatement::subsection;
              st.name = trim(s.substr(11));
              path.push_back(st.name);
            }
          else if (starts(s, "end", "END"))
            {
              st.kind = PrmStatement::end;
              if (!path.empty())
                path.pop_back();
            }
          else if (starts(s, "set ", "SET "))
            {
              const auto equal = s.find('=');
              if (equal != std::string::npos)
                {
                  st.kind  = PrmStatement::set;
                  st.name  = trim(s.substr(4, equal - 4));
                  st.value = trim(s.substr(equal + 1));
                }
            }
          else if (starts(s, "include", "INCLUDE"))
            {
              st.kind  = PrmStatement::include;
              st.value = trim(s.substr(7));
            }
          out.push_back(std::move(st));
        }
      return out;
    }

    /// `statements` and, for each `include`, the included file's statements (their
    /// subsection path prefixed by the include's): what the parsed file holds.
    std::vector<PrmStatement> with_included(const std::vector<PrmStatement> &statements,
                                            int depth = 0);

    /// Top-level "subsection <Kind> <name>" statements: the Region, Interface,
    /// Boundary and Tool subsections to declare.
    void collect_named_subsections(const std::vector<PrmStatement> &statements, Entries &e)
    {
      std::set<std::string> seen;
      for (const auto &st : statements)
        {
          if (st.kind != PrmStatement::subsection || !st.path.empty() || !seen.insert(st.name).second)
            continue;
          const auto space = st.name.find(' ');
          if (space == std::string::npos)
            continue;
          const std::string kind = st.name.substr(0, space), name = trim(st.name.substr(space + 1));
          if (kind == "Region")
            e.regions.emplace_back().name = name;
          else if (kind == "Interface")
            e.interfaces.emplace_back().name = name;
          else if (kind == "Boundary")
            e.boundaries.emplace_back().name = name;
          else if (kind == "Tool")
            e.tools.emplace_back().name = name;
          else if (kind == "Probe")
            e.probes.emplace_back().name = name;
        }
    }

    /// An entry or a subsection given twice is an error: ParameterHandler would
    /// keep the last silently (a boundary condition or a material replaced by a
    /// forgotten copy further down).
    void check_repeats(const std::vector<PrmStatement> &statements, const std::string &prm_file)
    {
      std::map<std::pair<std::vector<std::string>, std::string>, std::size_t> entries, sections;
      for (const auto &st : statements)
        {
          if (st.kind != PrmStatement::set && st.kind != PrmStatement::subsection)
            continue;
          auto &seen = st.kind == PrmStatement::set ? entries : sections;
          const auto [it, inserted] = seen.emplace(std::make_pair(st.path, st.name), st.line);
          if (inserted)
            continue;
          const std::string in =
            st.path.empty() ? "" : " in subsection '" + join_path(st.path) + "'";
          if (st.kind == PrmStatement::set)
            throw InputError("'" + prm_file + "', line " + std::to_string(st.line) + ": entry '" +
                             st.name + "'" + in + " is set a second time (first at line " +
                             std::to_string(it->second) + "); give each entry once");
          throw InputError("'" + prm_file + "', line " + std::to_string(st.line) + ": subsection '" +
                           st.name + "'" + in + " is given a second time (first at line " +
                           std::to_string(it->second) + "); put all its entries in one subsection");
        }
    }

    /// deal.II writes entry paths mangled ("End_20time_20_5bs_5d": every character
    /// other than a letter or digit as _ and two hex digits); a message shows names.
    std::string demangle(const std::string &s)
    {
      std::string out;
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s[i] == '_' && i + 2 < s.size() && std::isxdigit((unsigned char)s[i + 1]) &&
            std::isxdigit((unsigned char)s[i + 2]))
          {
            out += char(std::stoi(s.substr(i + 1, 2), nullptr, 16));
            i += 2;
          }
        else
          out += s[i];
      return out;
    }

    /// Every word of deal.II's text that is a mangled name (letters, digits and
    /// "_xx" codes only, at least one code) shown demangled.
    std::string demangle_words(const std::string &text)
    {
      static const std::regex mangled(R"(\b[A-Za-z0-9]*(?:_[0-9a-f]{2}[A-Za-z0-9]*)+\b)");
      std::string             out;
      auto                    begin = std::sregex_iterator(text.begin(), text.end(), mangled);
      std::size_t             last  = 0;
      for (auto it = begin; it != std::sregex_iterator(); ++it)
        {
          out += text.substr(last, it->position() - last) + demangle(it->str());
          last = it->position() + it->length();
        }
      return out + text.substr(last);
    }

    /// "[Double 0...MAX_DOUBLE (inclusive)]" and the like as words.
    std::string allowed_values(const std::string &pattern)
    {
      std::smatch m;
      if (std::regex_match(pattern, m, std::regex(R"(\s*Selection\s+(.*?)\s*)")))
        return "one of " + std::regex_replace(m[1].str(), std::regex(R"(\|)"), ", ");
      if (std::regex_match(pattern, m, std::regex(R"(\s*(Double|Integer)\s+(\S+)\.\.\.(\S+).*)")))
        {
          const std::string what = m[1] == "Double" ? "a number" : "an integer";
          const bool        no_lo = m[2].str().find("MAX") != std::string::npos;
          const bool        no_hi = m[3].str().find("MAX") != std::string::npos;
          if (no_lo && no_hi)
            return what;
          if (no_hi)
            return what + " >= " + m[2].str();
          if (no_lo)
            return what + " <= " + m[3].str();
          return what + " from " + m[2].str() + " to " + m[3].str();
        }
      if (std::regex_match(pattern, std::regex(R"(\s*Bool\s*)")))
        return "true or false";
      return pattern;
    }

    std::string exception_text(const dealii::ExceptionBase &exc)
    {
      std::ostringstream s;
      exc.print_info(s);
      std::string text = s.str();
      // deal.II indents and wraps; keep one clean paragraph.
      text = std::regex_replace(text, std::regex(R"(\s+)"), " ");
      return std::regex_replace(text, std::regex(R"(^\s+|\s+$)"), "");
    }

    /// The candidate nearest to a misspelt name (edit distance at most a third of
    /// its length), or "".
    std::string closest(const std::string &name, const std::vector<std::string> &candidates)
    {
      std::string best;
      std::size_t best_distance = name.size() / 3 + 1;
      for (const auto &c : candidates)
        {
          std::vector<std::size_t> row(c.size() + 1);
          std::iota(row.begin(), row.end(), 0);
          for (std::size_t i = 1; i <= name.size(); ++i)
            {
              std::size_t diagonal = row[0];
              row[0]               = i;
              for (std::size_t j = 1; j <= c.size(); ++j)
                {
                  const std::size_t up = row[j];
                  row[j] = std::min({row[j] + 1, row[j - 1] + 1,
                                     diagonal + (std::tolower((unsigned char)name[i - 1]) !=
                                                 std::tolower((unsigned char)c[j - 1]))});
                  diagonal = up;
                }
            }
          if (row.back() < best_distance)
            best_distance = row.back(), best = c;
        }
      return best;
    }

    /// deal.II's parse error, told in cfm's words: file, line, subsection, entry,
    /// and what is allowed.
    std::string explain_parse_error(const std::string &deal_text, const std::string &prm_file,
                                    const std::vector<PrmStatement> &statements,
                                    const std::string &declared)
    {
      std::smatch m;
      // deal.II: "Line <N> of file <F>: ..." (ExcNoSubsection forgets the '>').
      std::string where = "'" + prm_file + "'", text = deal_text;
      const PrmStatement *statement = nullptr;
      if (std::regex_match(deal_text, m, std::regex(R"(Line <(\d+)> of file <(.*?)>?: (.*))")) &&
          m[2] == prm_file)
        {
          const std::size_t line = std::stoul(m[1]);
          for (const auto &st : statements)
            if (st.line <= line)
              statement = &st;
          where += ", line " + m[1].str();
          text = m[3];
          if (statement && !statement->path.empty())
            where += ", subsection '" + join_path(statement->path) + "'";
        }
      // The entries and subsections that exist, from the declared ones as printed.
      auto names_in = [&](const std::vector<std::string> &path, const PrmStatement::Kind kind) {
        std::vector<std::string> names;
        for (const auto &st : scan_statements(declared))
          if (st.kind == kind && st.path == path &&
              std::find(names.begin(), names.end(), st.name) == names.end())
            names.push_back(st.name);
        return names;
      };
      auto known_in = [&](const std::vector<std::string> &path, const PrmStatement::Kind kind) {
        std::string list;
        for (const auto &n : names_in(path, kind))
          list += (list.empty() ? "'" : ", '") + n + "'";
        return list;
      };
      if (std::regex_match(text, m, std::regex(R"(The entry value (.*) for the entry named (.*) does not match the given pattern: \[(.*)\])")))
        return where + ", entry '" + m[2].str() + "': '" + m[1].str() + "' is not allowed; allowed: " +
               allowed_values(m[3]);
      if (std::regex_match(text, m, std::regex(R"(No entry with name <(.*)> was declared in the current subsection\.)")))
        {
          const auto  path    = statement ? statement->path : std::vector<std::string>{};
          const auto  nearest = closest(m[1].str(), names_in(path, PrmStatement::set));
          return where + ": there is no entry '" + m[1].str() + "' here" +
                 (nearest.empty() ? "" : " (did you mean '" + nearest + "'?)") + "; the entries of " +
                 (path.empty() ? std::string("the top level") :
                                 "subsection '" + join_path(path) + "'") +
                 " are " + known_in(path, PrmStatement::set);
        }
      if (std::regex_match(text, m, std::regex(R"(There is no such subsection to be entered: (.*))")))
        {
          const auto path = statement ? statement->path : std::vector<std::string>{};
          std::string known = known_in(path, PrmStatement::subsection);
          if (path.empty())
            known = "'Simulation', 'Mesh', 'Output', 'Region <physical surface>', 'Interface "
                    "<region>-<region>', 'Boundary <physical curve>', 'Tool <name>', 'Probe <name>'";
          const std::string name = statement ? statement->name : m[1].str();
          const auto nearest = closest(name, names_in(path, PrmStatement::subsection));
          return where + ": there is no subsection '" + name + "' here" +
                 (nearest.empty() ? "" : " (did you mean '" + nearest + "'?)") + "; " +
                 (known.empty() ? "this subsection has none" : "allowed: " + known);
        }
      if (text == "There is no subsection to leave here.")
        return where + ": 'end' without a 'subsection' to close";
      if (std::regex_match(text, std::regex(R"(There are unequal numbers of 'subsection' and 'end'.*)")))
        {
          // The subsections still open at the end of the file.
          std::vector<const PrmStatement *> open;
          for (const auto &st : statements)
            if (st.kind == PrmStatement::subsection)
              open.push_back(&st);
            else if (st.kind == PrmStatement::end && !open.empty())
              open.pop_back();
          return where + ": " +
                 (open.empty() ? std::string("unequal numbers of 'subsection' and 'end'") :
                                 "subsection '" + open.back()->name + "' (line " +
                                   std::to_string(open.back()->line) + ") has no 'end'");
        }
      if (std::regex_match(text, m, std::regex(R"(The line <(.*)> could not be parsed: .*)")))
        return where + ": '" + m[1].str() + "' is not a statement (allowed: 'set <entry> = <value>', "
               "'subsection <name>', 'end', 'include <file>', '# comment')";
      if (std::regex_match(text, m, std::regex(R"(.*The following parameters (.*?) have not been set\..*)")))
        {
          std::string        missing;
          std::istringstream names(m[1].str());
          std::string        name;
          while (names >> name)
            {
              // "Simulation.End_20time_20_5bs_5d": subsections and the entry, mangled.
              std::vector<std::string> parts;
              std::stringstream        split(name);
              std::string              part;
              while (std::getline(split, part, '.'))
                parts.push_back(demangle(part));
              const std::string entry = parts.back();
              parts.pop_back();
              missing += std::string(missing.empty() ? "" : "; ") + "entry '" + entry + "'" +
                         (parts.empty() ? "" : " in subsection '" + join_path(parts) + "'");
            }
          return where + ": " + missing + " must be set (it has no default)";
        }
      return where + ": " + demangle_words(text);
    }

    std::vector<std::string> split_list(const std::string &s)
    {
      std::vector<std::string> out;
      std::stringstream        in(s);
      std::string              item;
      while (std::getline(in, item, ','))
        {
          item = std::regex_replace(item, std::regex(R"(^\s+|\s+$)"), "");
          if (!item.empty())
            out.push_back(item);
        }
      return out;
    }
  } // namespace

  namespace
  {
    /// `include FILE` lines of `content` with FILE relative to `prm_file`'s
    /// directory, as a user reads them (deal.II's ParameterHandler opens FILE
    /// against the working directory). Line numbers stay. A missing file is an
    /// error naming the file and line.
    std::string resolve_includes(const std::string &content, const std::string &prm_file)
    {
      std::istringstream in(content);
      std::string        out, raw;
      std::size_t        line = 0;
      const auto         base = std::filesystem::path(prm_file).parent_path();
      while (std::getline(in, raw))
        {
          ++line;
          std::string s = trim(raw);
          if (const auto hash = s.find('#'); hash != std::string::npos)
            s = trim(s.substr(0, hash));
          if ((s.compare(0, 8, "include ") == 0 || s.compare(0, 8, "INCLUDE ") == 0))
            {
              std::filesystem::path file = trim(s.substr(8));
              if (file.is_relative())
                file = base / file;
              if (!std::filesystem::is_regular_file(file))
                throw InputError("'" + prm_file + "', line " + std::to_string(line) + ": include '" +
                                 trim(s.substr(8)) + "': no such file (looked for '" + file.string() +
                                 "'; a relative path is taken from the directory of the file that "
                                 "includes it)");
              // deal.II opens FILE itself: its own includes would be taken from the
              // working directory, so they must be absolute.
              std::ifstream     included(file);
              std::stringstream text;
              text << included.rdbuf();
              for (const auto &st : scan_statements(text.str()))
                if (st.kind == PrmStatement::include && std::filesystem::path(st.value).is_relative())
                  throw InputError("'" + file.string() + "', line " + std::to_string(st.line) +
                                   ": an included file's own include needs an absolute path ("
                                   "only the scene's includes are taken relative to its directory)");
              out += "include " + file.string() + "\n";
              continue;
            }
          out += raw + "\n";
        }
      return out;
    }

    /// The text of a parameter file (a UTF-8 byte-order mark, which some Windows
    /// editors write, removed).
    std::string read_parameter_text(const std::string &prm_file)
    {
      if (std::filesystem::is_directory(prm_file))
        throw InputError("'" + prm_file + "' is a directory, not a parameter file");
      std::ifstream in(prm_file);
      if (!in)
        throw InputError("cannot open parameter file '" + prm_file + "'");
      std::stringstream text;
      text << in.rdbuf();
      std::string content = text.str();
      if (content.compare(0, 3, "\xEF\xBB\xBF") == 0)
        content.erase(0, 3);
      return resolve_includes(content, prm_file);
    }

    std::vector<PrmStatement> with_included(const std::vector<PrmStatement> &statements,
                                            const int depth)
    {
      std::vector<PrmStatement> out = statements;
      for (const auto &st : statements)
        if (st.kind == PrmStatement::include)
          {
            if (depth >= 16)
              throw InputError("'" + st.value + "': includes nested more than 16 deep (a file that "
                               "includes itself?)");
            for (auto inner : with_included(scan_statements(read_parameter_text(st.value)), depth + 1))
            {
              inner.path.insert(inner.path.begin(), st.path.begin(), st.path.end());
              out.push_back(std::move(inner));
            }
          }
      return out;
    }

    /// Parses `content` into the declared handler; a deal.II error becomes an
    /// InputError with the line and the entry (explain_parse_error), then `hint`.
    /// Entries and subsections given twice are refused (check_repeats).
    void parse_parameters(ParameterHandler &prm, const std::string &content,
                          const std::string &prm_file, const std::vector<PrmStatement> &statements,
                          const std::string &hint)
    {
      try
        {
          std::istringstream input(content);
          prm.parse_input(input, prm_file, "", false);
          prm.assert_that_entries_have_been_set();
        }
      catch (const dealii::ExceptionBase &exc)
        {
          std::ostringstream declared;
          prm.print_parameters(declared, ParameterHandler::ShortPRM);
          throw InputError(explain_parse_error(exception_text(exc), prm_file, statements,
                                               declared.str()) +
                           hint);
        }
      check_repeats(statements, prm_file);
    }

    /// A monitor parameter's pattern, from its declared text (monitors/monitor.h).
    std::unique_ptr<Patterns::PatternBase> monitor_pattern(const std::string &p)
    {
      if (p == "double")
        return std::make_unique<Patterns::Double>();
      if (p == "double >= 0" || p == "double > 0") // > 0: the law's create() checks 0
        return std::make_unique<Patterns::Double>(0);
      if (p == "integer")
        return std::make_unique<Patterns::Integer>();
      if (p == "bool")
        return std::make_unique<Patterns::Bool>();
      if (p.rfind("selection ", 0) == 0)
        return std::make_unique<Patterns::Selection>(p.substr(10));
      return std::make_unique<Patterns::Anything>();
    }

    /// `subsection Monitor <name>` for every registered monitor with parameters,
    /// so that --help-parameters documents them all.
    void declare_monitors(ParameterHandler &prm)
    {
      for (const auto *r : monitors::registered_monitors())
        {
          if (r->parameters.empty())
            continue;
          prm.enter_subsection("Monitor " + r->name);
          for (const auto &par : r->parameters)
            prm.declare_entry(par.name, par.default_value, *monitor_pattern(par.pattern),
                              par.documentation);
          prm.leave_subsection();
        }
    }
  } // namespace

  std::string entry_value(const std::string &content, const std::vector<std::string> &path,
                          const std::string &entry)
  {
    std::string value;
    for (const auto &st : scan_statements(content))
      if (st.kind == PrmStatement::set && st.path == path && st.name == entry)
        value = st.value;
    return value;
  }

  Setting parse_setting(const std::string &text)
  {
    const auto equal = text.find('=');
    Setting    out;
    if (equal != std::string::npos)
      {
        // '/' separates subsections, except inside a unit's brackets ("[m/s]").
        const std::string path = trim(text.substr(0, equal));
        std::string       part;
        int               depth = 0;
        for (const char c : path)
          {
            depth += c == '[' ? 1 : c == ']' ? -1 : 0;
            if (c == '/' && depth == 0)
              out.path.push_back(trim(part)), part.clear();
            else
              part += c;
          }
        out.entry = trim(part);
        out.value = trim(text.substr(equal + 1));
      }
    if (equal == std::string::npos || out.entry.empty() ||
        std::any_of(out.path.begin(), out.path.end(), [](const std::string &p) { return p.empty(); }))
      throw InputError("--set '" + text +
                       "': expected 'Subsection/Entry = value', e.g. 'Interface rock-rock/"
                       "Cohesion [MPa] = 50' or 'Simulation/End time [s] = 1e-3'");
    return out;
  }

  std::string apply_settings(const std::string &content, const std::vector<Setting> &settings)
  {
    std::vector<std::string> lines;
    {
      std::istringstream in(content);
      for (std::string l; std::getline(in, l);)
        lines.push_back(l);
    }
    std::vector<std::vector<std::string>> inserted(lines.size() + 1); // after line i (1-based)
    std::string                           appended;
    std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> new_blocks;
    const auto                            statements = scan_statements(content);
    for (const auto &set : settings)
      {
        const std::string line = "set " + set.entry + " = " + set.value;
        // The entry where the file sets it: the line replaced (a continued
        // statement's further lines emptied).
        auto given = std::find_if(statements.rbegin(), statements.rend(), [&](const PrmStatement &st) {
          return st.kind == PrmStatement::set && st.path == set.path && st.name == set.entry;
        });
        if (given != statements.rend())
          {
            std::size_t i = given->line - 1;
            bool continued = !trim(lines[i]).empty() && trim(lines[i]).back() == '\\';
            lines[i]       = std::string(2 * set.path.size(), ' ') + line;
            while (continued && ++i < lines.size())
              {
                continued = !trim(lines[i]).empty() && trim(lines[i]).back() == '\\';
                lines[i].clear();
              }
            continue;
          }
        // Its subsection, if the file has it: the entry added at its start.
        auto section = std::find_if(statements.begin(), statements.end(), [&](const PrmStatement &st) {
          if (st.kind != PrmStatement::subsection || st.path.size() + 1 != set.path.size())
            return false;
          auto full = st.path;
          full.push_back(st.name);
          return full == set.path;
        });
        if (!set.path.empty() && section != statements.end())
          {
            inserted[section->line].push_back(std::string(2 * set.path.size(), ' ') + line);
            continue;
          }
        // Neither: a new block at the end, one per subsection however many
        // settings go into it. (A parent the file has would then be given twice;
        // the repeat check refuses that with its line.)
        auto block = std::find_if(new_blocks.begin(), new_blocks.end(),
                                  [&](const auto &b) { return b.first == set.path; });
        if (block == new_blocks.end())
          block = new_blocks.insert(new_blocks.end(), {set.path, {}});
        block->second.push_back(line);
      }
    for (const auto &[path, entries] : new_blocks)
      {
        std::string indent;
        for (const auto &p : path)
          appended += indent + "subsection " + p + "\n", indent += "  ";
        for (const auto &line : entries)
          appended += indent + line + "\n";
        for (std::size_t d = path.size(); d-- > 0;)
          appended += std::string(2 * d, ' ') + "end\n";
      }
    std::string out;
    for (std::size_t i = 0; i < lines.size(); ++i)
      {
        out += lines[i] + "\n";
        for (const auto &l : inserted[i + 1])
          out += l + "\n";
      }
    if (!settings.empty())
      out += "# --set\n" + appended;
    return out;
  }

  Scene read_scene(const std::string &prm_file, const std::string &output_override,
                   const std::vector<Setting> &settings)
  {
    auto fail = [&](const std::string &where, const std::string &what) -> InputError {
      return InputError("'" + prm_file + "'" + (where.empty() ? "" : ", " + where) + ": " + what);
    };
    const std::string content    = apply_settings(read_parameter_text(prm_file), settings);
    const auto        statements = scan_statements(content);

    Entries e;
    collect_named_subsections(with_included(statements), e);
    ParameterHandler prm;
    declare(prm, e);
    declare_tools(prm, e);
    declare_probes(prm, e);
    declare_monitors(prm);
    parse_parameters(prm, content, prm_file, statements,
                     " (run './cfm run --help-parameters' for every entry and its allowed values)");

    Scene scene;
    scene.prm_file = prm_file;
    scene.title    = e.title;
    const auto base = std::filesystem::path(prm_file).parent_path();

    // Mesh.
    if (e.mesh_file.empty())
      throw fail("subsection 'Mesh', entry 'File'", "a mesh file is required");
    const auto mesh_path = std::filesystem::path(e.mesh_file).is_absolute() ?
                             std::filesystem::path(e.mesh_file) :
                             base / e.mesh_file;
    if (!std::filesystem::exists(mesh_path))
      throw fail("subsection 'Mesh', entry 'File'",
                 "mesh file '" + mesh_path.string() + "' does not exist");
    const auto ext = mesh_path.extension().string();
    if (ext != ".msh" && ext != ".geo")
      throw fail("subsection 'Mesh', entry 'File'",
                 "'" + mesh_path.string() + "' is neither a .msh nor a .geo file");
    scene.mesh_file   = mesh_path.string();
    for (const auto &item : split_list(e.geometry_parameters))
      {
        const auto eq = item.find('=');
        auto trim = [](std::string t) {
          t.erase(0, t.find_first_not_of(" \t"));
          t.erase(t.find_last_not_of(" \t") + 1);
          return t;
        };
        const std::string name = eq == std::string::npos ? "" : trim(item.substr(0, eq));
        const std::string text = eq == std::string::npos ? "" : trim(item.substr(eq + 1));
        std::size_t used = 0;
        double      value = 0;
        try
          {
            value = std::stod(text, &used);
          }
        catch (const std::exception &)
          {
            used = 0;
          }
        if (name.empty() || name.find_first_of(" '\"$;") != std::string::npos || used == 0 ||
            used != text.size())
          throw fail("subsection 'Mesh', entry 'Geometry parameters'",
                     "'" + item + "' is not 'name = number' (allowed: a comma-separated list "
                     "of them)");
        scene.geometry_parameters.emplace_back(name, value);
      }
    if (!scene.geometry_parameters.empty() &&
        std::filesystem::path(scene.mesh_file).extension() != ".geo")
      throw fail("subsection 'Mesh', entry 'Geometry parameters'",
                 "is for a .geo File (the File is a mesh)");
    if (e.generator == "particles")
      {
        if (mesh_path.extension() != ".geo")
          throw fail("subsection 'Mesh', entry 'File'",
                     "'Generator = particles' fills the surfaces of a .geo geometry; '" +
                       e.mesh_file + "' is not one");
        if (!(e.minimum_spacing > 0))
          throw fail("subsection 'Mesh', entry 'Minimum spacing'",
                     "must be > 0 with 'Generator = particles'");
        scene.particle_spacing = e.minimum_spacing;
        scene.mesh_seed        = (unsigned long)e.mesh_seed;
      }
    else if (e.minimum_spacing > 0)
      throw fail("subsection 'Mesh', entry 'Minimum spacing'",
                 "is for 'Generator = particles' (the Generator is gmsh)");
    scene.length_unit = e.length_unit == "m" ? 1 : e.length_unit == "cm" ? 1e-2 :
                        e.length_unit == "mm" ? 1e-3 : 1e-6;
    scene.model.precracked_curves = split_list(e.precracked);

    // Simulation.
    scene.model.plane_strain = e.plane == "plane strain";
    scene.model.thickness    = e.thickness;
    if (!(e.thickness > 0))
      throw fail("subsection 'Simulation', entry 'Thickness [m]'", "must be > 0");
    if (!(e.end_time > 0))
      throw fail("subsection 'Simulation', entry 'End time [s]'", "must be > 0");
    if (!(e.safety_factor >= 0 && e.safety_factor <= 1))
      throw fail("subsection 'Simulation', entry 'Safety factor'",
                 "must be in (0, 1], or 0 for the automatic choice");
    auto &s         = scene.solver;
    s.end_time      = e.end_time;
    s.time_step     = e.time_step;
    s.safety_factor = e.safety_factor;
    s.local_damping = e.local_damping;
    scene.initial_state        = e.initial_state;
    scene.relaxation.tolerance = e.relaxation_tolerance;
    scene.static_solver        = e.static_solver;
    scene.relaxation.damping   = e.relaxation_damping;
    scene.relaxation.max_steps = std::size_t(e.relaxation_steps);
    scene.model.mass_scaling = e.mass_scaling;
    if (e.loading == "staged")
      {
        if (!(e.stage_duration > 0))
          throw fail("subsection 'Quasi-static', entry 'Stage duration [s]'",
                     "must be > 0 for 'Loading = staged' (the loading time per stage)");
        if (!(e.local_damping > 0))
          throw fail("subsection 'Quasi-static', entry 'Loading'",
                     "'staged' relaxes each stage with local damping: set 'Local damping' "
                     "in subsection 'Simulation' (0.7-0.85 is usual), or use 'continuous'");
        if (!(e.force_tolerance > 0))
          throw fail("subsection 'Quasi-static', entry 'Unbalanced force tolerance'",
                     "must be > 0 for 'Loading = staged'");
        s.staged.stage_duration       = e.stage_duration;
        s.staged.tolerance            = e.force_tolerance;
        s.staged.max_relaxation_steps = std::size_t(e.max_relaxation_steps);
      }
    else if (e.stage_duration > 0)
      scene.warnings.push_back("'" + prm_file + "', subsection 'Quasi-static', entry 'Stage "
                               "duration [s]': ignored, as 'Loading' is continuous");
    scene.quasi_static = e.local_damping > 0 || e.mass_scaling > 1 || e.loading == "staged";
    scene.mpi_model      = e.mpi_model;
    scene.per_rank_model = e.mpi_model == "per rank"; // (auto: the run decides, by its ranks)
    scene.kinetic_energy_limit = e.kinetic_limit;
    scene.damping_work_limit   = e.damping_limit;
    s.contact           = e.contact;
    s.contact_stiffness = e.contact_stiffness;
    s.contact_friction_angle = e.contact_friction_angle * M_PI / 180;
    s.contact_damping   = e.contact_damping;
    s.kinematics    = e.kinematics == "small strain" ? dynamics::Kinematics::small_strain :
                                                       dynamics::Kinematics::corotational;
    s.body_force    = {e.body_force[0], e.body_force[1]};
    for (int d = 0; d < 2; ++d)
      try
        {
          if (!e.initial_velocity[d].empty() && e.initial_velocity[d] != "0")
            s.initial_velocity[d].emplace(e.initial_velocity[d],
                                          "'" + prm_file + "', subsection 'Simulation', entry "
                                          "'Initial velocity " + (d ? "y" : "x") + " [m/s]'");
        }
      catch (const std::invalid_argument &x)
        {
          throw fail(std::string("subsection 'Simulation', entry 'Initial velocity ") +
                       (d ? "y" : "x") + " [m/s]'",
                     x.what());
        }

    // Regions and interface materials.
    if (e.regions.empty())
      throw fail("", "no 'subsection Region <physical surface>' given; every physical "
                     "surface of the mesh needs one");
    for (const auto &r : e.regions)
      {
        const std::string where = "subsection 'Region " + r.name + "'";
        if (!(r.youngs_modulus_GPa > 0))
          throw fail(where + ", entry 'Young's modulus [GPa]'", "must be > 0");
        if (!(r.density > 0))
          throw fail(where + ", entry 'Density [kg/m^3]'", "must be > 0");
        if (!(r.poissons_ratio < 0.5 && r.poissons_ratio > -1))
          throw fail(where + ", entry 'Poisson's ratio'", "must be in (-1, 0.5)");
        scene.model.regions.push_back(
          {r.name, r.type == "breakable" ? model::RegionType::breakable : model::RegionType::elastic,
           {r.youngs_modulus_GPa * 1e9, r.poissons_ratio, r.density}});
      }
    for (const auto &i : e.interfaces)
      {
        const std::string where = "subsection 'Interface " + i.name + "'";
        // "<region>-<region>": split at the dash that leaves two declared regions.
        std::string a, b;
        for (std::size_t k = i.name.find('-'); k != std::string::npos; k = i.name.find('-', k + 1))
          {
            const std::string l = i.name.substr(0, k), r = i.name.substr(k + 1);
            bool              hl = false, hr = false;
            for (const auto &reg : e.regions)
              hl |= reg.name == l, hr |= reg.name == r;
            if (hl && hr)
              a = l, b = r;
          }
        if (a.empty())
          throw fail(where, "the name must be '<region>-<region>' with two declared regions");
        // Micro-parameters from the rock (Eq 5-27, 5-30, 5-31), written back into the
        // parameter handler so that used.prm shows what the run used.
        double fracture_energy = i.fracture_energy;
        double k_t_MPa_per_mm = i.normal_stiffness_MPa_per_mm,
               k_s_MPa_per_mm = i.shear_stiffness_MPa_per_mm;
        if (i.micro_parameters == "from rock")
          {
            for (const auto &[entry, value] :
                 {std::pair<std::string, double>{"Normal stiffness [MPa/mm]", k_t_MPa_per_mm},
                  {"Shear stiffness [MPa/mm]", k_s_MPa_per_mm},
                  {"Fracture energy [J/m^2]", i.fracture_energy},
                  {"Ultimate opening [um]", i.ultimate_opening_um}})
              if (value != 0)
                throw fail(where + ", entry '" + entry + "'",
                           "computed with 'Micro-parameters = from rock': remove it (or use "
                           "'Micro-parameters = given')");
            for (const auto &[entry, value] :
                 {std::pair<std::string, double>{"Rock tensile strength [MPa]", i.rock_tensile_strength_MPa},
                  {"Mode I toughness [MPa m^0.5]", i.mode_I_toughness},
                  {"Mode II toughness [MPa m^0.5]", i.mode_II_toughness},
                  {"Beta", i.beta}})
              if (!(value > 0))
                throw fail(where + ", entry '" + entry + "'",
                           "must be > 0 with 'Micro-parameters = from rock'");
            const RegionEntries *ra = nullptr, *rb = nullptr;
            for (const auto &reg : e.regions)
              {
                if (reg.name == a)
                  ra = &reg;
                if (reg.name == b)
                  rb = &reg;
              }
            if (ra->youngs_modulus_GPa != rb->youngs_modulus_GPa ||
                ra->poissons_ratio != rb->poissons_ratio)
              throw fail(where, "'Micro-parameters = from rock' needs the same Young's modulus "
                                "and Poisson's ratio in regions '" + a + "' and '" + b +
                                "'; give k_t, k_s and G_f instead");
            const auto m = laws::micro_parameters(
              {ra->youngs_modulus_GPa * 1e9, ra->poissons_ratio, i.rock_tensile_strength_MPa * 1e6,
               i.mode_I_toughness * 1e6, i.mode_II_toughness * 1e6},
              e.plane == "plane strain" ? laws::PlaneState::strain : laws::PlaneState::stress,
              i.beta);
            k_t_MPa_per_mm  = m.normal_stiffness * 1e-9;
            k_s_MPa_per_mm  = m.shear_stiffness * 1e-9;
            fracture_energy = m.fracture_energy;
            prm.enter_subsection("Interface " + i.name);
            prm.set("Normal stiffness [MPa/mm]", k_t_MPa_per_mm);
            prm.set("Shear stiffness [MPa/mm]", k_s_MPa_per_mm);
            prm.set("Fracture energy [J/m^2]", fracture_energy);
            prm.leave_subsection();
          }
        else
          {
            if (!(k_t_MPa_per_mm > 0))
              throw fail(where + ", entry 'Normal stiffness [MPa/mm]'",
                         "must be set and > 0 (or 'Micro-parameters = from rock')");
            if (!(k_s_MPa_per_mm > 0))
              throw fail(where + ", entry 'Shear stiffness [MPa/mm]'",
                         "must be set and > 0 (or 'Micro-parameters = from rock')");
          }
        // The law: `Law`, or elastic springs for `Unbreakable = true` (R1's name).
        if (i.unbreakable && i.law != "RI" && i.law != "elastic")
          throw fail(where + ", entry 'Unbreakable'",
                     "'Unbreakable = true' is 'Law = elastic'; remove one of them");
        const std::string            law_name = i.unbreakable ? "elastic" : i.law;
        const laws::LawRegistration *chosen   = laws::find_law(law_name);
        for (const auto *r : laws::registered_laws())
          for (const auto &entry : r->entries)
            if (i.law_values.at(entry.name) != entry.default_value &&
                std::none_of(chosen->entries.begin(), chosen->entries.end(),
                             [&](const laws::LawEntry &c) { return c.name == entry.name; }))
              throw fail(where + ", entry '" + entry.name + "'",
                         "belongs to 'Law = " + r->name + "'; this interface has 'Law = " +
                           law_name + "': remove it");
        laws::LawInput input;
        input.where = "'" + prm_file + "', " + where;
        auto &c     = input.properties;
        c.normal_stiffness = k_t_MPa_per_mm * 1e9; // MPa/mm -> Pa/m
        c.shear_stiffness  = k_s_MPa_per_mm * 1e9;
        c.tensile_strength = i.tensile_strength_MPa * 1e6;
        c.cohesion         = i.cohesion_MPa * 1e6;
        c.friction_angle   = i.friction_angle_deg * M_PI / 180;
        if (chosen->cohesive)
          {
            if (!(c.tensile_strength > 0))
              throw fail(where + ", entry 'Tensile strength [MPa]'", "must be > 0");
            const bool energy = fracture_energy > 0, opening = i.ultimate_opening_um > 0;
            if (energy == opening)
              throw fail(where, "give exactly one of 'Fracture energy [J/m^2]' and "
                                "'Ultimate opening [um]' (> 0)");
            c.ultimate_opening =
              opening ? i.ultimate_opening_um * 1e-6 :
                        laws::ultimate_opening_from_fracture_energy(fracture_energy,
                                                                    c.tensile_strength,
                                                                    c.normal_stiffness);
            c.fracture_energy = energy ? fracture_energy : 0.0;
          }
        for (const auto &entry : chosen->entries)
          input.values[entry.name] = i.law_values.at(entry.name);
        std::shared_ptr<const laws::Law> law;
        try
          {
            law = chosen->create(input);
          }
        catch (const std::invalid_argument &x)
          {
            throw InputError(x.what());
          }
        if (e.local_damping == 0 && !law->energy_caveat().empty())
          scene.warnings.push_back("'" + prm_file + "', " + where + ": " + law->energy_caveat() +
                                   " This run has no damping: watch the energy balance.");
        if (a == b)
          for (const auto &reg : e.regions)
            if (reg.name == a && reg.type == "elastic")
              scene.warnings.push_back("'" + prm_file + "', " + where + ": region '" + a +
                                       "' is elastic and has no interfaces inside, so this "
                                       "interface is not used (make the region 'Type = "
                                       "breakable')");
        scene.model.interface_materials.push_back({a, b, law});
      }

    // Boundary conditions.
    for (const auto &b : e.boundaries)
      {
        const std::string          where = "subsection 'Boundary " + b.name + "'";
        dynamics::BoundaryCondition bc;
        bc.boundary = b.name;
        bc.kind     = b.type == "free"         ? dynamics::BoundaryKind::free :
                      b.type == "fixed"        ? dynamics::BoundaryKind::fixed :
                      b.type == "displacement" ? dynamics::BoundaryKind::displacement :
                      b.type == "velocity"     ? dynamics::BoundaryKind::velocity :
                      b.type == "pressure"     ? dynamics::BoundaryKind::pressure :
                      b.type == "rigid"        ? dynamics::BoundaryKind::rigid :
                      b.type == "absorbing"    ? dynamics::BoundaryKind::absorbing :
                                                 dynamics::BoundaryKind::traction;
        if (bc.kind == dynamics::BoundaryKind::pressure)
          {
            if (b.pressure.empty())
              throw fail(where + ", entry 'Pressure [Pa]'", "a pressure boundary needs p(x, y, t)");
            if (!b.x.empty() || !b.y.empty())
              throw fail(where, "a pressure boundary takes 'Pressure [Pa]', not x or y");
            try
              {
                bc.pressure.emplace(b.pressure, "'" + prm_file + "', " + where +
                                                  ", entry 'Pressure [Pa]'");
              }
            catch (const std::invalid_argument &x)
              {
                throw fail(where + ", entry 'Pressure [Pa]'", x.what());
              }
          }
        else if (!b.pressure.empty())
          throw fail(where + ", entry 'Pressure [Pa]'",
                     "only a boundary of Type = pressure takes a pressure");
        if (b.release_time >= 0)
          {
            if (bc.kind != dynamics::BoundaryKind::fixed &&
                bc.kind != dynamics::BoundaryKind::displacement &&
                bc.kind != dynamics::BoundaryKind::velocity)
              throw fail(where + ", entry 'Release time [s]'",
                         "only a fixed, displacement or velocity boundary can be released");
            bc.release_time = b.release_time;
          }
        const std::string *comp[2] = {&b.x, &b.y};
        for (int d = 0; d < 2; ++d)
          if (!comp[d]->empty())
            {
              if (bc.kind == dynamics::BoundaryKind::free || bc.kind == dynamics::BoundaryKind::fixed ||
                  bc.kind == dynamics::BoundaryKind::absorbing)
                throw fail(where + ", entry '" + (d ? "y" : "x") + "'",
                           (b.type == "absorbing" ? "an " : "a ") + b.type +
                             " boundary takes no components; leave x and y empty");
              try
                {
                  bc.component[d].emplace(*comp[d], "'" + prm_file + "', " + where +
                                                        ", entry '" + (d ? "y" : "x") + "'");
                }
              catch (const std::invalid_argument &x)
                {
                  throw fail(where + ", entry '" + (d ? "y" : "x") + "'", x.what());
                }
            }
        for (int d = 0; d < 2; ++d)
          if (!b.force[d].empty())
            {
              const std::string entry = where + ", entry 'Force " + (d ? "y" : "x") + " [N]'";
              if (bc.kind != dynamics::BoundaryKind::rigid)
                throw fail(entry, "only a boundary of Type = rigid takes a force");
              if (bc.component[d])
                throw fail(entry, std::string("the body's ") + (d ? "y" : "x") +
                                    " velocity is prescribed; give either '" + (d ? "y" : "x") +
                                    "' or the force, not both");
              try
                {
                  bc.force[d].emplace(b.force[d], "'" + prm_file + "', " + entry);
                }
              catch (const std::invalid_argument &x)
                {
                  throw fail(entry, x.what());
                }
            }
        if ((bc.kind == dynamics::BoundaryKind::displacement ||
             bc.kind == dynamics::BoundaryKind::velocity ||
             bc.kind == dynamics::BoundaryKind::traction) &&
            !bc.component[0] && !bc.component[1])
          throw fail(where, "a " + b.type + " boundary needs x, y or both");
        s.boundary_conditions.push_back(std::move(bc));
      }

    // Tools.
    for (const auto &t : e.tools)
      {
        const std::string      where = "subsection 'Tool " + t.name + "'";
        dynamics::ToolSettings tool;
        tool.name           = t.name;
        tool.friction_angle = t.friction_angle * M_PI / 180;
        tool.mass           = t.mass;
        tool.motion = t.motion == "velocity" ? dynamics::ToolMotion::velocity :
                      t.motion == "force"    ? dynamics::ToolMotion::force :
                                               dynamics::ToolMotion::fixed;
        for (const auto &item : split_list(t.region_friction))
          {
            const auto colon = item.find(':');
            double     angle = -1;
            try
              {
                if (colon != std::string::npos)
                  angle = std::stod(item.substr(colon + 1));
              }
            catch (const std::exception &)
              {
              }
            if (colon == std::string::npos || !(angle >= 0 && angle < 90))
              throw fail(where + ", entry 'Friction angles by region [deg]'",
                         "'" + item + "' is not 'region: angle' with 0 <= angle < 90");
            tool.region_friction.push_back(
              {std::regex_replace(item.substr(0, colon), std::regex(R"(^\s+|\s+$)"), ""),
               angle * M_PI / 180});
          }
        tool.curve = t.curve;
        if (!t.curve.empty() && !t.vertices.empty())
          throw fail(where, "give the outline by 'Vertices' or by 'Curve', not both");
        for (const auto &[x, y] : parse_points(t.vertices, [&](const std::string &what) {
               return fail(where + ", entry 'Vertices'", what);
             }))
          tool.vertices.push_back({x * scene.length_unit, y * scene.length_unit});
        if (tool.vertices.size() < 2 && t.curve.empty())
          throw fail(where + ", entry 'Vertices'", "a tool needs at least 2 vertices (or a Curve)");
        tool.closed = tool.vertices.size() > 2;
        if (tool.closed && !(dynamics::twice_signed_area(tool.vertices) > 0))
          throw fail(where + ", entry 'Vertices'",
                     "the outline must go counter-clockwise and enclose an area");
        for (int d = 0; d < 2; ++d)
          {
            const std::string axis = d ? "y" : "x";
            const auto       &v = t.velocity[d], &f = t.force[d];
            if (!v.empty() && tool.motion != dynamics::ToolMotion::velocity)
              throw fail(where + ", entry 'Velocity " + axis + " [m/s]'", "only Motion = velocity takes a velocity");
            if (!f.empty() && tool.motion != dynamics::ToolMotion::force)
              throw fail(where + ", entry 'Force " + axis + " [N]'", "only Motion = force takes a force");
            try
              {
                if (!v.empty())
                  tool.velocity[d].emplace(v, "'" + prm_file + "', " + where +
                                                 ", entry 'Velocity " + axis + " [m/s]'");
                if (!f.empty())
                  tool.force[d].emplace(f, "'" + prm_file + "', " + where + ", entry 'Force " +
                                              axis + " [N]'");
              }
            catch (const std::invalid_argument &x)
              {
                throw fail(where + ", entry '" + (v.empty() ? "Force " + axis + " [N]" : "Velocity " + axis + " [m/s]") + "'", x.what());
              }
          }
        if (tool.motion == dynamics::ToolMotion::velocity && !tool.velocity[0] && !tool.velocity[1])
          throw fail(where, "Motion = velocity needs 'Velocity x [m/s]', 'Velocity y [m/s]' or both");
        if (tool.motion == dynamics::ToolMotion::force && !tool.force[0] && !tool.force[1])
          throw fail(where, "Motion = force needs 'Force x [N]', 'Force y [N]' or both");
        if (!e.contact)
          throw fail(where, "tools act through contact: set 'Contact = true' in subsection 'Simulation'");
        s.tools.push_back(std::move(tool));
      }

    // Probes.
    for (const auto &p : e.probes)
      {
        const std::string where = "subsection 'Probe " + p.name + "'";
        ProbeSpec         probe;
        probe.name  = p.name;
        probe.where = "'" + prm_file + "', " + where;
        probe.curve = p.curve;
        for (const auto &[x, y] : parse_points(p.points, [&](const std::string &what) {
               return fail(where + ", entry 'Points'", what);
             }))
          probe.points.push_back({x * scene.length_unit, y * scene.length_unit});
        if (probe.points.empty() == probe.curve.empty())
          throw fail(where, "give where to sample by 'Points' or by 'Curve' (one of them)");
        if (!std::regex_match(p.name, std::regex(R"([A-Za-z0-9_.+-]+)")))
          throw fail(where, "a probe's name is its file's (probe_<name>.csv): letters, digits, "
                            "'_', '-', '.', '+' only");
        probe.interval     = p.interval > 0 ? p.interval :
                             e.series_interval > 0 ? e.series_interval : e.end_time / 200;
        const auto wanted  = split_list(p.quantities);
        auto       has     = [&](const char *q) {
          return std::find(wanted.begin(), wanted.end(), q) != wanted.end();
        };
        probe.displacement = has("displacement");
        probe.velocity     = has("velocity");
        probe.stress       = has("stress");
        if (!probe.displacement && !probe.velocity && !probe.stress)
          throw fail(where + ", entry 'Quantities'", "name at least one of displacement, velocity, stress");
        scene.probes.push_back(std::move(probe));
      }

    // Output.
    auto &o = scene.output;
    o.directory = !output_override.empty() ? output_override :
                  !e.output_directory.empty() ?
                                             e.output_directory :
                                             "output/" + std::filesystem::path(prm_file).stem().string();
    o.series_interval = e.series_interval > 0 ? e.series_interval : e.end_time / 200;
    o.field_interval  = e.field_interval > 0 ? e.field_interval : e.end_time / 20;
    o.write_fields    = e.write_fields;
    o.checkpoint_interval = e.checkpoint_interval;
    o.field_format    = e.field_format == "hdf5" ? FieldFormat::hdf5 : FieldFormat::vtu;
    {
      const auto chosen = split_list(e.fields);
      auto       has    = [&](const char *f) {
        return std::find(chosen.begin(), chosen.end(), f) != chosen.end();
      };
      o.fields.bulk         = has("bulk");
      o.fields.damaged_only = has("damaged interfaces");
      o.fields.interfaces   = has("interfaces") || o.fields.damaged_only;
      if (has("interfaces") && o.fields.damaged_only)
        throw fail("subsection 'Output', entry 'Fields'",
                   "'interfaces' writes every interface point, 'damaged interfaces' only the "
                   "damaged ones: name one of them");
      if (!o.fields.bulk && !o.fields.interfaces && e.write_fields)
        throw fail("subsection 'Output', entry 'Fields'",
                   "names nothing to write; set 'Write fields = false' for no frames");
    }

    // Monitors: registered names, each once, with their parameters.
    for (const auto &name : split_list(e.monitors))
      {
        const auto *r = monitors::find_monitor(name);
        if (!r)
          throw fail("subsection 'Output', entry 'Monitors'",
                     "'" + name + "' is not a monitor; allowed: " + monitors::monitor_names());
        for (const auto &m : scene.monitors)
          if (m.name == name)
            throw fail("subsection 'Output', entry 'Monitors'", "'" + name + "' is listed twice");
        MonitorRequest request{name, {}};
        if (!r->parameters.empty())
          {
            prm.enter_subsection("Monitor " + name);
            for (const auto &par : r->parameters)
              request.values[par.name] = prm.get(par.name);
            prm.leave_subsection();
          }
        scene.monitors.push_back(std::move(request));
      }

    std::ostringstream used;
    prm.print_parameters(used, ParameterHandler::PRM);
    scene.used_parameters = used.str();
    return scene;
  }

  namespace
  {
    /// (subsection path "A/B", entry) -> value of every `set` in a PRM listing.
    /// (The pair, not one "A/B/E" string: an entry's unit may hold a '/'.)
    std::map<std::pair<std::string, std::string>, std::string> listed_entries(const std::string &listing)
    {
      std::map<std::pair<std::string, std::string>, std::string> entries;
      std::vector<std::string>                                    path;
      std::istringstream                                          in(listing);
      auto trim = [](std::string s) {
        const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
        return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
      };
      for (std::string line; std::getline(in, line);)
        {
          const std::string t = trim(line);
          if (t.rfind("subsection ", 0) == 0)
            path.push_back(trim(t.substr(11)));
          else if (t == "end" && !path.empty())
            path.pop_back();
          else if (t.rfind("set ", 0) == 0)
            {
              const auto equals = t.find('=');
              if (equals == std::string::npos)
                continue;
              std::string value = t.substr(equals + 1);
              if (const auto note = value.rfind("# default:"); note != std::string::npos)
                value = value.substr(0, note);
              std::string joined;
              for (const auto &p : path)
                joined += (joined.empty() ? "" : "/") + p;
              entries[{joined, trim(t.substr(4, equals - 4))}] = trim(value);
            }
        }
      return entries;
    }
  } // namespace

  std::vector<std::string> parameter_differences(const std::string &before, const std::string &now,
                                                 const std::vector<std::string> &allowed)
  {
    const auto a = listed_entries(before), b = listed_entries(now);
    std::set<std::pair<std::string, std::string>> keys;
    for (const auto &[k, v] : a)
      keys.insert(k);
    for (const auto &[k, v] : b)
      keys.insert(k);
    std::vector<std::string> out;
    for (const auto &k : keys)
      {
        const std::string full = k.first.empty() ? k.second : k.first + "/" + k.second;
        if (std::find(allowed.begin(), allowed.end(), full) != allowed.end())
          continue;
        const auto x = a.find(k), y = b.find(k);
        const std::string old_value = x == a.end() ? "(absent)" : "'" + x->second + "'";
        const std::string new_value = y == b.end() ? "(absent)" : "'" + y->second + "'";
        if (old_value == new_value)
          continue;
        out.push_back((k.first.empty() ? std::string() : "subsection '" + k.first + "', ") +
                      "entry '" + k.second + "': " + old_value + " at the checkpoint, " +
                      new_value + " now");
      }
    return out;
  }

  RockInput read_rock(const std::string &prm_file)
  {
    const std::string content    = read_parameter_text(prm_file);
    const auto        statements = scan_statements(content);

    double           E_GPa = 0, nu = 0, sigma_t_MPa = 0, KI = 0, KII = 0, beta = 0.25;
    double           t_c_MPa = 0, c_c_MPa = 0;
    ParameterHandler prm;
    prm.enter_subsection("Rock");
    prm.add_parameter("Young's modulus [GPa]", E_GPa, "E of the rock (Table 6-1).",
                      Patterns::Double(0, max_double), true);
    prm.add_parameter("Poisson's ratio", nu, "nu of the rock.", Patterns::Double(0, 0.5), true);
    prm.add_parameter("Tensile strength [MPa]", sigma_t_MPa,
                      "sigma_t of the rock in Eq 5-25/5-30: the thesis uses the Brazilian "
                      "tensile strength (Table 6-7).",
                      Patterns::Double(0, max_double), true);
    prm.add_parameter("Mode I toughness [MPa m^0.5]", KI, "K_IC.",
                      Patterns::Double(0, max_double), true);
    prm.add_parameter("Mode II toughness [MPa m^0.5]", KII, "K_IIC.",
                      Patterns::Double(0, max_double), true);
    prm.add_parameter("Beta", beta,
                      "beta of Eq 5-25/5-26 (Table 5-2 for the Lennard-Jones exponents; 0.25 "
                      "as the thesis).",
                      Patterns::Double(0, max_double));
    prm.add_parameter("Interface tensile strength [MPa]", t_c_MPa,
                      "t_c, from calibration (chapters 6, 7); gives delta_ct and delta_ut. "
                      "0: not given.",
                      Patterns::Double(0, max_double));
    prm.add_parameter("Interface cohesion [MPa]", c_c_MPa,
                      "c_c, from calibration; gives delta_cs. 0: not given.",
                      Patterns::Double(0, max_double));
    prm.leave_subsection();
    parse_parameters(prm, content, prm_file, statements, "");
    const auto positive = [&](const double v, const std::string &entry) {
      if (!(v > 0))
        throw InputError("'" + prm_file + "', subsection 'Rock', entry '" + entry +
                         "': must be > 0");
    };
    positive(E_GPa, "Young's modulus [GPa]");
    positive(sigma_t_MPa, "Tensile strength [MPa]");
    positive(KI, "Mode I toughness [MPa m^0.5]");
    positive(KII, "Mode II toughness [MPa m^0.5]");
    positive(beta, "Beta");
    if (!(nu < 0.5))
      throw InputError("'" + prm_file + "', subsection 'Rock', entry 'Poisson's ratio': "
                       "must be < 0.5");
    RockInput r;
    r.prm_file                   = prm_file;
    r.rock                       = {E_GPa * 1e9, nu, sigma_t_MPa * 1e6, KI * 1e6, KII * 1e6};
    r.beta                       = beta;
    r.interface_tensile_strength = t_c_MPa * 1e6;
    r.interface_cohesion         = c_c_MPa * 1e6;
    return r;
  }

  std::string documented_parameters()
  {
    Entries e;
    e.regions.emplace_back().name    = "<physical surface>";
    e.interfaces.emplace_back().name = "<region>-<region>";
    e.boundaries.emplace_back().name = "<physical curve>";
    e.tools.emplace_back().name      = "<name>";
    e.probes.emplace_back().name     = "<name>";
    ParameterHandler prm;
    declare(prm, e);
    declare_tools(prm, e);
    declare_probes(prm, e);
    declare_monitors(prm);
    std::ostringstream out;
    out << "# cfm parameter file: every entry, its default and its documentation.\n"
           "# Region, Interface and Boundary subsections repeat, one per physical group;\n"
           "# Tool subsections, one per rigid tool; Probe subsections, one per probe.\n";
    prm.print_parameters(out, ParameterHandler::PRM);
    return out.str();
  }
} // namespace cfm::io
