// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The hot loop: two passes over flat arrays per step, no allocation, no virtual
// call. (1) interface points: jump -> law -> force per point; (2) cells: CST
// stress -> nodal forces, and each node of a breakable cell at once gathers its
// interface forces, adds its loads and is advanced (doc/design.md).
#include <cfm/dynamics/explicit_solver.h>
#include <cfm/dynamics/printing.h>
#include <cfm/laws/law_kernel.h>
#include <cfm/model/fields.h>
#include <cfm/model/kinematics.h>

#include <algorithm>
#include <numeric>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace cfm::dynamics
{
  std::vector<LawFieldSummary> law_field_summaries(const model::Model &m)
  {
    std::vector<LawFieldSummary> list;
    for (unsigned l = 0; l < m.laws.size(); ++l)
      {
        const auto &fields = m.laws[l]->history_fields();
        for (unsigned k = 0; k < fields.size(); ++k)
          if (!fields[k].summary.empty())
            list.push_back({l, k, fields[k].summary == "max",
                            fields[k].summary + "_" + fields[k].name + "[" +
                              m.laws[l]->name() + " " +
                              (l < m.law_names.size() ? m.law_names[l] : std::to_string(l)) +
                              "]"});
      }
    return list;
  }

  ExplicitSolver::ExplicitSolver(const model::Model &model, SolverSettings s)
    : m(model), settings(std::move(s))
  {
    partition = make_partition(m);
    // Local damping (Eq 4-23) amplifies the force by (1 + alpha) whenever it opposes
    // the velocity: in those phases the stiffness is effectively (1 + alpha) K, so
    // the bound shrinks by sqrt(1 + alpha) (without it, alpha = 0.8 at 0.8 x the
    // undamped bound diverges: tests/verification/loads_test.cc).
    dt_bound = model::stable_time_step(m);
    if (m.partitioned) // each part bounds its owned nodes: the whole model's is the least
      {
        double negative = -dt_bound;
        max_over_ranks(&negative, 1, partition);
        dt_bound = -negative;
      }
    if (!settings.tools.empty() && !settings.contact)
      throw std::invalid_argument("tools act through contact: set Contact = true");
    if (settings.contact)
      {
        if (mpi_size() > 1 && !m.partitioned)
          throw std::invalid_argument("contact on several MPI ranks runs on the per-rank model "
                                      "(set 'Simulation/MPI model = per rank')");
        double k = settings.contact_stiffness;
        if (k <= 0)
          for (const auto &r : m.regions)
            k = std::max(k, r.material.youngs_modulus * m.thickness);
        double skin = settings.contact_skin, mean = 0;
        // (Of a part: its owned cells' share of the whole mesh's mean.)
        const std::size_t counted = m.partitioned ? m.owned_cells : m.n_cells;
        const double      all     = double(m.partitioned ? m.total_cells : m.n_cells);
        for (std::size_t c = 0; c < counted; ++c)
          mean += std::sqrt(2 * m.cell_volume[c] / m.thickness) / all;
        if (m.partitioned)
          sum_over_ranks(&mean, 1, partition);
        if (skin <= 0)
          skin = 0.25 * mean;
        // Coulomb coefficients between groups: regions among themselves the contact
        // angle, a tool against any region its own angle, tools among themselves 0.
        const std::size_t regions = m.regions.size(), groups = regions + settings.tools.size();
        std::vector<double>      friction(groups * groups, 0.0);
        std::vector<ContactTool> tools;
        for (std::size_t a = 0; a < groups; ++a)
          for (std::size_t b = 0; b < groups; ++b)
            if (a < regions && b < regions)
              friction[a * groups + b] = std::tan(settings.contact_friction_angle);
            else if (a < regions || b < regions)
              {
                const auto &tool   = settings.tools[std::max(a, b) - regions];
                const auto &region = m.regions[std::min(a, b)].name;
                double      angle  = tool.friction_angle;
                for (const auto &[name, value] : tool.region_friction)
                  if (name == region)
                    angle = value;
                friction[a * groups + b] = std::tan(angle);
              }
        for (const auto &t : settings.tools)
          for (const auto &[name, value] : t.region_friction)
            if (std::none_of(m.regions.begin(), m.regions.end(),
                             [&](const model::RegionSpec &r) { return r.name == name; }))
              throw std::invalid_argument("tool '" + t.name + "': '" + name +
                                          "' (friction angles by region) is not a region of the model");
        // A tool's default mass: the whole model's (a part's owned nodes hold their
        // complete masses; summed over the ranks, or each rank would move a
        // force-driven tool with its own).
        double total_mass = 0;
        for (std::size_t n = 0; n < m.owned_nodes; ++n)
          total_mass += m.mass[n];
        if (m.partitioned && !settings.tools.empty() && mpi_size() > 1)
          MPI_Allreduce(MPI_IN_PLACE, &total_mass, 1, MPI_DOUBLE, MPI_SUM, solver_communicator());
        for (const auto &t : settings.tools)
          {
            if (t.vertices.size() < 2)
              throw std::invalid_argument("tool '" + t.name + "': needs at least 2 vertices");
            if (t.closed && t.vertices.size() > 2 && !(twice_signed_area(t.vertices) > 0))
              throw std::invalid_argument("tool '" + t.name +
                                          "': vertices must go counter-clockwise (and enclose an area)");
            tools.push_back({t.name, t.vertices, t.closed && t.vertices.size() > 2});
            ToolState state;
            state.mass = t.mass > 0 ? t.mass : total_mass;
            tool_state.push_back(state);
          }
        contact.emplace(m, k, skin, settings.contact_damping, std::move(tools), std::move(friction));
        contact_force.assign(2 * m.n_nodes, 0.0);
        if (m.n_interface_points > 0)
          {
            released.assign(m.n_interface_points, 0);
            contact_handle.assign(m.n_interface_points / 2, 0);
          }
        // Gershgorin: a node in contact adds at most ~4 k to its row (as node of one
        // pair and end of others' edges; the normal and friction springs act in
        // orthogonal directions): lambda <= lambda_model + 4 k/m. Every node that can
        // come into contact counts: the free-edge nodes now, and the nodes of
        // breakable cells, whose faces are handed to contact when they separate.
        double extra = 0;
        for (const unsigned n : contact->mesh_nodes())
          extra = std::max(extra, 4 * k / m.mass[n]);
        for (std::size_t c = 0; c < m.n_cells; ++c)
          if (m.cell_private_nodes[c])
            for (int j = 0; j < 3; ++j)
              extra = std::max(extra, 4 * k / m.mass[m.cell_nodes[3 * c + j]]);
        max_over_ranks(&extra, 1, partition);
        dt_bound = 2 / std::sqrt(4 / (dt_bound * dt_bound) + extra);
        // A damped oscillator under central differences is stable for
        // omega dt <= 2 (sqrt(1 + zeta^2) - zeta).
        const double zeta = settings.contact_damping;
        dt_bound *= std::sqrt(1 + zeta * zeta) - zeta;
      }
    dt_bound /= std::sqrt(1.0 + settings.local_damping);
    // The automatic safety factor. Where interfaces can break, the law has
    // stiffness kinks at delta_n = 0 (a damaged point: secant k_red open, penalty
    // k_t closed; a broken one: 0 and k_t; an intact one with slip: k_t
    // exp(-|delta_s|/delta_ct) and k_t), and these springs set the bound. Central
    // differences crossing a kink create energy at a rate that grows steeply with
    // omega dt: the default scene held 10x past its crack creates 11.6 % of the
    // external work at 0.8 x the bound, 0.2 % at 0.5; a fragmenting 400-cell plate
    // 50 % at 0.8, 1.3 % at 0.5, 0.27 % at 0.4 (doc/model-notes.md). Elastic
    // scenes and unbreakable interfaces have no kink and keep 0.8.
    safety = settings.safety_factor;
    if (!(safety > 0))
      {
        const bool breakable =
          m.n_interface_points > 0 &&
          std::any_of(m.laws.begin(), m.laws.end(),
                      [](const auto &law) { return law->can_break(); });
        safety = breakable ? 0.4 : 0.8;
      }
    if (settings.time_step > 0)
      {
        if (settings.time_step > dt_bound && !settings.force_time_step)
          {
            std::ostringstream msg;
            msg.precision(10);
            msg << "the time step " << settings.time_step
                << " s exceeds the stable bound " << dt_bound
                << " s (Gershgorin bound of M^-1 K incl. interface stiffness"
                << (settings.local_damping > 0 ? ", divided by sqrt(1 + local damping)" : "")
                << "); use at most " << number_at_most(dt_bound) << " s, or 0 for "
                << safety << " x the bound";
            throw TimeStepAboveBound(msg.str());
          }
        dt = settings.time_step;
      }
    else
      dt = safety * dt_bound;
    if (settings.staged.stage_duration > 0)
      {
        if (!(settings.local_damping > 0))
          throw std::invalid_argument("staged loading relaxes each stage with local damping; "
                                      "'Local damping' is 0");
        stage_steps = std::max<std::size_t>(1, std::size_t(std::llround(settings.staged.stage_duration / dt)));
      }

    const std::size_t n_dofs = 2 * m.n_nodes;
    if (n_dofs > std::size_t(std::numeric_limits<int>::max()))
      throw std::invalid_argument("the model has " + std::to_string(n_dofs) +
                                  " dofs; the kernels index dofs with int (at most 2^31 - 1)");
    u.assign(n_dofs, 0.0);
    v.assign(n_dofs, 0.0);
    force.assign(n_dofs, 0.0);
    external.assign(n_dofs, 0.0);
    point_force.assign(4 * (m.n_interface_points + 1), 0.0);
    state = InterfaceState(m.laws, m.point_law, m.initially_broken);
    law_summary_list = law_field_summaries(m);
    constrained.assign(n_dofs, 0);
    has_body_force = settings.body_force[0] != 0 || settings.body_force[1] != 0;
    // With scaled masses the weight stays the physical one: g / scaling per unit
    // of (scaled) mass.
    for (double &g : settings.body_force)
      g /= m.mass_scaling;
    reaction.assign(m.boundaries.size(), {0, 0});
    // One kernel per law type (several materials of one type share it).
    {
      std::vector<const laws::Law *> representative;
      std::vector<unsigned char>      kernel_of_material(m.laws.size());
      for (std::size_t l = 0; l < m.laws.size(); ++l)
        {
          std::size_t k = 0;
          while (k < representative.size() && typeid(*representative[k]) != typeid(*m.laws[l]))
            ++k;
          if (k == representative.size())
            representative.push_back(m.laws[l].get());
          kernel_of_material[l] = static_cast<unsigned char>(k);
        }
      if (representative.size() > 255)
        throw std::invalid_argument("more than 255 interface law types in one run");
      for (std::size_t k = 0; k < representative.size(); ++k)
        {
          std::vector<const laws::Law *> mine(m.laws.size(), nullptr);
          for (std::size_t l = 0; l < m.laws.size(); ++l)
            if (kernel_of_material[l] == k)
              mine[l] = m.laws[l].get();
          law_kernels.push_back(representative[k]->kernel(mine));
        }
      if (law_kernels.size() > 1)
        {
          point_kernel.resize(m.n_interface_points);
          for (std::size_t p = 0; p < m.n_interface_points; ++p)
            point_kernel[p] = kernel_of_material[m.point_law[p]];
        }
    }

    if (!settings.initial_displacement.empty())
      {
        if (settings.initial_displacement.size() != 2 * m.n_nodes)
          throw std::invalid_argument("the initial displacement has " +
                                      std::to_string(settings.initial_displacement.size()) +
                                      " values; the model has " + std::to_string(2 * m.n_nodes) +
                                      " dofs");
        u = settings.initial_displacement;
      }
    for (std::size_t n = 0; n < m.n_nodes; ++n)
      for (int d = 0; d < 2; ++d)
        if (settings.initial_velocity[d])
          v[2 * n + d] = (*settings.initial_velocity[d])(
            m.reference_position[2 * n], m.reference_position[2 * n + 1], 0.0);

    auto boundary_index = [&](const BoundaryCondition &bc) {
      unsigned b = 0;
      while (b < m.boundaries.size() && m.boundaries[b].name != bc.boundary)
        ++b;
      if (b == m.boundaries.size())
        throw std::invalid_argument("boundary '" + bc.boundary +
                                    "' is not a physical curve of the mesh");
      return b;
    };
    // Rigid boundaries first: the body holds every node of its boundary (other
    // conditions skip them, as any dof already held).
    for (const auto &bc : settings.boundary_conditions)
      {
        if (bc.kind != BoundaryKind::rigid)
          continue;
        const unsigned b = boundary_index(bc);
        RigidBody body{&bc, b, {}, 0.0, {0.0, 0.0}};
        for (const unsigned node : m.boundaries[b].nodes)
          {
            if (!partition.nodes.contains(node))
              continue;
            for (int d = 0; d < 2; ++d)
              {
                const unsigned dof = 2 * node + d;
                if (constrained[dof])
                  throw std::invalid_argument(
                    "rigid boundary '" + bc.boundary + "' shares a node with another rigid "
                    "boundary; join them into one physical curve");
                constrained[dof] = 1;
                body.dofs[d].push_back(dof);
              }
            body.mass += m.mass[node];
          }
        sum_over_ranks(&body.mass, 1, partition);
        if (!(body.mass > 0))
          throw std::invalid_argument("rigid boundary '" + bc.boundary + "' has no nodes");
        for (int d = 0; d < 2; ++d)
          body.v[d] = bc.component[d] ? (*bc.component[d])(0.0, 0.0, 0.0) : 0.0;
        for (int d = 0; d < 2; ++d)
          for (const unsigned dof : body.dofs[d])
            v[dof] = body.v[d];
        rigid_bodies.push_back(std::move(body));
      }
    for (const auto &bc : settings.boundary_conditions)
      {
        if (bc.kind == BoundaryKind::rigid)
          continue;
        const unsigned b = boundary_index(bc);
        const auto &boundary = m.boundaries[b];
        if (bc.kind == BoundaryKind::traction || bc.kind == BoundaryKind::pressure)
          {
            for (std::size_t e = 0; e < boundary.edge_nodes.size() / 2; ++e)
              {
                TractionEdge te;
                te.node[0] = boundary.edge_nodes[2 * e];
                te.node[1] = boundary.edge_nodes[2 * e + 1];
                const double *p0 = &m.reference_position[2 * te.node[0]];
                const double *p1 = &m.reference_position[2 * te.node[1]];
                te.x      = 0.5 * (p0[0] + p1[0]);
                te.y      = 0.5 * (p0[1] + p1[1]);
                te.length = std::hypot(p1[0] - p0[0], p1[1] - p0[1]);
                te.bc       = &bc;
                te.boundary = b;
                if (bc.kind == BoundaryKind::pressure)
                  te.outward = outward_sign(te.node[0], te.node[1]);
                traction_edges.push_back(te);
                for (int k = 0; k < 2; ++k)
                  for (int d = 0; d < 2; ++d)
                    traction_dofs.push_back(2 * te.node[k] + d);
              }
            continue;
          }
        if (bc.kind == BoundaryKind::absorbing)
          {
            add_dashpots(boundary);
            continue;
          }
        if (bc.kind == BoundaryKind::free)
          continue;
        for (const unsigned node : boundary.nodes)
          for (int d = 0; d < 2; ++d)
            {
              const Expression *value = nullptr;
              if (bc.kind != BoundaryKind::fixed)
                {
                  if (!bc.component[d])
                    continue;
                  value = &*bc.component[d];
                }
              const unsigned dof = 2 * node + d;
              if (!partition.nodes.contains(node))
                continue; // another rank advances this node
              if (constrained[dof])
                continue; // a corner shared by two constrained boundaries: first wins
              constrained[dof] = 1;
              constraints.push_back({dof, value, bc.kind == BoundaryKind::velocity, b,
                                     m.reference_position[2 * node],
                                     m.reference_position[2 * node + 1], bc.release_time});
              if (bc.release_time >= 0)
                next_release = std::min(next_release, bc.release_time);
            }
      }
    // A supported dof starts at its prescribed velocity (zero when fixed or held):
    // an initial velocity field must not put energy into supports at t = 0.
    for (const auto &c : constraints)
      v[c.dof] = c.value && c.is_velocity ? (*c.value)(c.x, c.y, 0.0) : 0.0;
    // A per-rank model's loads on a neighbour's elastic node go to its owner (as
    // the cells' forces do), every rank taking part whether it has loaded edges
    // or not; the owner clears what it receives each step.
    exchange_loads = m.partitioned &&
                     std::any_of(settings.boundary_conditions.begin(),
                                 settings.boundary_conditions.end(), [](const BoundaryCondition &bc) {
                                   return bc.kind == BoundaryKind::traction ||
                                          bc.kind == BoundaryKind::pressure;
                                 });
    if (exchange_loads && partition.shared_force.halo)
      for (const unsigned dof : partition.shared_force.halo->owned_targets())
        traction_dofs.push_back(dof);
    std::sort(traction_dofs.begin(), traction_dofs.end());
    traction_dofs.erase(std::unique(traction_dofs.begin(), traction_dofs.end()),
                        traction_dofs.end());
    estimate_energy_floor();
    last.boundary_force.assign(m.boundaries.size(), {0, 0});
    last.boundary_displacement.assign(m.boundaries.size(), {0, 0});
    last.tool_force.assign(settings.tools.size(), {0, 0});
    last.tool_displacement.assign(settings.tools.size(), {0, 0});
    last.tool_work.assign(settings.tools.size(), 0.0);

    // Gather slots per node (built here, kept per cell in kernel_slot): the force
    // slot 2 p + side of each of its points (force_slot), else the zero point's.
    const int        zero_slot = int(2 * m.n_interface_points);
    std::vector<int> gather_slot(2 * m.n_nodes, zero_slot);
    std::vector<unsigned char> cell_plain(m.n_cells, 0);
    std::vector<unsigned char> loaded(2 * m.n_nodes, 0);
    for (const unsigned dof : traction_dofs)
      loaded[dof] = 1;
    for (std::size_t n = 0; n < absorbing_slot.size(); ++n)
      if (absorbing_slot[n] >= 0)
        loaded[2 * n] = loaded[2 * n + 1] = 1; // advanced by advance_node
    for (std::size_t c = 0; c < m.n_cells; ++c)
      {
        if (!m.cell_private_nodes[c])
          continue;
        bool plain = true;
        for (int j = 0; j < 3; ++j)
          {
            const unsigned n = m.cell_nodes[3 * c + j];
            const unsigned begin = m.node_point_offset[n], count = m.node_point_offset[n + 1] - begin;
            if (count > 2) // two edges of its cell meet at a private node
              throw std::logic_error("model: a breakable node on more than two interface points");
            for (unsigned k = 0; k < count; ++k)
              gather_slot[2 * n + k] = model::force_slot(m.node_point_signed[begin + k]);
            for (int d = 0; d < 2; ++d)
              plain = plain && !constrained[2 * n + d] && !loaded[2 * n + d];
          }
        cell_plain[c] = plain;
      }
    // What the kernels read in compact form: per cell the nodal mass of breakable
    // cells (a third of the cell's), one elasticity if all cells share it, per edge
    // the normal and area of its two points.
    for (auto &g : kernel_gradient)
      g.resize(m.n_cells);
    for (auto &k : kernel_slot)
      k.resize(m.n_cells);
    cell_first_dof.resize(m.n_cells);
    for (std::size_t c = 0; c < m.n_cells; ++c)
      {
        for (int k = 0; k < 6; ++k)
          kernel_gradient[k][c] = m.cell_gradients[6 * c + k];
        cell_first_dof[c] = int(2 * m.cell_nodes[3 * c]);
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < 2; ++k)
            kernel_slot[2 * j + k][c] = gather_slot[2 * m.cell_nodes[3 * c + j] + k];
      }
    cell_mass.assign(m.n_cells, 0.0);
    cell_inverse_mass.assign(m.n_cells, 0.0);
    for (std::size_t c = 0; c < m.n_cells; ++c)
      if (m.cell_private_nodes[c])
        {
          cell_mass[c]         = m.mass[m.cell_nodes[3 * c]];
          cell_inverse_mass[c] = m.inverse_mass[m.cell_nodes[3 * c]];
        }
    one_material = true;
    for (std::size_t c = 1; c < m.n_cells && one_material; ++c)
      for (int k = 0; k < 3; ++k)
        one_material = one_material && m.cell_elasticity[3 * c + k] == m.cell_elasticity[k];
    corotational = settings.kinematics == Kinematics::corotational;
    point_dof.resize(2 * m.n_interface_points);
    for (std::size_t k = 0; k < 2 * m.n_interface_points; ++k)
      point_dof[k] = int(2 * m.point_nodes[k]);

    frame_turn.assign(m.n_interface_points, 0.0); // 2 per edge: cos, sin
    frame_kind.assign(m.n_interface_points / 2, 0);
    turned_per_chunk.assign(m.n_interface_points / 2 / turn_chunk + 1, 0);
    edge_turned.assign(m.n_interface_points / 2, 0);
    for (std::size_t e = 0; e < m.n_interface_points / 2; ++e)
      {
        const unsigned char p0 = state.broken[2 * e], p1 = state.broken[2 * e + 1];
        frame_turn[2 * e] = 1.0;
        frame_kind[e]     = (p0 == laws::intact) != (p1 == laws::intact);
        if (frame_kind[e])
          mark_turned(e);
      }
    edge_normal.resize(m.n_interface_points);
    edge_area.resize(m.n_interface_points / 2);
    edge_length.resize(m.n_interface_points / 2);
    for (std::size_t e = 0; e < m.n_interface_points / 2; ++e)
      {
        for (int d = 0; d < 2; ++d)
          edge_normal[2 * e + d] = m.point_normal[4 * e + d];
        edge_area[e]   = m.point_area[2 * e];
        edge_length[e] = 2 * m.point_area[2 * e] / m.thickness;
        if (m.point_normal[4 * e] != m.point_normal[4 * e + 2] ||
            m.point_normal[4 * e + 1] != m.point_normal[4 * e + 3] ||
            m.point_area[2 * e] != m.point_area[2 * e + 1])
          throw std::logic_error("model: interface points 2e and 2e+1 are not on one edge");
      }

    // This rank's cells in blocks; in each block, runs of plain cells with
    // consecutive nodes for the vector kernel. A plain cell that gathers a point of
    // another rank goes to the runs that wait for the exchange.
    std::vector<unsigned char> waits(m.n_cells, 0);
    for (std::size_t c = partition.cells.begin; c < partition.cells.end; ++c)
      if (cell_plain[c])
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < 2; ++k)
            {
              const std::size_t q = std::size_t(gather_slot[2 * m.cell_nodes[3 * c + j] + k] / 2);
              if (q < m.n_interface_points && !partition.points.contains(q))
                waits[c] = 1;
            }
    auto add_to_runs = [&](std::vector<Range> &runs, const std::size_t first_run,
                           const std::size_t c) {
      const unsigned *n = &m.cell_nodes[3 * c];
      if (runs.size() > first_run && runs.back().end == c && m.cell_nodes[3 * (c - 1)] + 3 == n[0])
        runs.back().end = c + 1;
      else
        runs.push_back({c, c + 1});
    };
    if (contact)
      kernel_node.assign(m.n_nodes, 0);
    for (std::size_t begin = partition.cells.begin; begin < partition.cells.end;
         begin += cells_per_block)
      {
        const std::size_t end = std::min(begin + cells_per_block, partition.cells.end);
        Block block;
        block.points     = {m.cell_point_begin[begin], m.cell_point_begin[end]};
        block.runs.begin = plain_runs.size();
        for (std::size_t c = begin; c < end; ++c)
          {
            const unsigned *n = &m.cell_nodes[3 * c];
            // Local damping is nonlinear in the force: with contact, whose force the
            // kernels do not see (it is added after them), every cell takes the
            // general code.
            if (!cell_plain[c] || n[1] != n[0] + 1 || n[2] != n[0] + 2 ||
                (contact && settings.local_damping > 0))
              {
                irregular_cells.push_back(unsigned(c));
                continue;
              }
            if (waits[c])
              add_to_runs(waiting_runs, 0, c);
            else
              add_to_runs(plain_runs, block.runs.begin, c);
            if (contact)
              for (int j = 0; j < 3; ++j)
                kernel_node[n[j]] = 1;
          }
        block.runs.end = plain_runs.size();
        blocks.push_back(block);
      }
  }

  void ExplicitSolver::estimate_energy_floor()
  {
    // Order-of-magnitude energies of what the scene prescribes, each sampled at 65
    // instants of [0, end time] and on at most ~2000 nodes or edges: a prescribed
    // displacement u strains the body by u/L (L = sqrt(area)): E (u/L)^2 V/2; a
    // velocity v moves its mass: M v^2/2; a traction s strains it: s^2 V/(2E); a
    // body force g lifts it by L: M g L; a tool's force F compresses the
    // thickness: F^2/(2 E t); an initial velocity: its kinetic energy.
    // (Over the owned cells and nodes: a per-rank model's, summed over the ranks.)
    double volume = 0, mass = 0, stiffest = 0, initial = 0;
    for (std::size_t c = 0; c < m.owned_cells; ++c)
      volume += m.cell_volume[c];
    for (std::size_t n = 0; n < m.owned_nodes; ++n)
      {
        mass += m.mass[n] / m.mass_scaling; // the physical mass: the floor measures the loading
        initial += 0.5 * m.mass[n] * (v[2 * n] * v[2 * n] + v[2 * n + 1] * v[2 * n + 1]);
      }
    if (m.partitioned)
      {
        double sums[3] = {volume, mass, initial};
        sum_over_ranks(sums, 3, partition);
        volume = sums[0], mass = sums[1], initial = sums[2];
      }
    for (const auto &r : m.regions)
      stiffest = std::max(stiffest, r.material.youngs_modulus);
    if (!(volume > 0) || !(stiffest > 0))
      return;
    const double length = std::sqrt(volume / m.thickness), T = settings.end_time;
    double       u_max = 0, v_max = 0, s_max = 0, f_max = 0; // this rank's constraints
    // (A value that is not finite at some sampled instant is skipped: the run
    // itself reports an expression that turns NaN when it gets there.)
    auto times = [&](auto &&visit) {
      for (int k = 0; k <= 64; ++k)
        visit(T * k / 64.0);
    };
    auto larger = [](double &to, const double value) {
      if (std::isfinite(value))
        to = std::max(to, std::abs(value));
    };
    const std::size_t c_stride = std::max<std::size_t>(1, constraints.size() / 2000);
    for (std::size_t i = 0; i < constraints.size(); i += c_stride)
      if (const auto &c = constraints[i]; c.value)
        times([&](double t) { larger(c.is_velocity ? v_max : u_max, (*c.value).probe(c.x, c.y, t)); });
    const std::size_t t_stride = std::max<std::size_t>(1, traction_edges.size() / 2000);
    for (std::size_t i = 0; i < traction_edges.size(); i += t_stride)
      {
        const auto &e = traction_edges[i];
        times([&](double t) {
          if (e.bc->pressure)
            larger(s_max, (*e.bc->pressure).probe(e.x, e.y, t));
          for (int d = 0; d < 2; ++d)
            if (e.bc->component[d])
              larger(s_max, (*e.bc->component[d]).probe(e.x, e.y, t));
        });
      }
    for (const auto &tool : settings.tools)
      for (int d = 0; d < 2; ++d)
        times([&](double t) {
          if (tool.velocity[d])
            larger(v_max, (*tool.velocity[d]).probe(0, 0, t));
          if (tool.force[d])
            larger(f_max, (*tool.force[d]).probe(0, 0, t));
        });
    double extremes[4] = {u_max, v_max, s_max, f_max}; // the same floor on every rank
    max_over_ranks(extremes, 4, partition);
    u_max = extremes[0], v_max = extremes[1], s_max = extremes[2], f_max = extremes[3];
    const double g = // the physical acceleration (the settings hold it per scaled mass)
      std::hypot(settings.body_force[0], settings.body_force[1]) * m.mass_scaling;
    const double scene_energy = std::max(
      {0.5 * stiffest * (u_max / length) * (u_max / length) * volume, 0.5 * mass * v_max * v_max,
       0.5 * s_max * s_max * volume / stiffest, mass * g * length,
       0.5 * f_max * f_max / (stiffest * m.thickness), initial});
    floor_energy = std::isfinite(scene_energy) ? 1e-3 * scene_energy : 0.0;
  }

  void ExplicitSolver::mark_turned(const std::size_t e)
  {
    if (!edge_turned[e])
      edge_turned[e] = 1, ++turned_per_chunk[e / turn_chunk];
  }

  bool ExplicitSolver::any_turned(const std::size_t edge0, const std::size_t count) const
  {
    if (count == 0)
      return false;
    for (std::size_t k = edge0 / turn_chunk; k <= (edge0 + count - 1) / turn_chunk; ++k)
      if (turned_per_chunk[k])
        return true;
    return false;
  }

  template <bool corotational, bool turned>
  void ExplicitSolver::edge_frames(const std::size_t edge0, const std::size_t count,
                                   double *__restrict normals, double *__restrict frame,
                                   double *__restrict jump) const
  {
    // The edge runs from v0 (its point 2e: dofs d[0] on A, d[1] on B) to v1 (point
    // 2e + 1: d[2], d[3]). Its frame turns with a base tangent: the mid-plane, T +
    // (S(v1) - S(v0))/2, S = u_A + u_B, for an intact edge and for a broken pair
    // (whose faces release_separated_interfaces hands to contact before they
    // part); for a hinge, an edge with one point broken (in tension or in shear)
    // and one intact, face A's own tangent, T + u_A(v1) - u_A(v0), so that the
    // broken point reads the closure of face B's point against face A (node to
    // segment). (A shear-failed hinge on the mid-plane flipped it 100 deg in one
    // step in R6's N = 14 run at Safety factor 0.4, its broken point slid 1.3
    // edges.) The
    // faces of a hinge can turn far apart about the intact point, and their
    // mid-plane is the mean of two tangents that can point opposite ways: it
    // flipped ~100 deg in 5 steps at R6's slit tip and read a 90 um opening as
    // closure under k_t (doc/reproduction/R6.md). Face A's tangent turns with cell
    // A only. The frame is the base turned by the edge's frame_turn, the angle
    // update_frame_turns keeps across a change of base, so that the frame itself
    // never jumps (doc/design.md "Finite rotations").
    // The points' jumps in the frame are formed here, where the four faces' nodes
    // are read once for both (the law sees only delta_n, delta_s).
    const int *__restrict           d      = point_dof.data() + 4 * edge0;
    const double *__restrict        n0     = edge_normal.data() + 2 * edge0;
    const double *__restrict        len    = edge_length.data() + edge0;
    const double *__restrict        turn   = turned ? frame_turn.data() + 2 * edge0 : nullptr;
    const double *__restrict        x      = u.data();
    const unsigned char *__restrict broken = state.broken.data() + 2 * edge0;
#pragma omp simd
    for (std::size_t i = 0; i < count; ++i)
      {
        const int    a0 = d[4 * i], b0 = d[4 * i + 1], a1 = d[4 * i + 2], b1 = d[4 * i + 3];
        const double ua0x = x[a0], ua0y = x[a0 + 1], ub0x = x[b0], ub0y = x[b0 + 1];
        const double ua1x = x[a1], ua1y = x[a1 + 1], ub1x = x[b1], ub1y = x[b1 + 1];
        double       nx = n0[2 * i], ny = n0[2 * i + 1];
        if constexpr (corotational && !turned) // the mid-plane itself
          {
            const double tx  = -len[i] * ny + 0.5 * ((ua1x - ua0x) + (ub1x - ub0x));
            const double ty  = len[i] * nx + 0.5 * ((ua1y - ua0y) + (ub1y - ub0y));
            const double inv = 1 / std::sqrt(tx * tx + ty * ty);
            nx = ty * inv, ny = -tx * inv;
            normals[2 * i]     = nx;
            normals[2 * i + 1] = ny;
            frame[i]           = inv;
          }
        if constexpr (corotational && turned)
          {
            const unsigned char p0 = broken[2 * i], p1 = broken[2 * i + 1];
            const bool   hinged = (p0 == laws::intact) != (p1 == laws::intact);
            const double wa = hinged ? 2.0 : 1.0, wb = hinged ? 0.0 : 1.0;
            // The base tangent as model::edge_normal<true> forms it (T + half the sum).
            const double tx = -len[i] * ny + 0.5 * (wa * (ua1x - ua0x) + wb * (ub1x - ub0x));
            const double ty = len[i] * nx + 0.5 * (wa * (ua1y - ua0y) + wb * (ub1y - ub0y));
            const double inv = 1 / std::sqrt(tx * tx + ty * ty);
            const double bx = ty * inv, by = -tx * inv; // the base's unit normal
            const double c = turn[2 * i], s = turn[2 * i + 1];
            // (GCC 12's vectoriser fuses this rotation, a complex product, into
            // vfmaddsub despite -ffp-contract=off; the barriers keep each product
            // rounded, so that an edge's frame does not depend on its SIMD lane:
            // rank invariance, doc/design.md.)
            nx = __builtin_assoc_barrier(c * bx) - __builtin_assoc_barrier(s * by);
            ny = __builtin_assoc_barrier(s * bx) + __builtin_assoc_barrier(c * by);
            normals[2 * i]     = nx;
            normals[2 * i + 1] = ny;
            frame[4 * i]       = inv;
            frame[4 * i + 1]   = 0.5 * wa;
            frame[4 * i + 2]   = bx;
            frame[4 * i + 3]   = by;
          }
        const double j0x = ub0x - ua0x, j0y = ub0y - ua0y, j1x = ub1x - ua1x, j1y = ub1y - ua1y;
        jump[4 * i]     = j0x * nx + j0y * ny;  // delta_n of point 2e
        jump[4 * i + 1] = -j0x * ny + j0y * nx; // delta_s, s = (-n_y, n_x)
        jump[4 * i + 2] = j1x * nx + j1y * ny;  // point 2e + 1
        jump[4 * i + 3] = -j1x * ny + j1y * nx;
      }
  }

  void ExplicitSolver::update_frame_turns()
  {
    // An edge whose base changes (a hinge forms, or becomes a pair) keeps its frame:
    // its turn becomes the angle from the new base to the frame it had, both read
    // in the configuration of this step. Switching the frame by the faces' half
    // relative turn instead read a stretched or slid point's jump in another frame
    // at once: in R6's N = 14 run at Safety factor 0.2 a forming hinge's broken
    // point read 7.3e-4 J of closure energy that no work had put in. The turn
    // stays until the base changes again; the couple (write_point_forces) is that
    // of the base, which the frame follows.
    const unsigned char *broken = state.broken.data();
    for (std::size_t e = partition.points.begin / 2; e < partition.points.end / 2; ++e)
      {
        const unsigned char p0 = broken[2 * e], p1 = broken[2 * e + 1];
        const unsigned char kind = (p0 == laws::intact) != (p1 == laws::intact);
        if (kind == frame_kind[e])
          continue;
        double ob[2], nb[2];
        base_normal(e, frame_kind[e], ob[0], ob[1]);
        base_normal(e, kind, nb[0], nb[1]);
        const double c = frame_turn[2 * e], s = frame_turn[2 * e + 1];
        const double fx = c * ob[0] - s * ob[1], fy = s * ob[0] + c * ob[1]; // the frame it had
        frame_turn[2 * e]     = nb[0] * fx + nb[1] * fy; // cos, new base to that frame
        frame_turn[2 * e + 1] = nb[0] * fy - nb[1] * fx; // sin
        frame_kind[e]         = kind;
        mark_turned(e);
      }
  }

  template <bool corotational, bool turned>
  void ExplicitSolver::write_point_forces(const std::size_t edge0, const std::size_t count,
                                          const double *__restrict traction,
                                          const double *__restrict jump,
                                          const double *__restrict normals,
                                          const double *__restrict frame)
  {
    // The law's pair: +F on face B, -F on face A. Co-rotational, the frame turns
    // with its tangent tau, and the interface energy sum_p A phi(j.n, j.s) depends
    // on that turn: with dn/dtheta = s, ds/dtheta = -n, d/dtheta = -M, M = sum_p A
    // (T_s delta_n - T_n delta_s), the edge's couple. The pair alone is not the
    // energy's gradient when the jump is not along the traction (k_s != k_t, or a
    // damaged point): it exerts the torque j x F = -M per edge, which spun a pair
    // of triangles up from nothing (doc/design.md "Finite rotations"). The
    // missing forces, -dPi/dx through dtheta = (nu . dtau) / |tau| with nu = -n_b
    // (n_b: the normal of the base tangent tau, which the frame follows at a fixed
    // turn): -M n_b / |tau| on the nodes at v1 and +M n_b / |tau| at v0, shared
    // between the faces as tau is built from them. They sum to zero and cancel the torque; an
    // elastic law then conserves energy and angular momentum for any k_s / k_t.
    // Written once here from the block's buffers (no read-modify-write of
    // point_force).
    // Two loops: the arithmetic across edges into the block's columns, then
    // the columns interleaved into point_force (8 per edge). In one loop GCC
    // stored the 8 interleaved results one double at a time (vmovsd): 12 % of
    // the bench's cycles.
    constexpr std::size_t most = laws::kernel_block / 2;
    double                out[8][most];
    const double *__restrict area = edge_area.data() + edge0;
#pragma omp simd
    for (std::size_t i = 0; i < count; ++i)
      {
        const double A = area[i], nx = normals[2 * i], ny = normals[2 * i + 1];
        const double t0n = traction[4 * i], t0s = traction[4 * i + 1]; // point 2e, at v0
        const double t1n = traction[4 * i + 2], t1s = traction[4 * i + 3]; // 2e + 1, at v1
        // The force on face B, -A (T_n n + T_s s) (Eq 5-9, 5-10).
        const double f0x = -A * (t0n * nx - t0s * ny), f0y = -A * (t0n * ny + t0s * nx);
        const double f1x = -A * (t1n * nx - t1s * ny), f1y = -A * (t1n * ny + t1s * nx);
        double       cx = 0, cy = 0, wa = 0, wb = 0;
        if constexpr (corotational)
          {
            const double m0 = A * (t0s * jump[4 * i] - t0n * jump[4 * i + 1]);
            const double m1 = A * (t1s * jump[4 * i + 2] - t1n * jump[4 * i + 3]);
            if constexpr (turned)
              {
                const double c = (m0 + m1) * frame[4 * i];
                cx = c * frame[4 * i + 2], cy = c * frame[4 * i + 3]; // the base's normal
                wa = frame[4 * i + 1], wb = 1 - wa;
              }
            else // the mid-plane: the frame's own normal, half on each face
              {
                const double c = (m0 + m1) * frame[i];
                cx = c * nx, cy = c * ny;
                wa = 0.5, wb = 0.5;
              }
          }
        out[0][i] = -f0x + wa * cx, out[1][i] = -f0y + wa * cy; // v0, face A
        out[2][i] = f0x + wb * cx, out[3][i] = f0y + wb * cy;   // v0, face B
        out[4][i] = -f1x - wa * cx, out[5][i] = -f1y - wa * cy; // v1, face A
        out[6][i] = f1x - wb * cx, out[7][i] = f1y - wb * cy;   // v1, face B
      }
    double *__restrict pf = point_force.data() + 8 * edge0; // 4 per point, 2 points
    for (std::size_t i = 0; i < count; ++i)
      for (std::size_t k = 0; k < 8; ++k)
        pf[8 * i + k] = out[k][i];
  }

  void ExplicitSolver::base_normal(const std::size_t e, const bool hinged, double &nx,
                                   double &ny) const
  {
    const int   *d  = point_dof.data() + 4 * e; // a0, b0, a1, b1
    const double wa = hinged ? 2.0 : 1.0, wb = hinged ? 0.0 : 1.0;
    model::edge_normal<true>(edge_normal[2 * e], edge_normal[2 * e + 1], edge_length[e],
                             wa * (u[d[2]] - u[d[0]]) + wb * (u[d[3]] - u[d[1]]),
                             wa * (u[d[2] + 1] - u[d[0] + 1]) + wb * (u[d[3] + 1] - u[d[1] + 1]),
                             nx, ny);
  }

  void ExplicitSolver::current_normal(const std::size_t p, double &nx, double &ny) const
  {
    const std::size_t e = p / 2;
    if (!corotational)
      {
        nx = edge_normal[2 * e], ny = edge_normal[2 * e + 1];
        return;
      }
    double n[2], frame[4], jump[4];
    if (any_turned(e, 1))
      edge_frames<true, true>(e, 1, n, frame, jump);
    else
      edge_frames<true, false>(e, 1, n, frame, jump);
    nx = n[0], ny = n[1];
  }

  namespace
  {
    /// What plain_cells reads per cell, from the run's first cell.
    struct PlainCellData
    {
      const double *g[6];
      const double *volume, *mass, *inverse_mass;
      const int    *first_dof;
      const int    *slot[6]; ///< gather slots of node 0 (2), node 1 (2), node 2 (2)
    };

    /// One dof of the central-difference update with local damping (Eq 4-23).
    /// u and v are the whole arrays and i the dof: GCC gathers and scatters
    /// base[index], not a pointer offset by a constant.
    inline void dof_update(const double f, const double inv_mass, double *__restrict v,
                           double *__restrict u, const int i, const double load, const double dt,
                           const double dt_v, const double alpha, double &power,
                           double &damping_power)
    {
      const double v_old = v[i];
      const double sgn   = v_old > 0 ? 1.0 : (v_old < 0 ? -1.0 : 0.0);
      const double damp  = -alpha * std::fabs(f) * sgn;
      const double v_new = v_old + dt_v * (f + damp) * inv_mass;
      const double v_mid = 0.5 * (v_old + v_new);
      power += load * v_mid;
      damping_power += damp * v_mid;
      v[i] = v_new;
      u[i] += dt * v_new;
    }

    /// One node (x dof i) of a plain cell: its CST force (fx, fy), the interface
    /// forces of its two gather slots (force slots), the body load, then both dofs.
    inline void node_update(const double fx, const double fy, const int s0, const int s1,
                            const double *__restrict pf, const double load_x,
                            const double load_y, const double inv_mass, double *__restrict v,
                            double *__restrict u, const int i, const double dt,
                            const double dt_v, const double alpha, double &power,
                            double &damping_power)
    {
      const int p0 = 2 * s0, p1 = 2 * s1;
      dof_update(fx + pf[p0] + pf[p1] + load_x, inv_mass, v, u, i, load_x, dt, dt_v, alpha,
                 power, damping_power);
      dof_update(fy + pf[p0 + 1] + pf[p1 + 1] + load_y, inv_mass, v, u, i + 1, load_y, dt, dt_v,
                 alpha, power, damping_power);
    }

    /// One run of plain cells (breakable, nodes 3 per cell in cell order, none
    /// supported or loaded by a traction): the CST force, the gathered interface
    /// forces of each node, body force, local damping (Eq 4-23) and the
    /// central-difference update -- what advance_node does after the first step,
    /// without branches so that the loop vectorises. The
    /// arrays start at the run's first cell (g, vol, C) and first node (u, v,
    /// mass, inv_mass, slot); pf is indexed by point.
    template <bool one_material, bool body_force, bool corotational>
    void plain_cells(const std::size_t count, const PlainCellData &d, const double *__restrict C,
                     double *__restrict u, double *__restrict v, const double *__restrict pf,
                     const double body[2], const double dt, const double dt_v,
                     const double alpha, double &power, double &damping_power)
    {
      // Separate restrict pointers per array: the layout GCC vectorises (gathers
      // and scatters through the cell's first dof; a stride-6 group it does not).
      const double *__restrict g0 = d.g[0], *__restrict g1 = d.g[1], *__restrict g2 = d.g[2];
      const double *__restrict g3 = d.g[3], *__restrict g4 = d.g[4], *__restrict g5 = d.g[5];
      const double *__restrict vol = d.volume, *__restrict mass = d.mass;
      const double *__restrict inv_mass = d.inverse_mass;
      const int *__restrict dof0 = d.first_dof;
      const int *__restrict s0 = d.slot[0], *__restrict s1 = d.slot[1], *__restrict s2 = d.slot[2];
      const int *__restrict s3 = d.slot[3], *__restrict s4 = d.slot[4], *__restrict s5 = d.slot[5];
      const double bx = body[0], by = body[1];
      double       pw = 0, dpw = 0;
#pragma omp simd reduction(+ : pw, dpw)
      for (std::size_t c = 0; c < count; ++c)
        {
          const int     k  = dof0[c]; // x dof of node 0; nodes 1, 2 follow
          const double *Cc = one_material ? C : C + 3 * c;
          model::CstState e;
          model::cst<corotational>(g0[c], g1[c], g2[c], g3[c], g4[c], g5[c], u[k], u[k + 1],
                                   u[k + 2], u[k + 3], u[k + 4], u[k + 5], Cc[0], Cc[1], Cc[2],
                                   vol[c], e);
          const double f0 = e.f[0], f1 = e.f[1], f2 = e.f[2], f3 = e.f[3], f4 = e.f[4],
                       f5 = e.f[5];
          // Written out per node and dof (no local arrays, no inner loops: GCC
          // vectorises only the straight-line form).
          const double mk = body_force ? mass[c] : 0.0, inv_mk = inv_mass[c];
          const double load_x = body_force ? mk * bx : 0.0, load_y = body_force ? mk * by : 0.0;
          node_update(f0, f1, s0[c], s1[c], pf, load_x, load_y, inv_mk, v, u, k, dt, dt_v, alpha,
                      pw, dpw);
          node_update(f2, f3, s2[c], s3[c], pf, load_x, load_y, inv_mk, v, u, k + 2, dt, dt_v,
                      alpha, pw, dpw);
          node_update(f4, f5, s4[c], s5[c], pf, load_x, load_y, inv_mk, v, u, k + 4, dt, dt_v,
                      alpha, pw, dpw);
        }
      power += pw;
      damping_power += dpw;
    }
  } // namespace

  void ExplicitSolver::interface_pass(const Range points, const bool general, double *stored)
  {
    if (law_kernels.empty())
      return;
    constexpr std::size_t block = laws::kernel_block;
    // Per block (block / 2 edges): normals 2 per edge, frame 4 per edge, jumps
    // and tractions 2 per point.
    double           normal_block[block], frame_block[2 * block];
    double           jump_block[2 * block], traction_block[2 * block];
    laws::PointBlock b{};
    b.point_law   = m.point_law.data();
    b.area        = edge_area.data();
    b.released    = released.empty() ? nullptr : released.data();
    b.dt          = dt;
    b.state       = state.arrays();
    for (std::size_t begin = points.begin; begin < points.end; begin += block)
      {
        const std::size_t end = std::min(begin + block, points.end);
        // The edges' frames, once per edge for its two points: the reference
        // normals, or (co-rotational) the current ones (edge_frames).
        const std::size_t edge0 = begin / 2, n_edges = (end - begin) / 2;
        const double     *normals = edge_normal.data() + 2 * edge0;
        // Blocks with no edge whose frame ever left its mid-plane (most of them)
        // take the plain form: no turn, no base of its own.
        const bool turned = corotational && any_turned(edge0, n_edges);
        if (turned)
          edge_frames<true, true>(edge0, n_edges, normal_block, frame_block, jump_block);
        else if (corotational)
          edge_frames<true, false>(edge0, n_edges, normal_block, frame_block, jump_block);
        else
          edge_frames<false, false>(edge0, n_edges, nullptr, nullptr, jump_block);
        if (corotational)
          normals = normal_block;
        // Runs of points of one law type (an edge's two points share their law).
        for (std::size_t first = begin; first < end;)
          {
            std::size_t last = end;
            unsigned    k    = 0;
            if (!point_kernel.empty())
              {
                k    = point_kernel[first];
                last = first + 2;
                while (last < end && point_kernel[last] == k)
                  last += 2;
              }
            b.begin    = first;
            b.end      = last;
            b.jump     = jump_block + 2 * (first - begin);
            b.traction = traction_block + 2 * (first - begin);
            law_kernels[k]->run(b, general, stored);
            first = last;
          }
        if (turned)
          write_point_forces<true, true>(edge0, n_edges, traction_block, jump_block, normals,
                                         frame_block);
        else if (corotational)
          write_point_forces<true, false>(edge0, n_edges, traction_block, jump_block, normals,
                                          frame_block);
        else
          write_point_forces<false, false>(edge0, n_edges, traction_block, jump_block, normals,
                                           nullptr);
      }
  }

  void ExplicitSolver::add_dashpots(const model::Model::Boundary &boundary)
  {
    // Lysmer & Kuhlemeyer's viscous boundary: on each outer edge the traction
    // -rho (c_P v_n n + c_S v_t t), which a plane wave arriving at normal incidence
    // meets with its own impedance and so leaves without reflection. c_P and c_S
    // are the model's 2-D speeds, sqrt(C11/rho) and sqrt(C33/rho), of the cell on
    // the edge (plane stress or strain as the model; rho with the mass scaling).
    // Lumped as the tractions are: half the edge's length to each of its nodes,
    // in the edge's reference frame (a boundary far from the event moves little).
    if (absorbing_slot.empty())
      absorbing_slot.assign(m.n_nodes, -1);
    const bool across_ranks = m.partitioned && partition.parallel();
    auto slot_of = [&](const unsigned n) -> std::array<double, 3> & {
      if (absorbing_slot[n] < 0)
        absorbing_slot[n] = int(dashpot.size()), dashpot.push_back({0, 0, 0}), dashpot_node.push_back(n);
      return dashpot[absorbing_slot[n]];
    };
    std::array<std::vector<double>, 3> part_dashpot; // this boundary's, per node (2 slots each)
    if (across_ranks)
      for (auto &c : part_dashpot)
        c.assign(2 * m.n_nodes, 0.0);
    std::map<std::pair<unsigned, unsigned>, unsigned> cell_of; // this boundary's edges
    const auto key = [](const unsigned a, const unsigned b) {
      return std::make_pair(std::min(a, b), std::max(a, b));
    };
    for (std::size_t e = 0; e < boundary.edge_nodes.size() / 2; ++e)
      cell_of[key(boundary.edge_nodes[2 * e], boundary.edge_nodes[2 * e + 1])] = unsigned(-1);
    for (std::size_t c = 0; c < m.n_cells; ++c)
      for (int j = 0; j < 3; ++j)
        {
          const auto it =
            cell_of.find(key(m.cell_nodes[3 * c + j], m.cell_nodes[3 * c + (j + 1) % 3]));
          if (it != cell_of.end())
            it->second = unsigned(c);
        }
    for (std::size_t e = 0; e < boundary.edge_nodes.size() / 2; ++e)
      {
        const unsigned a = boundary.edge_nodes[2 * e], b = boundary.edge_nodes[2 * e + 1];
        const unsigned c = cell_of.at(key(a, b));
        if (c == unsigned(-1))
          throw std::logic_error("boundary edge without a cell");
        const double rho = m.regions[m.cell_region[c]].material.density * m.mass_scaling;
        const double normal_impedance = std::sqrt(rho * m.cell_elasticity[3 * c]);
        const double shear_impedance  = std::sqrt(rho * m.cell_elasticity[3 * c + 2]);
        const double *p0 = &m.reference_position[2 * a], *p1 = &m.reference_position[2 * b];
        const double  L  = std::hypot(p1[0] - p0[0], p1[1] - p0[1]);
        const double  tx = (p1[0] - p0[0]) / L, ty = (p1[1] - p0[1]) / L; // n = (ty, -tx)
        const double  w  = 0.5 * L * m.thickness;
        for (const unsigned n : {a, b})
          {
            const double add[3] = {w * (normal_impedance * ty * ty + shear_impedance * tx * tx),
                                   w * (-normal_impedance * ty * tx + shear_impedance * tx * ty),
                                   w * (normal_impedance * tx * tx + shear_impedance * ty * ty)};
            if (across_ranks)
              {
                for (int k = 0; k < 3; ++k)
                  part_dashpot[k][2 * n] += add[k];
                continue;
              }
            auto &C = slot_of(n);
            for (int k = 0; k < 3; ++k)
              C[k] += add[k];
          }
      }
    if (across_ranks)
      {
        // A part holds the boundary edges of its own cells: an elastic node on the
        // partition boundary has the rest of its dashpot on its neighbour's edges,
        // which the shared-force exchange adds to it (as it adds the cells' forces).
        for (auto &c : part_dashpot)
          partition.shared_force.run(c, true);
        for (std::size_t n = 0; n < m.owned_nodes; ++n)
          if (part_dashpot[0][2 * n] != 0 || part_dashpot[1][2 * n] != 0 || part_dashpot[2][2 * n] != 0)
            {
              auto &C = slot_of(unsigned(n));
              for (int k = 0; k < 3; ++k)
                C[k] += part_dashpot[k][2 * n];
            }
      }
    dashpot_v_old.assign(2 * dashpot.size(), 0.0);
    if (settings.local_damping > 0)
      throw std::invalid_argument("absorbing boundary '" + boundary.name +
                                  "': absorbing boundaries are for waves, local damping for "
                                  "quasi-static runs; use one of them");
  }

  void ExplicitSolver::apply_dashpots(const bool first, const double dt_v, const bool measure,
                                      double &power, double &absorbed_power, double &kinetic)
  {
    // The dashpots, taken implicitly at the mid-step velocity v^n = (v_old +
    // v_new)/2 (the central difference's), so that any impedance is stable:
    // (M + dt/2 C) v_new = (M - dt/2 C) v_old + dt f. advance_node has made the
    // update without them, M v_std = M v_old + dt f, so v_new = (M + dt/2 C)^-1
    // (M v_std - dt/2 C v_old), and u, the loads' power and the kinetic energy are
    // corrected by the difference. (A pass of its own, not a branch in
    // advance_node: that update stays the same code, and so the same numbers, in
    // every scene without absorbing boundaries.) A prescribed dof keeps its
    // motion; the other then sees only its own C_dd.
    const double h = 0.5 * dt_v;
    for (std::size_t slot = 0; slot < dashpot_node.size(); ++slot)
      {
        const unsigned n = dashpot_node[slot];
        if (!partition.nodes.contains(n))
          continue;
        const auto  &C    = dashpot[slot];
        const double mass = m.mass[n];
        const double *v_old = &dashpot_v_old[2 * slot];
        const bool   free_dof[2] = {!constrained[2 * n], !constrained[2 * n + 1]};
        const double cxy         = free_dof[0] && free_dof[1] ? C[1] : 0.0;
        const double v_std[2]    = {v[2 * n], v[2 * n + 1]};
        const double rhs[2]      = {mass * v_std[0] - h * (C[0] * v_old[0] + cxy * v_old[1]),
                                    mass * v_std[1] - h * (cxy * v_old[0] + C[2] * v_old[1])};
        const double a = mass + h * C[0], b = h * cxy, c = mass + h * C[2];
        const double v_new[2] = {(c * rhs[0] - b * rhs[1]) / (a * c - b * b),
                                 (a * rhs[1] - b * rhs[0]) / (a * c - b * b)};
        double       mid[2], mid_std[2];
        for (int d = 0; d < 2; ++d)
          {
            mid[d]     = first ? v_old[d] : 0.5 * (v_old[d] + v_new[d]);
            mid_std[d] = first ? v_old[d] : 0.5 * (v_old[d] + v_std[d]);
          }
        for (int d = 0; d < 2; ++d)
          {
            if (!free_dof[d])
              continue;
            const std::size_t dof  = 2 * n + d;
            double            load = has_body_force ? mass * settings.body_force[d] : 0.0;
            if (!traction_edges.empty())
              load += external[dof];
            power += load * (mid[d] - mid_std[d]);
            const double dashpot_force = free_dof[1 - d] ?
                                           -(C[d == 0 ? 0 : 1] * mid[0] + C[d == 0 ? 1 : 2] * mid[1]) :
                                           -C[d == 0 ? 0 : 2] * mid[d];
            absorbed_power += dashpot_force * mid[d];
            if (measure)
              kinetic += 0.5 * mass * (mid[d] * mid[d] - mid_std[d] * mid_std[d]);
            u[dof] += dt * (v_new[d] - v_std[d]);
            v[dof] = v_new[d];
          }
      }
  }

  double ExplicitSolver::outward_sign(const unsigned n0, const unsigned n1) const
  {
    // The cell that holds both nodes of the outer edge; its centroid lies inside.
    for (std::size_t c = 0; c < m.n_cells; ++c)
      {
        const unsigned *n   = &m.cell_nodes[3 * c];
        const bool has0 = n[0] == n0 || n[1] == n0 || n[2] == n0;
        const bool has1 = n[0] == n1 || n[1] == n1 || n[2] == n1;
        if (!has0 || !has1)
          continue;
        double cx = 0, cy = 0;
        for (int j = 0; j < 3; ++j)
          cx += m.reference_position[2 * n[j]] / 3, cy += m.reference_position[2 * n[j] + 1] / 3;
        const double *p0 = &m.reference_position[2 * n0], *p1 = &m.reference_position[2 * n1];
        const double  nx = p1[1] - p0[1], ny = -(p1[0] - p0[0]);
        const double  mx = 0.5 * (p0[0] + p1[0]) - cx, my = 0.5 * (p0[1] + p1[1]) - cy;
        return nx * mx + ny * my > 0 ? 1.0 : -1.0;
      }
    throw std::logic_error("boundary edge without a cell");
  }

  void ExplicitSolver::apply_tractions(const double t)
  {
    for (const unsigned dof : traction_dofs)
      external[dof] = 0;
    for (auto &e : traction_edges)
      {
        if (e.bc->kind == BoundaryKind::pressure)
          {
            // A follower load: p on the current edge, along its current inward
            // normal; the force is p x current length x thickness, half per node.
            const unsigned a = e.node[0], b = e.node[1];
            const double   dx = m.reference_position[2 * b] + u[2 * b] -
                              m.reference_position[2 * a] - u[2 * a];
            const double dy = m.reference_position[2 * b + 1] + u[2 * b + 1] -
                              m.reference_position[2 * a + 1] - u[2 * a + 1];
            const double p  = (*e.bc->pressure)(e.x, e.y, t) * m.thickness * e.outward;
            e.force[0]      = -p * dy; // -p (dy, -dx): against the outward normal
            e.force[1]      = p * dx;
            for (int d = 0; d < 2; ++d)
              {
                external[2 * a + d] += 0.5 * e.force[d];
                external[2 * b + d] += 0.5 * e.force[d];
              }
            continue;
          }
        for (int d = 0; d < 2; ++d)
          if (e.bc->component[d])
            {
              // Piecewise-constant traction per edge: half the edge force per node.
              const double f = (*e.bc->component[d])(e.x, e.y, t) * e.length * m.thickness * 0.5;
              e.force[d]     = 2 * f;
              external[2 * e.node[0] + d] += f;
              external[2 * e.node[1] + d] += f;
            }
      }
  }

  void ExplicitSolver::release_constraints(const double tau)
  {
    // The released dofs move on with the velocity they have: an impact that ends.
    next_release = std::numeric_limits<double>::infinity();
    std::vector<Constraint> held;
    for (auto &c : constraints)
      if (c.release_time >= 0 && tau >= c.release_time)
        constrained[c.dof] = 0;
      else
        {
          if (c.release_time >= 0)
            next_release = std::min(next_release, c.release_time);
          held.push_back(std::move(c));
        }
    constraints = std::move(held);
  }

  void ExplicitSolver::loads_at_start(std::vector<double>                      &load,
                                      std::vector<std::pair<unsigned, double>> &prescribed)
  {
    if (!rigid_bodies.empty())
      throw std::invalid_argument("a static initial state cannot hold a rigid boundary "
                                  "(Type = rigid): use 'Type = damped relaxation'");
    if (!settings.tools.empty())
      throw std::invalid_argument("a static initial state cannot hold tools: use 'Type = "
                                  "damped relaxation'");
    apply_tractions(0.0); // traction edges are on every rank
    if (exchange_loads) // a per-rank model: neighbours' parts to the owned nodes (collective)
      partition.shared_force.run(external, true);
    load.assign(2 * m.n_nodes, 0.0);
    for (const unsigned dof : traction_dofs)
      load[dof] = external[dof];
    if (has_body_force)
      for (std::size_t n = 0; n < m.n_nodes; ++n)
        for (int d = 0; d < 2; ++d)
          load[2 * n + d] += m.mass[n] * settings.body_force[d];
    // Every node's (the constraints above are this rank's): the same rule, the
    // first boundary that prescribes a dof wins.
    prescribed.clear();
    std::vector<unsigned char> taken(2 * m.n_nodes, 0);
    for (const auto &bc : settings.boundary_conditions)
      {
        if (bc.kind != BoundaryKind::fixed && bc.kind != BoundaryKind::displacement &&
            bc.kind != BoundaryKind::velocity)
          continue;
        const auto &boundary = m.boundary(bc.boundary);
        for (const unsigned node : boundary.nodes)
          for (int d = 0; d < 2; ++d)
            {
              if (bc.kind != BoundaryKind::fixed && !bc.component[d])
                continue;
              const unsigned dof = 2 * node + d;
              if (taken[dof])
                continue;
              taken[dof] = 1;
              const double x = m.reference_position[2 * node], y = m.reference_position[2 * node + 1];
              prescribed.emplace_back(dof, bc.kind == BoundaryKind::displacement ?
                                             (*bc.component[d])(x, y, 0.0) : 0.0);
            }
      }
  }

  std::optional<ExplicitSolver::InvertedCell> ExplicitSolver::first_inverted_cell() const
  {
    // Each rank its own cells (their nodes' u is current after the step's exchange);
    // every rank's first one, by rank, in one sum.
    constexpr std::size_t per_rank = 6; // cell + 1, area ratio, centroid, region, mesh index
    std::vector<double> found(per_rank * std::size_t(partition.size), 0.0);
    for (std::size_t c = partition.cells.begin; c < partition.cells.end; ++c)
      {
        const unsigned *cn = &m.cell_nodes[3 * c];
        double          x[3], y[3], x0[3], y0[3];
        for (int j = 0; j < 3; ++j)
          {
            x0[j] = m.reference_position[2 * cn[j]], y0[j] = m.reference_position[2 * cn[j] + 1];
            x[j] = x0[j] + u[2 * cn[j]], y[j] = y0[j] + u[2 * cn[j] + 1];
          }
        const double area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
        if (area > 0)
          continue;
        const double reference = (x0[1] - x0[0]) * (y0[2] - y0[0]) - (x0[2] - x0[0]) * (y0[1] - y0[0]);
        double *f = &found[per_rank * std::size_t(partition.rank)];
        f[0] = double(c) + 1; // 0: none
        f[1] = area / reference;
        f[2] = (x0[0] + x0[1] + x0[2]) / 3;
        f[3] = (y0[0] + y0[1] + y0[2]) / 3;
        f[4] = m.cell_region[c];
        f[5] = m.cell_mesh_index[c];
        break;
      }
    sum_over_ranks(found.data(), found.size(), partition);
    for (int r = 0; r < partition.size; ++r)
      if (const double *f = &found[per_rank * std::size_t(r)]; f[0] > 0)
        return InvertedCell{std::size_t(f[5]), f[1], {f[2], f[3]}, int(f[4])};
    return std::nullopt;
  }

  void ExplicitSolver::release_separated_interfaces()
  {
    // An edge whose two points are broken is handed to general contact once its
    // faces no longer face each other: slid apart by half the edge, or opened by
    // 5 % of it (doc/contact.md). Until then the law's compressive penalty and
    // residual friction (Eq 5-8) act on the pair. The opening is small on purpose:
    // the nodes of a paired face are not contact nodes, and a fragment that has
    // swung away with its faces still paired would pass through whatever it meets.
    // Checked every step: checked every 10, a freed triangle next to R6's slit tip
    // kept its faces paired while it flew off and the run blew up (doc/reproduction/
    // R6.md, the branching run). The scan for newly broken edges reads two bytes per
    // edge; the paired ones are kept in a list.
    //
    // A pair is judged in its own frame, which kept the frame of the hinge it was
    // (update_frame_turns): a hinge's faces may have turned far apart about its
    // intact point, and their bare mid-plane could read an opening as closure.
    constexpr double release_opening = 0.05;
    // (A part: the edges of its own points; both points of an edge have one owner.)
    const std::size_t n_edges = (m.partitioned ? m.owned_points : m.n_interface_points) / 2;
    const unsigned char *broken = state.broken.data();
    for (std::size_t e = 0; e < n_edges; ++e)
      if (released[2 * e] == 0 && broken[2 * e] && broken[2 * e + 1])
        {
          const unsigned *pn = &m.point_nodes[4 * e];
          contact_handle[e]  = contact->add_broken_interface_edge(
            pn[0], pn[2], pn[1], pn[3], m.point_normal[4 * e], m.point_normal[4 * e + 1]);
          released[2 * e] = released[2 * e + 1] = 1;
          paired_edges.push_back(e);
        }
    std::size_t kept = 0;
    for (std::size_t i = 0; i < paired_edges.size(); ++i)
      {
        const std::size_t e = paired_edges[i], p0 = 2 * e, p1 = p0 + 1;
        double nx, ny;
        current_normal(p0, nx, ny);
        const double L = edge_length[e];
        double opening[2], slip[2];
        bool   away = false;
        for (const std::size_t p : {p0, p1})
          {
            const int    a = point_dof[2 * p], b = point_dof[2 * p + 1];
            const double jx = u[b] - u[a], jy = u[b + 1] - u[a + 1];
            opening[p - p0] = jx * nx + jy * ny, slip[p - p0] = -jx * ny + jy * nx;
            away = away || std::abs(slip[p - p0]) > 0.5 * L || opening[p - p0] > release_opening * L;
          }
        if (!away)
          {
            paired_edges[kept++] = e;
            continue;
          }
        // What the law held goes with it: booked as dissipated, in the frame the
        // books read it in.
        for (const std::size_t p : {p0, p1})
          released_energy += m.point_area[p] * m.laws[m.point_law[p]]->stored_energy(
                                                 opening[p - p0], slip[p - p0], state.get(p));
        released[p0] = released[p1] = 2;
        contact->release_interface_edge(contact_handle[e]);
      }
    paired_edges.resize(kept);
  }

  void ExplicitSolver::rebuild_contact_surfaces()
  {
    // The faces of the interfaces handed to contact, from the released flags (a
    // checkpoint on another rank count): paired ones still paired, the others
    // released (their handover was long done). In edge order, not in the order
    // they broke: contact numbers its edges otherwise, which changes only the
    // order of its sums.
    paired_edges.clear();
    const std::size_t n_edges = (m.partitioned ? m.owned_points : m.n_interface_points) / 2;
    for (std::size_t e = 0; e < n_edges; ++e)
      if (released[2 * e] != 0)
        {
          const unsigned *pn = &m.point_nodes[4 * e];
          contact_handle[e]  = contact->add_broken_interface_edge(
            pn[0], pn[2], pn[1], pn[3], m.point_normal[4 * e], m.point_normal[4 * e + 1]);
          if (released[2 * e] == 1)
            paired_edges.push_back(e);
          else
            contact->release_interface_edge(contact_handle[e], false);
        }
  }

  void ExplicitSolver::step(const bool measure)
  {
    // Broken interfaces join contact, separated ones leave the law. (Frames are
    // carried across a change of base after each step: only the law changes the
    // points' state, and the constructor starts frame_kind from it.)
    if (!released.empty())
      release_separated_interfaces();
    // A relaxation measures its unbalanced-force ratio every ratio_check_interval
    // steps (a measured step evaluates every cell and point in the general code).
    const bool check = relaxing() && relaxation_count > 0 &&
                       relaxation_count % ratio_check_interval == 0;
    if (loading_steps * dt >= next_release)
      release_constraints(loading_steps * dt);
    if (measure || check)
      advance<true>();
    else
      advance<false>();
    if (corotational && m.n_interface_points > 0) // the bases the law's failures changed
      update_frame_turns();
    if (settings.hold_loads)
      return;
    if (!relaxing())
      {
        ++loading_steps;
        if (stage_steps > 0 && loading_steps % stage_steps == 0)
          relaxation_count = 0, ++staged_stats.stages;
        return;
      }
    ++relaxation_count;
    ++staged_stats.relaxation_steps;
    staged_stats.most_relaxation_steps =
      std::max(staged_stats.most_relaxation_steps, relaxation_count);
    if (check && last.unbalanced_force_ratio <= settings.staged.tolerance)
      relaxation_count = no_relaxation;
    else if (relaxation_count >= settings.staged.max_relaxation_steps)
      {
        ++staged_stats.unconverged;
        staged_stats.worst_final_ratio =
          std::max(staged_stats.worst_final_ratio, last.unbalanced_force_ratio);
        relaxation_count = no_relaxation;
      }
  }

  template <bool measure>
  void ExplicitSolver::advance()
  {
    // The loads see the loading clock tau (the time itself unless loading is
    // staged); during a relaxation it stands still: prescribed velocities are 0.
    const double t    = step_count * dt;
    const double tau  = loading_steps * dt;
    const double rate = relaxing() || settings.hold_loads ? 0.0 : 1.0; // d tau / dt
    double       interface_energy = 0, bulk_energy = 0;
    // Measured steps: the unbalanced force of the free dofs and, for scale, the
    // cells' nodal forces (sums of squares and counts).
    double unbalanced = 0, cell_force = 0;
    double n_unbalanced = 0, n_cell_force = 0;

    // (1) Interface points. On a measured step all of them first, with their
    // stored energy; otherwise block by block with the cells below.
    if constexpr (measure)
      {
        interface_pass(partition.points, true, &interface_energy);
        partition.point_force.run(point_force, false); // forces my nodes gather from others
      }

    // (2+3) Cells and nodes, fused. A breakable cell owns its three nodes, so once
    // its CST force is known each node gathers its interface forces, adds its loads
    // and advances at once: no force array round trip. Nodes shared by elastic
    // cells are scattered to `force` and advanced afterwards. The first step is a
    // half step so that v holds v(t + dt/2) from an initial v(0).
    const bool   first     = step_count == 0;
    const double dt_v      = first ? 0.5 * dt : dt;
    for (std::size_t k = 0; k < dashpot_node.size(); ++k) // apply_dashpots reads them
      for (int d = 0; d < 2; ++d)
        dashpot_v_old[2 * k + d] = v[2 * dashpot_node[k] + d];
    const bool   tractions = !traction_edges.empty() || exchange_loads;
    if (tractions)
      apply_tractions(tau);
    if (exchange_loads)
      partition.shared_force.run(external, true);
    double contact_energy = 0;
    if (contact)
      {
        for (const unsigned n : contact->mesh_nodes())
          contact_force[2 * n] = contact_force[2 * n + 1] = 0.0;
        contact_energy = contact->add_forces(u, contact_force, dt);
        if (contact->distributed()) // the forces on ghost nodes go to their owners
          partition.displacement.run(contact_force, true);
      }
    const double    alpha = settings.local_damping;
    double          power = 0, damping_power = 0, absorbed_power = 0, kinetic = 0;
    const unsigned *off   = m.node_point_offset.data();
    const int      *ps    = m.node_point_signed.data();
    const double   *pf    = point_force.data();
    auto advance_node = [&](const std::size_t n, double fx, double fy) {
      for (unsigned k = off[n]; k < off[n + 1]; ++k)
        {
          const int slot = model::force_slot(ps[k]);
          fx += pf[2 * slot];
          fy += pf[2 * slot + 1];
        }
      const double mass = m.mass[n], inv_mass = m.inverse_mass[n];
      double       f[2] = {fx, fy};
      for (int d = 0; d < 2; ++d)
        {
          const std::size_t dof  = 2 * n + d;
          double            load = 0;
          if (tractions)
            load += external[dof];
          if (has_body_force)
            load += mass * settings.body_force[d];
          f[d] += load;
          if (contact) // an internal force: its work is the change of contact_elastic
            f[d] += contact_force[dof];
          if (constrained[dof])
            {
              force[dof] = f[d]; // the unbalanced force, for the support reaction
              continue;
            }
          if constexpr (measure)
            unbalanced += f[d] * f[d], n_unbalanced += 1;
          const double v_old = v[dof];
          double       damp  = 0;
          if (alpha > 0 && v_old != 0)
            damp = -alpha * std::abs(f[d]) * (v_old > 0 ? 1.0 : -1.0); // Eq 4-23
          const double v_new = v_old + dt_v * (f[d] + damp) * inv_mass;
          const double v_mid = first ? v_old : 0.5 * (v_old + v_new);
          power += load * v_mid;
          damping_power += damp * v_mid;
          if constexpr (measure)
            kinetic += 0.5 * mass * v_mid * v_mid;
          v[dof] = v_new;
          u[dof] += dt * v_new;
        }
    };

    for (const unsigned n : m.shared_nodes)
      force[2 * n] = force[2 * n + 1] = 0.0;
    const unsigned *cn   = m.cell_nodes.data();
    const double   *grad = m.cell_gradients.data();
    const double   *vol  = m.cell_volume.data();
    const double   *el   = m.cell_elasticity.data();
    const auto     *priv = m.cell_private_nodes.data();
    auto cell = [&](const std::size_t c) {
        const unsigned n0 = cn[3 * c], n1 = cn[3 * c + 1], n2 = cn[3 * c + 2];
        const double  *g  = grad + 6 * c;
        const double  *C  = el + 3 * c;
        model::CstState k;
        if (corotational)
          model::cst<true>(g[0], g[1], g[2], g[3], g[4], g[5], u[2 * n0], u[2 * n0 + 1],
                           u[2 * n1], u[2 * n1 + 1], u[2 * n2], u[2 * n2 + 1], C[0], C[1], C[2],
                           vol[c], k);
        else
          model::cst<false>(g[0], g[1], g[2], g[3], g[4], g[5], u[2 * n0], u[2 * n0 + 1],
                            u[2 * n1], u[2 * n1 + 1], u[2 * n2], u[2 * n2 + 1], C[0], C[1], C[2],
                            vol[c], k);
        const double *f = k.f;
        if constexpr (measure)
          {
            bulk_energy += 0.5 * (k.sxx * k.exx + k.syy * k.eyy + k.sxy * k.gxy);
            for (int j = 0; j < 6; ++j)
              cell_force += f[j] * f[j];
            n_cell_force += 6;
          }
        if (priv[c])
          {
            advance_node(n0, f[0], f[1]);
            advance_node(n1, f[2], f[3]);
            advance_node(n2, f[4], f[5]);
          }
        else
          {
            force[2 * n0] += f[0], force[2 * n0 + 1] += f[1];
            force[2 * n1] += f[2], force[2 * n1 + 1] += f[3];
            force[2 * n2] += f[4], force[2 * n2 + 1] += f[5];
          }
      };
    if constexpr (measure)
      for (std::size_t c = partition.cells.begin; c < partition.cells.end; ++c)
        cell(c);
    else
      {
        // Block by block, so that the block's point forces and displacements are
        // still in cache when its cells gather them: first the points of the block's
        // cells (ordered by first cell, they read only nodes of this block and later
        // ones, none advanced yet), then its runs of plain cells in the vector
        // kernel. The other cells (supported, loaded, elastic, or gathering a point
        // of another rank) follow once the other ranks' point forces are in.
        const double body[2] = {has_body_force ? settings.body_force[0] : 0.0,
                                has_body_force ? settings.body_force[1] : 0.0};
        using Kernel = decltype(&plain_cells<true, true, true>);
        static constexpr Kernel kernels[8] = {
          plain_cells<false, false, false>, plain_cells<false, false, true>,
          plain_cells<false, true, false>,  plain_cells<false, true, true>,
          plain_cells<true, false, false>,  plain_cells<true, false, true>,
          plain_cells<true, true, false>,   plain_cells<true, true, true>};
        const Kernel kernel = kernels[4 * one_material + 2 * has_body_force + corotational];
        auto       run    = [&](const Range &r) {
          if (first) // the half step (v_mid = v_old) in the general code
            {
              for (std::size_t c = r.begin; c < r.end; ++c)
                cell(c);
              return;
            }
          const PlainCellData d{{kernel_gradient[0].data() + r.begin,
                                 kernel_gradient[1].data() + r.begin,
                                 kernel_gradient[2].data() + r.begin,
                                 kernel_gradient[3].data() + r.begin,
                                 kernel_gradient[4].data() + r.begin,
                                 kernel_gradient[5].data() + r.begin},
                                vol + r.begin,
                                cell_mass.data() + r.begin,
                                cell_inverse_mass.data() + r.begin,
                                cell_first_dof.data() + r.begin,
                                {kernel_slot[0].data() + r.begin, kernel_slot[1].data() + r.begin,
                                 kernel_slot[2].data() + r.begin, kernel_slot[3].data() + r.begin,
                                 kernel_slot[4].data() + r.begin, kernel_slot[5].data() + r.begin}};
          kernel(r.end - r.begin, d, one_material ? el : el + 3 * r.begin, u.data(), v.data(),
                 point_force.data(), body, dt, dt_v, alpha, power, damping_power);
        };
        for (const auto &block : blocks)
          {
            interface_pass(block.points, false, nullptr);
            for (std::size_t k = block.runs.begin; k < block.runs.end; ++k)
              run(plain_runs[k]);
          }
        partition.point_force.run(point_force, false);
        for (const auto &r : waiting_runs)
          run(r);
        for (const unsigned c : irregular_cells)
          cell(c);
        // The kernels advanced their nodes without the contact force; the update is
        // linear in the force (no local damping here), so it is added afterwards:
        // dv = dt f/m, du = dt dv.
        if (contact && !first)
          for (const unsigned n : contact->mesh_nodes())
            if (kernel_node[n])
              for (int d = 0; d < 2; ++d)
                {
                  const double dv = dt * contact_force[2 * n + d] * m.inverse_mass[n];
                  v[2 * n + d] += dv;
                  u[2 * n + d] += dt * dv;
                }
      }
    partition.shared_force.run(force, true); // parts of my shared nodes from others
    for (const unsigned n : m.shared_nodes)
      if (partition.nodes.contains(n))
        advance_node(n, force[2 * n], force[2 * n + 1]);

    // Prescribed dofs: the support supplies whatever force realises the motion.
    for (auto &r : reaction)
      r = {0, 0};
    for (const auto &c : constraints)
      {
        const double mass  = m.mass[c.dof / 2];
        const double v_old = v[c.dof];
        double       v_new = 0;
        if (c.value)
          v_new = c.is_velocity ? rate * (*c.value)(c.x, c.y, tau + 0.5 * rate * dt) :
                                  ((*c.value)(c.x, c.y, tau + rate * dt) - u[c.dof]) / dt;
        const double support = mass * (v_new - v_old) / dt_v - force[c.dof];
        const double v_mid   = first ? v_old : 0.5 * (v_old + v_new);
        power += support * v_mid;
        if constexpr (measure)
          kinetic += 0.5 * mass * v_mid * v_mid;
        reaction[c.boundary][c.dof % 2] += support;
        v[c.dof] = v_new;
        u[c.dof] += dt * v_new;
      }

    if (!dashpot.empty())
      apply_dashpots(first, dt_v, measure, power, absorbed_power, kinetic);

    if (!rigid_bodies.empty())
      advance_rigid_bodies(tau, rate, first, dt_v, power, damping_power, kinetic, unbalanced, n_unbalanced);

    // Tools: the bodies pushed them with the contact forces of this step's start;
    // (across ranks every rank moves every tool with the summed push, and rank 0
    // alone books its power, so that the sum over ranks counts it once);
    // they move to t + dt (velocity: prescribed at t + dt/2; force: a rigid body of
    // its mass under F(t) and the bodies' push). Their work on the bodies is the
    // power -F_on_tool . v_mid, integrated like that of loads and supports.
    for (std::size_t i = 0; i < tool_state.size(); ++i)
      {
        auto                       &ts   = tool_state[i];
        const auto                 &tool = settings.tools[i];
        const std::array<double, 2> push = contact->tool_force(i); // on the tool
        std::array<double, 2>       v_new{0, 0};
        for (int d = 0; d < 2; ++d)
          {
            if (tool.motion == ToolMotion::velocity && tool.velocity[d])
              v_new[d] = rate * (*tool.velocity[d])(0, 0, tau + 0.5 * rate * dt);
            else if (tool.motion == ToolMotion::force)
              {
                const double applied = tool.force[d] ? (*tool.force[d])(0, 0, tau) : 0.0;
                v_new[d]             = ts.v[d] + dt_v * (applied + push[d]) / ts.mass;
                if constexpr (measure)
                  if (partition.rank == 0)
                    unbalanced += (applied + push[d]) * (applied + push[d]), n_unbalanced += 1;
              }
          }
        double tool_power = 0;
        for (int d = 0; d < 2; ++d)
          {
            const double v_mid = first ? ts.v[d] : 0.5 * (ts.v[d] + v_new[d]);
            tool_power -= push[d] * v_mid;
            ts.v[d] = v_new[d];
            ts.d[d] += dt * v_new[d];
          }
        if (partition.rank == 0)
          power += tool_power;
        if (!first)
          ts.work += 0.5 * dt * (ts.power_previous + tool_power);
        ts.power_previous = tool_power;
        if constexpr (measure)
          {
            last.tool_force[i]        = {-push[0], -push[1]};
            last.tool_displacement[i] = {ts.d[0] - dt * ts.v[0], ts.d[1] - dt * ts.v[1]};
            last.tool_work[i]         = ts.work;
          }
        contact->set_tool_displacement(i, ts.d[0], ts.d[1]);
      }

    partition.displacement.run(u, false); // ghosts of my neighbours' interfaces and cells

    // Trapezoidal work of loads, supports and damping over [t - dt, t]; each rank
    // integrates its own dofs' power, the sum over ranks is the total.
    if (!first)
      {
        external_work += 0.5 * dt * (power_previous + power);
        damping_work += 0.5 * dt * (damping_power_previous + damping_power);
        absorbed_work += 0.5 * dt * (absorbed_power_previous + absorbed_power);
      }
    power_previous          = power;
    damping_power_previous  = damping_power;
    absorbed_power_previous = absorbed_power;

    if constexpr (measure)
      {
        // Sums over this rank's cells, points and nodes, then over ranks in one call.
        const std::size_t nb = m.boundaries.size();
        // + broken in tension, in shear; + the unbalanced-force sums
        // + contact: stored energy, dissipated (friction, released faces)
        std::vector<double> sums(8 + 5 * nb + 2 + 4 + 1 + 2, 0.0);
        const std::size_t   absorbed_sum = sums.size() - 3, contact_sum = sums.size() - 2;
        if (contact)
          sums[contact_sum]     = contact_energy,
          sums[contact_sum + 1] = contact->friction_work() + released_energy;
        sums[absorbed_sum] = -absorbed_work;
        const std::size_t   by_mode = 8 + 5 * nb, forces = by_mode + 2;
        sums[forces] = unbalanced, sums[forces + 1] = n_unbalanced;
        sums[forces + 2] = cell_force, sums[forces + 3] = n_cell_force;
        sums[0] = kinetic, sums[1] = bulk_energy, sums[2] = interface_energy;
        sums[3] = external_work, sums[4] = -damping_work;
        // Counts, and each point's first damage and failure at this sampling
        // (pre-cracked points: 0, as they are at the first measured step).
        if (damage_time.empty())
          damage_time.assign(m.n_interface_points, -1.0),
            failure_time.assign(m.n_interface_points, -1.0);
        for (std::size_t p = partition.points.begin; p < partition.points.end; ++p)
          {
            sums[5] += m.point_area[p] * state.dissipated[p];
            if (const unsigned char mode = state.broken[p])
              {
                sums[7] += 1, sums[by_mode + (mode == laws::failed_in_tension ? 0 : 1)] += 1;
                if (failure_time[p] < 0)
                  failure_time[p] = t, damage_time[p] = damage_time[p] < 0 ? t : damage_time[p];
              }
            else if (m.laws[m.point_law[p]]->damage(state.get(p)) > 0)
              {
                sums[6] += 1;
                if (damage_time[p] < 0)
                  damage_time[p] = t;
              }
          }
        for (std::size_t b = 0; b < nb; ++b)
          {
            for (int d = 0; d < 2; ++d)
              sums[8 + 5 * b + d] = reaction[b][d];
            for (const unsigned n : m.boundaries[b].nodes)
              if (partition.nodes.contains(n))
                {
                  // u has advanced to t + dt; report the mean displacement at t.
                  for (int d = 0; d < 2; ++d)
                    sums[8 + 5 * b + 2 + d] += u[2 * n + d] - dt * v[2 * n + d];
                  sums[8 + 5 * b + 4] += 1;
                }
          }
        sum_over_ranks(sums.data(), sums.size(), partition);
        if (contact && contact->distributed()) // what the summary reports, of the whole model
          {
            contact_totals          = contact->statistics_over_ranks();
            released_energy_overall = released_energy;
            sum_over_ranks(&released_energy_overall, 1, partition);
          }
        // The fields the laws summarise: sums, then largest values, over my points.
        std::vector<double> field_sum(law_summary_list.size(), 0.0),
          field_max(law_summary_list.size(), -std::numeric_limits<double>::infinity());
        if (!law_summary_list.empty())
          {
            for (std::size_t p = partition.points.begin; p < partition.points.end; ++p)
              for (std::size_t i = 0; i < law_summary_list.size(); ++i)
                if (law_summary_list[i].material == m.point_law[p])
                  {
                    const double x = state.values[law_summary_list[i].field * state.n_points + p];
                    field_sum[i] += x;
                    field_max[i] = std::max(field_max[i], x);
                  }
            sum_over_ranks(field_sum.data(), field_sum.size(), partition);
            max_over_ranks(field_max.data(), field_max.size(), partition);
          }

        Measurements &r = last;
        r.step          = step_count;
        r.time          = t;
        r.loading_time  = tau;
        r.unbalanced_force_ratio =
          sums[forces + 1] > 0 && sums[forces + 2] > 0 ?
            std::sqrt((sums[forces] / sums[forces + 1]) / (sums[forces + 2] / sums[forces + 3])) :
            0.0;
        r.kinetic       = sums[0];
        // What the state holds at t = 0: kinetic energy, and for a pre-stressed
        // start the strain energy (and what the laws dissipated reading it).
        if (first)
          r.initial_energy = sums[0] + sums[1] + sums[2] + sums[5];
        r.bulk_elastic         = sums[1];
        r.interface_elastic    = sums[2];
        r.contact_elastic      = sums[contact_sum];
        r.external_work        = sums[3];
        r.damping_dissipated   = sums[4];
        r.absorbed             = sums[absorbed_sum];
        r.interface_dissipated = sums[5] +
                                 sums[contact_sum + 1];
        r.damaged              = std::size_t(sums[6] + 0.5);
        r.broken               = std::size_t(sums[7] + 0.5);
        r.broken_in_tension    = std::size_t(sums[by_mode] + 0.5);
        r.broken_in_shear      = std::size_t(sums[by_mode + 1] + 0.5);
        r.law_field_summary.resize(law_summary_list.size());
        for (std::size_t i = 0; i < law_summary_list.size(); ++i)
          r.law_field_summary[i] = law_summary_list[i].largest ?
                                     (std::isfinite(field_max[i]) ? field_max[i] : 0.0) :
                                     field_sum[i];
        const double input  = r.initial_energy + r.external_work;
        const double stored = r.kinetic + r.bulk_elastic + r.interface_elastic + r.contact_elastic;
        const double lost   = r.interface_dissipated + r.damping_dissipated + r.absorbed;
        // Relative to the largest energy the run has held so far, not to this
        // instant's: when bodies rise after an impact the input (gravity's work)
        // shrinks; relative to the instant, a constant absolute error then reads
        // as 10-100 %. And never to less than the scene's energy floor: in the
        // first steps every energy is round-off or the first increment of a ramp.
        energy_scale = std::max({energy_scale, std::abs(input), stored + lost, floor_energy, 1e-300});
        const double scale = energy_scale;
        r.energy_error      = std::abs(input - stored - lost) / scale;
        if (!(stored == stored) || !(input == input))
          r.energy_error = std::numeric_limits<double>::quiet_NaN();
        for (std::size_t b = 0; b < nb; ++b)
          {
            const double count = sums[8 + 5 * b + 4];
            for (int d = 0; d < 2; ++d)
              {
                r.boundary_force[b][d]        = sums[8 + 5 * b + d];
                r.boundary_displacement[b][d] = count > 0 ? sums[8 + 5 * b + 2 + d] / count : 0;
              }
          }
        for (const auto &e : traction_edges) // replicated on every rank: added once
          for (int d = 0; d < 2; ++d)
            r.boundary_force[e.boundary][d] += e.force[d];
      }
    ++step_count;
  }

  void ExplicitSolver::advance_rigid_bodies(const double t, const double rate, const bool first,
                                            const double dt_v, double &power,
                                            double &damping_power, double &kinetic,
                                            double &unbalanced, double &n_unbalanced)
  {
    // The unbalanced force of every body's nodes, summed over ranks in one call.
    std::vector<double> pull(2 * rigid_bodies.size(), 0.0);
    for (std::size_t i = 0; i < rigid_bodies.size(); ++i)
      for (int d = 0; d < 2; ++d)
        for (const unsigned dof : rigid_bodies[i].dofs[d])
          pull[2 * i + d] += force[dof];
    sum_over_ranks(pull.data(), pull.size(), partition);
    const double alpha = settings.local_damping;
    for (std::size_t i = 0; i < rigid_bodies.size(); ++i)
      {
        auto &body = rigid_bodies[i];
        for (int d = 0; d < 2; ++d)
          {
            const double v_old = body.v[d];
            double       v_new, applied = 0, damp = 0;
            if (body.bc->component[d]) // prescribed velocity, at t + dt/2
              v_new = rate * (*body.bc->component[d])(0.0, 0.0, t + 0.5 * rate * dt);
            else
              {
                // A free rigid body of the nodes' mass: M dv/dt = sum of the nodes'
                // forces + F(t), with the scene's local damping (Eq 4-23) on its
                // one dof, so that a servo settles in a quasi-static run.
                applied = body.bc->force[d] ? (*body.bc->force[d])(0.0, 0.0, t) : 0.0;
                const double total = pull[2 * i + d] + applied;
                if (alpha > 0 && v_old != 0)
                  damp = -alpha * std::abs(total) * (v_old > 0 ? 1.0 : -1.0);
                v_new = v_old + dt_v * (total + damp) / body.mass;
                if (partition.rank == 0)
                  unbalanced += total * total, n_unbalanced += 1; // booked once
              }
            const double v_mid = first ? v_old : 0.5 * (v_old + v_new);
            // What the body exerts on its nodes (the support reaction): the applied
            // force and the damper when free, whatever realises v(t) when prescribed.
            const double support = body.mass * (v_new - v_old) / dt_v - pull[2 * i + d];
            if (partition.rank == 0) // one body, booked once
              {
                power += (support - damp) * v_mid;
                damping_power += damp * v_mid;
                kinetic += 0.5 * body.mass * v_mid * v_mid;
                reaction[body.boundary][d] += support;
              }
            body.v[d] = v_new;
            for (const unsigned dof : body.dofs[d])
              {
                v[dof] = v_new;
                u[dof] += dt * v_new;
              }
          }
      }
  }

  void ExplicitSolver::gather_state()
  {
    if (!partition.parallel())
      return;
    // A per-rank model has no whole state to gather (what needs more than a
    // part gathers its own records: Monitor::gather): its ghost nodes' displacements
    // are current after every step, their velocities (never read by the step)
    // come from their owners here, for the field output of the owned cells.
    if (m.partitioned)
      {
        partition.displacement.run(v, false);
        return;
      }
    gather_segments(u, 2, partition.node_begin, partition);
    gather_segments(v, 2, partition.node_begin, partition);
    for (unsigned k = 0; k < state.n_fields; ++k)
      gather_bytes(state.field(k), sizeof(double), partition.point_begin, partition);
    gather_segments(state.dissipated, 1, partition.point_begin, partition);
    gather_bytes(state.broken.data(), 1, partition.point_begin, partition);
    if (!damage_time.empty())
      {
        gather_segments(damage_time, 1, partition.point_begin, partition);
        gather_segments(failure_time, 1, partition.point_begin, partition);
      }
  }

  std::vector<unsigned char> ExplicitSolver::broken_points() const
  {
    std::vector<unsigned char> out(m.n_interface_points, 0);
    if (!partition.parallel() || m.partitioned)
      {
        for (std::size_t p = partition.points.begin; p < partition.points.end; ++p)
          out[p] = state.broken[p] != 0;
        return out;
      }
    std::vector<double> flags(m.n_interface_points, 0.0);
    for (std::size_t p = partition.points.begin; p < partition.points.end; ++p)
      flags[p] = state.broken[p] != 0;
    sum_over_ranks(flags.data(), flags.size(), partition);
    for (std::size_t p = 0; p < flags.size(); ++p)
      out[p] = flags[p] > 0.5;
    return out;
  }

  void ExplicitSolver::cell_fields(std::vector<double> &strain, std::vector<double> &stress) const
  {
    if (!corotational)
      {
        model::cell_strain_stress(m, u, strain, stress);
        return;
      }
    strain.resize(3 * m.n_cells);
    stress.resize(3 * m.n_cells);
    for (std::size_t c = 0; c < m.n_cells; ++c)
      cell_state(c, &strain[3 * c], &stress[3 * c]);
  }

  void ExplicitSolver::cell_state(const std::size_t c, double strain[3], double stress[3]) const
  {
    // Co-rotational: the strain and stress of the element's frame rotated back to
    // the global axes (R E R^T, R S R^T): zero in a rigid rotation.
    const unsigned *n = &m.cell_nodes[3 * c];
    const double   *g = &m.cell_gradients[6 * c];
    const double   *C = &m.cell_elasticity[3 * c];
    model::CstState k;
    if (!corotational)
      {
        model::cst<false>(g[0], g[1], g[2], g[3], g[4], g[5], u[2 * n[0]], u[2 * n[0] + 1],
                          u[2 * n[1]], u[2 * n[1] + 1], u[2 * n[2]], u[2 * n[2] + 1], C[0], C[1],
                          C[2], 1.0, k);
        strain[0] = k.exx, strain[1] = k.eyy, strain[2] = k.gxy;
        stress[0] = k.sxx, stress[1] = k.syy, stress[2] = k.sxy;
        return;
      }
    model::cst<true>(g[0], g[1], g[2], g[3], g[4], g[5], u[2 * n[0]], u[2 * n[0] + 1],
                     u[2 * n[1]], u[2 * n[1] + 1], u[2 * n[2]], u[2 * n[2] + 1], C[0], C[1],
                     C[2], 1.0, k);
    auto rotate = [&](const double xx, const double yy, const double xy, double *out) {
      const double co = k.cos_r, si = k.sin_r;
      out[0] = co * co * xx - 2 * co * si * xy + si * si * yy;
      out[1] = si * si * xx + 2 * co * si * xy + co * co * yy;
      out[2] = co * si * (xx - yy) + (co * co - si * si) * xy;
    };
    double e[3];
    rotate(k.exx, k.eyy, 0.5 * k.gxy, e);
    strain[0] = e[0], strain[1] = e[1], strain[2] = 2 * e[2];
    rotate(k.sxx, k.syy, k.sxy, stress);
  }

  void ExplicitSolver::interface_fields(std::vector<double> &jump,
                                        std::vector<double> &traction) const
  {
    jump.resize(2 * m.n_interface_points);
    traction.resize(2 * m.n_interface_points);
    for (std::size_t p = 0; p < m.n_interface_points; ++p)
      {
        const int a = point_dof[2 * p], b = point_dof[2 * p + 1];
        double    nx, ny;
        current_normal(p, nx, ny);
        const double jx = u[b] - u[a], jy = u[b + 1] - u[a + 1];
        jump[2 * p]     = jx * nx + jy * ny;  // delta_n
        jump[2 * p + 1] = -jx * ny + jy * nx; // delta_s, tangent s = (-n_y, n_x)
        // What the point carries with the history its last step left.
        const auto tr = m.laws[m.point_law[p]]->traction(jump[2 * p], jump[2 * p + 1], state.get(p));
        traction[2 * p]     = tr.normal;
        traction[2 * p + 1] = tr.shear;
      }
  }
} // namespace cfm::dynamics

namespace cfm::dynamics
{
  namespace
  {
    /// A value the loaded state must share with this solver (its model, its step).
    /// An item that must be the same at a restart (this rank's: saved as `own`).
    template <typename T>
    void same(io::StateArchive &a, const std::string &name, T mine, const std::string &what,
              const io::StateArchive::Tag &tag = io::StateArchive::own())
    {
      T saved = mine;
      a.value(name, saved, tag);
      if (!(saved == mine))
        throw std::runtime_error("the checkpoint holds another " + what + " (" +
                                 std::to_string(saved) + " there, " + std::to_string(mine) +
                                 " here)");
    }

  } // namespace

  std::map<std::string, io::StateArchive::Index> checkpoint_indices(const model::Model &m)
  {
    std::map<std::string, io::StateArchive::Index> indices;
    auto &nodes = indices["node"], &points = indices["point"], &cells = indices["cell"],
         &edges = indices["edge"];
    nodes.keys  = m.node_key;
    points.keys = m.point_key;
    cells.keys.assign(m.cell_mesh_index.begin(), m.cell_mesh_index.end());
    for (std::size_t e = 0; 2 * e < points.keys.size(); ++e)
      edges.keys.push_back(points.keys[2 * e]);
    nodes.owned  = m.owned_nodes;
    points.owned = m.owned_points;
    cells.owned  = m.owned_cells;
    edges.owned  = m.owned_points / 2;
    return indices;
  }

  void checkpoint_measurements(io::StateArchive &a, const std::string &name, Measurements &x)
  {
    a.enter(name);
    a.value("step", x.step);
    a.value("time", x.time);
    a.value("external_work", x.external_work);
    a.value("initial_energy", x.initial_energy);
    a.value("bulk_elastic", x.bulk_elastic);
    a.value("interface_elastic", x.interface_elastic);
    a.value("contact_elastic", x.contact_elastic);
    a.value("kinetic", x.kinetic);
    a.value("interface_dissipated", x.interface_dissipated);
    a.value("damping_dissipated", x.damping_dissipated);
    a.value("absorbed", x.absorbed);
    a.value("energy_error", x.energy_error);
    a.value("damaged", x.damaged);
    a.value("broken", x.broken);
    a.value("broken_in_tension", x.broken_in_tension);
    a.value("broken_in_shear", x.broken_in_shear);
    a.vector("boundary_force", x.boundary_force, io::StateArchive::same());
    a.vector("boundary_displacement", x.boundary_displacement, io::StateArchive::same());
    a.vector("tool_force", x.tool_force, io::StateArchive::same());
    a.vector("tool_displacement", x.tool_displacement, io::StateArchive::same());
    a.vector("tool_work", x.tool_work, io::StateArchive::same());
    a.value("loading_time", x.loading_time);
    a.value("unbalanced_force_ratio", x.unbalanced_force_ratio);
    a.vector("law_field_summary", x.law_field_summary, io::StateArchive::same());
    a.leave();
  }

  void ExplicitSolver::checkpoint(io::StateArchive &a)
  {
    using A = io::StateArchive;
    const bool remapped = a.remapped(); // written on another rank count (A::Spread)
    for (const auto &[name, entities] : checkpoint_indices(m)) // (the monitors' too)
      a.index(name, entities);
    a.enter("solver");
    // What the state belongs to: the same model (part) and time step (on another
    // rank count the parts differ; the run compares the model's digest).
    if (!remapped)
      {
        same(a, "n_nodes", std::uint64_t(m.n_nodes), "number of nodes");
        same(a, "n_interface_points", std::uint64_t(m.n_interface_points), "number of interface points");
        same(a, "n_cells", std::uint64_t(m.n_cells), "number of cells");
      }
    if (!remapped)
      same(a, "time_step", dt, "time step [s]", A::same());
    else
      {
        // Another partition sums the stable step's row sums in another order:
        // the same step to round-off, continued with this run's.
        double saved = dt;
        a.value("time_step", saved);
        if (!(std::abs(saved - dt) <= 1e-12 * dt))
          throw std::runtime_error("the checkpoint holds another time step [s] (" + std::to_string(saved) +
                                   " there, " + std::to_string(dt) + " here)");
      }
    // The clocks.
    a.value("step_count", step_count);
    a.value("loading_steps", loading_steps);
    a.value("relaxation_count", relaxation_count);
    a.value("staged_statistics", staged_stats);
    // Fields and loads (force: the last evaluation, which the next half step uses).
    a.vector("u", u, A::per("node"));
    a.vector("v", v, A::per("node"));
    a.vector("force", force, A::per("node"));
    // (the loads of the step: computed again at its start; a ghost row holds
    // only what this rank adds, which the owner's row is not)
    a.vector("external", external, A::rebuilt());
    {
      // Per point, then the always-zero point after them (not state).
      std::vector<double> forces(point_force.begin(), point_force.end() - std::min<std::ptrdiff_t>(4, std::ptrdiff_t(point_force.size())));
      a.vector("point_force", forces, A::per("point"));
      if (!a.saving())
        {
          forces.resize(forces.size() + 4, 0.0);
          point_force = std::move(forces);
        }
    }
    // Interfaces: history, release to contact, frames.
    a.vector("history", state.values, A::per("point", A::Layout::by_component));
    a.vector("broken", state.broken, A::per("point"));
    a.vector("dissipated", state.dissipated, A::per("point"));
    a.vector("released", released, A::per("point"));
    a.vector("contact_handle", contact_handle, A::rebuilt()); // (contact's numbers)
    a.vector("paired_edges", paired_edges, A::rebuilt());
    a.vector("frame_turn", frame_turn, A::per("edge"));
    a.vector("frame_kind", frame_kind, A::per("edge"));
    a.vector("edge_turned", edge_turned, A::per("edge"));
    a.vector("turned_per_chunk", turned_per_chunk, A::rebuilt()); // (edge_turned's counts: below)
    a.value("released_energy", released_energy, A::sum());
    a.vector("damage_time", damage_time, A::per("point"));
    a.vector("failure_time", failure_time, A::per("point"));
    // Contact, tools, absorbing boundaries, rigid bodies.
    if (contact)
      {
        if (remapped && !a.saving())
          rebuild_contact_surfaces();
        contact->checkpoint(a, m.partitioned ? &partition.displacement : nullptr);
      }
    // (the last evaluation's; each evaluation sets it again at contact's nodes
    // before it is used. Not keyed: an owner's row adds its ghosts' shares, and a
    // node joining this rank's contact at the first search after a remap would
    // start from that total and count it twice)
    a.vector("contact_force", contact_force, A::rebuilt());
    a.vector("tool_state", tool_state, A::same());
    // (the nodes' velocities at the start of the step: set again before use)
    a.vector("dashpot_v_old", dashpot_v_old, A::rebuilt());
    a.value("absorbed_work", absorbed_work, A::sum());
    a.value("absorbed_power_previous", absorbed_power_previous, A::sum());
    std::vector<std::array<double, 2>> body_velocity;
    for (const auto &body : rigid_bodies)
      body_velocity.push_back(body.v);
    a.vector("rigid_body_velocity", body_velocity, A::same());
    std::vector<double> traction_force; // (the step's: computed again before use)
    for (const auto &edge : traction_edges)
      traction_force.insert(traction_force.end(), {edge.force[0], edge.force[1]});
    a.vector("traction_force", traction_force, A::rebuilt());
    // Constraints released so far (an impact's end): their dofs are free.
    a.vector("constrained", constrained, A::per("node"));
    a.value("next_release", next_release, A::rebuilt()); // (this rank's: recomputed below)
    // Energy accumulators (each rank integrates its own dofs' power) and the last
    // measurement.
    a.value("energy_scale", energy_scale);
    a.value("floor_energy", floor_energy);
    a.value("power_previous", power_previous, A::sum());
    a.value("external_work", external_work, A::sum());
    a.value("damping_power_previous", damping_power_previous, A::sum());
    a.value("damping_work", damping_work, A::sum());
    std::vector<double> reactions;
    for (const auto &r : reaction)
      reactions.insert(reactions.end(), {r[0], r[1]});
    a.vector("reaction", reactions, A::sum());
    checkpoint_measurements(a, "last", last);
    a.leave();
    if (a.saving())
      return;
    if (remapped)
      {
        // Derived from what was carried.
        std::fill(turned_per_chunk.begin(), turned_per_chunk.end(), 0u);
        for (std::size_t e = 0; e < edge_turned.size(); ++e)
          if (edge_turned[e])
            ++turned_per_chunk[e / turn_chunk];
      }
    // Sizes the arrays must have kept (a checkpoint of another scene).
    if (body_velocity.size() != rigid_bodies.size() || traction_force.size() != 2 * traction_edges.size() ||
        (!frame_turn.empty() && frame_turn.size() != m.n_interface_points) || u.size() != 2 * m.n_nodes ||
        reactions.size() != 2 * reaction.size() || state.values.size() != std::size_t(state.n_fields) * m.n_interface_points)
      throw std::runtime_error("the checkpoint holds the state of another scene (its boundaries, "
                               "tools or interfaces differ)");
    for (std::size_t b = 0; b < rigid_bodies.size(); ++b)
      rigid_bodies[b].v = body_velocity[b];
    for (std::size_t e = 0; e < traction_edges.size(); ++e)
      traction_edges[e].force[0] = traction_force[2 * e], traction_edges[e].force[1] = traction_force[2 * e + 1];
    for (std::size_t b = 0; b < reaction.size(); ++b)
      reaction[b] = {reactions[2 * b], reactions[2 * b + 1]};
    std::vector<Constraint> held;
    next_release = std::numeric_limits<double>::infinity();
    for (auto &c : constraints)
      if (constrained[c.dof])
        {
          held.push_back(c);
          if (c.release_time >= 0)
            next_release = std::min(next_release, c.release_time);
        }
    constraints = std::move(held);
  }
} // namespace cfm::dynamics
