// Inexact Newton updates (<Linear solver/Relative tolerance> = 1e-3, as in
// the two-way case files): FGMRES stops at 1e-3 of the Newton right-hand
// side instead of 1e-8, and the Newton iteration, not the linear solve,
// takes the residual to its tolerance. The coupled drop on the soft
// substrate (tests.h), backward Euler from the extrapolated guess,
// CFL-controlled steps, chord updates within a step, FGMRES under the block
// preconditioner, adapted every second step, is run with both tolerances.
// Checked: the same steps; u, v, p at nine points, the liquid volume and the
// solid's kinetic energy agree to 1e-6 of their scale (Newton stops at 1e-8
// of the reference residual); the inexact run took fewer FGMRES iterations.

#include <deal.II/base/mpi.h>

#include <impinge/core/types.h>
#include <impinge/solver/simulator.h>

#include <string>

#include "tests.h"

using namespace dealii;
using namespace impinge;
using impinge_tests::check;

namespace
{
  impinge_tests::DropRun
  run(const std::string &tolerance)
  {
    const std::string option =
      "subsection Newton\n  set Reuse Jacobian within step = true\nend\n"
      "subsection Linear solver\n  set Relative tolerance = " +
      tolerance + "\nend\n";
    return impinge_tests::run_drop_with_points(
      impinge_tests::cfl_drop_settings(2) + option, "tolerance_" + tolerance);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  out << std::setprecision(4);

  const auto inexact = run("1e-3"), exact = run("1e-8");
  const auto points = impinge_tests::compare_drop_runs(out, inexact, exact);
  out << "fewer FGMRES iterations with the inexact updates: "
      << check(inexact.stats.linear_iterations < exact.stats.linear_iterations)
      << '\n';
  // The counts depend on round-off near the tolerances; they go to the
  // terminal, not into the compared output.
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "1e-3: " << inexact.stats.newton_iterations << " updates, "
              << inexact.stats.linear_iterations
              << " FGMRES; 1e-8: " << exact.stats.newton_iterations
              << " updates, " << exact.stats.linear_iterations
              << " FGMRES; largest point difference " << points.largest
              << " of " << points.scale << std::endl;
}
