#ifndef impinge_postprocess_stress_postprocessor_h
#define impinge_postprocess_stress_postprocessor_h

#include <deal.II/numerics/data_postprocessor.h>

#include <impinge/core/parameters.h>

namespace impinge
{
  /**
   * Cauchy stress components and von Mises stress for DataOut, from the
   * displacement gradient at the output points. In axisymmetric runs the
   * hoop component sigma_tt uses u_r / r, replaced on the axis by its limit
   * du_r/dr; in planar runs sigma_tt is the out-of-plane (plane strain)
   * stress.
   *
   * With @p spatial_gradients (output through an Eulerian mapping) the
   * gradients and points DataOut passes are those of the deformed
   * configuration: grad_X u then comes from SolidKernels::material_gradient
   * and the reference radius from r - u_r.
   */
  class StressPostprocessor : public dealii::DataPostprocessor<dim>
  {
  public:
    StressPostprocessor(const Parameters::All &parameters,
                        bool                   spatial_gradients = false);

    void
    evaluate_vector_field(
      const dealii::DataPostprocessorInputs::Vector<dim> &inputs,
      std::vector<dealii::Vector<double>> &computed) const override;
    std::vector<std::string>
    get_names() const override;
    std::vector<
      dealii::DataComponentInterpretation::DataComponentInterpretation>
    get_data_component_interpretation() const override;
    dealii::UpdateFlags
    get_needed_update_flags() const override;

  private:
    const Parameters::All &prm;
    const bool             spatial;
  };

  /**
   * Fluid fields for DataOut: mixture density and viscosity from phi, and
   * the vorticity dv_x/dy - dv_y/dx (the azimuthal component in
   * axisymmetric), from the gradients DataOut passes: spatial ones when the
   * output goes through the Eulerian mapping, on the reference mesh
   * otherwise.
   */
  class FluidPostprocessor : public dealii::DataPostprocessor<dim>
  {
  public:
    FluidPostprocessor(const Parameters::All &parameters);

    void
    evaluate_vector_field(
      const dealii::DataPostprocessorInputs::Vector<dim> &inputs,
      std::vector<dealii::Vector<double>> &computed) const override;
    std::vector<std::string>
    get_names() const override;
    std::vector<
      dealii::DataComponentInterpretation::DataComponentInterpretation>
    get_data_component_interpretation() const override;
    dealii::UpdateFlags
    get_needed_update_flags() const override;

  private:
    const Parameters::All &prm;
  };
} // namespace impinge

#endif
