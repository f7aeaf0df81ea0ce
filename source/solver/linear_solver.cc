#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_bicgstab.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <impinge/geometry/mesh.h>
#include <impinge/solver/block_preconditioner.h>
#include <impinge/solver/simulator.h>

#include <algorithm>
#include <limits>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Epetra_CrsMatrix.h>
#include <Epetra_LinearProblem.h>
#include <Epetra_Map.h>
#include <Teuchos_ParameterList.hpp>

namespace impinge
{
  using namespace dealii;

  namespace
  {
    /** Epetra's view of one locally owned row: its stored entries, with
     * column indices local to the matrix's column map. The values are
     * writable also through a const matrix. */
    struct RowView
    {
      int     n_entries = 0;
      double *values    = nullptr;
      int    *columns   = nullptr;
    };

    RowView
    row_view(const TrilinosWrappers::SparseMatrix &A,
             const types::global_dof_index         row)
    {
      const Epetra_CrsMatrix &M = A.trilinos_matrix();
      const int               local_row =
        M.LRID(static_cast<TrilinosWrappers::types::int_type>(row));
      Assert(local_row >= 0, ExcMessage("The row is not locally owned."));
      RowView view;
      M.ExtractMyRowView(local_row, view.n_entries, view.values, view.columns);
      return view;
    }

    /**
     * Calls f(column, value) for the stored entries of one locally owned
     * row, through Epetra's view of the row. The row iterators of
     * TrilinosWrappers::SparseMatrix (deal.II 9.4) size their caches by the
     * number of columns of the whole matrix each time they enter a row, so
     * a sweep over all rows with them costs O(rows x columns).
     */
    template <typename Visitor>
    void
    for_each_row_entry(const TrilinosWrappers::SparseMatrix &A,
                       const types::global_dof_index         row,
                       Visitor                             &&f)
    {
      const RowView           view = row_view(A, row);
      const Epetra_CrsMatrix &M    = A.trilinos_matrix();
      for (int k = 0; k < view.n_entries; ++k)
        f(static_cast<types::global_dof_index>(
            M.ColMap().GID64(view.columns[k])),
          view.values[k]);
    }
  } // namespace

  // ------------------------------------------------- BlockPreconditioner
  BlockPreconditioner::BlockPreconditioner(
    const BlockMatrix                    &J,
    const double                          theta_dt,
    const bool                            quasi_static,
    const Parameters::LinearSolver       &parameters,
    const Epetra_MultiVector             &rigid_body_modes,
    const std::vector<std::vector<bool>> &constant_modes,
    const TrilinosWrappers::SparseMatrix *pressure_mass,
    const TrilinosWrappers::SparseMatrix *pressure_laplace,
    const double                          dt,
    const IndexSet                       *mesh_rows,
    const bool                            back_substitution,
    const bool                            displacement_prescribed,
    const bool                            velocity_amg)
    : J(J)
    , quasi_static(quasi_static)
    , parameters(parameters)
    , rigid_body_modes(rigid_body_modes)
    , constant_modes(constant_modes)
    , displacement_prescribed(displacement_prescribed && !quasi_static)
    , fluid(pressure_mass != nullptr)
    , dt(dt)
    , back_substitution(back_substitution && fluid)
  {
    using namespace Layout;
    const auto &Avv = J.block(velocity_block, velocity_block);
    const auto &Avu = J.block(velocity_block, displacement_block);
    const auto &Auv = J.block(displacement_block, velocity_block);
    const auto &Auu = J.block(displacement_block, displacement_block);

    if (quasi_static)
      {
        // u from the momentum rows (K = A_vu), v from the kinematic rows
        // (-A_uv = theta rho M). Constrained rows are empty in these blocks:
        // their diagonal lives in A_vv and A_uu, so copy it in.
        const auto with_constrained_diagonal =
          [](TrilinosWrappers::SparseMatrix       &target,
             const TrilinosWrappers::SparseMatrix &source,
             const TrilinosWrappers::SparseMatrix &diagonal,
             const double                          sign) {
            target.copy_from(source);
            target *= sign;
            for (const auto i : target.locally_owned_range_indices())
              if (target.diag_element(i) == 0.)
                target.set(i, i, diagonal.diag_element(i));
            target.compress(VectorOperation::insert);
          };
        with_constrained_diagonal(stiffness, Avu, Avv, 1.);
        with_constrained_diagonal(auxiliary, Auv, Auu, -1.);
        build_amg(amg_first, stiffness, true);
        build_amg(amg_second, auxiliary, false);
      }
    else
      {
        if (this->displacement_prescribed)
          jacobi_u.initialize(Auu);
        else
          {
            auxiliary.copy_from(Auu);
            auxiliary.add(theta_dt, Avu);
          }
        // Rows of the fluid's mesh equation: no kinematic coupling to v
        // (A_uv = 0 there), so their Schur complement is A_uu itself.
        if (mesh_rows != nullptr && !this->displacement_prescribed)
          {
            // auxiliary is a copy of A_uu: same graph, same entry order, so
            // the row views can be copied into each other (Epetra's view of
            // a row gives writable values also through a const matrix).
            for (const auto i : *mesh_rows)
              {
                const RowView source = row_view(Auu, i);
                const RowView target = row_view(auxiliary, i);
                AssertDimension(source.n_entries, target.n_entries);
                Assert(std::equal(source.columns,
                                  source.columns + source.n_entries,
                                  target.columns),
                       ExcMessage("A_uu and its copy differ in a row's "
                                  "columns."));
                std::copy(source.values,
                          source.values + source.n_entries,
                          target.values);
              }
          }
        // Convection makes the fluid's velocity block nonsymmetric.
        use_ilu_v = fluid && !velocity_amg;
        if (use_ilu_v)
          ilu_v.initialize(Avv);
        else
          build_amg(amg_first, Avv, false, true, fluid);
        // With fluid and solid cells S is not symmetric: the mesh rows take
        // the interface displacement as data (they couple to the interface
        // columns), the interface rows do not couple back. In the seed case
        // ML's Chebyshev smoother on this S let the FGMRES count at R/64 grow
        // from 25 to 180 per Newton step as the air cushion loaded the
        // substrate; SSOR with Petrov-Galerkin aggregation keeps it at 14-21
        // (doc/solver.md, section 8).
        if (!this->displacement_prescribed)
          build_amg(amg_second,
                    auxiliary,
                    true,
                    parameters.displacement_amg == "symmetric");
      }
    if (fluid)
      {
        jacobi_p.initialize(*pressure_mass);
        TrilinosWrappers::PreconditionAMG::AdditionalData data;
        data.elliptic              = true;
        data.smoother_sweeps       = parameters.amg_smoother_sweeps;
        data.aggregation_threshold = parameters.amg_threshold;
        amg_laplace.initialize(*pressure_laplace, data);
        ilu_phi.initialize(J.block(phase_field_block, phase_field_block));
        tmp_v.reinit(Avv.locally_owned_range_indices(),
                     J.get_mpi_communicator());
        tmp_p.reinit(
          J.block(pressure_block, pressure_block).locally_owned_range_indices(),
          J.get_mpi_communicator());
      }
    else
      {
        jacobi_p.initialize(J.block(pressure_block, pressure_block));
        jacobi_phi.initialize(J.block(phase_field_block, phase_field_block));
      }
    tmp.reinit(J.block(displacement_block, displacement_block)
                 .locally_owned_range_indices(),
               J.get_mpi_communicator());
  }

  void
  BlockPreconditioner::build_amg(TrilinosWrappers::PreconditionAMG    &amg,
                                 const TrilinosWrappers::SparseMatrix &A,
                                 const bool with_rigid_body_modes,
                                 const bool elliptic,
                                 const bool fluid_velocity) const
  {
    TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic              = elliptic;
    data.higher_order_elements = true;
    data.smoother_sweeps       = parameters.amg_smoother_sweeps;
    data.aggregation_threshold = parameters.amg_threshold;
    data.constant_modes        = constant_modes;
    if (fluid_velocity)
      {
        // The fluid's velocity block is rho M / dt plus convection at cell
        // Courant numbers near 1: well conditioned, so that the smoother
        // does most of the work, and Chebyshev (tuned to a symmetric
        // spectrum) does it poorly. Aggregates over all couplings
        // (threshold 0: the density jump gives weak ones) and the classical
        // smoothed aggregation: ML's Petrov-Galerkin variant (NSSA), which
        // the non-elliptic settings choose, needed 142-338 FGMRES per step
        // on the graded mesh of the fine seed case (0.98 um next to 125 um)
        // with 4 Jacobi sweeps and reached the iteration limit with
        // symmetric Gauss-Seidel, against 16-24 with ILU(0); the classical
        // one with 2 symmetric Gauss-Seidel sweeps needs 8-11 there. A
        // second sweep costs more than the iterations it saves, and with
        // two FGMRES stalled once at the air film; one is the default
        // (doc/solver.md).
        data.smoother_type   = parameters.fluid_velocity_amg_smoother.c_str();
        data.smoother_sweeps = parameters.fluid_velocity_amg_sweeps;
        data.aggregation_threshold = 0.;
      }

    Teuchos::ParameterList              list;
    std::unique_ptr<Epetra_MultiVector> distributed_modes;
    data.set_parameters(list, distributed_modes, A);
    if (with_rigid_body_modes)
      {
        list.set("null space: type", "pre-computed");
        list.set("null space: dimension", rigid_body_modes.NumVectors());
        list.set("null space: vectors", rigid_body_modes.Values());
      }
    if (fluid_velocity)
      list.set("smoother: pre or post",
               parameters.fluid_velocity_amg_smoothing);
    amg.initialize(A, list);
  }

  void
  BlockPreconditioner::vmult(BlockVector &dst, const BlockVector &src) const
  {
    using namespace Layout;
    if (quasi_static)
      {
        // K y_u = r_v ; A_uv y_v = r_u - A_uu y_u with A_uv = -M_pos.
        amg_first.vmult(dst.block(displacement_block),
                        src.block(velocity_block));
        J.block(displacement_block, displacement_block)
          .vmult(tmp, dst.block(displacement_block));
        tmp.sadd(-1., src.block(displacement_block)); // r_u - A_uu y_u
        amg_second.vmult(dst.block(velocity_block), tmp);
        dst.block(velocity_block) *= -1.;
      }
    else if (!fluid)
      {
        amg_first.vmult(dst.block(velocity_block), src.block(velocity_block));
        J.block(displacement_block, velocity_block)
          .vmult(tmp, dst.block(velocity_block));
        tmp.sadd(-1., src.block(displacement_block)); // r_u - A_uv y_v
        solve_displacement(dst.block(displacement_block), tmp);
      }
    if (!fluid)
      {
        jacobi_p.vmult(dst.block(pressure_block), src.block(pressure_block));
        jacobi_phi.vmult(dst.block(phase_field_block),
                         src.block(phase_field_block));
        return;
      }

    // (phi, p, v), then u from its Schur complement, then (full) the back
    // substitution for the fluid rows' dependence on u.
    apply_fluid(dst, src);
    J.block(displacement_block, velocity_block)
      .vmult(tmp, dst.block(velocity_block));
    tmp.sadd(-1., src.block(displacement_block));
    solve_displacement(dst.block(displacement_block), tmp);
    if (back_substitution)
      {
        if (coupling_rhs.n_blocks() == 0)
          {
            coupling_rhs.reinit(dst);
            correction.reinit(dst);
          }
        const auto &y_u = dst.block(displacement_block);
        for (const unsigned int b :
             {velocity_block, pressure_block, phase_field_block})
          J.block(b, displacement_block).vmult(coupling_rhs.block(b), y_u);
        apply_fluid(correction, coupling_rhs);
        for (const unsigned int b :
             {velocity_block, pressure_block, phase_field_block})
          dst.block(b) -= correction.block(b);
      }
  }

  void
  BlockPreconditioner::solve_displacement(
    TrilinosWrappers::MPI::Vector       &dst,
    const TrilinosWrappers::MPI::Vector &src) const
  {
    if (displacement_prescribed)
      jacobi_u.vmult(dst, src);
    else
      amg_second.vmult(dst, src);
  }

  void
  BlockPreconditioner::apply_fluid(BlockVector       &dst,
                                   const BlockVector &src) const
  {
    using namespace Layout;
    // phi, then p with S^{-1} = M^{-1} + L^{-1}/dt (the sign makes the
    // block triangle [[A, B^T], [0, -S]]), then v.
    auto &y_phi = dst.block(phase_field_block);
    auto &y_p   = dst.block(pressure_block);
    auto &y_v   = dst.block(velocity_block);
    ilu_phi.vmult(y_phi, src.block(phase_field_block));
    jacobi_p.vmult(y_p, src.block(pressure_block));
    amg_laplace.vmult(tmp_p, src.block(pressure_block));
    y_p.add(1. / dt, tmp_p);
    y_p *= -1.;

    J.block(velocity_block, pressure_block).vmult(tmp_v, y_p);
    J.block(velocity_block, phase_field_block).vmult_add(tmp_v, y_phi);
    tmp_v.sadd(-1., src.block(velocity_block)); // r_v - B^T y_p - A_vphi y_phi
    if (use_ilu_v)
      ilu_v.vmult(y_v, tmp_v);
    else
      amg_first.vmult(y_v, tmp_v);
  }


  // ----------------------------------------------------------- Simulator
  void
  Simulator::setup_null_space()
  {
    using namespace Layout;
    const IndexSet &owned_u = owned_partitioning[displacement_block];
    const types::global_dof_index offset =
      owned_partitioning[velocity_block].size();

    std::map<types::global_dof_index, Point<dim>> support;
    DoFTools::map_dofs_to_support_points(
      mapping,
      dofs,
      support,
      fe.component_mask(FEValuesExtractors::Vector(displacement)));

    // Component of each locally owned DoF of the displacement block. The
    // velocity block has the same numbering (same element, block-wise
    // renumbering), so the same constant modes serve both.
    std::vector<unsigned int> component(owned_u.n_elements(), 0);
    for (unsigned int d = 0; d < dim; ++d)
      {
        std::vector<bool> mask(n_components, false);
        mask[displacement + d] = true;
        const IndexSet comp_dofs =
          DoFTools::extract_dofs(dofs, ComponentMask(mask));
        for (const auto i : comp_dofs)
          if (owned_u.is_element(i - offset))
            component[owned_u.index_within_set(i - offset)] = d;
      }

    constant_modes.assign(dim, std::vector<bool>(owned_u.n_elements(), false));
    const Epetra_Map map = owned_u.make_trilinos_map(mpi_communicator, false);
    rigid_body_modes     = std::make_unique<Epetra_MultiVector>(map, 3);
    for (unsigned int k = 0; k < owned_u.n_elements(); ++k)
      {
        const Point<dim>  &x = support.at(owned_u.nth_index_in_set(k) + offset);
        const unsigned int c = component[k];
        constant_modes[c][k] = true;
        (*rigid_body_modes)[0][k] = (c == 0 ? 1. : 0.);
        (*rigid_body_modes)[1][k] = (c == 1 ? 1. : 0.);
        (*rigid_body_modes)[2][k] = (c == 0 ? -x[1] : x[0]);
      }
  }

  types::global_dof_index
  Simulator::direct_solver_row(const unsigned int            block,
                               const types::global_dof_index row) const
  {
    // The momentum rows (tested with v) carry the stiffness on the u
    // columns, the kinematic rows (tested with u) the mass on the v columns:
    // swapping the two block rows puts the large entries on the diagonal, so
    // the pivoting of the direct solvers keeps their fill-reducing ordering.
    // The v and u blocks have the same size and owners, so the swap stays on
    // each rank.
    // With fluid cells the velocity rows hold the velocity diagonal, so the
    // rows stay where they are.
    const types::global_dof_index n_v =
      owned_partitioning[Layout::velocity_block].size();
    if (has_fluid && block < Layout::pressure_block)
      return block == Layout::velocity_block ? row : row + n_v;
    if (block == Layout::velocity_block)
      return row + n_v;
    if (block == Layout::displacement_block)
      return row;
    types::global_dof_index offset = 0;
    for (unsigned int b = 0; b < block; ++b)
      offset += owned_partitioning[b].size();
    return offset + row;
  }

  void
  Simulator::copy_to_monolithic()
  {
    std::vector<types::global_dof_index> offsets(Layout::n_blocks + 1, 0);
    for (unsigned int b = 0; b < Layout::n_blocks; ++b)
      offsets[b + 1] = offsets[b] + owned_partitioning[b].size();
    const auto row_of = [&](const unsigned int            block,
                            const types::global_dof_index row) {
      return direct_solver_row(block, row);
    };

    // The pattern is that of the block matrix, row by row: every rank
    // describes its own rows, so the two can never disagree.
    if (monolithic_matrix.m() != dofs.n_dofs())
      {
        TrilinosWrappers::SparsityPattern sp(locally_owned, mpi_communicator);
        std::vector<types::global_dof_index> row_columns;
        for (unsigned int bi = 0; bi < Layout::n_blocks; ++bi)
          for (const auto row : owned_partitioning[bi])
            {
              row_columns.clear();
              for (unsigned int bj = 0; bj < Layout::n_blocks; ++bj)
                {
                  for_each_row_entry(system_matrix.block(bi, bj),
                                     row,
                                     [&](const auto column, const double) {
                                       row_columns.push_back(column +
                                                             offsets[bj]);
                                     });
                }
              sp.add_entries(row_of(bi, row),
                             row_columns.begin(),
                             row_columns.end());
            }
        sp.compress();
        // The solver refers to the matrix that reinit() replaces.
        direct_factorization.reset();
        monolithic_matrix.reinit(sp);
      }
    monolithic_matrix = 0.;

    std::vector<types::global_dof_index> cols;
    std::vector<double>                  vals;
    for (unsigned int bi = 0; bi < Layout::n_blocks; ++bi)
      for (unsigned int bj = 0; bj < Layout::n_blocks; ++bj)
        {
          const auto &B = system_matrix.block(bi, bj);
          for (const auto row : owned_partitioning[bi])
            {
              cols.clear();
              vals.clear();
              for_each_row_entry(B,
                                 row,
                                 [&](const auto column, const double value) {
                                   cols.push_back(column + offsets[bj]);
                                   vals.push_back(value);
                                 });
              if (!cols.empty())
                monolithic_matrix.set(row_of(bi, row),
                                      cols.size(),
                                      cols.data(),
                                      vals.data(),
                                      false);
            }
        }
    monolithic_matrix.compress(VectorOperation::insert);
  }

  void
  Simulator::solve_direct(BlockVector &update)
  {
    const auto &ls = prm.linear_solver;
    // Factors of the present matrix (a chord update) are used again.
    const bool refactor = !direct_factorization_current ||
                          !direct_factorization ||
                          ls.direct_solver == "umfpack";
    if (refactor)
      copy_to_monolithic();
    TrilinosWrappers::MPI::Vector b(locally_owned, mpi_communicator),
      x(locally_owned, mpi_communicator);
    for (unsigned int blk = 0; blk < Layout::n_blocks; ++blk)
      for (const auto i : owned_partitioning[blk])
        b[direct_solver_row(blk, i)] = system_rhs.block(blk)[i];
    b.compress(VectorOperation::insert);

    if (ls.direct_solver == "umfpack")
      {
        // One rank (checked when the parameters are read).
        DynamicSparsityPattern dsp(dofs.n_dofs(), dofs.n_dofs());
        for (types::global_dof_index r = 0; r < dofs.n_dofs(); ++r)
          for_each_row_entry(monolithic_matrix,
                             r,
                             [&](const auto column, const double) {
                               dsp.add(r, column);
                             });
        SparsityPattern sp;
        sp.copy_from(dsp);
        SparseMatrix<double> A(sp);
        for (types::global_dof_index r = 0; r < dofs.n_dofs(); ++r)
          for_each_row_entry(monolithic_matrix,
                             r,
                             [&](const auto column, const double value) {
                               A.set(r, column, value);
                             });
        Vector<double> bb(dofs.n_dofs()), xx(dofs.n_dofs());
        for (types::global_dof_index r = 0; r < dofs.n_dofs(); ++r)
          bb[r] = b[r];
        SparseDirectUMFPACK umfpack;
        umfpack.initialize(A);
        umfpack.vmult(xx, bb);
        for (types::global_dof_index r = 0; r < dofs.n_dofs(); ++r)
          x[r] = xx[r];
        x.compress(VectorOperation::insert);
      }
    else
      {
        const std::string name =
          ls.direct_solver == "mumps" ? "Amesos_Mumps" : "Amesos_Klu";
        const auto check = [&](const int ierr, const char *phase) {
          AssertThrow(ierr == 0,
                      ExcMessage(std::string("The direct solver ") + name +
                                 " failed in its " + phase + " (error " +
                                 std::to_string(ierr) + ")."));
        };
        if (!direct_factorization)
          {
            direct_problem = std::make_unique<Epetra_LinearProblem>();
            direct_problem->SetOperator(const_cast<Epetra_CrsMatrix *>(
              &monolithic_matrix.trilinos_matrix()));
            Amesos factory;
            direct_factorization.reset(
              factory.Create(name.c_str(), *direct_problem));
            AssertThrow(direct_factorization,
                        ExcMessage("Trilinos has no " + name + "."));
            check(direct_factorization->SymbolicFactorization(),
                  "symbolic factorisation");
          }
        if (refactor)
          check(direct_factorization->NumericFactorization(),
                "numeric factorisation");
        direct_factorization_current = true;
        direct_problem->SetLHS(&x.trilinos_vector());
        direct_problem->SetRHS(const_cast<Epetra_MultiVector *>(
          static_cast<const Epetra_MultiVector *>(&b.trilinos_vector())));
        check(direct_factorization->Solve(), "solve");
      }
    if (prm.newton.verbose)
      {
        // The direct solve's own residual: a pivot-starved factorisation
        // shows here before it shows as a Newton iteration that stalls.
        TrilinosWrappers::MPI::Vector r(locally_owned, mpi_communicator);
        monolithic_matrix.vmult(r, x);
        r -= b;
        pcout << "    direct solve |Ax - b|/|b| " << r.l2_norm() / b.l2_norm()
              << std::endl;
      }

    types::global_dof_index offset = 0;
    for (unsigned int blk = 0; blk < Layout::n_blocks; ++blk)
      {
        for (const auto i : owned_partitioning[blk])
          update.block(blk)[i] = x[i + offset];
        offset += owned_partitioning[blk].size();
      }
    update.compress(VectorOperation::insert);
  }

  double
  Simulator::fluid_diffusion_number(const double dt) const
  {
    const auto  &f  = prm.fluid;
    const double nu = std::max(f.liquid_viscosity / f.liquid_density,
                               f.gas_viscosity / f.gas_density);
    double       h  = std::numeric_limits<double>::max();
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && !Geometry::is_solid(cell))
        h = std::min(h, cell->minimum_vertex_distance());
    h = Utilities::MPI::min(h, mpi_communicator);
    return nu * dt / (h * h);
  }

  unsigned int
  Simulator::solve_linear_system(const double dt, BlockVector &update)
  {
    TimerOutput::Scope t(timer, "linear solve");
    const auto        &ls = prm.linear_solver;

    if (ls.method == "direct")
      {
        solve_direct(update);
        return 0;
      }

    const double theta = prm.time_stepping.implicit_weight();
    if (!preconditioner_is_current)
      {
        TimerOutput::Scope t2(timer, "preconditioner setup");
        if (!rigid_body_modes)
          setup_null_space();
        // Rigid and fluid-only runs constrain every displacement DoF.
        using namespace Layout;
        const types::global_dof_index u_offset =
          owned_partitioning[velocity_block].size();
        bool all_constrained = true;
        for (const auto i : owned_partitioning[displacement_block])
          if (!constraints.is_constrained(i + u_offset))
            {
              all_constrained = false;
              break;
            }
        all_constrained =
          Utilities::MPI::min(all_constrained ? 1 : 0, mpi_communicator) == 1;

        // The velocity block's preconditioner: ILU(0) where rho M / dt
        // dominates it, the AMG where the viscous part does.
        bool velocity_amg = ls.fluid_velocity_preconditioner == "amg";
        if (has_fluid)
          {
            const double diffusion = fluid_diffusion_number(dt);
            stats.min_fluid_diffusion_number =
              std::min(stats.min_fluid_diffusion_number, diffusion);
            stats.max_fluid_diffusion_number =
              std::max(stats.max_fluid_diffusion_number, diffusion);
            if (ls.fluid_velocity_preconditioner == "auto")
              {
                velocity_amg =
                  diffusion >= ls.fluid_velocity_amg_diffusion_number;
                if (velocity_amg_choice != (velocity_amg ? 1 : 0))
                  pcout << "velocity block: "
                        << (velocity_amg ? "AMG" : "ILU(0)")
                        << " (cell diffusion number nu dt / h^2 = " << diffusion
                        << (velocity_amg ? " >= " : " < ")
                        << ls.fluid_velocity_amg_diffusion_number << ")"
                        << std::endl;
                velocity_amg_choice = velocity_amg ? 1 : 0;
              }
            ++(velocity_amg ? stats.velocity_amg_setups :
                              stats.velocity_ilu_setups);
          }

        preconditioner.reset();
        preconditioner = std::make_unique<BlockPreconditioner>(
          system_matrix,
          theta * dt,
          prm.time_stepping.quasi_static,
          ls,
          *rigid_body_modes,
          constant_modes,
          has_fluid ? &pressure_mass : nullptr,
          has_fluid ? &pressure_laplace : nullptr,
          dt,
          has_fluid && has_solid ? &mesh_rows : nullptr,
          // Only a moving fluid mesh makes the fluid rows depend on u.
          ls.displacement_coupling == "full" && prm.fluid.mesh_motion != "none",
          all_constrained,
          velocity_amg);
        preconditioner_is_current = true;
        preconditioner_dt         = dt;
        preconditioner_keepable   = step_is_whole_system;
        preconditioner_new        = true;
        kept_preconditioner       = false;
      }

    // Inexact Newton: no need to solve below a tenth of the residual at
    // which Newton stops. Without this floor a late Newton step of a
    // coupled run chases |r| ~ 1e-13, the round-off level of the stiff
    // solid rows, and FGMRES runs into its iteration limit.
    const double newton_target =
      std::max(prm.newton.absolute_residual_tolerance,
               prm.newton.relative_residual_tolerance * reference_residual);
    // A preconditioner kept from an earlier step (<Keep preconditioner>)
    // gets 1.5 times (plus 2) the iterations of its own first solve: when
    // that does not suffice the matrices have moved away from it, and the
    // update is solved again with a new one.
    const bool         on_trial = kept_preconditioner;
    const unsigned int limit =
      on_trial ? std::min(ls.max_iterations,
                          3 * preconditioner_first_iterations / 2 + 2) :
                 ls.max_iterations;
    SolverControl control(limit,
                          std::max(ls.relative_tolerance * system_rhs.l2_norm(),
                                   0.1 * newton_target),
                          false,
                          false);
    try
      {
        if (ls.method == "fgmres")
          {
            SolverFGMRES<BlockVector> solver(
              control,
              SolverFGMRES<BlockVector>::AdditionalData(ls.gmres_restart));
            solver.solve(system_matrix, update, system_rhs, *preconditioner);
          }
        else if (ls.method == "gmres")
          {
            SolverGMRES<BlockVector> solver(
              control,
              SolverGMRES<BlockVector>::AdditionalData(ls.gmres_restart, true));
            solver.solve(system_matrix, update, system_rhs, *preconditioner);
          }
        else
          {
            SolverBicgstab<BlockVector> solver(control);
            solver.solve(system_matrix, update, system_rhs, *preconditioner);
          }
      }
    catch (SolverControl::NoConvergence &e)
      {
        if (on_trial)
          {
            preconditioner_is_current = false;
            kept_preconditioner       = false;
            update                    = 0.;
            return control.last_step() + solve_linear_system(dt, update);
          }
        pcout << "  warning: the linear solver stopped after " << e.last_step
              << " iterations at residual " << e.last_residual
              << " (<Linear solver/Maximum iterations>)";
        if (ls.direct_fallback)
          {
            pcout << "; solving this Newton step with the direct solver"
                  << std::endl;
            ++stats.direct_fallbacks;
            update = 0.;
            solve_direct(update);
          }
        else
          pcout << std::endl;
      }
    // The Krylov method's own residual is that of its least-squares
    // problem; the verbose Newton output also gives |b - J x|, which
    // differs from it where the recurrence has lost accuracy.
    if (prm.newton.verbose)
      {
        BlockVector residual(owned_partitioning, mpi_communicator);
        system_matrix.vmult(residual, update);
        residual.sadd(-1., system_rhs);
        pcout << "      linear: " << control.last_step() << " iterations, |r| "
              << control.last_value() << " (true " << residual.l2_norm()
              << ", target " << control.tolerance() << ", |b| "
              << system_rhs.l2_norm() << "; |r|/|b| per block (v, u, p, phi):";
        for (unsigned int k = 0; k < Layout::n_blocks; ++k)
          {
            const double b_k = system_rhs.block(k).l2_norm();
            pcout << ' ' << (b_k > 0. ? residual.block(k).l2_norm() / b_k : 0.);
          }
        pcout << ")" << std::endl;
      }
    if (preconditioner_new)
      preconditioner_first_iterations = control.last_step();
    preconditioner_new = false;
    return control.last_step();
  }
} // namespace impinge
