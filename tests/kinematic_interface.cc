// The kinematic equation on a fluid-solid interface along which the cells
// change level. A water drop falls onto a soft elastic substrate (two-way
// coupling, harmonic mesh motion, backward Euler, axisymmetric; the planar
// case of the same drop has one level along the substrate), on the adaptive
// mesh of the initial interface refinement: fluid cells at
// two levels meet the substrate, so the interface has DoFs that no solid
// cell owns (the face midpoints of coarser fluid cells, to which the finer
// solid's vertices are constrained) and fluid hanging nodes whose masters
// lie on it. Two steps; after each, at every DoF of a solid cell,
// v = (u - u_n)/dt must hold to solver tolerance. Checked: the mesh has both
// kinds of DoF, and the largest |v - (u - u_n)/dt| is below 1e-8 of the
// largest |v| on the substrate. (Left to the mesh equation, the interface
// rows of the coarse side summed it with the condensed kinematic rows, and
// v there followed neither.)

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/lac/affine_constraints.h>

#include <impinge/core/types.h>
#include <impinge/solver/simulator.h>

#include <algorithm>
#include <cmath>

#include "tests.h"

using namespace dealii;
using namespace impinge;

namespace
{
  std::string
  input(const bool axisymmetric)
  {
    return impinge_tests::drop_on_soft_substrate(
      axisymmetric,
      "",
      "subsection Newton\n  set Relative residual tolerance = 1e-11\n"
      "  set Absolute residual tolerance = 1e-14\n"
      "  set Update tolerance = 1e-12\nend\n"
      "subsection Linear solver\n  set Method = direct\nend\n"
      "subsection Output\n  set Directory = output_kinematic_interface\n"
      "  set Progress = false\nend\n");
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  auto                            &out = impinge_tests::output();

  const bool axisymmetric = true;
  {
    Parameters::All  parameters;
    ParameterHandler prm;
    parameters.read_from_string(input(axisymmetric), prm);
    Simulator sim(parameters, MPI_COMM_WORLD);
    sim.setup();

    const auto    &dofs     = sim.dof_handler();
    const auto    &fe       = dofs.get_fe();
    const IndexSet relevant = DoFTools::extract_locally_relevant_dofs(dofs);
    AffineConstraints<double> hanging(relevant);
    DoFTools::make_hanging_node_constraints(dofs, hanging);
    hanging.close();

    // DoFs of solid cells; the (v, u) pairs of the owned ones.
    const unsigned int                   n = fe.n_dofs_per_cell();
    std::vector<types::global_dof_index> local(n);
    std::set<types::global_dof_index>    solid;
    std::vector<std::pair<types::global_dof_index, types::global_dof_index>>
                    pairs;
    const IndexSet &owned = dofs.locally_owned_dofs();
    for (const auto &cell : dofs.active_cell_iterators())
      if (!cell->is_artificial() && cell->material_id() == MaterialId::solid)
        {
          cell->get_dof_indices(local);
          solid.insert(local.begin(), local.end());
          if (cell->is_locally_owned())
            for (unsigned int i = 0; i < n; ++i)
              {
                const auto [c, k] = fe.system_to_component_index(i);
                if (c >= dim || !owned.is_element(local[i]))
                  continue;
                for (unsigned int j = 0; j < n; ++j)
                  if (fe.system_to_component_index(j) ==
                      std::make_pair(c + dim, k))
                    pairs.emplace_back(local[i], local[j]);
              }
        }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());

    // The two kinds of interface DoF that no solid cell owns.
    unsigned int                      to_fluid = 0, fluid_to_interface = 0;
    std::set<types::global_dof_index> fluid_owned;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() != MaterialId::solid)
        {
          cell->get_dof_indices(local);
          for (unsigned int i = 0; i < n; ++i)
            if (owned.is_element(local[i]) && solid.count(local[i]) == 0)
              fluid_owned.insert(local[i]);
        }
    for (const auto i : owned)
      if (const auto *line = hanging.get_constraint_entries(i))
        for (const auto &[m, w] : *line)
          {
            if (solid.count(i) > 0 && solid.count(m) == 0)
              ++to_fluid;
            if (fluid_owned.count(i) > 0 && solid.count(m) > 0)
              ++fluid_to_interface;
          }
    to_fluid = Utilities::MPI::sum(to_fluid, MPI_COMM_WORLD);
    fluid_to_interface =
      Utilities::MPI::sum(fluid_to_interface, MPI_COMM_WORLD);

    const double dt    = parameters.time_stepping.time_step;
    double       ratio = 0.;
    for (unsigned int step = 0; step < 2; ++step)
      {
        const TrilinosWrappers::MPI::BlockVector before = sim.solution();
        if (!sim.do_time_step(dt))
          out << "step " << step + 1 << " FAILED" << std::endl;
        const auto &now    = sim.solution();
        double      defect = 0., speed = 0.;
        for (const auto &[v, u] : pairs)
          {
            defect =
              std::max(defect, std::abs(now(v) - (now(u) - before(u)) / dt));
            speed = std::max(speed, std::abs(now(v)));
          }
        defect = Utilities::MPI::max(defect, MPI_COMM_WORLD);
        speed  = Utilities::MPI::max(speed, MPI_COMM_WORLD);
        ratio  = std::max(ratio, defect / speed);
        std::cerr << (axisymmetric ? "axisymmetric" : "planar") << " step "
                  << step + 1 << ": max |v - du/dt| " << defect << ", max |v| "
                  << speed << std::endl;
      }
    std::cerr << "solid DoFs constrained to fluid-only DoFs: " << to_fluid
              << ", fluid DoFs constrained to solid DoFs: "
              << fluid_to_interface << std::endl;

    out << (axisymmetric ? "axisymmetric" : "planar") << std::endl;
    out << "  solid DoFs constrained to fluid-only DoFs: "
        << (to_fluid > 0 ? "yes" : "NO") << std::endl;
    out << "  fluid DoFs constrained to solid DoFs: "
        << (fluid_to_interface > 0 ? "yes" : "NO") << std::endl;
    out << "  v = du/dt on the solid to 1e-8 of max |v|: "
        << (ratio < 1e-8 ? "yes" : "NO") << std::endl;
  }
}
