// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// A mesh read on rank 0 and sent to the other ranks (issue 11 item 1: read on
// one rank): the arrays as they are, the names as one string each.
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

  Mesh read_gmsh_on_root(const std::string &filename, const double length_unit, const void *communicator)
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
    send_vector(mesh.vertices, comm, root);
    send_vector(mesh.triangles, comm, root);
    send_vector(mesh.cell_region, comm, root);
    send_vector(mesh.boundary_edges, comm, root);
    send_tags(mesh.surface_tags, comm, root);
    send_tags(mesh.curve_tags, comm, root);
    send_text(mesh.source, comm, root);
    return mesh;
  }
} // namespace cfm::mesh
