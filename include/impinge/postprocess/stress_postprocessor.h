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
   */
  class StressPostprocessor : public dealii::DataPostprocessor<dim>
  {
  public:
    StressPostprocessor(const Parameters::All &parameters);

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

  /**
   * Fluid fields for DataOut: mixture density and viscosity from phi, and
   * the vorticity dv_x/dy - dv_y/dx (the azimuthal component in
   * axisymmetric), on the reference mesh.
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
