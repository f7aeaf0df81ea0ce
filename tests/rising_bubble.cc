// Hysing et al. (2009), test case 1: a bubble (rho 100, mu 1) rises in a
// liquid (rho 1000, mu 10) under g = 0.98 with sigma = 24.5 in the box
// [0, 1] x [0, 2] (no-slip top and bottom, slip sides); R = 0.25 at
// (0.5, 0.5). At the test's resolution (cells 1/12, the interface band
// refined to 1/48, dt = 0.005, to t = 3) the maximum rise velocity, the
// minimum circularity and the centroid height at t = 3 must be within 2 % of
// the reference values 0.2417, 0.9013 and 1.0813, with the bubble's volume
// kept to 1e-3 and phi within 1e-3 of [0, 1] (with the limiter). The bubble
// is the phase phi = 1 here. The surface tension is
// semi-implicit: with the fully implicit one FGMRES needs up to 1000
// iterations per step once the bubble deforms (doc/fluid-validation.md).
// Newton starts from the extrapolated state and stops at 1e-5 of the
// reference residual: to t = 1.2 that takes 242 instead of 401 Newton
// iterations at 1e-6 and moves the rise velocity by at most 6e-7 over
// those steps (doc/fluid-validation.md). The first update of a step uses
// the Jacobian and preconditioner of an earlier step while they reduce the
// residual tenfold per update (Reuse Jacobian): 248 instead of 603
// Jacobians, the extrema and the centroid moving by at most 3.3e-6.

#include <impinge/solver/simulator.h>

#include <cmath>
#include <sstream>

#include "tests.h"

using namespace dealii;
using namespace impinge;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();

  std::ostringstream s;
  s << "subsection Geometry\n  set Coordinate system = planar\n"
    << "  set Width = 1\n  set Fluid height = 2\n"
    << "  set Solid region = false\n"
    << "  set Coarse cell size = 0.1666666666666667\nend\n"
    << "subsection Physics\n  set Gravity = 0, -0.98\nend\n"
    << "subsection Fluid\n  set Liquid density = 100\n"
    << "  set Liquid viscosity = 1\n  set Gas density = 1000\n"
    << "  set Gas viscosity = 10\n  set Surface tension = 24.5\n"
    << "  set Mobility = 0.3\n"
    << "  set Surface tension treatment = semi-implicit\n"
    << "  set Phase field limiter = true\nend\n"
    << "subsection Time stepping\n  set Time step = 0.005\n"
    << "  set End time = 3\nend\n"
    << "subsection Newton\n  set Extrapolated initial guess = always\n"
    << "  set Relative residual tolerance = 1e-5\n"
    << "  set Reuse Jacobian = true\nend\n"
    << "subsection Mesh refinement\n  set Initial global refinements = 1\n"
    << "  set Minimum level = 1\n  set Maximum level = 3\n"
    << "  set Interface refinement = true\n"
    << "  set Refinement interval = 2\nend\n"
    << "subsection Boundary conditions\n  set Fixed = 1, 4\n"
    << "  set Roller = 0, 5\nend\n"
    << "subsection Initial conditions\n  set Drop radius = 0.25\n"
    << "  set Drop center = 0.5, 0.5\n  set Wall image = false\nend\n"
    << "subsection Output\n  set Directory = output_bubble\n"
    << "  set Progress = false\nend\n";

  Parameters::All  parameters;
  ParameterHandler prm;
  parameters.read_from_string(s.str(), prm);
  Simulator sim(parameters, MPI_COMM_WORLD);
  sim.run();
  const auto &st = sim.statistics();

  const auto report = [&](const char  *name,
                          const double value,
                          const double reference,
                          const double time) {
    const double error = value / reference - 1.;
    out << name << ' ' << std::fixed << std::setprecision(3) << value
        << " (reference " << std::setprecision(4) << reference << ")";
    if (time >= 0.)
      out << " at t = " << std::setprecision(3) << time;
    out << ", within 2 %: " << (std::abs(error) < 0.02 ? "yes" : "NO")
        << std::defaultfloat << std::endl;
  };
  report("maximum rise velocity",
         st.max_rise_velocity,
         0.2417,
         st.time_of_max_rise_velocity);
  report("minimum circularity",
         st.min_circularity,
         0.9013,
         st.time_of_min_circularity);
  report("centroid height at t = 3", st.last.centroid_y, 1.0813, -1.);
  out << "bubble volume kept to 1e-3: "
      << (st.max_volume_drift < 1e-3 ? "yes" : "NO")
      << ", phi within 1e-3 of [0, 1]: "
      << (st.min_phi > -1e-3 && st.max_phi < 1. + 1e-3 ? "yes" : "NO")
      << std::endl;
  // On a fixed mesh every displacement DoF is fixed on every rank, ghost
  // cells' hanging nodes included: the matrix leaves out the displacement
  // couplings (Simulator::displacement_is_fixed()).
  out << "displacement couplings left out of the matrix: "
      << (sim.displacement_is_fixed() ? "yes" : "NO") << std::endl;
}
