// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// model::bodies, what the `fragments` monitor and the no-contact warning count: a
// breakable plate is one body while its interfaces hold, two once every point on
// a line across it has broken (and not before: an edge holds while one of its
// points does), one per cell once all have; an elastic region stays one body.
#include <cfm/model/fields.h>

#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

using namespace cfm;

namespace
{
  model::Model plate(const bool breakable)
  {
    const auto       mesh = test::rectangle(8, 4, 1.0, 0.5, false);
    model::ModelSpec spec;
    spec.regions = {test::region("body", breakable ? model::RegionType::breakable :
                                                        model::RegionType::elastic,
                                    1e9, 0.2, 1000)};
    spec.interface_materials = {{"body", "body", test::springs(1e12, 1e12)}};
    return model::build_model(mesh, spec);
  }

  /// Points on the vertical line x = 0.5 (both faces' nodes there).
  std::vector<std::size_t> on_the_line(const model::Model &m)
  {
    std::vector<std::size_t> out;
    for (std::size_t p = 0; p < m.n_interface_points; ++p)
      {
        const unsigned a = m.point_nodes[2 * p];
        if (std::abs(m.reference_position[2 * a] - 0.5) < 1e-12 &&
            std::abs(m.point_normal[2 * p + 1]) < 1e-12) // a vertical edge
          out.push_back(p);
      }
    return out;
  }
} // namespace

TEST(Fragments, APlateSplitsOnlyWhenALineAcrossItHasBroken)
{
  const auto                 m = plate(true);
  std::vector<unsigned char> broken(m.n_interface_points, 0);
  EXPECT_EQ(model::bodies(m, broken).count, 1u);
  const auto line = on_the_line(m);
  ASSERT_EQ(line.size(), 8u); // 4 vertical edges of 2 points
  // Every edge on the line with one point broken: each still holds.
  for (std::size_t k = 0; k < line.size(); k += 2)
    broken[line[k]] = 1;
  EXPECT_EQ(model::bodies(m, broken).count, 1u);
  for (const auto p : line)
    broken[p] = 1;
  const auto two = model::bodies(m, broken);
  ASSERT_EQ(two.count, 2u);
  // Each half holds the 32 cells on its side (64 in all).
  std::size_t left = 0;
  for (std::size_t c = 0; c < m.n_cells; ++c)
    left += two.of_cell[c] == two.of_cell[0];
  EXPECT_EQ(left, 32u);
  std::fill(broken.begin(), broken.end(), 1);
  EXPECT_EQ(model::bodies(m, broken).count, m.n_cells);
}

TEST(Fragments, AnElasticRegionIsOneBody)
{
  const auto m = plate(false);
  EXPECT_EQ(model::bodies(m, std::vector<unsigned char>(m.n_interface_points, 1)).count, 1u);
}
