// The static contact angle (Fluid/Contact angle) on the sessile drop of
// prm/sessile_drop.prm without gravity: drops of 1 mm radius sitting on the
// elastic substrate as spherical caps of 60 and 120 degrees (centre at
// y = -R cos theta), two-way coupled, axisymmetric, the balanced curvature
// form.
//
// With the matching contact angle the cap is the static solution: its
// largest speed must stay below 1e-3 sigma/mu with the band at R/32 and be
// smaller than at R/16, and the load on the substrate (the Laplace push on
// the wetted area, 2 pi sigma R sin^2 theta, less the pull of the contact
// line, 2 pi R sin theta sigma sin theta) must be below 3e-3 of the push.
// The same cap under the 90 degree condition is not in equilibrium: its
// contact line pulls with sigma instead of sigma sin theta, a load of
// 2 pi R sin theta sigma (1 - sin theta) (0.15 of the push at 60 degrees;
// within 15 %: it is 1.03 of it after two steps and grows as the cap
// starts to move), and its largest speed is more than ten times the
// matched one's. From the hemisphere the 60 degree condition spreads the drop
// and the 120 degree condition draws it in: after 20 ms the liquid's centroid
// is lower, resp. higher, than the hemisphere's under 90 degrees by more
// than 1 % of R, and the wetted radius larger, resp. smaller. The liquid
// volume is conserved to 1e-5 in every run.

#include <deal.II/base/numbers.h>

#include <impinge/solver/simulator.h>

#include <cmath>
#include <sstream>

#include "tests.h"

using namespace dealii;
using namespace impinge;
using impinge_tests::check;

namespace
{
  struct Result
  {
    double load, speed, centroid, wetted, drift;
  };

  Result
  run(const std::string &input)
  {
    Parameters::All  parameters;
    ParameterHandler prm;
    parameters.read_from_string(input, prm);
    Simulator sim(parameters, MPI_COMM_WORLD);
    sim.run();
    const auto &q = sim.statistics().last;
    return {q.loads.on_solid[1],
            q.max_fluid_speed,
            q.centroid_y,
            q.wetted_radius,
            sim.statistics().max_volume_drift};
  }

  std::string
  angle(const double degrees, const std::string &more = "")
  {
    std::ostringstream s;
    s << "  set Contact angle = " << degrees << '\n' << more;
    return s.str();
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  out << std::setprecision(3);
  using impinge_tests::sessile_drop_input;

  const double sigma = 0.07, mu = 1., R = 1e-3;
  bool         conserved = true;

  for (const double theta_deg : {60., 120.})
    {
      const double theta = theta_deg * numbers::PI / 180.;
      const double y     = -R * std::cos(theta);
      const double push =
        2. * numbers::PI * sigma * R * std::sin(theta) * std::sin(theta);
      const Result coarse =
        run(sessile_drop_input(false, 2, 1e-4, 1e-3, angle(theta_deg), y));
      const Result fine =
        run(sessile_drop_input(false, 3, 1e-4, 1e-3, angle(theta_deg), y));
      const Result right_angle =
        run(sessile_drop_input(false, 3, 1e-4, 1e-3, angle(90.), y));
      conserved = conserved && coarse.drift < 1e-5 && fine.drift < 1e-5 &&
                  right_angle.drift < 1e-5;
      const double deficit =
        2. * numbers::PI * R * std::sin(theta) * sigma * (1. - std::sin(theta));
      // The figures behind the checks, on the console (not compared).
      if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
        std::cout << theta_deg << " degrees: speed R/16 " << coarse.speed
                  << ", R/32 " << fine.speed << " m/s, load / push "
                  << fine.load / push << "; under 90 degrees: speed "
                  << right_angle.speed << " m/s, -load / excess "
                  << -right_angle.load / deficit << std::endl;
      out << theta_deg << " degree cap, matching angle, band R/32: speed "
          << "below 1e-3 sigma/mu: " << check(fine.speed < 1e-3 * sigma / mu)
          << ", smaller than at R/16: " << check(fine.speed < coarse.speed)
          << ", load / Laplace push below 3e-3: "
          << check(std::abs(fine.load) < 3e-3 * push) << '\n'
          << theta_deg << " degree cap under 90 degrees, band R/32: speed "
          << "more than 10 times the matched: "
          << check(right_angle.speed > 10. * fine.speed)
          << ", load the pull's excess within 15 %: "
          << check(std::abs(-right_angle.load / deficit - 1.) < 0.15) << '\n';
    }

  // From the hemisphere, 40 steps of 0.5 ms with the band at R/16; the
  // mobility of the regularisation, which moves the contact line, is raised
  // to 1e-2 m/s.
  const std::string fast = "  set Mobility = 1e-2\n";
  const Result      hemisphere =
    run(sessile_drop_input(false, 2, 5e-4, 0.02, angle(90., fast)));
  const Result spreads =
    run(sessile_drop_input(false, 2, 5e-4, 0.02, angle(60., fast)));
  const Result draws_in =
    run(sessile_drop_input(false, 2, 5e-4, 0.02, angle(120., fast)));
  conserved = conserved && hemisphere.drift < 1e-5 && spreads.drift < 1e-5 &&
              draws_in.drift < 1e-5;
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "hemisphere, 20 ms: centroid / R 90 degrees "
              << hemisphere.centroid / R << ", 60 " << spreads.centroid / R
              << ", 120 " << draws_in.centroid / R << "; wetted radius / R "
              << hemisphere.wetted / R << ", " << spreads.wetted / R << ", "
              << draws_in.wetted / R << std::endl;
  out << "hemisphere, 20 ms: 60 degrees lowers the centroid by more than "
         "0.01 R: "
      << check(spreads.centroid < hemisphere.centroid - 0.01 * R)
      << " and widens the wetted radius: "
      << check(spreads.wetted > hemisphere.wetted) << '\n'
      << "hemisphere, 20 ms: 120 degrees raises the centroid by more than "
         "0.01 R: "
      << check(draws_in.centroid > hemisphere.centroid + 0.01 * R)
      << " and narrows the wetted radius: "
      << check(draws_in.wetted < hemisphere.wetted) << '\n'
      << "liquid volume conserved to 1e-5 in every run: " << check(conserved)
      << '\n';
}
