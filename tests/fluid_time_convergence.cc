// Order of the fluid time schemes: the unsteady channel flow
// v = (g(t) 4 y (1 - y), 0), g = sin(2 pi t), p = 0 in the unit square,
// driven by the body force f = (rho g' 4 y (1 - y) + 8 mu g, 0), with the
// exact velocity prescribed on the whole boundary (a closed domain, so the
// pressure level is fixed). v is quadratic in y and constant along the
// flow, so Q2/Q1 holds it exactly and the convective term vanishes: the
// semi-discrete problem is solved by the interpolant, and the error at
// t = 0.5 is the time scheme's alone. Stabilisation is off, so that the
// Galerkin form is what is integrated. Backward Euler must converge with
// rate 1 and BDF2 (variable-step weights, here with a constant step after
// a backward-Euler first step) with rate 2.

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>

#include <impinge/solver/simulator.h>

#include <cmath>
#include <sstream>

#include "tests.h"

using namespace dealii;
using namespace impinge;

namespace
{
  const double rho = 1., mu = 0.05, omega = 2. * numbers::PI, end_time = 0.5;

  class BodyForce : public Function<dim>
  {
  public:
    BodyForce()
      : Function<dim>(dim)
    {}
    void
    vector_value(const Point<dim> &x, Vector<double> &f) const override
    {
      const double t = this->get_time();
      f              = 0.;
      f[0] = rho * omega * std::cos(omega * t) * 4. * x[1] * (1. - x[1]) +
             8. * mu * std::sin(omega * t);
    }
  };

  std::string
  input(const double dt, const bool bdf2)
  {
    std::ostringstream s;
    s << std::setprecision(16);
    s << "subsection Geometry\n  set Coordinate system = planar\n"
      << "  set Width = 1\n  set Fluid height = 1\n"
      << "  set Solid region = false\n  set Coarse cell size = 0.25\nend\n"
      << "subsection Physics\n  set Gravity = 0, 0\nend\n"
      << "subsection Fluid\n"
      << "  set Liquid density = " << rho << "\n  set Liquid viscosity = " << mu
      << "\n  set Gas density = " << rho << "\n  set Gas viscosity = " << mu
      << "\n  set Surface tension = 0\n  set Mobility = 1\n"
      << "  set SUPG = false\n  set Grad-div = 0\n"
      << "  set Inflow phase field = 1\nend\n"
      << "subsection Time stepping\n  set Time step = " << dt << "\n"
      << "  set End time = " << end_time << "\n"
      << "  set Fluid scheme = " << (bdf2 ? "BDF2" : "backward Euler")
      << "\nend\n"
      << "subsection Newton\n  set Relative residual tolerance = 1e-12\n"
      << "  set Update tolerance = 1e-12\nend\n"
      << "subsection Linear solver\n  set Method = direct\nend\n"
      << "subsection Mesh refinement\n"
      << "  set Initial global refinements = 1\n"
      << "  set Maximum level = 1\nend\n"
      << "subsection Boundary conditions\n  set Roller =\n"
      << "  set Prescribed displacement = 0, 1, 4, 5\n"
      << "  subsection Velocity function\n"
      << "    set Function constants = w=" << omega << "\n"
      << "    set Function expression = sin(w*t)*4*y*(1-y); 0\n"
      << "  end\nend\n"
      << "subsection Initial conditions\n  set Phase field = 1\nend\n"
      << "subsection Output\n  set Directory = output_time_convergence\n"
      << "  set Progress = false\nend\n";
    return s.str();
  }

  /** |v_h - v| in L2 at the end time. */
  double
  velocity_error(const Simulator &sim)
  {
    const auto                 &dofs = sim.dof_handler();
    const MappingQ<dim>         mapping(1);
    const QGauss<dim>           q(4);
    FEValues<dim>               fev(mapping,
                      dofs.get_fe(),
                      q,
                      update_values | update_JxW_values |
                        update_quadrature_points);
    std::vector<Tensor<1, dim>> v(q.size());
    double                      e = 0.;
    const double                g = std::sin(omega * end_time);
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fev.reinit(cell);
          fev[FEValuesExtractors::Vector(Layout::velocity)].get_function_values(
            sim.solution(), v);
          for (unsigned int k = 0; k < q.size(); ++k)
            {
              const double   y = fev.quadrature_point(k)[1];
              Tensor<1, dim> ve;
              ve[0] = g * 4. * y * (1. - y);
              e += (v[k] - ve).norm_square() * fev.JxW(k);
            }
        }
    return std::sqrt(Utilities::MPI::sum(e, MPI_COMM_WORLD));
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  for (const bool bdf2 : {false, true})
    {
      std::vector<double> e;
      for (const double dt : {0.05, 0.025, 0.0125})
        {
          Parameters::All  parameters;
          ParameterHandler prm;
          parameters.read_from_string(input(dt, bdf2), prm);
          Simulator sim(parameters, MPI_COMM_WORLD);
          sim.set_body_force(std::make_shared<BodyForce>());
          sim.run();
          e.push_back(velocity_error(sim));
          out << (bdf2 ? "BDF2" : "backward Euler")
              << ", dt = " << std::setprecision(4) << dt << ": |v - v_h| "
              << std::scientific << std::setprecision(2) << e.back()
              << std::defaultfloat << std::endl;
        }
      const double rate_1 = std::log2(e[0] / e[1]);
      const double rate_2 = std::log2(e[1] / e[2]);
      out << "  rates " << std::fixed << std::setprecision(2) << rate_1 << ", "
          << rate_2 << std::defaultfloat << std::endl;
      const double expected = bdf2 ? 2. : 1.;
      out << "  order " << expected << " (last rate within 0.15): "
          << (std::abs(rate_2 - expected) < 0.15 ? "yes" : "NO") << std::endl;
    }
}
