// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Field frames in parallel HDF5 (issue 11, item 4): one file per frame, opened by
// every rank through the MPI-IO driver; each rank writes its rows of every
// dataset after those of the lower ranks in one collective call, so that no rank
// ever holds another's part. The C API directly (deal.II's HDF5 wrappers would
// bring deal.II's headers into this unit for a dozen calls).
#include "hdf5_support.h"

#include <cfm/io/output.h>



#include <stdexcept>
#include <string>

namespace cfm::io
{
  using namespace hdf5;
  namespace
  {
    /// Rows [offset, offset + rows) of a (total x columns) dataset `name` in
    /// `group`, from `data` (rows x columns), collectively.
    template <typename T>
    void write_rows(hid_t group, const std::string &name, hid_t type, const T *data,
                    std::uint64_t rows, std::uint64_t offset, std::uint64_t total, int columns,
                    hid_t transfer, const std::string &where, MPI_Comm comm)
    {
      const hsize_t dims[2]  = {hsize_t(total), hsize_t(columns)};
      const int     rank     = columns > 1 ? 2 : 1;
      Handle        space(H5Screate_simple(rank, dims, nullptr), H5Sclose, "dataspace " + name + where);
      Handle        set(H5Dcreate2(group, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT,
                                   H5P_DEFAULT),
                        H5Dclose, "creating dataset " + name + where);
      if (total == 0) // (no storage to write to: a collective write of nothing fails)
        return;
      const Handle memory = select_rows(space, offset, rows, hsize_t(columns), columns > 1, name + where);
      agree(H5Dwrite(set, type, memory, space, transfer, data), comm, "writing dataset " + name + where);
    }
  } // namespace

  std::vector<std::pair<std::uint64_t, std::uint64_t>>
  write_hdf5_pieces(const std::string &file, const std::vector<const FieldPiece *> &pieces,
                    MPI_Comm comm)
  {
    // Room for the frame, asked before the first HDF5 call (ensure_room).
    {
      double bytes = 0;
      for (const FieldPiece *piece : pieces)
        {
          bytes += 4.0 * (piece->points.size() + piece->connectivity.size());
          for (const auto &a : piece->point_arrays)
            bytes += 4.0 * a.data.size();
          for (const auto &a : piece->cell_arrays)
            bytes += 4.0 * a.data.size();
        }
      ensure_room(file, bytes, comm);
    }
    Handle       h5       = open_parallel(file, true, comm);
    const Handle transfer = collective_transfer();

    std::vector<std::pair<std::uint64_t, std::uint64_t>> sizes;
    for (const FieldPiece *piece : pieces)
      {
        // This rank's first point and cell, and the totals.
        std::uint64_t mine[2] = {piece->n_points(), piece->n_cells()}, before[2] = {0, 0},
                      total[2] = {0, 0};
        MPI_Exscan(mine, before, 2, MPI_UINT64_T, MPI_SUM, comm);
        MPI_Allreduce(mine, total, 2, MPI_UINT64_T, MPI_SUM, comm);
        int rank = 0;
        MPI_Comm_rank(comm, &rank);
        if (rank == 0)
          before[0] = before[1] = 0; // (MPI_Exscan leaves rank 0's undefined)
        sizes.emplace_back(total[0], total[1]);

        Handle group(H5Gcreate2(h5, piece->name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                     H5Gclose, "group " + piece->name);
        const std::string where = " of " + file + ", group " + piece->name;
        write_rows(group, "points", H5T_NATIVE_FLOAT, piece->points.data(), mine[0], before[0],
                   total[0], 3, transfer, where, comm);
        // Cells name the points by their number in the whole dataset.
        std::vector<std::int32_t> cells(piece->connectivity);
        for (auto &c : cells)
          c += std::int32_t(before[0]);
        write_rows(group, "cells", H5T_NATIVE_INT32, cells.data(), mine[1], before[1], total[1],
                   piece->nodes_per_cell, transfer, where, comm);
        for (const auto &a : piece->point_arrays)
          write_rows(group, a.name, H5T_NATIVE_FLOAT, a.data.data(), mine[0], before[0], total[0],
                     a.components, transfer, where, comm);
        for (const auto &a : piece->cell_arrays)
          write_rows(group, a.name, H5T_NATIVE_FLOAT, a.data.data(), mine[1], before[1], total[1],
                     a.components, transfer, where, comm);
      }
    agree(h5.release(), comm, "closing " + file);
    return sizes;
  }
} // namespace cfm::io
