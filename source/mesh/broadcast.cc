// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// A mesh read on rank 0 and sent to the other ranks (issue 11 item 1: read on
// one rank): the whole of it (a replicated model), or each rank its piece (a
// per-rank model); the arrays as they are, the names as one string each.
#include <cfm/mesh/mesh.h>

#include <mpi.h>

#include <cstdint>

namespace cfm::mesh
{
  namespace
  {
    template <typename T>
    void send_vector(std::vector<T> &x, const MPI_Comm comm, const bool root)
    {
      std::uint64_t n = x.size();
      MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm);
      if (!root)
        x.resize(n);
      // Plain arrays of numbers: bytes, in pieces below MPI's int count.
      auto             *bytes = reinterpret_cast<char *>(x.data());
      const std::size_t total = n * sizeof(T);
      constexpr std::size_t piece = std::size_t(1) << 30;
      for (std::size_t at = 0; at < total; at += piece)
        MPI_Bcast(bytes + at, int(std::min(piece, total - at)), MPI_CHAR, 0, comm);
    }

    // Point to point, rank 0 <-> one rank: plain arrays as bytes, in pieces below
    // MPI's int count.
    constexpr int piece_tag = 4711;
    template <typename T>
    void send_to(const int rank, const std::vector<T> &x, const MPI_Comm comm)
    {
      const std::uint64_t n = x.size();
      MPI_Send(&n, 1, MPI_UINT64_T, rank, piece_tag, comm);
      const auto           *bytes = reinterpret_cast<const char *>(x.data());
      const std::size_t     total = n * sizeof(T);
      constexpr std::size_t piece = std::size_t(1) << 30;
      for (std::size_t at = 0; at < total; at += piece)
        MPI_Send(bytes + at, int(std::min(piece, total - at)), MPI_CHAR, rank, piece_tag, comm);
    }

    template <typename T>
    void receive_from(const int rank, std::vector<T> &x, const MPI_Comm comm)
    {
      std::uint64_t n = 0;
      MPI_Recv(&n, 1, MPI_UINT64_T, rank, piece_tag, comm, MPI_STATUS_IGNORE);
      x.resize(n);
      auto                 *bytes = reinterpret_cast<char *>(x.data());
      const std::size_t     total = n * sizeof(T);
      constexpr std::size_t piece = std::size_t(1) << 30;
      for (std::size_t at = 0; at < total; at += piece)
        MPI_Recv(bytes + at, int(std::min(piece, total - at)), MPI_CHAR, rank, piece_tag, comm,
                 MPI_STATUS_IGNORE);
    }

    void send_text(std::string &s, const MPI_Comm comm, const bool root)
    {
      std::vector<char> chars(s.begin(), s.end());
      send_vector(chars, comm, root);
      if (!root)
        s.assign(chars.begin(), chars.end());
    }

    void send_tags(std::map<std::string, int> &tags, const MPI_Comm comm, const bool root)
    {
      std::vector<int> values;
      std::string      names;
      for (const auto &[name, tag] : tags)
        names += name + '\n', values.push_back(tag);
      send_text(names, comm, root);
      send_vector(values, comm, root);
      if (root)
        return;
      tags.clear();
      std::size_t at = 0;
      for (const int tag : values)
        {
          const auto end = names.find('\n', at);
          tags.emplace(names.substr(at, end - at), tag);
          at = end + 1;
        }
    }
  } // namespace

  Mesh read_gmsh_root_only(const std::string &filename, const double length_unit,
                           const void *communicator)
  {
    const MPI_Comm comm = *static_cast<const MPI_Comm *>(communicator);
    int            rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    if (ranks == 1)
      return read_gmsh(filename, length_unit);
    const bool  root = rank == 0;
    Mesh        mesh;
    std::string failure;
    if (root)
      try
        {
          mesh = read_gmsh(filename, length_unit);
        }
      catch (const std::exception &e)
        {
          failure = e.what();
        }
    send_text(failure, comm, root);
    if (!failure.empty())
      throw MeshError(failure);
    return mesh;
  }

  Mesh read_gmsh_on_root(const std::string &filename, const double length_unit, const void *communicator)
  {
    Mesh mesh = read_gmsh_root_only(filename, length_unit, communicator);
    const MPI_Comm comm = *static_cast<const MPI_Comm *>(communicator);
    int            rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    if (ranks == 1)
      return mesh;
    const bool root = rank == 0;
    send_vector(mesh.vertices, comm, root);
    send_vector(mesh.triangles, comm, root);
    send_vector(mesh.cell_region, comm, root);
    send_vector(mesh.boundary_edges, comm, root);
    send_tags(mesh.surface_tags, comm, root);
    send_tags(mesh.curve_tags, comm, root);
    send_text(mesh.source, comm, root);
    return mesh;
  }

  MeshPiece scatter_piece(const Mesh *whole, const std::vector<unsigned> &owned,
                          const std::vector<unsigned> &ghost, const std::vector<unsigned> &ghost_owner,
                          const void *communicator)
  {
    const MPI_Comm comm = *static_cast<const MPI_Comm *>(communicator);
    int            rank = 0, ranks = 1;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &ranks);
    const bool root = rank == 0;
    if (root != (whole != nullptr))
      throw MeshError("scatter_piece: the whole mesh is rank 0's, and only rank 0's");
    MeshSummary summary;
    if (root)
      summary = summarize(*whole);
    // What every piece carries of the whole.
    {
      std::vector<std::uint64_t> counts = {summary.cells, summary.vertices, summary.bodies,
                                           std::uint64_t(std::int64_t(summary.stray_curve))};
      std::vector<double>        box(summary.box.begin(), summary.box.end());
      send_vector(counts, comm, root);
      send_vector(box, comm, root);
      send_vector(summary.surface_tags_used, comm, root);
      send_vector(summary.touching, comm, root);
      send_vector(summary.adjoining, comm, root);
      summary.cells       = counts[0];
      summary.vertices    = counts[1];
      summary.bodies      = counts[2];
      summary.stray_curve = int(std::int64_t(counts[3]));
      std::copy(box.begin(), box.end(), summary.box.begin());
    }
    Mesh names;
    if (root)
      names.surface_tags = whole->surface_tags, names.curve_tags = whole->curve_tags,
      names.source = whole->source;
    send_tags(names.surface_tags, comm, root);
    send_tags(names.curve_tags, comm, root);
    send_text(names.source, comm, root);

    if (root)
      {
        // One rank at a time: rank 0 holds the whole mesh and one piece.
        for (int q = 1; q < ranks; ++q)
          {
            std::vector<unsigned> their_owned, their_ghost;
            receive_from(q, their_owned, comm);
            receive_from(q, their_ghost, comm);
            const auto p = cut_piece(*whole, summary, their_owned, their_ghost,
                                     std::vector<unsigned>(their_ghost.size(), 0), unsigned(q));
            send_to(q, p.mesh.vertices, comm);
            send_to(q, p.vertex_id, comm);
            send_to(q, p.mesh.triangles, comm);
            send_to(q, p.mesh.cell_region, comm);
            send_to(q, p.mesh.boundary_edges, comm);
          }
        return cut_piece(*whole, summary, owned, ghost, ghost_owner, 0);
      }
    send_to(0, owned, comm);
    send_to(0, ghost, comm);
    MeshPiece p;
    receive_from(0, p.mesh.vertices, comm);
    receive_from(0, p.vertex_id, comm);
    receive_from(0, p.mesh.triangles, comm);
    receive_from(0, p.mesh.cell_region, comm);
    receive_from(0, p.mesh.boundary_edges, comm);
    p.mesh.surface_tags = std::move(names.surface_tags);
    p.mesh.curve_tags   = std::move(names.curve_tags);
    p.mesh.source       = std::move(names.source);
    p.triangle_id       = owned;
    p.triangle_id.insert(p.triangle_id.end(), ghost.begin(), ghost.end());
    p.owned       = owned.size();
    p.ghost_owner = ghost_owner;
    p.rank        = unsigned(rank);
    p.whole       = std::move(summary);
    if (p.mesh.triangles.size() != p.triangle_id.size())
      throw MeshError("scatter_piece: received " + std::to_string(p.mesh.triangles.size()) +
                      " triangles for " + std::to_string(p.triangle_id.size()));
    return p;
  }
} // namespace cfm::mesh
