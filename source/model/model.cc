// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/model/model.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace cfm::model
{
  const Model::Boundary &Model::boundary(const std::string &name) const
  {
    for (const auto &b : boundaries)
      if (b.name == name)
        return b;
    throw ModelError("no boundary named '" + name + "'");
  }

  namespace
  {
    // Morton (Z-order) key of a point in the unit square, 2 x 21 bits.
    std::uint64_t morton_key(const double x, const double y)
    {
      auto spread = [](std::uint64_t v) {
        v &= 0x1fffff;
        v = (v | v << 32) & 0x1f00000000ffffULL;
        v = (v | v << 16) & 0x1f0000ff0000ffULL;
        v = (v | v << 8) & 0x100f00f00f00f00fULL;
        v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
        v = (v | v << 2) & 0x1249249249249249ULL;
        return v;
      };
      const double s = double((1u << 21) - 1);
      return spread(std::uint64_t(x * s)) | (spread(std::uint64_t(y * s)) << 1);
    }

    void elasticity(const BulkMaterial &m, const bool plane_strain, double *c)
    {
      const double E = m.youngs_modulus, nu = m.poissons_ratio;
      if (plane_strain)
        {
          const double f = E / ((1 + nu) * (1 - 2 * nu)); // Eq 4-14
          c[0] = f * (1 - nu);
          c[1] = f * nu;
          c[2] = f * (1 - 2 * nu) / 2;
        }
      else
        {
          const double f = E / (1 - nu * nu); // Eq 4-12
          c[0] = f;
          c[1] = f * nu;
          c[2] = f * (1 - nu) / 2;
        }
    }
  } // namespace

  std::vector<unsigned> partition_weights(const mesh::Mesh &mesh, const ModelSpec &spec)
  {
    std::unordered_map<int, unsigned> weight_of_tag;
    for (const auto &r : spec.regions)
      if (const auto it = mesh.surface_tags.find(r.name); it != mesh.surface_tags.end())
        weight_of_tag[it->second] = r.type == RegionType::breakable ? 4 : 1;
    std::vector<unsigned> weights(mesh.triangles.size(), 1);
    for (std::size_t c = 0; c < weights.size(); ++c)
      if (const auto it = weight_of_tag.find(mesh.cell_region[c]); it != weight_of_tag.end())
        weights[c] = it->second;
    return weights;
  }

  namespace
  {
    /// How the triangles of the mesh build_model reads sit in the whole mesh: a
    /// rank's piece (its own first, then its ghost layer) or the whole mesh itself.
    struct Layout
    {
      const mesh::MeshSummary     &whole;
      const mesh::MeshPiece       *piece; ///< nullptr: the whole mesh
      std::size_t owned() const { return piece ? piece->owned : whole.cells; }
      unsigned triangle(const unsigned t) const { return piece ? piece->triangle_id[t] : t; }
      unsigned vertex(const unsigned v) const { return piece ? piece->vertex_id[v] : v; }
    };

    Model build(const mesh::Mesh &file_mesh, const ModelSpec &spec, const Layout &layout);
  } // namespace

  Model build_model(const mesh::Mesh &mesh, const ModelSpec &spec)
  {
    const auto whole = mesh::summarize(mesh);
    return build(mesh, spec, {whole, nullptr});
  }

  Model build_model(const mesh::MeshPiece &piece, const ModelSpec &spec)
  {
    return build(piece.mesh, spec, {piece.whole, &piece});
  }

  namespace
  {
  Model build(const mesh::Mesh &file_mesh, const ModelSpec &spec, const Layout &layout)
  {
    // The model is canonical: nothing in it depends on how the file numbers its
    // nodes, orders its elements or starts each triangle, so that the results are
    // bitwise the same for any numbering of one geometry (issue 8). Each triangle
    // starts at its vertex with the smallest (x, y) (counter-clockwise order
    // kept), cells follow the Morton curve of their centroids with ties broken by
    // the centroid itself, an interface edge's side A is its cell that comes
    // first, its edges in the order of their cells and of the edges in them.
    // A rank's part (issue 11) keeps the whole mesh's curve, side A and corners:
    // its owned cells come first, then its ghost cells, each in the curve's order.
    // What a part cannot see of the whole (the frame, the bodies, which regions
    // meet) comes with it: layout.whole.
    const mesh::MeshPiece *part    = layout.piece;
    const std::size_t      n_owned = layout.owned();
    if (part && (part->owned > file_mesh.triangles.size() ||
                 part->ghost_owner.size() != file_mesh.triangles.size() - part->owned ||
                 part->triangle_id.size() != file_mesh.triangles.size() ||
                 part->vertex_id.size() != file_mesh.vertices.size()))
      throw ModelError("mesh '" + file_mesh.source + "': an inconsistent piece of rank " +
                       std::to_string(part->rank));
    // The rank owning each triangle (a part's).
    std::vector<unsigned> triangle_owner;
    if (part)
      {
        triangle_owner.assign(n_owned, part->rank);
        triangle_owner.insert(triangle_owner.end(), part->ghost_owner.begin(), part->ghost_owner.end());
      }
    // The triangles, each started at its smallest vertex.
    mesh::Mesh mesh = file_mesh;
    auto       before = [&](const unsigned a, const unsigned b) {
      return mesh.vertices[a] < mesh.vertices[b]; // lexicographic (x, y)
    };
    for (auto &t : mesh.triangles)
      {
        int first = 0;
        for (int j = 1; j < 3; ++j)
          if (before(t[j], t[first]))
            first = j;
        std::rotate(t.begin(), t.begin() + first, t.end());
      }
    Model model;
    model.thickness    = spec.thickness;
    model.plane_strain = spec.plane_strain;
    model.regions      = spec.regions;

    // Region of each mesh triangle, by physical-surface name.
    std::unordered_map<int, int> region_of_tag;
    for (std::size_t r = 0; r < spec.regions.size(); ++r)
      {
        const auto it = mesh.surface_tags.find(spec.regions[r].name);
        if (it == mesh.surface_tags.end())
          {
            std::string known;
            for (const auto &[n, t] : mesh.surface_tags)
              known += (known.empty() ? "" : ", ") + n;
            throw ModelError("region '" + spec.regions[r].name +
                             "' is not a physical surface of mesh '" + mesh.source +
                             "' (it has: " + (known.empty() ? "none" : known) + ")");
          }
        region_of_tag[it->second] = int(r);
      }
    auto region_of = [&](const int tag) {
      const auto it = region_of_tag.find(tag);
      if (it == region_of_tag.end())
        throw ModelError("mesh '" + mesh.source + "': triangles of " + mesh.surface_name(tag) +
                         " belong to no region of the parameter file; add a 'subsection Region " +
                         mesh.surface_name(tag) + "'");
      return it->second;
    };
    // Regions are checked on the whole mesh (a part may not hold every region).
    for (const int tag : layout.whole.surface_tags_used)
      region_of(tag);
    const std::size_t n_triangles = mesh.triangles.size();
    std::vector<int>  triangle_region(n_triangles);
    for (std::size_t c = 0; c < n_triangles; ++c)
      triangle_region[c] = region_of(mesh.cell_region[c]);

    // Cell order: Morton curve of the centroids (neighbours near in memory), in
    // the whole mesh's bounding box.
    const double lo[2] = {layout.whole.box[0], layout.whole.box[1]};
    const double hi[2] = {layout.whole.box[2], layout.whole.box[3]};
    const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-300});
    struct Keyed
    {
      std::uint64_t key;
      double        x, y;
      unsigned      triangle;
      bool operator<(const Keyed &o) const
      {
        return key != o.key ? key < o.key : (x != o.x ? x < o.x : y < o.y);
      }
    };
    std::vector<Keyed> keyed(n_triangles);
    for (unsigned c = 0; c < n_triangles; ++c)
      {
        const auto &t = mesh.triangles[c];
        double      centroid[2];
        for (int d = 0; d < 2; ++d)
          centroid[d] = (mesh.vertices[t[0]][d] + mesh.vertices[t[1]][d] + mesh.vertices[t[2]][d]) / 3;
        keyed[c] = {morton_key((centroid[0] - lo[0]) / extent, (centroid[1] - lo[1]) / extent),
                    centroid[0], centroid[1], c};
      }
    const std::vector<Keyed> key_of_triangle = keyed;
    // (Two triangles of a valid mesh never share a centroid, so the order is total;
    // stable_sort keeps even a degenerate file deterministic.)
    std::stable_sort(keyed.begin(), keyed.begin() + std::ptrdiff_t(n_owned));
    std::stable_sort(keyed.begin() + std::ptrdiff_t(n_owned), keyed.end());
    if (spec.random_cell_order && !part)
      std::shuffle(keyed.begin(), keyed.end(), std::mt19937(12345));
    std::vector<unsigned> cell_of_triangle(n_triangles);
    std::vector<unsigned> cell_triangle(n_triangles); // local triangle of each cell
    model.n_cells = n_triangles;
    model.cell_mesh_index.resize(n_triangles);
    model.cell_curve_key.resize(n_triangles);
    for (unsigned c = 0; c < n_triangles; ++c)
      {
        model.cell_curve_key[c]             = keyed[c].key;
        cell_triangle[c]                    = keyed[c].triangle;
        cell_of_triangle[keyed[c].triangle] = c;
        model.cell_mesh_index[c] = layout.triangle(keyed[c].triangle);
      }
    // Side A of an interface: the cell that comes first in the model; in a part,
    // first along the whole mesh's curve (an owned cell is not always that).
    auto comes_first = [&](const unsigned triangle_a, const unsigned triangle_b) {
      return part ? key_of_triangle[triangle_a] < key_of_triangle[triangle_b] :
                    cell_of_triangle[triangle_a] < cell_of_triangle[triangle_b];
    };
    auto owner_of_cell = [&](const std::size_t c) {
      return part ? triangle_owner[cell_triangle[c]] : 0u;
    };
    const unsigned my_rank = part ? part->rank : 0;

    // Elastic regions joined without an interface share their nodes (one per mesh
    // vertex and group); an `Interface A-B` between two elastic regions puts them
    // in different groups, so that the vertices of their shared boundary get a node
    // on each side and the edges there interface points (a joint, a notch plane).
    const std::size_t n_regions = spec.regions.size();
    auto region_index = [&](const std::string &name) {
      for (std::size_t r = 0; r < n_regions; ++r)
        if (spec.regions[r].name == name)
          return int(r);
      return -1;
    };
    std::vector<std::vector<char>> has_interface(n_regions, std::vector<char>(n_regions, 0));
    for (const auto &m : spec.interface_materials)
      {
        const int ra = region_index(m.region_a), rb = region_index(m.region_b);
        if (ra >= 0 && rb >= 0)
          has_interface[ra][rb] = has_interface[rb][ra] = 1;
        // (An elastic region's own interface material is unused: it has no
        // interfaces inside; the scene reader warns.)
      }
    std::vector<int> group(n_regions);
    std::iota(group.begin(), group.end(), 0);
    std::function<int(int)> root = [&](const int r) {
      return group[r] == r ? r : group[r] = root(group[r]);
    };
    {
      // Regions that meet (share a mesh vertex) anywhere in the whole mesh: only
      // those join (two regions may meet outside a rank's part).
      std::vector<std::vector<char>> meet(n_regions, std::vector<char>(n_regions, 0));
      for (const auto &[ta, tb] : layout.whole.touching)
        {
          const int a = region_of(ta), b = region_of(tb);
          meet[a][b] = meet[b][a] = 1;
        }
      for (std::size_t a = 0; a < n_regions; ++a)
        for (std::size_t b = a + 1; b < n_regions; ++b)
          if (spec.regions[a].type == RegionType::elastic &&
              spec.regions[b].type == RegionType::elastic && meet[a][b] && !has_interface[a][b])
            group[root(int(a))] = root(int(b));
      for (std::size_t a = 0; a < n_regions; ++a)
        for (std::size_t b = a + 1; b < n_regions; ++b)
          if (has_interface[a][b] && spec.regions[a].type == RegionType::elastic &&
              spec.regions[b].type == RegionType::elastic && root(int(a)) == root(int(b)))
            throw ModelError("interface material '" + spec.regions[a].name + "-" +
                             spec.regions[b].name + "': the two elastic regions are also "
                             "joined through other elastic regions without an interface, so "
                             "their boundary cannot be split; declare interfaces with those "
                             "regions too");
    }

    // Nodes in cell order: breakable cells own their three nodes; elastic cells
    // share one node per mesh vertex and group.
    model.cell_nodes.resize(3 * n_triangles);
    model.cell_region.resize(n_triangles);
    std::unordered_map<std::uint64_t, unsigned> elastic_node;
    std::vector<std::uint64_t>                  node_key;
    constexpr std::uint64_t                     elastic_bit = std::uint64_t(1) << 63;
    auto global_triangle = [&](const unsigned tri) { return layout.triangle(tri); };
    for (unsigned c = 0; c < n_triangles; ++c)
      {
        const unsigned tri = cell_triangle[c];
        const int      r   = triangle_region[tri];
        model.cell_region[c] = r;
        for (int j = 0; j < 3; ++j)
          {
            const unsigned v = mesh.triangles[tri][j];
            unsigned       node;
            if (spec.regions[r].type == RegionType::breakable)
              {
                node = model.n_nodes++;
                node_key.push_back(3 * std::uint64_t(global_triangle(tri)) + std::uint64_t(j));
              }
            else
              {
                const auto key  = (std::uint64_t(layout.vertex(v)) << 16) | std::uint64_t(root(r));
                const auto [it, inserted] = elastic_node.emplace(key, model.n_nodes);
                if (inserted)
                  {
                    ++model.n_nodes;
                    node_key.push_back(elastic_bit | key);
                  }
                node = it->second;
              }
            model.cell_nodes[3 * c + j] = node;
          }
      }
    model.cell_private_nodes.resize(n_triangles);
    for (unsigned c = 0; c < n_triangles; ++c)
      model.cell_private_nodes[c] =
        spec.regions[model.cell_region[c]].type == RegionType::breakable ? 1 : 0;

    // In a part: who owns each node, and which this rank needs. A breakable node
    // is its cell's; an elastic node is the owner's of the first of its cells along
    // the curve. That rule is decided right wherever the rank owns a cell at the
    // vertex, since the ghost layer then holds every cell there; so are the nodes
    // this rank reads: those at the vertices of its cells (its cells' and the
    // interface points' on their edges). The others only complete ghost cells.
    // Numbering: owned nodes first, then the ghost nodes, then those, each group in
    // cell order (a whole model: unchanged).
    std::vector<char> at_owned_vertex; // (a part's)
    if (part)
      {
        std::vector<unsigned> owner(model.n_nodes, 0);
        std::vector<unsigned> first_cell(model.n_nodes, unsigned(-1));
        at_owned_vertex.assign(mesh.vertices.size(), 0);
        for (unsigned c = 0; c < n_owned; ++c)
          for (const unsigned v : mesh.triangles[cell_triangle[c]])
            at_owned_vertex[v] = 1;
        for (unsigned c = 0; c < n_triangles; ++c)
          for (int j = 0; j < 3; ++j)
            {
              const unsigned n = model.cell_nodes[3 * c + j];
              if (first_cell[n] == unsigned(-1) ||
                  key_of_triangle[cell_triangle[c]] < key_of_triangle[cell_triangle[first_cell[n]]])
                first_cell[n] = c, owner[n] = owner_of_cell(c);
            }
        std::vector<int> node_class(model.n_nodes); // 0 owned, 1 ghost, 2 neither
        for (unsigned c = 0; c < n_triangles; ++c)
          for (int j = 0; j < 3; ++j)
            {
              const unsigned n = model.cell_nodes[3 * c + j];
              node_class[n] = owner[n] == my_rank ? 0 :
                         at_owned_vertex[mesh.triangles[cell_triangle[c]][j]] ? 1 : 2;
            }
        std::vector<unsigned> new_number(model.n_nodes);
        std::size_t           counts[3] = {0, 0, 0};
        for (std::size_t n = 0; n < model.n_nodes; ++n)
          ++counts[node_class[n]];
        std::size_t next[3] = {0, counts[0], counts[0] + counts[1]};
        for (std::size_t n = 0; n < model.n_nodes; ++n)
          new_number[n] = unsigned(next[node_class[n]]++);
        for (auto &n : model.cell_nodes)
          n = new_number[n];
        for (auto &[key, n] : elastic_node)
          n = new_number[n];
        model.node_key.resize(model.n_nodes);
        model.node_owner.resize(model.n_nodes);
        for (std::size_t n = 0; n < model.n_nodes; ++n)
          {
            model.node_key[new_number[n]]   = node_key[n];
            model.node_owner[new_number[n]] = owner[n];
          }
        model.partitioned = true;
        model.rank        = my_rank;
        model.owned_nodes = counts[0];
        model.ghost_nodes = counts[1];
      }
    else
      {
        model.owned_nodes = model.n_nodes;
        model.node_key    = std::move(node_key); // (numbered in cell order: no renumbering)
      }
    model.owned_cells = n_owned;
    model.total_cells = part ? 0 : n_triangles;
    for (const auto &[key, node] : elastic_node)
      model.shared_nodes.push_back(node);
    std::sort(model.shared_nodes.begin(), model.shared_nodes.end());
    model.reference_position.resize(2 * model.n_nodes);
    model.node_vertex.resize(model.n_nodes);
    model.mass.assign(model.n_nodes, 0.0);
    model.cell_gradients.resize(6 * n_triangles);
    model.cell_volume.resize(n_triangles);
    model.cell_elasticity.resize(3 * n_triangles);
    for (unsigned c = 0; c < n_triangles; ++c)
      {
        const auto &t = mesh.triangles[cell_triangle[c]];
        double      x[3], y[3];
        for (int j = 0; j < 3; ++j)
          {
            const unsigned node = model.cell_nodes[3 * c + j];
            x[j] = mesh.vertices[t[j]][0];
            y[j] = mesh.vertices[t[j]][1];
            model.reference_position[2 * node]     = x[j];
            model.reference_position[2 * node + 1] = y[j];
            model.node_vertex[node]                = layout.vertex(t[j]);
          }
        const double two_area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
        double      *g        = &model.cell_gradients[6 * c];
        for (int j = 0; j < 3; ++j)
          {
            const int k = (j + 1) % 3, l = (j + 2) % 3;
            g[j]     = (y[k] - y[l]) / two_area; // dN_j/dx
            g[3 + j] = (x[l] - x[k]) / two_area; // dN_j/dy
          }
        const auto &material   = spec.regions[model.cell_region[c]].material;
        model.cell_volume[c] = 0.5 * two_area * spec.thickness;
        elasticity(material, spec.plane_strain, &model.cell_elasticity[3 * c]);
        for (int j = 0; j < 3; ++j)
          model.mass[model.cell_nodes[3 * c + j]] +=
            spec.mass_scaling * material.density * model.cell_volume[c] / 3;
      }
    model.mass_scaling = spec.mass_scaling;

    model.inverse_mass.resize(model.n_nodes);
    for (std::size_t n = 0; n < model.n_nodes; ++n)
      model.inverse_mass[n] = 1.0 / model.mass[n];

    // Interface materials by unordered region pair.
    auto pair_key = [](int a, int b) { return std::min(a, b) * 65536 + std::max(a, b); };
    std::unordered_map<int, unsigned> law_of_pair;
    for (const auto &m : spec.interface_materials)
      {
        int ra = -1, rb = -1;
        for (std::size_t r = 0; r < spec.regions.size(); ++r)
          {
            if (spec.regions[r].name == m.region_a)
              ra = int(r);
            if (spec.regions[r].name == m.region_b)
              rb = int(r);
          }
        if (ra < 0 || rb < 0)
          throw ModelError("interface material '" + m.region_a + "-" + m.region_b +
                           "' names a region that is not declared");
        if (!m.law)
          throw ModelError("interface material '" + m.region_a + "-" + m.region_b +
                           "' has no law");
        law_of_pair[pair_key(ra, rb)] = model.laws.size();
        model.laws.push_back(m.law);
        model.law_names.push_back(m.region_a + "-" + m.region_b);
      }

    // Every pair of regions that meets along an edge anywhere in the whole mesh has
    // its interface material (unless both are one continuous elastic body): said
    // alike on every rank, whichever holds such an edge.
    for (const auto &[ta, tb] : layout.whole.adjoining)
      {
        const int ra = region_of(ta), rb = region_of(tb);
        if (spec.regions[ra].type == RegionType::elastic &&
            spec.regions[rb].type == RegionType::elastic && root(ra) == root(rb))
          continue;
        if (!law_of_pair.count(pair_key(ra, rb)))
          throw ModelError("regions '" + spec.regions[ra].name + "' and '" +
                           spec.regions[rb].name + "' meet along interfaces but the parameter "
                           "file has no 'subsection Interface " + spec.regions[ra].name + "-" +
                           spec.regions[rb].name + "'");
      }

    // Pre-cracked curves: mesh edges on them.
    std::unordered_set<std::uint64_t> precracked;
    auto edge_key = [](unsigned a, unsigned b) {
      return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
    };
    for (const auto &name : spec.precracked_curves)
      {
        const auto it = mesh.curve_tags.find(name);
        if (it == mesh.curve_tags.end())
          throw ModelError("pre-cracked curve '" + name + "' is not a physical curve of mesh '" +
                           mesh.source + "'");
        for (const auto &e : mesh.boundary_edges)
          if (e.physical_tag == it->second)
            precracked.insert(edge_key(e.vertex[0], e.vertex[1]));
      }

    // Interface points: both vertices of every edge with a breakable cell on a side.
    auto all_edges = mesh::edges(mesh);
    // Side A of an inner edge is the cell that comes first in the model.
    for (auto &edge : all_edges)
      if (edge.cell[1] != mesh::invalid && comes_first(edge.cell[1], edge.cell[0]))
        {
          std::swap(edge.cell[0], edge.cell[1]);
          std::swap(edge.local_edge[0], edge.local_edge[1]);
        }
    // (first cell, its local edge, edge): the local edge orders a cell's edges.
    std::vector<std::tuple<unsigned, unsigned, std::size_t>> ordered_edges;
    for (std::size_t e = 0; e < all_edges.size(); ++e)
      {
        const auto &edge = all_edges[e];
        if (edge.cell[1] == mesh::invalid)
          continue;
        const int r0 = triangle_region[edge.cell[0]], r1 = triangle_region[edge.cell[1]];
        if (spec.regions[r0].type == RegionType::elastic &&
            spec.regions[r1].type == RegionType::elastic && root(r0) == root(r1))
          continue; // one continuous body
        ordered_edges.emplace_back(cell_of_triangle[edge.cell[0]], edge.local_edge[0], e);
      }
    std::sort(ordered_edges.begin(), ordered_edges.end());
    model.cell_point_begin.assign(n_triangles + 1, 0);
    // Each point's place in the whole model's order (its first cell along the
    // curve, then the end of the edge in it): a part gathers a node's points in
    // that order, so that a node sums its forces as on one rank.
    std::vector<std::pair<Keyed, unsigned>> point_order;
    for (const auto &[first, local, e] : ordered_edges)
      {
        const auto    &edge = all_edges[e];
        const unsigned ca = cell_of_triangle[edge.cell[0]], cb = cell_of_triangle[edge.cell[1]];
        const int      ra = model.cell_region[ca], rb = model.cell_region[cb];
        const auto     law = law_of_pair.find(pair_key(ra, rb));
        if (law == law_of_pair.end())
          throw ModelError("regions '" + spec.regions[ra].name + "' and '" +
                           spec.regions[rb].name + "' meet along interfaces but the parameter "
                           "file has no 'subsection Interface " + spec.regions[ra].name + "-" +
                           spec.regions[rb].name + "'");
        // The edge runs v0 -> v1 counter-clockwise in cell A: its outward normal
        // (dy, -dx)/L points from A to B.
        const unsigned j  = edge.local_edge[0];
        const unsigned v0 = mesh.triangles[edge.cell[0]][j];
        const unsigned v1 = mesh.triangles[edge.cell[0]][(j + 1) % 3];
        auto node_at = [&](unsigned cell, unsigned vertex) {
          const auto &t = mesh.triangles[cell_triangle[cell]];
          for (int k = 0; k < 3; ++k)
            if (t[k] == vertex)
              return model.cell_nodes[3 * cell + k];
          throw ModelError("internal: vertex not in cell");
        };
        // A part keeps the edges of its owned cells, the ones it computes when
        // side A is its own, and those whose forces its owned nodes gather.
        const unsigned nodes[4] = {node_at(ca, v0), node_at(cb, v0), node_at(ca, v1), node_at(cb, v1)};
        const bool     owned    = owner_of_cell(ca) == my_rank;
        if (!owned && std::none_of(nodes, nodes + 4, [&](unsigned n) { return n < model.owned_nodes; }))
          continue;
        model.cell_point_begin[first + 1] += 2;
        if (owned)
          model.owned_points += 2;
        const double   dx = mesh.vertices[v1][0] - mesh.vertices[v0][0];
        const double   dy = mesh.vertices[v1][1] - mesh.vertices[v0][1];
        const double   L  = std::hypot(dx, dy);
        const bool broken = precracked.count(edge_key(v0, v1)) > 0;
        for (int k = 0; k < 2; ++k)
          {
            point_order.push_back({key_of_triangle[edge.cell[0]], 2 * j + unsigned(k)});
            model.point_key.push_back(6 * std::uint64_t(global_triangle(cell_triangle[ca])) +
                                      2 * j + std::uint64_t(k));
            if (part)
              model.point_owner.push_back(owner_of_cell(ca));
            model.point_nodes.push_back(nodes[2 * k]);
            model.point_nodes.push_back(nodes[2 * k + 1]);
            model.point_normal.push_back(dy / L);
            model.point_normal.push_back(-dx / L);
            model.point_area.push_back(0.5 * L * spec.thickness);
            model.point_law.push_back(law->second);
            model.initially_broken.push_back(broken ? 1 : 0);
          }
      }
    model.n_interface_points = model.point_area.size();
    if (!part)
      model.owned_points = model.total_points = model.n_interface_points;
    std::partial_sum(model.cell_point_begin.begin(), model.cell_point_begin.end(),
                     model.cell_point_begin.begin());

    // node -> points (CSR), for the gather in the node pass.
    model.node_point_offset.assign(model.n_nodes + 1, 0);
    for (std::size_t p = 0; p < model.n_interface_points; ++p)
      for (int side = 0; side < 2; ++side)
        ++model.node_point_offset[model.point_nodes[2 * p + side] + 1];
    std::partial_sum(model.node_point_offset.begin(), model.node_point_offset.end(),
                     model.node_point_offset.begin());
    model.node_point_signed.resize(model.node_point_offset.back());
    std::vector<unsigned> fill(model.node_point_offset.begin(), model.node_point_offset.end() - 1);
    for (std::size_t p = 0; p < model.n_interface_points; ++p)
      for (int side = 0; side < 2; ++side)
        model.node_point_signed[fill[model.point_nodes[2 * p + side]]++] =
          (side == 0 ? -1 : 1) * int(p + 1);
    if (part)
      for (std::size_t n = 0; n < model.n_nodes; ++n)
        std::sort(model.node_point_signed.begin() + model.node_point_offset[n],
                  model.node_point_signed.begin() + model.node_point_offset[n + 1],
                  [&](const int a, const int b) {
                    const auto &pa = point_order[std::size_t(std::abs(a) - 1)];
                    const auto &pb = point_order[std::size_t(std::abs(b) - 1)];
                    return pa.first < pb.first || (!(pb.first < pa.first) && pa.second < pb.second);
                  });

    // Named boundaries: the nodes of the cells that own each boundary edge.
    const std::size_t read_nodes = part ? model.owned_nodes + model.ghost_nodes : model.n_nodes;
    std::unordered_map<std::uint64_t, std::size_t> edge_index;
    for (std::size_t e = 0; e < all_edges.size(); ++e)
      edge_index[edge_key(all_edges[e].vertex[0], all_edges[e].vertex[1])] = e;
    if (layout.whole.stray_curve != 0)
      throw ModelError("mesh '" + mesh.source + "': a line of physical curve '" +
                       mesh.curve_name(layout.whole.stray_curve) + "' is not an edge of any triangle");
    for (const auto &[name, tag] : mesh.curve_tags)
      {
        Model::Boundary b;
        b.name = name;
        std::unordered_set<unsigned> nodes;
        for (const auto &be : mesh.boundary_edges)
          {
            if (be.physical_tag != tag)
              continue;
            const auto it = edge_index.find(edge_key(be.vertex[0], be.vertex[1]));
            if (it == edge_index.end()) // (a part's line whose triangles are elsewhere)
              continue;
            const auto &edge = all_edges[it->second];
            for (int side = 0; side < 2; ++side)
              {
                if (edge.cell[side] == mesh::invalid)
                  continue;
                const unsigned cell = cell_of_triangle[edge.cell[side]];
                const auto    &t    = mesh.triangles[edge.cell[side]];
                unsigned       en[2];
                for (int q = 0; q < 2; ++q)
                  for (int k = 0; k < 3; ++k)
                    if (t[k] == be.vertex[q])
                      en[q] = model.cell_nodes[3 * cell + k];
                // (A part's edge with a node it never reads lies on its ghost
                // layer's far side, where the local mesh ends but the body does not.)
                if (en[0] >= read_nodes || en[1] >= read_nodes)
                  continue;
                // Tractions only on the outer boundary; in a part, on its own cells'
                // edges (their loads on a neighbour's elastic node go to its owner,
                // as the cells' forces do).
                if (edge.cell[1] == mesh::invalid && cell < n_owned)
                  {
                    b.edge_nodes.push_back(en[0]);
                    b.edge_nodes.push_back(en[1]);
                  }
                nodes.insert(en[0]);
                nodes.insert(en[1]);
              }
          }
        b.nodes.assign(nodes.begin(), nodes.end());
        std::sort(b.nodes.begin(), b.nodes.end());
        // Outer edges by their nodes, each from its smaller node: the file's order
        // and orientation of the line elements do not matter.
        std::vector<std::array<unsigned, 2>> outer;
        for (std::size_t k = 0; k + 1 < b.edge_nodes.size(); k += 2)
          outer.push_back({std::min(b.edge_nodes[k], b.edge_nodes[k + 1]),
                           std::max(b.edge_nodes[k], b.edge_nodes[k + 1])});
        std::sort(outer.begin(), outer.end());
        b.edge_nodes.clear();
        for (const auto &e : outer)
          b.edge_nodes.insert(b.edge_nodes.end(), e.begin(), e.end());
        model.boundaries.push_back(std::move(b));
      }
    // Bodies of the whole mesh, so that every rank's part knows whether separate
    // bodies can meet.
    model.bodies = layout.whole.bodies;
    return model;
  }
  } // namespace

  void cell_stiffness(const Model &model, const std::size_t c, double K[6][6])
  {
    // B rows (dN/dx, 0), (0, dN/dy), (dN/dy, dN/dx); C = [C11 C12 0; C12 C11 0; 0 0 C33].
    const double *g = &model.cell_gradients[6 * c];
    const double *C = &model.cell_elasticity[3 * c];
    const double  V = model.cell_volume[c];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        {
          const double gix = g[i], giy = g[3 + i], gjx = g[j], gjy = g[3 + j];
          K[2 * i][2 * j]         = V * (C[0] * gix * gjx + C[2] * giy * gjy);
          K[2 * i + 1][2 * j + 1] = V * (C[0] * giy * gjy + C[2] * gix * gjx);
          K[2 * i][2 * j + 1]     = V * (C[1] * gix * gjy + C[2] * giy * gjx);
          K[2 * i + 1][2 * j]     = V * (C[1] * giy * gjx + C[2] * gix * gjy);
        }
  }

  namespace
  {
    /// Gershgorin row sums sum_q |K_rq| of the bulk stiffness, per dof.
    std::vector<double> bulk_row_sums(const Model &model)
    {
      std::vector<double> row_sum(2 * model.n_nodes, 0.0);
      double              K[6][6];
      for (std::size_t c = 0; c < model.n_cells; ++c)
        {
          cell_stiffness(model, c, K);
          for (int r = 0; r < 6; ++r)
            {
              double sum = 0;
              for (int q = 0; q < 6; ++q)
                sum += std::abs(K[r][q]);
              row_sum[2 * model.cell_nodes[3 * c + r / 2] + r % 2] += sum;
            }
        }
      return row_sum;
    }
  } // namespace

  double stable_time_step(const Model &model)
  {
    std::vector<double> row_sum = bulk_row_sums(model);
    for (std::size_t p = 0; p < model.n_interface_points; ++p)
      {
        // [K -K; -K K] with K = k_max a I: each row sums to 2 k_max a.
        const double k = model.laws[model.point_law[p]]->max_stiffness() * model.point_area[p];
        for (int side = 0; side < 2; ++side)
          for (int d = 0; d < 2; ++d)
            row_sum[2 * model.point_nodes[2 * p + side] + d] += 2 * k;
      }
    // (A part: over its owned nodes, whose rows are complete; the ranks' minimum
    // step is the whole model's.)
    double lambda_max = 0;
    for (std::size_t n = 0; n < model.owned_nodes; ++n)
      for (int d = 0; d < 2; ++d)
        lambda_max = std::max(lambda_max, row_sum[2 * n + d] / model.mass[n]);
    return 2.0 / std::sqrt(lambda_max);
  }

  std::vector<laws::RateCheckNode> rate_check_nodes(const Model &model)
  {
    const std::vector<double> row = bulk_row_sums(model);
    std::vector<double>       area(model.n_nodes, 0.0);
    std::vector<double>       bulk(model.n_nodes); // the stiffer direction's row
    for (std::size_t n = 0; n < model.n_nodes; ++n)
      bulk[n] = std::max(row[2 * n], row[2 * n + 1]);
    for (std::size_t p = 0; p < model.n_interface_points; ++p)
      for (int side = 0; side < 2; ++side)
        area[model.point_nodes[2 * p + side]] += model.point_area[p];
    std::vector<laws::RateCheckNode> nodes(model.laws.size(), laws::RateCheckNode{0, 0});
    for (std::size_t p = 0; p < model.n_interface_points; ++p)
      for (int side = 0; side < 2; ++side)
        {
          const auto n  = model.point_nodes[2 * p + side];
          if (n >= model.owned_nodes) // (a part's ghost: its mass and area are partial)
            continue;
          const double mu = model.mass[n] / area[n];
          auto &best      = nodes[model.point_law[p]];
          if (best.mass_per_area == 0 || mu < best.mass_per_area)
            best = {mu, bulk[n] / area[n]};
        }
    return nodes;
  }
} // namespace cfm::model
