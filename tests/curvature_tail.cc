// The curvature form's recovery of kappa_h in the tails of the profile
// (<Fluid/Curvature tail threshold>, doc/fluid.md section 4). A planar
// circle of radius R = 1/4 with the exact profile phi = 1/(1 + exp((r -
// R)/epsilon)), epsilon = h/2, on a uniform mesh (h = 1/64), once as it is
// and once with one tail node ten epsilon outside the interface emptied
// (phi 4.5e-5 -> 4.5e-7), as the slow currents at a contact line empty a
// wall node. With the profile distance everywhere (threshold 0) that node
// must change kappa_h by more than 1/R (measured 6.8/R) and put the
// curvature of the tail (1e-5 < phi < 1e-4, outside) more than 1/R off
// the circle's 1/r through each node. With the tails' distance
// extrapolated from the band (threshold 1e-3, as in prm/sessile_drop.prm)
// kappa_h must not change (to 1e-10 of 1/R; measured 1e-14), and in the
// tail it must stay within 0.5/R of the circle's (measured 0.25/R, against
// 0.15/R for the profile distance of the exact profile: the extrapolation
// is linear, and on a circle it misses |t|^2/(2r) for a tangential offset
// t between the nodes, up to h^2/r per node layer). In the band
// (min(phi, 1 - phi) > 1e-2) kappa_h must be within 1 % of 1/R either way
// (measured 0.10 % and 0.13 %).

#include <deal.II/base/mpi.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/mapping_q.h>

#include <impinge/solver/simulator.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "tests.h"

using namespace dealii;
using namespace impinge;
using impinge_tests::check;

namespace
{
  constexpr double R = 0.25, h = 1. / 64., eps = h / 2.;

  std::string
  input(const double tau, const bool emptied)
  {
    std::ostringstream s;
    s.precision(17);
    s << "subsection Geometry\n  set Coordinate system = planar\n"
      << "  set Width = 1\n  set Fluid height = 1\n"
      << "  set Solid region = false\n  set Coarse cell size = 0.25\nend\n"
      << "subsection Physics\n  set Gravity = 0, 0\nend\n"
      << "subsection Fluid\n"
      << "  set Liquid density = 1000\n  set Liquid viscosity = 1\n"
      << "  set Gas density = 1\n  set Gas viscosity = 0.01\n"
      << "  set Surface tension = 1\n  set Mobility = 0.01\n"
      << "  set Interface thickness = " << eps << "\n"
      << "  set Surface force = curvature\n"
      << "  set Surface tension treatment = semi-implicit\n"
      << "  set Curvature tail threshold = " << tau << "\nend\n"
      << "subsection Time stepping\n  set Time step = 1e-6\n"
      << "  set End time = 1e-6\nend\n"
      << "subsection Mesh refinement\n"
      << "  set Initial global refinements = 4\n"
      << "  set Maximum level = 4\n  set Interface refinement = false\nend\n"
      << "subsection Boundary conditions\n  set Fixed = 0, 1, 4, 5\n  set Roller =\nend\n"
      << "subsection Initial conditions\n"
      << "  set Phase field = 1 / (1 + exp((sqrt((x - 0.5)^2 + (y - 0.5)^2) "
         "- R) / ep)) * (1 - a * exp(-((x - xh)^2 + (y - 0.5)^2) / (0.15 * "
         "h)^2))\n"
      << "  set Phase field constants = R=" << R << ", ep=" << eps
      << ", h=" << h << ", xh=" << 0.5 + R + 10. * eps
      << ", a=" << (emptied ? 0.99 : 0.) << "\nend\n"
      << "subsection Output\n  set Directory = output_curvature_tail\n"
      << "  set Progress = false\nend\n";
    return s.str();
  }

  /** phi and kappa_h at the phase-field nodes of the rank, by position. */
  struct Nodes
  {
    std::map<std::pair<long, long>, std::pair<double, double>> values;
  };

  Nodes
  run(const double tau, const bool emptied)
  {
    Parameters::All  parameters;
    ParameterHandler prm;
    parameters.read_from_string(input(tau, emptied), prm);
    Simulator sim(parameters, MPI_COMM_WORLD);
    sim.run();
    const auto                                   &dofs = sim.dof_handler();
    std::map<types::global_dof_index, Point<dim>> points;
    DoFTools::map_dofs_to_support_points(MappingQ<dim>(1), dofs, points);
    std::vector<unsigned int>            component(dofs.n_dofs(), 0);
    std::vector<types::global_dof_index> local(dofs.get_fe().n_dofs_per_cell());
    Nodes                                nodes;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(local);
          for (unsigned int i = 0; i < local.size(); ++i)
            if (dofs.get_fe().system_to_component_index(i).first ==
                Layout::phase_field)
              {
                const Point<dim> &x = points.at(local[i]);
                nodes.values[{std::lround(x[0] / h), std::lround(x[1] / h)}] = {
                  sim.solution()(local[i]),
                  sim.interface_curvature()(local[i])};
              }
        }
    return nodes;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();

  // Per threshold: the largest change of kappa_h that emptying the node
  // makes; the largest error |kappa_h - 1/r| R in the band of the exact
  // profile, and in the tail (1e-5 < phi < 1e-4, outside) of the exact
  // and of the emptied one.
  std::array<double, 2> change{}, band{}, tail_exact{}, tail_emptied{};
  unsigned int          n_tail = 0;
  for (const unsigned int k : {0u, 1u})
    {
      const Nodes full    = run(k == 0 ? 0. : 1e-3, false),
                  emptied = run(k == 0 ? 0. : 1e-3, true);
      for (const auto &[key, value] : full.values)
        {
          const double kappa = emptied.values.at(key).second;
          change[k] = std::max(change[k], std::abs(kappa - value.second));
          const double r =
            std::hypot(key.first * h - 0.5, key.second * h - 0.5);
          const double phi = value.first, p = std::min(phi, 1. - phi);
          if (p > 1e-2)
            band[k] = std::max(band[k], std::abs(value.second - 1. / r) * R);
          if (p > 1e-5 && p < 1e-4 && r > R)
            {
              tail_exact[k] =
                std::max(tail_exact[k], std::abs(value.second - 1. / r) * R);
              tail_emptied[k] =
                std::max(tail_emptied[k], std::abs(kappa - 1. / r) * R);
              n_tail += k;
            }
        }
    }
  for (auto *v : {&change, &band, &tail_exact, &tail_emptied})
    for (auto &x : *v)
      x = Utilities::MPI::max(x, MPI_COMM_WORLD);
  n_tail = Utilities::MPI::sum(n_tail, MPI_COMM_WORLD);

  out << "profile distance: the emptied node changes kappa_h by more than "
         "1/R: "
      << check(change[0] > 1. / R)
      << ", kappa_h in the tail more than 1/R off the circle's: "
      << check(tail_emptied[0] > 1.) << '\n'
      << "extrapolated tails: kappa_h unchanged by the emptied node: "
      << check(change[1] < 1e-10 / R)
      << ", in the tail within 0.5/R of the circle's: "
      << check(n_tail > 0 && tail_emptied[1] < 0.5) << '\n'
      << "band: kappa_h within 1 % of 1/R of the circle's, profile distance: "
      << check(band[0] < 0.01)
      << ", extrapolated tails: " << check(band[1] < 0.01) << '\n';
}
