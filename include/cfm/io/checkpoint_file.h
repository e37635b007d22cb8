// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// A run's state (io::StateArchive, one per rank) in one parallel HDF5 file
// (issue 11, item 5; source/io/checkpoint_file.cc).
#pragma once

#include <cfm/io/state_archive.h>

#include <mpi.h>

#include <string>

namespace cfm::io
{
  /// Writes every rank's archive into `file` (collective over comm): an item is
  /// one dataset of its element type holding the ranks' values end to end, with
  /// the ranks' offsets as an attribute. Written to `file`.part and renamed when
  /// complete, so that a stop while writing keeps the previous checkpoint.
  /// Throws std::runtime_error (on every rank) if the ranks' items differ or the
  /// file cannot be written.
  void write_checkpoint(const std::string &file, const StateArchive &archive, MPI_Comm comm);

  /// What a checkpoint says before its state is read (collective): the rank
  /// count that wrote it and the scene's parameters as used (its item
  /// "run/used_parameters", rank 0's).
  struct CheckpointHeader
  {
    int         ranks = 0;
    std::string used_parameters;
  };
  CheckpointHeader read_checkpoint_header(const std::string &file, MPI_Comm comm);

  /// This rank's archive (Mode::load) from a file write_checkpoint wrote
  /// (collective over comm). On as many ranks: each rank's own items, bitwise.
  /// On another rank count, with `indices` (this run's entities: the indices the
  /// writer declared, by the same names): the items mapped onto these ranks by
  /// their spread (StateArchive::Spread), remapped() set; without: refused.
  /// Throws std::runtime_error naming the file (on every rank) otherwise.
  StateArchive read_checkpoint(const std::string &file, MPI_Comm comm,
                               const std::map<std::string, StateArchive::Index> *indices = nullptr);
} // namespace cfm::io
