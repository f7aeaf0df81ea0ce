// With BDF2, each step's Newton iteration starts from the state extrapolated
// linearly from the last two time levels (<Newton/Extrapolated initial
// guess>, the default) instead of from the last level; with "always" the
// other schemes do the same. The guess changes the path, not the answer:
// the coupled drop on the soft substrate (tests.h), adapted every second
// step so that the extrapolation also runs on transferred levels, is run
// with and without it, 10 steps with BDF2 ("true") and 5 with backward Euler
// ("always"), and 5 with backward Euler from the quadratic through the last
// three levels ("quadratic", carried through two adaptations). The point
// values (u, v, p at nine points in the drop, the gas and the substrate), the
// liquid volume and the solid's kinetic energy must agree to 1e-6 of their
// scale (Newton stops at 1e-8 of the reference residual), and the
// extrapolated guess must need fewer Newton iterations in all. The quadratic
// guess's weights must reproduce a quadratic in time exactly on unequal
// steps (and give 3, -3, 1 on equal ones).

#include <deal.II/base/mpi.h>

#include <impinge/core/extrapolation.h>
#include <impinge/core/types.h>
#include <impinge/solver/simulator.h>

#include <cmath>
#include <sstream>
#include <string>

#include "tests.h"

using namespace dealii;
using namespace impinge;
using impinge_tests::check;

namespace
{
  /** @p scheme: BDF2 or backward Euler (theta = 1); @p guess: the value
   * of <Newton/Extrapolated initial guess>. */
  impinge_tests::DropRun
  run(const bool bdf2, const std::string &guess)
  {
    const bool         extrapolate = guess != "false";
    std::ostringstream rest;
    rest << "subsection Time stepping\n  set Scheme = "
         << (bdf2 ? "BDF2" : "theta\n  set Theta = 1") << "\n"
         << "  set End time = " << (bdf2 ? 0.2 : 0.1) << "\nend\n"
         << "subsection Mesh refinement\n  set Refinement interval = 2\nend\n"
         << "subsection Linear solver\n  set Method = direct\nend\n"
         << "subsection Newton\n  set Extrapolated initial guess = " << guess
         << "\nend\n";
    return impinge_tests::run_drop_with_points(
      rest.str(),
      std::string(bdf2 ? "bdf2_" : "theta_") +
        (extrapolate ? guess : "last_level"));
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  out << std::setprecision(4);

  // x(t) = 2 - t + 3 t^2 at t = -1.5, -0.5, 0 (steps 1 and 0.5), and at
  // t = 0.25 from them.
  {
    const auto   x     = [](const double t) { return 2. - t + 3. * t * t; };
    const auto   w     = quadratic_extrapolation_weights(0.25, 0.5, 1.);
    const auto   e     = quadratic_extrapolation_weights(1., 1., 1.);
    const double guess = w[0] * x(0.) + w[1] * x(-0.5) + w[2] * x(-1.5);
    out << "quadratic weights exact for a quadratic on unequal steps: "
        << check(std::abs(guess - x(0.25)) < 1e-13 * std::abs(x(0.25)))
        << "\nequal steps give 3, -3, 1: "
        << check(std::abs(e[0] - 3.) < 1e-14 && std::abs(e[1] + 3.) < 1e-14 &&
                 std::abs(e[2] - 1.) < 1e-14)
        << '\n';
  }

  for (const std::string guess : {"true", "always", "quadratic"})
    {
      const bool bdf2 = guess == "true";
      const auto a = run(bdf2, guess), b = run(bdf2, "false");
      out << (bdf2 ? "BDF2" : "backward Euler") << ", guess = " << guess
          << '\n';
      const auto points = impinge_tests::compare_drop_runs(out, a, b);
      out << "fewer Newton iterations from the extrapolated guess: "
          << check(a.stats.newton_iterations < b.stats.newton_iterations)
          << '\n';
      // The counts themselves depend on round-off near the tolerance; they
      // go to the terminal, not into the compared output.
      if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
        std::cout << (bdf2 ? "BDF2" : "backward Euler") << ", " << guess
                  << ": Newton iterations: extrapolated "
                  << a.stats.newton_iterations << ", from the last level "
                  << b.stats.newton_iterations << "; largest point difference "
                  << points.largest << " of " << points.scale << std::endl;
    }
}
