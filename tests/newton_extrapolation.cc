// With BDF2, each step's Newton iteration starts from the state extrapolated
// linearly from the last two time levels (<Newton/Extrapolated initial
// guess>, the default) instead of from the last level; with "always" the
// other schemes do the same. The guess changes the path, not the answer:
// the coupled drop on the soft substrate (tests.h), adapted every second
// step so that the extrapolation also runs on transferred levels, is run
// with and without it, 10 steps with BDF2 ("true") and 5 with backward Euler
// ("always"). The point values (u, v, p at nine points in the drop, the gas
// and the substrate), the liquid volume and the solid's kinetic energy must
// agree to 1e-6 of their scale (Newton stops at 1e-8 of the reference
// residual), and the extrapolated guess must need fewer Newton iterations in
// all.

#include <deal.II/base/mpi.h>

#include <impinge/core/types.h>
#include <impinge/solver/simulator.h>

#include <cmath>
#include <sstream>
#include <string>

#include "tests.h"

using namespace dealii;
using namespace impinge;
using impinge_tests::agree;
using impinge_tests::check;

namespace
{
  struct Result
  {
    RunStatistics       stats;
    std::vector<double> points;
    double              time = 0.;
  };

  /** @p scheme: BDF2 or backward Euler (theta = 1); @p guess: the value
   * of <Newton/Extrapolated initial guess>. */
  Result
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
         << "\nend\n"
         << "subsection Output\n  set Directory = "
         << (bdf2 ? "bdf2_" : "theta_")
         << (extrapolate ? "extrapolated" : "last_level") << "\n"
         << "  set Progress = false\n"
         << "  set Points = 0.1, 0; 0.2, 0.3; 0.05, 0.45; 0.3, 0.1; "
            "0.6, 0.6; 0.9, 0.9; 0.4, -0.1; 0.15, -0.35; 0.8, -0.45\nend\n";
    return impinge_tests::run_drop_on_soft_substrate(
      rest.str(), [](const Simulator &sim) {
        return Result{sim.statistics(), sim.point_values(), sim.time()};
      });
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  out << std::setprecision(4);

  for (const bool bdf2 : {true, false})
    {
      const Result a = run(bdf2, bdf2 ? "true" : "always"),
                   b = run(bdf2, "false");

      const auto points = impinge_tests::largest_difference(a.points, b.points);
      const auto &la = a.stats.last, &lb = b.stats.last;

      out << (bdf2 ? "BDF2, guess = true" : "backward Euler, guess = always")
          << '\n'
          << "both runs: " << a.stats.steps << " and " << b.stats.steps
          << " steps to t = " << a.time << " and " << b.time << " s\n"
          << "liquid volume " << lb.liquid_volume
          << " m^3, solid kinetic energy " << lb.kinetic_energy << " J\n"
          << "u, v, p at the nine points agree to 1e-6 of their scale: "
          << check(points.within(1e-6)) << '\n'
          << "liquid volume agrees to 1e-6: "
          << check(agree(
               la.liquid_volume, lb.liquid_volume, lb.liquid_volume, 1e-6))
          << '\n'
          << "solid kinetic energy agrees to 1e-6: "
          << check(agree(
               la.kinetic_energy, lb.kinetic_energy, lb.kinetic_energy, 1e-6))
          << '\n'
          << "fewer Newton iterations from the extrapolated guess: "
          << check(a.stats.newton_iterations < b.stats.newton_iterations)
          << '\n';
      // The counts themselves depend on round-off near the tolerance; they
      // go to the terminal, not into the compared output.
      if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
        std::cout << (bdf2 ? "BDF2" : "backward Euler")
                  << ": Newton iterations: extrapolated "
                  << a.stats.newton_iterations << ", from the last level "
                  << b.stats.newton_iterations << "; largest point difference "
                  << points.largest << " of " << points.scale << std::endl;
    }
}
