#ifndef impinge_core_types_h
#define impinge_core_types_h

#include <deal.II/base/exceptions.h>
#include <deal.II/base/types.h>

#include <stdexcept>
#include <string>

namespace impinge
{
  /** The code is two-dimensional: planar 2-D or axisymmetric (r, z). */
  constexpr unsigned int dim = 2;

  enum class CoordinateSystem
  {
    planar,      ///< plane strain / planar flow
    axisymmetric ///< x = r, y = z; integrals carry 2 pi r
  };

  enum class TimeScheme
  {
    theta,             ///< theta scheme on stresses and kinematics
    energy_conserving, ///< midpoint rule with the averaged SVK stress
    bdf2 ///< variable-step BDF2 for fluid and solid, all terms at t_{n+1}
  };

  /** Material ids of the layout. */
  namespace MaterialId
  {
    constexpr dealii::types::material_id fluid = 0;
    constexpr dealii::types::material_id solid = 1;
  } // namespace MaterialId

  /** Boundary ids of the generated layout (doc/geometry.md). */
  namespace BoundaryId
  {
    constexpr dealii::types::boundary_id axis         = 0; ///< r = 0
    constexpr dealii::types::boundary_id surface      = 1; ///< z = 0
    constexpr dealii::types::boundary_id solid_bottom = 2; ///< z = -H_s
    constexpr dealii::types::boundary_id solid_side   = 3; ///< r = W, z < 0
    constexpr dealii::types::boundary_id fluid_top    = 4; ///< z = H_f
    constexpr dealii::types::boundary_id fluid_side   = 5; ///< r = W, z > 0
  } // namespace BoundaryId

  /**
   * Component and block layout of the one FE system: velocity v (dim
   * components), displacement u (dim), pressure p, phase field phi. Blocks are
   * ordered v, u, p, phi for the block preconditioner.
   */
  namespace Layout
  {
    constexpr unsigned int velocity     = 0;
    constexpr unsigned int displacement = dim;
    constexpr unsigned int pressure     = 2 * dim;
    constexpr unsigned int phase_field  = 2 * dim + 1;
    constexpr unsigned int n_components = 2 * dim + 2;

    constexpr unsigned int velocity_block     = 0;
    constexpr unsigned int displacement_block = 1;
    constexpr unsigned int pressure_block     = 2;
    constexpr unsigned int phase_field_block  = 3;
    constexpr unsigned int n_blocks           = 4;
  } // namespace Layout

  /** Thrown for anything wrong in the user's input; main() prints the message
   * and exits with code 1. */
  class ExcInvalidInput : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };
} // namespace impinge

#endif
