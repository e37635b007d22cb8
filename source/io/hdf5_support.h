// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// HDF5 C API helpers shared by the field frames and the checkpoints (this
// directory's units only: it includes hdf5.h).
#pragma once

#include <hdf5.h>
#include <mpi.h>
#include <sys/statvfs.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace cfm::io::hdf5
{
  inline void check(const herr_t status, const std::string &what)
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
    Handle(Handle &&other) noexcept
      : id(other.id)
      , close(other.close)
    {
      other.id = -1;
    }
    Handle(const Handle &)            = delete;
    Handle &operator=(const Handle &) = delete;
    operator hid_t() const { return id; }
  };

  /// A collective step's status agreed over the ranks: where one rank's part of
  /// a collective write failed (a full disk seen by the rank that aggregates),
  /// every rank throws, so that none waits in the next collective call.
  inline void agree(const herr_t status, MPI_Comm comm, const std::string &what)
  {
    int ok = status >= 0 ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, &ok, 1, MPI_INT, MPI_MIN, comm);
    if (!ok)
      throw std::runtime_error("HDF5: " + what + " failed");
  }
  /// Selects rows [start, start + count) of `file_space` (all of its `columns`
  /// if 2-D) and returns a memory space of them; a rank with no rows selects
  /// nothing in either (it still joins the collective call).
  inline Handle select_rows(hid_t file_space, hsize_t start, hsize_t count, hsize_t columns,
                            bool two_dimensional, const std::string &what)
  {
    const hsize_t at[2] = {start, 0}, size[2] = {count, columns};
    const int     rank  = two_dimensional ? 2 : 1;
    Handle        memory(H5Screate_simple(rank, size, nullptr), H5Sclose, "memory space of " + what);
    if (count > 0)
      check(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, at, nullptr, size, nullptr),
            "selection of " + what);
    else
      {
        check(H5Sselect_none(file_space), "selection of " + what);
        check(H5Sselect_none(memory), "selection of " + what);
      }
    return memory;
  }

  /// A file opened (create: created, truncating) by every rank of comm through
  /// MPI-IO; HDF5's own error printing off (failures become exceptions naming
  /// the file, where every rank's error stack would bury the message).
  inline Handle open_parallel(const std::string &file, bool create, MPI_Comm comm)
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access list");
    check(H5Pset_fapl_mpio(access, comm, MPI_INFO_NULL), "MPI-IO driver");
    return Handle(create ? H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access) :
                           H5Fopen(file.c_str(), H5F_ACC_RDONLY, access),
                  H5Fclose, (create ? "creating " : "opening ") + file);
  }

  /// A transfer list for collective writes.
  inline Handle collective_transfer()
  {
    Handle transfer(H5Pcreate(H5P_DATASET_XFER), H5Pclose, "transfer list");
    check(H5Pset_dxpl_mpio(transfer, H5FD_MPIO_COLLECTIVE), "collective transfer");
    return transfer;
  }

  /// Throws on every rank unless the disk holding `file` has room for `bytes`
  /// (summed over the ranks) and 5 % + 1 MB for metadata. Asked before the first
  /// HDF5 call of a file: after a write that failed on one rank (a full disk
  /// meets the rank that aggregates), HDF5 1.10's collective close takes
  /// different paths on the ranks and never returns.
  inline void ensure_room(const std::string &file, double bytes, MPI_Comm comm)
  {
    MPI_Allreduce(MPI_IN_PLACE, &bytes, 1, MPI_DOUBLE, MPI_SUM, comm);
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    double free = 0;
    if (rank == 0)
      {
        struct statvfs disk;
        const auto     folder = std::filesystem::path(file).parent_path().string();
        free = statvfs(folder.empty() ? "." : folder.c_str(), &disk) == 0 ?
                 double(disk.f_bavail) * double(disk.f_frsize) :
                 -1;
      }
    MPI_Bcast(&free, 1, MPI_DOUBLE, 0, comm);
    if (free >= 0 && free < 1.05 * bytes + 1e6)
      {
        char text[160];
        std::snprintf(text, sizeof text, " has %.3g MB free, %.3g MB are needed", free / 1e6,
                      bytes / 1e6 + 1);
        throw std::runtime_error("the disk holding " + file + text);
      }
  }
} // namespace cfm::io::hdf5
