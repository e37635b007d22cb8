// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Edge-orientation statistics of a mesh (issue 10 item 6): the histogram of the
// undirected edge angle and its even angular harmonics (include/cfm/mesh/mesh.h).
#include <cfm/mesh/mesh.h>

#include <cmath>
#include <complex>
#include <set>
#include <unordered_set>

namespace cfm::mesh
{
  double OrientationStatistics::noise() const
  {
    return edges > 0 ? 1 / std::sqrt(double(edges)) : 1.0;
  }

  bool OrientationStatistics::anisotropic() const
  {
    return edges > 0 && anisotropy > anisotropy_threshold && anisotropy > 3 * noise();
  }

  OrientationStatistics orientation_statistics(const std::vector<std::array<double, 2>> &directions)
  {
    OrientationStatistics s;
    std::vector<double> theta; // [rad] in [0, pi)
    theta.reserve(directions.size());
    for (const auto &d : directions)
      {
        if (!(std::hypot(d[0], d[1]) > 0) || !std::isfinite(d[0]) || !std::isfinite(d[1]))
          throw MeshError("edge-orientation statistics: an edge of zero or non-finite length");
        double t = std::atan2(d[1], d[0]); // (-pi, pi]
        t        = std::fmod(t + 2 * M_PI, M_PI);
        theta.push_back(t >= M_PI ? 0.0 : t); // undirected
      }
    s.edges = theta.size();
    if (theta.empty())
      return s;
    std::array<std::complex<double>, 4> sum{};
    for (const double t : theta)
      {
        const auto bin = std::min<unsigned>(OrientationStatistics::bins - 1,
                                            unsigned(t / M_PI * OrientationStatistics::bins));
        s.histogram[bin] += 1.0 / s.edges;
        for (int j = 0; j < 4; ++j)
          sum[j] += std::polar(1.0, OrientationStatistics::orders[j] * t);
      }
    for (int j = 0; j < 4; ++j)
      {
        s.harmonic[j] = std::abs(sum[j]) / s.edges;
        if (s.harmonic[j] > s.anisotropy)
          s.anisotropy = s.harmonic[j], s.order = OrientationStatistics::orders[j];
      }
    // The 6-fold pattern's directions phi + m 60 deg: the mean of exp(i 6 theta)
    // points at 6 phi. An edge is on it when its angle is within 10 deg of one of
    // them, i.e. (theta - phi) mod 60 deg in [0, 10] or [50, 60].
    double phi = std::fmod(std::arg(sum[2]) / 6 + M_PI / 3, M_PI / 3); // [0, 60 deg)
    if (phi > M_PI / 3 - 1e-9) // a lattice at 0 deg with rounding below: 0, not 60
      phi = 0;
    s.lattice_direction_deg = phi * 180 / M_PI;
    std::size_t on = 0;
    for (const double t : theta)
      {
        const double d = std::fmod(t - phi + 2 * M_PI, M_PI / 3) * 180 / M_PI;
        if (d <= 10 || d >= 50)
          ++on;
      }
    s.lattice_share = double(on) / s.edges;
    return s;
  }

  OrientationStatistics orientation_statistics(const Mesh &mesh, const std::vector<int> &surface_tags)
  {
    const std::set<int> wanted(surface_tags.begin(), surface_tags.end());
    auto key = [](unsigned a, unsigned b) {
      return (std::uint64_t(std::min(a, b)) << 32) | std::uint64_t(std::max(a, b));
    };
    std::unordered_set<std::uint64_t> on_curve;
    for (const auto &e : mesh.boundary_edges)
      on_curve.insert(key(e.vertex[0], e.vertex[1]));
    std::vector<std::array<double, 2>> directions;
    for (const auto &e : edges(mesh))
      {
        if (e.cell[1] == invalid)
          continue;
        const int r = mesh.cell_region[e.cell[0]];
        if (mesh.cell_region[e.cell[1]] != r || (!wanted.empty() && !wanted.count(r)) ||
            on_curve.count(key(e.vertex[0], e.vertex[1])))
          continue;
        const auto &p = mesh.vertices[e.vertex[0]], &q = mesh.vertices[e.vertex[1]];
        directions.push_back({q[0] - p[0], q[1] - p[1]});
      }
    return orientation_statistics(directions);
  }
} // namespace cfm::mesh
