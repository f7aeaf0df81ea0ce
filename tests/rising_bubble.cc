// Hysing et al. (2009), test case 1: a bubble (rho 100, mu 1) rises in a
// liquid (rho 1000, mu 10) under g = 0.98, sigma = 24.5, in the box
// [0, 1] x [0, 2] with no-slip top and bottom and slip sides; R = 0.25 at
// (0.5, 0.5). Reference values: maximum rise velocity 0.2417 at
// t = 0.9213, minimum circularity 0.9013 at t = 1.9041, centroid height
// 1.0813 at t = 3. The test runs at h = 1/32 and asks for 2 %; the
// benchmark resolution is in doc/fluid-validation.md. phi = 1 is the
// bubble here.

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
  auto             &out   = impinge_tests::output();
  const std::string input = R"(
subsection Geometry
  set Coordinate system = planar
  set Width = 1
  set Fluid height = 2
  set Solid region = false
  set Coarse cell size = 0.25
end
subsection Physics
  set Gravity = 0, -0.98
end
subsection Fluid
  set Liquid density = 100
  set Liquid viscosity = 1
  set Gas density = 1000
  set Gas viscosity = 10
  set Surface tension = 24.5
  set Mobility = 0.3
end
subsection Time stepping
  set Time step = 0.01
  set End time = 3
end
subsection Mesh refinement
  set Initial global refinements = 3
  set Maximum level = 3
end
subsection Boundary conditions
  set Fixed = 1, 4
  set Roller = 0, 5
end
subsection Initial conditions
  set Drop radius = 0.25
  set Drop center = 0.5, 0.5
  set Wall image = false
end
subsection Output
  set Directory = output_rising_bubble
  set Progress = false
end
)";
  Parameters::All  parameters;
  ParameterHandler prm;
  parameters.read_from_string(input, prm);
  Simulator sim(parameters, MPI_COMM_WORLD);
  sim.run();
  const auto &s     = sim.statistics();
  const auto  check = [&](const std::string &name,
                         const double       value,
                         const double       reference) {
    const double e = std::abs(value - reference) / reference;
    out << name << ": " << std::fixed << std::setprecision(3) << value
        << " (reference " << std::setprecision(4) << reference
        << "), within 2 %: " << (e < 0.02 ? "yes" : "NO") << std::defaultfloat
        << std::endl;
  };
  check("maximum rise velocity", s.max_rise_velocity, 0.2417);
  check("time of maximum rise velocity", s.time_of_max_rise_velocity, 0.9213);
  check("minimum circularity", s.min_circularity, 0.9013);
  check("centroid height at t = 3", s.last.centroid_y, 1.0813);
  out << "bubble volume conserved to 0.1 %: "
      << (s.max_volume_drift < 1e-3 ? "yes" : "NO") << std::endl;
}
