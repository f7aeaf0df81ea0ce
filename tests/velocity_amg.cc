// The AMG on the fluid's velocity block (Linear solver/Fluid velocity
// preconditioner = amg) under each of its smoothers (Fluid velocity AMG
// smoother), and with symmetric Gauss-Seidel after the coarse correction
// only (Fluid velocity AMG smoothing = post): the coupled drop on the soft
// substrate (tests.h), backward Euler from the extrapolated guess,
// CFL-controlled steps, FGMRES under the block preconditioner and Newton both
// to 1e-10, the mesh adapted every second step, against the same run with
// ILU(0) on the velocity block. Checked: every run takes the same steps, and u,
// v, p at nine points, the liquid volume and the solid's kinetic energy agree
// with the ILU(0) run to 1e-6 of their scale (the preconditioner changes the
// iteration, not the solution). Each adaptation destroys the preconditioner of
// the old mesh: ML's ILU smoother reads its matrix then, and a preconditioner
// that outlived its matrix ended the ILU run in a segmentation fault at the
// first adaptation.

#include <deal.II/base/mpi.h>

#include <impinge/solver/simulator.h>

#include <string>
#include <utility>
#include <vector>

#include "tests.h"

using namespace dealii;
using namespace impinge;

namespace
{
  impinge_tests::DropRun
  run(const std::string &velocity,
      const std::string &smoother,
      const std::string &smoothing = "both")
  {
    const std::string option =
      "subsection Linear solver\n  set Fluid velocity preconditioner = " +
      velocity + "\n  set Fluid velocity AMG smoother = " + smoother +
      "\n  set Fluid velocity AMG smoothing = " + smoothing +
      "\n  set Relative tolerance = 1e-10\nend\n"
      "subsection Newton\n  set Relative residual tolerance = 1e-10\nend\n";
    return impinge_tests::run_drop_with_points(
      impinge_tests::cfl_drop_settings(2) + option, "velocity_amg");
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  out << std::setprecision(4);

  const auto reference = run("ilu", "Jacobi");
  for (const auto &[smoother, smoothing] :
       std::vector<std::pair<std::string, std::string>>{
         {"Jacobi", "both"},
         {"symmetric Gauss-Seidel", "both"},
         {"ILU", "both"},
         {"symmetric Gauss-Seidel", "post"}})
    {
      const auto amg = run("amg", smoother, smoothing);
      out << "velocity AMG, " << smoother
          << (smoothing == "both" ? "" : ", " + smoothing + "-smoothing only")
          << " against ILU(0):\n";
      const auto points = impinge_tests::compare_drop_runs(out, amg, reference);
      // The counts depend on round-off near the tolerances; they go to the
      // terminal, not into the compared output.
      if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
        std::cout << smoother << " (" << smoothing
                  << "): " << amg.stats.linear_iterations
                  << " FGMRES, ILU(0): " << reference.stats.linear_iterations
                  << "; largest point difference " << points.largest << " of "
                  << points.scale << std::endl;
    }
}
