// <Linear solver/Keep preconditioner>: the block preconditioner set up in
// one step serves the next steps on the same mesh while the time step and
// the FGMRES count stay close to those it was set up with. The coupled drop
// on the soft substrate (tests.h), backward Euler from the extrapolated
// guess, CFL-controlled steps, chord updates within a step, FGMRES under
// the block preconditioner, adapted every third step, is run with and
// without it. Checked: the same steps; u, v, p at nine points, the liquid
// volume and the solid's kinetic energy agree to 1e-6 of their scale (only
// the preconditioner differs: each update still solves with the present
// Jacobian to the linear tolerance); steps kept a preconditioner, none
// without the option; and the kept preconditioners stayed useful: the run
// took at most 1.5 times the FGMRES iterations of the one without.

#include <deal.II/base/mpi.h>

#include <impinge/core/types.h>
#include <impinge/solver/simulator.h>

#include <cmath>
#include <string>

#include "tests.h"

using namespace dealii;
using namespace impinge;
using impinge_tests::check;

namespace
{
  impinge_tests::DropRun
  run(const bool keep)
  {
    const std::string option =
      std::string("subsection Linear solver\n  set Keep preconditioner = ") +
      (keep ? "true" : "false") +
      "\nend\n"
      "subsection Newton\n  set Reuse Jacobian within step = true\nend\n";
    return impinge_tests::run_drop_with_points(
      impinge_tests::cfl_drop_settings(3) + option, keep ? "kept" : "renewed");
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  out << std::setprecision(4);

  const auto a = run(true), b = run(false);
  const auto points = impinge_tests::compare_drop_runs(out, a, b);
  out << "steps kept a preconditioner, none without the option: "
      << check(a.stats.kept_preconditioners > 0 &&
               b.stats.kept_preconditioners == 0)
      << '\n'
      << "FGMRES iterations at most 1.5 times those without: "
      << check(2 * a.stats.linear_iterations <= 3 * b.stats.linear_iterations)
      << '\n';
  // The counts depend on round-off near the tolerances; they go to the
  // terminal, not into the compared output.
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "kept: " << a.stats.steps << " steps, "
              << a.stats.kept_preconditioners << " with a kept preconditioner, "
              << a.stats.linear_iterations
              << " FGMRES; renewed: " << b.stats.linear_iterations
              << " FGMRES; largest point difference " << points.largest
              << " of " << points.scale << std::endl;
}
