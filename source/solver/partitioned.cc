#include <deal.II/base/mpi.h>

#include <impinge/solver/simulator.h>

#include <cmath>

namespace impinge
{
  using namespace dealii;

  namespace
  {
    /** sum_i a_i b_i over all ranks. */
    double
    dot(const std::vector<double> &a,
        const std::vector<double> &b,
        const MPI_Comm             comm)
    {
      double s = 0.;
      for (std::size_t i = 0; i < a.size(); ++i)
        s += a[i] * b[i];
      return Utilities::MPI::sum(s, comm);
    }
  } // namespace

  /*
   * Dirichlet-Neumann iterations on the monolithic residual. The solid's
   * unknowns are v and u of every DoF that touches a solid cell (the
   * interface included); everything else (fluid v, p, phi and the mesh
   * displacement) is the fluid's. Iteration k:
   *
   *  1. the fluid (with the mesh) is solved with the solid's unknowns held:
   *     the interface moves as x_G^k prescribes;
   *  2. the solid is solved, from its own last state, with the fluid's
   *     unknowns held: the interface rows carry the solid's and the fluid
   *     cells' residuals, so the solid feels the consistent traction of the
   *     fluid state of step 1;
   *  3. the interface state x~ of the solid solve gives r_k = x~ - x_G^k, and
   *     x_G^{k+1} = x_G^k + omega_k r_k with Aitken's factor
   *     omega_k = -omega_{k-1} r_{k-1}.(r_k - r_{k-1}) / |r_k - r_{k-1}|^2.
   *
   * Both sub-problems are Newton solves of the same Jacobian with the other
   * field's rows constrained, so the converged state is the monolithic
   * solution and the comparison between the two measures only the coupling
   * algorithm. The relaxation acts on u and v together; the theta scheme's
   * kinematic relation between them is affine, so the relaxed pair still
   * satisfies it.
   */
  bool
  Simulator::partitioned_solve(const double dt, std::vector<double> &residuals)
  {
    const auto &pc = prm.partitioned;
    const auto &np = prm.newton;

    // First block index of each block in the global numbering.
    std::vector<types::global_dof_index> block_start(Layout::n_blocks + 1, 0);
    for (unsigned int b = 0; b < Layout::n_blocks; ++b)
      block_start[b + 1] = block_start[b] + owned_partitioning[b].size();
    const auto kinematic = [&](const types::global_dof_index i) {
      return i < block_start[Layout::pressure_block];
    };
    const auto solid_unknown = [&](const types::global_dof_index i) {
      return kinematic(i) && solid_dof[locally_relevant.index_within_set(i)];
    };

    // The two sub-problems' constraints: Newton's (hanging nodes,
    // homogeneous Dirichlet rows) and the other field's rows held.
    const auto held = [&](const bool hold_solid_rows) {
      AffineConstraints<double> c;
      c.reinit(locally_relevant);
      for (const auto i : locally_relevant)
        if (!newton_constraints.is_constrained(i) &&
            solid_unknown(i) == hold_solid_rows)
          c.add_line(i);
      for (const auto &line : newton_constraints.get_lines())
        {
          c.add_line(line.index);
          c.add_entries(line.index, line.entries);
          c.set_inhomogeneity(line.index, line.inhomogeneity);
        }
      c.close();
      return c;
    };
    const AffineConstraints<double> fluid_constraints = held(true);
    const AffineConstraints<double> solid_constraints = held(false);
    IndexSet fluid_rows(locally_owned.size()), solid_rows(locally_owned.size());
    std::vector<types::global_dof_index> interface;
    for (const auto i : locally_owned)
      {
        if (!fluid_constraints.is_constrained(i))
          fluid_rows.add_index(i);
        if (!solid_constraints.is_constrained(i))
          solid_rows.add_index(i);
        if (kinematic(i) && !constraints.is_constrained(i) &&
            (load_dof[locally_relevant.index_within_set(i)] &
             LoadDof::interface))
          interface.push_back(i);
      }
    fluid_rows.compress();
    solid_rows.compress();

    // The boundary values of t_new set directly (both sub-problems then
    // use homogeneous constraints).
    owned_work = old;
    constraints.distribute(owned_work);
    current = owned_work;

    // The tolerances refer to the monolithic residual, as in the monolithic
    // step; a failed step leaves the reference as it was.
    const double previous_reference = reference_residual;
    reference_residual = std::max(reference_residual, assemble(false, dt));
    const auto fail    = [&]() {
      reference_residual = previous_reference;
      return false;
    };

    const auto interface_state = [&]() {
      std::vector<double> x(interface.size());
      for (std::size_t k = 0; k < interface.size(); ++k)
        x[k] = current(interface[k]);
      return x;
    };
    const std::vector<double> x_old = interface_state();
    std::vector<double>       x_G = x_old, x_solid = x_old, r_prev;
    const auto set_interface = [&](const std::vector<double> &x) {
      owned_work = current;
      for (std::size_t k = 0; k < interface.size(); ++k)
        owned_work(interface[k]) = x[k];
      owned_work.compress(VectorOperation::insert);
      constraints.distribute(owned_work);
      current = owned_work;
    };
    double omega = pc.initial_relaxation;

    for (coupling_iterations = 1; coupling_iterations <= pc.max_iterations;
         ++coupling_iterations)
      {
        if (!newton_solve(
              dt, fluid_constraints, fluid_constraints, &fluid_rows, residuals))
          return fail();
        // The solid starts from its own last state: the relaxed interface is
        // the fluid's boundary datum, and it would put a kink between the
        // interface and the solid's interior.
        if (coupling_iterations > 1)
          set_interface(x_solid);
        if (!newton_solve(
              dt, solid_constraints, solid_constraints, &solid_rows, residuals))
          return fail();

        x_solid = interface_state();
        std::vector<double> r(interface.size()), change(interface.size());
        for (std::size_t k = 0; k < interface.size(); ++k)
          {
            r[k]      = x_solid[k] - x_G[k];
            change[k] = x_solid[k] - x_old[k];
          }
        const double r_norm = std::sqrt(dot(r, r, mpi_communicator));
        const double change_norm =
          std::sqrt(dot(change, change, mpi_communicator));
        const double residual = assemble(false, dt);
        residuals.push_back(residual);
        if (np.verbose)
          pcout << "  coupling " << coupling_iterations << " |R| " << residual
                << " |r_G| " << r_norm << " omega " << omega << std::endl;
        if (!std::isfinite(residual))
          return fail();
        if (residual <=
              std::max(np.absolute_residual_tolerance,
                       np.relative_residual_tolerance * reference_residual) ||
            r_norm <= pc.tolerance * change_norm)
          return true;

        // (A flag, not r_prev.empty(): a rank may own no interface DoF and
        // must still take part in the reductions.)
        if (coupling_iterations > 1)
          {
            std::vector<double> dr(r.size());
            for (std::size_t k = 0; k < r.size(); ++k)
              dr[k] = r[k] - r_prev[k];
            const double dr2 = dot(dr, dr, mpi_communicator);
            if (dr2 > 0.)
              omega = -omega * dot(r_prev, dr, mpi_communicator) / dr2;
          }
        for (std::size_t k = 0; k < interface.size(); ++k)
          x_G[k] += omega * r[k];
        r_prev = r;

        // The fluid of the next iteration sees the relaxed interface; the
        // hanging interface nodes follow it.
        set_interface(x_G);
      }
    coupling_iterations = pc.max_iterations;
    pcout << "  the partitioned coupling did not converge in "
          << pc.max_iterations
          << " iterations (<Partitioned coupling/Maximum iterations>)"
          << std::endl;
    return fail();
  }
} // namespace impinge
