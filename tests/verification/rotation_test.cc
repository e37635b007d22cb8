// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Finite rotations (issue 3): a breakable fragment carried through a prescribed
// rigid rotation of 90 degrees and back carries no stress with co-rotational
// kinematics; small-strain kinematics, shown beside it, does not.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

using namespace cfm;

namespace
{
  constexpr double E = 10e9, h = 0.01;

  /// An L x L square cut on its diagonal: two breakable cells sharing one edge,
  /// the thesis's law on it (k_t = 100 E/h, k_s = 40 E/h).
  model::Model two_cells_on_a_diagonal(const double L)
  {
    model::ModelSpec spec;
    spec.thickness = 0.01;
    spec.regions   = {test::region("body", model::RegionType::breakable, E, 0.25, 2500)};
    spec.interface_materials = {
      {"body", "body", test::cfm_law(100 * E / h, 40 * E / h, 5e6, 5e6, 30, 50)}};
    return model::build_model(test::rectangle(1, 1, L, L, true), spec);
  }

  /// Largest |stress| (any component, any cell) over the rotation, and the angle
  /// reached [rad].
  std::pair<double, double> rotate(const dynamics::Kinematics kinematics)
  {
    auto mesh = test::rectangle(8, 4, 8 * h, 4 * h, true);
    // Every edge on a curve "all", so that every node is prescribed.
    mesh.curve_tags["all"] = 105;
    std::set<std::pair<unsigned, unsigned>> edges;
    for (const auto &t : mesh.triangles)
      for (int k = 0; k < 3; ++k)
        edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
    for (const auto &[a, b] : edges)
      mesh.boundary_edges.push_back({{a, b}, 105});

    model::ModelSpec spec;
    spec.thickness           = 0.01;
    spec.regions             = {test::region("body", model::RegionType::breakable, E, 0.25, 2500)};
    spec.interface_materials = {{"body", "body", test::cfm_law(100 * E / h, 40 * E / h, 5e6, 5e6, 30, 50)}};
    const auto model         = model::build_model(mesh, spec);

    dynamics::SolverSettings s;
    s.kinematics = kinematics;
    s.end_time   = 1e-3;
    s.time_step  = 5e-7; // 2000 steps; every dof is prescribed, no stability limit applies
    s.force_time_step = true;
    // theta(t) = pi/2 sin(pi t / T): 0 -> 90 degrees at T/2 -> 0, about the centre.
    const std::string theta = "(1.5707963267948966 * sin(3.141592653589793 * t / 1e-3))";
    s.boundary_conditions.push_back(test::condition(
      "all", dynamics::BoundaryKind::displacement,
      "0.04 + (x - 0.04) * cos" + theta + " - (y - 0.02) * sin" + theta + " - x",
      "0.02 + (x - 0.04) * sin" + theta + " + (y - 0.02) * cos" + theta + " - y"));
    dynamics::ExplicitSolver solver(model, std::move(s));
    double worst = 0, angle = 0;
    std::vector<double> strain, stress;
    const auto steps = std::size_t(1e-3 / 5e-7 + 0.5);
    for (std::size_t n = 0; n < steps; ++n)
      {
        solver.step(false);
        if (n % 50 == 0 || n + 1 == steps)
          {
            solver.cell_fields(strain, stress);
            for (const double x : stress)
              worst = std::max(worst, std::abs(x));
            angle = std::max(angle, 1.5707963267948966 * std::sin(3.141592653589793 * solver.time() / 1e-3));
          }
      }
    return {worst, angle};
  }
} // namespace

TEST(FiniteRotation, RigidRotationOf90DegreesAndBackCarriesNoStress)
{
  const auto [corotational, angle] = rotate(dynamics::Kinematics::corotational);
  const auto [small_strain, angle2] = rotate(dynamics::Kinematics::small_strain);
  test::report("rigid rotation to %.1f deg and back: max |stress|/E = %.2e (co-rotational), "
               "%.2e (small strain)", angle * 180 / M_PI, corotational / E, small_strain / E);
  EXPECT_GT(angle, 0.999 * M_PI / 2); // the 90 degrees were reached
  // The bound: round-off of the polar decomposition (~1e-16 relative on
  // strains of a unit-sized F) times E, far below 1e-8 E.
  EXPECT_LT(corotational / E, 1e-8);
  // Small strain measures (cos 90 - 1) = -1 as strain at 90 degrees: stress ~ E.
  EXPECT_GT(small_strain / E, 0.1);
  (void)angle2;
}

// A hinge: two triangles share one interface edge whose far point is broken (in
// tension: a pre-cracked point) and whose other point is intact; cell A turns rigidly about the intact point. The
// broken point acts as contact of face B's point against face A, so its normal
// jump must be the signed distance of B's point from face A's current line,
// closure (negative) when A turns into B and opening when it turns away, at any
// angle. The mid-plane of the two faces (what an intact edge uses) reads
// -+2 L sin(theta/2) here, the length of the jump, and flips once the faces have
// turned more than 180 deg apart: at R6's slit tip it read a 90 um opening as
// closure and k_t inverted a cell (doc/reproduction/R6.md).
TEST(FiniteRotation, ABrokenPointOfAHingeReadsFaceBAgainstFaceA)
{
  const double L    = 1e-3;
  const auto   base = two_cells_on_a_diagonal(L);
  ASSERT_EQ(base.n_interface_points, 2u);
  const double kt = 100 * E / h, Le = std::sqrt(2.0) * L; // the shared edge: the diagonal
  int          closures = 0, openings = 0;
  for (const unsigned far : {0u, 1u})
    for (const double degrees : {-150.0, -90.0, -20.0, -1.0, 1.0, 20.0, 90.0, 150.0})
      {
        auto m = base;
        m.initially_broken.assign(2, 0);
        m.initially_broken[far] = 1;
        const unsigned hinge    = 1 - far;
        const unsigned a_far = m.point_nodes[2 * far], b_far = m.point_nodes[2 * far + 1];
        const unsigned a_hinge = m.point_nodes[2 * hinge];
        const double  *X       = m.reference_position.data();
        const double   th = degrees * M_PI / 180, c = std::cos(th), s = std::sin(th);
        // Cell A (the one holding a_far) turns by theta about its hinge node.
        std::vector<double> u0(2 * m.n_nodes, 0.0);
        for (std::size_t cell = 0; cell < m.n_cells; ++cell)
          {
            const unsigned *cn = &m.cell_nodes[3 * cell];
            if (cn[0] != a_far && cn[1] != a_far && cn[2] != a_far)
              continue;
            for (int k = 0; k < 3; ++k)
              {
                const unsigned n  = cn[k];
                const double   dx = X[2 * n] - X[2 * a_hinge], dy = X[2 * n + 1] - X[2 * a_hinge + 1];
                u0[2 * n]         = c * dx - s * dy - dx;
                u0[2 * n + 1]     = s * dx + c * dy - dy;
              }
          }
        dynamics::SolverSettings settings;
        settings.kinematics           = dynamics::Kinematics::corotational;
        settings.end_time             = 1e-6;
        settings.initial_displacement = u0;
        // One step, as a run reads its state after steps; a tiny one, so that the
        // closed penalty (k_t on up to an edge of closure) moves nothing measurable.
        settings.time_step       = 1e-16;
        settings.force_time_step = true;
        dynamics::ExplicitSolver solver(m, std::move(settings));
        solver.step(false);
        const auto &u = solver.displacement();
        auto at = [&](const unsigned n, const int k) { return X[2 * n + k] + u[2 * n + k]; };
        // The frame expected: face A's, from its two nodes.
        const unsigned a0 = m.point_nodes[0], a1 = m.point_nodes[2];
        const double   tx = at(a1, 0) - at(a0, 0), ty = at(a1, 1) - at(a0, 1);
        const double   nx = ty / std::hypot(tx, ty), ny = -tx / std::hypot(tx, ty);
        const double jx = at(b_far, 0) - at(a_far, 0), jy = at(b_far, 1) - at(a_far, 1);
        const double gap = jx * nx + jy * ny, slip = -jx * ny + jy * nx;
        std::vector<double> jump, traction;
        solver.interface_fields(jump, traction);
        // Round-off of positions of size L: 1e-12 L.
        EXPECT_NEAR(jump[2 * far], gap, 1e-12 * L) << degrees << " deg, far point " << far;
        EXPECT_NEAR(jump[2 * far + 1], slip, 1e-12 * L) << degrees << " deg";
        // B's point lies |sin theta| Le off face A's turned line.
        EXPECT_NEAR(std::abs(gap), Le * std::abs(s), 1e-9 * Le) << degrees << " deg";
        if (gap < 0)
          {
            ++closures;
            // Closed: the penalty k_t of the thesis's compressive branch (Eq 5-8).
            EXPECT_NEAR(traction[2 * far], kt * gap, 1e-9 * kt * std::abs(gap));
          }
        else
          {
            ++openings;
            EXPECT_EQ(traction[2 * far], 0.0); // a broken point carries no tension
          }
        // The intact hinge point has (almost) no jump: A turned about it.
        EXPECT_NEAR(jump[2 * hinge], 0.0, 1e-9 * L);
      }
  EXPECT_EQ(closures, 8); // each angle closes for one sense of turning
  EXPECT_EQ(openings, 8);
}

TEST(FiniteRotation, ASpinningPairKeepsItsMomentAndEnergyForAnyStiffnessRatio)
{
  // Two triangles (a 2 x 1 mm rectangle cut on its diagonal) joined by elastic
  // springs, spun at 2e5 rad/s for 10 turns: nothing acts from outside, so the
  // angular momentum about the centre and the energy must stay. The springs'
  // pair of forces +-A (T_n n + T_s s) has the torque j x F = -M per edge, M =
  // sum_p A (T_s delta_n - T_n delta_s), zero only when the jump is along the
  // traction (k_s = k_t); the frame's couple (explicit_solver.cc
  // add_frame_couples) cancels it. Before it, k_s = 0.4 k_t multiplied the
  // moment by 1e5 and the energy books failed by 100 % in 10 turns; R6 runs
  // k_s = 0.496 k_t. The hinge case (one point of the diagonal pre-cracked, the
  // frame then face A's own tangent) puts the couple on face A's nodes alone.
  const double L    = 1e-3, w = 2e5, period = 2 * M_PI / w;
  auto         mesh = test::rectangle(1, 1, 2 * L, L, true);
  model::ModelSpec spec;
  spec.thickness = 0.01;
  spec.regions   = {test::region("body", model::RegionType::breakable, E, 0.25, 2500)};
  struct Case
  {
    double ratio;
    bool   hinge;
  };
  for (const Case c : {Case{1.0, false}, Case{0.4, false}, Case{0.1, false}, Case{0.4, true}})
    {
      spec.interface_materials = {
        {"body", "body", test::springs(0.1 * E / h, c.ratio * 0.1 * E / h)}};
      auto m = model::build_model(mesh, spec);
      ASSERT_EQ(m.n_interface_points, 2u);
      if (c.hinge)
        m.initially_broken[0] = 1;
      dynamics::SolverSettings settings;
      settings.kinematics    = dynamics::Kinematics::corotational;
      settings.end_time      = 1;
      settings.safety_factor = 0.2;
      settings.initial_velocity[0].emplace("-2e5 * (y - 0.0005)");
      settings.initial_velocity[1].emplace("2e5 * (x - 0.001)");
      dynamics::ExplicitSolver solver(m, std::move(settings));
      const auto &u = solver.displacement(), &v = solver.velocity();
      auto moment = [&] {
        double H = 0;
        for (std::size_t i = 0; i < m.n_nodes; ++i)
          {
            const double x = m.reference_position[2 * i] + u[2 * i] - L;
            const double y = m.reference_position[2 * i + 1] + u[2 * i + 1] - 0.5 * L;
            H += m.mass[i] * (x * v[2 * i + 1] - y * v[2 * i]);
          }
        return H;
      };
      solver.step(true);
      const double H0 = moment();
      double       worst_moment = 0, worst_energy = 0, widest = 0;
      for (std::size_t n = 1; solver.time() < 10 * period; ++n)
        {
          const bool measure = n % 500 == 0;
          solver.step(measure);
          if (measure)
            {
              worst_moment = std::max(worst_moment, std::abs(moment() / H0 - 1));
              worst_energy = std::max(worst_energy, solver.measurements().energy_error);
            }
          if (c.hinge) // the broken point's faces open: the hinge is exercised
            for (int d = 0; d < 2; ++d)
              widest = std::max(widest, std::abs(u[m.point_nodes[1] * 2 + d] -
                                                 u[m.point_nodes[0] * 2 + d]));
        }
      test::report("pair spun at 2e5 rad/s for 10 turns, k_s/k_t = %.1f%s: angular momentum "
                   "within %.2e, energy error <= %.2e", c.ratio,
                   c.hinge ? ", one point broken (hinge)" : "", worst_moment, worst_energy);
      // Round-off: 1e-15..3e-15 measured; 1e-12 leaves room, the uncancelled
      // torque made it O(1).
      EXPECT_LT(worst_moment, 1e-12);
      // Without the couple: moment x1e5 (hinge x6e3), books 100 %; with face B's
      // nodes given half of a hinge's couple: moment x32, books 100 %.
      if (!c.hinge)
        // The central difference's error on the interface's vibration at Safety
        // factor 0.2 (omega dt ~ 0.4): 3.3e-5, 9.7e-6, 2.6e-6 at 0.2, 0.1, 0.05.
        EXPECT_LT(worst_energy, 1e-4);
      else
        {
          // The broken point's closure spring switches on and off as its faces
          // swing (a kink in the force): the error is then not of second order,
          // 1.3e-4, 1.6e-4, 2.9e-5 at Safety factor 0.2, 0.1, 0.05.
          EXPECT_LT(worst_energy, 1e-3);
          test::report("  hinge: largest jump of the broken point %.2e m", widest);
          EXPECT_GT(widest, 1e-3 * L);
        }
    }
}

TEST(FiniteRotation, AReleasedPairBooksWhatItsLawHeldInTheBooksFrame)
{
  // A pre-cracked edge (both points failed in tension: a pair) whose face B has
  // slid 0.3 of the edge along it and pressed into face A, while cell A has turned
  // 40 deg about the edge's midpoint: contact takes the edge over at once and the
  // law's stored energy is booked as dissipated. The booking must read the jump
  // in the frame the books read it in, the pair's own (booked in face A's frame,
  // where new pairs were once judged, R6's N = 14 run at Safety factor 0.4 created
  // 9e-4 of its energy in two such releases; here 12.0 J against 41.2 J held).
  const double L  = 1e-3;
  const double kt = 100 * E / h;
  auto         m  = two_cells_on_a_diagonal(L);
  ASSERT_EQ(m.n_interface_points, 2u);
  m.initially_broken.assign(2, 1);
  const double *X  = m.reference_position.data();
  const unsigned a0 = m.point_nodes[0], b0 = m.point_nodes[1], a1 = m.point_nodes[2],
                 b1 = m.point_nodes[3];
  const double Tx = X[2 * a1] - X[2 * a0], Ty = X[2 * a1 + 1] - X[2 * a0 + 1];
  const double Le = std::hypot(Tx, Ty), tx = Tx / Le, ty = Ty / Le, nx = ty, ny = -tx;
  const double cx = 0.5 * (X[2 * a0] + X[2 * a1]), cy = 0.5 * (X[2 * a0 + 1] + X[2 * a1 + 1]);
  const double th = 40 * M_PI / 180, c = std::cos(th), s = std::sin(th);
  std::vector<double> u0(2 * m.n_nodes, 0.0);
  for (std::size_t cell = 0; cell < m.n_cells; ++cell)
    {
      const unsigned *cn  = &m.cell_nodes[3 * cell];
      const bool      isA = cn[0] == a0 || cn[1] == a0 || cn[2] == a0;
      for (int k = 0; k < 3; ++k)
        {
          const unsigned n  = cn[k];
          const double   dx = X[2 * n] - cx, dy = X[2 * n + 1] - cy;
          if (isA) // turned about the edge's midpoint
            u0[2 * n] = c * dx - s * dy - dx, u0[2 * n + 1] = s * dx + c * dy - dy;
          else // slid along the edge, pressed 2e-3 of it into A (against n, A to B)
            u0[2 * n]     = 0.3 * Le * tx - 2e-3 * Le * nx,
            u0[2 * n + 1] = 0.3 * Le * ty - 2e-3 * Le * ny;
        }
    }
  // What the books hold: each point's closure k_t dn^2 / 2 in the mid-plane frame.
  auto at = [&](const unsigned n, const int k) { return X[2 * n + k] + u0[2 * n + k]; };
  const double mx = 0.5 * (at(a1, 0) + at(b1, 0) - at(a0, 0) - at(b0, 0));
  const double my = 0.5 * (at(a1, 1) + at(b1, 1) - at(a0, 1) - at(b0, 1));
  const double fx = my / std::hypot(mx, my), fy = -mx / std::hypot(mx, my);
  const double ax = at(a1, 0) - at(a0, 0), ay = at(a1, 1) - at(a0, 1);
  const double gx = ay / std::hypot(ax, ay), gy = -ax / std::hypot(ax, ay);
  double       held = 0, opening_in_a = -1;
  for (const unsigned p : {0u, 1u})
    {
      const unsigned a = m.point_nodes[2 * p], b = m.point_nodes[2 * p + 1];
      const double   jx = u0[2 * b] - u0[2 * a], jy = u0[2 * b + 1] - u0[2 * a + 1];
      const double   dn = jx * fx + jy * fy;
      held += dn < 0 ? m.point_area[p] * 0.5 * kt * dn * dn : 0.0;
      opening_in_a = std::max(opening_in_a, jx * gx + jy * gy);
    }
  ASSERT_GT(held, 0.0);
  ASSERT_GT(opening_in_a, 0.05 * Le); // face A's frame would read it as separated
  dynamics::SolverSettings settings;
  settings.kinematics           = dynamics::Kinematics::corotational;
  settings.contact              = true;
  settings.end_time             = 1e-6;
  settings.initial_displacement = u0;
  settings.time_step            = 1e-16; // the booking, not the motion
  settings.force_time_step      = true;
  dynamics::ExplicitSolver solver(m, std::move(settings));
  solver.step(false);
  test::report("released pair: booked %.6e J, its law held %.6e J in the mid-plane frame",
               solver.released_interface_energy(), held);
  // Both from the same positions; round-off of dn (1e-12 of the edge) squared.
  EXPECT_NEAR(solver.released_interface_energy(), held, 1e-9 * held);
}

TEST(FiniteRotation, AFormingHingeKeepsTheFrameItHad)
{
  // Cell A turned 20 deg about the edge's v0 node, both points intact: the far
  // point (v1) is stretched far beyond delta_ut and fails in tension in the first
  // step, which makes the edge a hinge, whose base is face A's own tangent. Its
  // frame must not jump: from the second step on it is face A's tangent turned by
  // the angle it had from the mid-plane (10 deg, half the faces' relative turn), so
  // that the jumps of both points read as before. (Switching the frame outright
  // read a forming hinge's point 10 deg off at once: in R6's N = 14 run at Safety
  // factor 0.2, 7.3e-4 J of closure energy appeared without work.)
  const double L = 1e-3;
  const auto   m = two_cells_on_a_diagonal(L);
  ASSERT_EQ(m.n_interface_points, 2u);
  const double  *X  = m.reference_position.data();
  const unsigned a0 = m.point_nodes[0], b0 = m.point_nodes[1], a1 = m.point_nodes[2],
                 b1 = m.point_nodes[3];
  const double th = 20 * M_PI / 180, c = std::cos(th), s = std::sin(th);
  std::vector<double> u0(2 * m.n_nodes, 0.0);
  for (std::size_t cell = 0; cell < m.n_cells; ++cell)
    {
      const unsigned *cn = &m.cell_nodes[3 * cell];
      if (cn[0] != a0 && cn[1] != a0 && cn[2] != a0)
        continue;
      for (int k = 0; k < 3; ++k)
        {
          const unsigned n  = cn[k];
          const double   dx = X[2 * n] - X[2 * a0], dy = X[2 * n + 1] - X[2 * a0 + 1];
          u0[2 * n] = c * dx - s * dy - dx, u0[2 * n + 1] = s * dx + c * dy - dy;
        }
    }
  dynamics::SolverSettings settings;
  settings.kinematics           = dynamics::Kinematics::corotational;
  settings.end_time             = 1e-6;
  settings.initial_displacement = u0;
  settings.time_step            = 1e-16; // nothing moves measurably
  settings.force_time_step      = true;
  dynamics::ExplicitSolver solver(m, std::move(settings));
  const auto &u = solver.displacement();
  auto at = [&](const unsigned n, const int k) { return X[2 * n + k] + u[2 * n + k]; };
  // The frames by hand: the mid-plane's and face A's.
  auto normal_of = [&](const double tx, const double ty, double &nx, double &ny) {
    nx = ty / std::hypot(tx, ty), ny = -tx / std::hypot(tx, ty);
  };
  double mx, my, ax, ay;
  normal_of(0.5 * (at(a1, 0) + at(b1, 0) - at(a0, 0) - at(b0, 0)),
            0.5 * (at(a1, 1) + at(b1, 1) - at(a0, 1) - at(b0, 1)), mx, my);
  normal_of(at(a1, 0) - at(a0, 0), at(a1, 1) - at(a0, 1), ax, ay);
  ASSERT_NEAR(mx * ax + my * ay, std::cos(th / 2), 1e-12); // the frames differ by 10 deg
  std::vector<double> jump, traction;
  for (int step = 0; step < 3; ++step)
    {
      solver.step(false);
      ASSERT_EQ(int(solver.history(1).broken), int(laws::failed_in_tension));
      ASSERT_EQ(int(solver.history(0).broken), int(laws::intact));
      solver.interface_fields(jump, traction);
      const double jx = at(b1, 0) - at(a1, 0), jy = at(b1, 1) - at(a1, 1);
      // Round-off of positions of size L: 1e-12 L.
      EXPECT_NEAR(jump[2], jx * mx + jy * my, 1e-12 * L) << "step " << step;
      EXPECT_NEAR(jump[3], -jx * my + jy * mx, 1e-12 * L) << "step " << step;
    }
  test::report("forming hinge: far point's jump (%.4e, %.4e) m in the frame it had; in face "
               "A's it would read (%.4e, %.4e) m",
               jump[2], jump[3], (at(b1, 0) - at(a1, 0)) * ax + (at(b1, 1) - at(a1, 1)) * ay,
               -(at(b1, 0) - at(a1, 0)) * ay + (at(b1, 1) - at(a1, 1)) * ax);
}
