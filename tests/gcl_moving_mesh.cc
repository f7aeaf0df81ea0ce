// Geometric conservation: a uniform flow (v = (1, 0.5), phi = 1) on a mesh
// that moves with the prescribed displacement
// u = A sin(pi x) sin(pi y) sin(2 pi t), A = 0.05 (mesh velocities up to
// 0.3), must stay uniform to round-off: the ALE momentum equation sees no
// gradients, and the conservative phase-field equation, written with the
// geometry of the step's midpoint, satisfies the discrete geometric
// conservation law (J_{n+1} - J_n)/dt = J div w exactly in planar 2-D.
// Inflow on the left, bottom and right, an open top.

#include <deal.II/lac/vector.h>

#include <impinge/solver/simulator.h>

#include <cmath>

#include "tests.h"

using namespace dealii;
using namespace impinge;

namespace
{
  void
  check(const Simulator &sim, std::ostream &out)
  {
    // Largest deviations over the locally owned DoFs of each block.
    const auto                          &x  = sim.solution();
    double                               dv = 0., dp = 0., dphi = 0., umax = 0.;
    double                               p_ref  = 0.;
    bool                                 have_p = false;
    const auto                          &fe     = sim.dof_handler().get_fe();
    std::vector<types::global_dof_index> local(fe.n_dofs_per_cell());
    for (const auto &cell : sim.dof_handler().active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(local);
          for (unsigned int i = 0; i < local.size(); ++i)
            {
              const unsigned int c     = fe.system_to_component_index(i).first;
              const double       value = x(local[i]);
              if (c < Layout::displacement)
                dv = std::max(dv, std::abs(value - (c == 0 ? 1. : 0.5)));
              else if (c < Layout::pressure)
                umax = std::max(umax, std::abs(value));
              else if (c == Layout::pressure)
                {
                  if (!have_p)
                    p_ref = value, have_p = true;
                  dp = std::max(dp, std::abs(value - p_ref));
                }
              else
                dphi = std::max(dphi, std::abs(value - 1.));
            }
        }
    dv   = Utilities::MPI::max(dv, MPI_COMM_WORLD);
    dp   = Utilities::MPI::max(dp, MPI_COMM_WORLD);
    dphi = Utilities::MPI::max(dphi, MPI_COMM_WORLD);
    umax = Utilities::MPI::max(umax, MPI_COMM_WORLD);
    out << "steps: " << sim.statistics().steps << std::endl;
    out << "the mesh moved (max |u| > 0.01): " << (umax > 0.01 ? "yes" : "NO")
        << std::endl;
    out << "velocity uniform to 1e-10: " << (dv < 1e-10 ? "yes" : "NO")
        << std::endl;
    out << "pressure uniform to 1e-8: " << (dp < 1e-8 ? "yes" : "NO")
        << std::endl;
    out << "phase field uniform to 1e-10: " << (dphi < 1e-10 ? "yes" : "NO")
        << std::endl;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out   = impinge_tests::output();
  const std::string                input = R"(
subsection Geometry
  set Coordinate system = planar
  set Width = 1
  set Fluid height = 1
  set Solid region = false
  set Coarse cell size = 0.25
end
subsection Physics
  set Gravity = 0, 0
end
subsection Fluid
  set Liquid density = 1000
  set Liquid viscosity = 0.01
  set Surface tension = 0
  set Mobility = 1
  set Inflow phase field = 1
  set Mesh motion = prescribed
  subsection Mesh displacement
    set Function expression = A*sin(pi*x)*sin(pi*y)*sin(2*pi*t); A*sin(pi*x)*sin(pi*y)*sin(2*pi*t)
    set Function constants = A=0.05
  end
end
subsection Time stepping
  set Time step = 0.05
  set End time = 0.4
end
subsection Mesh refinement
  set Initial global refinements = 2
  set Maximum level = 2
end
subsection Boundary conditions
  set Roller =
  set Prescribed displacement = 0, 1, 5
  set Open = 4
  subsection Velocity function
    set Function expression = 1; 0.5
  end
end
subsection Initial conditions
  set Phase field = 1
  subsection Velocity
    set Function expression = 1; 0.5
  end
end
subsection Output
  set Directory = output_gcl
  set Progress = false
end
)";
  // Backward Euler, then BDF2 for the momentum and mesh velocity.
  for (const bool bdf2 : {false, true})
    {
      std::string text = input;
      if (bdf2)
        text.replace(text.find("  set End time"), 0, "  set Scheme = BDF2\n");
      Parameters::All  parameters;
      ParameterHandler prm;
      parameters.read_from_string(text, prm);
      Simulator sim(parameters, MPI_COMM_WORLD);
      sim.run();
      out << (bdf2 ? "BDF2" : "backward Euler") << std::endl;
      check(sim, out);
    }
}
