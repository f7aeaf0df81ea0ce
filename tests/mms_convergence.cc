// Manufactured solutions of finite-strain St. Venant-Kirchhoff
// elastodynamics, planar (plane strain) and axisymmetric, static
// (quasi-static load step) and dynamic, on four meshes. The body force is
// f = rho u_tt - Div P(u) of the exact field u = U(x) g(t) with
// U = a (sin(pi x) cos(pi y), cos(pi x) sin(pi y)), Div P from central
// differences of the analytic P (with the hoop terms in axisymmetric).
// The dynamic case uses g = 1 + t + t^2 and the theta = 1/2 scheme, for
// which the time discretisation is exact (v is linear in t and the forcing
// is averaged like the stress), so the errors are those of Q2 in space:
// L2 rate 3 and H1 rate 2 are expected. The amplitude a = 0.01 keeps the
// strains near 3 %, where the geometric nonlinearity is 3 % of the stress,
// far above the discretisation error it is checked against.

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/mapping_q.h>

#include <deal.II/lac/vector.h>

#include <deal.II/numerics/vector_tools.h>

#include <impinge/physics/solid_kernels.h>
#include <impinge/solver/simulator.h>

#include <cmath>
#include <sstream>

#include "tests.h"

using namespace dealii;
using namespace impinge;

namespace
{
  const double a = 0.01, rho = 1., youngs = 1., nu = 0.3;
  const double lambda = nu * youngs / ((1. + nu) * (1. - 2. * nu));
  const double mu     = youngs / (2. * (1. + nu));

  struct Case
  {
    CoordinateSystem coordinates;
    bool             dynamic;
  };

  double
  g(const Case &c, const double t)
  {
    return c.dynamic ? 1. + t + t * t : t;
  }
  double
  g_tt(const Case &c)
  {
    return c.dynamic ? 2. : 0.;
  }

  Tensor<1, dim>
  U(const Point<dim> &p)
  {
    const double x = p[0], y = p[1];
    return Tensor<1, dim>({a * std::sin(M_PI * x) * std::cos(M_PI * y),
                           a * std::cos(M_PI * x) * std::sin(M_PI * y)});
  }

  Tensor<2, dim>
  grad_U(const Point<dim> &p)
  {
    const double   x = p[0], y = p[1];
    const double   cc = std::cos(M_PI * x) * std::cos(M_PI * y);
    const double   ss = std::sin(M_PI * x) * std::sin(M_PI * y);
    Tensor<2, dim> G;
    G[0][0] = a * M_PI * cc;
    G[0][1] = -a * M_PI * ss;
    G[1][0] = -a * M_PI * ss;
    G[1][1] = a * M_PI * cc;
    return G;
  }

  Tensor<2, 3>
  first_piola(const Case &c, const Point<dim> &p, const double t)
  {
    using namespace SolidKernels;
    const auto F =
      deformation_gradient(lifted_gradient(Tensor<2, dim>(g(c, t) * grad_U(p)),
                                           g(c, t) * U(p)[0],
                                           p[0],
                                           c.coordinates));
    return svk_first_piola(F, lambda, mu);
  }

  /** f = rho u_tt - Div P. */
  class BodyForce : public Function<dim>
  {
  public:
    BodyForce(const Case &c)
      : Function<dim>(dim)
      , c(c)
    {}
    double
    value(const Point<dim> &p, const unsigned int component) const override
    {
      const double h = 1e-5;
      const double t = this->get_time();
      Tensor<2, 3> dP_dx, dP_dy;
      {
        Point<dim> pp = p, pm = p;
        pp[0] += h;
        pm[0] -= h;
        dP_dx = (first_piola(c, pp, t) - first_piola(c, pm, t)) / (2. * h);
      }
      {
        Point<dim> pp = p, pm = p;
        pp[1] += h;
        pm[1] -= h;
        dP_dy = (first_piola(c, pp, t) - first_piola(c, pm, t)) / (2. * h);
      }
      const unsigned int i   = component;
      double             div = dP_dx[i][0] + dP_dy[i][1];
      if (c.coordinates == CoordinateSystem::axisymmetric)
        {
          const Tensor<2, 3> P = first_piola(c, p, t);
          div += (i == 0 ? (P[0][0] - P[2][2]) : P[1][0]) / p[0];
        }
      return rho * g_tt(c) * U(p)[i] - div;
    }

  private:
    const Case c;
  };

  /** The exact displacement on all components (others zero) for the
   * error integration. */
  class Exact : public Function<dim>
  {
  public:
    Exact(const Case &c, const double t)
      : Function<dim>(Layout::n_components)
      , c(c)
      , t(t)
    {}
    double
    value(const Point<dim> &p, const unsigned int k) const override
    {
      if (k >= Layout::displacement && k < Layout::displacement + dim)
        return g(c, t) * U(p)[k - Layout::displacement];
      return 0.;
    }
    Tensor<1, dim>
    gradient(const Point<dim> &p, const unsigned int k) const override
    {
      if (k >= Layout::displacement && k < Layout::displacement + dim)
        return g(c, t) * grad_U(p)[k - Layout::displacement];
      return Tensor<1, dim>();
    }

  private:
    const Case   c;
    const double t;
  };

  std::string
  input(const Case &c, const unsigned int refinements)
  {
    const std::string u_expr =
      c.dynamic ?
        "a*sin(pi*x)*cos(pi*y)*(1+t+t^2); a*cos(pi*x)*sin(pi*y)*(1+t+t^2)" :
        "a*sin(pi*x)*cos(pi*y)*t; a*cos(pi*x)*sin(pi*y)*t";
    const std::string v_expr =
      c.dynamic ?
        "a*sin(pi*x)*cos(pi*y)*(1+2*t); a*cos(pi*x)*sin(pi*y)*(1+2*t)" :
        "a*sin(pi*x)*cos(pi*y); a*cos(pi*x)*sin(pi*y)";
    std::ostringstream s;
    s << "subsection Geometry\n"
      << "  set Coordinate system = "
      << (c.coordinates == CoordinateSystem::planar ? "planar" : "axisymmetric")
      << "\n  set Fluid region = false\n  set Width = 1\n"
      << "  set Solid height = 1\n  set Coarse cell size = 0.5\nend\n"
      << "subsection Solid\n  set Density = 1\n  set Young's modulus = 1\n"
      << "  set Poisson ratio = 0.3\nend\n"
      << "subsection Physics\n  set Gravity = 0, 0\nend\n"
      << "subsection Mesh refinement\n  set Initial global refinements = "
      << refinements << "\nend\n"
      << "subsection Time stepping\n"
      << (c.dynamic ? "  set Scheme = theta\n  set Theta = 0.5\n"
                      "  set Time step = 0.1\n  set End time = 0.3\n" :
                      "  set Quasi-static = true\n  set Time step = 1\n"
                      "  set End time = 1\n")
      << "end\n"
      << "subsection Newton\n  set Relative residual tolerance = 1e-12\n"
      << "  set Update tolerance = 1e-13\nend\n"
      << "subsection Linear solver\n  set Method = direct\nend\n"
      << "subsection Boundary conditions\n  set Roller = 0\n"
      << "  set Prescribed displacement = 1, 2, 3\n"
      << "  subsection Displacement function\n"
      << "    set Function constants = a=0.01\n"
      << "    set Function expression = " << u_expr << "\n  end\n"
      << "  subsection Velocity function\n"
      << "    set Function constants = a=0.01\n"
      << "    set Function expression = " << v_expr << "\n  end\nend\n"
      << "subsection Initial conditions\n"
      << "  subsection Displacement\n    set Function constants = a=0.01\n"
      << "    set Function expression = "
      << (c.dynamic ? "a*sin(pi*x)*cos(pi*y); a*cos(pi*x)*sin(pi*y)" : "0; 0")
      << "\n  end\n"
      << "  subsection Velocity\n    set Function constants = a=0.01\n"
      << "    set Function expression = "
      << (c.dynamic ? "a*sin(pi*x)*cos(pi*y); a*cos(pi*x)*sin(pi*y)" : "0; 0")
      << "\n  end\nend\n"
      << "subsection Output\n  set Directory = output_mms\n"
      << "  set Progress = false\nend\n";
    return s.str();
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();

  const std::vector<std::pair<std::string, Case>> cases = {
    {"planar static", {CoordinateSystem::planar, false}},
    {"axisymmetric static", {CoordinateSystem::axisymmetric, false}},
    {"planar dynamic", {CoordinateSystem::planar, true}},
    {"axisymmetric dynamic", {CoordinateSystem::axisymmetric, true}}};

  for (const auto &[name, c] : cases)
    {
      out << name << " (Q2 displacement)\n"
          << "  h       L2 error   rate   H1 error   rate" << std::endl;
      double last_l2 = 0., last_h1 = 0., rate_l2 = 0., rate_h1 = 0.;
      for (unsigned int r = 1; r <= 4; ++r)
        {
          Parameters::All  parameters;
          ParameterHandler prm;
          parameters.read_from_string(input(c, r), prm);
          Simulator simulator(parameters, MPI_COMM_WORLD);
          simulator.set_body_force(std::make_shared<BodyForce>(c));
          simulator.run();

          const Exact                        exact(c, simulator.time());
          const ComponentSelectFunction<dim> mask({Layout::displacement,
                                                   Layout::displacement + dim},
                                                  Layout::n_components);
          const QGauss<dim>                  quadrature(4);
          const auto error = [&](const VectorTools::NormType norm) {
            Vector<float> cellwise(
              simulator.dof_handler().get_triangulation().n_active_cells());
            VectorTools::integrate_difference(MappingQ<dim>(1),
                                              simulator.dof_handler(),
                                              simulator.solution(),
                                              exact,
                                              cellwise,
                                              quadrature,
                                              norm,
                                              &mask);
            return VectorTools::compute_global_error(
              simulator.dof_handler().get_triangulation(), cellwise, norm);
          };
          const double l2 = error(VectorTools::L2_norm);
          const double h1 = error(VectorTools::H1_seminorm);
          out << "  1/" << std::setw(3) << std::left << (2u << r) << std::right
              << "  " << std::scientific << std::setprecision(3) << l2;
          if (r > 1)
            {
              rate_l2 = std::log2(last_l2 / l2);
              rate_h1 = std::log2(last_h1 / h1);
              out << "  " << std::fixed << std::setprecision(2) << rate_l2;
            }
          else
            out << "      ";
          out << "  " << std::scientific << std::setprecision(3) << h1;
          if (r > 1)
            out << "  " << std::fixed << std::setprecision(2) << rate_h1;
          out << std::endl;
          last_l2 = l2;
          last_h1 = h1;
        }
      out << "  rates close to k+1 = 3 and k = 2 (within 0.25): "
          << (std::abs(rate_l2 - 3.) < 0.25 && std::abs(rate_h1 - 2.) < 0.25 ?
                "yes" :
                "NO")
          << std::endl;
    }
  return 0;
}
