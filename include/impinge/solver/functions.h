#ifndef impinge_solver_functions_h
#define impinge_solver_functions_h

#include <deal.II/base/function.h>
#include <deal.II/base/function_parser.h>

#include <impinge/core/parameters.h>

#include <memory>

namespace impinge
{
  /** A dim-component function of (x, y, t) from a .prm VectorFunction. */
  class ParsedVectorFunction : public dealii::Function<dim>
  {
  public:
    explicit ParsedVectorFunction(const Parameters::VectorFunction &f);

    double
    value(const dealii::Point<dim> &p,
          const unsigned int        component) const override;
    void
    vector_value(const dealii::Point<dim> &p,
                 dealii::Vector<double>   &values) const override;
    void
    set_time(const double t) override;

  private:
    dealii::FunctionParser<dim> parser;
  };

  /**
   * A function on all components of the FE system (v, u, p, phi): the
   * displacement and velocity from two parsed functions, zero pressure and
   * phase field. Used for initial and Dirichlet values.
   */
  class FieldFunction : public dealii::Function<dim>
  {
  public:
    FieldFunction(const Parameters::VectorFunction &displacement,
                  const Parameters::VectorFunction &velocity);

    double
    value(const dealii::Point<dim> &p,
          const unsigned int        component) const override;
    void
    vector_value(const dealii::Point<dim> &p,
                 dealii::Vector<double>   &values) const override;
    void
    set_time(const double t) override;

  private:
    ParsedVectorFunction displacement, velocity;
  };

  /** The change of a FieldFunction from t_old to t_new: the Dirichlet
   * increment of a time step. */
  class FieldIncrementFunction : public dealii::Function<dim>
  {
  public:
    FieldIncrementFunction(const Parameters::VectorFunction &displacement,
                           const Parameters::VectorFunction &velocity,
                           double                            t_old,
                           double                            t_new);

    double
    value(const dealii::Point<dim> &p,
          const unsigned int        component) const override;

  private:
    FieldFunction at_old, at_new;
  };
} // namespace impinge

#endif
