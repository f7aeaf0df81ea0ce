// The block preconditioner of the monolithic fluid-solid system. A water
// drop falls onto a soft elastic substrate (two-way coupling, harmonic mesh
// motion, surface tension, gravity, planar), two steps on a small adaptive
// mesh, solved four times: with MUMPS, with FGMRES under the two
// displacement couplings of the preconditioner (Linear solver/Displacement
// coupling), and with the full coupling and the nonsymmetric ML settings on
// the displacement Schur complement (Linear solver/Displacement AMG), and
// with ML AMG on the fluid's velocity block (Linear solver/Fluid velocity
// preconditioner = amg) instead of ILU(0).
// Checked: the four FGMRES runs reach the direct solver's state
// (the preconditioner only changes the iteration, not the solution), and the
// back substitution of the full block factorisation (the fluid rows'
// dependence on the mesh displacement) takes fewer FGMRES iterations than
// the triangular one, which leaves that dependence to the Krylov method.

#include <impinge/solver/simulator.h>

#include <array>
#include <cmath>
#include <sstream>

#include "tests.h"

using namespace dealii;
using namespace impinge;

namespace
{
  std::string
  input(const std::string &method,
        const std::string &coupling,
        const std::string &amg,
        const std::string &velocity)
  {
    return impinge_tests::drop_on_soft_substrate(
      false,
      "",
      "subsection Newton\n  set Relative residual tolerance = 1e-11\n"
      "  set Absolute residual tolerance = 1e-13\n"
      "  set Update tolerance = 1e-12\nend\n"
      "subsection Linear solver\n  set Method = " +
        method +
        "\n  set Relative tolerance = 1e-11\n"
        "  set Displacement coupling = " +
        coupling + "\n  set Displacement AMG = " + amg +
        "\n  set Fluid velocity preconditioner = " + velocity +
        "\nend\n"
        "subsection Output\n  set Directory = output_coupled_preconditioner\n"
        "  set Progress = false\nend\n");
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();

  std::vector<TrilinosWrappers::MPI::BlockVector> states;
  std::vector<unsigned int>                       iterations;
  const std::vector<std::array<std::string, 4>>   runs = {
      {"direct", "full", "symmetric", "ilu"},
      {"fgmres", "triangular", "symmetric", "ilu"},
      {"fgmres", "full", "symmetric", "ilu"},
      {"fgmres", "full", "nonsymmetric", "ilu"},
      {"fgmres", "full", "symmetric", "amg"}};
  for (const auto &[method, coupling, amg, velocity] : runs)
    {
      Parameters::All  parameters;
      ParameterHandler prm;
      parameters.read_from_string(input(method, coupling, amg, velocity), prm);
      Simulator sim(parameters, MPI_COMM_WORLD);
      sim.run();
      states.push_back(sim.solution());
      iterations.push_back(sim.statistics().linear_iterations);
      std::cerr << method << ", " << coupling << ", " << amg << ", " << velocity
                << ": " << sim.statistics().newton_iterations << " Newton, "
                << sim.statistics().linear_iterations << " linear" << std::endl;
    }

  // The meshes are the same: refinement follows the same phase field.
  const auto distance = [&](const unsigned int k) {
    double d2 = 0., n2 = 0.;
    for (unsigned int b = 0; b < states[0].n_blocks(); ++b)
      for (const auto i : states[0].block(b).locally_owned_elements())
        {
          d2 += std::pow(states[k].block(b)[i] - states[0].block(b)[i], 2);
          n2 += std::pow(states[0].block(b)[i], 2);
        }
    return std::sqrt(Utilities::MPI::sum(d2, MPI_COMM_WORLD) /
                     Utilities::MPI::sum(n2, MPI_COMM_WORLD));
  };
  const char *names[] = {"",
                         "triangular",
                         "full",
                         "full, nonsymmetric displacement AMG",
                         "full, velocity AMG"};
  for (unsigned int k = 1; k < runs.size(); ++k)
    {
      std::cerr << "relative difference " << distance(k) << std::endl;
      out << names[k] << ": state equals the direct solver's to 1e-6: "
          << (distance(k) < 1e-6 ? "yes" : "NO") << std::endl;
    }
  out << "full needs fewer FGMRES iterations than triangular: "
      << (iterations[2] < iterations[1] ? "yes" : "NO") << std::endl;
}
