// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// R2 (thesis §4.4.1, Table 4-1): the particle generator's statistics in an
// irregular concave domain for d_l = 1, 2, 3, 4, and an assemblage of mean edge
// d_p = 2 from d_l = 0.75 d_p = 1.5. The thesis does not give its domain's shape
// (Fig 4-7a); ours is concave (a notch, a re-entrant corner) with a curved side,
// sized so that n_max(d_l = 1) is close to the thesis's 3997.
#include <cfm/mesh/particles.h>
#include <cfm/scenes/reproduce.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numeric>

namespace cfm::scenes
{
  namespace
  {
    /// The domain, 1.32 x the 60 x 40 outline below (S_D ~ 3600, P_D ~ 285).
    std::string write_domain(const std::string &directory)
    {
      std::filesystem::create_directories(directory);
      const std::string file = directory + "/domain.geo";
      std::ofstream(file) << R"(// R2's concave domain (cfm reproduce R2): a notch, a re-entrant corner, a curved side.
s = 1.32;
Point(1) = {0, 0, 0};        Point(2) = {60*s, 0, 0};     Point(3) = {60*s, 25*s, 0};
Point(4) = {42*s, 25*s, 0};  Point(5) = {42*s, 40*s, 0};  Point(6) = {10*s, 40*s, 0};
Point(7) = {0, 30*s, 0};     Point(8) = {20*s, 12*s, 0};  Point(9) = {28*s, 0, 0};
Point(10) = {14*s, 0, 0};    Point(11) = {5*s, 35*s, 0};
Line(1) = {1, 10}; Line(2) = {10, 8}; Line(3) = {8, 9}; Line(4) = {9, 2}; Line(5) = {2, 3};
Line(6) = {3, 4};  Line(7) = {4, 5};  Line(8) = {5, 6}; Circle(9) = {6, 11, 7}; Line(10) = {7, 1};
Curve Loop(1) = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
Plane Surface(1) = {1};
Physical Surface("body") = {1};
Physical Curve("outline") = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
)";
      return file;
    }

    struct EdgeStats
    {
      double min = 1e300, max = 0, mean = 0, triangles_in_band = 0;
      std::size_t edges = 0;
    };

    /// Edges normalised by `scale`; the share of triangles whose mean edge lies in
    /// [low, high] x scale.
    EdgeStats edge_stats(const mesh::Mesh &m, const double scale, const double low,
                         const double high)
    {
      EdgeStats  s;
      const auto st = mesh::statistics(m);
      s.min = st.edge_min / scale, s.max = st.edge_max / scale, s.mean = st.edge_mean / scale;
      s.edges = st.edges;
      const auto length = [&](unsigned a, unsigned b) {
        return std::hypot(m.vertices[b][0] - m.vertices[a][0], m.vertices[b][1] - m.vertices[a][1]) /
               scale;
      };
      std::size_t in_band = 0;
      for (const auto &t : m.triangles)
        {
          const double mean = (length(t[0], t[1]) + length(t[1], t[2]) + length(t[2], t[0])) / 3;
          in_band += mean >= low && mean <= high;
        }
      s.triangles_in_band = double(in_band) / double(m.triangles.size());
      return s;
    }
  } // namespace

  Report reproduce_r2(const std::string &directory)
  {
    Report r;
    r.case_name = "R2";
    r.title     = "Particle generator statistics (thesis 4.4.1, Table 4-1)";
    const auto geo = write_domain(directory);
    r.notes.push_back("Domain: " + geo + " (the thesis's Fig 4-7a is not given; ours is concave "
                      "with a curved side, n_max(d_l = 1) close to its 3997). Seed 1.");
    r.notes.push_back("n_insert counts the randomly inserted points; the points cfm places on "
                      "the boundary curves at equal arc length (spacing 1-1.3 d_l, which keeps "
                      "the boundary a Delaunay edge) are listed apart. d_min, d_max, d_mean are "
                      "edge lengths / d_l.");
    struct Thesis
    {
      double d_l, ratio, d_min, d_max, d_mean;
    };
    const Thesis table[] = {{1, 0.59, 1.0000, 1.9914, 1.3369},
                            {2, 0.57, 1.0000, 1.9936, 1.3445},
                            {3, 0.55, 1.0002, 1.9957, 1.3622},
                            {4, 0.56, 1.0003, 1.9842, 1.3413}};
    int test = 1;
    for (const auto &t : table)
      {
        mesh::ParticleStatistics ps;
        const auto m  = mesh::generate_particles(geo, {t.d_l, 1, 1.0}, &ps);
        const auto es = edge_stats(m, t.d_l, 0, 1e300);
        const std::string id = "T" + std::to_string(test++) + " (d_l " + std::to_string(int(t.d_l)) + ")";
        const double random = double(ps.n_insert - ps.n_boundary);
        char note[256];
        std::snprintf(note, sizeof note,
                      "n_max %.0f (S_D %.0f, P_D %.0f), %zu random + %zu boundary points, %zu "
                      "triangles, %zu edges",
                      ps.n_max, ps.area, ps.perimeter, ps.n_insert - ps.n_boundary, ps.n_boundary,
                      m.triangles.size(), es.edges);
        // The ratio depends on the domain's perimeter against its area (boundary
        // layers): 10 %. The edge statistics are those of a saturated packing: 2 %
        // (the thesis's four tests spread by 1.9 % in d_mean); d_max 3 %: an edge
        // next to the boundary, whose circumcircle's centre can lie outside the
        // domain where no point can be placed, may pass 2 d_l (2.03 d_l seen).
        r.rows.push_back({id + " n_insert/n_max", t.ratio, random / ps.n_max, 0.10, note});
        r.rows.push_back({id + " d_min", t.d_min, es.min, 0.01, ""});
        r.rows.push_back({id + " d_max", t.d_max, es.max, 0.03, ""});
        r.rows.push_back({id + " d_mean", t.d_mean, es.mean, 0.02, ""});
      }
    // d_p = 2 from d_l = 0.75 d_p = 1.5: mean edge 2.03, "more than 90 % of the
    // triangles have the expected edge size" 0.85-1.35 d_p (read as a triangle's
    // mean edge).
    {
      mesh::ParticleStatistics ps;
      const auto m  = mesh::generate_particles(geo, {1.5, 1, 1.0}, &ps);
      const auto es = edge_stats(m, 1.0, 0.85 * 2.0, 1.35 * 2.0);
      r.rows.push_back({"d_p 2 (d_l 1.5): mean edge", 2.03, es.mean, 0.03, ""});
      r.rows.push_back({"d_p 2 (d_l 1.5): share of triangles with mean edge in 0.85-1.35 d_p",
                        0.90, es.triangles_in_band, -1,
                        "the thesis: 'more than 90 %'; judged as >= 0.9 below"});
      r.rows.push_back({"d_p 2 (d_l 1.5): share >= 0.9 (1 = yes)", 1.0,
                        es.triangles_in_band >= 0.9 ? 1.0 : 0.0, 1e-12, ""});
    }
    return r;
  }
} // namespace cfm::scenes
