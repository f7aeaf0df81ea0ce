// The Newton Jacobian of the whole ALE fluid-solid system against central
// finite differences of the residual. A water drop falls onto a soft
// elastic substrate (two-way coupling, harmonic mesh motion, surface
// tension, gravity), planar and axisymmetric, on a small adaptive mesh with
// hanging nodes; after two steps the state is moved off the old state in
// every field (so that mesh velocity, convection, the ALE geometry terms
// and the time terms are all active, the mesh visibly deformed) and the
// assembled J d is compared with (R(x + e d) - R(x - e d)) / 2e along a
// pseudo-random direction d. An exact (Sacado) Jacobian agrees to about
// 1e-9; a missing term gives 1e-3 or more. The SUPG runs are repeated with
// the balanced curvature force (its curvature is that of the step's start,
// so the force sigma kappa_h grad phi_{n+1} is differentiated in phi and
// in the mesh displacement). The SUPG run without it is repeated with the
// mesh stiffness k_f (h_f/h_K)^2 J^-2, which depends on the displacement.
// The Galerkin run is repeated with the do-nothing form of the open top
// boundary, whose face term mu L^T n depends on velocity and displacement.
// The error is measured in all, per block against the block's own norm (the
// phase field's and the pressure's rows are small next to the velocity's)
// and on the rows of the open boundary's DoFs, where the face terms enter.
// The SUPG run is repeated with grad-div stabilisation (<Fluid/Grad-div> =
// 1, as the droplet case files set it), whose coefficient
// mu + rho |a| h depends on phi and v.
// The SUPG run is repeated on a rigid substrate with a fixed mesh, where
// the fluid cells are linearised in v, p and phi only (their displacement
// DoFs are all fixed at zero): the reduced Jacobian must pass the same check.

#include <impinge/solver/simulator.h>

#include <sstream>
#include <tuple>

#include "tests.h"

using namespace dealii;
using namespace impinge;

namespace
{
  std::string
  input(const bool axisymmetric,
        const bool supg,
        const bool curvature,
        const bool stiffened,
        const bool do_nothing,
        const bool rigid,
        const bool grad_div)
  {
    std::ostringstream fluid;
    fluid << "  set SUPG = " << (supg ? "true" : "false")
          << "\n  set Grad-div = " << (grad_div ? 1 : 0)
          << "\n  set Surface force = " << (curvature ? "curvature" : "stress")
          << "\n  set Mesh size exponent = " << (stiffened ? 2 : 1)
          << "\n  set Mesh Jacobian exponent = " << (stiffened ? 2 : 0)
          << "\n  set Mesh stretch exponent = " << (stiffened ? 2 : 0) << "\n";
    return impinge_tests::drop_on_soft_substrate(
      axisymmetric,
      fluid.str(),
      std::string("subsection Linear solver\n  set Method = direct\nend\n") +
        (do_nothing ? "subsection Boundary conditions\n"
                      "  set Open form = do-nothing\nend\n" :
                      "") +
        (rigid ? "subsection Physics\n  set Coupling = rigid\nend\n"
                 "subsection Fluid\n  set Mesh motion = none\nend\n" :
                 "") +
        "subsection Output\n  set Directory = output_jacobian_fd\n"
        "  set Progress = false\nend\n");
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();
  for (const bool axi : {false, true})
    for (const auto &[supg, curvature, stiffened, do_nothing, rigid, grad_div] :
         {std::tuple(false, false, false, false, false, false),
          std::tuple(false, false, false, true, false, false),
          std::tuple(true, false, false, false, false, false),
          std::tuple(true, true, false, false, false, false),
          std::tuple(true, false, true, false, false, false),
          std::tuple(true, false, false, false, false, true),
          std::tuple(true, false, false, false, true, false)})
      {
        Parameters::All  parameters;
        ParameterHandler prm;
        parameters.read_from_string(
          input(axi, supg, curvature, stiffened, do_nothing, rigid, grad_div),
          prm);
        Simulator sim(parameters, MPI_COMM_WORLD);
        sim.run();
        const JacobianError error = sim.jacobian_error(0.02, 0.1, 1e-3);
        out << (axi ? "axisymmetric" : "planar")
            << (supg ? ", SUPG" : ", Galerkin")
            << (curvature ? ", curvature force" : "")
            << (stiffened ? ", Jacobian-stiffened mesh" : "")
            << (do_nothing ? ", do-nothing outflow" : "")
            << (grad_div ? ", grad-div" : "")
            << (rigid ? ", rigid substrate and fixed mesh" : "")
            << ": |J d - FD| / |J d| below 1e-6 in all, in the v, u, p, phi "
               "blocks and on the open boundary: "
            << (error.max() < 1e-6 ? "yes" : "NO") << std::endl;
        if (!rigid)
          {
            // The pattern holds the couplings the residual has: the mesh
            // rows none in v, p or phi, continuity and the phase field
            // none in each other (Simulator::make_cell_couplings()).
            using namespace Layout;
            const auto &J   = sim.jacobian();
            const auto  nnz = [&](const unsigned int i, const unsigned int j) {
              return J.block(i, j).n_nonzero_elements();
            };
            out << "  blocks u-p, u-phi, p-phi, phi-p without entries, u-v "
                   "with fewer than v-u: "
                << (nnz(displacement_block, pressure_block) +
                            nnz(displacement_block, phase_field_block) +
                            nnz(pressure_block, phase_field_block) +
                            nnz(phase_field_block, pressure_block) ==
                          0 &&
                        nnz(displacement_block, velocity_block) <
                          nnz(velocity_block, displacement_block) ?
                      "yes" :
                      "NO")
                << std::endl;
          }
        else
          out << "  fluid cells linearised without the displacement: "
              << (sim.n_fixed_mesh_linearizations() > 0 ? "yes" : "NO")
              << std::endl;
        std::cerr << "jacobian error " << error.total << ", blocks";
        for (const double b : error.block)
          std::cerr << ' ' << b;
        std::cerr << ", open boundary " << error.open_boundary << std::endl;
      }
}
