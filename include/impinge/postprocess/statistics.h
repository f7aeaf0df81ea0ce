#ifndef impinge_postprocess_statistics_h
#define impinge_postprocess_statistics_h

#include <deal.II/base/tensor.h>

#include <impinge/core/types.h>

#include <vector>

namespace impinge
{
  /** Consistent loads on the solid (integrals carry 2 pi r in
   * axisymmetric; per unit depth in planar). */
  struct InterfaceLoads
  {
    /** Load of the fluid on the solid: the solid cells' residual summed
     * over the interface velocity rows [N]. */
    dealii::Tensor<1, dim> on_solid;
    /** Minus the fluid cells' residual summed over the same rows: the
     * fluid's traction integrated over the interface [N]. */
    dealii::Tensor<1, dim> from_fluid;
    /** Force of the Fixed supports on the solid [N]. */
    dealii::Tensor<1, dim> support;
    /** Force of the fluid on the <Output/Force boundaries> (minus the fluid
     * cells' residual summed over their velocity rows) [N]. */
    dealii::Tensor<1, dim> on_boundaries;
    /** sum_i on_solid_i (u_i - u_i,old) over the step [J]. */
    double work_increment = 0.;
  };

  /** Quantities of one state of the solid (integrals carry 2 pi r in
   * axisymmetric; per unit depth in planar). */
  struct StepQuantities
  {
    double kinetic_energy   = 0.; ///< [J]
    double elastic_energy   = 0.; ///< [J]
    double max_von_mises    = 0.; ///< [Pa], at quadrature points
    double max_displacement = 0.; ///< [m], |u| at quadrature points
    /** Largest compressive normal stress -sigma_yy (sigma_zz in
     * axisymmetric) in the solid, as a positive number [Pa]. */
    double               max_sigma_zz = 0.;
    double               solid_volume = 0.;  ///< [m^3]
    dealii::Tensor<2, 3> mean_cauchy_stress; ///< volume average [Pa]

    // Fluid (zero without fluid cells). Volumes and energies are per unit
    // depth in planar, over the full circle in axisymmetric.
    double liquid_volume        = 0.;  ///< int phi dx [m^3]
    double fluid_kinetic_energy = 0.;  ///< [J]
    double max_wall_pressure    = 0.;  ///< on <Output/Wall boundary id> [Pa]
    double wall_force           = 0.;  ///< normal force on the wall [N]
    double wetted_radius        = 0.;  ///< largest x on the wall, phi > 1/2 [m]
    double max_radial_velocity  = 0.;  ///< max v_x [m/s]
    double max_fluid_speed      = 0.;  ///< max |v| in the fluid [m/s]
    double max_pressure         = 0.;  ///< max p in the fluid [Pa]
    double min_pressure         = 0.;  ///< min p in the fluid [Pa]
    double min_phi = 0., max_phi = 0.; ///< extrema at quadrature points
    double centroid_y       = 0.;      ///< int phi y / int phi [m]
    double phase_velocity_y = 0.;      ///< int phi v_y / int phi [m/s]
    /** int |grad phi| dx: the interface length (planar) or area. */
    double interface_measure = 0.;
    /** Length (planar) or area (axisymmetric, the surface of revolution)
     * of the contour phi = 1/2 [m or m^2]. */
    double contour_length = 0.;
    /** Area (planar) or volume (axisymmetric) inside that contour. */
    double contour_volume = 0.;
    /** Perimeter of the circle (sphere) of the contour's area (volume) over
     * the contour's length (area) [-]. */
    double circularity = 0.;
    /** Largest |u| on the fluid-solid interface [m]. */
    double max_interface_displacement = 0.;
    /** Smallest det F of the mesh motion at the fluid's quadrature points. */
    double min_mesh_jacobian = 1.;
    /** The consistent interface and support loads of the step. */
    InterfaceLoads loads;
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
    /** Work of the fluid's load on the solid through the interface [J]. */
    double interface_work = 0.;
    /** Change of kinetic + elastic energy by the interpolation of the
     * solution onto adapted meshes [J]; part of the balance. */
    double       adaptation_energy           = 0.;
    double       peak_absorbed_power         = 0.; ///< [W]
    double       time_of_peak_absorbed_power = 0.; ///< [s]
    double       max_von_mises               = 0.; ///< over the run [Pa]
    double       max_displacement            = 0.; ///< over the run [m]
    double       max_sigma_zz                = 0.; ///< over the run [Pa]
    double       max_interface_displacement  = 0.; ///< over the run [m]
    double       min_mesh_jacobian           = 1.; ///< over the run
    unsigned int steps                       = 0;
    unsigned int newton_iterations           = 0;
    unsigned int linear_iterations           = 0;
    unsigned int max_newton_per_step         = 0;
    /** Fluid-solid iterations of the partitioned coupling. */
    unsigned int coupling_iterations = 0, max_coupling_per_step = 0;
    /** Newton steps solved by <Linear solver/Direct fallback>. */
    unsigned int direct_fallbacks = 0;
    /** Chord updates: Newton updates solved with a kept Jacobian, of an
     * earlier step (<Newton/Reuse Jacobian>) or of an earlier update of the
     * same step (<Newton/Reuse Jacobian within step>). */
    unsigned int reused_jacobians = 0;
    /** Steps solved with the preconditioner of an earlier step
     * (<Linear solver/Keep preconditioner>). */
    unsigned int kept_preconditioners = 0;
    /** Set-ups of the block preconditioner with fluid cells, by the
     * velocity block's preconditioner, and the smallest and largest cell
     * diffusion number nu dt / h^2 they saw [-]. */
    unsigned int velocity_ilu_setups = 0, velocity_amg_setups = 0;
    double       min_fluid_diffusion_number = 1e300;
    double       max_fluid_diffusion_number = 0.;
    /** Residual norms of the Newton iterations of the first step. */
    std::vector<double> first_step_residuals;

    double initial_liquid_volume = 0.; ///< [m^3]
    double max_volume_drift      = 0.; ///< max |V - V_0| / V_0 [-]
    /** Volume moved by the phase-field limiter in the last step and the
     * largest over the run, relative to the liquid volume [-]. */
    double limiter_correction = 0., max_limiter_correction = 0.;
    double min_phi                   = 1e300; ///< over the run
    double max_phi                   = -1e300;
    double max_wall_pressure         = 0.; ///< over the run [Pa]
    double time_of_max_wall_pressure = 0.; ///< [s]
    double first_step_max_pressure   = 0.; ///< [Pa]
    double max_rise_velocity = 0., time_of_max_rise_velocity = 0.;
    double min_circularity = 1e300, time_of_min_circularity = 0.;
  };
} // namespace impinge

#endif
