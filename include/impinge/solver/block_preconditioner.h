#ifndef impinge_solver_block_preconditioner_h
#define impinge_solver_block_preconditioner_h

#include <deal.II/lac/trilinos_block_sparse_matrix.h>
#include <deal.II/lac/trilinos_parallel_block_vector.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

#include <impinge/core/parameters.h>

#include <memory>

#include <Epetra_MultiVector.h>

namespace impinge
{
  /**
   * Block-triangular preconditioner for the (v, u, p, phi) Newton system
   * (doc/solver.md).
   *
   * Dynamic runs: the kinematic rows are rho M (u/dt - theta v), the momentum
   * rows rho M v/dt + theta K u + ..., with the same consistent mass M. Then
   * A_uv A_vv^{-1} = -theta dt I exactly (up to the dashpot terms that
   * absorbing boundaries add to A_vv), so the Schur complement of the
   * velocity block is S = A_uu + theta dt A_vu: an elasticity operator
   * rho M/dt + theta^2 dt K, which ML AMG with rigid-body near-null-space modes
   * handles with iteration counts independent of the mesh. The preconditioner
   * is the lower block triangle [[A_vv, 0], [A_uv, S]]: with exact inner
   * solves FGMRES would converge in two iterations.
   *
   * Quasi-static runs: the momentum rows hold K only; u is obtained from the
   * momentum rows (AMG on K = A_vu) and v from the kinematic rows (AMG on the
   * mass -A_uv). Constrained rows have their unit diagonal in A_vv and A_uu,
   * so these off-diagonal blocks get that diagonal copied in before AMG sees
   * them.
   *
   * Without fluid cells the pressure and phase-field rows are constrained
   * (diagonal only) and get Jacobi.
   *
   * With fluid cells the preconditioner is block upper triangular over
   * (phi, p, v) followed by the displacement solve above: ILU on the phase
   * field block; for the pressure the Cahouet-Chabard approximation of the
   * inverse Schur complement, S^{-1} = M_{1/(mu+gamma)}^{-1} + (1/dt)
   * L_{1/rho}^{-1} (Jacobi on the weighted mass, AMG on the 1/rho-weighted
   * Laplacian), which weighs each phase with its own density and viscosity
   * and so stays robust at large density ratios; then AMG on the velocity
   * block with the pressure and phase-field couplings moved to the right.
   * Where the displacement is prescribed at every DoF (no solid solved and
   * a fixed or prescribed fluid mesh: rigid and fluid-only runs) its rows
   * hold only their diagonal, and Jacobi solves them exactly. AMG would
   * find nothing to coarsen in that diagonal and hand the whole block,
   * with its full sparsity pattern, to its coarse direct solver.
   * With Linear solver/Displacement coupling = full (and a moving fluid
   * mesh) the displacement solve
   * is followed by the back substitution y_f -= P_f^{-1} A_fu y_u of the
   * block LU factorisation, f = (v, p, phi): the fluid rows' ALE
   * dependence on the mesh displacement (pressure and viscous stress times
   * the derivative of J F^{-T}) is then in the preconditioner, and the
   * solid's factorisation [[A_vv, A_vu], [A_uv, A_uu]] is exact up to the
   * inner AMG solves.
   */
  class BlockPreconditioner
  {
  public:
    using BlockVector = dealii::TrilinosWrappers::MPI::BlockVector;
    using BlockMatrix = dealii::TrilinosWrappers::BlockSparseMatrix;

    /**
     * @param rigid_body_modes  three near-null-space vectors (translations
     *        and the in-plane rotation) on the locally owned rows of the
     *        displacement block.
     * @param mesh_rows  locally owned rows of the displacement block that
     *        hold the fluid's mesh equation (with fluid and solid cells).
     * @param velocity_components  for each locally owned row of the velocity
     *        (and displacement) block, the vector component it belongs to.
     * @param back_substitution  with fluid cells, follow the displacement
     *        solve by the back substitution for the fluid rows' dependence
     *        on u (a moving fluid mesh; Linear solver/Displacement
     *        coupling = full).
     * @param displacement_prescribed  every displacement DoF is
     *        constrained: its block is diagonal and gets Jacobi.
     * @param velocity_amg  with fluid cells, ML AMG on the velocity block
     *        instead of ILU(0) (<Fluid velocity preconditioner>, chosen by
     *        the caller where it is auto).
     */
    BlockPreconditioner(
      const BlockMatrix                            &J,
      double                                        theta_dt,
      bool                                          quasi_static,
      const Parameters::LinearSolver               &parameters,
      const Epetra_MultiVector                     &rigid_body_modes,
      const std::vector<std::vector<bool>>         &constant_modes,
      const dealii::TrilinosWrappers::SparseMatrix *pressure_mass     = nullptr,
      const dealii::TrilinosWrappers::SparseMatrix *pressure_laplace  = nullptr,
      double                                        dt                = 1.,
      const dealii::IndexSet                       *mesh_rows         = nullptr,
      bool                                          back_substitution = false,
      bool displacement_prescribed                                    = false,
      bool velocity_amg                                               = false);

    void
    vmult(BlockVector &dst, const BlockVector &src) const;

  private:
    /** The (phi, p, v) part of the fluid's factorisation applied to @p src;
     * the displacement entries of @p src and @p dst are not used. */
    void
    apply_fluid(BlockVector &dst, const BlockVector &src) const;

    /** The displacement block's inner solve: AMG on S, or Jacobi where
     * the displacement is prescribed. */
    void
    solve_displacement(dealii::TrilinosWrappers::MPI::Vector       &dst,
                       const dealii::TrilinosWrappers::MPI::Vector &src) const;

    /** ML AMG on @p A. @p fluid_velocity: the velocity block with fluid
     * cells, nonsymmetric and dominated by rho M / dt, which takes the
     * smoother of <Fluid velocity AMG smoother> and no aggregation
     * threshold (doc/solver.md). */
    void
    build_amg(dealii::TrilinosWrappers::PreconditionAMG    &amg,
              const dealii::TrilinosWrappers::SparseMatrix &A,
              bool with_rigid_body_modes,
              bool elliptic       = true,
              bool fluid_velocity = false) const;

    const BlockMatrix                    &J;
    const bool                            quasi_static;
    const Parameters::LinearSolver       &parameters;
    const Epetra_MultiVector             &rigid_body_modes;
    const std::vector<std::vector<bool>> &constant_modes;

    /** S (dynamic) or the positive mass -A_uv (quasi-static). */
    dealii::TrilinosWrappers::SparseMatrix auxiliary;
    /** K = A_vu with the constrained diagonal (quasi-static only). */
    dealii::TrilinosWrappers::SparseMatrix       stiffness;
    dealii::TrilinosWrappers::PreconditionAMG    amg_first, amg_second;
    dealii::TrilinosWrappers::PreconditionJacobi jacobi_p, jacobi_phi;
    /** The displacement block when all its DoFs are constrained. */
    dealii::TrilinosWrappers::PreconditionJacobi  jacobi_u;
    const bool                                    displacement_prescribed;
    mutable dealii::TrilinosWrappers::MPI::Vector tmp;

    // Fluid part.
    const bool                                    fluid;
    const double                                  dt;
    const bool                                    back_substitution;
    dealii::TrilinosWrappers::PreconditionAMG     amg_laplace;
    dealii::TrilinosWrappers::PreconditionILU     ilu_phi, ilu_v;
    bool                                          use_ilu_v = false;
    mutable dealii::TrilinosWrappers::MPI::Vector tmp_v, tmp_p;
    /** Back substitution: A_fu y_u and its fluid solve. */
    mutable BlockVector coupling_rhs, correction;
  };
} // namespace impinge

#endif
