// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Field frames in parallel HDF5 (issue 11, item 4): one file per frame, opened by
// every rank through the MPI-IO driver; each rank writes its rows of every
// dataset after those of the lower ranks in one collective call, so that no rank
// ever holds another's part. The C API directly (deal.II's HDF5 wrappers would
// bring deal.II's headers into this unit for a dozen calls).
#include <cfm/io/output.h>

#include <hdf5.h>
#include <sys/statvfs.h>

#include <filesystem>

#include <cstdio>
#include <stdexcept>
#include <string>

namespace cfm::io
{
  namespace
  {
    void check(const herr_t status, const std::string &what)
    {
      if (status < 0)
        throw std::runtime_error("HDF5: " + what + " failed");
    }

    /// hid_t closed at scope exit by its closing function.
    struct Handle
    {
      hid_t id;
      herr_t (*close)(hid_t);
      Handle(hid_t h, herr_t (*c)(hid_t), const std::string &what)
        : id(h)
        , close(c)
      {
        if (id < 0)
          throw std::runtime_error("HDF5: " + what + " failed");
      }
      ~Handle()
      {
        if (id >= 0)
          close(id);
      }
      /// Closes now, returning the status.
      herr_t release() { const herr_t status = close(id); id = -1; return status; }
      Handle(const Handle &)            = delete;
      Handle &operator=(const Handle &) = delete;
      operator hid_t() const { return id; }
    };

    /// A collective step's status agreed over the ranks: where one rank's part of
    /// a collective write failed (a full disk seen by the rank that aggregates),
    /// every rank throws, so that none waits in the next collective call.
    void agree(const herr_t status, MPI_Comm comm, const std::string &what)
    {
      int ok = status >= 0 ? 1 : 0;
      MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm);
      if (!ok)
        throw std::runtime_error("HDF5: " + what + " failed");
    }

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
      const hsize_t start[2] = {hsize_t(offset), 0}, count[2] = {hsize_t(rows), hsize_t(columns)};
      Handle        memory(H5Screate_simple(rank, count, nullptr), H5Sclose, "memory space " + name + where);
      if (rows > 0)
        check(H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr),
              "selection of " + name + where);
      else
        {
          check(H5Sselect_none(space), "selection of " + name + where);
          check(H5Sselect_none(memory), "selection of " + name + where);
        }
      agree(H5Dwrite(set, type, memory, space, transfer, data), comm, "writing dataset " + name + where);
    }
  } // namespace

  std::vector<std::pair<std::uint64_t, std::uint64_t>>
  write_hdf5_pieces(const std::string &file, const std::vector<const FieldPiece *> &pieces,
                    MPI_Comm comm)
  {
    // Room for the frame, asked before the first HDF5 call: after a write that
    // failed on one rank (a full disk meets the rank that aggregates), HDF5's
    // collective close takes different paths on the ranks and never returns.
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
      MPI_Allreduce(MPI_IN_PLACE, &bytes, 1, MPI_DOUBLE, MPI_SUM, comm);
      int rank = 0;
      MPI_Comm_rank(comm, &rank);
      double free = 0;
      if (rank == 0)
        {
          struct statvfs disk;
          const auto     folder = std::filesystem::path(file).parent_path().string();
          free = statvfs(folder.c_str(), &disk) == 0 ? double(disk.f_bavail) * double(disk.f_frsize) : -1;
        }
      MPI_Bcast(&free, 1, MPI_DOUBLE, 0, comm);
      // Metadata: a few kB per dataset; 1 MB and 5 % cover it.
      if (free >= 0 && free < 1.05 * bytes + 1e6)
        {
          char text[160];
          std::snprintf(text, sizeof text, " has %.3g MB free, the frame needs %.3g MB", free / 1e6,
                        bytes / 1e6 + 1);
          throw std::runtime_error("the disk holding " + file + text);
        }
    }
    // Failures become exceptions with the file's name (HDF5's own error stack
    // printed by every rank would bury the message).
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access list");
    check(H5Pset_fapl_mpio(access, comm, MPI_INFO_NULL), "MPI-IO driver");
    Handle h5(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access), H5Fclose,
              "creating " + file);
    Handle transfer(H5Pcreate(H5P_DATASET_XFER), H5Pclose, "transfer list");
    check(H5Pset_dxpl_mpio(transfer, H5FD_MPIO_COLLECTIVE), "collective transfer");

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
