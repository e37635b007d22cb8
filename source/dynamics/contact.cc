// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/dynamics/contact.h>
#include <cfm/dynamics/parallel.h>

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <tuple>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace cfm::dynamics
{
  namespace
  {
    unsigned root(std::vector<unsigned> &parent, unsigned i)
    {
      while (parent[i] != i)
        i = parent[i] = parent[parent[i]];
      return i;
    }
  } // namespace

  Contact::Contact(const model::Model &model, const double stiffness, const double skin_,
                   const double damping, std::vector<ContactTool> tools_, std::vector<double> friction)
    : m(model), k(stiffness), skin(skin_), damping_ratio(damping), tools(std::move(tools_)),
      mu(std::move(friction)),
      n_groups(int(model.regions.size() + tools.size()))
  {
    if (mu.size() != std::size_t(n_groups) * std::size_t(n_groups))
      throw std::invalid_argument("contact: the friction table must be n_groups x n_groups");
    // A per-rank model on several ranks: each rank holds the free surfaces of its
    // own cells (and the faces of the interfaces it owns), pairs the nodes it owns
    // and imports its neighbours' surfaces near them at each search.
    across_ranks = m.partitioned && mpi_size() > 1;
    rank         = mpi_rank();
    n_ranks      = mpi_size();
    if (across_ranks)
      for (std::size_t n = 0; n < m.owned_nodes + m.ghost_nodes; ++n)
        live_node_of_key.emplace(m.node_key[n], unsigned(n));
    local_of_fe.assign(m.n_nodes, -1);
    node_region.assign(m.n_nodes, 0);
    private_cell.assign(m.n_nodes, -1);
    for (std::size_t c = 0; c < m.n_cells; ++c)
      for (int j = 0; j < 3; ++j)
        {
          node_region[m.cell_nodes[3 * c + j]] = m.cell_region[c];
          if (m.cell_private_nodes[c])
            private_cell[m.cell_nodes[3 * c + j]] = int(c);
        }
    // Free edges: cell edges whose two mesh vertices no other cell shares.
    std::map<std::pair<unsigned, unsigned>, int> count;
    auto key = [&](const unsigned na, const unsigned nb) {
      const unsigned va = m.node_vertex[na], vb = m.node_vertex[nb];
      return std::make_pair(std::min(va, vb), std::max(va, vb));
    };
    for (std::size_t c = 0; c < m.n_cells; ++c)
      for (int j = 0; j < 3; ++j)
        ++count[key(m.cell_nodes[3 * c + j], m.cell_nodes[3 * c + (j + 1) % 3])];
    // (Of a part: the edges of its own cells; the ghost layer holds every cell
    // across them, so the count is right there.)
    const std::size_t held_cells = m.partitioned ? m.owned_cells : m.n_cells;
    for (std::size_t c = 0; c < held_cells; ++c)
      for (int j = 0; j < 3; ++j)
        {
          const unsigned a = m.cell_nodes[3 * c + j], b = m.cell_nodes[3 * c + (j + 1) % 3];
          if (count[key(a, b)] != 1)
            continue;
          // Cells are counter-clockwise (the reader checks), so (dy, -dx) of their
          // edges a -> b points out.
          const int g = m.cell_region[c];
          add_edge(add_mesh_node(a, g), add_mesh_node(b, g), 1.0, g, int(c));
        }
    // Bodies: cells joined through mesh vertices. Outer edges of one body cannot
    // meet in the scenes cfm runs (no self-contact of an intact body), so with one
    // body, no released interface and no tool in reach, nothing is searched.
    for (const unsigned v : m.node_vertex)
      n_vertices = std::max(n_vertices, v + 1);
    if (across_ranks)
      MPI_Allreduce(MPI_IN_PLACE, &n_vertices, 1, MPI_UNSIGNED, MPI_MAX, solver_communicator());
    // (A part knows the whole mesh's count; counting here would take arrays the
    // size of the whole mesh's vertices on every rank.)
    if (m.partitioned)
      several_bodies = m.bodies > 1;
    else
      {
        std::vector<unsigned> parent(n_vertices);
        std::iota(parent.begin(), parent.end(), 0u);
        for (std::size_t c = 0; c < m.n_cells; ++c)
          for (int j = 1; j < 3; ++j)
            parent[root(parent, m.node_vertex[m.cell_nodes[3 * c + j]])] =
              root(parent, m.node_vertex[m.cell_nodes[3 * c]]);
        std::size_t                bodies = 0;
        std::vector<unsigned char> used(n_vertices, 0);
        for (const unsigned v : m.node_vertex)
          used[v] = 1;
        for (unsigned v = 0; v < n_vertices; ++v)
          bodies += used[v] && root(parent, v) == v;
        several_bodies = bodies > 1;
      }
    // Tool vertices, after the mesh nodes.
    tool_displacement.assign(tools.size(), {0, 0});
    tool_forces.assign(tools.size(), {0, 0});
    for (std::size_t t = 0; t < tools.size(); ++t)
      {
        const auto    &tv    = tools[t].vertices;
        const int      group = int(m.regions.size() + t);
        const unsigned first = unsigned(fe.size());
        for (std::size_t j = 0; j < tv.size(); ++j)
          {
            fe.push_back(-1);
            tool_of.push_back(int(t));
            reference.push_back(tv[j][0]);
            reference.push_back(tv[j][1]);
            vertex_key.push_back(n_vertices + unsigned(fe.size()));
            node_group.push_back(group);
            node_edges.emplace_back();
            node_cell.push_back(-1);
            node_key.push_back((std::uint64_t(1) << 63) | (std::uint64_t(t) << 32) | j);
            node_owner.push_back(0);
            node_mass.push_back(0.0);
            pairs_here.push_back(!across_ranks || rank == 0);
          }
        const std::size_t n_edges = tools[t].closed ? tv.size() : tv.size() - 1;
        for (std::size_t j = 0; j < n_edges; ++j)
          add_edge(first + unsigned(j), first + unsigned((j + 1) % tv.size()), 1.0, group, -1);
      }
  }

  unsigned Contact::add_mesh_node(const unsigned n, const int group)
  {
    if (local_of_fe[n] >= 0)
      return unsigned(local_of_fe[n]);
    const unsigned i = unsigned(fe.size());
    local_of_fe[n]   = int(i);
    fe.push_back(int(n));
    tool_of.push_back(-1);
    reference.push_back(m.reference_position[2 * n]);
    reference.push_back(m.reference_position[2 * n + 1]);
    vertex_key.push_back(m.node_vertex[n]);
    node_group.push_back(group);
    node_edges.emplace_back();
    node_cell.push_back(private_cell[n] >= 0 ? int(m.cell_mesh_index[std::size_t(private_cell[n])]) : -1);
    node_key.push_back(m.partitioned ? m.node_key[n] : n);
    node_owner.push_back(m.partitioned ? int(m.node_owner[n]) : 0);
    node_mass.push_back(m.mass[n]);
    pairs_here.push_back(!across_ranks || node_owner.back() == rank);
    if (across_ranks)
      local_of_key.emplace(node_key.back(), i);
    fe_nodes.push_back(n);
    return i;
  }

  void Contact::add_edge(const unsigned a, const unsigned b, const double outward, const int group,
                         const int cell)
  {
    const double len = std::hypot(reference[2 * b] - reference[2 * a], reference[2 * b + 1] - reference[2 * a + 1]);
    // A node deeper than half the cell's height behind an edge is nearer the cell's
    // other sides than this one: not this edge's contact (and never the cell's own
    // third node). A tool is rigid: half its edge.
    const double reach =
      cell >= 0 ? 0.5 * 2 * m.cell_volume[cell] / m.thickness / len : 0.5 * len;
    edges.push_back({a, b, outward, group, cell >= 0 ? int(m.cell_mesh_index[std::size_t(cell)]) : -1,
                     reach, -1, -1, -1, 1, 1});
    node_edges[a].push_back(unsigned(edges.size() - 1));
    node_edges[b].push_back(unsigned(edges.size() - 1));
  }

  std::size_t Contact::add_broken_interface_edge(const unsigned a0, const unsigned a1,
                                                const unsigned b0, const unsigned b1,
                                                const double nx, const double ny)
  {
    auto face = [&](const unsigned n0, const unsigned n1, const double ox, const double oy) {
      const int group = node_region[n0]; // the region of the face's cell
      const unsigned i0 = add_mesh_node(n0, group), i1 = add_mesh_node(n1, group);
      const double   dx = m.reference_position[2 * n1] - m.reference_position[2 * n0];
      const double   dy = m.reference_position[2 * n1 + 1] - m.reference_position[2 * n0 + 1];
      add_edge(i0, i1, dy * ox - dx * oy > 0 ? 1.0 : -1.0, group, private_cell[n0]);
    };
    const int first = int(edges.size());
    face(a0, a1, nx, ny);
    face(b0, b1, -nx, -ny);
    // While the faces are paired the law acts between them, not contact.
    for (const int e : {first, first + 1})
      {
        const int other    = e == first ? first + 1 : first;
        edges[e].partner   = other;
        edges[e].partner_a = int(edges[other].a);
        edges[e].partner_b = int(edges[other].b);
      }
    searched         = false; // the new edges need a search
    edges_added_here = true;
    if (!across_ranks) // (across ranks every rank learns it in needed_over_ranks)
      needed = true;
    return std::size_t(first);
  }

  void Contact::release_interface_edge(const std::size_t handle, const bool hand_over)
  {
    for (const std::size_t e : {handle, handle + 1})
      edges[e].partner = edges[e].partner_a = edges[e].partner_b = -1;
    if (!hand_over)
      return;
    // The search left out the pairs between the two faces; they are candidates now.
    // (Across ranks the faces' nodes may be paired elsewhere, and the neighbours
    // that imported the faces still see them paired: the next evaluation searches
    // again everywhere, and sends each handover to the rank that pairs its node.)
    const unsigned ea = unsigned(handle), eb = unsigned(handle + 1);
    for (const unsigned n : {edges[ea].a, edges[ea].b})
      {
        if (!across_ranks)
          candidates.push_back({n, eb});
        handed_over.push_back({n, eb});
      }
    for (const unsigned n : {edges[eb].a, edges[eb].b})
      {
        if (!across_ranks)
          candidates.push_back({n, ea});
        handed_over.push_back({n, ea});
      }
    released_since_search = true;
    ++stats.released_edges;
  }

  void Contact::update_positions(const std::vector<double> &u)
  {
    const std::size_t n = fe.size();
    x.resize(2 * n);
    for (std::size_t i = 0; i < n; ++i)
      {
        if (fe[i] < 0 && tool_of[i] < 0)
          continue; // an imported node: its positions arrive (refresh_imported_positions)
        const double dx = fe[i] >= 0 ? u[2 * fe[i]] : tool_displacement[tool_of[i]][0];
        const double dy = fe[i] >= 0 ? u[2 * fe[i] + 1] : tool_displacement[tool_of[i]][1];
        x[2 * i]     = reference[2 * i] + dx;
        x[2 * i + 1] = reference[2 * i + 1] + dy;
      }
  }

  bool Contact::tools_within_reach() const
  {
    if (tools.empty())
      return false;
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    double tlo[2] = {INFINITY, INFINITY}, thi[2] = {-INFINITY, -INFINITY};
    for (std::size_t i = 0; i < fe.size(); ++i)
      for (int d = 0; d < 2; ++d)
        {
          const double v = x[2 * i + d];
          if (tool_of[i] < 0)
            lo[d] = std::min(lo[d], v), hi[d] = std::max(hi[d], v);
          else
            tlo[d] = std::min(tlo[d], v), thi[d] = std::max(thi[d], v);
        }
    return tlo[0] <= hi[0] + skin && thi[0] >= lo[0] - skin && tlo[1] <= hi[1] + skin &&
           thi[1] >= lo[1] - skin;
  }

  void Contact::search()
  {
    ++stats.searches;
    candidates.clear();
    double longest = 0;
    for (const auto &e : edges)
      if (e.active)
        longest = std::max(longest, std::hypot(x[2 * e.b] - x[2 * e.a], x[2 * e.b + 1] - x[2 * e.a + 1]));
    const double bin = longest + 2 * skin;
    std::unordered_map<long long, std::vector<unsigned>> bins;
    auto cell_of = [&](const double v) { return (long long)std::floor(v / bin); };
    auto bin_key = [](const long long i, const long long j) { return i * 1000003LL + j; };
    for (unsigned i = 0; i < fe.size(); ++i)
      if (pairs_here[i])
        bins[bin_key(cell_of(x[2 * i]), cell_of(x[2 * i + 1]))].push_back(i);
    for (unsigned ei = 0; ei < edges.size(); ++ei)
      {
        const auto &e = edges[ei];
        if (!e.active)
          continue;
        const double x0 = std::min(x[2 * e.a], x[2 * e.b]) - skin, x1 = std::max(x[2 * e.a], x[2 * e.b]) + skin;
        const double y0 = std::min(x[2 * e.a + 1], x[2 * e.b + 1]) - skin,
                     y1 = std::max(x[2 * e.a + 1], x[2 * e.b + 1]) + skin;
        const bool tool_edge = tool_of[e.a] >= 0;
        for (long long i = cell_of(x0); i <= cell_of(x1); ++i)
          for (long long j = cell_of(y0); j <= cell_of(y1); ++j)
            {
              const auto it = bins.find(bin_key(i, j));
              if (it == bins.end())
                continue;
              for (const unsigned n : it->second)
                {
                  // Not the edge's own vertices, nor a tool's vertex against a tool.
                  // Nor a node of the edge's own cell, nor one of its paired face
                  // (until released; a release searches again).
                  if (n == e.a || n == e.b || (tool_edge && tool_of[n] >= 0) ||
                      (e.cell >= 0 && node_cell[n] == e.cell) || e.partner_a == int(n) ||
                      e.partner_b == int(n))
                    continue;
                  if (x[2 * n] < x0 || x[2 * n] > x1 || x[2 * n + 1] < y0 || x[2 * n + 1] > y1)
                    continue;
                  candidates.push_back({n, ei});
                }
            }
      }
    x_at_search      = x;
    searched         = true;
    stats.candidates = candidates.size();
  }

  void Contact::extend_history()
  {
    const std::size_t n_local = fe.size();
    if (n_known >= n_local) // nodes that joined since (released faces): no history yet
      return;
    x_previous.resize(2 * n_local);
    std::copy(x.begin() + 2 * n_known, x.end(), x_previous.begin() + 2 * n_known);
    last_edge.resize(n_local, -1);
    last_depth.resize(n_local, 0.0);
    in_contact.resize(n_local, 0);
    tangential.resize(n_local, 0.0);
    n_known = n_local;
  }

  // Contact on several ranks (a per-rank model; doc/contact.md, "Contact on
  // several ranks"). Each rank holds the free edges of its own cells and the
  // faces of the interfaces it owns, and pairs the nodes it owns (rank 0 the tool
  // vertices) with every edge near them: at each search, every rank sends each
  // other rank whose nodes' box its edges' boxes (widened by the skin) overlap
  // those edges with their nodes; between searches the positions of the nodes
  // sent go the same way every step, and the reactions of the pairs on them come
  // back. A search is global (any rank's stale list, new faces or a release
  // anywhere), so that the pairs found are those of one rank.
  namespace
  {
    constexpr std::uint64_t no_key = ~std::uint64_t(0);
    constexpr int           surface_tag = 0x4353, position_tag = 0x4354, reaction_tag = 0x4355;

    struct NodeRecord
    {
      std::uint64_t key;
      std::int32_t  owner;
      std::uint32_t vertex;
      std::int32_t  cell, group;
      double        x[2], x_previous[2], reference[2], mass;
    };
    struct EdgeRecord
    {
      std::uint32_t a, b; ///< indices into the message's nodes
      std::int32_t  group, cell;
      double        outward, reach;
      std::uint64_t partner_a, partner_b; ///< keys of the paired face's nodes (no_key: none)
    };
    struct HandoverRecord
    {
      std::uint64_t node, edge_a, edge_b; ///< keys
    };

    template <typename T>
    void put(std::vector<char> &buffer, const T &value)
    {
      const char *p = reinterpret_cast<const char *>(&value);
      buffer.insert(buffer.end(), p, p + sizeof(T));
    }
    template <typename T>
    T take(const char *&p)
    {
      T value;
      std::memcpy(&value, p, sizeof(T));
      p += sizeof(T);
      return value;
    }
  } // namespace

  bool Contact::needed_over_ranks()
  {
    // Several bodies in the whole mesh, faces joined on any rank, or a tool within
    // reach of the box of every rank's surface nodes.
    double v[5] = {-INFINITY, -INFINITY, -INFINITY, -INFINITY,
                   several_bodies || edges_added_here ? 1.0 : 0.0};
    if (!tools.empty())
      for (std::size_t i = 0; i < fe.size(); ++i)
        if (fe[i] >= 0)
          for (int d = 0; d < 2; ++d)
            v[d] = std::max(v[d], -x[2 * i + d]), v[2 + d] = std::max(v[2 + d], x[2 * i + d]);
    MPI_Allreduce(MPI_IN_PLACE, v, 5, MPI_DOUBLE, MPI_MAX, solver_communicator());
    if (v[4] > 0)
      return true;
    if (tools.empty())
      return false;
    double tlo[2] = {INFINITY, INFINITY}, thi[2] = {-INFINITY, -INFINITY};
    for (std::size_t i = 0; i < fe.size(); ++i)
      if (tool_of[i] >= 0)
        for (int d = 0; d < 2; ++d)
          tlo[d] = std::min(tlo[d], x[2 * i + d]), thi[d] = std::max(thi[d], x[2 * i + d]);
    return tlo[0] <= v[2] + skin && thi[0] >= -v[0] - skin && tlo[1] <= v[3] + skin &&
           thi[1] >= -v[1] - skin;
  }

  bool Contact::search_needed_over_ranks(const bool stale)
  {
    int any = stale || !searched || released_since_search;
    MPI_Allreduce(MPI_IN_PLACE, &any, 1, MPI_INT, MPI_MAX, solver_communicator());
    return any != 0;
  }

  unsigned Contact::add_imported_node(const std::uint64_t key, const int owner, const unsigned vertex,
                                      const int cell, const int group, const double ref[2],
                                      const double mass)
  {
    const unsigned i = unsigned(fe.size());
    fe.push_back(-1);
    tool_of.push_back(-1);
    reference.push_back(ref[0]);
    reference.push_back(ref[1]);
    vertex_key.push_back(vertex);
    node_group.push_back(group);
    node_edges.emplace_back();
    node_cell.push_back(cell);
    node_key.push_back(key);
    node_owner.push_back(owner);
    node_mass.push_back(mass);
    pairs_here.push_back(0);
    local_of_key.emplace(key, i);
    return i;
  }

  void Contact::import_neighbours_surfaces(const std::vector<double> &u)
  {
    const MPI_Comm    comm  = solver_communicator();
    const std::size_t ranks = std::size_t(n_ranks);
    released_since_search = edges_added_here = false;

    // The boxes this rank pairs in: its owned nodes (any may be a node of a face
    // a neighbour holds), and on rank 0 each tool.
    std::vector<double> mine;
    if (m.owned_nodes > 0)
      {
        double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
        for (std::size_t n = 0; n < m.owned_nodes; ++n)
          for (int d = 0; d < 2; ++d)
            {
              const double v = m.reference_position[2 * n + d] + u[2 * n + d];
              lo[d] = std::min(lo[d], v), hi[d] = std::max(hi[d], v);
            }
        mine.insert(mine.end(), {lo[0], lo[1], hi[0], hi[1]});
      }
    if (rank == 0)
      for (std::size_t t = 0; t < tools.size(); ++t)
        {
          double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
          for (std::size_t i = 0; i < fe.size(); ++i)
            if (tool_of[i] == int(t))
              for (int d = 0; d < 2; ++d)
                lo[d] = std::min(lo[d], x[2 * i + d]), hi[d] = std::max(hi[d], x[2 * i + d]);
          mine.insert(mine.end(), {lo[0], lo[1], hi[0], hi[1]});
        }
    const int        n_mine = int(mine.size());
    std::vector<int> box_count(ranks), box_offset(ranks + 1, 0);
    MPI_Allgather(&n_mine, 1, MPI_INT, box_count.data(), 1, MPI_INT, comm);
    for (int r = 0; r < n_ranks; ++r)
      box_offset[r + 1] = box_offset[r] + box_count[r];
    std::vector<double> boxes(std::size_t(box_offset[n_ranks]));
    MPI_Allgatherv(mine.data(), n_mine, MPI_DOUBLE, boxes.data(), box_count.data(), box_offset.data(),
                   MPI_DOUBLE, comm);

    // Handovers of faces released here whose nodes another rank pairs.
    std::vector<std::vector<HandoverRecord>> handovers(ranks);
    {
      std::vector<std::pair<unsigned, unsigned>> kept;
      for (const auto &[n, ei] : handed_over)
        if (pairs_here[n])
          kept.emplace_back(n, ei);
        else
          handovers[std::size_t(node_owner[n])].push_back(
            {node_key[n], node_key[edges[ei].a], node_key[edges[ei].b]});
      handed_over = std::move(kept);
    }

    // What goes to each rank: my edges (not the tools': every rank has those)
    // whose box, widened by the skin, overlaps one of its boxes.
    std::vector<std::vector<char>>     out(ranks);
    std::vector<std::vector<unsigned>> out_nodes(ranks);
    for (int q = 0; q < n_ranks; ++q)
      {
        if (q == rank)
          continue;
        std::vector<EdgeRecord>               edge_records;
        std::vector<NodeRecord>               node_records;
        std::unordered_map<unsigned, unsigned> index;
        auto record_of = [&](const unsigned i) {
          const auto [it, added] = index.emplace(i, unsigned(node_records.size()));
          if (added)
            {
              NodeRecord r{};
              r.key    = node_key[i];
              r.owner  = node_owner[i];
              r.vertex = vertex_key[i];
              r.cell   = node_cell[i];
              r.group  = node_group[i];
              for (int d = 0; d < 2; ++d)
                r.x[d] = x[2 * i + d], r.x_previous[d] = x_previous[2 * i + d],
                r.reference[d] = reference[2 * i + d];
              r.mass = node_mass[i];
              node_records.push_back(r);
              out_nodes[std::size_t(q)].push_back(i);
            }
          return it->second;
        };
        for (const auto &e : edges)
          {
            if (!e.held || tool_of[e.a] >= 0)
              continue;
            const double x0 = std::min(x[2 * e.a], x[2 * e.b]) - skin, x1 = std::max(x[2 * e.a], x[2 * e.b]) + skin;
            const double y0 = std::min(x[2 * e.a + 1], x[2 * e.b + 1]) - skin,
                         y1 = std::max(x[2 * e.a + 1], x[2 * e.b + 1]) + skin;
            bool near = false;
            for (int b = box_offset[q]; b < box_offset[q + 1] && !near; b += 4)
              near = x0 <= boxes[b + 2] && x1 >= boxes[b] && y0 <= boxes[b + 3] && y1 >= boxes[b + 1];
            if (!near)
              continue;
            EdgeRecord r{};
            r.a         = record_of(e.a);
            r.b         = record_of(e.b);
            r.group     = e.group;
            r.cell      = e.cell;
            r.outward   = e.outward;
            r.reach     = e.reach;
            r.partner_a = e.partner_a >= 0 ? node_key[std::size_t(e.partner_a)] : no_key;
            r.partner_b = e.partner_b >= 0 ? node_key[std::size_t(e.partner_b)] : no_key;
            edge_records.push_back(r);
          }
        const auto &h = handovers[std::size_t(q)];
        if (edge_records.empty() && h.empty())
          continue;
        auto &buffer = out[std::size_t(q)];
        put(buffer, std::uint32_t(node_records.size()));
        put(buffer, std::uint32_t(edge_records.size()));
        put(buffer, std::uint32_t(h.size()));
        for (const auto &r : node_records)
          put(buffer, r);
        for (const auto &r : edge_records)
          put(buffer, r);
        for (const auto &r : h)
          put(buffer, r);
      }
    std::vector<int> send_bytes(ranks), receive_bytes(ranks);
    for (int q = 0; q < n_ranks; ++q)
      send_bytes[q] = int(out[q].size());
    MPI_Alltoall(send_bytes.data(), 1, MPI_INT, receive_bytes.data(), 1, MPI_INT, comm);
    std::vector<std::vector<char>> in(ranks);
    std::vector<MPI_Request>       requests;
    for (int q = 0; q < n_ranks; ++q)
      if (receive_bytes[q] > 0)
        {
          in[q].resize(std::size_t(receive_bytes[q]));
          requests.emplace_back();
          MPI_Irecv(in[q].data(), receive_bytes[q], MPI_BYTE, q, surface_tag, comm, &requests.back());
        }
    for (int q = 0; q < n_ranks; ++q)
      if (send_bytes[q] > 0)
        {
          requests.emplace_back();
          MPI_Isend(out[q].data(), send_bytes[q], MPI_BYTE, q, surface_tag, comm, &requests.back());
        }
    MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE);

    send_peers.clear(), sent_nodes.clear();
    for (int q = 0; q < n_ranks; ++q)
      if (!out_nodes[q].empty())
        send_peers.push_back(q), sent_nodes.push_back(std::move(out_nodes[q]));

    // What came in, in rank order: nodes (mine, or imported), then edges (new
    // ones appended: indices in pairs' histories stay), then handovers.
    for (auto &e : edges)
      if (!e.held)
        e.active = 0;
    receive_peers.clear(), received_nodes.clear(), received_from_source.clear();
    const std::size_t                       known = fe.size();
    std::unordered_set<unsigned>            sourced;
    std::vector<std::pair<unsigned, NodeRecord>> imported_states; ///< first sender's record
    for (int q = 0; q < n_ranks; ++q)
      {
        if (in[q].empty())
          continue;
        const char    *p  = in[q].data();
        const unsigned nn = take<std::uint32_t>(p), ne = take<std::uint32_t>(p), nh = take<std::uint32_t>(p);
        std::vector<unsigned>      local(nn);
        std::vector<unsigned char> source(nn, 0);
        for (unsigned k = 0; k < nn; ++k)
          {
            const NodeRecord r = take<NodeRecord>(p);
            unsigned         i;
            if (const auto it = local_of_key.find(r.key); it != local_of_key.end())
              i = it->second;
            else if (const auto jt = live_node_of_key.find(r.key); jt != live_node_of_key.end())
              i = add_mesh_node(jt->second, r.group);
            else
              i = add_imported_node(r.key, r.owner, r.vertex, r.cell, r.group, r.reference, r.mass);
            local[k] = i;
            if (fe[i] < 0 && tool_of[i] < 0 && sourced.insert(i).second)
              {
                source[k] = 1;
                imported_states.emplace_back(i, r);
              }
          }
        for (unsigned k = 0; k < ne; ++k)
          {
            const EdgeRecord r = take<EdgeRecord>(p);
            const unsigned   a = local[r.a], b = local[r.b];
            auto partner = [&](const std::uint64_t key) {
              if (key == no_key)
                return -1;
              const auto it = local_of_key.find(key);
              return it == local_of_key.end() ? -1 : int(it->second);
            };
            const auto key = std::make_pair(node_key[a], node_key[b]);
            const auto it  = imported_edge.find(key);
            unsigned   ei;
            if (it != imported_edge.end())
              ei = it->second;
            else
              {
                ei = unsigned(edges.size());
                edges.push_back({a, b, r.outward, r.group, r.cell, r.reach, -1, -1, -1, 0, 1});
                node_edges[a].push_back(ei);
                node_edges[b].push_back(ei);
                imported_edge.emplace(key, ei);
              }
            edges[ei].active    = 1;
            edges[ei].partner_a = partner(r.partner_a);
            edges[ei].partner_b = partner(r.partner_b);
          }
        for (unsigned k = 0; k < nh; ++k)
          {
            const HandoverRecord r  = take<HandoverRecord>(p);
            const auto           it = local_of_key.find(r.node);
            const auto           jt = imported_edge.find({r.edge_a, r.edge_b});
            if (it != local_of_key.end() && pairs_here[it->second] && jt != imported_edge.end())
              handed_over.emplace_back(it->second, jt->second);
          }
        if (nn > 0)
          {
            receive_peers.push_back(q);
            received_nodes.push_back(std::move(local));
            received_from_source.push_back(std::move(source));
          }
      }
    // Positions: of mesh nodes that joined from this rank's u, of imported ones as
    // sent (their previous positions too: what the pairs' steps are measured from).
    x.resize(2 * fe.size());
    for (std::size_t i = known; i < fe.size(); ++i)
      if (fe[i] >= 0)
        for (int d = 0; d < 2; ++d)
          x[2 * i + d] = reference[2 * i + d] + u[2 * std::size_t(fe[i]) + d];
    for (const auto &[i, r] : imported_states)
      for (int d = 0; d < 2; ++d)
        x[2 * i + d] = r.x[d];
    extend_history();
    for (const auto &[i, r] : imported_states)
      for (int d = 0; d < 2; ++d)
        x_previous[2 * i + d] = r.x_previous[d];
    for (const auto &e : edges)
      stats.imported_edges += !e.held && e.active;
    size_exchange_buffers();
  }

  void Contact::size_exchange_buffers()
  {
    inbox.resize(receive_peers.size());
    for (std::size_t r = 0; r < receive_peers.size(); ++r)
      inbox[r].resize(2 * received_nodes[r].size());
    outbox.resize(send_peers.size());
    for (std::size_t s = 0; s < send_peers.size(); ++s)
      outbox[s].resize(2 * sent_nodes[s].size());
  }

  namespace
  {
    /// Sends each buffer of `out` to its peer and receives each of `in` from its,
    /// sizes known on both sides.
    void exchange(std::vector<std::vector<double>> &out, const std::vector<int> &out_peers,
                  std::vector<std::vector<double>> &in, const std::vector<int> &in_peers, const int tag)
    {
      const MPI_Comm           comm = solver_communicator();
      std::vector<MPI_Request> requests(in.size() + out.size());
      for (std::size_t r = 0; r < in.size(); ++r)
        MPI_Irecv(in[r].data(), int(in[r].size()), MPI_DOUBLE, in_peers[r], tag, comm, &requests[r]);
      for (std::size_t s = 0; s < out.size(); ++s)
        MPI_Isend(out[s].data(), int(out[s].size()), MPI_DOUBLE, out_peers[s], tag, comm,
                  &requests[in.size() + s]);
      MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
    }
  } // namespace

  void Contact::refresh_imported_positions()
  {
    for (std::size_t s = 0; s < send_peers.size(); ++s)
      for (std::size_t k = 0; k < sent_nodes[s].size(); ++k)
        for (int d = 0; d < 2; ++d)
          outbox[s][2 * k + d] = x[2 * sent_nodes[s][k] + d];
    exchange(outbox, send_peers, inbox, receive_peers, position_tag);
    for (std::size_t r = 0; r < receive_peers.size(); ++r)
      for (std::size_t k = 0; k < received_nodes[r].size(); ++k)
        if (received_from_source[r][k])
          for (int d = 0; d < 2; ++d)
            x[2 * received_nodes[r][k] + d] = inbox[r][2 * k + d];
  }

  void Contact::return_imported_forces()
  {
    for (std::size_t r = 0; r < receive_peers.size(); ++r)
      for (std::size_t k = 0; k < received_nodes[r].size(); ++k)
        for (int d = 0; d < 2; ++d)
          inbox[r][2 * k + d] = received_from_source[r][k] ? force[2 * received_nodes[r][k] + d] : 0.0;
    exchange(inbox, receive_peers, outbox, send_peers, reaction_tag);
    for (std::size_t s = 0; s < send_peers.size(); ++s)
      for (std::size_t k = 0; k < sent_nodes[s].size(); ++k)
        for (int d = 0; d < 2; ++d)
          force[2 * sent_nodes[s][k] + d] += outbox[s][2 * k + d];
  }

  void Contact::sum_tool_forces_over_ranks()
  {
    std::vector<double> sums;
    for (const auto &tf : tool_forces)
      sums.insert(sums.end(), {tf[0], tf[1]});
    sums.push_back(double(stats.active));
    MPI_Allreduce(MPI_IN_PLACE, sums.data(), int(sums.size()), MPI_DOUBLE, MPI_SUM, solver_communicator());
    for (std::size_t t = 0; t < tool_forces.size(); ++t)
      tool_forces[t] = {sums[2 * t], sums[2 * t + 1]};
    most_active_over_ranks = std::max(most_active_over_ranks, std::size_t(sums.back() + 0.5));
  }

  ContactStatistics Contact::statistics_over_ranks() const
  {
    ContactStatistics g = stats;
    if (!across_ranks)
      return g;
    double sums[7] = {double(stats.candidates), double(stats.active), double(stats.released_edges),
                      stats.friction_work, stats.normal_sum, stats.tangential_sum,
                      double(stats.imported_edges)};
    double most[4] = {double(stats.searches), stats.max_penetration, stats.max_penetration_per_edge,
                      stats.seconds};
    MPI_Allreduce(MPI_IN_PLACE, sums, 7, MPI_DOUBLE, MPI_SUM, solver_communicator());
    MPI_Allreduce(MPI_IN_PLACE, most, 4, MPI_DOUBLE, MPI_MAX, solver_communicator());
    g.candidates     = std::size_t(sums[0] + 0.5);
    g.active         = std::size_t(sums[1] + 0.5);
    g.released_edges = std::size_t(sums[2] + 0.5);
    g.friction_work  = sums[3];
    g.normal_sum     = sums[4];
    g.tangential_sum = sums[5];
    g.imported_edges = std::size_t(sums[6] + 0.5);
    g.searches       = std::size_t(most[0] + 0.5);
    g.max_penetration = most[1];
    g.max_penetration_per_edge = most[2];
    g.seconds        = most[3];
    g.max_active     = most_active_over_ranks;
    return g;
  }

  double Contact::add_forces(const std::vector<double> &u, std::vector<double> &f, const double dt)
  {
    const auto t0 = std::chrono::steady_clock::now();
    for (auto &tf : tool_forces)
      tf = {0, 0};
    if (!needed)
      {
        if (!tools.empty())
          update_positions(u);
        needed = across_ranks ? needed_over_ranks() : several_bodies || tools_within_reach();
        if (!needed)
          return 0.0;
      }
    update_positions(u);
    extend_history();
    if (restore_pending)
      restore_before_search();
    // Verlet list: search again once any node has moved skin/2 since.
    bool stale = !searched;
    for (std::size_t i = 0; i < fe.size() && !stale; ++i)
      {
        const double dx = x[2 * i] - x_at_search[2 * i], dy = x[2 * i + 1] - x_at_search[2 * i + 1];
        stale = dx * dx + dy * dy > 0.25 * skin * skin;
      }
    if (across_ranks)
      {
        // Every rank searches when any must: its neighbours' surfaces come in again.
        if (search_needed_over_ranks(stale))
          {
            import_neighbours_surfaces(u); // (the imported nodes' histories start there)
            search();
          }
        else
          refresh_imported_positions();
      }
    else if (stale)
      search();
    if (restore_pending)
      restore_after_search();
    const std::size_t n_local = fe.size();

    // Faces released while pressed together (the law's penalty held them a little
    // inside each other): each node may start a contact pair as deep as it lies
    // behind its former partner face now, or it would pass through that face.
    handover_depth.assign(n_local, 0.0);
    handover_edge.assign(n_local, -1);
    handover.assign(n_local, 0);
    for (const auto &[n, ei] : handed_over)
      {
        if (!pairs_here[n]) // (its rank had it with the search)
          continue;
        const auto  &e  = edges[ei];
        const double tx = x[2 * e.b] - x[2 * e.a], ty = x[2 * e.b + 1] - x[2 * e.a + 1];
        const double len = std::hypot(tx, ty);
        const double g = ((x[2 * n] - x[2 * e.a]) * ty - (x[2 * n + 1] - x[2 * e.a + 1]) * tx) *
                         e.outward / len;
        // Only a shallow handover (2 % of the edge; the law's penalty holds its
        // faces within ~1 %): deeper, the faces are not simply pressed together.
        if (-g > handover_depth[n] && -g < 0.02 * len)
          handover_depth[n] = -g, handover_edge[n] = int(ei);
      }
    handed_over.clear();

    // Which edge each node pairs with (doc/contact.md, "Pairing"). A node may pair
    // with an edge it lies behind (g < 0) and projects onto (0 <= s <= 1): the one it
    // was paired with at the last evaluation (or, once it has slid past that edge's
    // end, one sharing a vertex with it: friction carries over), else a new pair no
    // deeper than the node's motion relative to the edge in this step, the one of
    // smallest penetration.
    best_edge.assign(n_local, -1);
    best_rank.assign(n_local, 0);
    best_gap.assign(n_local, 0.0);
    best_s.assign(n_local, 0.0);
    // A node at a vertex of the other surface projects onto both edges at s = 0 and
    // 1 up to round-off: both must admit it, or it drops out of contact for a step.
    constexpr double end_tolerance = 1e-9;
    passed.assign(n_local, 0);
    for (std::size_t i = 0; i < n_local; ++i)
      if (last_edge[i] >= 0 && pairs_here[i])
        {
          const auto  &e  = edges[last_edge[i]];
          const double tx = x[2 * e.b] - x[2 * e.a], ty = x[2 * e.b + 1] - x[2 * e.a + 1];
          const double s  = ((x[2 * i] - x[2 * e.a]) * tx + (x[2 * i + 1] - x[2 * e.a + 1]) * ty) /
                           (tx * tx + ty * ty);
          passed[i] = s < -end_tolerance || s > 1 + end_tolerance; // (the dead-zone reach below is for
                                                                   // pairing, not for leaving an edge)
        }
    for (const auto &[n, ei] : candidates)
      {
        // The cheap rejections first (most candidates are in front of the edge, or
        // the paired face's own nodes): integer tests, then the sign of the cross
        // product, before any square root.
        const auto &e = edges[ei];
        if ((e.cell >= 0 && node_cell[n] == e.cell) || e.partner_a == int(n) || e.partner_b == int(n))
          continue;
        const double tx = x[2 * e.b] - x[2 * e.a], ty = x[2 * e.b + 1] - x[2 * e.a + 1];
        const double rx = x[2 * n] - x[2 * e.a], ry = x[2 * n + 1] - x[2 * e.a + 1];
        const double cross = (rx * ty - ry * tx) * e.outward; // g len
        if (cross >= 0)
          continue;
        const double len2 = tx * tx + ty * ty, len = std::sqrt(len2);
        const double s    = (rx * tx + ry * ty) / len2;
        const double g    = cross / len; // < 0: behind the edge
        if (g < -e.reach)
          continue;
        // A node at one of the edge's vertices (the same mesh vertex) is not its
        // contact while it is still there; faces that have slid apart do meet.
        auto at_vertex = [&](const unsigned q) {
          const double dx = x[2 * n] - x[2 * q], dy = x[2 * n + 1] - x[2 * q + 1];
          return vertex_key[n] == vertex_key[q] && dx * dx + dy * dy < 1e-6 * len2;
        };
        if (at_vertex(e.a) || at_vertex(e.b))
          continue;
        // Past an end by up to twice the depth: the dead zone of a concave vertex
        // (a dent the contact itself presses into the other surface), where a node
        // projects onto neither edge; without it the node drops out and comes back
        // deeper, with energy it was never given. The force then acts at the vertex.
        const double reach = end_tolerance - 2 * g / len;
        if (s < -reach || s > 1 + reach)
          continue;

        // Only an edge that faces the node's own surface (n_edge . n_node < 0),
        // n_node the sum of its own edges' normals -- and, at a convex corner of
        // two own edges, also an edge whose inward normal lies inside the corner's
        // outward cone: there the sum can lie along the obstacle (a fragment corner
        // bounded by two broken faces, landing on a flat base: let through 0.54 mm,
        // 5 % of an edge, in the pile test once the mesh numbering changed).
        double sx = 0, sy = 0, own_normal[2][2] = {{0, 0}, {0, 0}};
        unsigned n_own = 0;
        for (const unsigned own_index : node_edges[n])
          {
            const auto  &own = edges[own_index];
            const double ox  = own.outward * (x[2 * own.b + 1] - x[2 * own.a + 1]);
            const double oy  = -own.outward * (x[2 * own.b] - x[2 * own.a]);
            if (n_own < 2)
              own_normal[n_own][0] = ox, own_normal[n_own][1] = oy;
            ++n_own;
            sx += ox, sy += oy;
          }
        bool facing = (sx * ty - sy * tx) * e.outward < 0;
        if (!facing && n_own == 2)
          {
            // -n_edge = a n_1 + b n_2 with a, b >= 0 (a convex corner: n_1 x n_2 != 0).
            const double mx = -e.outward * ty, my = e.outward * tx; // -n_edge (times len)
            const double *n1 = own_normal[0], *n2 = own_normal[1];
            const double det = n1[0] * n2[1] - n1[1] * n2[0];
            if (std::abs(det) > 1e-6 * (n1[0] * n1[0] + n1[1] * n1[1] + n2[0] * n2[0] + n2[1] * n2[1]))
              {
                const double a = (mx * n2[1] - my * n2[0]) / det, b = (n1[0] * my - n1[1] * mx) / det;
                facing = a >= 0 && b >= 0;
              }
          }
        if (!facing)
          continue;
        int  rank   = 0;
        bool handed = false; // a new pair admitted deeper than its step: a handover
        const int previous = in_contact[n] ? last_edge[n] : -1;
        if (previous == int(ei))
          rank = 2;
        else if (previous >= 0 && passed[n])
          {
            // Slid past the end onto the next edge: the pair carries over if the node
            // is no deeper behind the new edge than it was behind the old one, plus
            // its motion (over a concave vertex it is shallow; deep means the next
            // edge turns back into the body, not a continuation: a rigid tool's corner
            // was handed 0.48 mm deep into a rock corner that way).
            const auto &pe = edges[previous];
            const auto  va = vertex_key[pe.a], vb = vertex_key[pe.b];
            if ((vertex_key[e.a] == va || vertex_key[e.a] == vb || vertex_key[e.b] == va ||
                 vertex_key[e.b] == vb) &&
                -g <= last_depth[n] + std::hypot(x[2 * n] - x_previous[2 * n],
                                                 x[2 * n + 1] - x_previous[2 * n + 1]) + 1e-6 * len)
              rank = 2;
          }
        if (rank == 0)
          {
            // A new pair cannot start deeper than the node has moved relative to the
            // edge in this step (plus round-off): a node beside a corner of the
            // other body lies behind that side's line by its whole offset without
            // having crossed it, and would be shot out through it.
            auto step_of = [&](const unsigned q, const int d) { return x[2 * q + d] - x_previous[2 * q + d]; };
            const double sc = std::clamp(s, 0.0, 1.0);
            const double mx = step_of(n, 0) - (1 - sc) * step_of(e.a, 0) - sc * step_of(e.b, 0);
            const double my = step_of(n, 1) - (1 - sc) * step_of(e.a, 1) - sc * step_of(e.b, 1);
            // The handover allowance holds against the former partner face only (also
            // against the faces that continue it, double_tooth's balance error rose
            // from 2e-3 to 1.7e-2).
            const double allowance = handover_edge[n] == int(ei) ? handover_depth[n] : 0.0;
            if (-g > std::hypot(mx, my) + allowance + 1e-6 * len)
              continue;
            rank = 1;
            handed = -g > std::hypot(mx, my) + 1e-6 * len;
          }
        if (rank > best_rank[n] || (rank == best_rank[n] && g > best_gap[n]))
          handover[n] = handed,
          best_rank[n] = rank, best_gap[n] = g, best_edge[n] = int(ei), best_s[n] = s;
      }

    double energy = 0;
    stats.active  = 0;
    stats.normal_sum = stats.tangential_sum = 0;
    force.assign(2 * n_local, 0.0);
    for (std::size_t i = 0; i < n_local; ++i)
      {
        if (!pairs_here[i])
          continue;
        const int ei = best_edge[i];
        // A pair that ends, or moves to an edge that does not continue it, lets its
        // friction spring go (|T| <= mu F = 0 out of contact): its energy is booked
        // as dissipated, so the balance stays closed.
        if (ei < 0 || !in_contact[i] || best_rank[i] < 2)
          {
            dissipated += 0.5 * tangential[i] * tangential[i] / k;
            tangential[i] = 0;
          }
        in_contact[i] = ei >= 0;
        if (ei < 0)
          continue;
        last_edge[i]  = ei;
        last_depth[i] = -best_gap[i];
        const auto  &e   = edges[ei];
        const double g   = best_gap[i], s = std::clamp(best_s[i], 0.0, 1.0);
        const double tx  = x[2 * e.b] - x[2 * e.a], ty = x[2 * e.b + 1] - x[2 * e.a + 1];
        const double len = std::hypot(tx, ty);
        const double ux = tx / len, uy = ty / len;           // tangent
        const double nx = e.outward * uy, ny = -e.outward * ux; // outward normal of the edge
        // Normal force: the penalty, and a damper c = 2 zeta sqrt(k m) on the rate of
        // the gap (zeta = the damping ratio; 0 by default) that never pulls; what the
        // damper takes is dissipated. The gap rate is that of this pair's edge.
        // A handover's spring starts with the energy the law held at the release,
        // which release_separated_interfaces booked as dissipated: taken back here.
        if (handover[i])
          dissipated -= 0.5 * k * g * g;
        double F = -k * g;
        if (damping_ratio > 0 && dt > 0)
          {
            const double ptx = x_previous[2 * e.b] - x_previous[2 * e.a];
            const double pty = x_previous[2 * e.b + 1] - x_previous[2 * e.a + 1];
            const double g_previous = ((x_previous[2 * i] - x_previous[2 * e.a]) * pty -
                                       (x_previous[2 * i + 1] - x_previous[2 * e.a + 1]) * ptx) *
                                      e.outward / std::hypot(ptx, pty);
            const double rate = (g - g_previous) / dt;
            const double mass = node_mass[i] > 0 ? node_mass[i] :
                                node_mass[e.a] > 0 ? node_mass[e.a] : node_mass[e.b];
            F                 = std::max(0.0, F - 2 * damping_ratio * std::sqrt(k * mass) * rate);
            dissipated -= (F + k * g) * (g - g_previous);
          }
        // Coulomb friction with an elastic-slip spring (stiffness k): slip of the node
        // relative to the edge point since the last evaluation, elastic predictor,
        // return to mu F.
        double       T      = 0;
        const double mu_ij  = mu[std::size_t(node_group[i]) * n_groups + e.group];
        if (mu_ij > 0)
          {
            auto step_of = [&](const unsigned q, const int d) { return x[2 * q + d] - x_previous[2 * q + d]; };
            const double dsx = step_of(unsigned(i), 0) - (1 - s) * step_of(e.a, 0) - s * step_of(e.b, 0);
            const double dsy = step_of(unsigned(i), 1) - (1 - s) * step_of(e.a, 1) - s * step_of(e.b, 1);
            const double trial = tangential[i] + k * (dsx * ux + dsy * uy), limit = mu_ij * F;
            T = std::abs(trial) > limit ? std::copysign(limit, trial) : trial;
            // The plastic slip (|trial| - limit)/k at the limit force. (Not
            // (trial^2 - T^2)/2k: a step's slip is often far beyond the elastic range
            // mu F/k, and the predictor's energy k ds^2/2 was never put in.)
            if (T != trial)
              dissipated += limit * (std::abs(trial) - limit) / k;
          }
        else
          dissipated += 0.5 * tangential[i] * tangential[i] / k;
        tangential[i] = T;
        const double fx = F * nx - T * ux, fy = F * ny - T * uy;
        force[2 * i] += fx, force[2 * i + 1] += fy;
        force[2 * e.a] -= (1 - s) * fx, force[2 * e.a + 1] -= (1 - s) * fy;
        force[2 * e.b] -= s * fx, force[2 * e.b + 1] -= s * fy;
        energy += 0.5 * k * g * g + 0.5 * T * T / k;
        stats.normal_sum += F, stats.tangential_sum += std::abs(T);
        ++stats.active;
        stats.max_penetration          = std::max(stats.max_penetration, -g);
        stats.max_penetration_per_edge = std::max(stats.max_penetration_per_edge, -g / len);
      }
    if (across_ranks) // the reactions on imported nodes go back to their ranks
      return_imported_forces();
    for (std::size_t i = 0; i < n_local; ++i)
      if (fe[i] >= 0)
        f[2 * fe[i]] += force[2 * i], f[2 * fe[i] + 1] += force[2 * i + 1];
      else if (tool_of[i] >= 0)
        tool_forces[tool_of[i]][0] += force[2 * i], tool_forces[tool_of[i]][1] += force[2 * i + 1];
    if (across_ranks)
      sum_tool_forces_over_ranks();
    x_previous = x;
    stats.max_active    = std::max(stats.max_active, stats.active);
    stats.friction_work = dissipated;
    stats.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return energy;
  }
} // namespace cfm::dynamics

namespace cfm::dynamics
{
  namespace
  {
    /// std::pair is not trivially copyable: pairs go end to end.
    void pairs(io::StateArchive &archive, const std::string &name,
               std::vector<std::pair<unsigned, unsigned>> &list)
    {
      std::vector<unsigned> flat;
      for (const auto &[a, b] : list)
        flat.insert(flat.end(), {a, b});
      archive.vector(name, flat);
      if (!archive.saving())
        {
          list.clear();
          for (std::size_t i = 0; i + 1 < flat.size(); i += 2)
            list.emplace_back(flat[i], flat[i + 1]);
        }
    }
  } // namespace

  void Contact::checkpoint(io::StateArchive &a, const Exchange *ghosts_to_owners)
  {
    a.enter("contact");
    // For another rank count: the pairs' history by the model's keys (always
    // written; read only there).
    if (a.saving())
      save_keyed_history(a, ghosts_to_owners);
    else if (a.remapped())
      {
        load_keyed_history(a);
        a.leave();
        return;
      }
    // Numbered by this rank's surfaces and imports: every item is its own.
    // The free surfaces: mesh nodes and tool vertices, edges (broken interfaces'
    // faces join during the run).
    a.vector("fe", fe);
    a.vector("tool_of", tool_of);
    a.vector("reference", reference);
    a.vector("vertex_key", vertex_key);
    a.vector("node_group", node_group);
    a.vector("local_of_fe", local_of_fe);
    a.vector("node_cell", node_cell);
    a.vector("fe_nodes", fe_nodes);
    a.nested("node_edges", node_edges);
    a.vector("edges", edges);
    // Positions and the pairs' history.
    a.vector("x", x);
    a.vector("x_previous", x_previous);
    a.vector("x_at_search", x_at_search);
    a.vector("tool_displacement", tool_displacement);
    a.vector("tool_forces", tool_forces);
    a.vector("last_edge", last_edge);
    a.vector("last_depth", last_depth);
    pairs(a, "handed_over", handed_over);
    a.vector("handover_depth", handover_depth);
    a.vector("handover", handover);
    a.vector("handover_edge", handover_edge);
    a.vector("in_contact", in_contact);
    a.vector("tangential", tangential);
    a.vector("best_edge", best_edge);
    a.vector("best_gap", best_gap);
    a.vector("best_s", best_s);
    a.vector("best_rank", best_rank);
    a.vector("passed", passed);
    a.vector("force", force);
    pairs(a, "candidates", candidates);
    a.value("searched", searched, io::StateArchive::own());
    a.value("needed", needed, io::StateArchive::own());
    a.value("n_known", n_known, io::StateArchive::own());
    a.value("several_bodies", several_bodies, io::StateArchive::own());
    a.value("dissipated", dissipated, io::StateArchive::own());
    a.value("statistics", stats, io::StateArchive::own());
    // Identities, and across ranks what was imported and the exchange lists.
    a.vector("node_key", node_key);
    a.vector("node_owner", node_owner);
    a.vector("node_mass", node_mass);
    a.vector("pairs_here", pairs_here);
    a.vector("send_peers", send_peers);
    a.vector("receive_peers", receive_peers);
    a.nested("sent_nodes", sent_nodes);
    a.nested("received_nodes", received_nodes);
    a.nested("received_from_source", received_from_source);
    a.value("released_since_search", released_since_search, io::StateArchive::own());
    a.value("edges_added_here", edges_added_here, io::StateArchive::own());
    a.value("most_active_over_ranks", most_active_over_ranks, io::StateArchive::own());
    if (!a.saving())
      {
        local_of_key.clear(), imported_edge.clear();
        if (across_ranks)
          for (std::size_t i = 0; i < node_key.size(); ++i)
            if (tool_of[i] < 0)
              local_of_key.emplace(node_key[i], unsigned(i));
        for (std::size_t e = 0; e < edges.size(); ++e)
          if (!edges[e].held)
            imported_edge.emplace(std::make_pair(node_key[edges[e].a], node_key[edges[e].b]), unsigned(e));
        size_exchange_buffers();
      }
    a.leave();
  }

  // A restart on another rank count. The surfaces are the model's (free edges,
  // the faces of released interfaces: the solver adds those again); what the run
  // built on them is numbered by the ranks, so the history goes by keys: per model
  // node its previous position (what a pair's step is measured from), and at the
  // rank that pairs it the edge it was paired with (its nodes' keys), the depth,
  // whether in contact, and the friction spring. The candidate list is not
  // carried: the first evaluation searches afresh (a Verlet list holds every pair
  // that can form, so a search at another step finds the same pairs; only their
  // order, and so the sums' round-off, changes).

  std::uint64_t Contact::model_key(const unsigned i) const
  {
    return fe[i] >= 0 ? m.node_key[std::size_t(fe[i])] : node_key[i];
  }

  namespace
  {
    /// The contact history carried to another rank count, one list for saving and
    /// loading (per model node, then the tool vertices in local order, then the
    /// run's sums and flags).
    template <typename History>
    struct KeyedHistory
    {
      std::vector<double>        x_previous;    ///< 2 per model node
      std::vector<unsigned char> known;         ///< the node has a previous position
      std::vector<std::uint64_t> last_edge;     ///< 2 per model node: its pair's edge's nodes' keys
      std::vector<double>        last_depth, tangential;
      std::vector<unsigned char> in_contact, tool_edge;
      std::vector<double>        tool_x_previous; ///< 2 per tool vertex: alike on every rank
      std::vector<History>       tool_history;    ///< rank 0's pairs of the tool vertices
      std::vector<std::array<double, 2>> tool_displacement;
      double            dissipated = 0;
      ContactStatistics statistics;
      int               needed      = 0;
      std::size_t       most_active = 0;

      void items(io::StateArchive &a)
      {
        using A = io::StateArchive;
        a.vector("keyed/x_previous", x_previous, A::per("node"));
        a.vector("keyed/known", known, A::per("node"));
        a.vector("keyed/last_edge", last_edge, A::per("node"));
        a.vector("keyed/last_depth", last_depth, A::per("node"));
        a.vector("keyed/tangential", tangential, A::per("node"));
        a.vector("keyed/in_contact", in_contact, A::per("node"));
        a.vector("keyed/tool_edge", tool_edge, A::per("node"));
        a.vector("keyed/tool_x_previous", tool_x_previous, A::same());
        a.vector("keyed/tool_history", tool_history, A::root());
        a.vector("keyed/tool_displacement", tool_displacement, A::same());
        a.value("keyed/dissipated", dissipated, A::sum());
        a.value("keyed/statistics", statistics, A::root()); // (the totals over the ranks)
        a.value("keyed/needed", needed, A::same());
        a.value("keyed/most_active", most_active, A::same());
      }
    };
  } // namespace

  void Contact::save_keyed_history(io::StateArchive &a, const Exchange *ghosts_to_owners)
  {
    const std::size_t n_nodes = m.n_nodes;
    KeyedHistory<RestoredHistory> k;
    // Previous positions: every rank that holds a node as a contact node has the
    // same one; a ghost's goes to its owner, whose row is the one carried.
    std::vector<double> sum(2 * n_nodes, 0.0), count(2 * n_nodes, 0.0);
    const std::size_t   known = std::min(n_known, fe.size());
    for (std::size_t i = 0; i < known; ++i)
      if (fe[i] >= 0)
        {
          const auto n = std::size_t(fe[i]);
          sum[2 * n] += x_previous[2 * i], sum[2 * n + 1] += x_previous[2 * i + 1];
          count[2 * n] += 1;
        }
    const std::vector<double> own_sum = sum, own_count = count;
    if (ghosts_to_owners && !ghosts_to_owners->empty())
      {
        ghosts_to_owners->run(sum, true);
        ghosts_to_owners->run(count, true);
      }
    k.x_previous.assign(2 * n_nodes, 0.0);
    k.known.assign(n_nodes, 0);
    for (std::size_t n = 0; n < n_nodes; ++n)
      {
        // (its own value, exactly, where it has one)
        const bool   own = own_count[2 * n] > 0;
        const double c   = own ? own_count[2 * n] : count[2 * n];
        if (!(c > 0))
          continue;
        k.known[n] = 1;
        for (int d = 0; d < 2; ++d)
          k.x_previous[2 * n + d] = (own ? own_sum[2 * n + d] : sum[2 * n + d]) / c;
      }
    // The pairs, where they are made (a mesh node's owner; the tool vertices: rank 0).
    k.last_edge.assign(2 * n_nodes, no_key);
    k.last_depth.assign(n_nodes, 0.0), k.tangential.assign(n_nodes, 0.0);
    k.in_contact.assign(n_nodes, 0), k.tool_edge.assign(n_nodes, 0);
    for (std::size_t i = 0; i < fe.size(); ++i)
      {
        RestoredHistory h;
        if (i < known)
          {
            h.known         = 1;
            h.x_previous[0] = x_previous[2 * i], h.x_previous[1] = x_previous[2 * i + 1];
            if (pairs_here[i] && in_contact[i] && last_edge[i] >= 0)
              {
                const auto &e = edges[std::size_t(last_edge[i])];
                h.in_contact = 1, h.last_a = model_key(e.a), h.last_b = model_key(e.b);
                h.tool_edge  = tool_of[e.a] >= 0;
                h.last_depth = last_depth[i], h.tangential = tangential[i];
              }
          }
        if (tool_of[i] >= 0)
          {
            k.tool_history.push_back(h);
            k.tool_x_previous.insert(k.tool_x_previous.end(), {h.x_previous[0], h.x_previous[1]});
          }
        else if (fe[i] >= 0 && h.in_contact)
          {
            const auto n = std::size_t(fe[i]);
            k.last_edge[2 * n] = h.last_a, k.last_edge[2 * n + 1] = h.last_b;
            k.last_depth[n] = h.last_depth, k.tangential[n] = h.tangential;
            k.in_contact[n] = 1, k.tool_edge[n] = h.tool_edge;
          }
      }
    k.tool_displacement = tool_displacement;
    k.dissipated        = dissipated;
    k.statistics        = statistics_over_ranks(); // (collective)
    k.needed            = needed ? 1 : 0;
    k.most_active       = across_ranks ? most_active_over_ranks : stats.max_active;
    if (across_ranks)
      {
        unsigned long long most = k.most_active;
        MPI_Allreduce(MPI_IN_PLACE, &k.needed, 1, MPI_INT, MPI_MAX, solver_communicator());
        MPI_Allreduce(MPI_IN_PLACE, &most, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, solver_communicator());
        k.most_active = std::size_t(most);
      }
    k.items(a);
  }

  void Contact::load_keyed_history(io::StateArchive &a)
  {
    const std::size_t n_nodes = m.n_nodes;
    KeyedHistory<RestoredHistory> k;
    k.items(a);
    std::size_t n_tool_nodes = 0;
    for (const int t : tool_of)
      n_tool_nodes += t >= 0;
    if (k.x_previous.size() != 2 * n_nodes || k.known.size() != n_nodes ||
        k.last_edge.size() != 2 * n_nodes || k.last_depth.size() != n_nodes ||
        k.tangential.size() != n_nodes || k.in_contact.size() != n_nodes || k.tool_edge.size() != n_nodes)
      throw std::runtime_error("the checkpoint's contact history does not fit this model");
    if (k.tool_x_previous.size() != 2 * n_tool_nodes || k.tool_history.size() != n_tool_nodes ||
        k.tool_displacement.size() != tools.size())
      throw std::runtime_error("the checkpoint's contact history holds other tools");
    restored_nodes.assign(n_nodes, {});
    for (std::size_t n = 0; n < n_nodes; ++n)
      {
        auto &h = restored_nodes[n];
        h.known = k.known[n], h.x_previous[0] = k.x_previous[2 * n], h.x_previous[1] = k.x_previous[2 * n + 1];
        h.in_contact = k.in_contact[n], h.tool_edge = k.tool_edge[n];
        h.last_a = k.last_edge[2 * n], h.last_b = k.last_edge[2 * n + 1];
        h.last_depth = k.last_depth[n], h.tangential = k.tangential[n];
      }
    // (rank 0's pairs of the tool vertices; every rank's positions of them)
    restored_tools = std::move(k.tool_history);
    for (std::size_t j = 0; j < n_tool_nodes; ++j)
      {
        restored_tools[j].x_previous[0] = k.tool_x_previous[2 * j];
        restored_tools[j].x_previous[1] = k.tool_x_previous[2 * j + 1];
      }
    tool_displacement      = k.tool_displacement;
    dissipated             = k.dissipated;
    stats                  = rank == 0 ? k.statistics : ContactStatistics();
    most_active_over_ranks = k.most_active;
    stats.max_active       = rank == 0 ? k.most_active : 0;
    // What the surfaces built here start from: no history yet (the first
    // evaluation puts it back), a search everywhere.
    const std::size_t n_local = fe.size();
    x.assign(2 * n_local, 0.0);
    x_previous.assign(2 * n_local, std::numeric_limits<double>::quiet_NaN());
    x_at_search.assign(2 * n_local, 0.0);
    last_edge.assign(n_local, -1);
    last_depth.assign(n_local, 0.0);
    in_contact.assign(n_local, 0);
    tangential.assign(n_local, 0.0);
    n_known  = n_local;
    handed_over.clear();
    candidates.clear();
    searched              = false;
    needed                = k.needed != 0;
    released_since_search = true;
    edges_added_here      = needed;
    restore_pending       = true;
    // The previous positions the surfaces' own nodes send with them at the search.
    std::size_t tool_index = 0;
    for (std::size_t i = 0; i < n_local; ++i)
      {
        const RestoredHistory *h = fe[i] >= 0 ? &restored_nodes[std::size_t(fe[i])] :
                                   tool_of[i] >= 0 ? &restored_tools[tool_index++] : nullptr;
        if (h && h->known)
          x_previous[2 * i] = h->x_previous[0], x_previous[2 * i + 1] = h->x_previous[1];
      }
  }

  void Contact::restore_before_search()
  {
    // A node with no previous position anywhere starts from where it is (as a node
    // joining a surface does).
    for (std::size_t k = 0; k < x_previous.size(); ++k)
      if (std::isnan(x_previous[k]))
        x_previous[k] = x[k];
  }

  void Contact::restore_after_search()
  {
    restore_pending = false;
    // Mesh nodes that joined at the search (a neighbour's face at a node of this
    // rank's model): their previous positions too.
    std::size_t tool_index = 0;
    std::vector<const RestoredHistory *> history(fe.size(), nullptr);
    for (std::size_t i = 0; i < fe.size(); ++i)
      {
        history[i] = fe[i] >= 0 ? &restored_nodes[std::size_t(fe[i])] :
                     tool_of[i] >= 0 ? &restored_tools[tool_index++] : nullptr;
        if (fe[i] >= 0 && history[i]->known)
          x_previous[2 * i] = history[i]->x_previous[0], x_previous[2 * i + 1] = history[i]->x_previous[1];
      }
    // The pairs, by their edges' nodes' keys (a pair in contact is within the
    // skin of its node: its edge is here after the search).
    std::map<std::tuple<std::uint64_t, std::uint64_t, bool>, unsigned> edge_of;
    for (unsigned e = 0; e < edges.size(); ++e)
      if (edges[e].active)
        edge_of.emplace(std::make_tuple(model_key(edges[e].a), model_key(edges[e].b),
                                        tool_of[edges[e].a] >= 0),
                        e);
    for (std::size_t i = 0; i < fe.size(); ++i)
      {
        const RestoredHistory *h = history[i];
        if (!h || !pairs_here[i] || !h->in_contact)
          continue;
        const auto it = edge_of.find(std::make_tuple(h->last_a, h->last_b, h->tool_edge != 0));
        if (it == edge_of.end())
          {
            // (Not expected: the pair ends, its spring's energy dissipated, as when
            // a pair ends in a step.)
            dissipated += 0.5 * h->tangential * h->tangential / k;
            continue;
          }
        last_edge[i]  = int(it->second);
        last_depth[i] = h->last_depth;
        in_contact[i] = 1;
        tangential[i] = h->tangential;
      }
    restored_nodes.clear(), restored_nodes.shrink_to_fit();
    restored_tools.clear(), restored_tools.shrink_to_fit();
  }
} // namespace cfm::dynamics
