#ifndef impinge_postprocess_statistics_h
#define impinge_postprocess_statistics_h

#include <deal.II/base/tensor.h>

#include <impinge/core/types.h>

#include <vector>

namespace impinge
{
  /** Quantities of one state of the solid (integrals carry 2 pi r in
   * axisymmetric; per unit depth in planar). */
  struct StepQuantities
  {
    double kinetic_energy   = 0.;            ///< [J]
    double elastic_energy   = 0.;            ///< [J]
    double max_von_mises    = 0.;            ///< [Pa], at quadrature points
    double max_displacement = 0.;            ///< [m], |u| at quadrature points
    double solid_volume     = 0.;            ///< [m^3]
    dealii::Tensor<2, 3> mean_cauchy_stress; ///< volume average [Pa]
  };

  /** What a run accumulates over its steps. */
  struct RunStatistics
  {
    StepQuantities last;
    double         initial_energy   = 0.; ///< kinetic + elastic at t = 0 [J]
    double         max_energy       = 0.; ///< largest kinetic + elastic [J]
    double         max_energy_error = 0.; ///< max |E - E_0 - W_ext + W_abs| [J]
    double         external_work   = 0.; ///< tractions, gravity, body force [J]
    double         absorbed_energy = 0.; ///< through the dashpots [J]
    /** Change of kinetic + elastic energy by the interpolation of the
     * solution onto adapted meshes [J]; part of the balance. */
    double       adaptation_energy           = 0.;
    double       peak_absorbed_power         = 0.; ///< [W]
    double       time_of_peak_absorbed_power = 0.; ///< [s]
    double       max_von_mises               = 0.; ///< over the run [Pa]
    double       max_displacement            = 0.; ///< over the run [m]
    unsigned int steps                       = 0;
    unsigned int newton_iterations           = 0;
    unsigned int linear_iterations           = 0;
    unsigned int max_newton_per_step         = 0;
    /** Residual norms of the Newton iterations of the first step. */
    std::vector<double> first_step_residuals;
  };
} // namespace impinge

#endif
