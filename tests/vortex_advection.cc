// Advection of the phase field in a prescribed velocity: the single vortex
// of Rider and Kothe, v = cos(pi t / T) (-sin^2(pi x) sin(2 pi y),
// sin^2(pi y) sin(2 pi x)), T = 1, stretches a circle (R = 0.15 at
// (0.5, 0.75)) and brings it back at t = T. The L1 distance to the initial
// field must fall under refinement and the liquid volume must be conserved
// (the walls carry no flux). Only the phase field is solved. With the
// phase-field limiter phi stays in [0, 1] and the volume is still conserved.
// The steps after the first start from the extrapolated state, whose
// updates hold v and p fixed, so the cells are linearised in phi alone, and
// reuse an earlier step's Jacobian while it reduces the residual tenfold per
// update.

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>

#include <impinge/physics/fluid_kernels.h>
#include <impinge/solver/simulator.h>

#include <cmath>
#include <sstream>

#include "tests.h"

using namespace dealii;
using namespace impinge;

namespace
{
  std::string
  input(const unsigned int level, const bool limiter = false)
  {
    const double       h = 0.25 / (1 << level);
    std::ostringstream s;
    s << std::setprecision(16)
      << "subsection Geometry\n  set Coordinate system = planar\n"
      << "  set Width = 1\n  set Fluid height = 1\n"
      << "  set Solid region = false\n  set Coarse cell size = 0.25\nend\n"
      << "subsection Finite elements\n  set Velocity degree = 1\n"
      << "  set Displacement degree = 1\nend\n"
      << "subsection Physics\n  set Gravity = 0, 0\nend\n"
      << "subsection Fluid\n  set Prescribed velocity = true\n"
      << "  set Mobility = 1\n  set Surface tension = 0\n"
      << "  set Phase field limiter = " << (limiter ? "true" : "false")
      << "\nend\n"
      << "subsection Time stepping\n  set Time step = " << h << "\n"
      << "  set End time = 1\nend\n"
      << "subsection Mesh refinement\n"
      << "  set Initial global refinements = " << level << "\n"
      << "  set Maximum level = " << level << "\nend\n"
      << "subsection Boundary conditions\n  set Roller =\nend\n"
      << "subsection Initial conditions\n"
      << "  set Phase field = 0.5*(1-tanh(0.5*(sqrt((x-0.5)^2+(y-0.75)^2)"
         "-0.15)/e))\n"
      << "  set Phase field constants = e=" << 0.5 * h << "\n"
      << "  subsection Velocity\n    set Function expression = "
         "-cos(pi*t)*sin(pi*x)^2*sin(2*pi*y); "
         "cos(pi*t)*sin(pi*y)^2*sin(2*pi*x)\n"
      << "  end\nend\n"
      << "subsection Newton\n  set Extrapolated initial guess = always\n"
      << "  set Reuse Jacobian = true\nend\n"
      << "subsection Output\n  set Directory = output_vortex\n"
      << "  set Progress = false\nend\n";
    return s.str();
  }

  /** L1 distance of phi to the initial profile (with this mesh's epsilon). */
  double
  shape_error(const Simulator &sim, const double epsilon)
  {
    const auto         &dofs = sim.dof_handler();
    const MappingQ<dim> mapping(1);
    const QGauss<dim>   q(3);
    FEValues<dim>       fev(mapping,
                      dofs.get_fe(),
                      q,
                      update_values | update_JxW_values |
                        update_quadrature_points);
    std::vector<double> phi(q.size());
    double              e = 0.;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fev.reinit(cell);
          fev[FEValuesExtractors::Scalar(Layout::phase_field)]
            .get_function_values(sim.solution(), phi);
          for (unsigned int k = 0; k < q.size(); ++k)
            {
              const double d =
                (fev.quadrature_point(k) - Point<dim>(0.5, 0.75)).norm() - 0.15;
              e +=
                std::abs(phi[k] - FluidKernels::interface_profile(d, epsilon)) *
                fev.JxW(k);
            }
        }
    return Utilities::MPI::sum(e, MPI_COMM_WORLD);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  double                           errors[2];
  for (const unsigned int level : {3u, 4u})
    {
      Parameters::All  parameters;
      ParameterHandler prm;
      parameters.read_from_string(input(level), prm);
      Simulator sim(parameters, MPI_COMM_WORLD);
      sim.run();
      const double h    = 0.25 / (1 << level);
      errors[level - 3] = shape_error(sim, 0.5 * h);
      out << "h = 1/" << 4 * (1 << level) << ": L1 shape error "
          << std::scientific << std::setprecision(1) << errors[level - 3]
          << std::defaultfloat << ", volume conserved to 1e-8: "
          << (sim.statistics().max_volume_drift < 1e-8 ? "yes" : "NO")
          << ", phi within [-0.05, 1.05]: "
          << (sim.statistics().min_phi > -0.05 &&
                  sim.statistics().max_phi < 1.05 ?
                "yes" :
                "NO")
          << std::endl;
    }
  out << "shape error smaller on the finer mesh: "
      << (errors[1] < errors[0] ? "yes" : "NO") << std::endl;

  // The limiter keeps phi in [0, 1] at round-off and the volume unchanged,
  // at about the same shape error.
  {
    Parameters::All  parameters;
    ParameterHandler prm;
    parameters.read_from_string(input(3, true), prm);
    Simulator sim(parameters, MPI_COMM_WORLD);
    sim.run();
    const auto  &s = sim.statistics();
    const double e = shape_error(sim, 0.5 * 0.25 / 8);
    out << "with the limiter, h = 1/32: L1 shape error " << std::scientific
        << std::setprecision(1) << e << std::defaultfloat
        << ", volume conserved to 1e-8: "
        << (s.max_volume_drift < 1e-8 ? "yes" : "NO")
        << ", phi within [-1e-12, 1 + 1e-12]: "
        << (s.min_phi > -1e-12 && s.max_phi < 1. + 1e-12 ? "yes" : "NO")
        << ", limiter active: "
        << (s.max_limiter_correction > 1e-10 ? "yes" : "NO") << std::endl;
  }
}
