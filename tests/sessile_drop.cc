// The sessile drop of prm/sessile_drop.prm, shortened: a hemisphere
// (R = 1 mm, rho 1000 kg/m^3, mu 1 Pa s, sigma 0.07 N/m, in air of
// 1 kg/m^3 and 0.01 Pa s) on an elastic substrate (E = 1e8 Pa), two-way
// coupled, axisymmetric, the balanced curvature form with the 90 degree
// contact angle.
//
// Without gravity the hemisphere is the static solution and the load on the
// substrate is zero: the Laplace push on the wetted area, 2 pi sigma R, and
// the pull of the contact line cancel. Their discrete difference must be
// below 1e-3 of the push with the band at R/32 and fall by more than two
// from R/16 to R/32 (when the pull lost the tails of the profile it was
// 2e-3 of the push at every resolution); the largest speed must fall under
// the refinement and stay below 1e-3 sigma/mu. Under gravity, 30 steps
// of 0.5 ms (15 ms, about one viscous-capillary time mu R / sigma) with
// the band at R/16: the load must be the fluid's weight within 0.5 %
// (doc/coupling.md, section 8). Each step starts from the extrapolated state
// and solves with the direct solver's factors of an earlier step while they
// reduce the residual tenfold per update (Newton/Reuse Jacobian).

#include <deal.II/base/numbers.h>

#include <impinge/solver/simulator.h>

#include <array>
#include <cmath>
#include <sstream>

#include "tests.h"

using namespace dealii;
using namespace impinge;
using impinge_tests::check;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  out << std::setprecision(3);

  const double sigma = 0.07, mu = 1., R = 1e-3;
  const double push = 2. * numbers::PI * sigma * R;

  std::array<double, 2> load, speed;
  for (const unsigned int level : {2u, 3u})
    {
      Parameters::All  parameters;
      ParameterHandler prm;
      parameters.read_from_string(
        impinge_tests::sessile_drop_input(false, level, 1e-4, 1e-3), prm);
      Simulator sim(parameters, MPI_COMM_WORLD);
      sim.run();
      const auto &q     = sim.statistics().last;
      load[level - 2]   = std::abs(q.loads.on_solid[1]);
      speed[level - 2]  = q.max_fluid_speed;
      const double band = R / (4 << level);
      out << "zero gravity, band R/" << std::lround(R / band)
          << ": liquid volume conserved to 1e-5: "
          << check(sim.statistics().max_volume_drift < 1e-5) << '\n';
    }
  out << "zero gravity: load / Laplace push below 1e-3 with the band at "
         "R/32: "
      << check(load[1] < 1e-3 * push)
      << ", falls more than twice from R/16: " << check(load[1] < 0.5 * load[0])
      << '\n'
      << "zero gravity: largest speed below 1e-3 sigma/mu with the band at "
         "R/32: "
      << check(speed[1] < 1e-3 * sigma / mu)
      << ", smaller than with the band at R/16: " << check(speed[1] < speed[0])
      << '\n';

  {
    Parameters::All  parameters;
    ParameterHandler prm;
    parameters.read_from_string(
      impinge_tests::sessile_drop_input(true, 2, 5e-4, 0.015), prm);
    Simulator sim(parameters, MPI_COMM_WORLD);
    sim.run();
    const auto  &q = sim.statistics().last;
    const double weight =
      10. * (1000. * sim.statistics().initial_liquid_volume +
             1. * (numbers::PI * 2.5e-3 * 2.5e-3 * 2.5e-3 -
                   sim.statistics().initial_liquid_volume));
    out << "gravity, band R/16, 15 ms: load / fluid weight within 0.5 %: "
        << check(std::abs(-q.loads.on_solid[1] / weight - 1.) < 5e-3)
        << ", liquid volume conserved to 1e-5: "
        << check(sim.statistics().max_volume_drift < 1e-5) << '\n';
  }
}
