#include <deal.II/dofs/dof_tools.h>

#include <impinge/postprocess/displacement_mapping.h>

namespace impinge
{
  using namespace dealii;

  DisplacementMapping::DisplacementMapping(
    const DoFHandler<dim>                    &dofs,
    const TrilinosWrappers::MPI::BlockVector &solution,
    const unsigned int                        degree)
    : displacement_dofs(dofs.get_triangulation())
  {
    // The system is FESystem(v, u, p, phi) with u its base element 1.
    constexpr unsigned int u_base = 1;
    const auto            &fe     = dofs.get_fe();
    AssertThrow(fe.n_base_elements() == Layout::n_blocks &&
                  fe.base_element(u_base).n_components() == dim,
                ExcInternalError());
    displacement_dofs.distribute_dofs(fe.base_element(u_base));

    const IndexSet owned = displacement_dofs.locally_owned_dofs();
    IndexSet       relevant;
    DoFTools::extract_locally_relevant_dofs(displacement_dofs, relevant);
    const MPI_Comm comm = solution.block(0).get_mpi_communicator();
    TrilinosWrappers::MPI::Vector owned_u(owned, comm);

    std::vector<types::global_dof_index> system_indices(fe.n_dofs_per_cell()),
      u_indices(displacement_dofs.get_fe().n_dofs_per_cell());
    for (const auto &cell : displacement_dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const typename DoFHandler<dim>::active_cell_iterator system_cell(
            &dofs.get_triangulation(), cell->level(), cell->index(), &dofs);
          system_cell->get_dof_indices(system_indices);
          cell->get_dof_indices(u_indices);
          for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
            {
              const auto base = fe.system_to_base_index(i);
              if (base.first.first != u_base)
                continue;
              const auto k = u_indices[base.second];
              if (owned.is_element(k))
                owned_u(k) = solution(system_indices[i]);
            }
        }
    owned_u.compress(VectorOperation::insert);
    displacement.reinit(owned, relevant, comm);
    displacement = owned_u;
    eulerian =
      std::make_unique<MappingQEulerian<dim, TrilinosWrappers::MPI::Vector>>(
        degree, displacement_dofs, displacement);
  }
} // namespace impinge
