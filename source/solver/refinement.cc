#include <deal.II/base/quadrature_lib.h>

#include <deal.II/distributed/grid_refinement.h>
#include <deal.II/distributed/solution_transfer.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_values.h>

#include <deal.II/grid/grid_tools.h>

#include <deal.II/numerics/error_estimator.h>

#include <impinge/geometry/mesh.h>
#include <impinge/solver/block_preconditioner.h>
#include <impinge/solver/simulator.h>

#include <algorithm>

#include <Amesos_BaseSolver.h>
#include <Epetra_LinearProblem.h>

namespace impinge
{
  using namespace dealii;

  namespace
  {
    /** Flag cells of the refinement regions below their level; returns
     * whether any cell was flagged on any rank. */
    template <typename Triangulation>
    void
    flag_regions(Triangulation                                   &tria,
                 const std::vector<Parameters::RefinementRegion> &regions)
    {
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const auto &r : regions)
            {
              // A cell belongs to a box if the two overlap.
              const auto bb      = cell->bounding_box();
              bool       overlap = true;
              for (unsigned int d = 0; d < dim; ++d)
                overlap = overlap &&
                          bb.get_boundary_points().first[d] < r.upper[d] &&
                          bb.get_boundary_points().second[d] > r.lower[d];
              if (!overlap)
                continue;
              cell->clear_coarsen_flag();
              if (static_cast<unsigned int>(cell->level()) < r.level)
                cell->set_refine_flag();
            }
    }
  } // namespace

  void
  Simulator::refine_regions()
  {
    const auto &regions = prm.refinement.regions;
    if (regions.empty())
      return;
    unsigned int max_region_level = 0;
    for (const auto &r : regions)
      max_region_level =
        std::max(max_region_level, std::min(r.level, prm.refinement.max_level));
    for (unsigned int pass = 0; pass < max_region_level; ++pass)
      {
        flag_regions(triangulation, regions);
        for (const auto &cell : triangulation.active_cell_iterators())
          if (cell->is_locally_owned() &&
              static_cast<unsigned int>(cell->level()) >=
                prm.refinement.max_level)
            cell->clear_refine_flag();
        triangulation.execute_coarsening_and_refinement();
      }
  }

  void
  Simulator::flag_interface_cells(const bool coarsen_elsewhere)
  {
    const auto       &rp = prm.refinement;
    const QGauss<dim> quadrature(fe.degree + 1);
    FEValues<dim>     fev(mapping, fe, quadrature, update_values);
    const FEValuesExtractors::Scalar phase(Layout::phase_field);
    std::vector<double>              phi(quadrature.size());

    // Cells whose phi crosses the band, on owned and ghost cells.
    std::vector<char> marked(triangulation.n_active_cells(), 0);
    for (const auto &cell : dofs.active_cell_iterators())
      if (!cell->is_artificial() && !Geometry::is_solid(cell))
        {
          fev.reinit(cell);
          fev[phase].get_function_values(current, phi);
          const auto [lo, hi] = std::minmax_element(phi.begin(), phi.end());
          if (*hi >= rp.interface_band && *lo <= 1. - rp.interface_band)
            marked[cell->active_cell_index()] = 1;
        }
    // Grow by layers of cells that share a vertex. A rank sees the marks of
    // its ghost cells only as far as their own neighbours are visible to it,
    // so after each layer the owners' marks replace them: without this the
    // second layer, and the mesh, depended on the partition.
    const auto owners_marks = [&]() {
      GridTools::exchange_cell_data_to_ghosts<char, Triangulation<dim>>(
        triangulation,
        [&](const Triangulation<dim>::active_cell_iterator &cell)
          -> std_cxx17::optional<char> {
          return marked[cell->active_cell_index()];
        },
        [&](const Triangulation<dim>::active_cell_iterator &cell,
            const char mark) { marked[cell->active_cell_index()] = mark; });
    };
    for (unsigned int layer = 0; layer < rp.interface_layers; ++layer)
      {
        std::vector<char> vertex_marked(triangulation.n_vertices(), 0);
        for (const auto &cell : triangulation.active_cell_iterators())
          if (!cell->is_artificial() && marked[cell->active_cell_index()])
            for (const auto v : cell->vertex_indices())
              vertex_marked[cell->vertex_index(v)] = 1;
        for (const auto &cell : triangulation.active_cell_iterators())
          if (!cell->is_artificial() && !Geometry::is_solid(cell))
            for (const auto v : cell->vertex_indices())
              if (vertex_marked[cell->vertex_index(v)])
                marked[cell->active_cell_index()] = 1;
        owners_marks();
      }
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned() && !Geometry::is_solid(cell))
        {
          const unsigned int level = cell->level();
          cell->clear_refine_flag();
          cell->clear_coarsen_flag();
          if (marked[cell->active_cell_index()])
            {
              if (level < rp.interface_level)
                cell->set_refine_flag();
              else if (coarsen_elsewhere && level > rp.interface_level)
                cell->set_coarsen_flag();
            }
          else if (coarsen_elsewhere && level > rp.min_level)
            cell->set_coarsen_flag();
        }

    // Where the band meets the solid, the solid cells under it go to the
    // same level: phi is continuous across the fluid-solid faces, so a
    // coarser solid cell would make the fluid's nodes on its face hanging
    // and the contact line only as fine as the solid (linear phi along the
    // coarse face, and a curvature that is wrong there).
    if (has_solid)
      {
        std::vector<char> vertex_marked(triangulation.n_vertices(), 0);
        for (const auto &cell : triangulation.active_cell_iterators())
          if (!cell->is_artificial() && marked[cell->active_cell_index()])
            for (const auto v : cell->vertex_indices())
              vertex_marked[cell->vertex_index(v)] = 1;
        for (const auto &cell : triangulation.active_cell_iterators())
          if (cell->is_locally_owned() && Geometry::is_solid(cell))
            for (const auto v : cell->vertex_indices())
              if (vertex_marked[cell->vertex_index(v)])
                {
                  cell->clear_coarsen_flag();
                  if (static_cast<unsigned int>(cell->level()) <
                      rp.interface_level)
                    cell->set_refine_flag();
                  break;
                }
      }
  }

  void
  Simulator::refine_initial_interface()
  {
    const auto &rp = prm.refinement;
    for (unsigned int pass = rp.initial_global_refinements; pass < rp.max_level;
         ++pass)
      {
        setup_dofs();
        apply_initial_conditions();
        flag_interface_cells(false);
        flag_regions(triangulation, rp.regions);
        for (const auto &cell : triangulation.active_cell_iterators())
          if (cell->is_locally_owned() &&
              static_cast<unsigned int>(cell->level()) >= rp.max_level)
            cell->clear_refine_flag();
        triangulation.execute_coarsening_and_refinement();
      }
  }

  void
  Simulator::adapt_mesh()
  {
    TimerOutput::Scope t(timer, "refinement");
    const auto        &rp = prm.refinement;

    if (has_solid || !rp.interface_refinement)
      {
        Vector<float> indicator(triangulation.n_active_cells());
        const FEValuesExtractors::Vector field(rp.kelly_field == "velocity" ?
                                                 Layout::velocity :
                                                 Layout::displacement);
        KellyErrorEstimator<dim>::estimate(mapping,
                                           dofs,
                                           QGauss<dim - 1>(fe.degree + 1),
                                           {},
                                           current,
                                           indicator,
                                           fe.component_mask(field));
        parallel::distributed::GridRefinement::refine_and_coarsen_fixed_number(
          triangulation, indicator, rp.refine_fraction, rp.coarsen_fraction);
      }
    if (rp.interface_refinement && has_fluid)
      flag_interface_cells(true);
    flag_regions(triangulation, rp.regions);
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const unsigned int level = cell->level();
          if (level >= rp.max_level)
            cell->clear_refine_flag();
          if (level <= rp.min_level)
            cell->clear_coarsen_flag();
        }

    // The smoothing of the flags (2:1 balance, whole families for
    // coarsening) may leave none: then the mesh does not change, and the
    // state, the DoFs and the preconditioner stay as they are.
    triangulation.prepare_coarsening_and_refinement();
    bool changes = false;
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned() &&
          (cell->refine_flag_set() || cell->coarsen_flag_set()))
        {
          changes = true;
          break;
        }
    if (Utilities::MPI::max(changes ? 1 : 0, mpi_communicator) == 0)
      return;

    const StepQuantities before = compute_step_quantities();

    // The time levels that survive: the current (= old) state, and x_{n-1}
    // when the steps keep a history (BDF2, or the extrapolated guess).
    const bool history = keeps_history() && previous_dt > 0.;
    const bool third   = history && keeps_third_level() && older_dt > 0.;
    parallel::distributed::SolutionTransfer<dim, BlockVector> transfer(dofs);
    std::vector<const BlockVector *>                          levels{&current};
    if (history)
      levels.push_back(&older);
    if (third)
      levels.push_back(&oldest);
    transfer.prepare_for_coarsening_and_refinement(levels);
    triangulation.execute_coarsening_and_refinement();

    setup_dofs();
    BlockVector older_owned, oldest_owned;
    if (history)
      older_owned.reinit(owned_partitioning, mpi_communicator);
    if (third)
      oldest_owned.reinit(owned_partitioning, mpi_communicator);
    std::vector<BlockVector *> interpolated{&owned_work};
    if (history)
      interpolated.push_back(&older_owned);
    if (third)
      interpolated.push_back(&oldest_owned);
    transfer.interpolate(interpolated);
    // Hanging nodes and the boundary values of the current time.
    constraints.distribute(owned_work);
    current = owned_work;
    old     = owned_work;
    if (history)
      {
        // Hanging nodes only: the boundary values are those of t_{n-1}.
        AffineConstraints<double> hanging(locally_relevant);
        DoFTools::make_hanging_node_constraints(dofs, hanging);
        hanging.close();
        hanging.distribute(older_owned);
        older = older_owned;
        if (third)
          {
            hanging.distribute(oldest_owned);
            oldest = oldest_owned;
          }
      }

    const StepQuantities after = compute_step_quantities();
    stats.adaptation_energy += after.kinetic_energy + after.elastic_energy -
                               before.kinetic_energy - before.elastic_energy;
    // The interface loads come from the last residual assembly, not from
    // the state, so they survive the mesh change until the next step.
    const InterfaceLoads loads = stats.last.loads;
    stats.last                 = after;
    stats.last.loads           = loads;

    // setup_dofs() released the preconditioner and the Jacobian.
    rigid_body_modes.reset();
    // The solver refers to the matrix: it goes first.
    direct_factorization.reset();
    direct_factorization_current = false;
    monolithic_matrix.clear();
  }
} // namespace impinge
