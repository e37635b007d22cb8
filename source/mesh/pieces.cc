// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// A mesh cut into the ranks' pieces (include/cfm/mesh/mesh.h): what a part must
// know of the whole (summarize), and the piece of a part (cut_piece).
#include <cfm/mesh/mesh.h>

#include <algorithm>
#include <numeric>
#include <set>

namespace cfm::mesh
{
  MeshSummary summarize(const Mesh &mesh)
  {
    MeshSummary s;
    s.cells    = mesh.triangles.size();
    s.vertices = mesh.vertices.size();
    // The frame of the cell order: every vertex of the file (a tool's curve too),
    // as the whole model has always used.
    s.box = {1e300, 1e300, -1e300, -1e300};
    for (const auto &v : mesh.vertices)
      for (int d = 0; d < 2; ++d)
        s.box[d] = std::min(s.box[d], v[d]), s.box[2 + d] = std::max(s.box[2 + d], v[d]);

    // vertex -> triangles (CSR): cheaper than an edge map on a whole mesh.
    const std::size_t     n_vertices = mesh.vertices.size();
    std::vector<std::size_t> offset(n_vertices + 1, 0);
    for (const auto &t : mesh.triangles)
      for (const unsigned v : t)
        ++offset[v + 1];
    std::partial_sum(offset.begin(), offset.end(), offset.begin());
    std::vector<unsigned> at(offset.back());
    {
      std::vector<std::size_t> fill(offset.begin(), offset.end() - 1);
      for (unsigned c = 0; c < mesh.triangles.size(); ++c)
        for (const unsigned v : mesh.triangles[c])
          at[fill[v]++] = c;
    }
    auto has_vertex = [&](const unsigned c, const unsigned v) {
      const auto &t = mesh.triangles[c];
      return t[0] == v || t[1] == v || t[2] == v;
    };

    std::set<int>                used(mesh.cell_region.begin(), mesh.cell_region.end());
    std::set<std::array<int, 2>> touching, adjoining;
    std::vector<int>             tags_here;
    for (unsigned v = 0; v < n_vertices; ++v)
      {
        tags_here.clear();
        for (std::size_t k = offset[v]; k < offset[v + 1]; ++k)
          tags_here.push_back(mesh.cell_region[at[k]]);
        std::sort(tags_here.begin(), tags_here.end());
        tags_here.erase(std::unique(tags_here.begin(), tags_here.end()), tags_here.end());
        for (std::size_t a = 0; a < tags_here.size(); ++a)
          for (std::size_t b = a + 1; b < tags_here.size(); ++b)
            touching.insert({tags_here[a], tags_here[b]});
      }
    // Edges: each from the triangle that has it, the other triangle at both ends.
    for (unsigned c = 0; c < mesh.triangles.size(); ++c)
      for (int j = 0; j < 3; ++j)
        {
          const unsigned a = mesh.triangles[c][j], b = mesh.triangles[c][(j + 1) % 3];
          for (std::size_t k = offset[a]; k < offset[a + 1]; ++k)
            if (const unsigned d = at[k]; d > c && has_vertex(d, b))
              adjoining.insert({std::min(mesh.cell_region[c], mesh.cell_region[d]),
                                std::max(mesh.cell_region[c], mesh.cell_region[d])});
        }
    s.surface_tags_used.assign(used.begin(), used.end());
    s.touching.assign(touching.begin(), touching.end());
    s.adjoining.assign(adjoining.begin(), adjoining.end());

    // A physical-curve line that is no triangle's edge (the first curve by name).
    std::set<int> stray;
    for (const auto &e : mesh.boundary_edges)
      {
        bool found = false;
        for (std::size_t k = offset[e.vertex[0]]; k < offset[e.vertex[0] + 1] && !found; ++k)
          found = has_vertex(at[k], e.vertex[1]);
        if (!found)
          stray.insert(e.physical_tag);
      }
    for (const auto &[name, tag] : mesh.curve_tags)
      if (stray.count(tag))
        {
          s.stray_curve = tag;
          break;
        }

    // Bodies: cells joined through shared vertices (union-find over the vertices).
    std::vector<unsigned> parent(n_vertices);
    std::iota(parent.begin(), parent.end(), 0u);
    auto root = [&](unsigned i) {
      while (parent[i] != i)
        i = parent[i] = parent[parent[i]];
      return i;
    };
    for (const auto &t : mesh.triangles)
      for (int j = 1; j < 3; ++j)
        parent[root(t[j])] = root(t[0]);
    for (unsigned v = 0; v < n_vertices; ++v)
      s.bodies += offset[v + 1] > offset[v] && root(v) == v;
    return s;
  }

  MeshPiece cut_piece(const Mesh &whole, const MeshSummary &summary,
                      const std::vector<unsigned> &owned, const std::vector<unsigned> &ghost,
                      const std::vector<unsigned> &ghost_owner, const unsigned rank)
  {
    if (ghost_owner.size() != ghost.size())
      throw MeshError("cut_piece: " + std::to_string(ghost_owner.size()) + " owners for " +
                      std::to_string(ghost.size()) + " ghost triangles");
    MeshPiece p;
    p.rank        = rank;
    p.owned       = owned.size();
    p.ghost_owner = ghost_owner;
    p.whole       = summary;
    p.triangle_id = owned;
    p.triangle_id.insert(p.triangle_id.end(), ghost.begin(), ghost.end());
    for (const unsigned t : p.triangle_id)
      if (t >= whole.triangles.size())
        throw MeshError("mesh '" + whole.source + "': a part names triangle " + std::to_string(t) +
                        " of " + std::to_string(whole.triangles.size()));
    for (const unsigned t : p.triangle_id)
      for (const unsigned v : whole.triangles[t])
        p.vertex_id.push_back(v);
    std::sort(p.vertex_id.begin(), p.vertex_id.end());
    p.vertex_id.erase(std::unique(p.vertex_id.begin(), p.vertex_id.end()), p.vertex_id.end());
    auto local = [&](const unsigned v) {
      const auto it = std::lower_bound(p.vertex_id.begin(), p.vertex_id.end(), v);
      return it != p.vertex_id.end() && *it == v ? unsigned(it - p.vertex_id.begin()) : invalid;
    };
    Mesh &m = p.mesh;
    m.vertices.reserve(p.vertex_id.size());
    for (const unsigned v : p.vertex_id)
      m.vertices.push_back(whole.vertices[v]);
    m.triangles.reserve(p.triangle_id.size());
    m.cell_region.reserve(p.triangle_id.size());
    for (const unsigned t : p.triangle_id)
      {
        const auto &g = whole.triangles[t];
        m.triangles.push_back({local(g[0]), local(g[1]), local(g[2])});
        m.cell_region.push_back(whole.cell_region[t]);
      }
    for (const auto &e : whole.boundary_edges)
      {
        const unsigned a = local(e.vertex[0]);
        if (a == invalid)
          continue;
        if (const unsigned b = local(e.vertex[1]); b != invalid)
          m.boundary_edges.push_back({{a, b}, e.physical_tag});
      }
    m.surface_tags = whole.surface_tags;
    m.curve_tags   = whole.curve_tags;
    m.source       = whole.source;
    return p;
  }
} // namespace cfm::mesh
