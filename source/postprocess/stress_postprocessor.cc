#include <impinge/physics/solid_kernels.h>
#include <impinge/postprocess/stress_postprocessor.h>

namespace impinge
{
  using namespace dealii;

  StressPostprocessor::StressPostprocessor(const Parameters::All &parameters,
                                           const bool spatial_gradients)
    : prm(parameters)
    , spatial(spatial_gradients)
  {}

  void
  StressPostprocessor::evaluate_vector_field(
    const DataPostprocessorInputs::Vector<dim> &inputs,
    std::vector<Vector<double>>                &computed) const
  {
    using namespace SolidKernels;
    const double lambda = prm.solid.lambda(), mu = prm.solid.mu();
    const double r_tol = 1e-12 * prm.geometry.width;
    for (unsigned int q = 0; q < computed.size(); ++q)
      {
        Tensor<2, dim> grad_u;
        for (unsigned int i = 0; i < dim; ++i)
          grad_u[i] = inputs.solution_gradients[q][Layout::displacement + i];
        const double u_r = inputs.solution_values[q][Layout::displacement];
        double       r   = inputs.evaluation_points[q][0];
        if (spatial)
          {
            grad_u = material_gradient(grad_u);
            r -= u_r;
          }
        Tensor<2, 3> H;
        if (prm.geometry.coordinate_system == CoordinateSystem::axisymmetric &&
            r < r_tol)
          {
            H       = lifted_gradient(grad_u, 0., 1., CoordinateSystem::planar);
            H[2][2] = grad_u[0][0]; // lim_{r->0} u_r/r
          }
        else
          H = lifted_gradient(grad_u, u_r, r, prm.geometry.coordinate_system);
        const Tensor<2, 3> sigma =
          cauchy_stress(deformation_gradient(H), lambda, mu);
        computed[q][0] = sigma[0][0];
        computed[q][1] = sigma[1][1];
        computed[q][2] = sigma[0][1];
        computed[q][3] = sigma[2][2];
        computed[q][4] = von_mises(sigma);
      }
  }

  std::vector<std::string>
  StressPostprocessor::get_names() const
  {
    return {"sigma_rr", "sigma_zz", "sigma_rz", "sigma_tt", "von_mises"};
  }

  std::vector<DataComponentInterpretation::DataComponentInterpretation>
  StressPostprocessor::get_data_component_interpretation() const
  {
    return std::vector<
      DataComponentInterpretation::DataComponentInterpretation>(
      5, DataComponentInterpretation::component_is_scalar);
  }

  UpdateFlags
  StressPostprocessor::get_needed_update_flags() const
  {
    return update_values | update_gradients | update_quadrature_points;
  }


  FluidPostprocessor::FluidPostprocessor(const Parameters::All &parameters)
    : prm(parameters)
  {}

  void
  FluidPostprocessor::evaluate_vector_field(
    const DataPostprocessorInputs::Vector<dim> &inputs,
    std::vector<Vector<double>>                &computed) const
  {
    for (unsigned int q = 0; q < computed.size(); ++q)
      {
        const double phi = inputs.solution_values[q][Layout::phase_field];
        const auto  &g   = inputs.solution_gradients[q];
        computed[q][0]   = prm.fluid.density(phi);
        computed[q][1]   = prm.fluid.viscosity(phi);
        computed[q][2]   = g[Layout::velocity][1] - g[Layout::velocity + 1][0];
      }
  }

  std::vector<std::string>
  FluidPostprocessor::get_names() const
  {
    return {"density", "viscosity", "vorticity"};
  }

  std::vector<DataComponentInterpretation::DataComponentInterpretation>
  FluidPostprocessor::get_data_component_interpretation() const
  {
    return std::vector<
      DataComponentInterpretation::DataComponentInterpretation>(
      3, DataComponentInterpretation::component_is_scalar);
  }

  UpdateFlags
  FluidPostprocessor::get_needed_update_flags() const
  {
    return update_values | update_gradients;
  }
} // namespace impinge
