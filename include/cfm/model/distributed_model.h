// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// One MPI rank's model from a mesh that rank 0 alone holds (issue 11 items 1-2):
// what `cfm run` and `cfm bench` do for a per-rank model.
#pragma once

#include <cfm/mesh/mesh.h>
#include <cfm/model/model.h>

#include <mpi.h>

namespace cfm::model
{
  /// The model of this rank's METIS part: rank 0 holds the whole mesh (`whole`;
  /// nullptr on the other ranks), balances the partition by partition_weights,
  /// and sends each rank its piece (mesh::distribute_mesh); each rank builds the
  /// model of its piece, with the totals over the ranks (dynamics::count_over_ranks).
  /// Collective over comm (the solver's communicator).
  Model build_part(const mesh::Mesh *whole, const ModelSpec &spec, MPI_Comm comm);
} // namespace cfm::model
