// Chord updates within a step (<Newton/Reuse Jacobian within step>): once
// an update solved with a fresh Jacobian has reduced |R| tenfold, the next
// update of the step is solved with the same matrix and preconditioner.
// The coupled drop on the soft substrate (tests.h), backward Euler from the
// extrapolated guess, with CFL-controlled steps (so that no two steps have
// the same size and a Jacobian kept across steps would never apply), FGMRES
// under the block preconditioner, adapted every second step, is run with
// and without it. Checked: the same steps; u, v, p at nine points, the
// liquid volume and the solid's kinetic energy agree to 1e-6 of their scale
// (Newton stops at 1e-8 of the reference residual); chord updates were
// taken, and the run assembled fewer Jacobians than the one without.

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
  run(const bool chord)
  {
    const std::string option =
      std::string("subsection Newton\n  set Reuse Jacobian within step = ") +
      (chord ? "true" : "false") + "\nend\n";
    return impinge_tests::run_drop_with_points(
      impinge_tests::cfl_drop_settings(2) + option, chord ? "chord" : "fresh");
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
  // Fresh Jacobians: the updates that were not chord updates.
  const unsigned int jacobians_a =
    a.stats.newton_iterations - a.stats.reused_jacobians;
  const unsigned int jacobians_b =
    b.stats.newton_iterations - b.stats.reused_jacobians;
  out << "chord updates taken, none without the option: "
      << check(a.stats.reused_jacobians > 0 && b.stats.reused_jacobians == 0)
      << '\n'
      << "fewer Jacobians assembled with chord updates: "
      << check(jacobians_a < jacobians_b) << '\n';
  // The counts depend on round-off near the tolerance; they go to the
  // terminal, not into the compared output.
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "chord: " << a.stats.newton_iterations << " updates, "
              << a.stats.reused_jacobians << " chord, " << jacobians_a
              << " Jacobians, " << a.stats.linear_iterations
              << " FGMRES; fresh: " << b.stats.newton_iterations << " updates, "
              << jacobians_b << " Jacobians, " << b.stats.linear_iterations
              << " FGMRES; largest point difference " << points.largest
              << " of " << points.scale << std::endl;
}
