// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Node-to-edge penalty contact between free edges (issue 3, first increment:
// outer edges of the mesh, frictionless). Design and what is still to come:
// doc/contact-plan.md.
#pragma once

#include <cfm/model/model.h>

#include <cstddef>
#include <unordered_map>
#include <vector>

namespace cfm::dynamics
{
  struct ContactStatistics
  {
    std::size_t searches = 0;              ///< broad-phase searches made
    std::size_t candidates = 0;            ///< (node, edge) pairs in the last list
    std::size_t active = 0;                ///< pairs in contact at the last evaluation
    std::size_t max_active = 0;
    double      max_penetration = 0;       ///< [m]
    double      max_penetration_per_edge = 0; ///< penetration / edge length
    double      seconds = 0;               ///< wall time in search and forces
  };

  class Contact
  {
  public:
    /// stiffness: penalty per node [N/m]; skin: Verlet skin [m] (a new search only
    /// when a node has moved more than skin/2 since the last one).
    Contact(const model::Model &model, double stiffness, double skin);

    /// Adds the contact forces of the current displacement u to f (2 per node) and
    /// returns the energy stored in the penalty springs [J].
    double add_forces(const std::vector<double> &u, std::vector<double> &f);

    /// Nodes on free edges (the only ones contact forces act on).
    const std::vector<unsigned> &nodes() const { return slave; }
    double stiffness() const { return k; }
    const ContactStatistics &statistics() const { return stats; }

  private:
    struct Edge
    {
      unsigned a, b;      ///< nodes, a -> b
      double   outward;   ///< +1 if (dy, -dx) of a -> b points out of its cell
    };
    void search(const std::vector<double> &u);

    const model::Model   &m;
    double                k, skin;
    std::vector<Edge>     edges;
    std::vector<unsigned> slave;
    std::vector<std::pair<unsigned, unsigned>> candidates; ///< (node, edge)
    std::vector<double>   u_at_search;                     ///< of the slave nodes
    bool                  searched = false;
    std::vector<unsigned> slave_index;          ///< node -> index in slave
    std::vector<double>   best_gap, best_s;     ///< per slave node, this evaluation
    std::vector<unsigned> best_edge;
    std::unordered_multimap<unsigned, unsigned> node_edges; ///< free-edge node -> its free edges
    ContactStatistics     stats;
  };
} // namespace cfm::dynamics
