// A liquid layer at rest on an elastic substrate under gravity, two-way
// coupled (axisymmetric and planar): a cylinder (or strip) of water, 1 m
// deep, open to zero pressure at the top, over 1 m of solid (E = 1e9 Pa,
// nu = 0.3, rho_s = 2000 kg/m^3) on a fixed bottom, with rollers on the
// axis and the outer side. The static solution is known in closed form:
// hydrostatic pressure in the liquid, uniaxial strain in the solid with
// sigma_zz = -(rho_l g H_l + rho_s g (H_s - z)) and the surface settling by
// (rho_l g H_l H_s + rho_s g H_s^2 / 2) / (lambda + 2 mu).
//
// Checked: the consistent load on the solid (the solid cells' residual on
// the interface rows) equals the liquid's weight; the fluid traction
// integrated over the interface (the fluid cells' residual on the same
// rows) equals the solid's reaction to solver tolerance, and the face
// integral of the pressure agrees; the support carries liquid and solid
// weight; the surface settlement matches the closed form; the liquid stays
// at rest and its volume is conserved. The same case one-way coupled (the
// fluid on a rigid wall writing its wall traction, then the solid alone
// under it, read back from the file) gives the same support force and
// settlement, and the recorded history, read by a separate solid-only run
// of its own parameter file, settles a substrate twice as stiff by half as
// much.

#include <deal.II/base/numbers.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>

#include <impinge/solver/one_way.h>
#include <impinge/solver/simulator.h>

#include <cmath>
#include <memory>
#include <sstream>

#include "tests.h"

using namespace dealii;
using namespace impinge;
using impinge_tests::check;

namespace
{
  std::string
  input(const bool         axisymmetric,
        const std::string &coupling,
        const double       dt       = 1.,
        const double       end_time = 4.)
  {
    std::ostringstream s;
    s << "subsection Geometry\n"
      << "  set Coordinate system = "
      << (axisymmetric ? "axisymmetric" : "planar") << "\n"
      << "  set Width = 0.25\n  set Fluid height = 1\n"
      << "  set Solid height = 1\n  set Solid region = true\n"
      << "  set Coarse cell size = 0.25\nend\n"
      << "subsection Solid\n  set Density = 2000\n"
      << "  set Young's modulus = 1e9\n  set Poisson ratio = 0.3\nend\n"
      << "subsection Physics\n  set Gravity = 0, -10\n"
      << "  set Coupling = " << coupling << "\nend\n"
      << "subsection Fluid\n"
      << "  set Liquid density = 1000\n  set Liquid viscosity = 1\n"
      << "  set Gas density = 1\n  set Gas viscosity = 0.01\n"
      << "  set Surface tension = 0\n  set Mesh motion = harmonic\nend\n"
      << "subsection Time stepping\n  set Scheme = theta\n  set Theta = 1\n"
      << "  set Time step = " << dt << "\n  set CFL number = 0\n"
      << "  set End time = " << end_time << "\nend\n"
      << "subsection Mesh refinement\n"
      << "  set Initial global refinements = 1\n  set Maximum level = 1\nend\n"
      << "subsection Linear solver\n  set Method = direct\nend\n"
      << "subsection Boundary conditions\n"
      << "  set Roller = 0, 3, 5\n  set Fixed = 2\n  set Open = 4\nend\n"
      << "subsection Initial conditions\n  set Phase field = 1\n"
      << "  set Project velocity = false\nend\n"
      << "subsection Output\n  set Directory = output_fsi_hydrostatic\n"
      << "  set Progress = false\nend\n";
    return s.str();
  }

  /** Largest |u| on the substrate surface (boundary id 1 of a solid-only
   * mesh). */
  double
  surface_displacement(const Simulator &sim)
  {
    const auto                 &dofs = sim.dof_handler();
    const MappingQ<dim>         mapping(1);
    const QGauss<dim - 1>       q(3);
    FEFaceValues<dim>           ffev(mapping, dofs.get_fe(), q, update_values);
    std::vector<Tensor<1, dim>> u(q.size());
    double                      largest = 0.;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto f : cell->face_indices())
          if (cell->at_boundary(f) && cell->face(f)->boundary_id() == 1)
            {
              ffev.reinit(cell, f);
              ffev[FEValuesExtractors::Vector(Layout::displacement)]
                .get_function_values(sim.solution(), u);
              for (const auto &uk : u)
                largest = std::max(largest, uk.norm());
            }
    return Utilities::MPI::max(largest, MPI_COMM_WORLD);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  out << std::setprecision(3);
  for (const bool axi : {true, false})
    {
      Parameters::All  parameters;
      ParameterHandler prm;
      parameters.read_from_string(input(axi, "two-way"), prm);
      Simulator sim(parameters, MPI_COMM_WORLD);
      sim.run();

      const double g = 10., rho_l = 1000., rho_s = 2000., H = 1., W = 0.25;
      const double E = 1e9, nu = 0.3;
      const double M        = E * (1. - nu) / ((1. + nu) * (1. - 2. * nu));
      const double area     = axi ? numbers::PI * W * W : W;
      const double weight_l = rho_l * g * H * area;
      const double weight_s = rho_s * g * H * area;
      const double settlement =
        (rho_l * g * H * H + 0.5 * rho_s * g * H * H) / M;

      const auto &q     = sim.statistics().last;
      const auto &loads = q.loads;
      out << (axi ? "axisymmetric" : "planar") << ":\n"
          << "  load on the solid / liquid weight: " << std::fixed
          << std::setprecision(6) << -loads.on_solid[1] / weight_l
          << std::defaultfloat << std::setprecision(3) << ", within 1e-6: "
          << check(std::abs(loads.on_solid[1] + weight_l) < 1e-6 * weight_l)
          << '\n'
          << "  fluid traction equals the solid's reaction to 1e-9: "
          << check(std::abs(loads.on_solid[1] - loads.from_fluid[1]) <
                   1e-9 * weight_l)
          << '\n'
          << "  face integral of the pressure within 1e-5 of the weight: "
          << check(std::abs(q.wall_force - weight_l) < 1e-5 * weight_l) << '\n'
          << "  support force / total weight: " << std::fixed
          << std::setprecision(6) << loads.support[1] / (weight_l + weight_s)
          << std::defaultfloat << std::setprecision(3) << ", within 1e-6: "
          << check(std::abs(loads.support[1] - weight_l - weight_s) <
                   1e-6 * (weight_l + weight_s))
          << '\n'
          << "  surface settlement / closed form: " << std::fixed
          << std::setprecision(4) << q.max_interface_displacement / settlement
          << std::defaultfloat << std::setprecision(3) << ", within 1e-3: "
          << check(std::abs(q.max_interface_displacement - settlement) <
                   1e-3 * settlement)
          << '\n'
          << "  liquid at rest (max speed below 1e-9 m/s): "
          << check(q.max_fluid_speed < 1e-9) << '\n'
          << "  volume conserved to 1e-10: "
          << check(sim.statistics().max_volume_drift < 1e-10) << '\n';

      // Partitioned: the same steps by fluid-solid iterations reach the
      // monolithic state, at rest and, over the first steps of the sudden
      // loading (dt = 1e-4 s, a tenth of the solid's wave transit), in the
      // transient.
      for (const double dt : {1., 1e-4})
        {
          const double end = dt == 1. ? 4. : 5e-4;
          const auto   run = [&](const std::string &coupling) {
            Parameters::All  p;
            ParameterHandler h;
            p.read_from_string(input(axi, coupling, dt, end), h);
            auto s = std::make_unique<Simulator>(p, MPI_COMM_WORLD);
            s->run();
            return std::make_pair(s->statistics().last,
                                  s->statistics().coupling_iterations);
          };
          const auto [mono, none]       = run("two-way");
          const auto [part, iterations] = run("partitioned");
          const double ref              = mono.max_interface_displacement;
          out << "  partitioned, dt = " << dt
              << ": interface displacement / monolithic " << std::fixed
              << std::setprecision(6) << part.max_interface_displacement / ref
              << std::defaultfloat << std::setprecision(3) << ", within 1e-6: "
              << check(std::abs(part.max_interface_displacement - ref) <
                         1e-6 * ref &&
                       none == 0 && iterations > 0)
              << ", interface load within 1e-6: "
              << check(
                   std::abs(part.loads.on_solid[1] - mono.loads.on_solid[1]) <
                   1e-6 * std::abs(mono.loads.on_solid[1]))
              << '\n';
        }

      // One-way: the two phases of run_one_way, kept to look at the solid.
      Parameters::All  one_way;
      ParameterHandler prm_one_way;
      one_way.read_from_string(input(axi, "one-way"), prm_one_way);
      const Parameters::All fluid = one_way_fluid_parameters(one_way);
      {
        Simulator fluid_sim(fluid, MPI_COMM_WORLD);
        fluid_sim.run();
      }
      MPI_Barrier(MPI_COMM_WORLD);
      const Parameters::All solid =
        one_way_solid_parameters(one_way,
                                 fluid.output.directory + "/wall_traction.csv");
      Simulator solid_sim(solid, MPI_COMM_WORLD);
      solid_sim.run();
      const double support = solid_sim.statistics().last.loads.support[1];
      const double u_top   = surface_displacement(solid_sim);
      out << "  one-way: support force / total weight: " << std::fixed
          << std::setprecision(6) << support / (weight_l + weight_s)
          << ", settlement / closed form: " << std::setprecision(4)
          << u_top / settlement << std::defaultfloat << std::setprecision(3)
          << ", both within 1e-3: "
          << check(std::abs(support - weight_l - weight_s) <
                     1e-3 * (weight_l + weight_s) &&
                   std::abs(u_top - settlement) < 1e-3 * settlement)
          << '\n';

      // The recorded history also drives a separate solid-only run of its
      // own parameter file: here a substrate twice as stiff, which settles
      // half as far under the same liquid.
      {
        std::ostringstream text;
        text << "subsection Geometry\n"
             << "  set Coordinate system = "
             << (axi ? "axisymmetric" : "planar") << "\n"
             << "  set Width = 0.25\n  set Solid height = 1\n"
             << "  set Fluid region = false\n"
             << "  set Coarse cell size = 0.25\nend\n"
             << "subsection Solid\n  set Density = 2000\n"
             << "  set Young's modulus = 2e9\n  set Poisson ratio = 0.3\n"
             << "end\n"
             << "subsection Physics\n  set Gravity = 0, -10\nend\n"
             << "subsection Time stepping\n  set Scheme = theta\n"
             << "  set Theta = 1\n  set Time step = 1\n"
             << "  set CFL number = 0\n  set End time = 4\nend\n"
             << "subsection Mesh refinement\n"
             << "  set Initial global refinements = 1\n"
             << "  set Maximum level = 1\nend\n"
             << "subsection Linear solver\n  set Method = direct\nend\n"
             << "subsection Boundary conditions\n"
             << "  set Roller = 0, 3\n  set Fixed = 2\n  set Traction = 1\n"
             << "  set Traction file = " << fluid.output.directory
             << "/wall_traction.csv\nend\n"
             << "subsection Output\n"
             << "  set Directory = output_fsi_hydrostatic_solid_only\n"
             << "  set Progress = false\nend\n";
        Parameters::All  p;
        ParameterHandler h;
        p.read_from_string(text.str(), h);
        Simulator separate(p, MPI_COMM_WORLD);
        separate.run();
        const double stiff_support =
          separate.statistics().last.loads.support[1];
        const double stiff_u_top      = surface_displacement(separate);
        const double stiff_settlement = 0.5 * settlement;
        out << "  one-way, separate solid-only run from the file, E doubled: "
               "support force / total weight: "
            << std::fixed << std::setprecision(6)
            << stiff_support / (weight_l + weight_s)
            << ", settlement / closed form: " << std::setprecision(4)
            << stiff_u_top / stiff_settlement << std::defaultfloat
            << std::setprecision(3) << ", both within 1e-3: "
            << check(std::abs(stiff_support - weight_l - weight_s) <
                       1e-3 * (weight_l + weight_s) &&
                     std::abs(stiff_u_top - stiff_settlement) <
                       1e-3 * stiff_settlement)
            << '\n';
      }
    }
}
