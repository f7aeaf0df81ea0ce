// A drop at rest, without gravity: the pressure jump across the interface
// must equal the Laplace value sigma/R (planar circle) or 2 sigma/R
// (axisymmetric sphere) within 2 %, and the spurious currents that the
// discrete surface tension drives must be smaller on the finer of two
// meshes. The box is closed (no-slip walls, the axis in axisymmetric), so
// the pressure level is fixed at one DoF. Density ratio 1000, viscosity
// ratio 100, Laplace number rho_l sigma 2R / mu_l^2 = 500. Both meshes use
// the same interface thickness epsilon = 1/64 (half the finer cell), so the
// finer mesh resolves the same diffuse interface better; the Laplace jump
// is checked on the finer mesh.
// With epsilon proportional to h (half the cell) the capillary-stress form
// leaves currents that do not fall; the balanced curvature form
// (<Fluid/Surface force> = curvature, run at mobility 0.01) must make them
// smaller on the finer mesh (largest speed and kinetic energy, in both
// geometries), keep the Laplace jump within 2 % there, and stay at least
// ten times below the stress form on the finer mesh
// (doc/fluid-validation.md). The steps start from the extrapolated state
// and reuse an earlier step's Jacobian while it reduces the residual
// tenfold per update (Newton/Reuse Jacobian).

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>

#include <impinge/solver/simulator.h>

#include <array>
#include <cmath>
#include <sstream>

#include "tests.h"

using namespace dealii;
using namespace impinge;

namespace
{
  /** Interface thickness and surface force of a run. */
  struct Variant
  {
    bool fixed_epsilon; ///< epsilon = 1/64, else half the cell
    bool curvature;     ///< balanced curvature form, else capillary stress
  };

  std::string
  input(const bool axisymmetric, const unsigned int level, const Variant v)
  {
    std::ostringstream s;
    s << "subsection Geometry\n"
      << "  set Coordinate system = "
      << (axisymmetric ? "axisymmetric" : "planar") << "\n"
      << "  set Width = 1\n  set Fluid height = 1\n"
      << "  set Solid region = false\n  set Coarse cell size = 0.25\nend\n"
      << "subsection Physics\n  set Gravity = 0, 0\nend\n"
      << "subsection Fluid\n"
      << "  set Liquid density = 1000\n  set Liquid viscosity = 1\n"
      << "  set Gas density = 1\n  set Gas viscosity = 0.01\n"
      << "  set Surface tension = 1\n  set Mobility = "
      << (v.curvature ? 0.01 : 0.1) << "\n"
      << "  set Interface thickness = " << (v.fixed_epsilon ? 0.015625 : 0.)
      << "\n  set Surface force = " << (v.curvature ? "curvature" : "stress")
      << "\n  set Surface tension treatment = "
      << (v.fixed_epsilon ? "implicit" : "semi-implicit") << "\nend\n"
      << "subsection Time stepping\n  set Time step = 0.01\n"
      << "  set End time = 0.1\nend\n"
      << "subsection Mesh refinement\n"
      << "  set Initial global refinements = " << level << "\n"
      << "  set Maximum level = " << level << "\nend\n"
      << "subsection Boundary conditions\n"
      << "  set Fixed = " << (axisymmetric ? "1, 4, 5" : "0, 1, 4, 5")
      << "\n  set Roller = " << (axisymmetric ? "0" : "") << "\nend\n"
      << "subsection Initial conditions\n  set Drop radius = 0.25\n"
      << "  set Drop center = " << (axisymmetric ? "0" : "0.5") << ", 0.5\n"
      << "end\n"
      << "subsection Newton\n  set Extrapolated initial guess = always\n"
      << "  set Reuse Jacobian = true\nend\n"
      << "subsection Output\n  set Directory = output_static_drop\n"
      << "  set Progress = false\nend\n";
    return s.str();
  }

  /** Mean pressure inside (phi > 0.99) minus outside (phi < 0.01). */
  double
  pressure_jump(const Simulator &sim)
  {
    const auto         &dofs = sim.dof_handler();
    const MappingQ<dim> mapping(1);
    const QGauss<dim>   q(3);
    FEValues<dim>       fev(mapping,
                      dofs.get_fe(),
                      q,
                      update_values | update_JxW_values |
                        update_quadrature_points);
    std::vector<double> p(q.size()), phi(q.size());
    double              in[2] = {0., 0.}, out[2] = {0., 0.};
    const bool          axi = sim.parameters().geometry.coordinate_system ==
                     CoordinateSystem::axisymmetric;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fev.reinit(cell);
          fev[FEValuesExtractors::Scalar(Layout::pressure)].get_function_values(
            sim.solution(), p);
          fev[FEValuesExtractors::Scalar(Layout::phase_field)]
            .get_function_values(sim.solution(), phi);
          for (unsigned int k = 0; k < q.size(); ++k)
            {
              const double w =
                fev.JxW(k) * (axi ? fev.quadrature_point(k)[0] : 1.);
              if (phi[k] > 0.99)
                {
                  in[0] += p[k] * w;
                  in[1] += w;
                }
              else if (phi[k] < 0.01)
                {
                  out[0] += p[k] * w;
                  out[1] += w;
                }
            }
        }
    Utilities::MPI::sum(in, MPI_COMM_WORLD, in);
    Utilities::MPI::sum(out, MPI_COMM_WORLD, out);
    return in[0] / in[1] - out[0] / out[1];
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  out << std::setprecision(3);
  for (const bool axi : {false, true})
    {
      const std::string name  = axi ? "axisymmetric" : "planar";
      const double      exact = (axi ? 2. : 1.) * 1. / 0.25;
      // Runs a variant on levels 2 and 3; returns the largest speed at the
      // end on each.
      const auto run = [&](const Variant v, const std::string &label) {
        std::array<double, 2> speed, energy;
        for (const unsigned int level : {2u, 3u})
          {
            Parameters::All  parameters;
            ParameterHandler prm;
            parameters.read_from_string(input(axi, level, v), prm);
            Simulator sim(parameters, MPI_COMM_WORLD);
            sim.run();
            const double jump  = pressure_jump(sim);
            const double error = std::abs(jump - exact) / exact;
            speed[level - 2]   = sim.statistics().last.max_fluid_speed;
            energy[level - 2]  = sim.statistics().last.fluid_kinetic_energy;
            out << name << label << " h = 1/" << 4 * (1 << level)
                << ": jump / Laplace value = " << std::fixed
                << std::setprecision(3) << jump / exact << std::defaultfloat;
            if (level == 3)
              out << ", within 2 %: " << (error < 0.02 ? "yes" : "NO");
            out << std::endl;
            out << "  relative volume drift below 1e-6: "
                << (sim.statistics().max_volume_drift < 1e-6 ? "yes" : "NO")
                << std::endl;
          }
        // The stress form with epsilon = h/2 is run for the comparison
        // below only. The kinetic energy measures the currents of the whole
        // field. The curvature form runs at a tenth of the mobility: at 0.1
        // the regularisation moved the interface at the axisymmetric pole,
        // and the largest speed there did not fall (doc/fluid-validation.md).
        if (v.fixed_epsilon || v.curvature)
          out << name << label
              << ": spurious currents (largest speed) smaller on the finer "
                 "mesh: "
              << (speed[1] < speed[0] ? "yes" : "NO") << std::endl;
        if (v.curvature)
          out << name << label
              << ": spurious currents (kinetic energy) smaller on the finer "
                 "mesh: "
              << (energy[1] < energy[0] ? "yes" : "NO") << std::endl;
        return speed;
      };
      run({true, false}, "");
      const auto stress = run({false, false}, ", epsilon = h/2, stress form");
      const auto curvature =
        run({false, true}, ", epsilon = h/2, curvature form");
      out << name
          << ": curvature-form currents below 1/10 of the stress form's "
             "on the finer mesh: "
          << (curvature[1] < 0.1 * stress[1] ? "yes" : "NO") << std::endl;
    }
}
