#include <deal.II/base/array_view.h>
#include <deal.II/base/function_parser.h>
#include <deal.II/base/utilities.h>

#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>

#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include <deal.II/numerics/vector_tools.h>

#include <impinge/core/extrapolation.h>
#include <impinge/geometry/mesh.h>
#include <impinge/solver/block_preconditioner.h>
#include <impinge/solver/functions.h>
#include <impinge/solver/simulator.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include <Amesos_BaseSolver.h>
#include <Epetra_LinearProblem.h>

namespace impinge
{
  using namespace dealii;

  namespace
  {
    /** The point at unit coordinates @p unit of @p cell in the reference
     * configuration, through the cell's d-linear map (MappingQ1 without
     * the cost of its set-up per point). */
    template <typename CellIterator>
    Point<dim>
    reference_position(const CellIterator &cell, const Point<dim> &unit)
    {
      Point<dim> x;
      for (const auto v : cell->vertex_indices())
        x +=
          GeometryInfo<dim>::d_linear_shape_function(unit, v) * cell->vertex(v);
      return x;
    }
  } // namespace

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
  {
    // p4est balances the sum of the cell weights over the ranks. A cell
    // about to be refined is asked for on behalf of its children, which
    // inherit its material id, and a family about to be coarsened by its
    // parent, whose children share one material: the id of the iterator is
    // the one the future cells have.
    const double solid_weight = prm.refinement.solid_cell_weight;
    if (solid_weight != 1.)
      triangulation.signals.weight.connect(
        [solid_weight](const Triangulation<dim>::cell_iterator &cell,
                       const Triangulation<dim>::CellStatus) -> unsigned int {
          return Geometry::is_solid(cell) ?
                   static_cast<unsigned int>(
                     std::lround(1000. * solid_weight)) :
                   1000u;
        });
  }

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
    // The coarse mesh is the same on every rank.
    coarse_cell_edge = std::numeric_limits<double>::max();
    for (const auto &cell : triangulation.active_cell_iterators())
      {
        (Geometry::is_solid(cell) ? has_solid : has_fluid) = true;
        coarse_cell_edge =
          std::min(coarse_cell_edge, cell->minimum_vertex_distance());
      }
    const auto &fp      = prm.fluid;
    interface_thickness = fp.interface_thickness > 0. ?
                            fp.interface_thickness :
                            fp.interface_thickness_factor * coarse_cell_edge /
                              std::pow(2., prm.refinement.interface_level);
    mobility            = fp.mobility > 0. ?
                            fp.mobility :
                            fp.mobility_factor *
                   std::max(prm.physics.reference_velocity,
                            prm.initial_conditions.drop_velocity.norm());
    if (prm.boundary_conditions.traction_file.empty())
      traction = std::make_unique<ParsedVectorFunction>(
        prm.boundary_conditions.traction_function);
    else
      traction = std::make_unique<TabulatedTraction>(
        prm.boundary_conditions.traction_file,
        "Boundary conditions/Traction file");
    dirichlet = std::make_unique<FieldFunction>(
      prm.boundary_conditions.displacement_function,
      prm.boundary_conditions.velocity_function);

    if (prm.output.resume)
      load_checkpoint();
    else
      {
        // A resumed run (above) takes its own checkpoint, not this one.
        const bool from_run = !prm.initial_conditions.state_from_run.empty();
        triangulation.refine_global(prm.refinement.initial_global_refinements);
        refine_regions();
        if (has_fluid && prm.refinement.interface_refinement && !from_run)
          refine_initial_interface();
        setup_dofs();
        if (from_run)
          interpolate_checkpoint();
        else
          {
            apply_initial_conditions();
            if (has_fluid && prm.initial_conditions.project_velocity &&
                !prm.fluid.prescribed_velocity)
              project_initial_velocity();
          }
      }
    open_output();
    is_set_up = true;
  }

  void
  block_index_sets(const DoFHandler<dim> &dofs,
                   const IndexSet        &all_owned,
                   const IndexSet        &all_relevant,
                   std::vector<IndexSet> &owned,
                   std::vector<IndexSet> &relevant)
  {
    owned.clear();
    relevant.clear();
    types::global_dof_index offset = 0;
    for (const auto n : DoFTools::count_dofs_per_fe_block(dofs))
      {
        owned.push_back(all_owned.get_view(offset, offset + n));
        relevant.push_back(all_relevant.get_view(offset, offset + n));
        offset += n;
      }
  }

  void
  Simulator::relevant_values(const BlockVector   &ghosted,
                             std::vector<double> &values) const
  {
    values.resize(locally_relevant.n_elements());
    if (relevant_storage.empty())
      {
        relevant_storage.reserve(locally_relevant.n_elements());
        for (unsigned int b = 0; b < ghosted.n_blocks(); ++b)
          {
            const Epetra_BlockMap &map =
              ghosted.block(b).trilinos_vector().Map();
            for (const auto i : relevant_partitioning[b])
              {
                const int lid =
                  map.LID(static_cast<TrilinosWrappers::types::int_type>(i));
                AssertThrow(lid >= 0,
                            ExcMessage("A locally relevant DoF is missing from "
                                       "a ghosted vector's map."));
                relevant_storage.push_back(lid);
              }
          }
      }
    // Blocks follow each other in the global numbering, so that the
    // relevant DoFs of block b come after those of blocks 0 to b-1.
    std::size_t k = 0;
    for (unsigned int b = 0; b < ghosted.n_blocks(); ++b)
      {
        const Epetra_MultiVector &v = ghosted.block(b).trilinos_vector();
        AssertThrow(static_cast<std::size_t>(v.MyLength()) ==
                      relevant_partitioning[b].n_elements(),
                    ExcMessage("relevant_values() reads a vector with the "
                               "locally relevant entries (ghosted)."));
        const double *data = v[0];
        for (std::size_t j = 0; j < relevant_partitioning[b].n_elements();
             ++j, ++k)
          values[k] = data[relevant_storage[k]];
      }
  }

  void
  Simulator::setup_dofs()
  {
    // The preconditioner refers to the matrices that are set up here, and
    // ML's IFPACK and Gauss-Seidel smoothers read theirs when they are
    // destroyed: it goes first.
    preconditioner.reset();
    preconditioner_is_current = false;
    dofs.distribute_dofs(fe);
    // The four base elements of the FESystem are its blocks v, u, p, phi.
    DoFRenumbering::block_wise(dofs);
    locally_owned = dofs.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dofs, locally_relevant);
    block_index_sets(dofs,
                     locally_owned,
                     locally_relevant,
                     owned_partitioning,
                     relevant_partitioning);

    // DoFs of solid cells and DoFs on the fluid side of fluid-solid faces:
    // on the interface their displacement rows belong to the solid's
    // kinematic equation. The second kind are DoFs that no solid cell has
    // when the two sides differ in level: the face midpoint of a coarser
    // fluid cell (degree 2), to which the finer solid's vertex there is
    // constrained, and the hanging nodes of a finer fluid cell. Left to the
    // mesh equation, the coarse side's row would sum the mesh equation and
    // the kinematic rows condensed into it, and v there would follow
    // neither.
    relevant_storage.clear();
    {
      const unsigned int                   n = fe.n_dofs_per_cell();
      std::vector<types::global_dof_index> local_dofs(n);
      cell_relevant_dofs.assign(std::size_t(triangulation.n_active_cells()) * n,
                                numbers::invalid_unsigned_int);
      for (const auto &cell : dofs.active_cell_iterators())
        if (!cell->is_artificial())
          {
            cell->get_dof_indices(local_dofs);
            unsigned int *k = cell_relevant_dofs.data() +
                              std::size_t(cell->active_cell_index()) * n;
            for (unsigned int i = 0; i < n; ++i)
              k[i] = locally_relevant.index_within_set(local_dofs[i]);
          }
    }
    solid_dof.assign(locally_relevant.n_elements(), 0);
    {
      std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
      for (const auto &cell : dofs.active_cell_iterators())
        if (!cell->is_artificial())
          {
            if (Geometry::is_solid(cell))
              {
                const unsigned int *relevant = relevant_dofs_of(cell);
                for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
                  solid_dof[relevant[i]] = 1;
              }
            else
              for (const auto f : cell->face_indices())
                if (!cell->at_boundary(f) &&
                    Geometry::is_solid(cell->neighbor(f)))
                  {
                    cell->face(f)->get_dof_indices(face_dofs);
                    for (const auto i : face_dofs)
                      solid_dof[locally_relevant.index_within_set(i)] = 1;
                  }
          }
    }
    // Interface DoFs (touching a fluid and a solid cell) and support DoFs
    // (on a Fixed face of a solid cell), whose residual rows give the
    // consistent loads on the solid.
    load_dof.assign(locally_relevant.n_elements(), 0);
    {
      std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
      for (const auto &cell : dofs.active_cell_iterators())
        if (!cell->is_artificial())
          {
            const bool solid = Geometry::is_solid(cell);
            if (!solid)
              {
                const unsigned int *relevant = relevant_dofs_of(cell);
                for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
                  if (solid_dof[relevant[i]])
                    load_dof[relevant[i]] |= LoadDof::interface;
              }
            // The DoFs on fluid-solid faces from both sides: a hanging node
            // of the finer side belongs to its cells only, and its residual
            // carries part of the traction.
            for (const auto f : cell->face_indices())
              if (!cell->at_boundary(f) &&
                  Geometry::is_solid(cell->neighbor(f)) != solid)
                {
                  cell->face(f)->get_dof_indices(face_dofs);
                  for (const auto i : face_dofs)
                    load_dof[locally_relevant.index_within_set(i)] |=
                      LoadDof::interface;
                }
            for (const auto f : cell->face_indices())
              if (cell->at_boundary(f))
                {
                  const auto id = cell->face(f)->boundary_id();
                  const bool marked =
                    solid ? prm.boundary_conditions.fixed.count(id) > 0 :
                            prm.output.force_ids.count(id) > 0;
                  if (!marked)
                    continue;
                  cell->face(f)->get_dof_indices(face_dofs);
                  for (const auto i : face_dofs)
                    load_dof[locally_relevant.index_within_set(i)] |=
                      solid ? LoadDof::support : LoadDof::force_boundary;
                }
          }
    }
    // Owned displacement rows (block numbering) of DoFs that touch no solid
    // cell: the fluid's mesh equation, for the preconditioner.
    mesh_rows.clear();
    if (has_fluid && has_solid)
      {
        const IndexSet &owned_u =
          owned_partitioning[Layout::displacement_block];
        const types::global_dof_index offset =
          owned_partitioning[Layout::velocity_block].size();
        mesh_rows.set_size(owned_u.size());
        for (const auto i : owned_u)
          if (!solid_dof[locally_relevant.index_within_set(i + offset)])
            mesh_rows.add_index(i);
        mesh_rows.compress();
      }

    make_constraints(current_time, current_time);

    // The pattern holds the couplings the residual has, cell by cell
    // (make_cell_couplings()); the distribution of the cell matrices
    // leaves out the zeros, so nothing is written outside it. Constrained
    // rows keep their entries: the quasi-static preconditioner writes their
    // diagonal into the off-diagonal blocks.
    TrilinosWrappers::BlockSparsityPattern sp(owned_partitioning,
                                              owned_partitioning,
                                              relevant_partitioning,
                                              mpi_communicator);
    displacement_fixed =
      !prm.time_stepping.quasi_static && all_displacement_fixed();
    make_cell_couplings();
    {
      std::vector<types::global_dof_index> local_dofs(fe.n_dofs_per_cell());
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            cell->get_dof_indices(local_dofs);
            const bool solid = Geometry::is_solid(cell);
            newton_constraints.add_entries_local_to_global(
              local_dofs,
              sp,
              true,
              cell_coupling[solid                          ? 1 :
                            fixed_mesh_pattern(local_dofs) ? 2 :
                                                             0]);
          }
    }
    sp.compress();
    system_matrix.reinit(sp);
    jacobian_reusable            = false;
    direct_factorization_current = false;
    if (has_fluid)
      {
        const auto &App =
          system_matrix.block(Layout::pressure_block, Layout::pressure_block);
        pressure_mass.copy_from(App);
        pressure_laplace.copy_from(App);
      }

    system_rhs.reinit(owned_partitioning, mpi_communicator);
    owned_work.reinit(owned_partitioning, mpi_communicator);
    current.reinit(owned_partitioning, relevant_partitioning, mpi_communicator);
    old.reinit(owned_partitioning, relevant_partitioning, mpi_communicator);
    if (keeps_history())
      older.reinit(owned_partitioning, relevant_partitioning, mpi_communicator);
    if (keeps_third_level())
      oldest.reinit(owned_partitioning,
                    relevant_partitioning,
                    mpi_communicator);
    curvature.reinit(owned_partitioning,
                     relevant_partitioning,
                     mpi_communicator);
    for (auto &n : interface_normal)
      n.reinit(owned_partitioning, relevant_partitioning, mpi_communicator);
  }

  void
  Simulator::make_cell_couplings()
  {
    // Component couplings: does the residual of a row of component c on a
    // cell of this kind depend on the DoFs of component d?
    // Where every displacement DoF is constrained with no entries (rigid and
    // fluid-only runs on a fixed mesh) its rows carry only the constraint
    // diagonal and its columns are condensed away: the pattern keeps just
    // the couplings of each displacement component with itself, which hold
    // that diagonal (in the rising bubble the set-up after a mesh change
    // took twice as long with the full coupling). Quasi-static runs keep
    // every coupling, as their preconditioner needs the constrained rows'
    // entries.
    using namespace Layout;
    const auto kind = [](const unsigned int c) {
      return c < displacement ? 0 : c < pressure ? 1 : c - pressure + 2;
    }; // 0 v, 1 u, 2 p, 3 phi
    Table<2, bool> fluid(n_components, n_components);
    Table<2, bool> solid(n_components, n_components);
    for (unsigned int c = 0; c < n_components; ++c)
      for (unsigned int d = 0; d < n_components; ++d)
        {
          const unsigned int row = kind(c), col = kind(d);
          // Fluid: momentum on everything; the mesh equation on u alone;
          // continuity on v and u (and p, whose pattern the pressure mass
          // and Laplacian of the preconditioner copy); the phase field on
          // v, u and itself.
          fluid(c, d) = row == 0 || col == row || (row >= 2 && col <= 1);
          // Solid: momentum and kinematics in v and u; its p and phi DoFs
          // are constrained, and their rows keep the diagonal only.
          solid(c, d) = row <= 1 && col <= 1;
          if (prm.time_stepping.quasi_static)
            fluid(c, d) = solid(c, d) = true;
          // See displacement_is_fixed().
          if (displacement_fixed && (row == 1 || col == 1) && c != d)
            fluid(c, d) = solid(c, d) = false;
        }

    const unsigned int n = fe.n_dofs_per_cell();
    for (unsigned int k = 0; k < 3; ++k)
      cell_coupling[k].reinit(n, n);
    for (unsigned int k = 0; k < 2; ++k)
      uncoupled_entries[k].clear();
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        {
          const unsigned int c   = fe.system_to_component_index(i).first;
          const unsigned int d   = fe.system_to_component_index(j).first;
          cell_coupling[0](i, j) = fluid(c, d);
          cell_coupling[1](i, j) = solid(c, d) || i == j;
          // A fixed mesh: the displacement rows and columns are constrained
          // with no entries, and the distribution writes only their
          // diagonal. The cells inside the mesh motion region keep their
          // entries, so the displacement block's pattern still contains
          // the momentum rows' displacement columns (BlockPreconditioner
          // adds A_vu to a copy of A_uu).
          cell_coupling[2](i, j) =
            i == j || (fluid(c, d) && kind(c) != 1 && kind(d) != 1);
          for (unsigned int k = 0; k < 2; ++k)
            if (!cell_coupling[k](i, j))
              uncoupled_entries[k].emplace_back(i, j);
        }
    fixed_mesh_patterns =
      has_fluid && !prm.time_stepping.quasi_static && !displacement_fixed;
  }

  bool
  Simulator::fixed_mesh_pattern(
    const std::vector<types::global_dof_index> &local_dofs) const
  {
    return fixed_mesh_patterns && displacement_dofs_fixed(local_dofs);
  }

  bool
  Simulator::displacement_dofs_fixed(
    const std::vector<types::global_dof_index> &local_dofs) const
  {
    for (unsigned int i = 0; i < local_dofs.size(); ++i)
      {
        const unsigned int c = fe.system_to_component_index(i).first;
        if (c < Layout::displacement || c >= Layout::pressure)
          continue;
        const auto *entries =
          newton_constraints.get_constraint_entries(local_dofs[i]);
        if (entries == nullptr || !entries->empty())
          return false;
      }
    return true;
  }

  bool
  Simulator::all_displacement_fixed() const
  {
    // The DoFs of the owned cells: their rows and condensed columns are
    // the ones this process puts into the sparsity pattern.
    const auto fixed_here = [&]() {
      std::vector<types::global_dof_index> local_dofs(fe.n_dofs_per_cell());
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            cell->get_dof_indices(local_dofs);
            if (!displacement_dofs_fixed(local_dofs))
              return false;
          }
      return true;
    };
    return Utilities::MPI::min(fixed_here() ? 1 : 0, mpi_communicator) == 1;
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

    // The mesh is held at open boundaries when it moves harmonically.
    if (prm.fluid.mesh_motion == "harmonic")
      for (const auto id : bc.open)
        for (AffineConstraints<double> *c : all)
          VectorTools::interpolate_boundary_values(
            mapping, dofs, id, zero, *c, fe.component_mask(displacement));

    make_region_constraints(t, t_old);
    for (AffineConstraints<double> *c : all)
      c->close();
    make_pressure_constraints();
  }

  void
  Simulator::make_region_constraints(const double t, const double t_old)
  {
    // Which cells each locally relevant DoF touches (solid ones: solid_dof).
    // A DoF of a locally owned cell sees all its cells among the owned and
    // ghost cells, so only those DoFs are constrained here.
    const unsigned int n_local  = locally_relevant.n_elements();
    const auto        &on_solid = solid_dof;
    std::vector<char>  on_fluid(n_local, 0), on_owned(n_local, 0);
    const unsigned int n = fe.n_dofs_per_cell();
    std::vector<types::global_dof_index> local_dofs(n);
    for (const auto &cell : dofs.active_cell_iterators())
      if (!cell->is_artificial())
        {
          cell->get_dof_indices(local_dofs);
          const bool solid = Geometry::is_solid(cell);
          for (const auto i : local_dofs)
            {
              const auto k = locally_relevant.index_within_set(i);
              if (!solid)
                on_fluid[k] = 1;
              if (cell->is_locally_owned())
                on_owned[k] = 1;
            }
        }

    const auto &fp              = prm.fluid;
    const bool  mesh_fixed      = fp.mesh_motion == "none";
    const bool  mesh_prescribed = fp.mesh_motion == "prescribed";
    const bool  rigid_solid     = prm.physics.coupling == "rigid" || hold_solid;
    ParsedVectorFunction mesh_new(fp.mesh_displacement),
      mesh_old(fp.mesh_displacement);
    ParsedVectorFunction velocity_new(prm.initial_conditions.velocity),
      velocity_old(prm.initial_conditions.velocity);
    mesh_new.set_time(t);
    mesh_old.set_time(t_old);
    velocity_new.set_time(t);
    velocity_old.set_time(t_old);

    // On a fixed mesh with no solid or a rigid one every displacement DoF
    // is zero, which the DoFs of ghost cells are told too: a hanging node of
    // an owned cell whose parents lie on a ghost cell only is then resolved
    // to zero with no entries, as all_displacement_fixed() asks.
    const bool displacement_zero = mesh_fixed && (!has_solid || rigid_solid);
    const std::vector<Point<dim>> &unit_points = fe.get_unit_support_points();
    // Mesh motion region: a fluid displacement DoF outside the box is held
    // at zero. Whether it is outside depends on its position only, so the
    // DoFs of ghost cells are told too, as above. The box holds the
    // fluid-solid interface (checked below), so a DoF outside it on a fluid
    // cell touches no solid cell, even one this rank does not see.
    const auto  &region = fp.mesh_motion_region;
    const double tol =
      region ? 1e-10 * region->first.distance(region->second) : 0.;
    const auto outside_box = [&](const Point<dim> &x) {
      for (unsigned int d = 0; d < dim; ++d)
        if (x[d] < region->first[d] - tol || x[d] > region->second[d] + tol)
          return true;
      return false;
    };
    if (region && has_solid)
      {
        bool interface_outside = false;
        for (const auto &cell : dofs.active_cell_iterators())
          if (cell->is_locally_owned() && Geometry::is_solid(cell))
            for (const auto f : cell->face_indices())
              if (!cell->at_boundary(f) &&
                  !Geometry::is_solid(cell->neighbor(f)))
                for (const auto v : cell->face(f)->vertex_indices())
                  interface_outside =
                    interface_outside || outside_box(cell->face(f)->vertex(v));
        if (Utilities::MPI::logical_or(interface_outside, mpi_communicator))
          throw ExcInvalidInput(
            "<Fluid/Mesh motion region> does not hold the whole fluid-solid "
            "interface: the mesh must move wherever the solid does.");
      }
    std::vector<char> done(n_local, 0);
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() ||
          ((displacement_zero || region) && cell->is_ghost()))
        {
          cell->get_dof_indices(local_dofs);
          for (unsigned int i = 0; i < n; ++i)
            {
              const auto         idx = local_dofs[i];
              const auto         k   = locally_relevant.index_within_set(idx);
              const unsigned int c   = fe.system_to_component_index(i).first;
              const bool         displacement =
                c >= Layout::displacement && c < Layout::pressure;
              if (done[k] || constraints.is_constrained(idx))
                continue;
              // Held outside the mesh motion region (on_solid covers every
              // DoF of a solid cell this rank sees).
              const bool frozen =
                region && displacement && !on_solid[k] &&
                outside_box(reference_position(cell, unit_points[i]));
              if (!on_owned[k] &&
                  !((displacement_zero && displacement) || frozen))
                continue;
              done[k]               = 1;
              const bool fluid_only = on_fluid[k] && !on_solid[k];

              // value at t, value at t_old; nan: not constrained.
              double value    = std::numeric_limits<double>::quiet_NaN();
              double previous = 0.;
              if (!on_owned[k])
                value = 0.;
              else if (c >= Layout::pressure && !on_fluid[k])
                value = 0.;
              else if (c < Layout::pressure && on_solid[k] && rigid_solid)
                value = 0.;
              else if (c == Layout::pressure && fp.prescribed_velocity &&
                       fluid_only)
                value = 0.;
              else if (frozen)
                value = 0.;
              else if (c >= Layout::displacement && c < Layout::pressure &&
                       fluid_only && (mesh_fixed || mesh_prescribed))
                {
                  value = 0.;
                  if (mesh_prescribed)
                    {
                      const Point<dim> x =
                        mapping.transform_unit_to_real_cell(cell,
                                                            unit_points[i]);
                      value    = mesh_new.value(x, c - Layout::displacement);
                      previous = mesh_old.value(x, c - Layout::displacement);
                    }
                }
              else if (c < Layout::displacement && fp.prescribed_velocity &&
                       fluid_only)
                {
                  const Point<dim> x =
                    mapping.transform_unit_to_real_cell(cell, unit_points[i]);
                  value    = velocity_new.value(x, c - Layout::velocity);
                  previous = velocity_old.value(x, c - Layout::velocity);
                }
              if (std::isnan(value))
                continue;
              constraints.add_line(idx);
              constraints.set_inhomogeneity(idx, value);
              newton_constraints.add_line(idx);
              increment_constraints.add_line(idx);
              increment_constraints.set_inhomogeneity(idx, value - previous);
            }
        }

    // A closed fluid domain (no open boundary) fixes the pressure level at
    // one DoF: the fluid pressure DoF with the smallest index on any rank.
    if (has_fluid && prm.boundary_conditions.open.empty() &&
        !fp.prescribed_velocity)
      {
        types::global_dof_index candidate =
          std::numeric_limits<types::global_dof_index>::max();
        for (const auto &cell : dofs.active_cell_iterators())
          if (cell->is_locally_owned() && !Geometry::is_solid(cell))
            {
              cell->get_dof_indices(local_dofs);
              for (unsigned int i = 0; i < n; ++i)
                if (fe.system_to_component_index(i).first == Layout::pressure &&
                    !constraints.is_constrained(local_dofs[i]))
                  candidate = std::min(candidate, local_dofs[i]);
            }
        candidate = Utilities::MPI::min(candidate, mpi_communicator);
        if (locally_relevant.is_element(candidate) &&
            !constraints.is_constrained(candidate))
          for (AffineConstraints<double> *c :
               {&constraints, &newton_constraints, &increment_constraints})
            c->add_line(candidate);
      }
  }

  void
  Simulator::make_pressure_constraints()
  {
    using namespace Layout;
    const types::global_dof_index offset =
      owned_partitioning[velocity_block].size() +
      owned_partitioning[displacement_block].size();
    const types::global_dof_index end =
      offset + owned_partitioning[pressure_block].size();
    pressure_constraints.clear();
    pressure_constraints.reinit(relevant_partitioning[pressure_block]);
    for (const auto &line : newton_constraints.get_lines())
      if (line.index >= offset && line.index < end)
        {
          pressure_constraints.add_line(line.index - offset);
          for (const auto &[j, weight] : line.entries)
            pressure_constraints.add_entry(line.index - offset,
                                           j - offset,
                                           weight);
        }
    pressure_constraints.close();
  }

  void
  Simulator::apply_initial_conditions()
  {
    FieldFunction initial(prm.initial_conditions.displacement,
                          prm.initial_conditions.velocity);
    initial.set_time(0.);
    const InitialFluidFunction initial_fluid(prm, interface_thickness);
    // The fluid cells first, all components; then the solid cells, v and u
    // only. An interface DoF so takes the solid's kinematic state (which the
    // solid rows own) and the fluid's pressure and phase field: with one
    // pass, whichever cell came last would set phi on the substrate surface,
    // and the solid's phi = 0 there removes liquid from the wetted wall.
    owned_work = 0.;
    VectorTools::interpolate_based_on_material_id(
      mapping,
      dofs,
      std::map<types::material_id, const Function<dim> *>{
        {MaterialId::fluid, &initial_fluid}},
      owned_work);
    const FEValuesExtractors::Vector velocity(Layout::velocity);
    const FEValuesExtractors::Vector displacement(Layout::displacement);
    VectorTools::interpolate_based_on_material_id(
      mapping,
      dofs,
      std::map<types::material_id, const Function<dim> *>{
        {MaterialId::solid, &initial}},
      owned_work,
      fe.component_mask(velocity) | fe.component_mask(displacement));
    constraints.distribute(owned_work);
    current = owned_work;
    old     = owned_work;

    const StepQuantities q      = compute_step_quantities();
    stats.initial_energy        = q.kinetic_energy + q.elastic_energy;
    stats.initial_liquid_volume = q.liquid_volume;
    stats.max_energy            = stats.initial_energy;
    stats.last                  = q;
  }

  void
  Simulator::project_initial_velocity()
  {
    // One step so short that the inertia rho (v - v_0)/dt dominates every
    // other term: its solution is the density-weighted discrete projection
    // of v_0 onto divergence-free fields that satisfy the boundary
    // conditions. Time, pressure and the Newton reference stay as they were.
    // The step is linear to round-off (the nonlinear terms are 1e-8 of the
    // inertia), so one Newton update solves it; a residual test would chase
    // the round-off of the inertia rows when v_0 is already solenoidal.
    // The solid is held at rest meanwhile: it starts at rest, and its
    // inertia rows at this time step would only spoil the conditioning.
    const double dt = 1e-8 * prm.time_stepping.time_step;
    single_update   = true;
    hold_solid      = true;
    const bool done = do_time_step(dt);
    single_update   = false;
    hold_solid      = false;
    AssertThrow(done,
                ExcMessage("The projection of the initial velocity onto "
                           "divergence-free fields did not converge."));
    current_time                             = 0.;
    previous_dt                              = 0.;
    older_dt                                 = 0.;
    reference_residual                       = 0.;
    owned_work                               = current;
    owned_work.block(Layout::pressure_block) = 0.;
    current                                  = owned_work;
    old                                      = owned_work;
    const StepQuantities q                   = compute_step_quantities();
    stats.initial_liquid_volume              = q.liquid_volume;
    stats.last                               = q;
    stats.first_step_residuals.clear();
    stats.external_work = stats.absorbed_energy = 0.;
  }

  bool
  Simulator::preconditioner_serves(const double dt) const
  {
    return prm.linear_solver.keep_preconditioner &&
           prm.linear_solver.method != "direct" && preconditioner &&
           preconditioner_is_current && preconditioner_keepable &&
           std::abs(dt - preconditioner_dt) <= 0.1 * preconditioner_dt;
  }

  bool
  Simulator::do_time_step(const double dt)
  {
    current_dt = dt;
    step_failure.clear();
    const double t_new = current_time + dt;

    // Initial guess: the old state, whose first update brings the boundary
    // values of t_new (increment_constraints); or, with BDF2 (any scheme with
    // "always"), the linear extrapolation of the last two levels with the
    // values of t_new set.
    // From x_n the BDF2 rates at the guess, (x_{n-1} - x_n)/(2 dt), are minus
    // half of the step's: in Turek-Hron FSI2 the first update then moved the
    // pressure by its own size and the second took it back.
    make_constraints(t_new, current_time);
    const bool partitioned = prm.physics.coupling == "partitioned" &&
                             has_fluid && has_solid && !hold_solid;
    // A Jacobian that may be reused keeps its preconditioner (newton_solve
    // renews it with the first fresh Jacobian), and so does a step that
    // the last steps' preconditioner may serve.
    step_is_whole_system = !partitioned && !hold_solid && !single_update;
    kept_preconditioner  = step_is_whole_system && preconditioner_serves(dt);
    if ((!prm.newton.reuse_jacobian || !jacobian_reusable) &&
        !kept_preconditioner)
      preconditioner_is_current = false;
    const bool extrapolate = prm.newton.extrapolate && !partitioned &&
                             keeps_history() && previous_dt > 0.;
    if (extrapolate)
      {
        const double r = dt / previous_dt;
        BlockVector  older_owned(owned_partitioning, mpi_communicator);
        older_owned = older;
        owned_work  = old;
        if (keeps_third_level() && older_dt > 0.)
          {
            const auto w =
              quadratic_extrapolation_weights(dt, previous_dt, older_dt);
            BlockVector oldest_owned(owned_partitioning, mpi_communicator);
            oldest_owned = oldest;
            owned_work *= w[0];
            owned_work.add(w[1], older_owned, w[2], oldest_owned);
          }
        else
          owned_work.sadd(1. + r, -r, older_owned);
        constraints.distribute(owned_work);
        current = owned_work;
      }
    else
      current = old;
    if (has_fluid && prm.fluid.curvature_form())
      compute_curvature();

    newton_iterations   = 0;
    chord_updates       = 0;
    linear_iterations   = 0;
    coupling_iterations = 0;
    std::vector<double> residuals;

    // The initial projection holds the solid: nothing to partition.
    const bool converged =
      partitioned ?
        partitioned_solve(dt, residuals) :
        newton_solve(dt,
                     extrapolate ? newton_constraints : increment_constraints,
                     newton_constraints,
                     nullptr,
                     residuals);
    if (!converged)
      {
        // newton_solve names a folded mesh itself.
        if (step_failure.empty())
          step_failure = "Newton did not converge";
        current           = old;
        jacobian_reusable = false;
        return false;
      }
    if (has_fluid && prm.fluid.mesh_motion != "none")
      {
        const double j_min = min_mesh_jacobian();
        if (j_min < prm.fluid.minimum_mesh_jacobian)
          {
            std::ostringstream message;
            message << "the mesh motion gives det F = " << j_min
                    << " in the fluid, below <Fluid/Minimum mesh Jacobian> = "
                    << prm.fluid.minimum_mesh_jacobian;
            pcout << "  " << message.str() << std::endl;
            step_failure      = message.str();
            current           = old;
            jacobian_reusable = false;
            return false;
          }
      }

    // Energy bookkeeping: boundary and body-force work at the midpoint.
    double external_power = 0., absorbed_power = 0.;
    integrate_boundary_power(dt, external_power, absorbed_power);
    stats.external_work += external_power * dt;
    if (has_solid && has_fluid)
      stats.interface_work += interface_loads.work_increment;
    stats.absorbed_energy += absorbed_power * dt;
    if (absorbed_power > stats.peak_absorbed_power)
      {
        stats.peak_absorbed_power         = absorbed_power;
        stats.time_of_peak_absorbed_power = current_time + 0.5 * dt;
      }

    if (has_fluid && prm.fluid.phase_field_limiter)
      {
        stats.limiter_correction = limit_phase_field();
        stats.max_limiter_correction =
          std::max(stats.max_limiter_correction, stats.limiter_correction);
      }

    if (stats.steps == 0)
      stats.first_step_residuals = residuals;
    if (keeps_history())
      {
        if (keeps_third_level() && previous_dt > 0.)
          {
            oldest   = older;
            older_dt = previous_dt;
          }
        older       = old;
        previous_dt = dt;
      }
    current_time = t_new;
    old          = current;
    return true;
  }

  bool
  Simulator::newton_solve(const double                     dt,
                          const AffineConstraints<double> &first_constraints,
                          const AffineConstraints<double> &later_constraints,
                          const IndexSet                  *rows,
                          std::vector<double>             &residuals)
  {
    const bool  first_carries_values = &first_constraints != &later_constraints;
    BlockVector update(owned_partitioning, mpi_communicator);
    BlockVector trial(owned_partitioning, mpi_communicator);
    const auto  residual_norm = [&]() {
      const double full = assemble(false, dt);
      if (rows == nullptr)
        return full;
      double sum = 0.;
      for (const auto i : *rows)
        sum += system_rhs(i) * system_rhs(i);
      return std::sqrt(Utilities::MPI::sum(sum, mpi_communicator));
    };

    // The whole system's first update with homogeneous constraints (from
    // the extrapolated guess): either the last step's Jacobian serves
    // (<Newton/Reuse Jacobian>), or the Jacobian's assembly also gives the
    // residual of the guess, which then needs no assembly of its own.
    const bool whole_system = rows == nullptr && !single_update &&
                              !hold_solid &&
                              &first_constraints == &newton_constraints;
    const bool reuse_first = whole_system && prm.newton.reuse_jacobian &&
                             jacobian_reusable && jacobian_dt[0] == dt &&
                             jacobian_dt[1] == previous_dt;
    const bool first_matrix_with_residual = whole_system && !reuse_first;
    // The preconditioner of a step's first fresh Jacobian serves its later
    // updates too; with reuse on, the one kept from an earlier step is
    // renewed with it.
    unsigned int fresh_jacobians = 0;
    // The constraints of the last fresh Jacobian: a chord update within the
    // step needs the matrix condensed with its own constraints.
    const AffineConstraints<double> *matrix_constraints = nullptr;
    const auto assemble_jacobian = [&](const AffineConstraints<double> &c) {
      if (prm.newton.reuse_jacobian && rows == nullptr &&
          fresh_jacobians == 0 && !preconditioner_serves(dt))
        preconditioner_is_current = false;
      ++fresh_jacobians;
      matrix_constraints = &c;
      const double r     = assemble(true, dt, &c);
      jacobian_reusable  = rows == nullptr && !single_update && !hold_solid;
      jacobian_dt        = {{dt, previous_dt}};
      return r;
    };
    double residual = first_matrix_with_residual ?
                        assemble_jacobian(first_constraints) :
                        residual_norm();
    // The relative tolerance refers to the largest initial residual of the
    // run, so that a step that starts almost in equilibrium (a wave that has
    // left, a load that has stopped) does not chase round-off.
    // Sub-problems (rows given) measure against the reference of the whole
    // system, which their caller sets.
    if (rows == nullptr)
      reference_residual = std::max(reference_residual, residual);
    const double initial_residual = reference_residual;
    residuals.push_back(residual);
    const auto &np = prm.newton;
    // Per block (v, u, p, phi) of the last assembled residual.
    const auto print_blocks = [&](const BlockVector &x) {
      for (unsigned int b = 0; b < x.n_blocks(); ++b)
        pcout << ' ' << x.block(b).l2_norm();
      pcout << ')';
    };
    // Where the residual is largest: its component and the support point
    // (reference configuration), to find the term that holds Newton back.
    const auto print_largest = [&]() {
      std::array<double, 2> largest{{-1., 0.}};
      for (const auto i : locally_owned)
        if (std::abs(system_rhs(i)) > largest[0])
          largest = {{std::abs(system_rhs(i)), double(i)}};
      for (const auto &a :
           Utilities::MPI::all_gather(mpi_communicator, largest))
        if (a[0] > largest[0])
          largest = a;
      const auto where = dof_locations({types::global_dof_index(largest[1])});
      pcout << " largest " << largest[0] << " in component " << int(where[0][0])
            << " at (" << where[0][1] << ", " << where[0][2] << ')';
      if (has_fluid && prm.fluid.mesh_motion != "none")
        pcout << " min det F " << min_mesh_jacobian();
    };
    if (np.verbose)
      {
        pcout << "    newton 0 |R| " << residual << " (v, u, p, phi:";
        print_blocks(system_rhs);
        print_largest();
        pcout << std::endl;
      }
    // At least one update: it carries the new boundary values, which the
    // residual of the guess does not see (constrained rows are zero).
    // A kept Jacobian (chord) serves while each of its updates reduces |R|
    // at least tenfold: two such updates cost less than one fresh matrix and
    // its preconditioner.
    bool         chord             = reuse_first;
    bool         converged         = false;
    unsigned int iterations        = 0;
    double       first_update_norm = 0.;

    while (!converged && iterations < np.max_iterations)
      {
        const bool                       first = iterations == 0;
        const AffineConstraints<double> &update_constraints =
          first ? first_constraints : later_constraints;
        const double residual_before = residual;
        if (chord)
          ++chord_updates;
        else if (!(first && first_matrix_with_residual))
          assemble_jacobian(update_constraints);
        update = 0.;
        linear_iterations += solve_linear_system(dt, update);
        update_constraints.distribute(update);
        ++iterations;
        ++newton_iterations;
        // An update that carries boundary values is not compared: its
        // right-hand side holds their elimination, -R - J_c g, not -R.
        if (np.check_jacobian && rows == nullptr &&
            (chord || (first && first_carries_values)))
          pcout << "      jacobian check skipped: "
                << (chord ? "a chord update, with a kept Jacobian" :
                            "the update carries the boundary values")
                << std::endl;
        else if (np.check_jacobian && rows == nullptr)
          check_jacobian(dt, update, update_constraints, print_largest);

        // Backtracking line search on |R|. On a moving fluid mesh a trial
        // must also keep det F > 0 at every fluid quadrature point: the
        // residual of a folded mesh can be smaller than the current one (the
        // stiffening is bounded at J = 1e-2), and in Turek-Hron FSI2 at
        // level 2 a first update that folded cells at the beam's tip (det F
        // -4.4) had the smaller residual and was taken.
        const bool watch_mesh =
          has_fluid && has_solid && prm.fluid.mesh_motion == "harmonic";
        owned_work            = current;
        double alpha          = 1.;
        double trial_residual = 0.;
        bool   exhausted      = false;
        for (unsigned int ls = 0;; ++ls)
          {
            trial = owned_work;
            trial.add(alpha, update);
            current        = trial;
            trial_residual = residual_norm();
            // The first update must be taken whole when it carries the
            // boundary values.
            if ((first && first_carries_values) || !np.line_search)
              break;
            if (ls >= np.max_line_search_steps)
              {
                exhausted = true;
                break;
              }
            if (trial_residual < residual &&
                (!watch_mesh || min_mesh_jacobian() > 0.))
              break;
            alpha *= 0.5;
          }
        // No step length keeps the mesh unfolded: the update direction is
        // useless, and iterating on from a folded mesh only diverges. Fail the
        // step, which is then retried with a smaller time step.
        if (exhausted && watch_mesh && min_mesh_jacobian() <= 0.)
          {
            std::ostringstream message;
            message << "no step length along Newton update "
                    << newton_iterations
                    << " keeps det F > 0 in the fluid (min det F "
                    << min_mesh_jacobian() << " after "
                    << np.max_line_search_steps << " halvings)";
            step_failure = message.str();
            if (np.verbose)
              pcout << "    newton " << newton_iterations << ": "
                    << step_failure << "; the step fails" << std::endl;
            residual = trial_residual;
            residuals.push_back(residual);
            return false;
          }
        residual = trial_residual;
        residuals.push_back(residual);
        if (np.verbose)
          {
            pcout << "    newton " << newton_iterations << " |R| " << residual
                  << " (v, u, p, phi:";
            print_blocks(system_rhs);
            print_largest();
            pcout << " alpha " << alpha << " |dx| " << update.l2_norm() << " (";
            print_blocks(update);
            pcout << std::endl;
          }

        // The update criterion compares with the first update of the step,
        // which carries the step's whole change: the residual alone has a
        // round-off floor set by the size of the terms (rho v/dt), not by
        // their sum.
        const double update_norm = alpha * update.l2_norm();
        if (first)
          first_update_norm = update_norm;
        // From the extrapolated guess the first update is only the guess's
        // correction, round-off where the guess is exact (a uniform flow on
        // a prescribed moving mesh): the step's change is x^(1) - x^n.
        if (first && rows == nullptr && !first_carries_values)
          {
            BlockVector last_level(owned_partitioning, mpi_communicator);
            last_level = old;
            owned_work = current;
            owned_work -= last_level;
            first_update_norm = owned_work.l2_norm();
          }
        converged =
          single_update ||
          residual <=
            std::max(np.absolute_residual_tolerance,
                     np.relative_residual_tolerance * initial_residual) ||
          (!first && update_norm <= np.update_tolerance * first_update_norm);
        if (!std::isfinite(residual))
          break;
        if (chord && residual > 0.1 * residual_before)
          chord = false;
        else if (!chord && prm.newton.reuse_jacobian_within_step &&
                 rows == nullptr && !single_update &&
                 matrix_constraints == &later_constraints &&
                 residual <= 0.1 * residual_before)
          chord = true;
      }
    return converged;
  }

  void
  Simulator::check_jacobian(const double                     dt,
                            const BlockVector               &update,
                            const AffineConstraints<double> &update_constraints,
                            const std::function<void()>     &print_largest)
  {
    // The assembled right-hand side is -R(x) and the matrix J(x), both with
    // the update's constraints: constrained rows carry no residual, so the
    // product's entries there are dropped.
    BlockVector rhs(owned_partitioning, mpi_communicator);
    BlockVector product(owned_partitioning, mpi_communicator);
    BlockVector x(owned_partitioning, mpi_communicator);
    BlockVector difference(owned_partitioning, mpi_communicator);
    rhs                             = system_rhs;
    x                               = current;
    const IndexSet owned            = product.locally_owned_elements();
    const auto     drop_constrained = [&](BlockVector &v) {
      for (const auto &line : update_constraints.get_lines())
        if (owned.is_element(line.index))
          v(line.index) = 0.;
      v.compress(VectorOperation::insert);
    };
    // difference = rhs(x + s d) - rhs(x) = -(R(x + s d) - R(x)).
    const auto rhs_change = [&](const double s, const BlockVector &d) {
      difference = x;
      difference.add(s, d);
      current = difference;
      assemble(false, dt);
      difference = system_rhs;
      difference -= rhs;
    };
    system_matrix.vmult(product, update);
    drop_constrained(product);

    BlockVector backward(owned_partitioning, mpi_communicator);
    const auto  print_ratios = [&](const double e) {
      for (unsigned int b = 0; b < difference.n_blocks(); ++b)
        {
          const double scale = e * product.block(b).l2_norm();
          pcout << ' '
                << (scale > 0. ? difference.block(b).l2_norm() / scale : 0.);
        }
    };
    for (const double e : {1e-2, 1e-4, 1e-6})
      {
        // One-sided, -R(x + e dx) + R(x) + e J dx: it falls in proportion
        // to e with an exact Jacobian, carrying the residual's curvature.
        rhs_change(e, update);
        backward = difference;
        difference.add(e, product);
        pcout << "      jacobian check e " << e
              << " |dR - e J dx|/|e J dx| (v, u, p, phi):";
        print_ratios(e);
        // Central, -(R(x + e dx) - R(x - e dx))/2 + e J dx: the curvature
        // drops out. At the air film of the seed case the curvature is
        // 1e-3 of e J dx at e = 1e-2 and the round-off of the stiff solid
        // rows as large at the smaller e, so that the one-sided ratio does
        // not fall with e; the central one is 2.5e-5 at e = 1e-2
        // (doc/solver.md, section 8).
        rhs_change(-e, update);
        backward -= difference;
        difference = backward;
        difference *= 0.5;
        difference.add(e, product);
        pcout << "; central:";
        print_ratios(e);
        // The velocity rows apart: in fluid cells only, on the interface,
        // and inside the solid, where the stiff elastic terms set the
        // round-off of the difference.
        if (has_fluid && has_solid)
          {
            double local[6] = {0., 0., 0., 0., 0., 0.};
            for (const auto i : owned_partitioning[Layout::velocity_block])
              {
                const unsigned int k = locally_relevant.index_within_set(i);
                const unsigned int group =
                  (load_dof[k] & LoadDof::interface) != 0 ? 2 :
                  solid_dof[k] != 0                       ? 4 :
                                                            0;
                const double r = difference.block(Layout::velocity_block)(i);
                const double j = e * product.block(Layout::velocity_block)(i);
                local[group] += r * r;
                local[group + 1] += j * j;
              }
            double global[6];
            Utilities::MPI::sum(ArrayView<const double>(local, 6),
                                mpi_communicator,
                                ArrayView<double>(global, 6));
            pcout << " v rows in fluid / interface / solid:";
            for (const unsigned int k : {0u, 2u, 4u})
              pcout << ' '
                    << (global[k + 1] > 0. ?
                          std::sqrt(global[k] / global[k + 1]) :
                          0.);
          }
        system_rhs = difference;
        print_largest();
        pcout << std::endl;
      }

    // The column of the DoF with the largest residual entry, by a finite
    // difference of its own: the rows whose derivative the matrix misses.
    std::array<double, 2> worst{{-1., 0.}};
    for (const auto i : owned)
      if (std::abs(rhs(i)) > worst[0])
        worst = {{std::abs(rhs(i)), double(i)}};
    for (const auto &w : Utilities::MPI::all_gather(mpi_communicator, worst))
      if (w[0] > worst[0])
        worst = w;
    const auto j = types::global_dof_index(worst[1]);
    double     xj =
      Utilities::MPI::sum(owned.is_element(j) ? x(j) : 0., mpi_communicator);
    const double h = 1e-7 * std::max(1., std::abs(xj));
    BlockVector  unit(owned_partitioning, mpi_communicator);
    if (owned.is_element(j))
      unit(j) = 1.;
    unit.compress(VectorOperation::insert);
    system_matrix.vmult(product, unit);
    // dR/dx_j - A e_j, with dR/dx_j = -(rhs(x + h e_j) - rhs(x)) / h.
    rhs_change(h, unit);
    difference *= -1. / h;
    difference -= product;
    drop_constrained(difference);

    // The owned rows with the largest differences, gathered over the ranks:
    // (FD - A, A, DoF), largest first, and where they are.
    std::vector<std::array<double, 3>> local;
    {
      std::vector<std::pair<double, types::global_dof_index>> sorted;
      for (const auto i : owned)
        sorted.emplace_back(std::abs(difference(i)), i);
      const std::size_t n = std::min<std::size_t>(4, sorted.size());
      std::partial_sort(sorted.begin(),
                        sorted.begin() + n,
                        sorted.end(),
                        [](const auto &a, const auto &b) {
                          return a.first > b.first;
                        });
      for (std::size_t k = 0; k < n; ++k)
        if (sorted[k].second != j)
          local.push_back({{difference(sorted[k].second),
                            product(sorted[k].second),
                            double(sorted[k].second)}});
      if (owned.is_element(j))
        local.push_back({{difference(j), product(j), double(j)}});
    }
    std::vector<std::array<double, 3>> all;
    for (const auto &part : Utilities::MPI::all_gather(mpi_communicator, local))
      all.insert(all.end(), part.begin(), part.end());
    std::sort(all.begin(), all.end(), [](const auto &a, const auto &b) {
      return std::abs(a[0]) > std::abs(b[0]);
    });
    std::vector<types::global_dof_index> listed;
    for (const auto &r : all)
      listed.push_back(types::global_dof_index(r[2]));
    const auto where = dof_locations(listed);
    for (std::size_t k = 0; k < all.size(); ++k)
      if (listed[k] == j)
        pcout << "      jacobian column of the largest residual (component "
              << int(where[k][0]) << " at (" << where[k][1] << ", "
              << where[k][2] << "), x_j = " << xj
              << "): its own row A_jj = " << all[k][1] << ", FD - A "
              << all[k][0] << std::endl;
    for (std::size_t k = 0; k < std::min<std::size_t>(4, all.size()); ++k)
      pcout << "        row in component " << int(where[k][0]) << " at ("
            << where[k][1] << ", " << where[k][2] << "): A " << all[k][1]
            << ", FD - A " << all[k][0] << std::endl;

    current    = x;
    system_rhs = rhs;
  }

  std::vector<std::array<double, 3>>
  Simulator::dof_locations(
    const std::vector<types::global_dof_index> &wanted) const
  {
    const std::vector<Point<dim>>       &unit = fe.get_unit_support_points();
    std::vector<types::global_dof_index> local_dofs(fe.n_dofs_per_cell());
    // Entry k: (component, x, y) of wanted[k] on the rank that owns it, and
    // zeros elsewhere, so that a sum over the ranks gives every entry.
    std::vector<double> located(3 * wanted.size(), 0.);
    std::vector<bool>   done(wanted.size(), false);
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(local_dofs);
          for (unsigned int i = 0; i < local_dofs.size(); ++i)
            for (std::size_t k = 0; k < wanted.size(); ++k)
              if (!done[k] && local_dofs[i] == wanted[k] &&
                  locally_owned.is_element(wanted[k]))
                {
                  const Point<dim> X =
                    cell->reference_cell()
                      .template get_default_linear_mapping<dim>()
                      .transform_unit_to_real_cell(cell, unit[i]);
                  located[3 * k]     = fe.system_to_component_index(i).first;
                  located[3 * k + 1] = X[0];
                  located[3 * k + 2] = X[1];
                  done[k]            = true;
                }
        }
    Utilities::MPI::sum(ArrayView<const double>(located.data(), located.size()),
                        mpi_communicator,
                        ArrayView<double>(located.data(), located.size()));
    std::vector<std::array<double, 3>> result(wanted.size());
    for (std::size_t k = 0; k < wanted.size(); ++k)
      result[k] = {{located[3 * k], located[3 * k + 1], located[3 * k + 2]}};
    return result;
  }

  double
  Simulator::fluid_time_step(const double dt_current)
  {
    const QGauss<dim> quadrature(2);
    FEValues<dim>     fev(mapping, fe, quadrature, update_values);
    const FEValuesExtractors::Vector velocity(Layout::velocity);
    std::vector<Tensor<1, dim>>      v(quadrature.size());
    double                           speed = 0., rate = 0.;
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && !Geometry::is_solid(cell))
        {
          fev.reinit(cell);
          fev[velocity].get_function_values(current, v);
          double s = 0.;
          for (const auto &vq : v)
            s = std::max(s, vq.norm());
          speed = std::max(speed, s);
          rate  = std::max(rate, s / cell->minimum_vertex_distance());
        }
    speed = Utilities::MPI::max(speed, mpi_communicator);
    rate  = Utilities::MPI::max(rate, mpi_communicator);
    if (prm.fluid.mobility == 0.)
      mobility = prm.fluid.mobility_factor *
                 std::max(speed, prm.physics.reference_velocity);

    const auto &ts = prm.time_stepping;
    if (ts.cfl == 0.)
      return dt_current;
    double dt = rate > 0. ? ts.cfl / rate : ts.maximum_time_step;
    // Grow by at most 20 % per step: Newton starts from the old state.
    dt = std::min(dt, 1.2 * dt_current);
    return std::max(ts.minimum_time_step, std::min(dt, ts.maximum_time_step));
  }

  void
  Simulator::run()
  {
    if (!is_set_up)
      setup();

    const auto  &ts          = prm.time_stepping;
    double       mean_wall   = 0.; // [s] per step, for the progress line
    const bool   cfl_control = ts.cfl > 0. && has_fluid;
    double       dt;
    unsigned int successful_since_cut = 0;
    if (prm.output.resume)
      {
        // The initial row and VTU are in the output already; the mobility
        // is that of the last step.
        dt                   = resumed_dt;
        successful_since_cut = resumed_cuts;
      }
    else
      {
        write_time_series_row();
        if (prm.output.step_interval > 0 || prm.output.time_interval > 0.)
          write_vtu();
        dt = cfl_control ? fluid_time_step(ts.maximum_time_step) : ts.time_step;
        if (has_fluid && !cfl_control)
          fluid_time_step(dt);
      }
    const unsigned int checkpoint_interval = prm.output.checkpoint_interval;
    unsigned int       last_checkpoint     = step_number;
    while (current_time < ts.end_time * (1. - 1e-12) &&
           step_number < ts.max_steps)
      {
        const auto   wall_start = std::chrono::steady_clock::now();
        const double dt_step    = std::min(dt, ts.end_time - current_time);
        if (!do_time_step(dt_step))
          {
            const double floor =
              cfl_control ?
                std::max(ts.minimum_time_step, ts.maximum_time_step / 1024.) :
                ts.time_step / 64.;
            // Times of nanoseconds need significant digits, not the six
            // decimals of std::to_string.
            const auto seconds = [](const double t) {
              std::ostringstream s;
              s << std::setprecision(6) << t;
              return s.str();
            };
            AssertThrow(dt_step > floor,
                        ExcMessage(
                          "Step " + std::to_string(step_number + 1) +
                          " (t = " + seconds(current_time) +
                          " s) failed: " + step_failure +
                          ", even with dt cut to " + seconds(floor) +
                          " s (1/64 of <Time stepping/Time step>, or the "
                          "CFL-controlled minimum). The earlier results in <" +
                          prm.output.directory + "> are complete."));
            dt                   = 0.5 * dt_step;
            successful_since_cut = 0;
            pcout << "  step failed (" << step_failure
                  << "); retrying with dt = " << dt << " s" << std::endl;
            continue;
          }
        ++step_number;
        if (reset_reference_after_step)
          {
            reference_residual         = 0.;
            reset_reference_after_step = false;
          }
        if (cfl_control)
          dt = fluid_time_step(dt_step);
        else
          {
            if (has_fluid)
              fluid_time_step(dt_step);
            if (dt < ts.time_step && ++successful_since_cut >= 5)
              {
                dt                   = std::min(2. * dt, ts.time_step);
                successful_since_cut = 0;
              }
          }

        {
          TimerOutput::Scope t(timer, "postprocess");
          stats.last       = compute_step_quantities();
          stats.last.loads = interface_loads;
          const double energy =
            stats.last.kinetic_energy + stats.last.elastic_energy;
          stats.max_energy = std::max(stats.max_energy, energy);
          stats.max_energy_error =
            std::max(stats.max_energy_error,
                     std::abs(energy - stats.initial_energy -
                              stats.external_work - stats.interface_work +
                              stats.absorbed_energy - stats.adaptation_energy));
          stats.max_von_mises =
            std::max(stats.max_von_mises, stats.last.max_von_mises);
          stats.max_displacement =
            std::max(stats.max_displacement, stats.last.max_displacement);
          stats.max_sigma_zz =
            std::max(stats.max_sigma_zz, stats.last.max_sigma_zz);
          stats.max_interface_displacement =
            std::max(stats.max_interface_displacement,
                     stats.last.max_interface_displacement);
          stats.min_mesh_jacobian =
            std::min(stats.min_mesh_jacobian, stats.last.min_mesh_jacobian);
          if (has_fluid)
            {
              const StepQuantities &l = stats.last;
              if (stats.initial_liquid_volume > 0.)
                stats.max_volume_drift =
                  std::max(stats.max_volume_drift,
                           std::abs(l.liquid_volume -
                                    stats.initial_liquid_volume) /
                             stats.initial_liquid_volume);
              stats.min_phi = std::min(stats.min_phi, l.min_phi);
              stats.max_phi = std::max(stats.max_phi, l.max_phi);
              if (l.max_wall_pressure > stats.max_wall_pressure)
                {
                  stats.max_wall_pressure         = l.max_wall_pressure;
                  stats.time_of_max_wall_pressure = current_time;
                }
              if (stats.steps == 0)
                stats.first_step_max_pressure = l.max_pressure;
              if (l.phase_velocity_y > stats.max_rise_velocity)
                {
                  stats.max_rise_velocity         = l.phase_velocity_y;
                  stats.time_of_max_rise_velocity = current_time;
                }
              if (l.circularity < stats.min_circularity)
                {
                  stats.min_circularity         = l.circularity;
                  stats.time_of_min_circularity = current_time;
                }
            }
          ++stats.steps;
          stats.newton_iterations += newton_iterations;
          stats.reused_jacobians += chord_updates;
          if (kept_preconditioner)
            ++stats.kept_preconditioners;
          stats.linear_iterations += linear_iterations;
          stats.max_newton_per_step =
            std::max(stats.max_newton_per_step, newton_iterations);
          stats.coupling_iterations += coupling_iterations;
          stats.max_coupling_per_step =
            std::max(stats.max_coupling_per_step, coupling_iterations);
        }

        write_time_series_row();
        const bool by_step = prm.output.step_interval > 0 &&
                             step_number % prm.output.step_interval == 0;
        const bool by_time = prm.output.time_interval > 0. &&
                             current_time >= next_output_time * (1. - 1e-10);
        if (by_step || by_time)
          write_vtu();
        const auto &pt = prm.output.profile_times;
        while (next_profile < pt.size() &&
               prm.t_star(current_time) >= pt[next_profile] - 1e-9)
          write_profiles(pt[next_profile++]);

        if (prm.refinement.interval > 0 &&
            step_number % prm.refinement.interval == 0)
          adapt_mesh();

        if (checkpoint_interval > 0 && step_number % checkpoint_interval == 0)
          {
            write_checkpoint(dt, successful_since_cut);
            last_checkpoint = step_number;
          }

        const double wall = std::chrono::duration<double>(
                              std::chrono::steady_clock::now() - wall_start)
                              .count();
        // A running mean over about ten steps: refinement steps cost more.
        mean_wall = mean_wall > 0. ? 0.9 * mean_wall + 0.1 * wall : wall;
        print_progress(wall, mean_wall);
      }
    if (checkpoint_interval > 0 && last_checkpoint != step_number)
      write_checkpoint(dt, successful_since_cut);

    write_summary();
    timer.print_wall_time_statistics(mpi_communicator);
  }
} // namespace impinge
