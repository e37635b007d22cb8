// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Node-to-edge penalty contact with Coulomb friction between free edges: the outer
// edges of the mesh, the faces of released interfaces, and rigid tools. Design,
// the pairing rules and why they are needed: doc/contact.md.
#pragma once

#include <cfm/io/state_archive.h>

#include <cfm/model/model.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace cfm::dynamics
{
  struct Exchange; // (parallel.h)

  struct ContactStatistics
  {
    std::size_t searches = 0;              ///< broad-phase searches made
    std::size_t candidates = 0;            ///< (node, edge) pairs in the last list
    std::size_t active = 0;                ///< pairs in contact at the last evaluation
    std::size_t max_active = 0;
    std::size_t released_edges = 0;        ///< interface edges handed to contact
    std::size_t imported_edges = 0;        ///< neighbours' edges imported, summed over the searches
    double      max_penetration = 0;       ///< [m]
    double      max_penetration_per_edge = 0; ///< penetration / edge length
    double      seconds = 0;               ///< wall time in search and forces
    double      friction_work = 0;         ///< dissipated by friction and contact damping [J]
    double      normal_sum = 0, tangential_sum = 0; ///< sums of |F_n| and |T|, last evaluation [N]
  };

  /// A rigid polygon as contact sees it: vertices in the reference position
  /// (counter-clockwise if closed, so that (dy, -dx) of each edge points out; an
  /// open polyline acts on the side (dy, -dx) points to).
  struct ContactTool
  {
    std::string                        name;
    std::vector<std::array<double, 2>> vertices;
    bool                               closed = true;
  };

  /// Twice the signed area of a polygon (shoelace): > 0 if counter-clockwise.
  inline double twice_signed_area(const std::vector<std::array<double, 2>> &polygon)
  {
    double area = 0;
    for (std::size_t j = 0; j < polygon.size(); ++j)
      {
        const auto &a = polygon[j], &b = polygon[(j + 1) % polygon.size()];
        area += a[0] * b[1] - b[0] * a[1];
      }
    return area;
  }

  class Contact
  {
  public:
    /// stiffness: penalty per node [N/m]; skin: Verlet skin [m] (a new search only
    /// when a node has moved more than skin/2 since the last one); damping: ratio
    /// of critical of the normal damper (0: elastic contact); friction:
    /// Coulomb coefficients between groups (group = region index, or n_regions +
    /// tool index), n_groups x n_groups, row-major.
    Contact(const model::Model &model, double stiffness, double skin, double damping,
            std::vector<ContactTool> tools, std::vector<double> friction);

    /// Adds the contact forces of the current displacement u (and tool
    /// displacements) to f (2 per node) and returns the energy stored in the penalty
    /// and friction springs [J]. Forces on tools are in tool_force().
    double add_forces(const std::vector<double> &u, std::vector<double> &f, double dt);

    /// The two faces of a broken interface edge become contact surfaces for every
    /// other face: face A (nodes a0, a1) with outward normal (nx, ny), face B (b0,
    /// b1) with (-nx, -ny). Between themselves the law still acts (compressive
    /// penalty, residual friction) until release_interface_edge(handle).
    std::size_t add_broken_interface_edge(unsigned a0, unsigned a1, unsigned b0, unsigned b1,
                                          double nx, double ny);
    /// The paired faces no longer face each other: contact takes over between them.
    /// hand_over = false: no handover of their nodes (a restart rebuilding the
    /// surfaces of faces released long ago).
    void release_interface_edge(std::size_t handle, bool hand_over = true);

    void set_tool_displacement(std::size_t tool, double dx, double dy)
    {
      tool_displacement[tool] = {dx, dy};
    }
    const std::array<double, 2> &tool_force(std::size_t tool) const { return tool_forces[tool]; }
    std::size_t n_tools() const { return tools.size(); }
    const ContactTool &tool(std::size_t t) const { return tools[t]; }

    /// Energy dissipated by friction so far [J] (a per-rank model on several
    /// ranks: this rank's share; the solver sums them).
    double friction_work() const { return dissipated; }
    /// Mesh nodes that contact may push now (free-edge nodes).
    const std::vector<unsigned> &mesh_nodes() const { return fe_nodes; }
    double stiffness() const { return k; }
    /// This rank's statistics (the whole model's on one rank).
    const ContactStatistics &statistics() const { return stats; }
    /// The statistics of the whole model: this rank's summed (counts, forces) or
    /// maximised (penetrations, wall time) over the ranks. Collective.
    ContactStatistics statistics_over_ranks() const;
    /// True for a per-rank model on several ranks: every rank holds the free
    /// surfaces of its own cells and imports its neighbours' near its nodes at
    /// each search (doc/contact.md, "Contact on several ranks").
    bool distributed() const { return across_ranks; }
    /// True while contact cannot happen (one intact body, no released interface, no
    /// tool within reach): add_forces then returns at once, without a search.
    bool idle() const { return !needed; }

    /// Saves or loads what changes during a run (io/state_archive.h): the free
    /// surfaces (nodes and edges join as interfaces break), the pairs' history,
    /// the candidate list and where it was searched, the tools' state. On as many
    /// ranks, all of it as numbered here (bitwise). For another rank count, the
    /// pairs' history per model node, keyed (collective on a per-rank model:
    /// `ghosts_to_owners`, the solver's displacement exchange run backwards,
    /// brings a ghost's previous position to its owner): a remapped load, onto
    /// surfaces the solver has rebuilt (add_broken_interface_edge), searches
    /// afresh at the next evaluation and then puts each pair back by its nodes'
    /// keys (doc/design.md, "Checkpoints").
    void checkpoint(io::StateArchive &archive, const Exchange *ghosts_to_owners = nullptr);

  private:
    struct Edge
    {
      unsigned a, b;    ///< local nodes, a -> b
      double   outward; ///< +1 if (dy, -dx) of a -> b points out of its body
      int      group;
      int      cell;    ///< its cell, as a mesh triangle (-1: a tool's edge)
      double   reach;   ///< deepest penetration it pairs with: half its cell's height [m]
      int      partner; ///< the paired face of a broken, not yet released interface, or -1
      /// The local nodes of that paired face (-1: none, or not known here): a node
      /// of it is not this edge's contact until the release.
      int           partner_a, partner_b;
      unsigned char held;   ///< this rank's own (1), or a neighbour's imported at a search (0)
      unsigned char active; ///< searched: every own edge, the imported ones of the last search
    };
    unsigned add_mesh_node(unsigned fe_node, int group);
    void     add_edge(unsigned a, unsigned b, double outward, int group, int cell);
    void     update_positions(const std::vector<double> &u);
    void     extend_history();
    void     search();
    bool     tools_within_reach() const;
    // Across ranks (contact.cc, "Contact on several ranks").
    bool needed_over_ranks();
    bool search_needed_over_ranks(bool stale);
    void import_neighbours_surfaces(const std::vector<double> &u);
    void size_exchange_buffers();
    void refresh_imported_positions();
    void return_imported_forces();
    void sum_tool_forces_over_ranks();
    // A restart on another rank count (checkpoint, remapped).
    void save_keyed_history(io::StateArchive &archive, const Exchange *ghosts_to_owners);
    void load_keyed_history(io::StateArchive &archive);
    void restore_before_search();
    void restore_after_search();
    std::uint64_t model_key(unsigned local) const;

    const model::Model      &m;
    double                   k, skin, damping_ratio;
    std::vector<ContactTool> tools;
    std::vector<double>      mu; ///< n_groups x n_groups
    int                      n_groups;

    // Local nodes: mesh nodes on free edges, then tool vertices (appended in any
    // order). vertex_key identifies coincident nodes (one mesh vertex) and tool
    // vertices (n_vertices + tool vertex number).
    std::vector<int>          fe;       ///< mesh node, or -1 for a tool vertex
    std::vector<int>          tool_of;  ///< tool, or -1
    std::vector<double>       reference; ///< 2 per local node
    std::vector<unsigned>     vertex_key;
    std::vector<int>          node_group;
    std::vector<int>          local_of_fe; ///< mesh node -> local node or -1
    std::vector<int>          node_region; ///< mesh node -> region of (one of) its cells
    std::vector<int>          private_cell; ///< mesh node -> its cell if private to it, else -1
    std::vector<int>          node_cell;   ///< local node -> its cell if private to one, else -1
    std::vector<unsigned>     fe_nodes;
    std::vector<double>       x, x_previous, x_at_search; ///< 2 per local node
    std::vector<std::vector<unsigned>> node_edges;        ///< per local node
    std::vector<Edge>         edges;
    std::vector<std::array<double, 2>> tool_displacement, tool_forces;

    // Per local node: the edge it was last paired with (-1: none yet), whether it
    // is paired now, and the tangential force of its friction spring along that edge.
    std::vector<int>           last_edge;
    std::vector<double>        last_depth; ///< -g of that pair [m]
    /// Nodes of faces released from their law pair since the last evaluation, with
    /// the face (edge) they were paired with: they may enter contact as deep as the
    /// law held them (the handover), not only as deep as their step.
    std::vector<std::pair<unsigned, unsigned>> handed_over;
    std::vector<double>        handover_depth; ///< per node, this evaluation [m]
    std::vector<unsigned char> handover;       ///< its best pair is a handover
    std::vector<int>           handover_edge;  ///< the face it was paired with
    std::vector<unsigned char> in_contact;
    std::vector<double>        tangential;
    std::vector<int>           best_edge;
    std::vector<double>        best_gap, best_s;
    std::vector<int>           best_rank;
    std::vector<unsigned char> passed; ///< slid past the end of its last edge, this evaluation
    std::vector<double>        force; ///< 2 per local node, this evaluation

    std::vector<std::pair<unsigned, unsigned>> candidates; ///< (local node, edge)

    // Identities and ownership, per local node: a key that every rank gives the
    // same node (a mesh node's Model::node_key, a tool vertex's tool and index),
    // the rank that pairs it with edges (a mesh node's owner; a tool vertex:
    // rank 0), its mass (a tool vertex: 0). A local node is a mesh node of this
    // rank's model (fe >= 0), a tool vertex (tool_of >= 0), or an imported one
    // that only a neighbour's model holds (both -1): its positions arrive.
    std::vector<std::uint64_t> node_key;
    std::vector<int>           node_owner;
    std::vector<double>        node_mass;
    std::vector<unsigned char> pairs_here; ///< this rank pairs the node with edges

    // Across ranks.
    bool     across_ranks = false;
    int      rank = 0, n_ranks = 1;
    unsigned n_vertices = 0; ///< of the whole mesh: tool vertices' keys follow
    std::unordered_map<std::uint64_t, unsigned> local_of_key;      ///< local node by key
    std::unordered_map<std::uint64_t, unsigned> live_node_of_key; ///< owned and ghost model nodes
    std::map<std::pair<std::uint64_t, std::uint64_t>, unsigned> imported_edge; ///< by its nodes' keys
    /// Per neighbour this rank sends surfaces to: the local nodes whose positions
    /// go there each step (and whose forces come back); per neighbour it imports
    /// from: the local node of each node it sent, and whether this rank takes that
    /// node's positions from it (an imported node, from its first sender).
    std::vector<int>                        send_peers, receive_peers;
    std::vector<std::vector<unsigned>>      sent_nodes, received_nodes;
    std::vector<std::vector<unsigned char>> received_from_source;
    std::vector<std::vector<double>>        inbox, outbox; ///< per receive / send peer
    std::size_t most_active_over_ranks = 0; ///< the most pairs at one evaluation, all ranks
    unsigned add_imported_node(std::uint64_t key, int owner, unsigned vertex, int cell, int group,
                               const double reference[2], double mass);
    bool released_since_search = false; ///< a face pair released here since the last search
    bool edges_added_here      = false; ///< faces joined here (before contact was needed)

    /// A remapped checkpoint's pair history, per model node and per tool vertex
    /// (in local order), until the first evaluation has put it back.
    struct RestoredHistory
    {
      double        x_previous[2] = {0, 0};
      std::uint64_t last_a = 0, last_b = 0; ///< the paired edge's nodes' keys, a -> b
      double        last_depth = 0, tangential = 0;
      unsigned char known = 0, in_contact = 0, tool_edge = 0;
    };
    std::vector<RestoredHistory> restored_nodes, restored_tools;
    bool                         restore_pending = false;

    bool   searched = false, needed = false;
    std::size_t n_known = 0; ///< local nodes with a history (x_previous, pair)
    bool   several_bodies = false;
    double dissipated = 0;
    ContactStatistics stats;
  };
} // namespace cfm::dynamics
