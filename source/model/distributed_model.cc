// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
#include <cfm/dynamics/parallel.h>
#include <cfm/mesh/distributed.h>
#include <cfm/model/distributed_model.h>

namespace cfm::model
{
  Model build_part(const mesh::Mesh *whole, const ModelSpec &spec, const MPI_Comm comm)
  {
    const auto piece = mesh::distribute_mesh(whole, comm, whole ? partition_weights(*whole, spec) :
                                                                  std::vector<unsigned>{});
    // A piece may hold what another does not: every rank hears of a failure.
    Model       model;
    std::string failure;
    try
      {
        model = build_model(piece, spec);
      }
    catch (const std::exception &e)
      {
        failure = e.what();
      }
    if (dynamics::first_failure(failure, comm))
      throw ModelError(failure);
    dynamics::count_over_ranks(model);
    return model;
  }
} // namespace cfm::model
