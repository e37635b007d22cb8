// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/dynamics/contact.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <unordered_map>
#include <stdexcept>
#include <unordered_map>

namespace cfm::dynamics
{
  Contact::Contact(const model::Model &model, const double stiffness, const double skin_)
    : m(model), k(stiffness), skin(skin_)
  {
    // Free edges: cell edges whose two mesh vertices no other cell shares.
    std::map<std::pair<unsigned, unsigned>, int> count;
    auto key = [&](const unsigned na, const unsigned nb) {
      const unsigned va = m.node_vertex[na], vb = m.node_vertex[nb];
      return std::make_pair(std::min(va, vb), std::max(va, vb));
    };
    for (std::size_t c = 0; c < m.n_cells; ++c)
      for (int j = 0; j < 3; ++j)
        ++count[key(m.cell_nodes[3 * c + j], m.cell_nodes[3 * c + (j + 1) % 3])];
    std::vector<unsigned char> is_slave(m.n_nodes, 0);
    for (std::size_t c = 0; c < m.n_cells; ++c)
      for (int j = 0; j < 3; ++j)
        {
          const unsigned a = m.cell_nodes[3 * c + j], b = m.cell_nodes[3 * c + (j + 1) % 3];
          if (count[key(a, b)] != 1)
            continue;
          // Cells are counter-clockwise (the reader checks), so (dy, -dx) of their
          // edges a -> b points out.
          edges.push_back({a, b, 1.0});
          is_slave[a] = is_slave[b] = 1;
          node_edges.emplace(a, unsigned(edges.size() - 1));
          node_edges.emplace(b, unsigned(edges.size() - 1));
        }
    slave_index.assign(m.n_nodes, 0);
    for (unsigned n = 0; n < m.n_nodes; ++n)
      if (is_slave[n])
        {
          slave_index[n] = unsigned(slave.size());
          slave.push_back(n);
        }
    best_gap.assign(slave.size(), 0.0);
    best_s.assign(slave.size(), 0.0);
    best_edge.assign(slave.size(), 0);
  }

  void Contact::search(const std::vector<double> &u)
  {
    ++stats.searches;
    candidates.clear();
    auto x = [&](const unsigned n, const int d) { return m.reference_position[2 * n + d] + u[2 * n + d]; };
    double longest = 0;
    for (const auto &e : edges)
      longest = std::max(longest, std::hypot(x(e.b, 0) - x(e.a, 0), x(e.b, 1) - x(e.a, 1)));
    const double bin = longest + 2 * skin;
    // Bins of the slave nodes.
    std::unordered_map<long long, std::vector<unsigned>> bins;
    auto cell_of = [&](const double v) { return (long long)std::floor(v / bin); };
    auto bin_key = [](const long long i, const long long j) { return i * 1000003LL + j; };
    for (const unsigned n : slave)
      bins[bin_key(cell_of(x(n, 0)), cell_of(x(n, 1)))].push_back(n);
    for (unsigned ei = 0; ei < edges.size(); ++ei)
      {
        const auto  &e  = edges[ei];
        const double x0 = std::min(x(e.a, 0), x(e.b, 0)) - skin, x1 = std::max(x(e.a, 0), x(e.b, 0)) + skin;
        const double y0 = std::min(x(e.a, 1), x(e.b, 1)) - skin, y1 = std::max(x(e.a, 1), x(e.b, 1)) + skin;
        for (long long i = cell_of(x0); i <= cell_of(x1); ++i)
          for (long long j = cell_of(y0); j <= cell_of(y1); ++j)
            {
              const auto it = bins.find(bin_key(i, j));
              if (it == bins.end())
                continue;
              for (const unsigned n : it->second)
                {
                  // Not the edge's own vertices (nor a node at the same mesh vertex).
                  const unsigned v = m.node_vertex[n];
                  if (v == m.node_vertex[e.a] || v == m.node_vertex[e.b])
                    continue;
                  if (x(n, 0) < x0 || x(n, 0) > x1 || x(n, 1) < y0 || x(n, 1) > y1)
                    continue;
                  candidates.push_back({n, ei});
                }
            }
      }
    u_at_search.resize(slave.size() * 2);
    for (std::size_t i = 0; i < slave.size(); ++i)
      for (int d = 0; d < 2; ++d)
        u_at_search[2 * i + d] = u[2 * slave[i] + d];
    searched        = true;
    stats.candidates = candidates.size();
  }

  double Contact::add_forces(const std::vector<double> &u, std::vector<double> &f)
  {
    const auto t0 = std::chrono::steady_clock::now();
    // Verlet list: search again once any free-edge node has moved skin/2 since.
    bool stale = !searched;
    for (std::size_t i = 0; i < slave.size() && !stale; ++i)
      {
        const double dx = u[2 * slave[i]] - u_at_search[2 * i];
        const double dy = u[2 * slave[i] + 1] - u_at_search[2 * i + 1];
        stale = dx * dx + dy * dy > 0.25 * skin * skin;
      }
    if (stale)
      search(u);
    auto x = [&](const unsigned n, const int d) { return m.reference_position[2 * n + d] + u[2 * n + d]; };
    // One edge per node: of the edges the node projects onto (0 <= s <= 1) and
    // lies behind (g < 0), the one it is closest to. At a vertex of a flat face
    // the two edges agree, so the choice does not change the force; counting both
    // would double the stiffness there and switch it on and off (energy).
    std::fill(best_gap.begin(), best_gap.end(), 0.0);
    for (const auto &[n, ei] : candidates)
      {
        const auto  &e    = edges[ei];
        const double tx   = x(e.b, 0) - x(e.a, 0), ty = x(e.b, 1) - x(e.a, 1);
        const double len2 = tx * tx + ty * ty, len = std::sqrt(len2);
        const double rx   = x(n, 0) - x(e.a, 0), ry = x(n, 1) - x(e.a, 1);
        const double s    = (rx * tx + ry * ty) / len2;
        if (s < 0 || s > 1)
          continue;
        const double g = (rx * ty - ry * tx) * e.outward / len; // < 0: behind the edge
        if (g >= 0 || g < -0.5 * len)
          continue;
        // Only an edge that faces the node's own surface: at a corner the node
        // also lies a hair behind the other body's side edge, which must not win.
        double sx = 0, sy = 0; // the node's outward surface direction
        const auto range = node_edges.equal_range(n);
        for (auto it = range.first; it != range.second; ++it)
          {
            const auto &own = edges[it->second];
            sx += own.outward * (x(own.b, 1) - x(own.a, 1));
            sy -= own.outward * (x(own.b, 0) - x(own.a, 0));
          }
        if (sx * ty - sy * tx >= 0) // n_edge . n_node >= 0, n_edge ~ (ty, -tx)
          continue;
        const std::size_t i = slave_index[n];
        if (best_gap[i] == 0 || g > best_gap[i])
          best_gap[i] = g, best_edge[i] = ei, best_s[i] = s;
      }
    double energy = 0;
    stats.active  = 0;
    for (std::size_t i = 0; i < slave.size(); ++i)
      {
        if (best_gap[i] == 0)
          continue;
        const unsigned n  = slave[i];
        const auto    &e  = edges[best_edge[i]];
        const double   g  = best_gap[i], s = best_s[i];
        const double   tx = x(e.b, 0) - x(e.a, 0), ty = x(e.b, 1) - x(e.a, 1);
        const double   len = std::hypot(tx, ty);
        const double   nx = e.outward * ty / len, ny = -e.outward * tx / len;
        const double   F  = -k * g;
        f[2 * n] += F * nx, f[2 * n + 1] += F * ny;
        f[2 * e.a] -= (1 - s) * F * nx, f[2 * e.a + 1] -= (1 - s) * F * ny;
        f[2 * e.b] -= s * F * nx, f[2 * e.b + 1] -= s * F * ny;
        energy += 0.5 * k * g * g;
        ++stats.active;
        stats.max_penetration          = std::max(stats.max_penetration, -g);
        stats.max_penetration_per_edge = std::max(stats.max_penetration_per_edge, -g / len);
      }
    stats.max_active = std::max(stats.max_active, stats.active);
    stats.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return energy;
  }
} // namespace cfm::dynamics
