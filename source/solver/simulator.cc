#include <deal.II/base/function_parser.h>
#include <deal.II/base/utilities.h>

#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>

#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include <deal.II/numerics/vector_tools.h>

#include <impinge/geometry/mesh.h>
#include <impinge/solver/block_preconditioner.h>
#include <impinge/solver/functions.h>
#include <impinge/solver/simulator.h>

#include <chrono>
#include <cmath>

namespace impinge
{
  using namespace dealii;

  Simulator::Simulator(const Parameters::All &parameters, MPI_Comm comm)
    : prm(parameters)
    , mpi_communicator(comm)
    , pcout(std::cout, Utilities::MPI::this_mpi_process(comm) == 0)
    , timer(comm, pcout, TimerOutput::never, TimerOutput::wall_times)
    , triangulation(comm,
                    Triangulation<dim>::limit_level_difference_at_vertices)
    , mapping(1)
    , fe(FESystem<dim>(FE_Q<dim>(parameters.finite_elements.velocity_degree),
                       dim),
         1,
         FESystem<dim>(FE_Q<dim>(
                         parameters.finite_elements.displacement_degree),
                       dim),
         1,
         FE_Q<dim>(parameters.finite_elements.pressure_degree),
         1,
         FE_Q<dim>(parameters.finite_elements.phase_field_degree),
         1)
    , dofs(triangulation)
  {}

  Simulator::~Simulator()
  {
    // The DoFHandler must release the triangulation first.
    dofs.clear();
  }

  void
  Simulator::set_body_force(std::shared_ptr<Function<dim>> force)
  {
    AssertThrow(force->n_components == dim,
                ExcMessage("The body force needs dim components."));
    body_force = std::move(force);
  }

  void
  Simulator::setup()
  {
    TimerOutput::Scope t(timer, "setup");

    Geometry::create_coarse_mesh(prm.geometry, triangulation);
    for (const auto &cell : triangulation.active_cell_iterators())
      if (!Geometry::is_solid(cell))
        throw ExcInvalidInput(
          "The mesh holds fluid cells (material id 0), but this version of "
          "impinge solves the solid only: set <Geometry/Fluid region = "
          "false> in '" +
          prm.input_file + "'.");
    triangulation.refine_global(prm.refinement.initial_global_refinements);
    refine_regions();

    traction = std::make_unique<ParsedVectorFunction>(
      prm.boundary_conditions.traction_function);
    dirichlet = std::make_unique<FieldFunction>(
      prm.boundary_conditions.displacement_function,
      prm.boundary_conditions.velocity_function);

    setup_dofs();
    apply_initial_conditions();
    open_output();
    is_set_up = true;
  }

  void
  Simulator::setup_dofs()
  {
    dofs.distribute_dofs(fe);
    // The four base elements of the FESystem are its blocks v, u, p, phi.
    DoFRenumbering::block_wise(dofs);
    const std::vector<types::global_dof_index> dofs_per_block =
      DoFTools::count_dofs_per_fe_block(dofs);
    locally_owned = dofs.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dofs, locally_relevant);

    owned_partitioning.clear();
    relevant_partitioning.clear();
    types::global_dof_index offset = 0;
    for (const auto n : dofs_per_block)
      {
        owned_partitioning.push_back(
          locally_owned.get_view(offset, offset + n));
        relevant_partitioning.push_back(
          locally_relevant.get_view(offset, offset + n));
        offset += n;
      }

    make_constraints(current_time, current_time);

    // Constrained rows keep their entries: the quasi-static preconditioner
    // writes their diagonal into the off-diagonal blocks.
    TrilinosWrappers::BlockSparsityPattern sp(owned_partitioning,
                                              owned_partitioning,
                                              relevant_partitioning,
                                              mpi_communicator);
    DoFTools::make_sparsity_pattern(dofs,
                                    sp,
                                    newton_constraints,
                                    true,
                                    Utilities::MPI::this_mpi_process(
                                      mpi_communicator));
    sp.compress();
    system_matrix.reinit(sp);

    system_rhs.reinit(owned_partitioning, mpi_communicator);
    owned_work.reinit(owned_partitioning, mpi_communicator);
    current.reinit(owned_partitioning, relevant_partitioning, mpi_communicator);
    old.reinit(owned_partitioning, relevant_partitioning, mpi_communicator);
  }

  void
  Simulator::make_constraints(const double t, const double t_old)
  {
    const auto &bc = prm.boundary_conditions;

    // Hanging nodes, then boundary rows; interpolate_boundary_values leaves
    // rows that are already constrained alone, so the order sets priority.
    for (AffineConstraints<double> *c :
         {&constraints, &newton_constraints, &increment_constraints})
      {
        c->clear();
        c->reinit(locally_relevant);
        DoFTools::make_hanging_node_constraints(dofs, *c);
      }

    const FEValuesExtractors::Vector velocity(Layout::velocity);
    const FEValuesExtractors::Vector displacement(Layout::displacement);
    const ComponentMask              kinematic =
      fe.component_mask(velocity) | fe.component_mask(displacement);
    const Functions::ZeroFunction<dim> zero(Layout::n_components);

    dirichlet->set_time(t);
    const FieldIncrementFunction increment(
      prm.boundary_conditions.displacement_function,
      prm.boundary_conditions.velocity_function,
      t_old,
      t);
    for (const auto id : bc.prescribed)
      {
        VectorTools::interpolate_boundary_values(
          mapping, dofs, id, *dirichlet, constraints, kinematic);
        VectorTools::interpolate_boundary_values(
          mapping, dofs, id, zero, newton_constraints, kinematic);
        VectorTools::interpolate_boundary_values(
          mapping, dofs, id, increment, increment_constraints, kinematic);
      }
    const std::vector<AffineConstraints<double> *> all = {
      &constraints, &newton_constraints, &increment_constraints};
    for (const auto id : bc.fixed)
      for (AffineConstraints<double> *c : all)
        VectorTools::interpolate_boundary_values(
          mapping, dofs, id, zero, *c, kinematic);

    // Rollers: the generated boxes and the validation meshes have boundaries
    // along x or y, so the normal component is one Cartesian component.
    for (const auto id : bc.roller)
      {
        int normal_direction = -1; // -1: no face of this id here
        int misaligned       = 0;
        for (const auto &cell : dofs.active_cell_iterators())
          if (cell->is_locally_owned())
            for (const auto f : cell->face_indices())
              if (cell->face(f)->at_boundary() &&
                  cell->face(f)->boundary_id() == id)
                {
                  const Tensor<1, dim> tangent =
                    cell->face(f)->vertex(1) - cell->face(f)->vertex(0);
                  const int d =
                    std::abs(tangent[0]) < 1e-10 * tangent.norm() ? 0 :
                    std::abs(tangent[1]) < 1e-10 * tangent.norm() ? 1 :
                                                                    2;
                  if (d == 2 ||
                      (normal_direction >= 0 && d != normal_direction))
                    misaligned = 1;
                  else
                    normal_direction = d;
                }
        // Decide on all ranks together, so that no rank is left waiting.
        if (Utilities::MPI::max(misaligned, mpi_communicator) > 0)
          throw ExcInvalidInput("Boundary id " + std::to_string(id) +
                                " listed in <Boundary conditions/Roller> is "
                                "not aligned with x or y, or mixes both.");
        const int any_direction =
          Utilities::MPI::max(normal_direction, mpi_communicator);
        const int min_direction =
          Utilities::MPI::min(normal_direction < 0 ? any_direction :
                                                     normal_direction,
                              mpi_communicator);
        if (any_direction != min_direction)
          throw ExcInvalidInput("Boundary id " + std::to_string(id) +
                                " listed in <Boundary conditions/Roller> "
                                "holds faces normal to x and faces normal to "
                                "y; give them separate ids.");
        normal_direction = any_direction;
        if (normal_direction < 0)
          continue;
        std::vector<bool> mask(Layout::n_components, false);
        mask[Layout::velocity + normal_direction]     = true;
        mask[Layout::displacement + normal_direction] = true;
        for (AffineConstraints<double> *c : all)
          VectorTools::interpolate_boundary_values(
            mapping, dofs, id, zero, *c, ComponentMask(mask));
      }

    for (AffineConstraints<double> *c : all)
      c->close();
  }

  void
  Simulator::apply_initial_conditions()
  {
    FieldFunction initial(prm.initial_conditions.displacement,
                          prm.initial_conditions.velocity);
    initial.set_time(0.);
    VectorTools::interpolate(mapping, dofs, initial, owned_work);
    constraints.distribute(owned_work);
    current = owned_work;
    old     = owned_work;

    const StepQuantities q = compute_step_quantities();
    stats.initial_energy   = q.kinetic_energy + q.elastic_energy;
    stats.max_energy       = stats.initial_energy;
    stats.last             = q;
  }

  bool
  Simulator::do_time_step(const double dt)
  {
    current_dt                = dt;
    preconditioner_is_current = false;
    const double t_new        = current_time + dt;

    // Initial guess: the old state; the first update brings the boundary
    // values of t_new (increment_constraints).
    make_constraints(t_new, current_time);
    current = old;

    newton_iterations = 0;
    linear_iterations = 0;
    std::vector<double> residuals;

    double      first_update_norm = 0.;
    BlockVector update(owned_partitioning, mpi_communicator);
    BlockVector trial(owned_partitioning, mpi_communicator);

    double residual = assemble(false, dt);
    // The relative tolerance refers to the largest initial residual of the
    // run, so that a step that starts almost in equilibrium (a wave that has
    // left, a load that has stopped) does not chase round-off.
    reference_residual            = std::max(reference_residual, residual);
    const double initial_residual = reference_residual;
    residuals.push_back(residual);
    const auto &np = prm.newton;
    // At least one update: it carries the new boundary values, which the
    // residual of the guess does not see (constrained rows are zero).
    bool converged = false;

    while (!converged && newton_iterations < np.max_iterations)
      {
        const bool                       first = newton_iterations == 0;
        const AffineConstraints<double> &update_constraints =
          first ? increment_constraints : newton_constraints;
        assemble(true, dt, &update_constraints);
        update = 0.;
        linear_iterations += solve_linear_system(dt, update);
        update_constraints.distribute(update);
        ++newton_iterations;

        // Backtracking line search on |R|.
        owned_work            = current;
        double alpha          = 1.;
        double trial_residual = 0.;
        for (unsigned int ls = 0;; ++ls)
          {
            trial = owned_work;
            trial.add(alpha, update);
            current        = trial;
            trial_residual = assemble(false, dt);
            // The first update must be taken whole: it carries the
            // boundary values.
            if (first || !np.line_search || trial_residual < residual ||
                ls >= np.max_line_search_steps)
              break;
            alpha *= 0.5;
          }
        residual = trial_residual;
        residuals.push_back(residual);
        if (np.verbose)
          pcout << "    newton " << newton_iterations << " |R| " << residual
                << " alpha " << alpha << " |dx| " << update.l2_norm()
                << std::endl;

        // The update criterion compares with the first update of the step,
        // which carries the step's whole change: the residual alone has a
        // round-off floor set by the size of the terms (rho v/dt), not by
        // their sum.
        const double update_norm = alpha * update.l2_norm();
        if (first)
          first_update_norm = update_norm;
        converged =
          residual <=
            std::max(np.absolute_residual_tolerance,
                     np.relative_residual_tolerance * initial_residual) ||
          (!first && update_norm <= np.update_tolerance * first_update_norm);
        if (!std::isfinite(residual))
          break;
      }

    if (!converged)
      {
        current = old;
        return false;
      }

    // Energy bookkeeping: boundary and body-force work at the midpoint.
    double external_power = 0., absorbed_power = 0.;
    integrate_boundary_power(dt, external_power, absorbed_power);
    stats.external_work += external_power * dt;
    stats.absorbed_energy += absorbed_power * dt;
    if (absorbed_power > stats.peak_absorbed_power)
      {
        stats.peak_absorbed_power         = absorbed_power;
        stats.time_of_peak_absorbed_power = current_time + 0.5 * dt;
      }

    if (stats.steps == 0)
      stats.first_step_residuals = residuals;
    current_time = t_new;
    old          = current;
    return true;
  }

  void
  Simulator::run()
  {
    if (!is_set_up)
      setup();

    const auto &ts = prm.time_stepping;
    run_start      = std::chrono::steady_clock::now();
    write_time_series_row();
    if (prm.output.step_interval > 0 || prm.output.time_interval > 0.)
      write_vtu();

    double       dt                   = ts.time_step;
    unsigned int successful_since_cut = 0;
    while (current_time < ts.end_time * (1. - 1e-12) &&
           step_number < ts.max_steps)
      {
        const auto   wall_start = std::chrono::steady_clock::now();
        const double dt_step    = std::min(dt, ts.end_time - current_time);
        if (!do_time_step(dt_step))
          {
            AssertThrow(dt_step > ts.time_step / 64.,
                        ExcMessage(
                          "Newton did not converge at step " +
                          std::to_string(step_number + 1) +
                          " (t = " + std::to_string(current_time) +
                          " s) even with dt cut to 1/64 of <Time "
                          "stepping/Time step>. The earlier results in <" +
                          prm.output.directory + "> are complete."));
            dt                   = 0.5 * dt_step;
            successful_since_cut = 0;
            pcout << "  Newton failed; retrying the step with dt = " << dt
                  << " s" << std::endl;
            continue;
          }
        ++step_number;
        if (dt < ts.time_step && ++successful_since_cut >= 5)
          {
            dt                   = std::min(2. * dt, ts.time_step);
            successful_since_cut = 0;
          }

        {
          TimerOutput::Scope t(timer, "postprocess");
          stats.last = compute_step_quantities();
          const double energy =
            stats.last.kinetic_energy + stats.last.elastic_energy;
          stats.max_energy = std::max(stats.max_energy, energy);
          stats.max_energy_error =
            std::max(stats.max_energy_error,
                     std::abs(energy - stats.initial_energy -
                              stats.external_work + stats.absorbed_energy -
                              stats.adaptation_energy));
          stats.max_von_mises =
            std::max(stats.max_von_mises, stats.last.max_von_mises);
          stats.max_displacement =
            std::max(stats.max_displacement, stats.last.max_displacement);
          ++stats.steps;
          stats.newton_iterations += newton_iterations;
          stats.linear_iterations += linear_iterations;
          stats.max_newton_per_step =
            std::max(stats.max_newton_per_step, newton_iterations);
        }

        write_time_series_row();
        const bool by_step = prm.output.step_interval > 0 &&
                             step_number % prm.output.step_interval == 0;
        const bool by_time = prm.output.time_interval > 0. &&
                             current_time >= next_output_time * (1. - 1e-10);
        if (by_step || by_time)
          write_vtu();

        if (prm.refinement.interval > 0 &&
            step_number % prm.refinement.interval == 0)
          adapt_mesh();

        const double wall = std::chrono::duration<double>(
                              std::chrono::steady_clock::now() - wall_start)
                              .count();
        print_progress(wall);
      }

    write_summary();
    timer.print_wall_time_statistics(mpi_communicator);
  }
} // namespace impinge
