#ifndef impinge_postprocess_displacement_mapping_h
#define impinge_postprocess_displacement_mapping_h

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/mapping_q_eulerian.h>

#include <deal.II/lac/trilinos_parallel_block_vector.h>
#include <deal.II/lac/trilinos_vector.h>

#include <impinge/core/types.h>

#include <memory>

namespace impinge
{
  /**
   * The mapping x = X + u of a state, for output on the deformed
   * configuration. MappingQEulerian takes the displacement from the first
   * dim components of its DoFHandler, and the displacement is the second
   * vector base element of the (v, u, p, phi) system, so the u components
   * are copied cell by cell into a DoFHandler of that base element alone
   * (the same element on the same mesh: the copy is exact, hanging nodes
   * included). Works on any number of ranks: the copy runs over the owned
   * cells and the ghosted vector gives the ghost cells their values.
   */
  class DisplacementMapping
  {
  public:
    /**
     * @p dofs: the system's DoFHandler; @p solution: a ghosted state of it;
     * @p degree: the polynomial degree of the mapping.
     */
    DisplacementMapping(
      const dealii::DoFHandler<dim>                    &dofs,
      const dealii::TrilinosWrappers::MPI::BlockVector &solution,
      unsigned int                                      degree);

    const dealii::Mapping<dim> &
    mapping() const
    {
      return *eulerian;
    }

  private:
    dealii::DoFHandler<dim>               displacement_dofs;
    dealii::TrilinosWrappers::MPI::Vector displacement;
    std::unique_ptr<
      dealii::MappingQEulerian<dim, dealii::TrilinosWrappers::MPI::Vector>>
      eulerian;
  };
} // namespace impinge

#endif
