#ifndef impinge_solver_simulator_h
#define impinge_solver_simulator_h

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/function.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/table.h>
#include <deal.II/base/timer.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_block_sparse_matrix.h>
#include <deal.II/lac/trilinos_parallel_block_vector.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <impinge/core/parameters.h>
#include <impinge/postprocess/statistics.h>

#include <array>
#include <chrono>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

class Amesos_BaseSolver;
class Epetra_LinearProblem;
class Epetra_MultiVector;

namespace impinge
{
  class BlockPreconditioner;
  class StateArchive;

  /** What a checkpoint records besides the Simulator's own members: the
   * layout it was written for and the time loop's locals. */
  struct CheckpointState
  {
    std::string format = "impinge-checkpoint-4";
    /** The layout before x_{n-2} was stored, still read. */
    static constexpr const char *two_level_format = "impinge-checkpoint-3";
    std::string                  fe_name;
    unsigned int                 n_coarse_cells = 0;
    std::size_t                  n_dofs         = 0;
    unsigned int                 n_ranks        = 0;
    /** Whether x_{n-1} (BDF2 history) is stored beside x_n. */
    bool   has_older = false;
    double next_dt   = 0.; ///< the step size of the next step [s]
    /** <Time stepping/Time step> of the run that wrote it [s]. */
    double       time_step_parameter  = 0.;
    unsigned int successful_since_cut = 0;
    /** Lengths of time_series.csv, points.csv, wall_traction.csv [bytes]. */
    std::array<std::size_t, 3> csv_bytes{{0, 0, 0}};
  };

  /**
   * The owned and the locally relevant DoFs of @p dofs (block-ordered, one
   * block per base element), @p all_owned and @p all_relevant, split into
   * the blocks of the v, u, p, phi vectors, for the run's own mesh and for
   * the mesh a checkpoint was written on.
   */
  void
  block_index_sets(const dealii::DoFHandler<dim> &dofs,
                   const dealii::IndexSet        &all_owned,
                   const dealii::IndexSet        &all_relevant,
                   std::vector<dealii::IndexSet> &owned,
                   std::vector<dealii::IndexSet> &relevant);

  /**
   * Relative errors |J d - FD(d)| / |J d| of Simulator::jacobian_error():
   * over all unconstrained rows, per block (each against its own block's
   * norm; 0 where the block's J d vanishes) and over the rows of the DoFs
   * on the open boundaries (0 where there are none).
   */
  struct JacobianError
  {
    double                               total = 0.;
    std::array<double, Layout::n_blocks> block{};
    double                               open_boundary = 0.;

    /** The largest of them. */
    double
    max() const;
  };

  /**
   * The time loop, the Newton solver and the data of one run: one
   * p4est-distributed mesh of the whole domain, one FESystem (v, u, p, phi)
   * with block-ordered DoFs, Trilinos block matrices and vectors. Assembly
   * (assembly.cc), the linear solvers (linear_solver.cc), mesh adaptation
   * (refinement.cc) and output (postprocess/) are members implemented in
   * their own translation units.
   */
  class Simulator
  {
  public:
    using BlockVector = dealii::TrilinosWrappers::MPI::BlockVector;
    using BlockMatrix = dealii::TrilinosWrappers::BlockSparseMatrix;

    Simulator(const Parameters::All &parameters, MPI_Comm communicator);
    ~Simulator();

    /** Mesh, DoFs, initial conditions; creates the output folder. */
    void
    setup();

    /** Run the time loop to the end time (calls setup() if needed). */
    void
    run();

    /**
     * A body force per unit reference volume [N/m^3] (dim components, may
     * depend on time), added to rho_s g. Used by manufactured solutions.
     */
    void
    set_body_force(std::shared_ptr<dealii::Function<dim>> force);

    /** Solve one time step of size dt; returns false if Newton failed. */
    bool
    do_time_step(double dt);

    /**
     * Check the assembled Jacobian of a step of size @p dt against central
     * finite differences of the residual, along a pseudo-random direction
     * (solver/verification.cc). The state is the current one moved off the
     * old state by @p offset times a pseudo-random field (scaled per block,
     * the displacement by @p displacement_offset [m]), so that mesh velocity,
     * convection and the time terms are all non-zero. Returns
     * |J d - FD(d)| / |J d| over the unconstrained rows, in all and per
     * block and on the rows of the open boundaries' DoFs, so that an error
     * in a small block or in a face term does not hide behind the norm of
     * the whole residual; the state is restored.
     */
    JacobianError
    jacobian_error(double dt, double offset, double displacement_offset);

    /** @name Access for tests and postprocessing. */
    /** @{ */
    /** The Newton matrix of the last assembly, in its sparsity pattern. */
    const dealii::TrilinosWrappers::BlockSparseMatrix &
    jacobian() const
    {
      return system_matrix;
    }
    const dealii::DoFHandler<dim> &
    dof_handler() const
    {
      return dofs;
    }
    const BlockVector &
    solution() const
    {
      return current;
    }
    double
    time() const
    {
      return current_time;
    }
    const RunStatistics &
    statistics() const
    {
      return stats;
    }
    /** Whether every displacement DoF is constrained with no entries
     * (rigid and fluid-only runs on a fixed mesh, not quasi-static): the
     * matrix then holds no displacement couplings but each component's with
     * itself (setup_dofs()). */
    bool
    displacement_is_fixed() const
    {
      return displacement_fixed;
    }
    /** Cell Jacobians this process computed without derivatives in the
     * displacement (fluid cells of a fixed mesh, see assemble()). */
    unsigned long
    n_fixed_mesh_linearizations() const
    {
      return fixed_mesh_linearizations;
    }
    const Parameters::All &
    parameters() const
    {
      return prm;
    }
    /** kappa_h [1/m] of the curvature form, in the phase-field block: that
     * of the last step's start (ghosted). */
    const BlockVector &
    interface_curvature() const
    {
      return curvature;
    }
    /** @} */

    /**
     * Integrals over the solid of the current state: kinetic and elastic
     * energy [J] (per unit depth in planar), volume-averaged Cauchy stress
     * [Pa], maxima of von Mises stress [Pa] and |u| [m].
     */
    StepQuantities
    compute_step_quantities() const;

    /** u, v, p at the <Output/Points> of the current state, (u_x, u_y,
     * v_x, v_y, p) per point, on every rank (collective). */
    std::vector<double>
    point_values() const;

  private:
    /** The fluid entries of @p q (liquid volume, wall load, ...). */
    void
    add_fluid_quantities(StepQuantities &q) const;
    /** Smallest det F of the mesh motion at the fluid's quadrature points
     * of the current state, over all ranks. */
    double
    min_mesh_jacobian() const;
    /**
     * Visit the quadrature points of the owned fluid cells for the ghosted
     * vector @p state: @p visit receives det F of the mesh motion, the
     * reference weight JxW (times 2 pi r in axisymmetric) and phi there.
     * The one place that builds J = det F from the displacement for
     * postprocessing (min_mesh_jacobian, phase_volume).
     * With @p skip_undeformed a cell whose displacement DoFs are all zero
     * (J = 1 at every point: the fluid above a <Mesh motion region>) is
     * visited once, with J = 1, weight 0 and phi 0, and not evaluated.
     */
    void
    for_each_fluid_point(
      const BlockVector                                 &state,
      const std::function<void(double, double, double)> &visit,
      bool skip_undeformed = false) const;

    // --- setup (simulator.cc)
    void
    setup_dofs();
    /** Constraints for the step t_old -> t_new (both equal outside a
     * step). */
    void
    make_constraints(double t_new, double t_old);
    /** Whether on every rank each displacement DoF of the owned cells is
     * constrained in newton_constraints with no entries (collective). */
    bool
    all_displacement_fixed() const;
    /** Sets cell_coupling; needs displacement_fixed. */
    void
    make_cell_couplings();
    /** Whether a fluid cell with the DoFs @p local_dofs gets the pattern
     * of a fixed mesh, cell_coupling[2]: every displacement DoF constrained
     * in newton_constraints with no entries (outside the mesh motion
     * region, say), in a run that is not quasi-static and whose
     * displacement is not fixed everywhere (displacement_is_fixed(), whose
     * pattern is lean already). */
    bool
    fixed_mesh_pattern(
      const std::vector<dealii::types::global_dof_index> &local_dofs) const;
    /** Whether newton_constraints constrain every displacement DoF among
     * a cell's @p local_dofs with no entries (a fixed DoF). */
    bool
    displacement_dofs_fixed(
      const std::vector<dealii::types::global_dof_index> &local_dofs) const;
    void
    apply_initial_conditions();
    /** Make the initial velocity discretely divergence-free. */
    void
    project_initial_velocity();
    /** Constraints that come from the material layout: p and phi of DoFs
     * that touch no fluid cell are zero; u (mesh motion none/prescribed) and
     * v, p (prescribed velocity) of DoFs that touch no solid cell. */
    void
    make_region_constraints(double t_new, double t_old);
    /** The pressure rows of newton_constraints in pressure-block numbering,
     * for the Schur complement matrices. */
    void
    make_pressure_constraints();
    /** Next step size from the CFL target, and the mobility gamma from the
     * largest fluid speed. */
    double
    fluid_time_step(double dt_current);

    /**
     * Newton's method on the rows of the current step, from the state in
     * current. The first update uses @p first_constraints, the later ones
     * @p later_constraints; when the two differ, the first carries boundary
     * values and is taken whole. The residual norm is taken over the owned
     * @p rows (all rows if nullptr). Appends the residuals; returns whether
     * it converged.
     */
    bool
    newton_solve(double                                   dt,
                 const dealii::AffineConstraints<double> &first_constraints,
                 const dealii::AffineConstraints<double> &later_constraints,
                 const dealii::IndexSet                  *rows,
                 std::vector<double>                     &residuals);

    /**
     * <Newton/Check Jacobian>: compares system_matrix times @p update with a
     * finite difference of the residual along it, per block, and prints the
     * ratio and (by @p print_largest) where the difference is largest. An
     * exact Jacobian gives ratios falling in proportion to the step; a ratio
     * that stays at a fixed size names the block whose linearisation is
     * wrong or not smooth there. Leaves current and system_rhs as it found
     * them.
     */
    void
    check_jacobian(double                                   dt,
                   const BlockVector                       &update,
                   const dealii::AffineConstraints<double> &update_constraints,
                   const std::function<void()>             &print_largest);

    /**
     * Component and support point (reference configuration) of each DoF in
     * @p wanted, as (component, x, y), the same on every rank: for the
     * diagnostics that name where a residual or a difference is largest.
     * Collective.
     */
    std::vector<std::array<double, 3>>
    dof_locations(
      const std::vector<dealii::types::global_dof_index> &wanted) const;

    /**
     * The step of <Physics/Coupling> = partitioned (solver/partitioned.cc):
     * Dirichlet-Neumann iterations between the fluid with its mesh and the
     * solid, each a Newton solve of the monolithic Jacobian with the other
     * field held, and Aitken relaxation of the interface state. Returns
     * whether the iterations converged.
     */
    bool
    partitioned_solve(double dt, std::vector<double> &residuals);

    /**
     * The bound-preserving correction of the phase field after a step
     * (<Fluid/Phase field limiter>): phi is clipped to [0, 1] at the nodes
     * and the volume this removes or adds is returned in proportion to
     * phi (1 - phi), which leaves the bulk phases untouched and keeps the
     * corrected values inside [0, 1]. Returns the volume moved relative to
     * the liquid volume.
     */
    double
    limit_phase_field();

    /** int phi J (2 pi r in axisymmetric) over the fluid cells for the
     * ghosted vector @p state [m^2 or m^3]. */
    double
    phase_volume(const BlockVector &state) const;

    // --- interface curvature (curvature.cc)
    /**
     * kappa_h of the old state for <Fluid/Surface force> = curvature, into
     * the phase-field entries of curvature: the gradient of phi_n (spatial,
     * on the geometry of u_n) is recovered at the nodes by a lumped L2
     * projection over the fluid cells and normalised, n_r is set to zero on
     * the axis, and kappa = -div n_h is projected the same way. Lumped
     * projections keep it local and bounded; the curvature is that of the
     * step's start, like the semi-implicit capillary stress.
     */
    void
    compute_curvature();

    /**
     * The distance d from which compute_curvature() recovers the normal, at
     * the phase-field nodes (ghosted): the profile distance epsilon
     * ln(phi/(1 - phi)) in the band tau <= phi <= 1 - tau, tau = <Fluid/
     * Curvature tail threshold>, and in the tails the distance
     * extrapolated from the band along its normal, node layer by node
     * layer (FluidKernels::extrapolated_distance). The band's normal is
     * the gradient of d over the cells whose nodes are all in the band, so
     * that no tail value enters it. The curvature then depends on phi in
     * the band only, which the regularisation holds at the profile.
     */
    BlockVector
    interface_distance() const;

    // --- assembly (assembly.cc)
    /** Assemble -R(x) into system_rhs and, if requested, J = dR/dx into
     * system_matrix, for the step t_old -> t_old + dt. Returns |R|. */
    double
    assemble(
      bool                                     with_matrix,
      double                                   dt,
      const dealii::AffineConstraints<double> *matrix_constraints = nullptr);
    /** Boundary power terms of the step (external work, absorbed power). */
    void
    integrate_boundary_power(double  dt,
                             double &external_power,
                             double &absorbed_power) const;

    // --- linear solver (linear_solver.cc)
    /** Solve J dx = -R; returns the Krylov iterations (0 for direct). */
    unsigned int
    solve_linear_system(double dt, BlockVector &update);

    /**
     * The largest cell diffusion number nu dt / h^2 of the fluid [-]: nu the
     * larger of the two phases' kinematic viscosities mu / rho, h the
     * smallest vertex distance of a fluid cell, over all ranks. Above about
     * 3 the viscous part of the velocity block outweighs rho M / dt in the
     * smallest cells, and ILU(0) loses to the AMG (doc/solver.md, section 8,
     * *Which velocity preconditioner*).
     */
    double
    fluid_diffusion_number(double dt) const;
    /** Solve J dx = -R with <Linear solver/Direct solver> (the monolithic
     * copy of the block Jacobian). */
    void
    solve_direct(BlockVector &update);
    /** Near-null-space vectors of the displacement block for ML. */
    void
    setup_null_space();
    /** Copy of the block Jacobian into one matrix for the direct solvers. */
    void
    copy_to_monolithic();
    /** Row of the monolithic copy that holds row @p row of block @p block
     * (the v and u block rows are swapped; the columns are not). */
    dealii::types::global_dof_index
    direct_solver_row(unsigned int                    block,
                      dealii::types::global_dof_index row) const;

    // --- refinement (refinement.cc)
    void
    refine_regions();
    void
    adapt_mesh();
    /** Flag fluid cells in the interface band (grown by layers) for the
     * maximum level and, if asked, the other fluid cells for coarsening. */
    void
    flag_interface_cells(bool coarsen_elsewhere);
    /** Refine the initial interface to the maximum level, interpolating the
     * initial state afresh on every pass. */
    void
    refine_initial_interface();

    // --- checkpoint and restart (solver/checkpoint.cc)
    /**
     * Write <Output/Directory>/checkpoint: the p4est mesh with x_n (and
     * x_{n-1} for BDF2) attached, which any number of ranks can read back,
     * and the scalar state (time, step sizes, statistics, output counters,
     * CSV lengths) as text. Written into checkpoint.new and renamed, so a
     * run killed while writing keeps the previous checkpoint.
     */
    void
    write_checkpoint(double next_dt, unsigned int successful_since_cut);
    /** Instead of the initial mesh and state: the mesh, solution and state
     * of the checkpoint (<Output/Resume>). Needs the coarse mesh. */
    void
    load_checkpoint();
    /** Instead of the initial state: the time, step and solution of the
     * checkpoint of another run (<Initial conditions/State from run>),
     * interpolated onto this run's mesh at its DoFs' support points. The
     * statistics and the output start afresh. */
    void
    interpolate_checkpoint();
    /** Both directions of the scalar state, field by field. */
    void
    state_visit(StateArchive &archive, CheckpointState &c);

    // --- output (postprocess/output.cc)
    /** Create the output folder and the CSV files; on resume, cut the CSV
     * files back to their length at the checkpoint and append. */
    void
    open_output();
    void
    write_time_series_row();
    /** Append the fluid's wall traction of the current state to
     * wall_traction.csv (Output/Wall traction). */
    void
    write_wall_traction();
    void
    write_vtu();
    void
    write_summary() const;
    /** Wall and axis profiles at t* = @p t_star. */
    void
    write_profiles(double t_star) const;
    /** The progress line of a step. The wall time left is the steps left
     * at the present step size times @p mean_wall_seconds, a running mean
     * of the wall time per step: with CFL-controlled steps the step size
     * falls by ten near the impact, and the rate per simulated second of
     * the run so far then underestimates the rest threefold. */
    void
    print_progress(double wall_seconds_this_step,
                   double mean_wall_seconds) const;

    const Parameters::All      &prm;
    MPI_Comm                    mpi_communicator;
    dealii::ConditionalOStream  pcout;
    mutable dealii::TimerOutput timer;

    dealii::parallel::distributed::Triangulation<dim> triangulation;
    dealii::MappingQ<dim>                             mapping;
    dealii::FESystem<dim>                             fe;
    dealii::DoFHandler<dim>                           dofs;

    std::vector<dealii::IndexSet> owned_partitioning;
    std::vector<dealii::IndexSet> relevant_partitioning;
    dealii::IndexSet              locally_owned;
    dealii::IndexSet              locally_relevant;

    /** Hanging nodes and Dirichlet values at the new time. */
    dealii::AffineConstraints<double> constraints;
    /** Hanging nodes and homogeneous Dirichlet rows: Newton updates. */
    dealii::AffineConstraints<double> newton_constraints;
    /** Hanging nodes and the Dirichlet increment g(t_new) - g(t_old): the
     * first Newton update of a step, which carries the new boundary values
     * into the interior smoothly instead of as a one-cell boundary layer. */
    dealii::AffineConstraints<double> increment_constraints;

    BlockMatrix system_matrix;
    BlockVector system_rhs;
    BlockVector current;    ///< ghosted x_{n+1} (Newton iterate)
    BlockVector old;        ///< ghosted x_n
    BlockVector older;      ///< ghosted x_{n-1}, if keeps_history()
    BlockVector oldest;     ///< ghosted x_{n-2}, if keeps_third_level()
    BlockVector owned_work; ///< owned scratch vector
    /** Ghosted kappa_h [1/m] and nodal unit normal n_h = grad phi / |grad
     * phi| [-] in the phase-field block (compute_curvature). */
    BlockVector                  curvature;
    std::array<BlockVector, dim> interface_normal;

    // Linear solver data.
    std::unique_ptr<BlockPreconditioner> preconditioner;
    bool                                 preconditioner_is_current = false;
    /** The step size the preconditioner was set up with and whether that
     * was in a step of the whole system (not a sub-problem), for
     * preconditioner_serves(); the FGMRES iterations of its first solve,
     * which bound those of a solve with it in a later step
     * (kept_preconditioner). */
    double       preconditioner_dt               = 0.;
    bool         preconditioner_keepable         = false;
    unsigned int preconditioner_first_iterations = 0;
    bool         preconditioner_new              = false;
    bool         step_is_whole_system            = false;
    /** Whether this step is solved with the preconditioner of an earlier
     * step, which is then on trial (cleared when a solve renews it); the
     * run's statistics count these steps. */
    bool kept_preconditioner = false;
    /** The velocity block's preconditioner of the last set-up with fluid
     * cells under <Fluid velocity preconditioner> = auto: -1 none yet, 0
     * ILU(0), 1 AMG; a change is announced on the terminal. */
    int velocity_amg_choice = -1;
    /** <Linear solver/Keep preconditioner>: may the preconditioner set up
     * in an earlier step on this mesh serve a step of size dt? Yes while
     * it was set up for the whole system and dt is within 10 % of its
     * step size (its Schur complements carry dt). It is then on trial: a
     * moving interface or a changing load slowly makes it a worse
     * approximation, so a solve with it may take at most 1.5 times (plus
     * 2) the iterations of its own first solve, and one that needs more
     * is done again with a new preconditioner. */
    bool
    preconditioner_serves(double dt) const;
    /** The system matrix holds the Jacobian of the last Newton update of
     * the whole system on the present DoFs, assembled with the step sizes
     * jacobian_dt (dt, previous dt): <Newton/Reuse Jacobian> may solve
     * the next step's first update with it. */
    bool                  jacobian_reusable = false;
    std::array<double, 2> jacobian_dt       = {{0., 0.}};
    /** See displacement_is_fixed(); set by setup_dofs(). */
    bool displacement_fixed = false;
    /** Which entries of a cell matrix the residual can make non-zero, on a
     * fluid (0) and a solid (1) cell: the sparsity pattern holds these
     * couplings only. With the full coupling of every field with every
     * other, 27-33 % of the stored entries of the seed case were zeros
     * (the mesh rows' v, p and phi columns, the solid cells' p and phi),
     * carried through every product with the matrix. Index 2: a fluid
     * cell whose displacement DoFs are all fixed (fixed_mesh_pattern()),
     * whose displacement rows and columns hold only their diagonal: their
     * other entries are constrained ones, which the distribution never
     * writes, and they were more than half of such a cell's entries. */
    std::array<dealii::Table<2, bool>, 3> cell_coupling;
    /** Whether cell_coupling[2] is in use (set by make_cell_couplings()). */
    bool fixed_mesh_patterns = false;
    /** The (row, column) pairs of a cell matrix that cell_coupling leaves
     * out, on a fluid (0) and a solid (1) cell: assemble() checks that
     * they are zero, since an entry outside the pattern would be dropped. */
    std::array<std::vector<std::pair<unsigned int, unsigned int>>, 2>
      uncoupled_entries;
    /** See n_fixed_mesh_linearizations(). */
    unsigned long                          fixed_mesh_linearizations = 0;
    std::unique_ptr<Epetra_MultiVector>    rigid_body_modes;
    std::vector<std::vector<bool>>         constant_modes;
    dealii::TrilinosWrappers::SparseMatrix monolithic_matrix;
    /** The Amesos solver of monolithic_matrix and its problem: the
     * symbolic factorisation (ordering, analysis) is kept while the
     * matrix's pattern is, over Newton iterations and steps; only the
     * numeric factorisation is redone. Reset with the pattern. */
    std::unique_ptr<Epetra_LinearProblem> direct_problem;
    std::unique_ptr<Amesos_BaseSolver>    direct_factorization;
    /** direct_factorization holds the factors of the present system matrix:
     * a chord update (<Newton/Reuse Jacobian>) solves with them again. */
    bool direct_factorization_current = false;
    /** Schur complement pieces: 1/(mu + gamma_gd) pressure mass, 1/rho
     * pressure Laplacian (pressure-block numbering). */
    dealii::TrilinosWrappers::SparseMatrix pressure_mass, pressure_laplace;
    dealii::AffineConstraints<double>      pressure_constraints;

    // Fluid data.
    bool has_fluid = false, has_solid = false; ///< on any rank
    /** For each locally relevant DoF (index within locally_relevant):
     * whether it belongs to a solid cell. */
    std::vector<char> solid_dof;
    /** For each cell that is not artificial, at active_cell_index() times
     * the DoFs per cell: the indices within locally_relevant of its DoFs.
     * Set with solid_dof. */
    std::vector<unsigned int> cell_relevant_dofs;
    /** For each locally relevant DoF: its position in the storage of its
     * block of a ghosted vector. Built from the vectors' Epetra maps on
     * first use after setup_dofs(). */
    mutable std::vector<int> relevant_storage;
    /** The values of a ghosted vector at the locally relevant DoFs, in the
     * order of locally_relevant. An entry of a ghosted Trilinos vector read
     * by its global index costs a search of the Epetra map, and a cell's
     * assembly would read each DoF once for every cell around it: the
     * assembly reads its cells' values from this copy instead. */
    void
    relevant_values(const BlockVector   &ghosted,
                    std::vector<double> &values) const;
    /** The indices within locally_relevant of @p cell's DoFs. */
    const unsigned int *
    relevant_dofs_of(
      const typename dealii::DoFHandler<dim>::active_cell_iterator &cell) const
    {
      return cell_relevant_dofs.data() +
             std::size_t(cell->active_cell_index()) * fe.n_dofs_per_cell();
    }
    /** Hold the solid at rest (v = u = 0) whatever the coupling: set while
     * the initial velocity is projected. */
    bool hold_solid = false;
    /** The first step from another run's state (interpolate_checkpoint())
     * starts from a state that is not in discrete balance on this mesh;
     * its residual is not a reference for the run's Newton tolerance. */
    bool reset_reference_after_step = false;
    /** Owned displacement rows (block numbering) of the fluid's mesh
     * equation, for the preconditioner; set with solid_dof. */
    dealii::IndexSet mesh_rows;
    /** Bits of load_dof. */
    struct LoadDof
    {
      /** Touches a fluid and a solid cell: the fluid-solid interface. */
      static constexpr char interface = 1;
      /** On a <Boundary conditions/Fixed> face of a solid cell. */
      static constexpr char support = 2;
      /** On an <Output/Force boundaries> face of a fluid cell. */
      static constexpr char force_boundary = 4;
    };
    /** LoadDof bits of each locally relevant DoF. */
    std::vector<char> load_dof;
    /** The loads of the last residual evaluation: the solid cells' and the
     * fluid cells' residuals summed over the interface velocity rows, the
     * solid's residual summed over the support rows, and sum_i R_i du_i of
     * the solid's interface rows (the work of the interface load over the
     * step) [N, J]. Consistent (residual-based) forces: exact for the
     * discrete balance, unlike a face integral of the traction. */
    mutable InterfaceLoads interface_loads;
    double      coarse_cell_edge    = 0.; ///< smallest coarse cell edge [m]
    double      interface_thickness = 1.; ///< epsilon [m]
    double      mobility            = 0.; ///< gamma [m/s]
    std::size_t next_profile        = 0;  ///< index into Output/Profile times

    std::shared_ptr<dealii::Function<dim>> body_force;
    std::unique_ptr<dealii::Function<dim>> traction;
    std::unique_ptr<dealii::Function<dim>> dirichlet; ///< (v, u, p, phi)

    double current_time = 0.;
    double current_dt   = 0.;
    double previous_dt  = 0.; ///< t_n - t_{n-1}; 0: no history
    double older_dt     = 0.; ///< t_{n-1} - t_{n-2}; 0: no x_{n-2}
    /** Whether x_{n-1} and t_n - t_{n-1} are kept from step to step: BDF2
     * needs them, and so does the extrapolated guess of the other schemes
     * (`Newton/Extrapolated initial guess = always`). */
    bool
    keeps_history() const
    {
      return prm.time_stepping.scheme == TimeScheme::bdf2 ||
             prm.newton.extrapolate_always;
    }
    /** Whether x_{n-2} and t_{n-1} - t_{n-2} are kept too, for the
     * quadratic guess (`Newton/Extrapolated initial guess = quadratic`). */
    bool
    keeps_third_level() const
    {
      return prm.newton.extrapolate_quadratic;
    }
    unsigned int step_number      = 0;
    unsigned int output_count     = 0;
    double       next_output_time = 0.;
    bool         is_set_up        = false;
    bool         single_update    = false; ///< accept the first Newton update
    /** The time loop's step size, cut counter and CSV lengths from the
     * checkpoint (<Output/Resume>). */
    double                     resumed_dt   = 0.;
    unsigned int               resumed_cuts = 0;
    std::array<std::size_t, 3> resumed_csv_bytes{{0, 0, 0}};
    /** Why the last do_time_step() failed, for the messages of run(). */
    std::string step_failure;

    RunStatistics                               stats;
    std::vector<std::pair<double, std::string>> pvd_records;
    std::unique_ptr<std::ofstream>              time_series;
    std::unique_ptr<std::ofstream>              wall_traction_file;
    std::unique_ptr<std::ofstream>              points_file;

    // Per-step counters.
    unsigned int newton_iterations  = 0;
    unsigned int chord_updates      = 0;  ///< of them with a kept Jacobian
    double       reference_residual = 0.; ///< largest initial |R| so far
    unsigned int linear_iterations  = 0;
    /** Fluid-solid iterations of the step (partitioned coupling). */
    unsigned int coupling_iterations = 0;
  };
} // namespace impinge

#endif
