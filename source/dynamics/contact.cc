// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/dynamics/contact.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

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
    for (std::size_t c = 0; c < m.n_cells; ++c)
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
    unsigned n_vertices = 0;
    for (const unsigned v : m.node_vertex)
      n_vertices = std::max(n_vertices, v + 1);
    std::vector<unsigned> parent(n_vertices);
    std::iota(parent.begin(), parent.end(), 0u);
    for (std::size_t c = 0; c < m.n_cells; ++c)
      for (int j = 1; j < 3; ++j)
        parent[root(parent, m.node_vertex[m.cell_nodes[3 * c + j]])] =
          root(parent, m.node_vertex[m.cell_nodes[3 * c]]);
    std::size_t bodies = 0;
    std::vector<unsigned char> used(n_vertices, 0);
    for (const unsigned v : m.node_vertex)
      used[v] = 1;
    for (unsigned v = 0; v < n_vertices; ++v)
      bodies += used[v] && root(parent, v) == v;
    several_bodies = bodies > 1;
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
    node_cell.push_back(private_cell[n]);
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
    edges.push_back({a, b, outward, group, cell, reach, -1});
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
      add_edge(i0, i1, dy * ox - dx * oy > 0 ? 1.0 : -1.0, group, node_cell[i0]);
    };
    const int first = int(edges.size());
    face(a0, a1, nx, ny);
    face(b0, b1, -nx, -ny);
    // While the faces are paired the law acts between them, not contact.
    edges[first].partner     = first + 1;
    edges[first + 1].partner = first;
    searched = false; // the new edges need a search
    needed   = true;
    return std::size_t(first);
  }

  void Contact::release_interface_edge(const std::size_t handle)
  {
    for (const std::size_t e : {handle, handle + 1})
      edges[e].partner = -1;
    // The search left out the pairs between the two faces; they are candidates now.
    const unsigned ea = unsigned(handle), eb = unsigned(handle + 1);
    for (const unsigned n : {edges[ea].a, edges[ea].b})
      candidates.push_back({n, eb}), handed_over.push_back({n, eb});
    for (const unsigned n : {edges[eb].a, edges[eb].b})
      candidates.push_back({n, ea}), handed_over.push_back({n, ea});
    ++stats.released_edges;
  }

  void Contact::update_positions(const std::vector<double> &u)
  {
    const std::size_t n = fe.size();
    x.resize(2 * n);
    for (std::size_t i = 0; i < n; ++i)
      {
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
          if (fe[i] >= 0)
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
      longest = std::max(longest, std::hypot(x[2 * e.b] - x[2 * e.a], x[2 * e.b + 1] - x[2 * e.a + 1]));
    const double bin = longest + 2 * skin;
    std::unordered_map<long long, std::vector<unsigned>> bins;
    auto cell_of = [&](const double v) { return (long long)std::floor(v / bin); };
    auto bin_key = [](const long long i, const long long j) { return i * 1000003LL + j; };
    for (unsigned i = 0; i < fe.size(); ++i)
      bins[bin_key(cell_of(x[2 * i]), cell_of(x[2 * i + 1]))].push_back(i);
    for (unsigned ei = 0; ei < edges.size(); ++ei)
      {
        const auto  &e  = edges[ei];
        const double x0 = std::min(x[2 * e.a], x[2 * e.b]) - skin, x1 = std::max(x[2 * e.a], x[2 * e.b]) + skin;
        const double y0 = std::min(x[2 * e.a + 1], x[2 * e.b + 1]) - skin,
                     y1 = std::max(x[2 * e.a + 1], x[2 * e.b + 1]) + skin;
        const bool tool_edge = fe[e.a] < 0;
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
                  if (n == e.a || n == e.b || (tool_edge && fe[n] < 0) ||
                      (e.cell >= 0 && node_cell[n] == e.cell) ||
                      (e.partner >= 0 && (edges[e.partner].a == n || edges[e.partner].b == n)))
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

  double Contact::add_forces(const std::vector<double> &u, std::vector<double> &f, const double dt)
  {
    const auto t0 = std::chrono::steady_clock::now();
    for (auto &tf : tool_forces)
      tf = {0, 0};
    if (!needed)
      {
        if (!tools.empty())
          update_positions(u);
        needed = several_bodies || tools_within_reach();
        if (!needed)
          return 0.0;
      }
    const std::size_t n_local = fe.size();
    update_positions(u);
    if (n_known < n_local) // nodes that joined since (released faces): no history yet
      {
        x_previous.resize(2 * n_local);
        std::copy(x.begin() + 2 * n_known, x.end(), x_previous.begin() + 2 * n_known);
        last_edge.resize(n_local, -1);
        last_depth.resize(n_local, 0.0);
        in_contact.resize(n_local, 0);
        tangential.resize(n_local, 0.0);
        n_known = n_local;
      }
    // Faces released while pressed together (the law's penalty held them a little
    // inside each other): each node may start a contact pair as deep as it lies
    // behind its former partner face now, or it would pass through that face.
    handover_depth.assign(n_local, 0.0);
    handover_edge.assign(n_local, -1);
    handover.assign(n_local, 0);
    for (const auto &[n, ei] : handed_over)
      {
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
    // Verlet list: search again once any node has moved skin/2 since.
    bool stale = !searched;
    for (std::size_t i = 0; i < n_local && !stale; ++i)
      {
        const double dx = x[2 * i] - x_at_search[2 * i], dy = x[2 * i + 1] - x_at_search[2 * i + 1];
        stale = dx * dx + dy * dy > 0.25 * skin * skin;
      }
    if (stale)
      search();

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
      if (last_edge[i] >= 0)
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
        if ((e.cell >= 0 && node_cell[n] == e.cell) ||
            (e.partner >= 0 && (edges[e.partner].a == n || edges[e.partner].b == n)))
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
            const double mass = fe[i] >= 0 ? m.mass[fe[i]] : m.mass[fe[e.a] >= 0 ? fe[e.a] : fe[e.b]];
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
    for (std::size_t i = 0; i < n_local; ++i)
      if (fe[i] >= 0)
        f[2 * fe[i]] += force[2 * i], f[2 * fe[i] + 1] += force[2 * i + 1];
      else
        tool_forces[tool_of[i]][0] += force[2 * i], tool_forces[tool_of[i]][1] += force[2 * i + 1];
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

  void Contact::checkpoint(io::StateArchive &a)
  {
    a.enter("contact");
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
    a.value("searched", searched);
    a.value("needed", needed);
    a.value("n_known", n_known);
    a.value("several_bodies", several_bodies);
    a.value("dissipated", dissipated);
    a.value("statistics", stats);
    a.leave();
  }
} // namespace cfm::dynamics
