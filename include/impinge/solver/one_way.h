#ifndef impinge_solver_one_way_h
#define impinge_solver_one_way_h

#include <impinge/core/parameters.h>
#include <impinge/postprocess/statistics.h>

#include <string>

#include <mpi.h>

namespace impinge
{
  /**
   * One-way fluid-solid coupling: the fluid does not see the solid move, the
   * solid feels the fluid. It runs as two simulations of the same case,
   * one after the other:
   *
   * 1. the fluid alone on a rigid substrate (the solid cells left out, the
   *    substrate surface a no-slip Fixed wall), writing the wall traction
   *    of every step to <Output/Directory>/fluid/wall_traction.csv;
   * 2. the solid alone (the fluid cells left out), its surface loaded by
   *    that traction history (TabulatedTraction), into
   *    <Output/Directory>/solid.
   *
   * The same file drives a separate solid-only run through <Boundary
   * conditions/Traction file>, so a fluid run can be reused for several
   * substrates.
   */
  struct OneWayResult
  {
    RunStatistics fluid; ///< the rigid-substrate fluid run
    RunStatistics solid; ///< the solid run under the recorded traction
  };

  /** The parameters of the fluid phase of a one-way case @p prm. */
  Parameters::All
  one_way_fluid_parameters(const Parameters::All &prm);

  /** The parameters of the solid phase of a one-way case @p prm, loaded by
   * the traction history in @p traction_file. */
  Parameters::All
  one_way_solid_parameters(const Parameters::All &prm,
                           const std::string     &traction_file);

  /** Run both phases. */
  OneWayResult
  run_one_way(const Parameters::All &prm, MPI_Comm communicator);
} // namespace impinge

#endif
