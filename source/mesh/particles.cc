// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// The particle generator of thesis §4.4.1 (see include/cfm/mesh/particles.h).
#include <cfm/mesh/particles.h>

#include <cfm/mesh/gmsh_session.h>
#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <set>
#include <stdexcept>

namespace cfm::mesh
{
  double maximum_points(const double area, const double perimeter, const double d)
  {
    return 2 * area / (std::sqrt(3.0) * d * d) - perimeter / (2 * d) + 1; // Eq 4-24
  }

  namespace
  {
    using Point = std::array<double, 2>;

    struct Segment
    {
      unsigned a, b;  ///< point indices
      int      curve; ///< Gmsh curve tag
    };

    /// Segments of one surface's boundary, bucketed by rows of the spacing grid so
    /// that the even-odd test of a point reads the few segments of its row.
    class Region
    {
    public:
      Region(const std::vector<Point> &points, std::vector<Segment> segments, const double y0,
             const double row_height, const std::size_t n_rows)
        : p(points), segs(std::move(segments)), y0(y0), h(row_height), rows(n_rows)
      {
        for (std::size_t s = 0; s < segs.size(); ++s)
          {
            const double ya = p[segs[s].a][1], yb = p[segs[s].b][1];
            const auto   r0 = row(std::min(ya, yb)), r1 = row(std::max(ya, yb));
            for (std::size_t r = r0; r <= r1; ++r)
              rows[r].push_back(unsigned(s));
          }
      }

      bool contains(const Point &q) const
      {
        bool inside = false;
        for (const unsigned s : rows[row(q[1])])
          {
            const Point &a = p[segs[s].a], &b = p[segs[s].b];
            if ((a[1] > q[1]) != (b[1] > q[1]))
              {
                const double x = a[0] + (q[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                if (x > q[0])
                  inside = !inside;
              }
          }
        return inside;
      }

    private:
      std::size_t row(const double y) const
      {
        const double r = std::floor((y - y0) / h);
        return std::size_t(std::clamp(r, 0.0, double(rows.size() - 1)));
      }
      const std::vector<Point>           &p;
      std::vector<Segment>                segs;
      double                              y0, h;
      std::vector<std::vector<unsigned>>  rows;
    };

    /// A uniform grid of cells of side d/sqrt 2 over the domain: at most one
    /// interior point per cell; a new point is checked against the 5 x 5 cells
    /// around it (d spans under 1.5 cells).
    class SpacingGrid
    {
    public:
      SpacingGrid(const Point &lo, const Point &hi, const double d)
        : lo(lo), d(d), side(d / std::sqrt(2.0)),
          nx(std::size_t(std::ceil((hi[0] - lo[0]) / side)) + 1),
          ny(std::size_t(std::ceil((hi[1] - lo[1]) / side)) + 1), cells(nx * ny)
      {
        if (double(nx) * double(ny) > 4e8)
          throw std::invalid_argument("too many grid cells");
      }

      std::size_t cell_of(const Point &q) const
      {
        const auto i = std::size_t(std::clamp(std::floor((q[0] - lo[0]) / side), 0.0, double(nx - 1)));
        const auto j = std::size_t(std::clamp(std::floor((q[1] - lo[1]) / side), 0.0, double(ny - 1)));
        return j * nx + i;
      }

      bool has_room(const Point &q, const std::vector<Point> &points) const
      {
        const std::size_t c = cell_of(q), i = c % nx, j = c / nx;
        const double      d2 = d * d;
        for (std::size_t jj = j >= 2 ? j - 2 : 0; jj <= std::min(j + 2, ny - 1); ++jj)
          for (std::size_t ii = i >= 2 ? i - 2 : 0; ii <= std::min(i + 2, nx - 1); ++ii)
            for (const unsigned k : cells[jj * nx + ii])
              {
                const double dx = points[k][0] - q[0], dy = points[k][1] - q[1];
                if (dx * dx + dy * dy < d2)
                  return false;
              }
        return true;
      }

      void add(const unsigned k, const std::vector<Point> &points)
      {
        cells[cell_of(points[k])].push_back(k);
      }

      Point       corner(const std::size_t c) const
      {
        return {lo[0] + double(c % nx) * side, lo[1] + double(c / nx) * side};
      }
      bool        empty(const std::size_t c) const { return cells[c].empty(); }
      std::size_t size() const { return cells.size(); }
      double      cell_side() const { return side; }

    private:
      Point                              lo;
      double                             d, side;
      std::size_t                        nx, ny;
      std::vector<std::vector<unsigned>> cells;
    };
  } // namespace

  Mesh generate_particles(const std::string &geo_file, const ParticleSettings &settings,
                          ParticleStatistics *statistics)
  {
    const double d = settings.minimum_spacing;
    const auto   fail = [&](const std::string &what) {
      return MeshError("'" + geo_file + "': " + what);
    };
    if (!(d > 0))
      throw fail("the minimum spacing d_l must be > 0");

    GmshSession session;
    try
      {
        gmsh::open(geo_file);
      }
    catch (...)
      {
        const std::string why = session.errors();
        throw fail("Gmsh cannot read this geometry" + (why.empty() ? std::string() : ": " + why));
      }

    // Surfaces and the curves that bound them.
    gmsh::vectorpair surfaces;
    gmsh::model::getEntities(surfaces, 2);
    if (surfaces.empty())
      throw fail("no surface: the particle generator fills the surfaces of a .geo");
    std::map<int, std::vector<int>> curves_of; // surface -> curves
    std::map<int, int>              surfaces_on_curve;
    for (const auto &[dim, s] : surfaces)
      {
        gmsh::vectorpair boundary;
        gmsh::model::getBoundary({{2, s}}, boundary, false, false, false);
        for (const auto &[bd, c] : boundary)
          {
            curves_of[s].push_back(std::abs(c));
            ++surfaces_on_curve[std::abs(c)];
          }
      }

    // A physical curve that bounds no surface (embedded in one, or free) is not
    // followed by the generator: refuse it rather than lose it.
    {
      gmsh::vectorpair groups;
      gmsh::model::getPhysicalGroups(groups, 1);
      for (const auto &[dim, tag] : groups)
        {
          std::vector<int> entities;
          gmsh::model::getEntitiesForPhysicalGroup(1, tag, entities);
          for (const int c : entities)
            if (!surfaces_on_curve.count(std::abs(c)))
              {
                std::string name;
                gmsh::model::getPhysicalName(1, tag, name);
                throw fail("physical curve '" + (name.empty() ? std::to_string(tag) : name) +
                           "' (curve " + std::to_string(c) +
                           ") bounds no surface; the particle generator follows only the "
                           "surfaces' boundaries (split the surface along it instead of "
                           "embedding it)");
              }
        }
    }

    // Points on every curve at equal arc length, spacing in [d, 1.3 d] where the
    // curve allows; shared end points merged.
    std::vector<Point>                  points;
    std::map<std::pair<long long, long long>, unsigned> by_position;
    const double                        snap = 1e-9 * d;
    const auto add_point = [&](const Point &q) {
      const std::pair<long long, long long> key{std::llround(q[0] / snap), std::llround(q[1] / snap)};
      const auto it = by_position.find(key);
      if (it != by_position.end())
        return it->second;
      points.push_back(q);
      by_position.emplace(key, unsigned(points.size() - 1));
      return unsigned(points.size() - 1);
    };
    std::map<int, std::vector<Segment>> segments_of_curve;
    double                              perimeter = 0;
    for (const auto &[c, n_surfaces] : surfaces_on_curve)
      {
        std::vector<double> lo, hi;
        gmsh::model::getParametrizationBounds(1, c, lo, hi);
        constexpr int       samples = 2048;
        std::vector<double> u(samples + 1), xyz, s(samples + 1, 0.0);
        for (int k = 0; k <= samples; ++k)
          u[k] = lo[0] + (hi[0] - lo[0]) * k / samples;
        gmsh::model::getValue(1, c, u, xyz);
        for (int k = 1; k <= samples; ++k)
          s[k] = s[k - 1] + std::hypot(xyz[3 * k] - xyz[3 * k - 3], xyz[3 * k + 1] - xyz[3 * k - 2]);
        const double length = s[samples];
        if (n_surfaces == 1)
          perimeter += length;
        const bool closed = std::hypot(xyz[0] - xyz[3 * samples], xyz[1] - xyz[3 * samples + 1]) < snap;
        long       n      = std::max<long>(closed ? 3 : 1, std::lround(std::ceil(length / (1.3 * d))));
        // (Within round-off: the length is a sum of chords.)
        if (length / double(n) < d * (1 - 1e-9) && n > (closed ? 3 : 1))
          n = std::max<long>(closed ? 3 : 1, long(std::floor(length / d + 1e-9)));
        std::vector<double> at(n + 1);
        for (long k = 0; k <= n; ++k)
          {
            const double target = length * double(k) / double(n);
            const auto   it     = std::lower_bound(s.begin(), s.end(), target);
            const auto   j      = std::size_t(std::clamp<long>(it - s.begin(), 1, samples));
            const double f      = s[j] > s[j - 1] ? (target - s[j - 1]) / (s[j] - s[j - 1]) : 0.0;
            at[k]               = u[j - 1] + f * (u[j] - u[j - 1]);
          }
        at.front() = lo[0], at.back() = hi[0];
        std::vector<double> q;
        gmsh::model::getValue(1, c, at, q);
        std::vector<unsigned> ids;
        for (long k = 0; k <= n; ++k)
          ids.push_back(add_point({q[3 * k], q[3 * k + 1]}));
        for (long k = 0; k < n; ++k)
          if (ids[k] != ids[k + 1])
            segments_of_curve[c].push_back({ids[k], ids[k + 1], c});
      }
    const std::size_t n_boundary = points.size();

    // The domain's box, the spacing grid and the regions' even-odd tests.
    Point lo{1e300, 1e300}, hi{-1e300, -1e300};
    for (const auto &q : points)
      for (int k = 0; k < 2; ++k)
        lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
    std::unique_ptr<SpacingGrid> grid;
    try
      {
        grid = std::make_unique<SpacingGrid>(lo, hi, d);
      }
    catch (const std::invalid_argument &)
      {
        throw fail("a minimum spacing of " + std::to_string(d) +
                   " makes more than 4e8 grid cells in this domain; check the spacing and the "
                   "length unit");
      }
    for (unsigned k = 0; k < points.size(); ++k)
      grid->add(k, points);
    const double row_height = grid->cell_side();
    const auto   n_rows     = std::size_t(std::ceil((hi[1] - lo[1]) / row_height)) + 1;
    std::vector<Region> regions;
    std::vector<int>    region_surface;
    std::vector<Segment> all_segments;
    double               area = 0;
    for (const auto &[s, curves] : curves_of)
      {
        std::vector<Segment> segs;
        for (const int c : curves)
          for (const auto &sg : segments_of_curve[c])
            segs.push_back(sg);
        regions.emplace_back(points, segs, lo[1], row_height, n_rows);
        region_surface.push_back(s);
      }
    for (const auto &[c, segs] : segments_of_curve)
      all_segments.insert(all_segments.end(), segs.begin(), segs.end());
    const auto inside = [&](const Point &q) {
      for (std::size_t r = 0; r < regions.size(); ++r)
        if (regions[r].contains(q))
          return int(r);
      return -1;
    };

    // Random sequential addition: darts over the box, then sweeps over the empty
    // cells in random order until a sweep inserts nothing (saturation).
    std::mt19937_64                        rng(settings.seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const auto try_insert = [&](const Point &q) {
      if (inside(q) < 0 || !grid->has_room(q, points))
        return false;
      points.push_back(q);
      grid->add(unsigned(points.size() - 1), points);
      return true;
    };
    // The area, roughly, from the grid cells (for the dart budget; Eq 4-24 is
    // evaluated below with the triangulation's exact area).
    {
      std::size_t in = 0;
      for (std::size_t c = 0; c < grid->size(); ++c)
        {
          const Point corner = grid->corner(c);
          const double h = grid->cell_side();
          for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b)
              in += inside({corner[0] + (a + 0.5) * h / 2, corner[1] + (b + 0.5) * h / 2}) >= 0;
        }
      area = double(in) * grid->cell_side() * grid->cell_side() / 4;
    }
    for (double k = 0; k < 20 * maximum_points(area, perimeter, d); ++k)
      try_insert({lo[0] + unit(rng) * (hi[0] - lo[0]), lo[1] + unit(rng) * (hi[1] - lo[1])});
    std::vector<std::size_t> order(grid->size());
    std::iota(order.begin(), order.end(), 0);
    for (bool inserted = true; inserted;)
      {
        inserted = false;
        std::shuffle(order.begin(), order.end(), rng);
        for (const std::size_t c : order)
          {
            if (!grid->empty(c))
              continue;
            const Point  corner = grid->corner(c);
            const double h      = grid->cell_side();
            for (unsigned k = 0; k < settings.darts_per_cell; ++k)
              if (try_insert({corner[0] + unit(rng) * h, corner[1] + unit(rng) * h}))
                {
                  inserted = true;
                  break;
                }
          }
      }

    // Delaunay triangulation of all points (Gmsh), kept where a surface is.
    std::vector<double> uv(2 * points.size());
    for (std::size_t k = 0; k < points.size(); ++k)
      uv[2 * k] = points[k][0], uv[2 * k + 1] = points[k][1];
    std::vector<std::size_t> tri;
    gmsh::model::mesh::triangulate(uv, tri);

    Mesh m;
    m.source = geo_file + " (particles, d_l " + std::to_string(d) + ", seed " +
               std::to_string(settings.seed) + ")";
    for (const auto &q : points)
      m.vertices.push_back({q[0] * settings.length_unit, q[1] * settings.length_unit});
    double             exact_area = 0;
    std::map<int, int> physical_of_surface; // Gmsh surface -> its first physical tag
    for (const int s : region_surface)
      {
        std::vector<int> tags;
        gmsh::model::getPhysicalGroupsForEntity(2, s, tags);
        if (tags.empty())
          throw fail("surface " + std::to_string(s) +
                     " has no physical group: name it (Physical Surface(\"rock\") = {...};)");
        physical_of_surface[s] = tags.front();
        std::string name;
        gmsh::model::getPhysicalName(2, tags.front(), name);
        m.surface_tags[name.empty() ? std::to_string(tags.front()) : name] = tags.front();
      }
    for (std::size_t t = 0; t + 2 < tri.size(); t += 3)
      {
        std::array<unsigned, 3> v{unsigned(tri[t] - 1), unsigned(tri[t + 1] - 1), unsigned(tri[t + 2] - 1)};
        const Point &a = points[v[0]], &b = points[v[1]], &c = points[v[2]];
        const double twice_area = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
        if (std::abs(twice_area) < 1e-12 * d * d)
          continue; // a sliver of collinear boundary points outside the domain
        const int r = inside({(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3});
        if (r < 0)
          continue;
        if (twice_area < 0)
          std::swap(v[1], v[2]);
        exact_area += 0.5 * std::abs(twice_area);
        m.triangles.push_back(v);
        m.cell_region.push_back(physical_of_surface[region_surface[r]]);
      }

    // Gmsh returns the triangles in an order of its own, not always the same: a
    // canonical order (each from its smallest vertex, then sorted), so that a seed
    // gives the same mesh in every run and on every rank.
    {
      std::vector<std::pair<std::array<unsigned, 3>, int>> cells;
      for (std::size_t c = 0; c < m.triangles.size(); ++c)
        {
          auto t = m.triangles[c];
          std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
          cells.push_back({t, m.cell_region[c]});
        }
      std::sort(cells.begin(), cells.end());
      for (std::size_t c = 0; c < cells.size(); ++c)
        m.triangles[c] = cells[c].first, m.cell_region[c] = cells[c].second;
    }

    // Boundary edges of the physical curves; each segment must be a mesh edge.
    std::set<std::pair<unsigned, unsigned>> mesh_edges;
    for (const auto &t : m.triangles)
      for (int j = 0; j < 3; ++j)
        mesh_edges.insert(std::minmax(t[j], t[(j + 1) % 3]));
    for (const auto &sg : all_segments)
      {
        if (!mesh_edges.count(std::minmax(sg.a, sg.b)))
          throw fail("the triangulation misses a segment of curve " + std::to_string(sg.curve) +
                     "; lower the minimum spacing");
        std::vector<int> tags;
        gmsh::model::getPhysicalGroupsForEntity(1, sg.curve, tags);
        for (const int tag : tags)
          {
            std::string name;
            gmsh::model::getPhysicalName(1, tag, name);
            m.curve_tags[name.empty() ? std::to_string(tag) : name] = tag;
            m.boundary_edges.push_back({{sg.a, sg.b}, tag});
          }
      }
    if (statistics)
      *statistics = {exact_area, perimeter, maximum_points(exact_area, perimeter, d),
                     points.size(), n_boundary};
    return m;
  }
} // namespace cfm::mesh
