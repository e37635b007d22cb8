// cfm — Cohesive Fragment Model solver. SPDX-License-Identifier: LGPL-2.1-or-later
// Absorbing boundaries (BoundaryKind::absorbing: Lysmer-Kuhlemeyer dashpots rho c_P,
// rho c_S). A pulse is sent down a strip whose sides are rollers, so that it is an
// exact plane wave: a P wave (rollers in y, driven in x, speed sqrt(C11/rho)) or an
// S wave (rollers in x, driven in y, sqrt(C33/rho)). It meets the far end at
// normal incidence, where the dashpot has the wave's own impedance: a continuum
// would reflect nothing. The discrete strip reflects a little (the lattice's
// impedance differs from rho c at the pulse's shortest wavelengths): less than 2 %
// of the pulse's energy is the bound. Against it, a free far end keeps
// all of it (the test can fail), and the books close: work in = what is left +
// what the boundary took.
#include "../support/run_helpers.h"
#include "../support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace cfm;

namespace
{
  constexpr double E = 25.8e9, nu = 0.25, rho = 2650, L = 1.0, H = 0.02, v0 = 0.1;

  struct Outcome
  {
    double pulse_energy, left, absorbed, balance_error;
  };

  /// The strip driven at its left end by v(t) = v0 sin^2(pi t/T) for t < T (then
  /// held), the far end of `kind`; energies when the pulse has passed the far end.
  Outcome send_pulse(const bool shear, const dynamics::BoundaryKind far_end, const unsigned nx)
  {
    const auto       mesh = test::rectangle(nx, nx / 50, L, H);
    model::ModelSpec spec;
    spec.regions = {test::region("body", model::RegionType::elastic, E, nu, rho)};
    const auto model = model::build_model(mesh, spec);
    // The model's own 2-D modulus (plane stress or strain as it chose).
    const double modulus = shear ? model.cell_elasticity[2] : model.cell_elasticity[0];
    const double c       = std::sqrt(modulus / rho);
    const double T       = 0.1 * L / c; // the pulse is 0.1 m = 10 % of the strip long
    dynamics::SolverSettings s;
    s.end_time = 1.2 * L / c + T;
    const std::string Ts = std::to_string(T);
    const std::string pulse =
      std::to_string(v0) + " * (t < " + Ts + " ? sin(pi * t / " + Ts + ")^2 : 0)";
    const int along = shear ? 1 : 0; // the driven and the roller components
    s.boundary_conditions.push_back(test::condition("left", dynamics::BoundaryKind::velocity,
                                                    along == 0 ? pulse : "0",
                                                    along == 1 ? pulse : "0"));
    for (const char *side : {"top", "bottom"})
      s.boundary_conditions.push_back(test::condition(side, dynamics::BoundaryKind::displacement,
                                                      along == 1 ? "0" : "", along == 0 ? "0" : ""));
    s.boundary_conditions.push_back(test::condition("right", far_end));
    dynamics::ExplicitSolver solver(model, std::move(s));
    const auto n_steps = std::size_t(std::ceil((1.2 * L / c + T) / solver.time_step()));
    for (std::size_t k = 0; k < n_steps; ++k)
      solver.step(k + 1 == n_steps);
    const auto &r = solver.measurements();
    return {r.external_work, r.kinetic + r.bulk_elastic, r.absorbed, r.energy_error};
  }
} // namespace

TEST(AbsorbingBoundary, APlaneWaveAtNormalIncidenceLeavesWithoutReflection)
{
  for (const bool shear : {false, true})
    {
      test::report("%s wave, far end absorbing:", shear ? "S" : "P");
      test::report("  %6s %14s %14s %14s %12s", "nx", "pulse [J]", "reflected", "absorbed",
                   "balance");
      double previous = 1;
      for (const unsigned nx : {200u, 400u})
        {
          const auto o = send_pulse(shear, dynamics::BoundaryKind::absorbing, nx);
          const double reflected = o.left / o.pulse_energy;
          test::report("  %6u %14.6e %14.3e %14.6f %12.2e", nx, o.pulse_energy, reflected,
                       o.absorbed / o.pulse_energy, o.balance_error);
          EXPECT_LT(reflected, 0.02) << (shear ? "S" : "P") << ", nx " << nx; // the bound
          // The books: what the support put in is what is left plus what the
          // dashpots took, to the scheme's O(dt^2) (the run's own balance error).
          EXPECT_NEAR(o.left + o.absorbed, o.pulse_energy, 1e-3 * o.pulse_energy);
          EXPECT_LT(o.balance_error, 1e-3);
          // The reflection is the lattice's, at the pulse's short wavelengths: it
          // must fall as the mesh resolves the pulse better.
          EXPECT_LT(reflected, previous);
          previous = reflected;
        }
      // A free far end reflects the whole pulse (the test can fail).
      const auto   o         = send_pulse(shear, dynamics::BoundaryKind::free, 200);
      const double reflected = o.left / o.pulse_energy;
      test::report("  free far end: %.4f of the pulse stays", reflected);
      EXPECT_GT(reflected, 0.99);
    }
}

TEST(AbsorbingBoundary, ACylindricalPulseLeavesASquareWithAllSidesAbsorbing)
{
  // A blast in the middle of a 1 m square: the initial radial velocity v0
  // exp(-r^2/w^2) r/w (w = 0.1 m, 10 cells) sends a P wave out (and, off the axes, S waves from the
  // corners of the mesh's anisotropy). It meets every side at every angle of
  // incidence, where Lysmer's dashpots are exact only at normal incidence: their
  // reflected energy grows with the angle (Lysmer & Kuhlemeyer 1969: a few per cent
  // of a P wave below 60 deg). After 3 P-transit times of the half width the
  // waves have met the sides; what stays must be a small fraction, the free
  // square keeps it all.
  const auto       mesh = test::rectangle(100, 100, 1.0, 1.0);
  model::ModelSpec spec;
  spec.regions     = {test::region("body", model::RegionType::elastic, E, nu, rho)};
  const auto model = model::build_model(mesh, spec);
  const double cP  = std::sqrt(model.cell_elasticity[0] / rho);
  double       kept[2];
  for (const bool absorbing : {true, false})
    {
      dynamics::SolverSettings s;
      s.end_time = 3 * 0.5 / cP;
      const std::string g = "exp(-((x-0.5)^2+(y-0.5)^2)/0.01) / 0.1";
      s.initial_velocity[0].emplace("0.1 * (x-0.5) * " + g);
      s.initial_velocity[1].emplace("0.1 * (y-0.5) * " + g);
      for (const char *side : {"left", "right", "top", "bottom"})
        s.boundary_conditions.push_back(test::condition(
          side, absorbing ? dynamics::BoundaryKind::absorbing : dynamics::BoundaryKind::free));
      dynamics::ExplicitSolver solver(model, std::move(s));
      solver.step(true);
      const double start   = solver.measurements().initial_energy;
      const auto   n_steps = std::size_t(std::ceil(3 * 0.5 / cP / solver.time_step()));
      for (std::size_t k = 1; k < n_steps; ++k)
        solver.step(k + 1 == n_steps);
      const auto &r = solver.measurements();
      kept[absorbing] = (r.kinetic + r.bulk_elastic) / start;
      test::report("%s sides: %.4f of the blast's energy stays, %.4f absorbed, balance %.1e",
                   absorbing ? "absorbing" : "free", kept[absorbing], r.absorbed / start,
                   r.energy_error);
      // The free square's energy reads 0.14 % high: the kinetic energy of the
      // mid-step velocities is not the scheme's conserved energy, which differs
      // by O((omega dt)^2) of the pulse's shortest waves (4x larger with a pulse
      // half as wide, measured). Not the dashpots': with them the error is 1e-6.
      EXPECT_LT(r.energy_error, 5e-3);
    }
  // Measured 5e-4: the sides take 99.95 %. Lysmer's dashpots reflect more at
  // grazing incidence, which this pulse meets only near the corners; 1 % is the
  // bound of a boundary a wave study can rely on.
  EXPECT_LT(kept[1], 0.01);
  EXPECT_GT(kept[0], 0.99);
}
